#!/usr/bin/env bash
# The memory study of docs/memory.md: three sweeps on the fast engine and the figures drawn from
# them (tools/plot_sweep.py). Takes about a minute and a half on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${RAYCROSS:-build/raycross}"
tools/setup-python.sh
for s in memory-ideal memory-kpr memory-reuse; do
  "$bin" sweep "configs/sweeps/$s.yaml" --out "out/$s" --jobs 2
done
# One table per face count with a `memory` column naming the curve (ideal memory included).
.venv/bin/python - <<'PY'
import csv
rows = list(csv.DictReader(open("out/memory-kpr/sweep.csv")))
ideal = list(csv.DictReader(open("out/memory-ideal/sweep.csv")))
for faces in ("4", "36"):
    out = [dict(r, memory=r["memory.preset"] + " " + r["memory.geometry"])
           for r in rows if r["scene.objects.generate.faces"] == faces]
    out += [dict(r, memory="ideal memory") for r in ideal
            if r["scene.objects.generate.faces"] == faces]
    keys = list(out[0].keys())
    with open(f"out/memory-kpr/faces{faces}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore", restval="")
        w.writeheader()
        w.writerows(out)
PY
plot=(.venv/bin/python tools/plot_sweep.py)
for faces in 4 36; do
  "${plot[@]}" "out/memory-kpr/faces$faces.csv" --x kpr --y rays_per_second --series memory --log \
    --title "$faces-face objects: 1 ray, 1M objects, the paper's design" \
    --out "docs/img/memory-kpr-faces$faces.png"
done
"${plot[@]}" out/memory-reuse/sweep.csv --x dataflow.ray_batch --y stats:memory.bytes_per_ray \
  --series memory.preset --log --title "bytes per ray against the ray batch R (owned, 12 faces)" \
  --out docs/img/memory-reuse-bytes.png
"${plot[@]}" out/memory-reuse/sweep.csv --x dataflow.ray_batch --y rays_per_second \
  --series memory.preset --log --title "rays per second against R (kpr 64, pipelined lanes)" \
  --out docs/img/memory-reuse-rate.png
