#!/usr/bin/env python3
"""Simulator speed on one scene: runs `raycross run` several times and prints the median
simulation wall time, per ray-object pair and per object, with the cycles simulated.

usage: tools/bench_scene.py [--config C] [--scene S] [--repeat N] [--set key=value ...]
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "configs/default.yaml"))
    ap.add_argument("--scene", default=str(ROOT / "scenes/mixed50.yaml"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--binary", default=str(ROOT / "build/raycross"))
    a = ap.parse_args()
    sims, walls, stats = [], [], None
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(a.repeat):
            cmd = [a.binary, "run", "--config", a.config, "--scene", a.scene, "--out", f"{tmp}/{i}"]
            for o in a.overrides:
                cmd += ["--set", o]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            stats = json.loads(Path(f"{tmp}/{i}/stats.json").read_text())
            sims.append(stats["simulation_seconds"])
            walls.append(stats["wall_seconds"])
    pairs = stats["rays"] * stats["objects"]
    sim = statistics.median(sims)
    print(f"scene {a.scene}  config {a.config}  overrides {a.overrides or '-'}")
    print(f"  rays {stats['rays']}, objects {stats['objects']}, kpr {stats['kpr']}, "
          f"cycles {stats['cycles']}")
    print(f"  median of {a.repeat}: simulation {sim:.4f} s, whole run {statistics.median(walls):.4f} s")
    print(f"  {1e6 * sim / pairs:.3f} us per ray-object pair, "
          f"{pairs / sim / 1e6:.3f} M pairs/s, {stats['cycles'] / sim / 1e6:.1f} M cycles/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
