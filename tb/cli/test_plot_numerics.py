"""tools/plot_numerics.py: the styling of points on stored records (a marker per record format,
another colour, a label naming the datapath), the `records` column of its table, and the command
on a small sweep.csv."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import plot_numerics  # noqa: E402

HEAD = ("point,arith.format,divider.kind,rom.values,memory.geometry,memory.record_format,"
        "cycles_per_ray,t_rel_max,datapath_t_rel_max,hit_disagree_rate,face_disagree_rate,"
        "area_um2,energy_per_ray_pj,wall_seconds\n")
ROWS = [
    "a,fp64,exact,ideal,,,2401,7e-16,7e-16,0,0,14590000,191100,0.6",
    "b,fp16,exact,ideal,,,1267,2.4e-3,2.4e-3,0.0039,0.04,1230000,20000,1.3",
    "c,fp64,exact,ideal,owned,fp16,2401,3e-4,3e-4,0,0.01,14590000,191100,0.7",
    "d,fp32,exact,table,owned,fp16,1771,5e-4,4e-4,0,0.01,3840000,50400,0.7",
    "e,fp64,exact,ideal,owned,bf16,2401,2e-3,2e-3,0.0039,0.1,14590000,191100,0.7",
]


def write(tmp_path):
    path = tmp_path / "sweep.csv"
    path.write_text(HEAD + "\n".join(ROWS) + "\n")
    return path


def test_stored_records_take_their_format_marker_and_colour(tmp_path):
    rows = plot_numerics.mark(plot_numerics.error_rows(write(tmp_path)))
    by_id = {r["point"]: r for r in rows}
    assert by_id["a"]["marker"] == plot_numerics.MARKERS["fp64"]
    assert by_id["b"]["marker"] == plot_numerics.MARKERS["fp16"]
    assert by_id["c"]["marker"] == plot_numerics.RECORD_MARKERS["fp16"]
    assert by_id["e"]["marker"] == plot_numerics.RECORD_MARKERS["bf16"]
    assert by_id["a"]["colour"] != by_id["c"]["colour"]
    assert plot_numerics.records(by_id["a"]) == "fp64"
    assert plot_numerics.label(by_id["a"]) == ""
    assert plot_numerics.label(by_id["c"]) == "fp64 on fp16 records"
    assert plot_numerics.label(by_id["d"]) == ""  # a table-ROM twin: its marker says it
    # Three record markers, all different from the datapath formats' markers.
    assert len(set(plot_numerics.RECORD_MARKERS.values())) == 3
    assert not set(plot_numerics.RECORD_MARKERS.values()) & set(plot_numerics.MARKERS.values())


def test_command_draws_both_figures_and_tables_the_record_format(tmp_path):
    csv = write(tmp_path)
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot_numerics.py"), str(csv),
                        "--out", str(tmp_path / "img")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("error_vs_cycles.png", "error_vs_wall.png"):
        assert (tmp_path / "img" / name).stat().st_size > 1000
    lines = r.stdout.splitlines()
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    assert header[:3] == ["format", "records", "divider"]
    table = {tuple(c.strip() for c in line.strip("|").split("|")[:2]) for line in lines[2:]}
    assert table == {("fp64", "fp64"), ("fp16", "fp64"), ("fp64", "fp16"), ("fp32", "fp16"),
                     ("fp64", "bf16")}
