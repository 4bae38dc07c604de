#!/usr/bin/env bash
# End-to-end check of `raycross sweep --emit-slurm` on a real, throw-away one-node Slurm cluster:
# installs Slurm and MUNGE from Debian's packages when missing (root), starts munged, slurmctld
# and slurmd on this machine with every file (keys, sockets, state, logs) in a temporary
# directory and private ports, submits the emitted job array for a small sweep, waits (bounded),
# merges the shards, compares the merged sweep.csv with a local run of the same sweep (all
# columns but wall_seconds) and stops the daemons again. `.ci/run` runs it after the suite.
#
# Usage: tools/slurm/one_node_test.sh [SWEEP.yaml]   (default: configs/sweeps/smoke.yaml)
# Needs build/raycross (tools/setup.sh). Exit 0 when the merged result matches.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
raycross="$root/build/raycross"
sweep=$(realpath "${1:-configs/sweeps/smoke.yaml}")
shards=3
timeout_s=300
[ -x "$raycross" ] || { echo "error: $raycross missing; run tools/setup.sh" >&2; exit 2; }

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
   ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  [ "$(id -u)" -eq 0 ] || { echo "error: Slurm is not installed; run as root" >&2; exit 2; }
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends slurmd slurmctld slurm-client munge
fi
[ "$(id -u)" -eq 0 ] || { echo "error: run as root (the daemons run as root here)" >&2; exit 2; }

work=$(mktemp -d /tmp/raycross-slurm-XXXXXX)
chmod 755 "$work"
pids=()
cleanup() {
  # Only the daemons this script started, by their pid.
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 1
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null || true
  done
  if [ "${KEEP:-0}" = 1 ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

start=$(date +%s)
node=$(hostname -s)
cpus=$(nproc)

# MUNGE with its own key and socket, so the machine's munge (if any) is left alone.
mkdir -p "$work/munge"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
  --pid-file="$work/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed"

mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<EOF
ClusterName=raycross
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld
slurmd -N "$node"

# Wait for the node to come up.
for _ in $(seq 60); do
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  case "$state" in idle*|mixed*|allocated*) break ;; esac
  sleep 1
done
echo "node $node: ${state:-unknown}"
case "$state" in idle*|mixed*|allocated*) ;; *)
  echo "error: the node did not come up" >&2
  tail -n 20 "$work/slurmctld.log" "$work/slurmd.log" >&2 || true
  exit 1 ;;
esac

out="$work/out"
"$raycross" sweep "$sweep" --out "$out" --shard "0/$shards" --jobs 1 --emit-slurm "$work/job.sh"
job=$(sbatch --parsable "$work/job.sh")
job=${job%%;*}
echo "submitted job array $job ($shards tasks)"

deadline=$(( $(date +%s) + timeout_s ))
while [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; do
  if [ "$(date +%s)" -gt "$deadline" ]; then
    echo "error: job $job still queued or running after ${timeout_s}s" >&2
    squeue -j "$job" >&2 || true
    scancel "$job" || true
    exit 1
  fi
  sleep 2
done
scontrol show job "$job" 2>/dev/null | grep -E "JobId=|JobState=|ExitCode=" || true
for i in $(seq 0 $((shards - 1))); do
  [ -s "$out/shard_$i/sweep.csv" ] || { echo "error: shard $i wrote no sweep.csv" >&2;
    cat "$out"/slurm-*_"$i".out >&2 || true; exit 1; }
done

# The merge command the script prints in its header: the shards join into the output directory.
merge=()
for i in $(seq 0 $((shards - 1))); do merge+=("$out/shard_$i"); done
"$raycross" sweep "$sweep" --out "$out" --merge "${merge[@]}"
"$raycross" sweep "$sweep" --out "$work/local" >/dev/null 2>&1

# Every column but wall_seconds must agree.
drop_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_seconds") w = i }
           { out = ""; sep = ""; for (i = 1; i <= NF; i++) if (i != w) { out = out sep $i; sep = "," }
             print out }' "$1"
}
if diff <(drop_wall "$out/sweep.csv") <(drop_wall "$work/local/sweep.csv"); then
  echo "ok: the Slurm shards merged equal the local sweep ($(($(wc -l <"$work/local/sweep.csv") - 1)) points)" \
       "in $(( $(date +%s) - start )) s"
else
  echo "error: merged sweep.csv differs from the local sweep" >&2
  exit 1
fi
