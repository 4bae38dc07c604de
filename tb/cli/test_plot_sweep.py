"""tools/plot_sweep.py: the Pareto front against a table worked out by hand, the objectives'
syntax, the command line (PNG, front as CSV, errors) and stats: columns."""
import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import plot_sweep  # noqa: E402

# point, area_um2, rays_per_second. By hand, with area minimised and rays per second maximised:
#   a (1, 10)  nothing has less area and more rays/s, and g equals it: on the front
#   b (2, 30)  only a and g have less area, with fewer rays/s: on the front
#   c (2, 20)  b has the same area and more rays/s: dominated
#   d (3, 25)  b has less area and more rays/s: dominated
#   e (4, 40)  the most rays/s, and f has as many with more area: on the front
#   f (5, 40)  e: dominated
#   g (1, 10)  a's twin: neither beats the other, both on the front
#   h (-, 50)  no area: on no front
TABLE = """point,area_um2,rays_per_second
a,1,10
b,2,30
c,2,20
d,3,25
e,4,40
f,5,40
g,1,10
h,,50
"""


def rows():
    return list(csv.DictReader(io.StringIO(TABLE)))


def front_ids(objectives):
    return [r["point"] for r in plot_sweep.pareto(rows(), objectives)]


def test_front_area_min_rate_max_is_the_hand_worked_one():
    assert front_ids([("area_um2", "min"), ("rays_per_second", "max")]) == ["a", "b", "e", "g"]


def test_every_sense_pair():
    # Both minimised: a and g (1, 10) beat everything else in both.
    assert front_ids([("area_um2", "min"), ("rays_per_second", "min")]) == ["a", "g"]
    # Both maximised: f (5, 40) has the most area and the most rays/s (tied with e, more area).
    assert front_ids([("area_um2", "max"), ("rays_per_second", "max")]) == ["f"]
    # Area maximised, rays/s minimised: q is beaten by a point with at least its area and at
    # most its rays/s (better in one). b (2, 30) by c (2, 20), e (4, 40) by f (5, 40); a, c, d,
    # f and g by none.
    assert front_ids([("area_um2", "max"), ("rays_per_second", "min")]) == ["a", "c", "d", "f",
                                                                             "g"]


def test_dominates_needs_one_strict_improvement():
    assert plot_sweep.dominates([1, 10], [2, 10], ["min", "min"])
    assert not plot_sweep.dominates([1, 10], [1, 10], ["min", "min"])
    assert not plot_sweep.dominates([1, 10], [2, 5], ["min", "min"])
    assert plot_sweep.dominates([1, 10], [2, 5], ["min", "max"])


def test_three_objectives():
    # Most and fewest rays/s at once: only a point with the same rays/s and less area beats
    # another, so f (5, 40) alone is beaten, by e (4, 40).
    objectives = [("area_um2", "min"), ("rays_per_second", "max"), ("rays_per_second", "min")]
    assert front_ids(objectives) == ["a", "b", "c", "d", "e", "g"]


def test_objectives_say_min_or_max():
    assert plot_sweep.parse_objectives("area_um2:min,rays_per_second:max") == [
        ("area_um2", "min"), ("rays_per_second", "max")]
    for bad in ["area_um2,rays_per_second", "area_um2:least,rays_per_second:max",
                "area_um2:min", ":min,x:max"]:
        with pytest.raises(plot_sweep.PlotError, match="--pareto"):
            plot_sweep.parse_objectives(bad)


def run(tmp_path, *args):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "plot_sweep.py"), *args],
                          cwd=tmp_path, capture_output=True, text=True)


def png_size(path):
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_command_writes_the_png_and_prints_the_front(tmp_path):
    (tmp_path / "sweep.csv").write_text(TABLE)
    r = run(tmp_path, "sweep.csv", "--x", "area_um2", "--y", "rays_per_second", "--log",
            "--pareto", "area_um2:min,rays_per_second:max", "--out", "front.png")
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "front.png") == (840, 600)
    printed = list(csv.DictReader(io.StringIO(r.stdout)))
    assert [p["point"] for p in printed] == ["a", "b", "e", "g"]
    assert printed[1] == {"point": "b", "area_um2": "2", "rays_per_second": "30"}


def test_series_and_a_front_of_other_columns(tmp_path):
    text = "point,kpr,faces,cycles,area_um2\n" + "".join(
        f"p{k}{f},{k},{f},{1000 * f // k},{k * 10}\n" for k in (1, 2, 4) for f in (4, 12))
    (tmp_path / "sweep.csv").write_text(text)
    r = run(tmp_path, "sweep.csv", "--x", "kpr", "--y", "cycles", "--series", "faces",
            "--pareto", "cycles:min,area_um2:min", "--out", "kpr.png")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "kpr.png").stat().st_size > 0
    # (cycles, area): p14 (4000, 10), p24 (2000, 20), p44 (1000, 40) trade one for the other;
    # each 12-face point has its kpr's area and more cycles than the 4-face one.
    assert [p["point"] for p in csv.DictReader(io.StringIO(r.stdout))] == ["p14", "p24", "p44"]
    scatter = run(tmp_path, "sweep.csv", "--x", "kpr", "--y", "cycles", "--series", "faces",
                  "--scatter", "--logy", "--out", "scatter.png")
    assert scatter.returncode == 0, scatter.stderr
    assert png_size(tmp_path / "scatter.png") == (840, 600)


def test_stats_columns_come_from_the_points(tmp_path):
    (tmp_path / "sweep.csv").write_text("point,kpr\nx1,1\nx2,2\n")
    for pid, bits in (("x1", 100), ("x2", 300)):
        (tmp_path / "points" / pid).mkdir(parents=True)
        (tmp_path / "points" / pid / "stats.json").write_text(
            json.dumps({"resources": {"full": {"rom_bits": bits}}}))
    rows = plot_sweep.read_rows(tmp_path / "sweep.csv")
    assert [plot_sweep.number(r, "stats:resources.full.rom_bits") for r in rows] == [100, 300]
    r = run(tmp_path, "sweep.csv", "--x", "kpr", "--y", "stats:resources.full.rom_bits",
            "--out", "bits.png")
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args, message", [
    (["--x", "area_um2", "--y", "nope"], "error: sweep.csv: no column 'nope'"),
    (["--x", "area_um2", "--y", "rays_per_second", "--pareto", "area_um2,rays_per_second"],
     "error: --pareto area_um2,rays_per_second: write each objective as COLUMN:min or "
     "COLUMN:max"),
    (["--x", "point", "--y", "area_um2"], "error: point: 'a' is not a number (point a)"),
])
def test_bad_input_is_an_error(tmp_path, args, message):
    (tmp_path / "sweep.csv").write_text(TABLE)
    r = run(tmp_path, "sweep.csv", *args, "--out", "x.png")
    assert r.returncode == 2
    assert r.stderr.startswith(message), r.stderr
    assert not (tmp_path / "x.png").exists()


def test_missing_file_is_an_error(tmp_path):
    r = run(tmp_path, "none.csv", "--x", "a", "--y", "b", "--out", "x.png")
    assert r.returncode == 2
    assert r.stderr.startswith("error: none.csv: cannot read"), r.stderr
