#!/usr/bin/env python3
"""The search of `raycross explore` (docs/explore.md): Optuna over the space that the command
validated into DIR/space.json. Every trial is a `raycross run` (the fast engine where it
applies) into DIR/trials/<n>/; the study lives in DIR/study.db (SQLite), so a rerun resumes it;
the reported points are spot-checked on the SystemC threads (tools/explore_report.py).

usage: tools/explore.py DIR/space.json --raycross BINARY
(`raycross explore SPACE.yaml --out DIR` writes space.json and runs this.)
"""
import argparse
import json
import sys
import warnings
from pathlib import Path

try:
    import optuna
except ImportError as e:  # the .venv of tools/setup-python.sh has it
    print(f"error: {sys.executable}: cannot import Optuna ({e}); run tools/setup-python.sh",
          file=sys.stderr)
    sys.exit(2)

sys.path.insert(0, str(Path(__file__).resolve().parent))
import explore_report  # noqa: E402
from explore_runs import first_error, lookup, run_args, start_run, value_text  # noqa: E402

STUDY = "explore"
RUNNING = optuna.trial.TrialState.RUNNING
COMPLETE = optuna.trial.TrialState.COMPLETE


def distributions(space):
    out = {}
    for p in space["params"]:
        if p["kind"] == "int":
            out[p["key"]] = optuna.distributions.IntDistribution(
                int(p["low"]), int(p["high"]), step=int(p["step"]), log=p["log"])
        elif p["kind"] == "float":
            out[p["key"]] = optuna.distributions.FloatDistribution(p["low"], p["high"],
                                                                   log=p["log"])
        else:
            out[p["key"]] = optuna.distributions.CategoricalDistribution(p["choices"])
    return out


def sampler(space, seed):
    """A sampler seeded for one trial: the trial's draws depend only on the seed, its number
    and the study so far, so a resumed study repeats an uninterrupted one."""
    s = space["search"]
    if s["sampler"] == "tpe":
        return optuna.samplers.TPESampler(seed=seed)
    return optuna.samplers.NSGAIISampler(population_size=int(s["population"]), seed=seed)


def measure(space, stats):
    """(objective values or a reason they are missing, constraint values: <= 0 is met)."""
    values = []
    for o in space["objectives"]:
        v = lookup(stats, o["key"])
        if v is None:
            return None, f"objective {o['key']} is not a number in stats.json", []
        values.append(float(v))
    violations = []
    for c in space["constraints"]:
        v = lookup(stats, c["key"])
        if v is None:  # a constraint that cannot be checked is not met
            violations.append(1.0)
            continue
        amount = 0.0
        if c["max"] is not None:
            amount = max(amount, v - c["max"])
        if c["min"] is not None:
            amount = max(amount, c["min"] - v)
        violations.append(amount)
    return values, None, violations


def run_batch(study, space, raycross, out, trials, total):
    """Runs the trials (all asked, none told) at once; tells them in number order."""
    dists = distributions(space)
    started = []
    for t in trials:
        settings = space["fixed"] + [[k, value_text(t.params[k])] for k in dists]
        d = out / "trials" / f"{t.number:04d}"
        (d / "stats.json").unlink(missing_ok=True)  # from a run a kill interrupted
        started.append((t, settings, d) + start_run(run_args(space, raycross, settings, d), d))
    for t, settings, d, proc, log in started:
        status = proc.wait()
        log.close()
        trial = optuna.trial.Trial(study, t._trial_id)  # asked here or by a run a kill ended
        label = " ".join(f"{k}={v}" for k, v in settings[len(space["fixed"]):])
        values, reason, violations = None, None, []
        if status != 0:
            reason = f"exit {status}: {first_error(d)}"
        else:
            stats = json.loads((d / "stats.json").read_text())
            trial.set_user_attr("engine", stats.get("engine"))
            trial.set_user_attr("cycles", stats.get("cycles"))
            values, reason, violations = measure(space, stats)
        if values is None:
            trial.set_user_attr("error", reason)
            study.tell(t.number, state=optuna.trial.TrialState.FAIL)
            print(f"[{t.number + 1}/{total}] {label}: FAILED ({reason})", flush=True)
            continue
        # The sampler's (constrained domination) and the report's copy.
        for c, v in zip(space["constraints"], violations):
            trial.set_constraint(c["key"], v)
        trial.set_user_attr("constraints", violations)
        study.tell(t.number, values)
        shown = ", ".join(f"{o['key']} {v:.4g}" for o, v in zip(space["objectives"], values))
        ok = "" if all(v <= 0 for v in violations) else " (misses a constraint)"
        print(f"[{t.number + 1}/{total}] {label}: {shown}{ok}", flush=True)


def search(space, out, raycross):
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    # A trial a kill interrupted sets its constraints again, to the same values.
    warnings.filterwarnings("ignore", message="The constraint value is ignored")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    s = space["search"]
    batch = int(s["batch"])
    # Whole batches only, so that a search run in steps asks its trials as one run does.
    total = -(-int(s["trials"]) // batch) * batch
    if total != int(s["trials"]):
        print(f"search.trials {s['trials']} rounded up to {total}, whole batches of {batch}")
    seed = int(s["seed"])
    study = optuna.create_study(
        storage=f"sqlite:///{out / 'study.db'}", study_name=STUDY, load_if_exists=True,
        sampler=sampler(space, seed),
        directions=["maximize" if o["sense"] == "max" else "minimize"
                    for o in space["objectives"]])
    dists = distributions(space)
    while True:
        trials = study.get_trials(deepcopy=False)
        running = [t for t in trials if t.state == RUNNING]  # left by a kill: run again
        if not running and len(trials) >= total:
            break
        first = min(t.number for t in running) if running else len(trials)
        batch_end = min(first // batch * batch + batch, total)
        for number in range(len(trials), batch_end):
            study.sampler = sampler(space, seed + number)
            study.ask(dists)
        study.sampler = sampler(space, seed)  # tells do not draw: any seed does
        todo = [t for t in study.get_trials(deepcopy=False, states=(RUNNING,))]
        run_batch(study, space, raycross, out, sorted(todo, key=lambda t: t.number), total)
    return study


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("space_json")
    ap.add_argument("--raycross", required=True, help="the raycross executable")
    a = ap.parse_args()
    space_path = Path(a.space_json)
    space = json.loads(space_path.read_text())
    out = space_path.parent
    study = search(space, out, a.raycross)
    return explore_report.report(study, space, out, a.raycross)


if __name__ == "__main__":
    sys.exit(main())
