"""Running one point of `raycross explore` (docs/explore.md): its `raycross run` command, its
process and log, and reading its stats.json. Shared by tools/explore.py and explore_report.py."""
import subprocess


def constraints_of(trial):
    """A finished trial's constraint values (<= 0: met); a failed trial meets none."""
    return trial.user_attrs.get("constraints", [1.0])


def value_text(value):
    """A parameter as --set takes it: ints plainly, floats in their shortest exact form."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def run_args(space, raycross, settings, out):
    """`raycross run` of one point: the fixed keys, then the point's."""
    args = [raycross, "run", "--config", space["config"], "--scene", space["scene"],
            "--out", str(out)]
    keys = set()
    for key, value in settings:
        keys.add(key)
        if key.startswith("scene."):
            args += ["--scene-set", f"{key[len('scene.'):]}={value}"]
        else:
            args += ["--set", f"{key}={value}"]
    if "sim.engine" not in keys:
        args += ["--set", "sim.engine=auto"]  # the fast engine wherever it applies
    return args


def start_run(args, out):
    out.mkdir(parents=True, exist_ok=True)
    log = open(out / "log.txt", "w")
    log.write(" ".join(args) + "\n")
    log.flush()
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL), log


def first_error(out):
    try:
        for line in (out / "log.txt").read_text(errors="replace").splitlines()[1:]:
            if line.startswith("error:") or line.startswith("internal error:"):
                return line
    except OSError:
        pass
    return "no error message"


def lookup(stats, dotted):
    v = stats
    for part in dotted.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None
