#!/usr/bin/env python3
"""Figures of the paper reproduction from a sweep.csv of configs/sweeps/paper-fig7.yaml
(and, optionally, of configs/sweeps/paper-variants.yaml).

  fig7.png      T (million cycles) against kpr, one curve per face count, log-log, with the
                ideal T(1)/kpr line of each curve (the paper's Fig. 7)
  fig6.png      T against kpr for one face count (the paper's Fig. 6)
  doubling.png  the speed-up T(kpr) / T(2 kpr) of each doubling, per face count
  variants.png  (with --variants) T against kpr for the paper's design and its variants
Also prints the figures as a table (markdown), for docs/paper-reproduction.md.

usage: tools/plot_paper.py SWEEP_CSV --out DIR [--faces 36] [--variants VARIANTS_CSV]
"""
import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FACES = "scene.objects.generate.faces"


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def curves(rows, key):
    """{value of key: [(kpr, cycles), ...] sorted by kpr}"""
    out = defaultdict(list)
    for r in rows:
        out[r[key]].append((int(r["kpr"]), int(r["cycles"])))
    return {k: sorted(v) for k, v in out.items()}


def fig7(by_faces, out):
    fig, ax = plt.subplots(figsize=(7, 5))
    for faces in sorted(by_faces, key=int):
        pts = by_faces[faces]
        k = [p[0] for p in pts]
        t = [p[1] / 1e6 for p in pts]
        line, = ax.loglog(k, t, "o-", label=f"C{faces}")
        ax.loglog(k, [t[0] * k[0] / x for x in k], ":", color=line.get_color(), linewidth=1)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("kpr (parallel lanes)")
    ax.set_ylabel("T, million cycles")
    ax.set_title("Tracing time against kpr (dotted: ideal T(1)/kpr)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(title="faces")
    fig.tight_layout()
    fig.savefig(out / "fig7.png", dpi=120)


def fig6(pts, faces, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot([p[0] for p in pts], [p[1] / 1e6 for p in pts], "o-")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("kpr (parallel lanes)")
    ax.set_ylabel("T, million cycles")
    ax.set_title(f"Tracing time against kpr, {faces}-face objects")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fig6.png", dpi=120)


def doubling(by_faces, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for faces in sorted(by_faces, key=int):
        pts = dict(by_faces[faces])
        ks = [k for k in sorted(pts) if 2 * k in pts]
        ax.plot([2 * k for k in ks], [pts[k] / pts[2 * k] for k in ks], "o-", label=f"C{faces}")
    ax.axhline(2.0, color="grey", linestyle="--", linewidth=1, label="ideal 2x")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("kpr after doubling")
    ax.set_ylabel("speed-up T(kpr/2) / T(kpr)")
    ax.set_title("What each doubling of kpr buys")
    ax.set_ylim(0.9, 2.1)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "doubling.png", dpi=120)


def variants(rows, out):
    keys = ["cr.timing", "cross.comparator", "cross.distribution_width"]
    groups = defaultdict(list)
    for r in rows:
        groups[tuple(r[k] for k in keys)].append((int(r["kpr"]), int(r["cycles"])))
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, pts in sorted(groups.items()):
        pts.sort()
        label = f"CR {name[0]}, comparator {name[1]}, width {name[2]}"
        ax.loglog([p[0] for p in pts], [p[1] / 1e6 for p in pts], "o-", label=label, markersize=3)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("kpr (parallel lanes)")
    ax.set_ylabel("T, million cycles")
    ax.set_title("36-face objects: the paper's design and its variants")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "variants.png", dpi=120)
    return groups


def table(by_faces):
    ks = sorted({k for pts in by_faces.values() for k, _ in pts})
    faces = sorted(by_faces, key=int)
    lines = ["| kpr | " + " | ".join(f"C{f} T (Mcycles) | x" for f in faces) + " |",
             "|---|" + "---|---|" * len(faces)]
    for k in ks:
        cells = []
        for f in faces:
            pts = dict(by_faces[f])
            t = pts.get(k)
            prev = pts.get(k // 2) if k > 1 else None
            cells.append(f"{t / 1e6:.3f}" if t else "")
            cells.append(f"{prev / t:.2f}" if t and prev else "")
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
    rows = read(a.sweep_csv)
    if not rows or FACES not in rows[0]:
        sys.exit(f"error: {a.sweep_csv}: expected a sweep over {FACES} and kpr")
    by_faces = curves(rows, FACES)
    fig7(by_faces, out)
    if a.faces in by_faces:
        fig6(by_faces[a.faces], a.faces, out)
    doubling(by_faces, out)
    print(table(by_faces))
    if a.variants:
        groups = variants(read(a.variants), out)
        print()
        for name, pts in sorted(groups.items()):
            pts = dict(pts)
            print(f"{name}: " + ", ".join(f"kpr {k}: {pts[k] / 1e6:.3f}" for k in sorted(pts)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
