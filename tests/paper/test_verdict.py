"""The vehicle verdict: maxima over speed per point and index, their ratings, the worst carbody position."""

import io
import json

import numpy as np
import pandas as pd
import pytest

from railride import PAPER_VEHICLE, speed_sweep
from railride.cli import cli
from railride.cli.common import run_main
from railride.comfort.sperling import ride_comfort_rating, ride_quality_rating
from railride.errors import RailrideError
from railride.paper.report import verdict_html, write_verdict_report
from railride.paper.verdict import (
    INDICES,
    VERDICT_FILES,
    vehicle_verdict,
    verdict_lines,
)

SPEEDS = np.arange(20.0, 250.0 + 1e-9, 10.0)


@pytest.fixture(scope="module")
def verdict():
    return vehicle_verdict(PAPER_VEHICLE, "low", SPEEDS, position_step_m=0.5, screen_kmh=10.0, source="test")


def test_point_maxima_are_those_of_speed_sweep(verdict):
    """Cross-check: M, B1, B2 rows against the public speed_sweep (a 3-point evaluation), to 1e-9."""
    ref = speed_sweep(PAPER_VEHICLE, SPEEDS, ["M", "B1", "B2"])
    df = verdict.to_pandas()
    from railride.frequency.sweep import SweepEngine

    nmv = SweepEngine(SPEEDS, ["M", "B1", "B2"], quantities=["nmv_z"]).evaluate(PAPER_VEHICLE)[0][:, :, 0]
    for k, p in enumerate(["M", "B1", "B2"]):
        row = df[(df.point == p) & (df["index"] == "nmv_z")].iloc[0]
        assert row["max"] == pytest.approx(nmv[:, k].max(), rel=1e-9)
    for q, values in (("wz_rq", ref.wz_rq), ("wz_rc", ref.wz_rc), ("rms", ref.rms)):
        for k, p in enumerate(ref.points):
            row = df[(df.point == p) & (df["index"] == q)].iloc[0]
            assert row["max"] == pytest.approx(values[:, k].max(), rel=1e-9)
            assert row["speed_kmh_at_max"] == SPEEDS[int(np.argmax(values[:, k]))]


def test_ratings_are_read_on_the_index_scale(verdict):
    from railride.comfort.en12299_2009 import comfort_rating

    rate = {"wz_rq": ride_quality_rating, "wz_rc": ride_comfort_rating, "nmv_z": comfort_rating}
    assert {"wz_rq", "wz_rc", "nmv_z", "cc_z", "a_w", "rms"} <= set(verdict.indices)   # every engine index
    for r in verdict.rows:
        if r["index"] in rate:
            assert r["rating"] == rate[r["index"]](r["max"])
            assert r["scale"].startswith("Sperling" if r["index"].startswith("wz") else "EN 12299")
        else:
            assert r["rating"] == "" and INDICES[r["index"]].rating is None


def test_worst_position_is_the_highest_along_the_carbody(verdict):
    """The worst row's position is the argmax of the screened profile; its maximum bounds the profile."""
    for k, q in enumerate(verdict.indices):
        w = verdict.worst(q)
        assert w["x_m"] == verdict.positions_m[int(np.argmax(verdict.position_max[:, k]))]
        assert w["max"] >= verdict.position_max[:, k].max() * (1 - 1e-12)
    assert verdict.positions_m[0] == 0.0 and verdict.positions_m[-1] == PAPER_VEHICLE.carbody_length


def test_rigid_carbody_rms_is_worst_at_an_end():
    """Closed form: for a rigid carbody the acceleration is affine in x (bounce + pitch lever), so its mean
    square is a convex quadratic in x at every speed, and so is its maximum over speed: largest at an end."""
    stiff = PAPER_VEHICLE.with_bending_frequency(60.0)
    v = vehicle_verdict(stiff, "low", [60.0, 160.0, 240.0], position_step_m=1.0, screen_kmh=1.0)
    k = v.indices.index("rms")
    assert v.worst("rms")["x_m"] in (0.0, stiff.carbody_length)
    profile = v.position_max[:, k]
    assert profile.argmin() not in (0, profile.size - 1)


def test_json_csv_and_html_carry_the_same_rows(verdict):
    payload = verdict.to_dict()
    assert [r["max"] for r in payload["rows"]] == [r["max"] for r in verdict.rows]
    json.dumps(payload, allow_nan=False)
    html = verdict_html(verdict)
    assert html.count("<tr>") == 1 + len(verdict.indices)
    for q in verdict.indices:
        assert INDICES[q].label in html
    lines = verdict_lines(verdict)
    assert lines[0].startswith("verdict for test") and len(lines) == 2 + len(verdict.indices)  # '*': max at 250
    # the page marks the maxima at the top speed as the text does, and says what the mark means
    at_top = sum(r["speed_kmh_at_max"] == SPEEDS[-1] for r in verdict.rows)
    assert at_top > 0 and html.count("250* km/h") == at_top
    assert "* at the highest speed computed, 250 km/h: the maximum may lie above it." in html


def test_plot_draws_the_profile_and_marks_the_worst_position(verdict):
    ax = verdict.plot()
    k = verdict.indices.index("wz_rq")
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), verdict.position_max[:, k])
    assert ax.get_lines()[1].get_xdata()[0] == verdict.worst("wz_rq")["x_m"]
    assert {t.get_text().strip() for t in ax.texts} == {"M", "B1", "B2"}


def test_bad_position_step_is_one_line():
    from railride.errors import RailrideError

    with pytest.raises(RailrideError, match="position step"):
        vehicle_verdict(PAPER_VEHICLE, position_step_m=0.0)
    with pytest.raises(RailrideError, match="at most 1000 positions"):
        vehicle_verdict(PAPER_VEHICLE, position_step_m=0.01)
    one = vehicle_verdict(PAPER_VEHICLE, speeds_kmh=[160.0], position_step_m=4.0)   # a single speed works
    assert one.to_dict()["positions"]["screen_speed_step_kmh"] is None and verdict_html(one)
    assert not any("*" in line for line in verdict_lines(one))


def test_cli_report_writes_the_verdict_and_prints_it(tmp_path, capsys):
    out = tmp_path / "rep"
    assert run_main(cli, ["report", "--out", str(out), "--speeds", "40:240:40", "--position-step", "1"]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0].startswith("verdict for the paper's vehicle")
    assert text.splitlines()[-1].startswith("railride: wrote 5 files")
    assert sorted(p.name for p in out.iterdir()) == sorted([*VERDICT_FILES, "verdict_positions.png", "index.html",
                                                            "railride-manifest.json"])
    assert (out / "verdict_positions.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert '<img src="verdict_positions.png"' in (out / "index.html").read_text(encoding="utf-8")
    df = pd.read_csv(out / "verdict.csv")
    assert list(df.columns) == ["point", "x_m", "index", "unit", "max", "speed_kmh_at_max", "rating", "scale",
                                "searched_from_m", "searched_to_m", "searched"]
    assert 'id="verdict"' in (out / "index.html").read_text(encoding="utf-8")
    assert run_main(cli, ["report", "--out", str(out), "--speeds", "40:240:40", "--position-step", "1",
                          "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["rows"][0]["point"] == "M"


def test_cli_report_refuses_bad_input_in_one_line(tmp_path, capsys):
    (tmp_path / "verdict.csv").write_text("not mine")
    assert run_main(cli, ["report", "--out", str(tmp_path), "--speeds", "100"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "verdict.csv" in err
    assert (tmp_path / "verdict.csv").read_text() == "not mine"
    assert run_main(cli, ["report", "--out", str(tmp_path / "x"), "--position-step", "abc"]) == 2
    assert "position step" in capsys.readouterr().err


@pytest.mark.parametrize("args, said", [(["--speeds", "490"], "critical speed"),
                                        (["--position-step", "0"], "position step"),
                                        (["--position-step", "0.001"], "at most 1000 positions")],
                         ids=["unstable-speed", "zero-step", "too-many-positions"])
def test_cli_report_refusal_leaves_no_folder(tmp_path, capsys, args, said):
    """A refusal, before the work (the position step) or during it (a speed above the lateral critical speed),
    leaves no output folder behind, as ``railride map`` does."""
    out = tmp_path / "new" / "rep"
    assert run_main(cli, ["report", "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and said in err
    assert not (tmp_path / "new").exists()


def test_seats_of_a_described_vehicle_are_verdict_points():
    from railride.model.vehicle import Passenger, Vehicle

    v = Vehicle(passengers=(Passenger(position=5.0, mass=60.0), Passenger(position=20.0, mass=60.0)))
    verdict = vehicle_verdict(v, "low", [120.0, 200.0], position_step_m=2.0, screen_kmh=1.0)
    df = verdict.to_pandas()
    seats = df[df.point.str.startswith("seat:")]
    assert sorted(set(seats.point)) == ["seat:1", "seat:2"] and sorted(set(seats.x_m)) == [5.0, 20.0]
    ref = speed_sweep(v, [120.0, 200.0], ["seat:2"])
    assert seats[(seats.point == "seat:2") & (seats["index"] == "wz_rq")]["max"].item() == pytest.approx(
        ref.wz_rq.max(), rel=1e-9)


@pytest.mark.parametrize("with_seat", [False, True], ids=["no-seats", "one-seat"])
def test_report_page_names_the_reproduce_command_and_only_the_points_it_draws(tmp_path, capsys, with_seat):
    """The verdict page of ``railride report --config F`` points to ``railride reproduce --config F``,
    and its caption mentions seats only when the vehicle has passengers."""
    config = tmp_path / "coach.toml"
    text = "[vehicle]\nsecondary_vertical_damping = 20000.0\n"
    if with_seat:
        text += '[[vehicle.passenger]]\nposition = 20.0\nmodel = "fairley-griffin-1989"\nmass = 45.0\n'
    config.write_text(text)
    out = tmp_path / "rep"
    assert run_main(cli, ["report", "--config", str(config), "--out", str(out), "--speeds", "100:200:50",
                          "--position-step", "2"]) == 0
    capsys.readouterr()
    page = (out / "index.html").read_text(encoding="utf-8")
    assert f"<code>railride reproduce --config {config}</code>" in page
    assert ("dotted lines: M, B1, B2 and the seats." in page) == with_seat
    assert ("dotted lines: M, B1, B2." in page) == (not with_seat)


def test_a_lateral_vehicle_gets_the_lateral_verdict_beside_the_vertical_one():
    """The lateral verdict's maxima are the lateral sweep's at M, B1, B2; the vertical rows are those of the same
    vehicle without its lateral set; a track without lateral channels gives the vertical verdict alone."""
    import dataclasses

    from railride.frequency.sweep import speed_sweep
    from railride.paper.verdict import LATERAL_VERDICT, vehicle_verdict
    from railride.vehicle_file import preset

    coach = preset("paper-lateral")
    speeds = [80.0, 140.0, 200.0]
    v = vehicle_verdict(coach, speeds_kmh=speeds, position_step_m=2.0)
    assert v.indices[-len(LATERAL_VERDICT):] == LATERAL_VERDICT
    s = speed_sweep(coach, speeds, ["M", "B1", "B2"], indices=list(LATERAL_VERDICT))
    for q in LATERAL_VERDICT:
        for k, p in enumerate(("M", "B1", "B2")):
            r = next(r for r in v.rows if r["index"] == q and r["point"] == p)
            assert r["max"] == pytest.approx(float(s.values(q)[:, k].max()), rel=1e-12)
        assert v.worst(q)["max"] >= max(r["max"] for r in v.rows if r["index"] == q and r["point"] in ("M", "B1"))
    vertical = vehicle_verdict(dataclasses.replace(coach, lateral=None), speeds_kmh=speeds, position_step_m=2.0)
    assert [r for r in v.rows if r["index"] not in LATERAL_VERDICT] == list(vertical.rows)
    assert vehicle_verdict(coach, track="fra-4", speeds_kmh=speeds, position_step_m=4.0).indices == vertical.indices


def test_the_report_names_the_lateral_channels_as_wz_does(tmp_path, capsys):
    """stdout, verdict.json and index.html of ``railride report`` name the lateral channels in the sweep's words
    (``SpeedSweep.extra["lateral_channels"]`` of ``railride wz``), before the lateral rows."""
    from railride.frequency.sweep import speed_sweep
    from railride.vehicle_file import preset

    want = speed_sweep(preset("paper-lateral"), [120.0], ["M"], indices=["wz_rq_y"]).extra["lateral_channels"]
    assert "erri-high" in want
    out = tmp_path / "rep"
    assert run_main(cli, ["report", "--out", str(out), "--speeds", "100:200:100", "--position-step", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    head = f"  lateral plane (floor accelerations, g*phi included; {want}):"
    assert head in lines and lines[lines.index(head) + 1].startswith("  Wz RQ lateral: ")
    data = json.loads((out / "verdict.json").read_text())
    assert data["lateral_channels"] == want and "lateral_left_out" not in data
    assert f"on {want}." in (out / "index.html").read_text(encoding="utf-8")


def test_a_track_without_lateral_channels_says_the_lateral_verdict_is_left_out(tmp_path, capsys):
    """``railride report --track fra-1``: one note on stderr (as ``railride wz --index all``), verdict.json and the
    page say why; the verdict is the vertical one."""
    from railride.frequency.lateral import lateral_left_out

    why = lateral_left_out("fra-1")
    assert why.startswith("track fra-1 has no alignment and cross-level")
    out = tmp_path / "rep"
    assert run_main(cli, ["report", "--out", str(out), "--track", "fra-1", "--speeds", "100:200:100",
                          "--position-step", "4"]) == 0
    got = capsys.readouterr()
    assert got.err == f"the lateral verdict is left out: {why}\n"
    assert "Wz RQ lateral" not in got.out and "lateral plane" not in got.out
    data = json.loads((out / "verdict.json").read_text())
    assert data["lateral_left_out"] == why and "lateral_channels" not in data
    assert not any(q.endswith("_y") or q in ("nmv", "nvd", "a_v") for q in data["indices"])
    assert f"left out: {why}." in (out / "index.html").read_text(encoding="utf-8")
    assert run_main(cli, ["wz", "--track", "fra-1", "--index", "all", "--speeds", "100"]) == 0
    assert capsys.readouterr().err == f"the lateral indices are left out: {why}\n"


def test_the_verdict_report_is_the_verdict_and_refuses_a_foreign_file_before_the_work(tmp_path, verdict):
    out = tmp_path / "rep"
    got, files = write_verdict_report(out, PAPER_VEHICLE, "low", SPEEDS, 0.5, "test", command="railride reproduce")
    assert sorted(files) == sorted([*VERDICT_FILES, "verdict_positions.png", "index.html"])
    same = vehicle_verdict(PAPER_VEHICLE, "low", SPEEDS, position_step_m=0.5, source="test")
    assert got.rows == same.rows and json.loads((out / "verdict.json").read_text())["rows"] == json.loads(
        json.dumps(got.to_dict()["rows"]))
    assert "<code>railride reproduce</code>" in (out / "index.html").read_text(encoding="utf-8")
    (out / "index.html").write_text("mine")
    with pytest.raises(RailrideError, match="index.html"):
        write_verdict_report(out, PAPER_VEHICLE, "low", [-1.0], 0.5)      # refused before the bad speed is seen
    assert (out / "index.html").read_text() == "mine"


def test_the_printed_maxima_have_three_significant_figures_and_the_json_every_digit(verdict):
    """Text, page and figure give each maximum as ``significant`` does (2.50, not 2.5); the JSON the float."""
    from railride.quantities import significant

    lines, html = "\n".join(verdict_lines(verdict)), verdict_html(verdict)
    for r in verdict.rows:
        shown = significant(r["max"])
        assert len(shown.replace(".", "").lstrip("0")) == 3 and abs(float(shown) / r["max"] - 1) < 5e-3
        where = r["point"].replace("worst ", "worst at ") + (" m" if r["point"].startswith("worst") else "")
        assert f"{where} {shown} (" in lines and f"<b>{shown}</b>" in html
    assert [r["max"] for r in json.loads(json.dumps(verdict.to_dict()))["rows"]] == [r["max"] for r in verdict.rows]
    labels = [t.get_text() for t in verdict.plot().get_legend().get_texts() if t.get_text().startswith("worst")]
    assert labels == [f"worst {q[3:5].upper()}: {significant(verdict.worst(q)['max'])} at x = "
                      f"{verdict.worst(q)['x_m']:.4g} m" for q in verdict.indices if q in ("wz_rq", "wz_rc")]


def test_the_lateral_wz_lines_differ_from_the_vertical_ones_and_say_lateral():
    """verdict_positions.png of a lateral verdict: each lateral Wz curve is labelled "lateral" and differs from
    every vertical one in colour (RQ also in its dashes); the curves are the verdict's maxima along the carbody."""
    from matplotlib.colors import to_hex

    from railride.vehicle_file import preset

    v = vehicle_verdict(preset("paper-lateral"), speeds_kmh=[120.0, 200.0], position_step_m=4.0)
    ax = v.plot()
    curves = {ln.get_label(): ln for ln in ax.get_lines() if ln.get_label().startswith("max ")}
    vertical = [ln for k, ln in curves.items() if "lateral" not in k]
    lateral = [ln for k, ln in curves.items() if "lateral" in k]
    assert len(vertical) == 2 and [ln.get_label() for ln in lateral] == [
        "max $W_z$ RQ lateral over speed", "max $W_z$ RC lateral over speed"]
    assert lateral[0].get_linestyle() == "-." and {ln.get_linestyle() for ln in vertical} == {"-", "--"}
    for ln in lateral:
        for other in vertical:
            assert to_hex(ln.get_color()) != to_hex(other.get_color())
        q = "wz_rq_y" if " RQ " in ln.get_label() else "wz_rc_y"
        np.testing.assert_array_equal(ln.get_ydata(), v.position_max[:, v.indices.index(q)])
    assert len({to_hex(ln.get_color()) for ln in curves.values()}) == 4


def test_positions_are_written_to_the_nanometre_and_computed_with_every_digit(tmp_path, capsys):
    """B2 lies at 3.6999999999999993 m as computed from the coach's lengths (resolve_point keeps it); ``report
    --csv``, verdict.json and ``map --json`` write 3.7."""
    from railride.model.points import resolve_point

    b2 = resolve_point(PAPER_VEHICLE, "B2")[1]
    assert b2 != 3.7 and abs(b2 - 3.7) < 1e-12
    assert run_main(cli, ["report", "--out", str(tmp_path / "r"), "--speeds", "100", "--position-step", "4",
                          "--csv"]) == 0
    table = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert set(table[table.point == "B2"].x_m) == {3.7}
    rows = json.loads((tmp_path / "r" / "verdict.json").read_text())["rows"]
    assert {r["x_m"] for r in rows if r["point"] == "B2"} == {3.7}
    assert "3.69999" not in (tmp_path / "r" / "verdict.csv").read_text()
    v = vehicle_verdict(PAPER_VEHICLE, speeds_kmh=[100.0], position_step_m=4.0)
    assert {r["x_m"] for r in v.rows if r["point"] == "B2"} == {b2}                  # the verdict's own value
    assert run_main(cli, ["map", "--out", str(tmp_path / "m"), "--speeds", "100", "--step", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["points"]["B2"] == 3.7


def test_a_seat_adds_n_va_to_the_lateral_verdict_as_the_sweep_gives_it(tmp_path, capsys):
    """``railride report --seat FILE``: N_VA's maxima at M, B1, B2 are the sweep's with the same seat, its worst
    position at least theirs; stdout, verdict.json and the page name the seat; without a lateral verdict the seat
    is refused in one line and no folder is left."""
    from pathlib import Path

    from railride.comfort.seat import read_seat
    from railride.frequency.sweep import speed_sweep
    from railride.paper.verdict import vehicle_verdict
    from railride.vehicle_file import preset

    seat_file = Path(__file__).resolve().parents[2] / "examples" / "seat.toml"
    seat, coach, speeds = read_seat(seat_file), preset("paper-lateral"), [100.0, 200.0]
    v = vehicle_verdict(coach, speeds_kmh=speeds, position_step_m=4.0, seat=seat)
    assert v.indices[-1] == "nva" and v.seat == seat.describe()
    s = speed_sweep(coach, speeds, ["M", "B1", "B2"], indices=["nva"], seat=seat)
    for k, p in enumerate(("M", "B1", "B2")):
        r = next(r for r in v.rows if r["index"] == "nva" and r["point"] == p)
        assert r["max"] == pytest.approx(float(s.indices["nva"][:, k].max()), rel=1e-12)
    assert v.worst("nva")["max"] >= max(r["max"] for r in v.rows if r["index"] == "nva")
    out = tmp_path / "rep"
    assert run_main(cli, ["report", "--out", str(out), "--speeds", "100:200:100", "--position-step", "4", "--seat",
                          str(seat_file)]) == 0
    lines = capsys.readouterr().out.splitlines()
    head = f"  seated ({seat.describe()}; the seat on the floor at each point, not loading it):"
    assert head in lines and lines[lines.index(head) + 1].startswith("  N_VA: M ")
    assert json.loads((out / "verdict.json").read_text())["seat"] == seat.describe()
    assert "N_VA (seated): " in (out / "index.html").read_text(encoding="utf-8")
    code = run_main(cli, ["report", "--out", str(tmp_path / "no"), "--track", "fra-1", "--speeds", "100",
                          "--seat", str(seat_file)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and not (tmp_path / "no").exists()
    assert "seat = 'illustrative cushioned seat' is invalid: allowed is a vehicle with a lateral set on a track " \
           "with alignment and cross-level" in err
