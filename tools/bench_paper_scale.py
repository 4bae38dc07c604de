#!/usr/bin/env python3
"""Paper-scale benchmark: one ray against 5 million 36-face objects under configs/paper.yaml.

Prints, each as the median of --repeat runs measured in the same processes:
  - per kpr (1, 64, 512): the model's simulation time and the kernel-free reference's time on
    the same scene in the same run, their ratio, and objects per second;
  - the time to load a 5,000,000-row object table (written once by `raycross scene`) and the
    peak resident memory of a whole run on it.
usage: tools/bench_paper_scale.py [--repeat 3] [--objects 5000000] [--threads]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "build/raycross"
CONFIG = ROOT / "configs/paper.yaml"
SCENE = ROOT / "scenes/paper/fig7.yaml"


def run(args, out_dir):
    """Runs raycross, returns (stats.json, peak RSS in MiB) of that process."""
    proc = subprocess.Popen([str(BIN)] + args + ["--out", str(out_dir)], stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    if status != 0:
        sys.exit(f"raycross {' '.join(args)} failed ({status})")
    return json.loads((Path(out_dir) / "stats.json").read_text()), usage.ru_maxrss / 1024.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--objects", type=int, default=5_000_000)
    ap.add_argument("--threads", action="store_true", help="also time the thread engine once at kpr 64")
    a = ap.parse_args()
    count = f"objects.generate.count={a.objects}"
    print(f"machine: {os.cpu_count()} cores; {a.objects} objects of 36 faces, 1 ray, "
          f"configs/paper.yaml, median of {a.repeat}")
    print(f"{'kpr':>5} {'cycles':>12} {'model s':>9} {'reference s':>12} {'ratio':>6} {'Mobj/s':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        for kpr in (1, 64, 512):
            sims, refs, stats = [], [], None
            for i in range(a.repeat):
                stats, _ = run(["run", "--config", str(CONFIG), "--scene", str(SCENE), "--scene-set",
                                count, "--set", f"kpr={kpr}"], Path(tmp) / f"k{kpr}_{i}")
                sims.append(stats["simulation_seconds"])
                refs.append(stats["reference_seconds"])
            sim, ref = statistics.median(sims), statistics.median(refs)
            ratios = statistics.median(s / r for s, r in zip(sims, refs))
            print(f"{kpr:>5} {stats['cycles']:>12} {sim:>9.3f} {ref:>12.3f} {ratios:>6.2f} "
                  f"{a.objects / sim / 1e6:>7.2f}   engine {stats['engine']}")
        if a.threads:
            stats, _ = run(["run", "--config", str(CONFIG), "--scene", str(SCENE), "--scene-set", count,
                            "--set", "kpr=64", "--set", "sim.engine=threads"], Path(tmp) / "threads")
            print(f"   64 {stats['cycles']:>12} {stats['simulation_seconds']:>9.3f} "
                  f"{stats['reference_seconds']:>12.3f} "
                  f"{stats['simulation_seconds'] / stats['reference_seconds']:>6.2f}   engine threads")

        table = Path(tmp) / "table" / "fig7.csv"
        subprocess.run([str(BIN), "scene", "--scene", str(SCENE), "--scene-set", count, "--out",
                        str(table)], check=True, stdout=subprocess.DEVNULL)
        loads, peaks = [], []
        for i in range(a.repeat):
            stats, peak = run(["run", "--config", str(CONFIG), "--scene", str(table.with_suffix(".yaml")),
                               "--set", "kpr=64"], Path(tmp) / f"t{i}")
            loads.append(stats["scene_load_seconds"])
            peaks.append(peak)
        size = table.stat().st_size / 2**20
        print(f"object table: {a.objects} rows ({size:.0f} MiB) loaded in "
              f"{statistics.median(loads):.2f} s; peak resident memory of the run "
              f"{statistics.median(peaks):.0f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
