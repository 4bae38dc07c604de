#!/usr/bin/env bash
# Fuzzes the input loaders for a bounded time and fails on any finding (docs/fuzzing.md).
#   tb/fuzz/run.sh [SECONDS] [extra libFuzzer flags...]
# Needs the fuzz build (tools/setup.sh --fuzz). The seed corpus is rebuilt from the repository
# each time; what the run discovers accumulates in $BUILD/corpus, and a crashing, leaking or
# timing-out input is written to $BUILD/findings/ (copy it to tb/fuzz/regressions/ under a name
# that says what it is). Exit status: 0 no finding, 1 a finding, 2 usage or missing build.
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds="${1:-60}"
if [[ $# -gt 0 ]]; then shift; fi
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: tb/fuzz/run.sh [SECONDS] [libFuzzer flags...]" >&2
  exit 2
fi
build="${RAYCROSS_FUZZ_BUILD_DIR:-build-fuzz}"
fuzzer="$build/raycross_fuzz"
if [ ! -x "$fuzzer" ]; then
  echo "error: $fuzzer not found: run tools/setup.sh --fuzz first" >&2
  exit 2
fi

bash tb/fuzz/make_corpus.sh "$build/seeds"
mkdir -p "$build/corpus" "$build/findings"
# The target's per-process directories go here, so a crashed run leaves nothing in /tmp.
export TMPDIR="$PWD/$build/tmp"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
log="$build/fuzz.log"

# Per input: 5 s and 2 GiB at most (the largest seed loads in milliseconds). -max_len covers the
# largest shipped file. UBSan's reports abort, with their stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
start=$SECONDS
"$fuzzer" "$build/corpus" "$build/seeds" \
  -dict=tb/fuzz/raycross.dict -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
  -max_len=16384 -print_final_stats=1 -artifact_prefix="$build/findings/" "$@" \
  >"$log" 2>&1 || status=$?
elapsed=$((SECONDS - start))
rm -rf "$TMPDIR"

# The final statistics; in -fork mode, the last status line ("#RUNS: cov: ...").
runs=$(sed -n 's/^stat::number_of_executed_units:[[:space:]]*//p' "$log" | tail -n 1)
[ -n "$runs" ] || runs=$(sed -n 's/^#\([0-9][0-9]*\):\{0,1\}[[:space:]].*/\1/p' "$log" | tail -n 1)
speed="?"
if [ -n "$runs" ] && [ "$elapsed" -gt 0 ]; then speed=$((runs / elapsed)); fi
corpus=$(ls "$build/corpus" | wc -l)
echo "fuzz: ${runs:-?} executions in ${elapsed} s ($speed per second), corpus $corpus inputs"
if [ "$status" -ne 0 ]; then
  # The first report, from its headline to its SUMMARY line, and where the inputs were saved.
  awk '/^fuzz_inputs:|terminate called|ALARM: working on the last Unit|==[0-9]+== ?ERROR/ { on = 1 }
       on && !/NEW_FUNC/ { print; n++ }
       on && (/^SUMMARY/ || n >= 60) { exit }' "$log" >&2
  grep -E 'Test unit written to' "$log" | sort -u >&2 || true
  echo "fuzz: FAILED (exit $status); full log in $log" >&2
  exit 1
fi
echo "fuzz: no crash, leak or timeout"
