#!/usr/bin/env python3
"""Sin/cos ROM sizing from a sweep.csv of configs/sweeps/rom.yaml (docs/numerics.md), drawn by
tools/plot_sweep.py.

  rom_error_vs_bits.png  t_rel_max against the full architecture's ROM bits, one line per
                         read (nearest, linear) and word width, with the error laws
                         pi/N (nearest) and (2 pi/N)^2/8 (linear) for reference
Also prints the points as a markdown table. The ROM bits are read from each point's stats.json
(resources.full.rom_bits: every lane's copy, as rom.ports 0 builds them).

usage: tools/plot_rom.py SWEEP_CSV --out DIR
"""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_numerics import ERROR_AXIS, datapath_t_rel, fmt, start, t_rel  # noqa: E402
from plot_sweep import markdown_table, number, plot  # noqa: E402

ROM_BITS = "stats:resources.full.rom_bits"
READ, WORD = "rom.interpolation", "rom.word_frac_bits"


def step(row):
    return 2 * math.pi / int(row["rom.entries"])


def main() -> int:
    rows, out = start(__doc__)
    words = sorted({int(r[WORD]) for r in rows})
    plot(rows, out / "rom_error_vs_bits.png", ROM_BITS, t_rel, series=[READ, WORD],
         sort=lambda k: (k[0] != "nearest", int(k[1])),
         label=lambda k: f"{k[0]}, {k[1]}-bit fraction",
         linestyle_by=(READ, {"nearest": "-", "linear": "--"}),
         color_by=(WORD, {str(w): f"C{i}" for i, w in enumerate(words)}), figsize=(7.5, 5),
         xlabel="ROM bits of the full architecture (every lane's copy)",
         **dict(ERROR_AXIS, scatter=False))
    print(markdown_table(
        sorted(rows, key=lambda r: (r[READ] != "nearest", int(r[WORD]), int(r["rom.entries"]))), [
            ("read", lambda r: r[READ]), ("word fraction bits", lambda r: r[WORD]),
            ("entries", lambda r: r["rom.entries"]), ("ROM kbit", fmt(ROM_BITS, ".0f", 1e3)),
            ("cycles/ray", fmt("cycles_per_ray", ".0f")),
            ("t_rel_max", lambda r: f"{t_rel(r):.2e}"),
            ("pi/N", lambda r: f"{step(r) / 2:.1e}"),
            ("(2 pi/N)^2/8", lambda r: f"{step(r) * step(r) / 8:.1e}"),
            ("datapath t_rel_max", lambda r: f"{datapath_t_rel(r):.1e}"),
            ("hit flips", fmt("hit_disagree_rate", ".4f")),
            ("full area mm^2", fmt("full_area_um2", ".2f", 1e6))]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
