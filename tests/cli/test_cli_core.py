"""The core commands: JSON schemas, ranges, config files and bad input."""

import json
import subprocess
import sys
from pathlib import Path

import click
import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.comfort.seat import read_seat
from railride.config import load_config
from railride.frequency.seated import seated_indices
from railride.frequency.sweep import speed_sweep
from railride.model.parameters import PAPER_VEHICLE
from railride.ranges import parse_list
from railride.stability.cases import EXAMPLES
from railride.vehicle_file import preset


def run(capsys, *args):
    code = run_main(cli, list(args))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *args):
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    return json.loads(out)


def test_modes_json_schema(capsys):
    data = run_json(capsys, "modes")
    assert len(data["modes"]) == 15
    assert [m["frequency_hz"] for m in data["modes"]] == sorted(m["frequency_hz"] for m in data["modes"])
    names = {m["name"] for m in data["modes"]}
    assert names == {"carbody bounce", "carbody pitch", "carbody bending", "bogie bounce", "bogie pitch",
                     "wheelset bounce", "track"}
    for m in data["modes"]:
        assert set(m) == {"name", "frequency_hz", "damped_frequency_hz", "damping_ratio", "energy_share"}
        assert 0.5 < m["energy_share"] <= 1.0
    assert "undamped" in data["notes"]["frequency_hz"] and "kinetic energy" in data["notes"]["energy_share"]
    assert set(data["bending"]) == {"stiffness_Nm2", "free_frequency_hz", "modal_mass_kg", "modal_stiffness_N_per_m",
                                    "modal_damping_Ns_per_m"}
    assert data["bending"]["free_frequency_hz"] == pytest.approx(8.0, abs=1e-3)


def test_modes_bending_frequency_option(capsys):
    data = run_json(capsys, "modes", "--bending-frequency", "6")
    assert data["bending"]["stiffness_Nm2"] == pytest.approx(1776e6, rel=1e-3)


def test_wz_json_schema_and_values(capsys):
    data = run_json(capsys, "wz", "--speeds", "100:140:20", "--points", "M,B2", "--method", "rms", "--track", "good")
    assert data["speeds_kmh"] == [100.0, 120.0, 140.0]
    assert set(data) == {"speeds_kmh", "bending_frequency_hz", "track", "track_reading", "method",
                         "method_description", "points", "indices", "units", "not_given", "lateral_channels"}
    assert set(data["not_given"]) == {"nva"} and "no seat transmissibility was given" in data["not_given"]["nva"]
    # track good: its level is paper-good's, its lateral channels erri-low's, each with its reading
    assert data["lateral_channels"] == "alignment erri-low (one-sided reading), cross-level erri-low (one-sided reading)"
    vertical = {"wz_rq": "1", "wz_rc": "1", "rms_m_s2": "m/s^2", "wb_rms_m_s2": "m/s^2", "cc_z_m_s2": "m/s^2",
                "a_zp95_m_s2": "m/s^2", "nmv_z": "1", "a_w_m_s2": "m/s^2"}
    # the default coach has its lateral set: every vertical key, and the lateral plane's (issue 22 §8)
    lateral = {"wz_rq_y": "1", "wz_rc_y": "1", "rms_y_m_s2": "m/s^2", "cc_y_m_s2": "m/s^2", "a_yp95_m_s2": "m/s^2",
               "a_w_y_m_s2": "m/s^2", "cc_x_m_s2": "m/s^2", "a_xp95_m_s2": "m/s^2", "a_w_x_m_s2": "m/s^2",
               "nmv": "1", "nvd": "1", "a_v_m_s2": "m/s^2", "a_v_health_m_s2": "m/s^2"}
    assert data["units"] == {"speeds_kmh": "km/h", "bending_frequency_hz": "Hz", **vertical, **lateral}
    assert data["track"] == "good" and data["method"] == "rms"
    assert list(data["points"]) == ["M", "B2"]
    assert list(data["points"]["M"]) == list(vertical) + list(lateral) == list(data["indices"])
    assert "vertical part of N_MV" in data["indices"]["nmv_z"]
    ref = speed_sweep(PAPER_VEHICLE, [100.0, 120.0, 140.0], ["M", "B2"], "good", "rms")
    np.testing.assert_allclose(data["points"]["B2"]["wz_rc"], ref.wz_rc[:, 1], rtol=1e-12)
    side = speed_sweep(preset("paper-lateral"), [100.0, 120.0, 140.0], ["M", "B2"], "good", "rms",
                       indices=["wz_rc_y", "nmv"])
    np.testing.assert_allclose(data["points"]["B2"]["wz_rc_y"], side.values("wz_rc_y")[:, 1], rtol=1e-12)
    np.testing.assert_allclose(data["points"]["M"]["nmv"], side.values("nmv")[:, 0], rtol=1e-12)


def test_wz_all_of_a_vertical_only_vehicle_is_its_vertical_indices(capsys, tmp_path):
    path = tmp_path / "vertical.toml"
    code, out, _ = run(capsys, "params", "--preset", "paper")
    path.write_text(out, encoding="utf-8")
    data = run_json(capsys, "wz", "--config", str(path), "--speeds", "120", "--points", "M")
    assert list(data["points"]["M"]) == ["wz_rq", "wz_rc", "rms_m_s2", "wb_rms_m_s2", "cc_z_m_s2", "a_zp95_m_s2",
                                         "nmv_z", "a_w_m_s2"]
    code, out, err = run(capsys, "wz", "--config", str(path), "--speeds", "120", "--index", "wz_rc_y")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "index = 'wz_rc_y' is invalid: allowed is a vertical index for this vehicle: it has no lateral set" in err
    code, out, err = run(capsys, "wz", "--config", str(path), "--speeds", "120", "--index", "nva", "--seat",
                         str(SEAT_FILE))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.rstrip().endswith("N_VA needs the lateral plane (the seat pan's y) and a seat"), err


def test_wz_default_table_has_ratings(capsys):
    code, out, _ = run(capsys, "wz", "--speeds", "160")
    assert code == 0 and "RQ rating" in out and "B1" in out


def test_wz_csv(capsys):
    code, out, _ = run(capsys, "wz", "--speeds", "100,200", "--csv")
    lines = out.strip().splitlines()
    assert code == 0 and len(lines) == 7
    assert lines[0] == ("speed_kmh,point,wz_rq,wz_rc,rms_m_s2,wb_rms_m_s2,cc_z_m_s2,a_zp95_m_s2,nmv_z,a_w_m_s2,"
                        "wz_rq_y,wz_rc_y,rms_y_m_s2,cc_y_m_s2,a_yp95_m_s2,a_w_y_m_s2,cc_x_m_s2,a_xp95_m_s2,"
                        "a_w_x_m_s2,nmv,nvd,a_v_m_s2,a_v_health_m_s2")


def test_wz_index_selects_columns_and_values_match_the_sweep(capsys):
    code, out, _ = run(capsys, "wz", "--speeds", "120", "--points", "B1", "--index", "nmv_z,a_w", "--csv")
    header, row = out.strip().splitlines()
    assert code == 0 and header == "speed_kmh,point,nmv_z,a_w_m_s2"
    ref = speed_sweep(PAPER_VEHICLE, [120.0], ["B1"], indices=["nmv_z", "a_w"]).indices
    assert float(row.split(",")[2]) == pytest.approx(float(ref["nmv_z"][0, 0]), rel=1e-9)
    data = run_json(capsys, "wz", "--speeds", "120", "--points", "M", "--index", "cc_z")
    assert set(data["points"]["M"]) == {"cc_z_m_s2"}
    code, out, _ = run(capsys, "wz", "--speeds", "120", "--index", "nmv_z")
    assert code == 0 and "the lateral indices need a lateral set" in out and "RQ rating" not in out


@pytest.mark.parametrize("bad", ["n_mv", "", "all,nmv_z"], ids=["unknown", "empty", "all-and-more"])
def test_wz_index_refuses_unknown_names(capsys, bad):
    code, _, err = run(capsys, "wz", "--speeds", "120", "--index", bad)
    assert code == 2 and "index" in err and err.count("\n") == 1


SEAT_FILE = Path(__file__).resolve().parents[2] / "examples" / "seat.toml"


def test_wz_seat_adds_n_va_equal_to_the_api(capsys):
    data = run_json(capsys, "wz", "--speeds", "120,160", "--points", "M,B1", "--index", "nmv", "--seat", str(SEAT_FILE))
    assert list(data["points"]["B1"]) == ["nmv", "nva"] and data["units"]["nva"] == "1"
    assert "not_given" not in data and data["seat"].startswith("seat illustrative cushioned seat: pan_z one-DOF")
    assert "N_VA = 4 a_ZP95 + 2 sqrt(a_YA95^2 + a_ZA95^2) + 4 a_XD95" in data["indices"]["nva"]
    ref, _ = seated_indices(preset("paper-lateral"), [120.0, 160.0], ["M", "B1"], read_seat(SEAT_FILE))
    np.testing.assert_allclose(data["points"]["B1"]["nva"], ref["nva"][:, 1], rtol=1e-12)
    code, out, _ = run(capsys, "wz", "--speeds", "160", "--points", "M", "--index", "nmv", "--seat", str(SEAT_FILE))
    assert code == 0 and "seated (seat illustrative cushioned seat" in out and " nva" in out.splitlines()[-2]


def test_wz_without_a_seat_says_why_n_va_is_absent(capsys):
    code, out, _ = run(capsys, "wz", "--speeds", "160", "--points", "M", "--index", "nmv")
    assert code == 0 and "N_VA (seated) is not given: it needs the seat-pan and backrest accelerations" in out
    assert " nva" not in out


@pytest.mark.parametrize("args, message", [
    (["--index", "nva"], "--index = nva is invalid: allowed is nva with --seat FILE only "),
    (["--index", "nvb"], "index = 'nvb' is invalid: allowed is all or a comma list of wz_rq, "),
    (["--seat", "no-such-seat.toml"], "seat file 'no-such-seat.toml' does not exist"),
    (["--seat", "BAD"], "seat.pan_z.damping_ratio = 0 is invalid: allowed is > 0 and at most 10"),
], ids=["index-nva", "index-unknown", "missing-file", "bad-value"])
def test_wz_seat_refusals_are_one_line(capsys, tmp_path, args, message):
    bad = tmp_path / "bad.toml"
    bad.write_text("[seat]\n[seat.pan_z]\nnatural_frequency_hz = 4.0\ndamping_ratio = 0\n"
                   "[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n")
    code, out, err = run(capsys, "wz", "--speeds", "160", "--points", "M", *[str(bad) if a == "BAD" else a for a in args])
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err
    if args == ["--index", "nva"]:
        assert "it needs a seat transmissibility: --seat FILE of railride wz, map or optimize gives it" in err
    if args == ["--index", "nvb"]:
        assert err.rstrip().endswith("(and nva with --seat FILE)")


def test_wz_index_nva_with_a_seat_gives_n_va_alone(capsys):
    data = run_json(capsys, "wz", "--speeds", "160", "--points", "M,B1", "--index", "nva", "--seat", str(SEAT_FILE))
    assert list(data["points"]["B1"]) == ["nva"]
    ref, _ = seated_indices(preset("paper-lateral"), [160.0], ["M", "B1"], read_seat(SEAT_FILE))
    np.testing.assert_allclose(data["points"]["M"]["nva"], ref["nva"][:, 0], rtol=1e-12)


def test_map_n_va_with_a_seat_equals_wz_at_the_named_points(capsys, tmp_path):
    """The map's many-position path (a_y from three positions, docs/theory/lateral-comfort.md §6) against wz's
    three-point path, at B1 and M: the same N_VA to round-off."""
    out = tmp_path / "m"
    data = run_json(capsys, "map", "--index", "nva", "--seat", str(SEAT_FILE), "--speeds", "120,160", "--step", "2",
                    "--out", str(out))
    assert data["seat"].startswith("seat illustrative cushioned seat") and data["units"]["worst_position_m"] == "m"
    assert sorted(p.name for p in out.iterdir()) == ["map_nva.csv", "map_nva.png", "map_nva_worst.csv",
                                                     "railride-manifest.json"]
    ref = run_json(capsys, "wz", "--index", "nva", "--seat", str(SEAT_FILE), "--speeds", "120,160", "--points", "M,B1")
    for p in ("M", "B1"):
        np.testing.assert_allclose(data["worst_per_speed"][f"nva_at_{p}"], ref["points"][p]["nva"], rtol=1e-9)
    assert max(data["worst_per_speed"]["worst_nva"]) > max(ref["points"]["B1"]["nva"])    # the ends ride worse
    code, text, _ = run(capsys, "map", "--index", "nva", "--seat", str(SEAT_FILE), "--speeds", "160", "--step", "4",
                        "--out", str(tmp_path / "t"))
    assert code == 0 and text.splitlines()[-1].startswith("seat illustrative cushioned seat") and \
        text.splitlines()[-1].endswith(", standing on the floor at each position")


@pytest.mark.parametrize("args, message", [
    (["--index", "nva"], "--index = nva is invalid: allowed is nva with --seat FILE only (it needs a seat "
                         "transmissibility: --seat FILE of railride wz, map or optimize gives it)"),
    (["--index", "nvb"], "a_v_health (or rq, rc, or nva with --seat FILE)"),
    (["--index", "wz_rq", "--seat", "SEAT"], "--seat = 'SEAT' is invalid: allowed is only with --index nva (the "
                                             "map's index is wz_rq, a floor index)"),
], ids=["nva-without-seat", "unknown", "seat-without-nva"])
def test_map_seat_refusals_are_one_line(capsys, tmp_path, args, message):
    args = [str(SEAT_FILE) if a == "SEAT" else a for a in args]
    code, out, err = run(capsys, "map", *args, "--speeds", "160", "--out", str(tmp_path / "m"))
    message = message.replace("'SEAT'", repr(str(SEAT_FILE)))
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "m").exists()


def test_speed_is_echoed_as_given(capsys):
    assert run_json(capsys, "psd", "--speed", "30", "--fmax", "1", "--df", "0.5")["speed_kmh"] == 30.0


def test_psd_json_schema(capsys):
    data = run_json(capsys, "psd", "--speed", "200", "--point", "x=5", "--weighting", "rc", "--fmin", "0.5",
                    "--fmax", "2", "--df", "0.5")
    assert data["frequency_hz"] == [0.5, 1.0, 1.5, 2.0]
    assert set(data) == {"speed_kmh", "point", "weighting", "unit", "convention", "track", "track_reading",
                         "frequency_hz", "psd", "units"}
    assert data["units"] == {"speed_kmh": "km/h", "frequency_hz": "Hz", "psd": "(m/s^2)^2/(rad/s)"}
    assert data["point"] == "x=5" and data["weighting"] == "rc" and len(data["psd"]) == 4


def test_frf_json_undamped_b1_equals_b2(capsys):
    a = run_json(capsys, "frf", "--speed", "120", "--point", "B1", "--undamped", "--fmax", "10", "--df", "0.1")
    b = run_json(capsys, "frf", "--speed", "120", "--point", "B2", "--undamped", "--fmax", "10", "--df", "0.1")
    assert set(a) == {"speed_kmh", "point", "unit", "frequency_hz", "magnitude", "units"}
    assert a["units"] == {"speed_kmh": "km/h", "frequency_hz": "Hz", "magnitude": "(m/s^2)/m"}
    np.testing.assert_allclose(a["magnitude"], b["magnitude"], rtol=1e-7, atol=1e-12)


def test_params_round_trip(capsys, tmp_path):
    code, out, _ = run(capsys, "params")
    assert code == 0 and "# kg" in out.replace("# kg m^2", "") and "[vehicle]" in out
    path = tmp_path / "vehicle.toml"
    path.write_text(out)
    again = run_json(capsys, "wz", "--config", str(path), "--speeds", "150")
    default = run_json(capsys, "wz", "--speeds", "150")
    assert again == default


def test_config_changes_the_vehicle(capsys, tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text("[vehicle]\nbending_frequency = 6.0\nsecondary_vertical_damping = 20e3\n[track]\nquality = 'good'\n")
    data = run_json(capsys, "wz", "--config", str(path), "--speeds", "200", "--points", "M")
    ref = speed_sweep(PAPER_VEHICLE.replace(bending_frequency=6.0, secondary_vertical_damping=20e3), [200.0], ["M"],
                      "good")
    assert data["bending_frequency_hz"] == pytest.approx(6.0)
    assert data["points"]["M"]["wz_rq"][0] == pytest.approx(ref.wz_rq[0, 0], rel=1e-12)


def test_range_includes_both_ends():
    assert parse_list("20:250:10", "speeds", "km/h")[[0, -1]].tolist() == [20.0, 250.0]
    assert parse_list("20:25:2", "speeds", "km/h").tolist() == [20.0, 22.0, 24.0, 25.0]
    assert parse_list("20, 30", "speeds", "km/h").tolist() == [20.0, 30.0]


BAD_TOML = {
    "negative-mass": ("[vehicle]\ncarbody_mass = -3\n", "carbody_mass = -3.0 kg"),
    "zero-stiffness": ("[vehicle]\nprimary_stiffness = 0\n", "primary_stiffness = 0.0 N/m"),
    "negative-damping": ("[vehicle]\ntrack_damping = -1.0\n", "track_damping = -1.0 N s/m"),
    "zero-length": ("[vehicle]\ncarbody_length = 0\n", "carbody_length = 0.0 m"),
    "ab-nonpositive": ("[vehicle]\nbogie_semi_wheelbase = 0.0\n", "bogie_semi_wheelbase = 0.0 m"),
    "ac+ab-too-long": ("[vehicle]\ncarbody_semi_wheelbase = 12.5\n", "carbody_length/2"),
    "hc-negative": ("[vehicle]\nlink_height_carbody = -0.5\n", "link_height_carbody = -0.5 m"),
    "typo": ("[vehicle]\ncarbody_mas = 30000\n", "unknown key 'vehicle.carbody_mas'"),
    "unknown-table": ("[vehicel]\ncarbody_mass = 30000\n", "unknown key 'vehicel'"),
    "track-typo": ("[track]\nqualty = 'low'\n", "unknown key 'track.qualty'"),
    "malformed": ("[vehicle\ncarbody_mass = 1\n", "is not valid TOML"),
    "text-value": ("[vehicle]\ncarbody_mass = 'heavy'\n", "carbody_mass = 'heavy'"),
    "bool-bending": ("[vehicle]\nbending_frequency = true\n", "bending_frequency = True"),
    "singular": ("[vehicle]\ncontact_stiffness = 1e300\n", "contact_stiffness = 1e+300 N/m"),
    "undamped": ("[vehicle]\nsecondary_vertical_damping = 0.0\nsecondary_longitudinal_damping = 0.0\n"
                 "primary_damping = 0.0\ntrack_damping = 0.0\nbending_damping_time = 0.0\n", "no damping"),
}


@pytest.mark.parametrize("key", list(BAD_TOML), ids=list(BAD_TOML))
def test_bad_config_one_line_status_2(capsys, tmp_path, key):
    text, expected = BAD_TOML[key]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, out, err = run(capsys, "wz", "--config", str(path), "--speeds", "100")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and expected in err and "Traceback" not in err


BAD_ARGS = {
    "speed-zero": (["wz", "--speeds", "0"], "speed = 0.0 km/h"),
    "speed-negative": (["psd", "--speed", "-10"], "speed = -10.0 km/h"),
    "speed-nan": (["frf", "--speed", "nan"], "not NaN"),
    "speed-text": (["psd", "--speed", "fast"], "speed = 'fast' is invalid: allowed is a number [km/h]"),
    "speed-range-inverted": (["wz", "--speeds", "200:100:10"], "b >= a"),
    "grid-empty": (["psd", "--speed", "100", "--fmin", "5", "--fmax", "5"], "fmax = 5.0 Hz"),
    "grid-inverted": (["frf", "--speed", "100", "--fmin", "10", "--fmax", "1"], "fmax = 1.0 Hz"),
    "grid-step": (["psd", "--speed", "100", "--df", "0"], "df = 0.0 Hz"),
    "point-unknown": (["psd", "--speed", "100", "--point", "B3"], "point = 'B3'"),
    "point-outside": (["frf", "--speed", "100", "--point", "x=40"], "point x = 40.0 m"),
    "points-unknown": (["wz", "--points", "M,Q"], "point = 'Q'"),
    "missing-file": (["wz", "--config", "/nonexistent/vehicle.toml"], "does not exist"),
    "bending-negative": (["modes", "--bending-frequency", "-2"], "bending_frequency = -2.0 Hz"),
    "track": (["wz", "--track", "bumpy"], "track = 'bumpy'"),
    "method": (["wz", "--method", "peak"], "method = 'peak'"),
    "weighting": (["psd", "--speed", "100", "--weighting", "wb"], "weighting = 'wb'"),
    "unknown-option": (["wz", "--speed", "100"], "No such option"),
    "json-and-csv": (["wz", "--speeds", "100", "--json", "--csv"], "choose one"),
    "points-duplicate": (["wz", "--points", "M,m"], "M is repeated"),
    "psd-two-speeds": (["psd", "--speed", "100,200"], "one number"),
    "too-many-speeds": (["wz", "--speeds", "20:250:1e-9"], "at most 10000 values"),
    "too-slow-for-grid": (["wz", "--speeds", "0.01"], "speed = 0.01 km/h"),
    "grid-too-large": (["psd", "--speed", "100", "--fmax", "1e12"], "at most 200000 frequencies"),
    "bending-overflow": (["wz", "--bending-frequency", "1e200"], "bending_frequency = 1e+200 Hz"),
}


@pytest.mark.parametrize("key", list(BAD_ARGS), ids=list(BAD_ARGS))
def test_bad_arguments_one_line_status_2(capsys, key):
    args, expected = BAD_ARGS[key]
    code, out, err = run(capsys, *args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and expected in err and "Traceback" not in err


def test_console_script_exit_status_and_no_traceback():
    """The installed entry point itself: status 2, one line on stderr."""
    proc = subprocess.run([sys.executable, "-m", "railride", "wz", "--speeds", "-5"], capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip() == ("railride: error: speed = -5.0 km/h is invalid: allowed is a finite number "
                                   ">= 1 km/h and <= 1000 km/h")


def test_every_command_module_is_registered():
    """The lazy registry names exactly the commands the modules define."""
    import importlib

    from railride.cli import COMMAND_MODULES

    for module in set(COMMAND_MODULES.values()):
        names = {c.name for c in importlib.import_module(f"railride.cli.{module}").COMMANDS}
        assert names == {n for n, m in COMMAND_MODULES.items() if m == module}


def test_help_lists_every_command(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0
    for name in ("params", "modes", "wz", "psd", "frf", "reproduce", "simulate", "analyze", "sweep", "optimize"):
        assert name in out


def test_help_lists_each_command_with_the_short_help_it_runs_with(capsys):
    """The listing (no import) and the loaded command show the same one line, and it fits the terminal."""
    from railride.cli import COMMAND_HELP, COMMAND_MODULES, cli

    assert set(COMMAND_HELP) == set(COMMAND_MODULES)
    code, out, _ = run(capsys, "--help")
    assert code == 0
    ctx = click.Context(cli)
    for name in COMMAND_MODULES:
        assert cli.get_command(ctx, name).get_short_help_str(limit=200) == COMMAND_HELP[name]
        assert len(COMMAND_HELP[name]) <= 95, name
        assert name in out and COMMAND_HELP[name].split()[0] in out


def test_listing_the_commands_imports_no_command_module():
    code = ("import sys; from railride.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "loaded = sorted(m for m in sys.modules if m.startswith('railride.cli.') and m != 'railride.cli.common')\n"
            "heavy = sorted(m for m in ('pandas', 'matplotlib', 'scipy', 'dask', 'xarray') if m in sys.modules)\n"
            "print(loaded, heavy)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.strip().splitlines()[-1] == "[] []"


def test_psd_per_hz_integrates_to_the_variance_of_the_sweep(capsys):
    """∫G1 df of ``--per-hz`` over 0-80 Hz equals the sweep's RMS² (an independent integration), and the
    default output is half of it per point (G1 = 2G)."""
    args = ("psd", "--speed", "160", "--fmin", "0", "--fmax", "80", "--df", "0.005")
    per_hz = run_json(capsys, *args, "--per-hz")
    per_rad = run_json(capsys, *args)
    f, g1, g = np.array(per_hz["frequency_hz"]), np.array(per_hz["psd"]), np.array(per_rad["psd"])
    np.testing.assert_allclose(g1, 2.0 * g, rtol=1e-15)
    rms = speed_sweep(PAPER_VEHICLE, [160.0], ["M"]).rms[0, 0]
    assert np.trapezoid(g1, f) == pytest.approx(rms**2, rel=1e-3)
    assert per_hz["unit"] == "(m/s^2)^2/Hz" and per_rad["unit"] == "(m/s^2)^2/(rad/s)"
    assert "(1/pi)" in per_rad["convention"] and "one-sided per Hz" in per_hz["convention"]


@pytest.mark.parametrize("method", ["paper", "rms"])
def test_wz_names_its_form(capsys, method):
    code, out, _ = run(capsys, "wz", "--speeds", "160", "--method", method)
    assert code == 0 and out.splitlines()[0].startswith(f"Sperling Wz, {method} form")
    assert ("Ga^1.5 B^3" if method == "paper" else "weighted r.m.s.") in out.splitlines()[0]
    data = run_json(capsys, "wz", "--speeds", "160", "--method", method)
    assert data["method"] == method and data["method_description"].startswith(method)


@pytest.mark.parametrize("command", ["wz", "psd", "frf"])
def test_help_says_where_x_is_measured_from(capsys, command):
    code, out, _ = run(capsys, command, "--help")
    assert code == 0 and "rear end" in " ".join(out.split())


def test_version_is_the_package_version_without_installed_metadata(capsys):
    import railride

    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"railride, version {railride.__version__}"


def test_params_names_the_library_spectra_with_a_line_that_works_uncommented(capsys, tmp_path):
    """``railride params`` shows a newcomer the ``spectrum = NAME`` key of ``[track]``: the commented
    line, uncommented in place of ``quality``, selects that library spectrum."""
    code, out, _ = run(capsys, "params")
    assert code == 0
    hint = [line for line in out.splitlines() if line.startswith('# spectrum = "fra-4"')]
    assert len(hint) == 1 and "railride track show --list" in hint[0]
    text = out.replace('quality = "low"', "#").replace(hint[0], hint[0][2:])
    path = tmp_path / "fra.toml"
    path.write_text(text)
    assert load_config(path).track.name == "fra-4"


@pytest.mark.parametrize(("index", "unit"), [("nmv_z", "[-]"), ("a_w", "[m/s^2]")], ids=["dimensionless", "m_s2"])
def test_map_summary_prints_the_unit_as_every_other_table(capsys, tmp_path, index, unit):
    """``railride map`` writes a dimensionless index's unit as [-] (it printed [1])."""
    code, out, _ = run(capsys, "map", "--out", str(tmp_path / index), "--index", index, "--speeds", "120",
                       "--step", "4")
    assert code == 0 and out.startswith(f"{index} {unit} over ")


UNIT_CASES = {
    "modes": ["modes"],
    "wz": ["wz", "--speeds", "80,160", "--index", "all"],
    "psd": ["psd", "--speed", "160", "--fmax", "5", "--df", "1"],
    "psd-per-hz": ["psd", "--speed", "160", "--per-hz", "--fmax", "5", "--df", "1"],
    "frf": ["frf", "--speed", "120", "--fmax", "5", "--df", "1"],
    "track-show": ["track", "show", "paper-low", "fra-4", "sncf-good"],
    "track-list": ["track", "show", "--list"],
    "map": ["map", "--speeds", "120,160", "--index", "nmv_z", "--step", "4", "--out", "map"],
    "stability": ["stability", str(EXAMPLES / "karnopp_wheelset.toml"), "--speeds", "100:300:50"],
    "stability-map": ["stability", str(EXAMPLES / "bogie_fixed_frame.toml"), "--conicity", "0.1,0.2", "--speeds",
                      "100:400:50"],
    "stability-simulate": ["stability", str(EXAMPLES / "bogie_fixed_frame.toml"), "--simulate", "300",
                           "--initial", "leading wheelset.y=0.001", "--duration", "4"],
    "track-analyze": ["track", "analyze", "prof.csv"],
    "analyze": ["analyze", "rec.csv", "--column", "ay,az", "--direction", "y,z"],
    "optimize": ["optimize", "--vary", "secondary_vertical_damping=10e3:120e3", "--speeds", "80,240", "--index", "rq"],
}


def _unitless(node, units, path=(), covered=False):
    """The paths of the numbers in a JSON document without a unit. A number has one when its key or an
    enclosing object's key is in ``units`` (``"points": {"M": 12.35}``), or its object states it: a
    ``units`` object of its own, or a ``unit`` (a row of a table: its numbers are in that unit)."""
    if isinstance(node, dict):
        local = node.get("units") if isinstance(node.get("units"), dict) else {}
        row = isinstance(node.get("unit"), str)
        return [p for k, v in node.items() if k != "units"
                for p in _unitless(v, units, path + (k,), covered or k in units or k in local
                                   or (row and not isinstance(v, dict)))]
    if isinstance(node, list):
        return [p for v in node for p in _unitless(v, units, path, covered)]
    if isinstance(node, (int, float)) and not isinstance(node, bool) and not covered:
        return [".".join(path)]
    return []


@pytest.mark.parametrize("name", list(UNIT_CASES), ids=list(UNIT_CASES))
def test_every_json_states_the_unit_of_every_number(capsys, tmp_path, monkeypatch, name):
    """Issue 20: ``--json`` gains a ``units`` object for every value it prints, in the registry's spellings."""
    monkeypatch.chdir(tmp_path)
    t = np.arange(0.0, 20.0, 1 / 200)
    np.savetxt("rec.csv", np.c_[t, 0.2 * np.sin(4 * np.pi * t), 9.81 + 0.3 * np.sin(8 * np.pi * t)], delimiter=",",
               header="t,ay,az", comments="")
    x = np.arange(0.0, 2000.0, 0.25)
    np.savetxt("prof.csv", np.c_[x, np.random.default_rng(1).standard_normal(x.size)], delimiter=",",
               header="x_m,eta_mm", comments="")
    data = run_json(capsys, *UNIT_CASES[name])
    missing = sorted(set(_unitless(data, data["units"])))
    assert not missing, f"numbers without a unit: {missing}"
    assert all(u.isascii() and "²" not in u and u != "-" for u in data["units"].values())
