#!/usr/bin/env python3
"""Per-stage formats from a sweep.csv of configs/sweeps/stages.yaml (docs/numerics.md), drawn
by tools/plot_sweep.py.

  stages_error_vs_cycles.png  t_rel_max against cycles per ray, each point labelled with its
                              datapath ("fp32, plane fp16"); the Pareto front joined
  stages_error_vs_area.png    the same error against the built area
Also prints the points as a markdown table, Pareto points (cycles against error) marked.

usage: tools/plot_stages.py SWEEP_CSV --out DIR
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_numerics import ERROR_AXIS, FRONT, fmt, front, start, t_rel  # noqa: E402
from plot_sweep import markdown_table, number, plot  # noqa: E402

STAGES = ["matrix", "transform", "plane", "divider"]
COLOURS = {"fp32": "C0", "fp16": "C1", "bf16": "C2", "fp64": "C3", "fixed": "C4"}


def label(row):
    """The datapath: arith's format, then the stages that differ from it."""
    base = row["arith.format"]
    own = [f"{s} {row[f'arith.stages.{s}.format']}" for s in STAGES
           if row.get(f"arith.stages.{s}.format")]
    return base + (", " + ", ".join(own) if own else "")


def main() -> int:
    rows, out = start(__doc__)
    style = dict(color_by=("arith.format", COLOURS, "C5"), size=36, annotate=label,
                 figsize=(8.5, 5.5), **ERROR_AXIS,
                 proxies=[{"color": COLOURS.get(f, "C5"), "label": f"arith.format {f}"}
                          for f in sorted({r["arith.format"] for r in rows})])
    plot(rows, out / "stages_error_vs_cycles.png", "cycles_per_ray", t_rel,
         xlabel="cycles per ray", front=[("cycles_per_ray", "min"), (t_rel, "min")], **FRONT,
         **style)
    plot(rows, out / "stages_error_vs_area.png", "area_um2", t_rel, xlabel="built area (um^2)",
         **style)
    on_front = {id(r) for r in front(rows)}
    print(markdown_table(sorted(rows, key=lambda r: (number(r, "cycles_per_ray"), t_rel(r))), [
        ("datapath", label), ("cycles/ray", fmt("cycles_per_ray", ".0f")),
        ("t_rel_max", lambda r: f"{t_rel(r):.2e}"), ("hit flips", fmt("hit_disagree_rate", ".4f")),
        ("face flips", fmt("face_disagree_rate", ".4f")),
        ("area mm^2", fmt("area_um2", ".2f", 1e6)),
        ("nJ/ray", fmt("energy_per_ray_pj", ".1f", 1e3)),
        ("Pareto", lambda r: "yes" if id(r) in on_front else "")]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
