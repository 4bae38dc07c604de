#!/usr/bin/env bash
# The memory study of docs/memory.md: three sweeps on the fast engine and the figures drawn from
# them (tools/plot_sweep.py). Takes about seven minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${RAYCROSS:-build/raycross}"
tools/setup-python.sh
for s in memory-ideal memory-kpr memory-reuse; do
  "$bin" sweep "configs/sweeps/$s.yaml" --out "out/$s" --jobs 2
done
# One table per face count with a `memory` column naming the curve (ideal memory included), and
# the knee of each curve: the smallest kpr reaching 90% of the curve's best rays per second over
# the grid (out/memory-kpr/knee.csv and knee.md, as docs/memory.md shows them).
.venv/bin/python - <<'PY'
import csv
rows = list(csv.DictReader(open("out/memory-kpr/sweep.csv")))
ideal = list(csv.DictReader(open("out/memory-ideal/sweep.csv")))
face_counts = sorted({r["scene.objects.generate.faces"] for r in ideal}, key=int)
curves = {}
for faces in face_counts:
    out = [dict(r, memory=r["memory.preset"] + " " + r["memory.geometry"])
           for r in rows if r["scene.objects.generate.faces"] == faces]
    out += [dict(r, memory="ideal memory") for r in ideal
            if r["scene.objects.generate.faces"] == faces]
    keys = list(out[0].keys())
    with open(f"out/memory-kpr/faces{faces}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore", restval="")
        w.writeheader()
        w.writerows(out)
    for r in out:
        curves.setdefault((r["memory"], faces), []).append(
            (int(r["kpr"]), float(r["rays_per_second"]), r["bottleneck"]))
knees = []
for (memory, faces), points in curves.items():
    points.sort()
    best = max(rate for _, rate, _ in points)
    knee = next(k for k, rate, _ in points if rate >= 0.9 * best)
    top = points[-1]
    knees.append({"memory": memory, "faces": faces, "knee_kpr": knee,
                  "best_rays_per_second": best, "kpr_max": top[0],
                  "rays_per_second_at_kpr_max": top[1], "bottleneck_at_kpr_max": top[2]})
with open("out/memory-kpr/knee.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(knees[0].keys()))
    w.writeheader()
    w.writerows(knees)
order = ["ideal memory"] + sorted({k["memory"] for k in knees} - {"ideal memory"})
with open("out/memory-kpr/knee.md", "w") as f:
    f.write("| memory | " + " | ".join(f"{n} faces" for n in face_counts) + " |\n")
    f.write("|---|" + "---|" * len(face_counts) + "\n")
    for m in order:
        cells = []
        for n in face_counts:
            k = next(k for k in knees if k["memory"] == m and k["faces"] == n)
            cells.append(f"{k['knee_kpr']} ({k['rays_per_second_at_kpr_max']:.3g})")
        f.write(f"| {m} | " + " | ".join(cells) + " |\n")
PY
plot=(.venv/bin/python tools/plot_sweep.py)
for faces in 4 36; do
  "${plot[@]}" "out/memory-kpr/faces$faces.csv" --x kpr --y rays_per_second --series memory --log \
    --title "$faces-face objects: 1 ray, 5M objects, the paper's design" \
    --out "docs/img/memory-kpr-faces$faces.png"
done
"${plot[@]}" out/memory-kpr/knee.csv --x faces --y knee_kpr --series memory --logy \
  --title "the knee: smallest kpr within 90% of the best rays/s (1 ray, 5M objects)" \
  --out docs/img/memory-knee.png
"${plot[@]}" out/memory-reuse/sweep.csv --x dataflow.ray_batch --y stats:memory.bytes_per_ray \
  --series memory.preset --log --title "bytes per ray against the ray batch R (owned, 12 faces)" \
  --out docs/img/memory-reuse-bytes.png
"${plot[@]}" out/memory-reuse/sweep.csv --x dataflow.ray_batch --y rays_per_second \
  --series memory.preset --log --title "rays per second against R (kpr 64, pipelined lanes)" \
  --out docs/img/memory-reuse-rate.png
