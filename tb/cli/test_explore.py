"""`raycross explore`: a search run in two steps, or killed and resumed, ends as the same study as
one run; the spot check fails when the SystemC threads count other cycles; the Pareto set and
the feasibility are those of the trials' own stats; a best point's config reruns it."""
import csv
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import optuna
import pytest

ROOT = Path(__file__).resolve().parents[2]
RAYCROSS = os.environ.get("RAYCROSS_BINARY", str(ROOT / "build" / "raycross"))
AREA_MAX = 2.0e6  # um^2: splits the space's points into feasible and not

SPACE = f"""
config: {ROOT}/configs/default.yaml
scene: {ROOT}/scenes/mixed50.yaml
scene_set: {{camera.width: 4, camera.height: 3}}
set: {{rom.ports: 0, error.rays: all}}
space:
  kpr: {{int: [1, 8]}}
  arith.format: {{choice: [fp64, fp16, bf16]}}
  cr.timing: {{choice: [sequential, pipelined]}}
objectives:
  cycles: min
  resources.built.area_um2: min
constraints:
  resources.built.area_um2: {{max: {AREA_MAX}}}
search: {{sampler: nsga2, population: 4, batch: 2, seed: 7, trials: 8}}
spot_check: 2
"""


def explore(tmp, out, *args, raycross=RAYCROSS, space_text=SPACE, **kw):
    space = tmp / "space.yaml"
    space.write_text(space_text)
    return subprocess.run([raycross, "explore", str(space), "--out", str(out), *args],
                          capture_output=True, text=True, **kw)


def table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def study_of(out):
    study = optuna.load_study(study_name="explore", storage=f"sqlite:///{out / 'study.db'}")
    return [(t.number, t.state, t.params, t.values, t.user_attrs.get("constraints"))
            for t in study.get_trials()]


@pytest.fixture(scope="module")
def one_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("one")
    r = explore(tmp, tmp / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    return tmp / "out"


def test_two_steps_give_the_study_of_one_run(one_run, tmp_path):
    out = tmp_path / "out"
    first = explore(tmp_path, out, "--trials", "4")
    assert first.returncode == 0, first.stdout + first.stderr
    assert len(table(out / "trials.csv")) == 4
    second = explore(tmp_path, out)
    assert second.returncode == 0, second.stdout + second.stderr
    assert "[5/8]" in second.stdout and "[4/8]" not in second.stdout  # resumed, not rerun
    assert study_of(out) == study_of(one_run)
    for name in ("trials.csv", "pareto.csv"):
        assert (out / name).read_text() == (one_run / name).read_text(), name
    assert len(study_of(out)) == 8


def test_tpe_in_two_steps_gives_the_study_of_one_run(tmp_path):
    tpe = SPACE.replace("sampler: nsga2, population: 4,", "sampler: tpe,")
    studies = []
    for steps in (["4", "6"], ["6"]):
        out = tmp_path / f"out{len(steps)}"
        for trials in steps:
            r = explore(tmp_path, out, "--trials", trials, space_text=tpe)
            assert r.returncode == 0, r.stdout + r.stderr
        studies.append(study_of(out))
    assert len(studies[0]) == 6 and studies[0] == studies[1]


def test_killed_search_resumes_to_the_study_of_one_run(one_run, tmp_path):
    out = tmp_path / "out"
    space = tmp_path / "space.yaml"
    space.write_text(SPACE)
    proc = subprocess.Popen([RAYCROSS, "explore", str(space), "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    # Killed while the second batch runs: trials 0 and 1 told, 2 and 3 asked and running.
    deadline = time.monotonic() + 300
    while not (out / "trials" / "0003" / "log.txt").exists():
        assert proc.poll() is None, "the search ended before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    states = [t[1] for t in study_of(out)]
    assert optuna.trial.TrialState.RUNNING in states  # the kill left trials behind
    r = explore(tmp_path, out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert study_of(out) == study_of(one_run)
    assert (out / "trials.csv").read_text() == (one_run / "trials.csv").read_text()


def pareto_by_hand(rows):
    """Feasible trials that no feasible trial beats in (cycles, area), both minimised."""
    ok = [r for r in rows if r["state"] == "complete"
          and float(r["resources.built.area_um2"]) <= AREA_MAX]
    key = lambda r: (float(r["cycles"]), float(r["resources.built.area_um2"]))  # noqa: E731
    return [r["trial"] for r in ok
            if not any(key(o)[0] <= key(r)[0] and key(o)[1] <= key(r)[1] and key(o) != key(r)
                       for o in ok)]


def test_outputs_follow_the_trials_stats(one_run):
    rows = table(one_run / "trials.csv")
    assert len(rows) == 8
    for r in rows:
        stats = json.loads((one_run / "trials" / f"{int(r['trial']):04d}" / "stats.json")
                           .read_text())
        assert r["kpr"] == str(stats["config"]["kpr"])
        assert r["arith.format"] == stats["config"]["arith"]["format"]
        assert float(r["cycles"]) == stats["cycles"]
        area = stats["resources"]["built"]["area_um2"]
        assert float(r["resources.built.area_um2"]) == area
        assert r["feasible"] == ("1" if area <= AREA_MAX else "0")
        assert stats["engine"] == "fast" and r["sim_engine"] == "fast"
        assert r["sim_cycles"] == str(stats["cycles"])
    assert {r["feasible"] for r in rows} == {"0", "1"}, "the constraint should split the trials"
    assert [r["trial"] for r in table(one_run / "pareto.csv")] == pareto_by_hand(rows)
    assert (one_run / "pareto.png").read_bytes()[:4] == b"\x89PNG"
    checked = table(one_run / "spot_check.csv")
    assert 1 <= len(checked) <= 2
    assert all(c["verdict"] == "ok" and c["fast_cycles"] == c["threads_cycles"] for c in checked)


def test_best_config_reruns_its_trial(one_run, tmp_path):
    rows = {r["trial"]: r for r in table(one_run / "trials.csv")}
    config = one_run / "best" / "cycles.yaml"
    header = config.read_text().splitlines()[0]
    trial = header.rsplit("trial ", 1)[1]
    feasible = [r for r in rows.values() if r["feasible"] == "1"]
    assert float(rows[trial]["cycles"]) == min(float(r["cycles"]) for r in feasible)
    r = subprocess.run([RAYCROSS, "run", "--config", str(config), "--scene",
                        str(ROOT / "scenes" / "mixed50.yaml"), "--scene-set", "camera.width=4",
                        "--scene-set", "camera.height=3", "--out", str(tmp_path / "best")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rerun = json.loads((tmp_path / "best" / "stats.json").read_text())
    assert str(rerun["cycles"]) == rows[trial]["cycles"]


# Runs raycross, but adds one to the cycles of every run on the SystemC threads: what a fast
# engine that drifted from the model would look like to the spot check.
SKEW = """#!{python}
import json, os, subprocess, sys
args = sys.argv[1:]
status = subprocess.run([{raycross!r}] + args).returncode
if status == 0 and args[0] == "run" and "sim.engine=threads" in args:
    stats = os.path.join(args[args.index("--out") + 1], "stats.json")
    s = json.load(open(stats))
    s["cycles"] += 1
    json.dump(s, open(stats, "w"))
sys.exit(status)
"""


def test_spot_check_fails_when_the_threads_count_other_cycles(one_run, tmp_path):
    out = tmp_path / "out"
    subprocess.run(["cp", "-r", str(one_run), str(out)], check=True)
    subprocess.run(["rm", "-r", str(out / "spot_check")], check=True)
    skew = tmp_path / "skew"
    skew.write_text(SKEW.format(python=sys.executable, raycross=RAYCROSS))
    skew.chmod(0o755)
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "explore.py"),
                        str(out / "space.json"), "--raycross", str(skew)],
                       capture_output=True, text=True)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "spot-checked points differ between the fast engine and the SystemC threads" in r.stderr
    checked = table(out / "spot_check.csv")
    assert checked and all(c["verdict"] == "DIFFERS" for c in checked)
    assert all(int(c["threads_cycles"]) == int(c["fast_cycles"]) + 1 for c in checked)
    assert "trial" in r.stdout and "DIFFERS" in r.stdout
    # The study itself is untouched: no trial ran again.
    assert study_of(out) == study_of(one_run)


def test_another_search_in_the_same_directory_is_refused(one_run, tmp_path):
    out = tmp_path / "out"
    subprocess.run(["cp", "-r", str(one_run), str(out)], check=True)
    space = tmp_path / "other.yaml"
    space.write_text(SPACE.replace("seed: 7", "seed: 8"))
    r = subprocess.run([RAYCROSS, "explore", str(space), "--out", str(out)], capture_output=True,
                       text=True)
    assert r.returncode == 2
    assert r.stderr.startswith(f"error: {out}: holds another search"), r.stderr


def test_a_search_whose_every_trial_fails_fails(tmp_path):
    # The fast engine forced on a traced run: every run refuses it.
    failing = SPACE.replace("set: {rom.ports: 0,",
                            "set: {rom.ports: 0, trace.enabled: true, sim.engine: fast,")
    r = explore(tmp_path, tmp_path / "out", "--trials", "2", space_text=failing)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "FAILED (exit 2: error: " in r.stdout and "sim.engine is fast" in r.stdout
    assert r.stderr.startswith("error: no trial finished"), r.stderr
    assert [t["state"] for t in table(tmp_path / "out" / "trials.csv")] == ["fail", "fail"]


def test_space_file_is_checked_before_anything_runs(tmp_path):
    space = tmp_path / "space.yaml"
    space.write_text(textwrap.dedent(SPACE).replace("[fp64, fp16, bf16]", "[fp64, fp17]"))
    r = subprocess.run([RAYCROSS, "explore", str(space), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    line = SPACE.splitlines().index("  arith.format: {choice: [fp64, fp16, bf16]}") + 1
    assert r.stderr.startswith(f"error: {space}:{line}: space.arith.format: fp17: "), r.stderr
    assert not (tmp_path / "out").exists()
