"""`railride sweep`, `sweep-report` and `optimize` from the command line."""

import json
import shutil
import textwrap
from pathlib import Path

import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.comfort.seat import read_seat
from railride.config import default_config
from railride.frequency.sweep import speed_sweep
from railride.model.parameters import PAPER_VEHICLE
from railride.study.runner import open_results

BENDING = [6.0, 8.0, 10.0]


def run(capsys, *args):
    code = run_main(cli, [str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def write_study(path, engine="fast", extra=""):
    path.write_text(textwrap.dedent(f"""\
        [study]
        speeds = "20:250:10"
        points = ["M", "B1", "B2"]
        engine = "{engine}"
        {extra}
        [parameters]
        bending_frequency = {BENDING}
        """))
    return path


@pytest.mark.parametrize("engine,rtol", [("fast", 0.0), ("reference", 1e-8)], ids=["fast-exact", "reference-batched"])
def test_a_swept_parameter_equals_separate_wz_runs(capsys, tmp_path, engine, rtol):
    study = write_study(tmp_path / "bending.toml", engine)
    code, out, err = run(capsys, "sweep", study, "--out", tmp_path / "res", "--workers", "1")
    assert code == 0, err
    ds = open_results(tmp_path / "res")
    assert ds["bending_frequency"].values.tolist() == BENDING
    for k, hz in enumerate(BENDING):
        code, out, err = run(capsys, "wz", "--bending-frequency", hz, "--json")
        assert code == 0, err
        wz = json.loads(out)
        assert ds["speed"].values.tolist() == wz["speeds_kmh"]
        for point, values in wz["points"].items():
            got = ds["value"].sel(set=k, point=point)
            for q, key in (("wz_rq", "wz_rq"), ("wz_rc", "wz_rc"), ("rms", "rms_m_s2")):
                np.testing.assert_allclose(got.sel(quantity=q).values, values[key], rtol=rtol, atol=0)


def test_sweep_refuses_a_changed_study_and_fresh_accepts_it(capsys, tmp_path):
    study = write_study(tmp_path / "s.toml")
    out_dir = tmp_path / "res"
    assert run(capsys, "sweep", study, "--out", out_dir, "--workers", "1")[0] == 0
    code, out, err = run(capsys, "sweep", study, "--out", out_dir, "--workers", "1")
    assert code == 0 and "computed 0 chunks, 1 from an earlier run" in out
    write_study(study, extra="method = \"rms\"")
    code, out, err = run(capsys, "sweep", study, "--out", out_dir)
    assert code == 2 and err.count("\n") == 1 and "different study" in err and "Traceback" not in err
    assert run(capsys, "sweep", study, "--out", out_dir, "--fresh", "--workers", "1")[0] == 0
    assert json.loads(open_results(out_dir).attrs["study_json"])["method"] == "rms"


@pytest.mark.parametrize("body,needle", [
    ('[study]\nspeeds = [100]\n[parameters]\nwheel_radius = [0.4]\n', "unknown parameter 'wheel_radius'"),
    ('[study]\nspeeds = [100]\n[parameters]\nprimary_damping = [-1.0]\n', "primary_damping.values = -1.0 N s/m"),
    ('[study]\nspeeds = [100]\n[parameters]\nprimary_damping = { start = 2, stop = 1, step = 1 }\n', "empty range"),
    ('[study]\nspeeds = [100]\n[design]\nmethod = "lhs"\nsamples = 8\n'
     '[parameters]\nprimary_damping = { bounds = [1e4, 2e4] }\n', "needs a seed"),
    ('[study\n', "not valid TOML"),
], ids=["unknown-parameter", "invalid-vehicle", "empty-range", "count-without-seed", "bad-toml"])
def test_bad_studies_fail_before_any_work(capsys, tmp_path, body, needle):
    study = tmp_path / "bad.toml"
    study.write_text(body)
    code, out, err = run(capsys, "sweep", study, "--out", tmp_path / "res")
    assert code == 2 and needle in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "res").exists()


def test_sweep_report_on_a_grid(capsys, tmp_path):
    study = tmp_path / "grid.toml"
    study.write_text(textwrap.dedent("""\
        [study]
        speeds = [60, 140, 220]
        points = ["M", "B1"]
        [parameters]
        secondary_vertical_damping = [20e3, 34.28e3, 50e3]
        bending_frequency = [7.0, 8.0, 10.0]
        """))
    assert run(capsys, "sweep", study, "--out", tmp_path / "res", "--workers", "1")[0] == 0
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--json")
    assert code == 0, err
    rep = json.loads(out)
    names = [r["parameter"] for r in rep["ranking"]]
    assert names[0] == "secondary_vertical_damping" and len(names) == 2
    files = {p.split("/")[-1] for p in rep["files"]}
    assert {"ranking.csv", "oat.csv", "extremes.csv", "oat.png", "wz_best_worst.png",
            "contour_secondary_vertical_damping__bending_frequency.png"} <= files
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--contour", "bending_frequency,wheelset_mass")
    assert code == 2 and "contour parameter 'wheelset_mass'" in err


def test_sweep_report_on_a_saltelli_study_writes_sobol_indices(capsys, tmp_path):
    study = tmp_path / "s.toml"
    study.write_text(textwrap.dedent("""\
        [study]
        speeds = [80, 200]
        points = ["M"]
        outputs = ["wz_rq", "wz_rc"]
        [design]
        method = "saltelli"
        samples = 8
        seed = 11
        [parameters]
        secondary_vertical_damping = { bounds = [15e3, 60e3] }
        bending_frequency = { bounds = [7.0, 11.0] }
        """))
    assert run(capsys, "sweep", study, "--out", tmp_path / "res", "--workers", "1")[0] == 0
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--quantity", "wz_rc", "--point", "m",
                         "--out", tmp_path / "rep")
    assert code == 0, err
    assert (tmp_path / "rep" / "sobol.csv").exists() and (tmp_path / "rep" / "sobol.png").exists()
    assert "ST" in out and "at M" in out


def test_optimize_json(capsys):
    code, out, err = run(capsys, "optimize", "--vary", "secondary_vertical_damping=10e3:120e3",
                         "--speeds", "80,160,240", "--index", "rq", "--json")
    assert code == 0, err
    r = json.loads(out)
    p = r["parameters"][0]
    # an independent dense scan of the objective (max over speed of Wz RQ at M) with speed_sweep
    xs = np.linspace(10e3, 120e3, 56)
    scan = np.array([speed_sweep(PAPER_VEHICLE.replace(secondary_vertical_damping=float(x)), [80.0, 160.0, 240.0],
                                 ["M"]).wz_rq.max() for x in xs])
    i = int(np.argmin(scan))
    assert r["optimum_reference_engine"] <= scan[i] * (1 + 1e-3)
    assert abs(p["optimum"] - xs[i]) <= xs[1] - xs[0]
    assert r["base"] == pytest.approx(speed_sweep(PAPER_VEHICLE, [80.0, 160.0, 240.0], ["M"]).wz_rq.max(), rel=1e-3)


@pytest.mark.parametrize("args,needle", [
    (["--vary", "primary_damping"], "NAME=LOW:HIGH"),
    (["--vary", "primary_damping=1:x"], "--vary primary_damping = 'x' is invalid: allowed is a number [N s/m]"),
    (["--vary", "primary_damping=1:2", "--vary", "primary_damping=1:3"], "twice"),
    (["--vary", "primary_damping=1e4:2e4", "--index", "en12299"], "index"),
    (["--vary", "primary_damping=1e4:2e4", "--speeds", "0"], "speed"),
], ids=["no-bounds", "not-a-number", "twice", "index", "speed"])
def test_optimize_bad_input(capsys, args, needle):
    code, out, err = run(capsys, "optimize", *args)
    assert code == 2 and needle in err and err.count("\n") == 1


def test_optimize_json_with_a_parameter_on_its_bound(capsys):
    """The optimum of the secondary stiffness sits on a bound: delta_up/down there is JSON null, not NaN."""
    code, out, err = run(capsys, "optimize", "--vary", "secondary_vertical_damping=15e3:80e3",
                         "--vary", "secondary_vertical_stiffness=0.6e6:2.0e6", "--speeds", "80,160,240", "--json")
    assert code == 0, err
    params = json.loads(out)["parameters"]
    on_bound = [p for p in params if p["bound"]]
    assert on_bound and all((p["delta_up"] is None) == (p["bound"] == "upper") for p in params)
    assert all((p["delta_down"] is None) == (p["bound"] == "lower") for p in params)


def test_optimize_refuses_bad_seed_and_plot_path_before_any_work(capsys, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    vary = ["--vary", "primary_damping=1e4:2e4", "--speeds", "100"]
    for args, needle in ((["--seed", "-1"], "--seed = -1"), (["--plot", afile / "x.png"], "is a file"),
                         (["--plot", tmp_path], "is a directory")):
        code, out, err = run(capsys, "optimize", *vary, *args)
        assert code == 2 and needle in err and err.count("\n") == 1 and "Traceback" not in err
    code, out, err = run(capsys, "optimize", *vary, "--plot", tmp_path / "wz.png")
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "railride-manifest.json", "wz.png"]  # no temp
    (tmp_path / "mine.png").write_text("x")
    code, out, err = run(capsys, "optimize", *vary, "--plot", tmp_path / "mine.png")      # refused before the work
    assert code == 2 and "mine.png' exists and was not written by railride" in err and err.count("\n") == 1
    assert (tmp_path / "mine.png").read_text() == "x"
    assert (tmp_path / "wz.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sweep_report_refuses_bad_dpi_and_unusable_folders(capsys, tmp_path):
    study = tmp_path / "tiny.toml"
    study.write_text('[study]\nspeeds = [100]\npoints = ["M"]\n[parameters]\nprimary_damping = [2e4, 3e4]\n')
    assert run(capsys, "sweep", study, "--out", tmp_path / "res", "--workers", "1")[0] == 0
    afile = tmp_path / "afile"
    afile.write_text("x")
    for args, needle in ((["--dpi", "100000"], "dpi = 100000"), (["--dpi", "5"], "from 30 to 1200"),
                         (["--out", afile / "rep"], "is a file"), (["--out", afile], "is a file")):
        code, out, err = run(capsys, "sweep-report", tmp_path / "res", *args)
        assert code == 2 and needle in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "res" / "report_wz_rq_worst").exists()                     # nothing half-written
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--out", tmp_path / "rep", "--dpi", "30")
    assert code == 0, err
    assert not [p for p in (tmp_path / "rep").iterdir() if p.name.startswith(".")]     # written atomically


SEAT_FILE = Path(__file__).resolve().parents[2] / "examples" / "seat.toml"
BASE_DAMPING = 34.28e3
"""The default coach's secondary vertical damping [N s/m]: the study's first set is the base vehicle."""


def test_a_study_with_a_seat_sweeps_and_reports_nva(capsys, tmp_path):
    """``study.seat`` relative to the study file; the base set's N_VA is ``railride wz --index nva --seat``'s."""
    assert default_config().vehicle.secondary_vertical_damping == BASE_DAMPING
    shutil.copy(SEAT_FILE, tmp_path / "my-seat.toml")
    study = tmp_path / "seated.toml"
    study.write_text('[study]\nspeeds = [120, 200]\npoints = ["M", "B1"]\noutputs = ["nva"]\nseat = "my-seat.toml"\n'
                     f"[parameters]\nsecondary_vertical_damping = [{BASE_DAMPING}, 45e3]\n")
    code, out, err = run(capsys, "sweep", study, "--out", tmp_path / "res", "--workers", "1")
    assert code == 0, err
    ds = open_results(tmp_path / "res")
    code, out, err = run(capsys, "wz", "--index", "nva", "--seat", SEAT_FILE, "--speeds", "120,200", "--points", "M,B1",
                         "--json")
    assert code == 0, err
    wz = json.loads(out)["points"]
    for p in ("M", "B1"):
        np.testing.assert_allclose(ds["value"].sel(set=0, point=p, quantity="nva").values, wz[p]["nva"], rtol=1e-12)
    assert not np.allclose(ds["value"].sel(set=1, quantity="nva").values, ds["value"].sel(set=0, quantity="nva").values)
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--quantity", "nva")
    assert code == 0, err
    assert out.splitlines()[0].startswith("parameters ranked by their effect on max nva over speed at the worst point")
    assert out.splitlines()[0].endswith("; seat illustrative cushioned seat)")


def test_optimize_index_nva_reports_speed_sweeps_base_maximum(capsys):
    speeds = [120.0, 200.0]
    code, out, err = run(capsys, "optimize", "--index", "nva", "--seat", SEAT_FILE, "--vary",
                         "secondary_vertical_damping=20e3:60e3", "--speeds", "120,200", "--point", "M", "--json")
    assert code == 0, err
    data = json.loads(out)
    cfg = default_config()
    ref = speed_sweep(cfg.vehicle, speeds, ["M"], track=cfg.track, indices=["nva"], seat=read_seat(SEAT_FILE))
    assert data["index"] == "nva" and data["base"] == pytest.approx(ref.indices["nva"].max(), rel=1e-12)
    assert data["optimum"] <= data["base"] and data["seat"].startswith("seat illustrative cushioned seat: pan_z")
    code, out, err = run(capsys, "optimize", "--index", "nva", "--seat", SEAT_FILE, "--vary",
                         "secondary_vertical_damping=20e3:60e3", "--speeds", "120", "--point", "M")
    assert code == 0, err
    assert out.splitlines()[0].startswith("minimise max over 1 speeds of N_VA at M: base ")
    assert out.splitlines()[1].startswith("seat illustrative cushioned seat: pan_z one-DOF")


@pytest.mark.slow
def test_optimize_stability_subject_to_nva(capsys):
    code, out, err = run(capsys, "optimize", "--stability", "paper_coach", "--vary", "dampers.yaw_damping=100e3:800e3",
                         "--subject-to", "nva<=1.5", "--seat", SEAT_FILE, "--comfort-speeds", "120,200",
                         "--speeds", "100:500:50", "--point", "M", "--json")
    assert code == 0, err
    (c,) = json.loads(out)["constraints"]
    ref = speed_sweep(default_config().vehicle, [120.0, 200.0], ["M"], track=default_config().track, indices=["nva"],
                      seat=read_seat(SEAT_FILE)).indices["nva"]
    assert c["index"] == "nva" and c["base"] == pytest.approx(ref.max(), rel=1e-12)
    assert c["satisfied"] and c["optimum"] <= 1.5 * (1 + 1e-3) and c["seat"].startswith("seat illustrative")


@pytest.mark.parametrize("args, message", [
    (["--index", "nva"], "--index = nva is invalid: allowed is nva with --seat FILE only (it needs a seat "
                         "transmissibility: --seat FILE of railride wz, map or optimize gives it)"),
    (["--index", "rq", "--seat", "SEAT"], "--seat = 'SEAT' is invalid: allowed is only with --index nva (the --index "
                                          "is wz_rq, rated on the floor)"),
    (["--stability", "paper_coach", "--seat", "SEAT"], "--seat = 'SEAT' is invalid: allowed is only with a limit "
                                                       "--subject-to nva<=LIMIT (no --subject-to is given)"),
    (["--stability", "paper_coach", "--subject-to", "wz_rc_y<=2.5", "--seat", "SEAT"],
     "allowed is only with a limit --subject-to nva<=LIMIT (the --subject-to is wz_rc_y, rated on the floor)"),
    (["--stability", "paper_coach", "--subject-to", "nva<=1.5"],
     "--subject-to = nva is invalid: allowed is nva with --seat FILE only"),
    (["--index", "nva", "--seat", "no-such-seat.toml"], "seat file 'no-such-seat.toml' does not exist"),
    (["--subject-to", "nva<=1.5", "--seat", "SEAT"], "--subject-to = 'nva<=1.5' is invalid: allowed is only with "
                                                     "--stability VEHICLE"),
], ids=["nva-without-seat", "seat-without-nva", "stability-seat-without-limit", "seat-with-a-floor-limit",
        "limit-nva-without-seat", "missing-seat-file", "limit-nva-with-seat-without-stability"])
def test_optimize_seat_refusals_are_one_line(capsys, args, message):
    args = [str(SEAT_FILE) if a == "SEAT" else a for a in args]
    vary = "dampers.yaw_damping=100e3:800e3" if "--stability" in args else "secondary_vertical_damping=20e3:60e3"
    code, out, err = run(capsys, "optimize", "--vary", vary, "--speeds", "120", *args)
    assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert message.replace("SEAT", str(SEAT_FILE)) in err, err


def test_sweep_report_of_a_lateral_study_ranks_its_first_output_by_default(capsys, tmp_path):
    """A study without wz_rq (the lateral ride half of the yaw-damper example) is reported on its first output."""
    coach = tmp_path / "coach.toml"
    code, out, _ = run(capsys, "params", "--preset", "paper-lateral")
    coach.write_text(out, encoding="utf-8")
    study = tmp_path / "lat.toml"
    study.write_text(textwrap.dedent("""\
        [study]
        speeds = [120, 160]
        points = ["M"]
        outputs = ["wz_rc_y", "wz_rq_y"]
        [parameters]
        "lateral.dampers_yaw_damping" = [150e3, 250e3]
        """))
    assert run(capsys, "sweep", study, "--config", coach, "--out", tmp_path / "res", "--workers", "1")[0] == 0
    code, out, err = run(capsys, "sweep-report", tmp_path / "res", "--json")
    assert code == 0, err
    assert json.loads(out)["quantity"] == "wz_rc_y" and (tmp_path / "res" / "report_wz_rc_y_worst").is_dir()
