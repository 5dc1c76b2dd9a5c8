"""``railride stability CASE --simulate SPEED --initial NAME=VALUE``: the run against the eigenvalue, files, refusals."""

import json

import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.stability.cases import EXAMPLES

KARNOPP = str(EXAMPLES / "karnopp_wheelset.toml")
BOGIE = str(EXAMPLES / "bogie_fixed_frame.toml")


def run(capsys, *args):
    code = run_main(cli, [str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_compares_the_run_with_the_eigenvalue(capsys):
    code, out, err = run(capsys, "stability", KARNOPP, "--simulate", "180", "--initial", "wheelset.y=0.001", "--json")
    assert code == 0, err
    data = json.loads(out)
    re, im = data["least_damped_mode"]["eigenvalue"]
    assert data["least_damped_mode"]["name"] == "wheelset hunting" and re > 0
    assert data["time_domain"]["growth_rate_1_s"] == pytest.approx(re, rel=1e-6)
    assert data["time_domain"]["frequency_hz"] == pytest.approx(im / (2 * 3.141592653589793), rel=1e-6)
    assert abs(data["relative_difference"]["growth_rate"]) < 1e-6
    assert data["critical_speed_kmh"] == pytest.approx(174.81, abs=0.01)
    assert data["initial"] == {"wheelset.y": 0.001} and data["duration_s"] == 10.0


def test_table_csv_and_plot(capsys, tmp_path):
    csv, png = tmp_path / "run.csv", tmp_path / "run.png"
    code, out, err = run(capsys, "stability", BOGIE, "--simulate", "340", "--initial", "leading wheelset.y=0.001",
                         "--duration", "4", "--dt", "0.002", "--csv", csv, "--plot", png)
    assert code == 0, err
    assert "growth_rate_1_s" in out and "bogie hunting) decays" in out and "linear critical speed 350.6 km/h" in out
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("time_s,frame.y_m,frame.yaw_rad,leading wheelset.y_m") and len(lines) == 2002
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args, pattern", [
    (["--initial", "wheelset.y=0.001"], "--initial = wheelset.y=... is invalid: allowed is only with --simulate"),
    (["--duration", "5"], "--duration = 5 s is invalid: allowed is only with --simulate"),
    (["--simulate", "170"], "--initial = missing is invalid: allowed is COORDINATE=VALUE with --simulate, a "
                            "coordinate of the case: wheelset.y, wheelset.yaw"),
    (["--simulate", "170", "--initial", "wheel.y=0.001"], "initial = 'wheel.y' is invalid"),
    (["--simulate", "170", "--initial", "wheelset.y"], "--initial = 'wheelset.y' is invalid"),
    (["--simulate", "170", "--initial", "wheelset.y=x"], "--initial wheelset.y = 'x' is invalid: allowed is a number [m or rad]"),
    (["--simulate", "0", "--initial", "wheelset.y=0.001"], "speed = 0"),
    (["--simulate", "170", "--initial", "wheelset.y=0.001", "--conicity", "0.1"], "not with --conicity"),
    (["--simulate", "170", "--initial", "wheelset.y=0.001", "--duration", "0.2"],
     "duration_s = 0.2 s is invalid: allowed is > 0.33"),
    (["--simulate", "170", "--initial", "wheelset.y=0.001", "--dt", "1"], "dt_s = 1.0 s is invalid"),
], ids=["initial-alone", "duration-alone", "no-initial", "unknown", "no-value", "bad-value", "speed", "conicity",
        "too-short", "coarse-dt"])
def test_refusals_are_one_line_and_write_nothing(capsys, tmp_path, monkeypatch, args, pattern):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "stability", KARNOPP, *args, "--csv", "r.csv", "--plot", "r.png")
    assert code == 2 and err.count("\n") == 1 and pattern in err and "Traceback" not in err, err
    assert list(tmp_path.iterdir()) == []
