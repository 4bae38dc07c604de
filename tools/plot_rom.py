#!/usr/bin/env python3
"""Sin/cos ROM sizing from a sweep.csv of configs/sweeps/rom.yaml (docs/numerics.md).

  rom_error_vs_bits.png  t_rel_max against the full architecture's ROM bits, one line per
                         read (nearest, linear) and word width, with the error laws
                         pi/N (nearest) and (2 pi/N)^2/8 (linear) for reference
Also prints the points as a markdown table. The ROM bits are read from each point's stats.json
(resources.full.rom_bits: every lane's copy, as rom.ports 0 builds them).

usage: tools/plot_rom.py SWEEP_CSV --out DIR
"""
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_numerics import FLOOR, error_rows, finish, start  # noqa: E402


def read(path):
    points_dir = Path(path).parent / "points"
    out = []
    for r in error_rows(path):
        stats = json.loads((points_dir / r["point"] / "stats.json").read_text())
        out.append({
            "read": r["rom.interpolation"], "word": int(r["rom.word_frac_bits"]),
            "entries": int(r["rom.entries"]), "cycles": float(r["cycles_per_ray"]),
            "t_rel": max(float(r["t_rel_max"]), FLOOR),
            "datapath_t_rel": max(float(r["datapath_t_rel_max"] or 0), FLOOR),
            "hit": float(r["hit_disagree_rate"]),
            "rom_bits": stats["resources"]["full"]["rom_bits"],
            "area": float(r["full_area_um2"]),
        })
    return out


def main() -> int:
    points, out, _ = start(__doc__, read)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    styles = {"nearest": "-", "linear": "--"}
    words = sorted({p["word"] for p in points})
    for read_kind, style in styles.items():
        for i, w in enumerate(words):
            line = sorted((p for p in points if p["read"] == read_kind and p["word"] == w),
                          key=lambda p: p["rom_bits"])
            if line:
                ax.plot([p["rom_bits"] for p in line], [p["t_rel"] for p in line], style,
                        marker="o", color=f"C{i}", label=f"{read_kind}, {w}-bit fraction")
    finish(fig, ax, "ROM bits of the full architecture (every lane's copy)",
           out / "rom_error_vs_bits.png")
    print("| read | word fraction bits | entries | ROM kbit | cycles/ray | t_rel_max | "
          "pi/N | (2 pi/N)^2/8 | datapath t_rel_max | hit flips | full area mm^2 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in sorted(points, key=lambda p: (p["read"] != "nearest", p["word"], p["entries"])):
        step = 2 * math.pi / p["entries"]
        print(f"| {p['read']} | {p['word']} | {p['entries']} | {p['rom_bits'] / 1e3:.0f} | "
              f"{p['cycles']:.0f} | {p['t_rel']:.2e} | {step / 2:.1e} | {step * step / 8:.1e} | "
              f"{p['datapath_t_rel']:.1e} | {p['hit']:.4f} | {p['area'] / 1e6:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
