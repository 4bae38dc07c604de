#!/usr/bin/env python3
"""Error against run time from a sweep.csv of configs/sweeps/formats.yaml (docs/numerics.md).

  error_vs_cycles.png  t_rel_max (against exact sin/cos) against cycles per ray, one marker per
                       format, filled for the ideal ROM and hollow for the table; the Pareto
                       front (no other point has both fewer cycles and less error) joined
  error_vs_wall.png    the same error against the simulator's wall time per point
Also prints the points as a markdown table, Pareto points marked.

usage: tools/plot_numerics.py SWEEP_CSV --out DIR
"""
import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"fp64": "o", "fp32": "s", "fp16": "^", "bf16": "v", "fixed": "D"}
# A t error of zero cannot go on a log axis: it is drawn at this floor.
FLOOR = 1e-17


def error_rows(path):
    """The rows of a sweep.csv whose point has an error report."""
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r.get("t_rel_max")]


def read(path):
    out = []
    for r in error_rows(path):
        out.append({
            "format": r["arith.format"], "divider": r["divider.kind"], "rom": r["rom.values"],
            "cycles": float(r["cycles_per_ray"]), "wall": float(r["wall_seconds"]),
            "t_rel": max(float(r["t_rel_max"]), FLOOR),
            "datapath_t_rel": max(float(r["datapath_t_rel_max"] or 0), FLOOR),
            "hit": float(r["hit_disagree_rate"]), "face": float(r["face_disagree_rate"]),
            "area": float(r["area_um2"]), "energy": float(r["energy_per_ray_pj"]),
        })
    return out


def pareto(points, x, y):
    """Points not dominated in (x, y), both minimised, sorted by x."""
    front = []
    for p in sorted(points, key=lambda p: (p[x], p[y])):
        if not front or p[y] < front[-1][y]:
            front.append(p)
    return front


def scatter(points, x, xlabel, out, front=None):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for p in points:
        ax.scatter(p[x], p["t_rel"], marker=MARKERS.get(p["format"], "o"), s=40,
                   facecolors="C0" if p["rom"] == "ideal" else "none", edgecolors="C0")
    if front:
        ax.plot([p[x] for p in front], [p["t_rel"] for p in front], "-", color="C3",
                label="Pareto front", linewidth=1.2)
    for fmt, m in MARKERS.items():
        ax.scatter([], [], marker=m, facecolors="C0", edgecolors="C0", label=fmt)
    ax.scatter([], [], marker="o", facecolors="none", edgecolors="C0", label="table ROM")
    finish(fig, ax, xlabel, out)


def finish(fig, ax, xlabel, out):
    """Log axes, the t error's label, grid and legend; written to `out`."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("max relative t error (against exact sin/cos)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def start(doc, reader):
    """Parses SWEEP_CSV --out DIR, reads the points with `reader` and returns them with the
    output directory (created) and their Pareto front in cycles against t error."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("sweep_csv")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    points = reader(a.sweep_csv)
    if not points:
        sys.exit(f"error: {a.sweep_csv}: no points with an error report")
    return points, out, pareto(points, "cycles", "t_rel")


def main() -> int:
    points, out, front = start(__doc__, read)
    scatter(points, "cycles", "cycles per ray", out / "error_vs_cycles.png", front)
    scatter(points, "wall", "simulator wall time per point (s)", out / "error_vs_wall.png")
    on_front = {id(p) for p in front}
    print("| format | divider | ROM | cycles/ray | t_rel_max | datapath t_rel_max | hit flips | "
          "face flips | area mm^2 | nJ/ray | wall s | Pareto |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in sorted(points, key=lambda p: p["cycles"]):
        print(f"| {p['format']} | {p['divider']} | {p['rom']} | {p['cycles']:.0f} | "
              f"{p['t_rel']:.2e} | {p['datapath_t_rel']:.2e} | {p['hit']:.4f} | {p['face']:.4f} | "
              f"{p['area'] / 1e6:.2f} | {p['energy'] / 1e3:.1f} | {p['wall']:.2f} | "
              f"{'yes' if id(p) in on_front else ''} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
