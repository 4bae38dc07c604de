#!/usr/bin/env python3
"""Error against run time from a sweep.csv of configs/sweeps/formats.yaml (docs/numerics.md),
drawn by tools/plot_sweep.py.

  error_vs_cycles.png  t_rel_max (against exact sin/cos) against cycles per ray, one marker per
                       format, filled for the ideal ROM and hollow for the table; the Pareto
                       front (no other point has both fewer cycles and less error) joined.
                       Points whose records are stored in a reduced memory.record_format take
                       that format's marker in another colour, labelled with their datapath
  error_vs_wall.png    the same error against the simulator's wall time per point
Also prints the points as a markdown table (with the record format), Pareto points marked.

usage: tools/plot_numerics.py SWEEP_CSV --out DIR
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_sweep import PlotError, markdown_table, number, pareto, plot, read_rows  # noqa: E402

MARKERS = {"fp64": "o", "fp32": "s", "fp16": "^", "bf16": "v", "fixed": "D"}
# Points on records stored in a reduced format: a marker per storage format, in their colour.
RECORD_MARKERS = {"fp32": "P", "fp16": "X", "bf16": "*"}
RECORD_COLOUR = "C1"
# A t error of zero cannot go on a log axis: it is drawn at this floor.
FLOOR = 1e-17
# The error axis and the front of every numerics figure: fewer cycles against less error.
ERROR_AXIS = dict(logx=True, logy=True, ylabel="max relative t error (against exact sin/cos)",
                  grid="both", legend=True, legend_fontsize=8, scatter=True)
FRONT = dict(front_line="-", front_marks=False,
             front_style={"color": "C3", "label": "Pareto front", "linewidth": 1.2})


def t_rel(row):
    v = number(row, "t_rel_max")
    return None if v is None else max(v, FLOOR)


def datapath_t_rel(row):
    return max(number(row, "datapath_t_rel_max") or 0.0, FLOOR)


def error_rows(path):
    """The rows of a sweep.csv whose point has an error report."""
    return [r for r in read_rows(path) if r.get("t_rel_max")]


def records(row):
    """The point's memory.record_format (fp64, as stored exactly, when the sweep leaves it)."""
    return row.get("memory.record_format") or "fp64"


def mark(rows):
    """Adds the columns the figures style by: `marker` (the record format's marker for stored
    records, else the datapath format's) and `colour`."""
    for r in rows:
        stored = records(r) != "fp64"
        r["marker"] = RECORD_MARKERS.get(records(r), "o") if stored else \
            MARKERS.get(r["arith.format"], "o")
        r["colour"] = RECORD_COLOUR if stored else "C0"
    return rows


def label(row):
    """Stored-record points with exact sin/cos are labelled with their datapath (their table-ROM
    twins, hollow, would print over them); the others are named by their marker."""
    if records(row) == "fp64" or row.get("rom.values") == "table":
        return ""
    return f"{row['arith.format']} on {records(row)} records"


def front(rows):
    """Cycles per ray against t error, both minimised."""
    return pareto(rows, [("cycles_per_ray", "min"), (t_rel, "min")])


def start(doc):
    """Parses SWEEP_CSV --out DIR and returns the rows with an error report and the output
    directory (created)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("sweep_csv")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        rows = error_rows(a.sweep_csv)
    except PlotError as e:
        sys.exit(f"error: {e}")
    if not rows:
        sys.exit(f"error: {a.sweep_csv}: no points with an error report")
    return rows, out


def fmt(column, spec, scale=1.0):
    return lambda r: f"{number(r, column) / scale:{spec}}"


def main() -> int:
    rows, out = start(__doc__)
    rows = mark(rows)
    colours = {r["colour"]: r["colour"] for r in rows}
    stored = sorted({records(r) for r in rows} - {"fp64"}, key=list(RECORD_MARKERS).index)
    style = dict(marker_by=("marker", {m: m for m in set(r["marker"] for r in rows)}, "o"),
                 color_by=("colour", colours, "C0"), fill_by=("rom.values", {"ideal": True}),
                 annotate=label, figsize=(7.5, 5),
                 proxies=[{"marker": m, "facecolors": "C0", "edgecolors": "C0",
                           "label": f} for f, m in MARKERS.items()] +
                 [{"marker": RECORD_MARKERS[f], "facecolors": RECORD_COLOUR,
                   "edgecolors": RECORD_COLOUR, "label": f"{f} records"} for f in stored] +
                 [{"marker": "o", "facecolors": "none", "edgecolors": "C0", "label": "table ROM"}],
                 **ERROR_AXIS)
    plot(rows, out / "error_vs_cycles.png", "cycles_per_ray", t_rel, xlabel="cycles per ray",
         front=[("cycles_per_ray", "min"), (t_rel, "min")], **FRONT, **style)
    plot(rows, out / "error_vs_wall.png", "wall_seconds", t_rel,
         xlabel="simulator wall time per point (s)", **style)
    on_front = {id(r) for r in front(rows)}
    print(markdown_table(sorted(rows, key=lambda r: number(r, "cycles_per_ray")), [
        ("format", lambda r: r["arith.format"]), ("records", records),
        ("divider", lambda r: r["divider.kind"]),
        ("ROM", lambda r: r["rom.values"]), ("cycles/ray", fmt("cycles_per_ray", ".0f")),
        ("t_rel_max", lambda r: f"{t_rel(r):.2e}"),
        ("datapath t_rel_max", lambda r: f"{datapath_t_rel(r):.2e}"),
        ("hit flips", fmt("hit_disagree_rate", ".4f")),
        ("face flips", fmt("face_disagree_rate", ".4f")),
        ("area mm^2", fmt("area_um2", ".2f", 1e6)),
        ("nJ/ray", fmt("energy_per_ray_pj", ".1f", 1e3)),
        ("wall s", fmt("wall_seconds", ".2f")),
        ("Pareto", lambda r: "yes" if id(r) in on_front else "")]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
