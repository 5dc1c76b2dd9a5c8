"""Comfort maps (railride.frequency.comfort_map): the map is the sweep at every position.

A map evaluates the carbody coordinates once per speed and forms every position from them
(docs/theory/model.md §1: points are linear in the modal coordinates); the sweep evaluates each
point on its own. Both share the plan and the speed tables, so they agree to round-off: 1e-9,
and 1e-6 for the paper form of Wz, which the map forms in single precision (the module notes;
9.5e-8 measured over the 107 × 231 map of benchmarks/bench_map.py).
"""

import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.comfort.predicted import INDICES
from railride.errors import RailrideError
from railride.frequency.comfort_map import comfort_map, map_file_names, map_positions
from railride.frequency.lateral_sweep import LATERAL_QUANTITIES
from railride.frequency.sweep import QUANTITIES, speed_sweep
from railride.model.parameters import PAPER_VEHICLE
from railride.vehicle_file import preset

VERTICAL_QUANTITIES = QUANTITIES + INDICES

SPEEDS = [25.0, 90.0, 160.0, 250.0]     # 25 km/h: a finer plan than the others


@pytest.fixture(scope="module")
def reference():
    s = speed_sweep(PAPER_VEHICLE, SPEEDS, ("B2", "M", "B1", "x=0", "x=9.3", "x=26.4"), indices=INDICES)
    return {q: (s.indices[q] if q in INDICES else getattr(s, q)) for q in VERTICAL_QUANTITIES}


@pytest.mark.parametrize("index", VERTICAL_QUANTITIES)
def test_map_equals_the_sweep_at_named_points_and_positions(index, reference):
    m = comfort_map(PAPER_VEHICLE, SPEEDS, index, positions_m=[0.0, 9.3, 26.4])
    rtol = 1e-6 if index.startswith("wz") else 1e-9
    np.testing.assert_allclose(np.stack([m.point_values[p] for p in ("B2", "M", "B1")], axis=1),
                               reference[index][:, :3], rtol=rtol)
    np.testing.assert_allclose(m.values, reference[index][:, 3:], rtol=rtol)


@pytest.mark.parametrize("index", ["wz_rc_y", "rms_y", "nmv", "nvd"])
def test_a_lateral_map_equals_the_lateral_sweep_at_named_points_and_positions(index):
    """Seven positions (from three, quadratic in x) and the named points against the sweep's own points."""
    coach = preset("paper-lateral")
    xs = [0.0, 3.3, 9.3, 13.2, 17.1, 22.7, 26.4]
    m = comfort_map(coach, SPEEDS[1:], index, positions_m=xs)
    s = speed_sweep(coach, SPEEDS[1:], ["B2", "M", "B1"] + [f"x={x}" for x in xs], indices=[index])
    np.testing.assert_allclose(np.stack([m.point_values[p] for p in ("B2", "M", "B1")], axis=1),
                               s.values(index)[:, :3], rtol=1e-9)
    np.testing.assert_allclose(m.values, s.values(index)[:, 3:], rtol=1e-9)
    assert m.extra["solver"] == "lateral" and index in LATERAL_QUANTITIES


def test_rms_form_of_wz_equals_the_sweep():
    m = comfort_map(PAPER_VEHICLE, SPEEDS, "wz_rc", positions_m=[5.0], points=["M"], method="rms")
    s = speed_sweep(PAPER_VEHICLE, SPEEDS, ["x=5", "M"], method="rms")
    np.testing.assert_allclose(m.values[:, 0], s.wz_rc[:, 0], rtol=1e-9)
    np.testing.assert_allclose(m.point_values["M"], s.wz_rc[:, 1], rtol=1e-9)


def test_worst_positions_cells_and_tables():
    m = comfort_map(PAPER_VEHICLE, [60.0, 200.0], "nmv_z", step_m=0.5)
    assert m.positions_m[0] == 0.0 and m.positions_m[-1] == PAPER_VEHICLE.carbody_length
    i, j = np.unravel_index(np.argmax(m.values), m.values.shape)
    assert m.worst_cell == (m.speeds_kmh[i], m.positions_m[j], m.values[i, j])
    np.testing.assert_array_equal(m.worst_values, m.values.max(axis=1))
    assert np.all(m.values[np.arange(2), np.searchsorted(m.positions_m, m.worst_positions_m)] == m.worst_values)
    frame = m.to_pandas()
    assert list(frame.columns) == ["speed_kmh", "position_m", "nmv_z"] and len(frame) == m.values.size
    da = m.to_xarray()
    assert da.dims == ("speed_kmh", "position_m") and da.attrs["unit"] == "1"
    worst = m.worst_table()
    assert list(worst.columns) == ["speed_kmh", "worst_position_m", "worst_nmv_z", "nmv_z_at_B2", "nmv_z_at_M",
                                   "nmv_z_at_B1"]
    ax = m.plot()
    assert ax.get_xlabel().startswith("position from the rear end") and "N_{MV}" in ax.figure.axes[1].get_ylabel()


def test_positions_every_step_from_end_to_end():
    x = map_positions(PAPER_VEHICLE, 0.25)
    assert x.size == 107 and np.allclose(np.diff(x[:-1]), 0.25) and x[-1] == 26.4
    assert map_positions(PAPER_VEHICLE, 26.4).tolist() == [0.0, 26.4]


@pytest.mark.parametrize("kwargs,needle", [
    ({"index": "n_mv"}, "index"),
    ({"step_m": 0.0}, "step"),
    ({"step_m": 30.0}, "step"),
    ({"positions_m": [27.0]}, "point x"),
    ({"positions_m": []}, "positions"),
    ({"points": ["B3"]}, "point"),
], ids=["index", "zero-step", "long-step", "outside", "empty", "bad-point"])
def test_bad_maps_are_refused(kwargs, needle):
    with pytest.raises(RailrideError, match=needle):
        comfort_map(PAPER_VEHICLE, [100.0], **kwargs)


def test_cli_map_writes_three_files_through_the_manifest(tmp_path, capsys):
    out = tmp_path / "maps"
    args = ["map", "--out", str(out), "--index", "a_w", "--speeds", "100:200:50", "--step", "1"]
    assert run_main(cli, args) == 0
    text = capsys.readouterr().out
    assert "worst" in text and "B1 x = 22.7 m" in text
    files = map_file_names("a_w")
    assert sorted(p.name for p in out.iterdir()) == sorted([*files, "railride-manifest.json"])
    header = (out / files[0]).read_text().splitlines()[0]
    assert header == "speed_kmh,position_m,a_w_m_s2"
    assert (out / files[2]).read_bytes()[:4] == b"\x89PNG"
    assert run_main(cli, args) == 0                                   # railride's own files are replaced
    capsys.readouterr()
    (out / files[1]).write_text("mine")                               # a file railride did not write
    assert run_main(cli, args) == 2
    assert "map_a_w_worst.csv" in capsys.readouterr().err
    assert (out / files[1]).read_text() == "mine"


def test_cli_map_of_a_lateral_index_on_the_default_coach(tmp_path, capsys):
    """``railride map --index wz_rc_y``: the default coach has its lateral set; the CSV is comfort_map's."""
    import pandas as pd

    out = tmp_path / "lat"
    assert run_main(cli, ["map", "--out", str(out), "--index", "wz_rc_y", "--speeds", "120,160", "--step", "2"]) == 0
    assert "wz_rc_y [-] over 15 positions x 2 speeds" in capsys.readouterr().out
    table = pd.read_csv(out / map_file_names("wz_rc_y")[0])
    ref = comfort_map(preset("paper-lateral"), [120.0, 160.0], "wz_rc_y", step_m=2.0)
    np.testing.assert_allclose(table["wz_rc_y"].to_numpy(), ref.to_pandas()["wz_rc_y"].to_numpy(), rtol=1e-12)


@pytest.mark.parametrize("track", ["low", "fra-6"], ids=["low", "fra-6"])
def test_a_lateral_map_names_the_lateral_channels_as_wz_does(tmp_path, capsys, track):
    """``railride map --index wz_rq_y``: stdout and ``--json`` name the lateral channels in the sweep's words
    (``SpeedSweep.extra["lateral_channels"]``, computed independently by the sweep); a vertical map does not."""
    import json

    want = speed_sweep(preset("paper-lateral"), [120.0], ["M"], track=track,
                       indices=["wz_rq_y"]).extra["lateral_channels"]
    assert want.startswith("alignment ") and ", cross-level " in want
    args = ["map", "--index", "wz_rq_y", "--speeds", "120", "--step", "5", "--track", track]
    assert run_main(cli, [*args, "--out", str(tmp_path / "a")]) == 0
    assert f"lateral plane (floor accelerations, g*phi included; {want})" in capsys.readouterr().out.splitlines()
    assert run_main(cli, [*args, "--out", str(tmp_path / "b"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["lateral_channels"] == want
    vertical = comfort_map(preset("paper-lateral"), [120.0], "wz_rq", step_m=5.0)
    assert "lateral_channels" not in vertical.to_dict() and not any("lateral" in x for x in vertical.summary_lines())


@pytest.mark.parametrize("args,needle", [
    (["--index", "foo"], "index"),
    (["--step", "-1"], "step"),
    (["--points", "M,Q"], "point"),
    (["--dpi", "5"], "dpi"),
], ids=["index", "step", "point", "dpi"])
def test_cli_map_bad_values_write_nothing(tmp_path, capsys, args, needle):
    out = tmp_path / "maps"
    assert run_main(cli, ["map", "--out", str(out), "--speeds", "100", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and not out.exists()


def test_cli_map_json_summary(tmp_path, capsys):
    import json

    assert run_main(cli, ["map", "--out", str(tmp_path), "--index", "nmv_z", "--speeds", "120,240", "--step", "2",
                          "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    m = comfort_map(PAPER_VEHICLE, [120.0, 240.0], "nmv_z", step_m=2.0)
    assert data["worst"]["value"] == pytest.approx(m.worst_cell[2], rel=1e-12)
    assert data["worst_per_speed"]["worst_position_m"] == m.worst_positions_m.tolist()


def test_a_map_without_named_points():
    m = comfort_map(PAPER_VEHICLE, [100.0, 140.0], "a_w", step_m=5.0, points=())
    assert m.point_values == {} and m.points == {} and list(m.worst_table().columns) == [
        "speed_kmh", "worst_position_m", "worst_a_w_m_s2"]
    assert m.plot().get_ylabel() == "speed $V$ [km/h]"


def test_the_map_summary_is_its_worst_cell_and_its_worst_table():
    """``ComfortMap.to_dict`` and ``summary_lines`` carry the map's own maximum and per-speed table, in its unit."""
    m = comfort_map(PAPER_VEHICLE, [100.0, 200.0], "wz_rq", step_m=2.0, points=("M", "B1"))   # 0, 2, ..., 26, 26.4 m
    d = m.to_dict(map_file_names("wz_rq"), "out")
    assert d["worst"]["value"] == m.values.max() and d["worst"]["speed_kmh"] in (100.0, 200.0)
    assert d["worst_per_speed"]["worst_wz_rq"] == m.values.max(axis=1).tolist()
    assert d["files"] == list(map_file_names("wz_rq")) and d["folder"] == "out"
    assert d["units"]["value"] == "1" and d["units"]["worst_wz_rq"] == "1" and d["units"]["points"] == "m"
    assert d["units"]["worst_position_m"] == "m"
    assert "files" not in m.to_dict() and "folder" not in m.to_dict()
    first, points = m.summary_lines(map_file_names("wz_rq"), "out")
    assert first.startswith("wz_rq [-] over 15 positions x 2 speeds") and first.endswith(" to out")
    assert f"worst {m.values.max():.4g}" in first and points.startswith("named points: M x = ")
    assert "wrote" not in m.summary_lines()[0]


def test_the_map_figure_shows_whole_end_cells_and_a_worst_position_at_an_end_whole():
    """The axes end at the end cells' outer edges (the mesh's own), so a dot at x = 0 is inside them and drawn
    above the spine; the limits are half the first and the last spacing beyond the ends (0.2 m before 26.4 m)."""
    from matplotlib.collections import QuadMesh

    from railride.frequency.plots import map_x_limits

    assert map_x_limits([0.0, 2.0, 26.0, 26.4]) == pytest.approx((-1.0, 26.6), abs=1e-12)
    assert map_x_limits([3.0]) == (2.5, 3.5)
    m = comfort_map(PAPER_VEHICLE, [200.0, 250.0], "wz_rq", step_m=2.0)      # worst at the rear end, 250 km/h
    assert m.worst_cell[1] == 0.0
    ax = m.plot()
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    edges = mesh.get_coordinates()[0, :, 0]                                    # the cells' x edges
    assert ax.get_xlim() == pytest.approx((edges[0], edges[-1]), abs=1e-12)
    assert ax.get_xlim() == pytest.approx((-1.0, 26.6), abs=1e-12)
    spine = max(s.get_zorder() for s in ax.spines.values())
    marks = [line for line in ax.lines if line.get_marker() in ("o", "*")]
    assert len(marks) == 2 and all(line.get_zorder() > spine and not line.get_clip_on() for line in marks)
    left, right = ax.get_xlim()
    assert all(left < x < right for line in marks for x in line.get_xdata())
