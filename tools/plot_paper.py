#!/usr/bin/env python3
"""Figures of the paper reproduction from a sweep.csv of configs/sweeps/paper-fig7.yaml
(and, optionally, of configs/sweeps/paper-variants.yaml), drawn by tools/plot_sweep.py.

  fig7.png      T (million cycles) against kpr, one curve per face count, log-log, with the
                ideal T(1)/kpr line of each curve (the paper's Fig. 7)
  fig6.png      T against kpr for one face count (the paper's Fig. 6)
  doubling.png  the speed-up T(kpr) / T(2 kpr) of each doubling, per face count
  variants.png  (with --variants) T against kpr for the paper's design and its variants
Also prints the figures as a table (markdown), for docs/paper-reproduction.md.

usage: tools/plot_paper.py SWEEP_CSV --out DIR [--faces 36] [--variants VARIANTS_CSV]
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_sweep import PlotError, check_columns, group, plot, read_rows  # noqa: E402

FACES = "scene.objects.generate.faces"
VARIANT_KEYS = ["cr.timing", "cross.comparator", "cross.distribution_width"]
KPR = "kpr"
AXES = dict(x=KPR, logx=True, xbase=2, xlabel="kpr (parallel lanes)",
            ylabel="T, million cycles")


def mcycles(row):
    return int(row["cycles"]) / 1e6


def ideal(ax, key, pts, colour):
    """The curve's ideal T(1) / kpr, dotted."""
    k = [p[0] for p in pts]
    ax.plot(k, [pts[0][1] * k[0] / x for x in k], ":", color=colour, linewidth=1)


def speedups(rows):
    """One row per doubling of kpr within a face count: the speed-up at the doubled kpr."""
    out = []
    for faces, members in group(rows, FACES).items():
        t = {int(r[KPR]): int(r["cycles"]) for r in members}
        out += [{FACES: faces, "kpr": 2 * k, "speedup": t[k] / t[2 * k]}
                for k in sorted(t) if 2 * k in t]
    return out


def table(rows):
    by_faces = {f: {int(r[KPR]): int(r["cycles"]) for r in m}
                for f, m in group(rows, FACES).items()}
    ks = sorted({k for t in by_faces.values() for k in t})
    lines = ["| kpr | " + " | ".join(f"C{f} T (Mcycles) | x" for f in by_faces) + " |",
             "|---|" + "---|---|" * len(by_faces)]
    for k in ks:
        cells = []
        for t in by_faces.values():
            prev = t.get(k // 2) if k > 1 else None
            cells.append(f"{t[k] / 1e6:.3f}" if t.get(k) else "")
            cells.append(f"{prev / t[k]:.2f}" if t.get(k) and prev else "")
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--faces", default="36")
    ap.add_argument("--variants")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        rows = read_rows(a.sweep_csv)
        check_columns(rows, a.sweep_csv, [FACES, KPR, "cycles"])
        plot(rows, out / "fig7.png", y=mcycles, series=FACES, label=lambda f: f"C{f}",
             logy=True, per_series=ideal, title="Tracing time against kpr (dotted: ideal T(1)/kpr)",
             grid="both", legend=True, legend_title="faces", **AXES)
        one = [r for r in rows if r[FACES] == a.faces]
        if one:
            plot(one, out / "fig6.png", y=mcycles, figsize=(7, 4.5),
                 title=f"Tracing time against kpr, {a.faces}-face objects", **AXES)
        plot(speedups(rows), out / "doubling.png", y="speedup", series=FACES,
             label=lambda f: f"C{f}", figsize=(7, 4.5), ylim=(0.9, 2.1), legend=True,
             extra=lambda ax: ax.axhline(2.0, color="grey", linestyle="--", linewidth=1,
                                         label="ideal 2x"),
             title="What each doubling of kpr buys",
             **dict(AXES, xlabel="kpr after doubling", ylabel="speed-up T(kpr/2) / T(kpr)"))
        print(table(rows))
        if a.variants:
            variants = read_rows(a.variants)
            check_columns(variants, a.variants, VARIANT_KEYS + [KPR, "cycles"])
            plot(variants, out / "variants.png", y=mcycles, series=VARIANT_KEYS,
                 label=lambda n: f"CR {n[0]}, comparator {n[1]}, width {n[2]}", markersize=3,
                 logy=True, figsize=(8, 5.5), grid="both", legend=True, legend_fontsize=7,
                 title="36-face objects: the paper's design and its variants", **AXES)
            print()
            for name, members in group(variants, VARIANT_KEYS).items():
                t = sorted((int(r[KPR]), int(r["cycles"])) for r in members)
                print(f"{name}: " + ", ".join(f"kpr {k}: {c / 1e6:.3f}" for k, c in t))
    except PlotError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
