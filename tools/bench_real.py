#!/usr/bin/env python3
"""The figures of docs/real-scenes.md: imports real models of scenes/real/models.csv with a
camera, runs each on configs/default.yaml as it is, with more lanes (kpr) and with pipelined CR,
and prints one Markdown table row per run from its stats.json.

usage: tools/bench_real.py [--out DIR] [--camera W,H] [NAME ...]   (default: 2CylinderEngine
CesiumMilkTruck spider, 128,96, out/real)
"""
import argparse
import csv
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent
VARIANTS = [("default", []), ("kpr=32", ["--set", "kpr=32"]),
            ("cr.timing=pipelined", ["--set", "cr.timing=pipelined"]),
            ("kpr=32, pipelined", ["--set", "kpr=32", "--set", "cr.timing=pipelined"])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/real")
    ap.add_argument("--camera", default="128,96")
    ap.add_argument("names", nargs="*", default=["2CylinderEngine", "CesiumMilkTruck", "spider"])
    a = ap.parse_args()
    exe = ROOT / "build" / "raycross"
    out = pathlib.Path(a.out)
    models = {r["name"]: r for r in csv.DictReader(open(ROOT / "scenes/real/models.csv"))}
    print("| model | run | cycles per frame | cycles per ray | rays/s at 1 ns | bottleneck "
          "| area (mm^2) | energy per ray (nJ) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in a.names:
        scene = out / (name + ".yaml")
        subprocess.run([exe, "import", models[name]["source"], "--out", scene, "--camera",
                        a.camera, "--report", out / (name + ".json")], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for label, args in VARIANTS:
            run_dir = out / (name + "-" + label.replace(", ", "-").replace("=", "-"))
            subprocess.run([exe, "run", "--config", ROOT / "configs/default.yaml", "--scene",
                            scene, "--out", run_dir] + args, check=True,
                           stdout=subprocess.DEVNULL)
            s = json.load(open(run_dir / "stats.json"))
            print(f"| {name} | {label} | {s['cycles']} | {s['cycles_per_ray']:.0f} "
                  f"| {s['rays_per_second']:.4g} | {', '.join(s['bottleneck']['limiting'])} "
                  f"({100 * s['bottleneck']['utilisation']:.0f}%) "
                  f"| {s['resources']['built']['area_um2'] / 1e6:.2f} "
                  f"| {s['resources']['built']['energy_per_ray_pj'] / 1e3:.1f} "
                  f"| {s['wall_seconds']:.1f} |")


if __name__ == "__main__":
    main()
