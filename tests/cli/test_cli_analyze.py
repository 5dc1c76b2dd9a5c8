"""railride analyze: output schema and values, the PNG, and one clear line with status 2 for every bad file."""

import json
import math
import os
import stat

import numpy as np
import pandas as pd
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.comfort import en12299_2009 as en
from railride.comfort import iso2631_1997 as iso
from railride.comfort.sperling import sperling_rq

FS = 200.0


def run(capsys, *args):
    code = run_main(cli, [str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def _sines(seconds=320.0, fs=FS):
    t = np.arange(int(round(seconds * fs))) / fs
    return pd.DataFrame({"t": t, "ax": 0.1 * np.sin(2 * np.pi * 1.0 * t), "ay": 0.2 * np.sin(2 * np.pi * 2.0 * t),
                         "az": 9.81 + 0.3 * np.sin(2 * np.pi * 4.0 * t)})


@pytest.fixture(scope="module")
def three_axis(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "run.csv"
    _sines().to_csv(path, index=False)
    return path


def _n_mv_expected():
    amp = {"x": (0.1, 1.0), "y": (0.2, 2.0), "z": (0.3, 4.0)}
    s = 0.0
    for d, (a, f) in amp.items():
        w = float(en.WEIGHTINGS[en.DIRECTION_WEIGHTING[d]].magnitude(f))
        s += (a * w / math.sqrt(2)) ** 2
    return 6 * math.sqrt(s)


def test_json_three_axes(capsys, three_axis):
    code, out, err = run(capsys, "analyze", three_axis, "--column", "ax,ay,az", "--direction", "x,y,z", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"source", "reading", "fs_hz", "duration_s", "segment_s", "realisation", "channels",
                         "en12299_mean_comfort", "notes", "units"}
    assert data["fs_hz"] == pytest.approx(FS) and data["duration_s"] == pytest.approx(320.0)
    assert [c["column"] for c in data["channels"]] == ["ax", "ay", "az"]
    z = data["channels"][2]
    assert set(z) == {"column", "direction", "wz", "wz_segment_s", "iso2631_1", "en12299"}
    assert z["wz"]["rq_fft"] == pytest.approx(float((30 * sperling_rq(4.0)) ** 0.3), rel=1e-9)
    assert data["channels"][0]["wz"] is None
    mc = data["en12299_mean_comfort"]
    assert mc["n_zones"] == 1 and mc["n_mv"][0] == pytest.approx(_n_mv_expected(), rel=1e-6)
    assert mc["n_mv_rating"] == [en.comfort_rating(_n_mv_expected())] == ["comfortable"]
    assert z["iso2631_1"]["basic_method_sufficient"] is True


def test_table_and_csv(capsys, three_axis):
    code, out, _ = run(capsys, "analyze", three_axis, "--column", "ax,ay,az")
    assert code == 0
    assert f"N_MV (1 zone(s) of 300 s): {_n_mv_expected():.3g} (comfortable)" in out and "wz_rq_fft" in out
    code, out, _ = run(capsys, "analyze", three_axis, "--column", "az", "--csv")
    assert code == 0
    assert out.splitlines()[0].startswith("column,dir,wz_rq_fft") and len(out.splitlines()) == 2


def test_vertical_only_and_short_zone(capsys, tmp_path):
    path = tmp_path / "z.csv"
    _sines(40.0)[["t", "az"]].to_csv(path, index=False)
    code, out, _ = run(capsys, "analyze", path, "--json")
    data = json.loads(out)
    assert code == 0 and data["en12299_mean_comfort"] is None
    assert any("300 s" in n for n in data["notes"])
    code, out, _ = run(capsys, "analyze", path, "--zone", "40", "--json")
    mc = json.loads(out)["en12299_mean_comfort"]
    w = float(en.WEIGHTINGS["Wb"].magnitude(4.0))
    assert mc["n_mv"] is None and mc["parts"]["z"][0] == pytest.approx(6 * 0.3 * w / math.sqrt(2), rel=1e-6)


def test_fs_option_and_iir(capsys, tmp_path):
    path = tmp_path / "nofs.parquet"
    _sines(30.0)[["az"]].to_parquet(path)
    code, out, err = run(capsys, "analyze", path, "--fs", FS, "--realisation", "periodic", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["realisation"] == "periodic" and data["fs_hz"] == FS
    code, out, err = run(capsys, "analyze", path, "--fs", FS, "--realisation", "iir", "--json")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "fs = 200 Hz is too low for realisation 'iir'" in err and "fs >= 498 Hz" in err


def test_plot_is_written_atomically_with_the_umask_mode(capsys, three_axis, tmp_path):
    """mkstemp's 0o600 is not kept: the PNG gets 0o666 & ~umask like any new file."""
    png = tmp_path / "out.png"
    old = os.umask(0o022)
    try:
        code, _, err = run(capsys, "analyze", three_axis, "--column", "ax,ay,az", "--plot", png)
    finally:
        os.umask(old)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(os.listdir(tmp_path)) == ["out.png", "railride-manifest.json"]      # no temporary file left
    assert stat.S_IMODE(png.stat().st_mode) == 0o644
    mine = tmp_path / "mine.png"
    mine.write_bytes(b"user's")
    code, _, err = run(capsys, "analyze", three_axis, "--column", "ax,ay,az", "--plot", mine)
    assert code == 2 and "mine.png' exists and was not written by railride" in err and mine.read_bytes() == b"user's"


def test_datetime_time_column(capsys, tmp_path):
    """A Parquet time column of time stamps gives the sampling rate from its uniform step."""
    frame = _sines(12.0)[["t", "az"]]
    frame["t"] = pd.Timestamp("2025-05-01 10:00") + pd.to_timedelta(frame["t"], unit="s")
    frame.to_parquet(tmp_path / "stamped.parquet")
    code, out, err = run(capsys, "analyze", tmp_path / "stamped.parquet", "--json")
    assert code == 0, err
    assert json.loads(out)["fs_hz"] == pytest.approx(FS, rel=1e-9)


def _write(tmp_path, name, frame=None, text=None):
    path = tmp_path / name
    if text is not None:
        path.write_text(text)
    elif name.endswith(".parquet"):
        frame.to_parquet(path)
    else:
        frame.to_csv(path, index=False)
    return path


def _bad_cases():
    base = _sines(12.0)
    csv = base.to_csv(index=False).splitlines()
    cells = csv[:5] + [csv[5].replace(csv[5].split(",")[3], "abc")] + csv[6:]
    gap = csv[:7] + [",".join(csv[7].split(",")[:3] + [""])] + csv[8:]
    down = base.copy()
    down.loc[100, "t"] = down.loc[98, "t"]
    uneven = base.copy()
    uneven.loc[100:, "t"] += 0.5 / FS
    slow = _sines(12.0, fs=50.0)
    g = base.copy()
    g["az"] = g["az"] / 9.80665
    huge = base.assign(az=base.az * 1e198)
    inf = csv[:9] + [",".join(csv[9].split(",")[:3] + ["inf"])] + csv[10:]
    return [
        ("missing column", "r.csv", base, None, ["--column", "aq"], "column = 'aq' is invalid"),
        ("non-numeric cell", "r.csv", None, "\n".join(cells), [], "row 5 (line 6): 'abc' is not a number"),
        ("NaN gap", "r.csv", None, "\n".join(gap), [], "NaN/empty cell(s), the first at row 7"),
        ("NaN gap parquet", "r.parquet", base.assign(az=base.az.where(base.index != 9)), None, [], "first at row 10"),
        ("decreasing time", "r.csv", down, None, [], "time column t decreases at row 101"),
        ("non-uniform time", "r.csv", uneven, None, [], "is not uniform"),
        ("too short", "r.csv", _sines(3.0), None, [], "record length = 3 s is invalid: allowed is >= 5 s"),
        ("sampling rate too low", "r.csv", slow, None, [], "sampling rate = 50 Hz is invalid: allowed is > 60 Hz"),
        ("looks like g", "r.csv", g, None, [], "looks like g"),
        ("unknown suffix", "r.txt", None, "t,az\n0,1\n", [], "allowed is a .csv or .parquet file"),
        ("fs and time column", "r.csv", base, None, ["--fs", "200", "--time-column", "t"], "both given"),
        ("no sampling rate", "r.csv", base[["az"]], None, [], "pass --fs HZ or --time-column NAME"),
        ("direction count", "r.csv", base, None, ["--column", "ax,az", "--direction", "z"], "one per column"),
        ("unknown direction", "r.csv", base.rename(columns={"az": "vert"}), None, ["--column", "vert"],
         "direction of column vert"),
        ("bad direction", "r.csv", base, None, ["--column", "az", "--direction", "up"], "'up'"),
        ("bad segment", "r.csv", base, None, ["--segment", "abc"], "segment = 'abc'"),
        ("bad zone", "r.csv", _sines(320.0), None, ["--zone", "7"], "zone = 7.0 s is invalid"),
        ("bad plot suffix", "r.csv", base, None, ["--plot", "out.jpg"], "ending in .png"),
        ("plot folder missing", "r.csv", base, None, ["--plot", "nowhere/out.png"], "existing folder"),
        ("unreadable parquet", "r.parquet", None, "not parquet at all", [], "cannot be read as PARQUET"),
        ("values around 1e200", "r.csv", huge, None, [], "more than 1000 m/s^2 (102 g)"),
        ("values around 1e200 in m/s2", "r.csv", huge, None, ["--units", "m/s2"], "overflow the comfort indices"),
        ("mm/s2 with gravity", "r.parquet", base.assign(az=base.az * 1000), None, [], "mm/s^2? divide by 1000"),
        ("infinite cell", "r.csv", None, "\n".join(inf), [], "1 infinite cell(s), the first at row 9 (line 10)"),
        ("constant column", "r.csv", base.assign(az=0.5), None, [], "column az is constant"),
        ("boolean column", "r.parquet", base.assign(az=base.az > 9.81), None, [], "type = bool is invalid"),
        ("column twice", "r.csv", base, None, ["--column", "az,az"], "az given twice"),
        ("segment inf", "r.csv", base, None, ["--segment", "inf"], "segment = inf s is invalid"),
        ("zone inf", "r.csv", base, None, ["--zone", "inf"], "zone = inf s is invalid"),
        ("plot is a folder", "r.csv", base, None, ["--plot", "d.png"], "a file, not a folder"),
        ("plot under a file", "r.csv", base, None, ["--plot", "r.csv/x.png"], "is a file"),
    ]


BAD = _bad_cases()


@pytest.mark.parametrize("label, name, frame, text, extra, message", BAD, ids=[b[0] for b in BAD])
def test_bad_files_give_one_line_and_status_2(capsys, tmp_path, monkeypatch, label, name, frame, text, extra,
                                              message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "d.png").mkdir()
    path = _write(tmp_path, name, frame, text)
    before = sorted(os.listdir(tmp_path))
    code, out, err = run(capsys, "analyze", path, *extra)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railride: error: ")
    assert message in lines[0]
    assert sorted(os.listdir(tmp_path)) == before                 # nothing half-written


def test_missing_file(capsys, tmp_path):
    code, out, err = run(capsys, "analyze", tmp_path / "none.csv")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and "does not exist" in err
    (tmp_path / "folder.csv").mkdir()
    code, out, err = run(capsys, "analyze", tmp_path / "folder.csv")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and "is a directory: allowed is a regular file" in err


def test_text_names_each_wz_form_with_its_factor_and_rating(capsys, three_axis):
    """The text output rates every Wz (Sperling's verbal scales) and names the form, with its factor to the paper
    form: (4 Gamma(5/2)/sqrt(5))^(1/10) = 1.0905 for the fft form, 2^0.15 = 1.1096 for psd/rms; --paper-form
    adds the paper form's columns and the measured ratios."""
    from railride.comfort.sperling import ride_quality_rating, sperling_rq

    code, out, err = run(capsys, "analyze", three_axis, "--column", "ax,ay,az", "--direction", "x,y,z")
    assert code == 0, err
    assert "wz_rq_paper" not in out
    assert "about 1.0905 x paper form" in out and "2^0.15 = 1.1096 x rms form" in out
    rq = float((30 * sperling_rq(4.0)) ** 0.3)
    assert f"RQ {rq:.3f} ({ride_quality_rating(rq)})" in out
    code, out, err = run(capsys, "analyze", three_axis, "--column", "ax,ay,az", "--direction", "x,y,z", "--paper-form")
    assert code == 0, err
    header = out.splitlines()[0].split()
    assert header[2:8] == ["wz_rq_fft", "wz_rc_fft", "wz_rq_psd", "wz_rc_psd", "wz_rq_paper", "wz_rc_paper"]
    line = next(t for t in out.splitlines() if t.strip().startswith("az: RQ") and "paper form here" in t)
    assert "(x" in line


@pytest.mark.parametrize("scale, units, said", [
    (1.0, "auto", None),                               # a plausible floor: r.m.s. 0.07-0.21 m/s^2
    (1000.0, "auto", "is above 1 g (9.81 m/s^2)"),     # mm/s^2 read as m/s^2
    (1000.0, "m/s2", "is above 1 g (9.81 m/s^2)"),     # the same, units given: still said, not refused
    (0.004 / 9.80665, "auto", "looks like g"),         # a quiet record in g (r.m.s. 0.0003-0.0009 "m/s^2")
    (0.004 / 9.80665, "g", None),                      # the same read in g: converted, plausible
], ids=["plausible", "mm-as-m", "mm-units-given", "g-as-m", "g-read-as-g"])
def test_implausible_levels_give_a_note_to_check_the_units(capsys, tmp_path, scale, units, said):
    """A carbody floor column above 1 g r.m.s., or below 0.001 m/s^2 r.m.s. with a peak below 0.01 m/s^2 read as
    m/s^2, gives one note per column on stderr naming it and --units; the analysis is the same (status 0)."""
    frame = _sines()
    frame["az"] -= 9.81
    for c in ("ax", "ay", "az"):
        frame[c] *= scale
    path = tmp_path / "rec.csv"
    frame.to_csv(path, index=False)
    code, out, err = run(capsys, "analyze", path, "--column", "ax,ay,az", "--units", units, "--json")
    assert code == 0, err
    a_w = json.loads(out)["channels"][2]["iso2631_1"]["a_w_m_s2"]
    notes = [line for line in err.splitlines() if "check --units" in line]
    if said is None:
        assert notes == []
    else:
        assert [line.split(":")[0] for line in notes] == ["column ax", "column ay", "column az"]
        assert all(said in line for line in notes)
    w = float(iso.WEIGHTINGS["Wk"].magnitude(4.0))                                    # the az sine: 0.3 at 4 Hz
    want = 0.3 * scale * (9.80665 if units == "g" else 1.0) * w / math.sqrt(2)
    assert a_w == pytest.approx(want, rel=2e-3)
