"""What `raycross explore` reports (docs/explore.md): trials.csv, the Pareto set (pareto.csv and
pareto.png, drawn by tools/plot_sweep.py), the best point per objective as a configuration ready
to run (best/<objective>.yaml), and the spot check of the reported points on the SystemC
threads (spot_check.csv), which fails the search when a cycle count differs."""
import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import optuna
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import explore_runs as runs  # noqa: E402
import plot_sweep  # noqa: E402

COMPLETE = optuna.trial.TrialState.COMPLETE


def rows_of(study, space):
    """One row per trial (text, as trials.csv holds it), in trial order."""
    rows = []
    for t in study.get_trials(deepcopy=False):
        r = {"trial": str(t.number), "state": t.state.name.lower()}
        for p in space["params"]:
            r[p["key"]] = runs.value_text(t.params[p["key"]]) if p["key"] in t.params else ""
        stats = None
        d = trial_dir(Path(space["__out__"]), t.number)
        if t.state == COMPLETE:
            stats = json.loads((d / "stats.json").read_text())
        for o in space["objectives"]:
            r[o["key"]] = repr(runs.lookup(stats, o["key"])) if stats else ""
        for c in space["constraints"]:
            v = runs.lookup(stats, c["key"]) if stats else None
            r[f"constraint:{c['key']}"] = "" if v is None else repr(v)
        met = t.state == COMPLETE and all(v <= 0 for v in runs.constraints_of(t))
        r["feasible"] = "1" if met else "0"
        # sim_: not stats.json keys, so that no objective's column has their names.
        r["sim_engine"] = str(t.user_attrs.get("engine") or "")
        r["sim_cycles"] = str(t.user_attrs.get("cycles") or "")
        r["error"] = t.user_attrs.get("error", "")
        r["__dir__"] = d
        rows.append(r)
    return rows


def trial_dir(out, number):
    return out / "trials" / f"{number:04d}"


def write_csv(path, rows):
    columns = [k for k in rows[0] if not k.startswith("__")] if rows else ["trial"]
    tmp = path.with_name(path.name + ".partial")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([r.get(c, "") for c in columns])
    tmp.replace(path)


def best_points(space, front):
    """{objective key: the row of the front best in it}: of the feasible trials best in it, one
    the others do not beat in another objective; the lowest trial on a tie."""
    out = {}
    for o in space["objectives"]:
        sign = -1.0 if o["sense"] == "max" else 1.0
        ranked = sorted(front, key=lambda r: (sign * float(r[o["key"]]), int(r["trial"])))
        if ranked:
            out[o["key"]] = ranked[0]
    return out


class ConfigLoader(yaml.SafeLoader):
    """YAML as raycross reads it: 1e-3 is a number, and only true and false are booleans."""


ConfigLoader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
ConfigLoader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|false)$"),
                                   list("tf"))
ConfigLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"), list("-+0123456789."))


def setting_value(text):
    return yaml.load(text, Loader=ConfigLoader)


def write_best(space, out, key, row):
    """best/<key>.yaml: the configuration file with the trial's keys written into it (comments
    are not kept): `raycross run --config` on it runs the trial again."""
    config = yaml.load(Path(space["config"]).read_text(), Loader=ConfigLoader) or {}
    settings = space["fixed"] + [[p["key"], row[p["key"]]] for p in space["params"]]
    if not any(k == "sim.engine" for k, _ in settings):
        settings.append(["sim.engine", "auto"])
    for k, v in settings:
        if k.startswith("scene."):
            continue
        node = config
        *parents, leaf = k.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = setting_value(v)
    scene_sets = "".join(f" --scene-set {k[len('scene.'):]}={v}" for k, v in settings
                         if k.startswith("scene."))
    path = out / "best" / f"{key}.yaml"
    path.parent.mkdir(exist_ok=True)
    point = " ".join(f"{p['key']}={row[p['key']]}" for p in space["params"])
    header = (f"# raycross explore {space['space_file']}: the best {key} ({row[key]}) meeting "
              f"the constraints, trial {row['trial']}\n# {point}\n"
              f"# {space['config']} with these keys; to run it:\n"
              f"# raycross run --config {path} --scene {space['scene']}{scene_sets} --out DIR\n")
    tmp = path.with_name(path.name + ".partial")
    tmp.write_text(header + yaml.safe_dump(config, sort_keys=False, default_flow_style=None))
    tmp.replace(path)
    return path


def spot_sample(space, best, front):
    """The reported points to rerun: the best per objective, then the front evenly spaced; only
    those the fast engine ran (the others ran on the threads already)."""
    order = list(best.values())
    n = len(front)
    wanted = int(space["spot_check"])
    if n:
        step = max(1, n // max(1, wanted))
        order += [front[i] for i in range(0, n, step)]
    seen, sample = set(), []
    for r in order:
        if r["trial"] not in seen and r["sim_engine"] == "fast":
            seen.add(r["trial"])
            sample.append(r)
    return sorted(sample[:wanted], key=lambda r: int(r["trial"]))


def spot_check(space, out, raycross, sample):
    """Each sampled trial again on the threads: its cycles and results.csv must not change."""
    rows, started = [], []
    for r in sample:
        d = out / "spot_check" / f"{int(r['trial']):04d}"
        settings = space["fixed"] + [[p["key"], r[p["key"]]] for p in space["params"]]
        args = runs.run_args(space, raycross, settings, d) + ["--set", "sim.engine=threads"]
        if (d / "stats.json").exists():
            started.append((r, d, None, None))
        else:
            started.append((r, d) + runs.start_run(args, d))
    failed = 0
    for r, d, proc, log in started:
        if proc is not None:
            status = proc.wait()
            log.close()
            if status != 0:
                failed += 1
                rows.append({"trial": r["trial"], "fast_cycles": r["sim_cycles"],
                             "threads_cycles": "",
                             "results": "", "verdict": f"FAILED: {runs.first_error(d)}"})
                continue
        threads = json.loads((d / "stats.json").read_text())
        same = subprocess.run([raycross, "diff", str(r["__dir__"]), str(d)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
        ok = str(threads["cycles"]) == r["sim_cycles"] and same == 0
        failed += 0 if ok else 1
        rows.append({"trial": r["trial"], "fast_cycles": r["sim_cycles"],
                     "threads_cycles": str(threads["cycles"]),
                     "results": "identical" if same == 0 else "differ",
                     "verdict": "ok" if ok else "DIFFERS"})
    write_csv(out / "spot_check.csv", rows)
    return rows, failed


def plot_front(space, out, rows, objectives):
    """pareto.png: the first two objectives (one: against the trial), the front ringed."""
    done = [r for r in rows if r["state"] == "complete"]
    if not done:
        return None
    x, y = (objectives[0][0], objectives[1][0]) if len(objectives) > 1 else ("trial",
                                                                               objectives[0][0])

    def spread(column):
        v = [float(r[column]) for r in done]
        return min(v) > 0 and max(v) / min(v) > 100

    def bounds(ax):
        """The constraints on the plotted objectives, dashed."""
        for c in space["constraints"]:
            for side in ("min", "max"):
                if c[side] is None or c["key"] not in (x, y):
                    continue
                line = ax.axvline if c["key"] == x else ax.axhline
                line(c[side], color="0.4", linestyle="--", linewidth=1,
                     label=f"{c['key']} {'>=' if side == 'min' else '<='} {c[side]:g}")

    path = out / "pareto.png"
    plot_sweep.plot(done, path, x, y, scatter=True, logx=spread(x), logy=spread(y), extra=bounds,
                    color_by=("feasible", {"1": "C0"}, "0.6"), fill_by=("feasible", {"1": True}),
                    front=[o for o in objectives if o[0] in (x, y)] if len(objectives) > 1 else
                    [("trial", "min"), objectives[0]], front_filter=lambda r: r["feasible"] == "1",
                    front_line="-",
                    front_style={"color": "C3", "linewidth": 1.0, "label": "Pareto front"},
                    legend=True, legend_fontsize=8, grid="both",
                    proxies=[{"color": "C0", "label": "meets the constraints"},
                             {"facecolors": "none", "edgecolors": "0.6",
                              "label": "misses a constraint"}],
                    title=f"raycross explore {Path(space['space_file']).name}: "
                          f"{len(done)} trials")
    return path


def report(study, space, out, raycross):
    space = dict(space, __out__=str(out))
    rows = rows_of(study, space)
    write_csv(out / "trials.csv", rows)
    objectives = [(o["key"], o["sense"]) for o in space["objectives"]]
    feasible = [r for r in rows if r["feasible"] == "1"]
    front = plot_sweep.pareto(feasible, objectives) if feasible else []
    write_csv(out / "pareto.csv", front)
    png = plot_front(space, out, rows, objectives)
    best = best_points(space, front)
    configs = {k: write_best(space, out, k, r) for k, r in best.items()}
    sample = spot_sample(space, best, front)
    checked, failed = spot_check(space, out, raycross, sample)

    states = [r["state"] for r in rows]
    print(f"raycross explore: {len(rows)} trials ({states.count('complete')} complete, "
          f"{states.count('fail')} failed), {len(feasible)} meet the constraints; the Pareto "
          f"set has {len(front)}")
    for key, r in best.items():
        params = " ".join(f"{p['key']}={r[p['key']]}" for p in space["params"])
        print(f"  best {key}: {float(r[key]):.6g} (trial {r['trial']}: {params})")
        print(f"    {configs[key]}")
    if not best:
        print("  no trial meets the constraints")
    for c in checked:
        print(f"  spot check, trial {c['trial']} on the threads: cycles {c['threads_cycles']} "
              f"(fast {c['fast_cycles']}), results {c['results']}: {c['verdict']}")
    print(f"  wrote {out / 'trials.csv'}, {out / 'pareto.csv'}"
          + (f", {png}" if png else "") + f", {out / 'spot_check.csv'}")
    if not states.count("complete"):
        print(f"error: no trial finished (their errors: {out / 'trials.csv'})", file=sys.stderr)
        return 3
    if failed:
        print(f"error: {failed} of {len(checked)} spot-checked points differ between the fast "
              f"engine and the SystemC threads (see {out / 'spot_check.csv'})", file=sys.stderr)
        return 3
    return 0
