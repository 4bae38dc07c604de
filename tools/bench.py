#!/usr/bin/env python3
"""The speed benchmark: raycross against a plain C++ program doing the same job, side by side.

One ray against --objects objects of a 36-face prototype read from an object table (written once
by `raycross scene` from scenes/paper/fig7.yaml), kpr 64. For the plain program
(build/raycross_plain, tools/bench/plain_nearest_hit.cpp) and for raycross under each shipped
config and engine it prints the median of --repeat runs of: the whole process's wall time, the
simulation's time and its cost per object, the whole process's ratio to the plain program (measured
in the same invocation, so on the same machine at the same moment) and the peak resident memory.
The runs go in rounds, each running the plain program and then every configuration once, so
that each median draws on the same stretch of time. Every run's answer is checked against the
plain program's.

With --sweep it also times the paper's Fig. 7 grid (configs/sweeps/paper-fig7.yaml, 2 jobs);
with --real the error check on the imported 2CylinderEngine model (docs/real-scenes.md); with
--memory what records in memory cost the fast engine: the simulation's time with ideal memory
against DDR4 and GDDR6 in both geometries, for 4- and 36-face objects at kpr 1024, where owned
records bind (docs/memory.md).

usage: tools/bench.py [--repeat 3] [--objects 5000000] [--sweep] [--real] [--memory]
                      [--build build]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

RUNS = [  # (label, config, extra --set)
    ("configs/default.yaml", "configs/default.yaml", []),
    ("configs/default.yaml", "configs/default.yaml", ["sim.engine=threads"]),
    ("configs/paper.yaml", "configs/paper.yaml", []),
    ("configs/paper.yaml", "configs/paper.yaml", ["sim.engine=threads"]),
]


def measure(cmd, repeat):
    """Median wall time and median peak RSS of `repeat` runs, each run under wait4."""
    walls, peaks, outs = [], [], []
    for _ in range(repeat):
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        out = proc.stdout.read()
        _, status, usage = os.wait4(proc.pid, 0)
        walls.append(time.monotonic() - start)
        if status != 0:
            sys.exit(f"{' '.join(map(str, cmd))} failed ({status})")
        peaks.append(usage.ru_maxrss / 1024.0)
        outs.append(out)
    return statistics.median(walls), statistics.median(peaks), outs


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--objects", type=int, default=5_000_000)
    ap.add_argument("--build", default="build")
    ap.add_argument("--sweep", action="store_true", help="also time the Fig. 7 grid")
    ap.add_argument("--real", action="store_true", help="also time the error check on 2CylinderEngine")
    ap.add_argument("--memory", action="store_true",
                    help="also time memory-bound runs against ideal memory (fast engine)")
    a = ap.parse_args()
    build = ROOT / a.build
    raycross, plain = build / "raycross", build / "raycross_plain"
    for b in (raycross, plain):
        if not b.exists():
            sys.exit(f"{b} is missing: build it first (cmake --build {a.build})")
    load = os.getloadavg()[0]
    print(f"machine: {os.cpu_count()} cores, load average {load:.2f} at the start "
          f"({'quiet' if load < 0.5 else 'NOT quiet: figures are not for publishing'})")
    print(f"one ray, {a.objects} objects of 36 faces from an object table, kpr 64, "
          f"median of {a.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        table = Path(tmp) / "table" / "fig7.csv"
        subprocess.run([str(raycross), "scene", "--scene", str(ROOT / "scenes/paper/fig7.yaml"),
                        "--scene-set", f"objects.generate.count={a.objects}", "--out", str(table)],
                       check=True, stdout=subprocess.DEVNULL)
        scene = table.with_suffix(".yaml")
        print(f"object table: {table.stat().st_size / 2**20:.0f} MiB")

        # Rounds: each round runs the plain program and then every configuration once, so that
        # every median draws on the same stretch of time and the machine's drift from one
        # minute to the next falls on all of them alike.
        out_dir = Path(tmp) / "out"
        commands = []
        for label, config, sets in RUNS:
            cmd = [str(raycross), "run", "--config", str(ROOT / config), "--scene", str(scene),
                   "--set", "kpr=64", "--out", str(out_dir)]
            for s in sets:
                cmd += ["--set", s]
            commands.append(cmd)
        plain_walls, plain_peaks, answer = [], [], None
        runs = [{"walls": [], "peaks": [], "sims": [], "loads": [], "refs": [], "engine": None}
                for _ in RUNS]
        for _ in range(a.repeat):
            wall, peak, outs = measure([str(plain), str(scene)], 1)
            plain_walls.append(wall)
            plain_peaks.append(peak)
            answer = outs[0].splitlines()[0].split()
            for (label, _, _), cmd, run in zip(RUNS, commands, runs):
                wall, peak, _ = measure(cmd, 1)
                stats = json.loads((out_dir / "stats.json").read_text())
                run["walls"].append(wall)
                run["peaks"].append(peak)
                run["sims"].append(stats["simulation_seconds"])
                run["loads"].append(stats["scene_load_seconds"])
                run["refs"].append(stats["reference_seconds"])
                run["engine"] = stats["engine"]
                row = (out_dir / "results.csv").read_text().splitlines()[1].split(",")
                got = ["hit", row[2], row[3]] if row[1] == "1" else ["miss"]
                if got != answer[: len(got)]:
                    sys.exit(f"{label}: answer {got} differs from the plain program's {answer}")
        plain_wall = statistics.median(plain_walls)
        print(f"\n{'run':22} {'engine':>8} {'whole s':>8} {'load s':>7} {'sim s':>7} {'ref s':>7} {'us/obj':>7} "
              f"{'ratio':>6} {'RSS MiB':>8}")
        print(f"{'plain C++ program':22} {'':>8} {plain_wall:>8.2f} {'':>7} {'':>7} {'':>7} {'':>7} "
              f"{1.0:>6.2f} {statistics.median(plain_peaks):>8.0f}")
        for (label, _, _), run in zip(RUNS, runs):
            wall, sim = statistics.median(run["walls"]), statistics.median(run["sims"])
            print(f"{label:22} {run['engine']:>8} {wall:>8.2f} {statistics.median(run['loads']):>7.2f} "
                  f"{sim:>7.2f} {statistics.median(run['refs']):>7.2f} {sim / a.objects * 1e6:>7.3f} "
                  f"{wall / plain_wall:>6.2f} {statistics.median(run['peaks']):>8.0f}")

        if a.sweep:
            walls = []
            for i in range(a.repeat):
                wall, _, _ = measure([str(raycross), "sweep", str(ROOT / "configs/sweeps/paper-fig7.yaml"),
                                      "--jobs", "2", "--out", str(Path(tmp) / f"sweep{i}")], 1)
                walls.append(wall)
            print(f"\nFig. 7 grid (55 points, 5,000,000 objects, 2 jobs): "
                  f"{statistics.median(walls):.1f} s")

        if a.real:
            model = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"
            engine_scene = Path(tmp) / "engine.yaml"
            subprocess.run([str(raycross), "import", model, "--out", str(engine_scene),
                            "--camera", "20,20"], check=True, stdout=subprocess.DEVNULL)
            sims, errors, walls = [], [], []
            for i in range(a.repeat):
                out_dir = Path(tmp) / f"real{i}"
                wall, _, _ = measure([str(raycross), "run", "--config", str(ROOT / "configs/default.yaml"),
                                      "--scene", str(engine_scene), "--out", str(out_dir)], 1)
                stats = json.loads((out_dir / "stats.json").read_text())
                sims.append(stats["simulation_seconds"])
                errors.append(stats["error_seconds"])
                walls.append(wall)
            sim, err = statistics.median(sims), statistics.median(errors)
            print(f"\n2CylinderEngine (34 hulls, 400 rays), configs/default.yaml: whole "
                  f"{statistics.median(walls):.2f} s, simulation {sim:.3f} s, error check "
                  f"{err:.3f} s ({err / sim:.2f}x the simulation)")

        if a.memory:
            memory_costs(raycross, Path(tmp), a.objects, a.repeat)
    return 0


MEMORY_RUNS = [  # (label, --set), the first the baseline
    ("ideal memory", ["memory.kind=ideal"]),
    ("DDR4, instanced", ["memory.kind=dram", "memory.preset=ddr4_3200", "memory.geometry=instanced"]),
    ("DDR4, owned", ["memory.kind=dram", "memory.preset=ddr4_3200", "memory.geometry=owned"]),
    ("GDDR6, instanced", ["memory.kind=dram", "memory.preset=gddr6", "memory.geometry=instanced"]),
    ("GDDR6, owned", ["memory.kind=dram", "memory.preset=gddr6", "memory.geometry=owned"]),
]


def memory_costs(raycross, tmp, objects, repeat):
    """The simulation's median time per memory system, runs interleaved so that a change in the
    machine's load falls on all of them alike, and its ratio to ideal memory's."""
    print(f"\nrecords in memory, fast engine: one ray, {objects} objects, configs/paper.yaml, "
          f"kpr 1024, latency 100, 64 in flight, 16 KB buffer, median of {repeat}")
    print(f"{'faces':>5} {'memory':18} {'sim s':>7} {'ratio':>6} {'cycles':>11} {'stall cycles':>12}")
    for faces in (4, 36):
        sims = {label: [] for label, _ in MEMORY_RUNS}
        figures = {}
        for _ in range(repeat):
            for label, sets in MEMORY_RUNS:
                out_dir = tmp / "memory"
                cmd = [str(raycross), "run", "--config", str(ROOT / "configs/paper.yaml"), "--scene",
                       str(ROOT / "scenes/paper/fig7.yaml"), "--scene-set",
                       f"objects.generate.count={objects}", "--scene-set",
                       f"objects.generate.faces={faces}", "--set", "kpr=1024", "--set",
                       "memory.latency=100", "--set", "memory.max_outstanding=64", "--set",
                       "memory.buffer=16384", "--set", "sim.engine=fast", "--out", str(out_dir)]
                for x in sets:
                    cmd += ["--set", x]
                measure(cmd, 1)
                stats = json.loads((out_dir / "stats.json").read_text())
                sims[label].append(stats["simulation_seconds"])
                figures[label] = (stats["cycles"], stats["memory"].get("stall_cycles", 0))
        base = statistics.median(sims[MEMORY_RUNS[0][0]])
        for label, _ in MEMORY_RUNS:
            sim = statistics.median(sims[label])
            print(f"{faces:>5} {label:18} {sim:>7.3f} {sim / base:>6.2f} {figures[label][0]:>11} "
                  f"{figures[label][1]:>12}")


if __name__ == "__main__":
    sys.exit(main())
