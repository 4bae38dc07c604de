#!/usr/bin/env python3
"""Per-stage formats from a sweep.csv of configs/sweeps/stages.yaml (docs/numerics.md).

  stages_error_vs_cycles.png  t_rel_max against cycles per ray, each point labelled with its
                              datapath ("fp32, plane fp16"); the Pareto front joined
  stages_error_vs_area.png    the same error against the built area
Also prints the points as a markdown table, Pareto points (cycles against error) marked.

usage: tools/plot_stages.py SWEEP_CSV --out DIR
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_numerics import FLOOR, error_rows, finish, start  # noqa: E402

STAGES = ["matrix", "transform", "plane", "divider"]
COLOURS = {"fp32": "C0", "fp16": "C1", "bf16": "C2", "fp64": "C3", "fixed": "C4"}


def label(row):
    """The datapath: arith's format, then the stages that differ from it."""
    base = row["arith.format"]
    own = [f"{s} {row[f'arith.stages.{s}.format']}" for s in STAGES
           if row.get(f"arith.stages.{s}.format")]
    return base + (", " + ", ".join(own) if own else "")


def read(path):
    out = []
    for r in error_rows(path):
        out.append({
            "label": label(r), "base": r["arith.format"],
            "cycles": float(r["cycles_per_ray"]),
            "t_rel": max(float(r["t_rel_max"]), FLOOR),
            "hit": float(r["hit_disagree_rate"]), "face": float(r["face_disagree_rate"]),
            "area": float(r["area_um2"]), "energy": float(r["energy_per_ray_pj"]),
        })
    return out


def scatter(points, x, xlabel, out, front=None):
    fig, ax = plt.subplots(figsize=(8.5, 5.5))
    for p in points:
        ax.scatter(p[x], p["t_rel"], s=36, color=COLOURS.get(p["base"], "C5"))
        ax.annotate(p["label"], (p[x], p["t_rel"]), fontsize=6, xytext=(4, 2),
                    textcoords="offset points")
    if front:
        ax.plot([p[x] for p in front], [p["t_rel"] for p in front], "-", color="C3",
                label="Pareto front", linewidth=1.2)
    for fmt in sorted({p["base"] for p in points}):
        ax.scatter([], [], color=COLOURS.get(fmt, "C5"), label=f"arith.format {fmt}")
    finish(fig, ax, xlabel, out)


def main() -> int:
    points, out, front = start(__doc__, read)
    scatter(points, "cycles", "cycles per ray", out / "stages_error_vs_cycles.png", front)
    scatter(points, "area", "built area (um^2)", out / "stages_error_vs_area.png")
    on_front = {id(p) for p in front}
    print("| datapath | cycles/ray | t_rel_max | hit flips | face flips | area mm^2 | nJ/ray | "
          "Pareto |")
    print("|---|---|---|---|---|---|---|---|")
    for p in sorted(points, key=lambda p: (p["cycles"], p["t_rel"])):
        print(f"| {p['label']} | {p['cycles']:.0f} | {p['t_rel']:.2e} | {p['hit']:.4f} | "
              f"{p['face']:.4f} | {p['area'] / 1e6:.2f} | {p['energy'] / 1e3:.1f} | "
              f"{'yes' if id(p) in on_front else ''} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
