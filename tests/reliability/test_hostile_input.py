"""Issue 14, items 1-4: every hostile input is one line and exit 2, checked before it is read, bounded.

Each test is one example of the issue (it failed before the change): the
guarded entry point (railride.cli.common.run_main), the input file checks
(railride.io.inputs), THE number validator (railride._validate.number).
"""

import os
import subprocess
import sys
import time

import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import EXIT_ERROR, run_main

HUGE = "1" + "0" * 400


def run(capsys, *args):
    code = run_main(cli, [str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code, err, *needles):
    lines = err.strip().splitlines()
    assert code == EXIT_ERROR, err
    assert len(lines) == 1 and lines[0].startswith("railride: error: "), err
    assert "Traceback" not in err and "Warning" not in err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


# ----- TOML integers beyond the float range -------------------------------------------------------------
@pytest.mark.parametrize("body,needle", [
    (f"[vehicle]\ncarbody_mass = {HUGE}\n", "carbody_mass = an integer of 1329 bits"),
    (f"[track]\nroughness = {HUGE}\n", "track.roughness = an integer of 1329 bits"),
], ids=["vehicle", "track-table"])
def test_huge_integer_in_a_config(capsys, tmp_path, body, needle):
    code, _, err = run(capsys, "modes", "--config", write(tmp_path, "v.toml", body))
    one_line(code, err, needle, "v.toml")


@pytest.mark.parametrize("body,needle", [
    (f"[study]\nspeeds = [100]\n[parameters]\nprimary_damping = [{HUGE}]\n",
     "parameters.primary_damping.values = an integer of 1329 bits"),
    ("[study]\nspeeds = [100]\n[design]\nmethod = \"lhs\"\nseed = 1\nsamples = " + HUGE
     + "\n[parameters]\nprimary_damping = { bounds = [1e4, 2e4] }\n", "design.samples = an integer of 1329 bits"),
], ids=["study-value", "design-samples"])
def test_huge_integer_in_a_study(capsys, tmp_path, body, needle):
    code, _, err = run(capsys, "sweep", write(tmp_path, "s.toml", body), "--out", tmp_path / "res")
    one_line(code, err, needle, "s.toml")
    assert not (tmp_path / "res").exists()


# ----- bending_frequency with a zero length or a string mass; a subnormal mass ---------------------------
@pytest.mark.parametrize("body,needle", [
    ("[vehicle]\ncarbody_length = 0\nbending_frequency = 8.0\n", "carbody_length = 0.0 m is invalid"),
    ("[vehicle]\ncarbody_mass = \"x\"\nbending_frequency = 8.0\n", "carbody_mass = 'x' is invalid: allowed is a number [kg]"),
    ("[vehicle]\ncarbody_mass = 5e-320\n", "carbody_mass = 5e-320 kg is invalid: allowed is a normal float"),
    ("[vehicle]\nbending_frequency = \"8\"\n", "bending_frequency = '8' is invalid: allowed is a number [Hz]"),
], ids=["zero-length", "string-mass", "subnormal-mass", "string-frequency"])
def test_vehicle_values_that_used_to_crash(capsys, tmp_path, body, needle):
    code, _, err = run(capsys, "modes", "--config", write(tmp_path, "v.toml", body))
    one_line(code, err, needle)


def test_nested_arrays_are_one_line(capsys, tmp_path):
    body = "[vehicle]\ncarbody_mass = " + "[" * 1000 + "]" * 1000 + "\n"
    code, _, err = run(capsys, "params", "--config", write(tmp_path, "deep.toml", body))
    one_line(code, err, "deep.toml", "nested too deeply")


# ----- files that are not regular files, or too large ----------------------------------------------------
def test_dev_zero_as_config_is_refused_by_type(capsys):
    t0 = time.perf_counter()
    code, _, err = run(capsys, "params", "--config", "/dev/zero")
    one_line(code, err, "'/dev/zero' is a character device: allowed is a regular file")
    assert time.perf_counter() - t0 < 5  # not a timing test: it used to read until MemoryError


def test_a_fifo_config_does_not_block(tmp_path):
    fifo = tmp_path / "v.toml"
    os.mkfifo(fifo)
    proc = subprocess.run([sys.executable, "-m", "railride", "params", "--config", str(fifo)], capture_output=True,
                          text=True, timeout=60, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip().endswith("v.toml' is a FIFO: allowed is a regular file")


def test_a_fifo_study_does_not_block(capsys, tmp_path):
    fifo = tmp_path / "s.toml"
    os.mkfifo(fifo)
    from railride.errors import ConfigError
    from railride.study.spec import load_study

    with pytest.raises(ConfigError, match="is a FIFO"):
        load_study(fifo)


def test_a_config_over_1_mb_is_refused_with_its_size(capsys, tmp_path):
    p = tmp_path / "big.toml"
    p.write_text("# " + "x" * 1_100_000 + "\n")
    code, _, err = run(capsys, "params", "--config", p)
    one_line(code, err, "big.toml' has 1,100,003 bytes: allowed are at most 1,000,000")


def test_a_1_gb_sparse_record_is_refused_up_front(capsys, tmp_path):
    p = tmp_path / "r.csv"
    with open(p, "wb") as fh:
        fh.truncate(1 << 30)
    t0 = time.perf_counter()
    code, _, err = run(capsys, "analyze", p, "--fs", "100")
    line = one_line(code, err, "r.csv' has 1,073,741,824 bytes: allowed are at most 536,870,912")
    assert len(line) < 300 and time.perf_counter() - t0 < 5


def test_a_huge_cell_is_not_echoed(capsys, tmp_path):
    cell = "y" * 2_000_000
    p = write(tmp_path, "r.csv", "t,az\n0,0.1\n0.01," + cell + "\n")
    code, _, err = run(capsys, "analyze", p)
    line = one_line(code, err, "column az, row 2 (line 3)")
    assert len(line) < 300


def test_a_huge_column_name_is_shortened(capsys, tmp_path):
    name = "q" * 100_000
    p = write(tmp_path, "r.csv", f"t,{name}\n0,0.1\n0.01,0.2\n")
    code, _, err = run(capsys, "analyze", p, "--column", name)
    line = one_line(code, err)
    assert len(line) < 300 and "(100000 chars)" in line


# ----- records -----------------------------------------------------------------------------------------------
def test_a_binary_parquet_column(capsys, tmp_path):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    p = tmp_path / "r.parquet"
    pq.write_table(pa.table({"az": pa.array([b"\xff\x00", b"1.5"] * 500, type=pa.binary())}), p)
    code, _, err = run(capsys, "analyze", p, "--fs", "100")
    one_line(code, err, "column az type = binary is invalid: allowed is numbers")


def test_an_empty_column_with_fs(capsys, tmp_path):
    code, _, err = run(capsys, "analyze", write(tmp_path, "r.csv", "az\n"), "--fs", "100")
    one_line(code, err, "column az = 0 sample(s) is invalid: allowed is at least 2 samples")


def test_a_mathtext_column_name_with_plot(capsys, tmp_path):
    t = np.arange(0, 40, 0.01)
    rows = "\n".join(f"{a:.2f},{np.sin(7 * a):.6f}" for a in t)
    p = write(tmp_path, "r.csv", "t,$x_{1$\n" + rows + "\n")
    code, out, err = run(capsys, "analyze", p, "--column", "$x_{1$", "--direction", "z", "--plot",
                         tmp_path / "a.png")
    assert code == 0, err
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"


# ----- the same speed limits everywhere: a study of 1e-225 km/h -------------------------------------------------
def test_a_study_refuses_the_speeds_wz_refuses(capsys, tmp_path):
    body = "[study]\nspeeds = [1e-225, 0.001, 100]\n[parameters]\nprimary_damping = [2e4, 3e4]\n"
    code, out, err = run(capsys, "sweep", write(tmp_path, "s.toml", body), "--out", tmp_path / "res")
    one_line(code, err, "study.speeds = 1e-225 km/h is invalid: allowed is a finite number >= 1 km/h and "
                        "<= 1000 km/h")
    assert out == "" and not (tmp_path / "res").exists()


@pytest.mark.parametrize("args", [["wz", "--speeds", "0.5"], ["psd", "--speed", "0.5"],
                                  ["optimize", "--vary", "primary_damping=1e4:4e4", "--speeds", "0.5"],
                                  ["simulate", "--speed", "0.5", "--length", "10", "--out", "x.csv"],
                                  ["wz", "--speeds", "1000.5"]],
                         ids=["wz", "psd", "optimize", "simulate", "wz-fast"])
def test_every_command_has_the_same_speed_limits(capsys, args):
    code, _, err = run(capsys, *args)
    one_line(code, err, "is invalid: allowed is a finite number >= 1 km/h and <= 1000 km/h")


# ----- bounded work --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("speeds", ['"1:1000:0.00999"', "[" + ",".join(f"{1 + i / 100:g}" for i in range(100_000)) + "]",
                                    '"' + ",".join(f"{1 + i / 100:g}" for i in range(100_000)) + '"'],
                         ids=["range", "list", "comma-text"])
def test_a_study_of_100000_speeds_is_refused_before_allocation(capsys, tmp_path, speeds):
    body = f"[study]\nspeeds = {speeds}\n[parameters]\nprimary_damping = [2e4, 3e4]\n"
    code, _, err = run(capsys, "sweep", write(tmp_path, "s.toml", body), "--out", tmp_path / "res")
    one_line(code, err, "study.speeds", "allowed is at most 10000")


def test_a_study_whose_results_do_not_fit_in_memory_is_refused(capsys, tmp_path):
    body = ("[study]\nspeeds = \"1:1000:1\"\n[design]\nmethod = \"lhs\"\nsamples = 2000000\nseed = 1\n"
            "[parameters]\nprimary_damping = { bounds = [1e4, 4e4] }\n")
    code, _, err = run(capsys, "sweep", write(tmp_path, "s.toml", body), "--out", tmp_path / "res")
    one_line(code, err, "values: allowed is at most 500,000,000")


# ----- streams ----------------------------------------------------------------------------------------------------
def _console(args, **kw):
    return subprocess.run([sys.executable, "-m", "railride", *args], capture_output="stdout" not in kw, text=True,
                          timeout=120, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}, **kw)


def test_stdout_on_dev_full():
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "railride", "params"], stdout=full, stderr=subprocess.PIPE,
                              text=True, timeout=120, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert proc.returncode == 2
    assert proc.stderr.strip() == "railride: error: no space left on the device (ENOSPC)"


def test_stdout_closed():
    proc = subprocess.run([sys.executable, "-m", "railride", "params"], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, timeout=120, close_fds=True,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
                          preexec_fn=lambda: os.close(1))
    assert proc.returncode == 2
    assert proc.stderr.strip() == "railride: error: standard output or error is closed (EBADF)"


def test_a_closed_pipe():
    proc = subprocess.Popen([sys.executable, "-m", "railride", "wz", "--speeds", "100", "--csv"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    proc.stdout.close()  # the reader is gone before railride writes (it takes a second to start)
    err = proc.stderr.read()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 2
    assert err.strip() == "railride: error: the output pipe was closed (EPIPE)"


def test_an_internal_error_is_one_line_and_status_3(capsys, monkeypatch):
    """The path the tests keep unreachable: a bug (here planted) is one line and status 3."""
    import railride.cli.core as core

    def boom(*a, **k):
        raise KeyError("planted")

    monkeypatch.setattr(core, "config_to_toml", boom)
    code, out, err = run(capsys, "params")
    assert code == 3 and out == "" and err.count("\n") == 1
    assert err.startswith("railride: internal error: KeyError: 'planted'")


def test_a_runtime_warning_is_never_printed_before_a_message(capsys, monkeypatch):
    import warnings

    import railride.cli.core as core

    def warn(*a, **k):
        warnings.warn("overflow encountered in multiply", RuntimeWarning)
        return ""

    monkeypatch.setattr(core, "config_to_toml", warn)
    code, out, err = run(capsys, "params")
    assert code == 3 and err.count("\n") == 1 and "RuntimeWarning" in err


def test_click_usage_errors_keep_status_2(capsys):
    code, _, err = run(capsys, "wz", "--no-such-option")
    assert code == 2 and err.count("\n") == 1 and "No such option" in err


# ----- a design at the set limit validates without building every set ----------------------------------------
def test_a_large_design_is_validated_by_columns(monkeypatch):
    """2,000,000 LHS sets were still validating after 90 s: now a column check and a few built sets
    (benchmarks/bench_study_validation.py measures the time at the limit)."""
    import railride.study.design as design_mod
    from railride.study.design import FULL_VALIDATION, make_design, validate_design
    from railride.study.spec import parse_study

    s = parse_study({"study": {"speeds": [100], "points": ["M", "x=20"]},
                     "design": {"method": "lhs", "samples": 4 * FULL_VALIDATION, "seed": 1},
                     "parameters": {"primary_damping": {"bounds": [1e4, 4e4]},
                                    "carbody_semi_wheelbase": {"bounds": [8.0, 10.0]}}})
    d = make_design(s)
    built = []
    real = design_mod.parameter_set
    monkeypatch.setattr(design_mod, "parameter_set", lambda *a: built.append(1) or real(*a))
    validate_design(s, d)
    assert 0 < len(built) < 100


@pytest.mark.parametrize("names,rows,expected", [
    (["carbody_semi_wheelbase"], [[9.5], [9.0], [12.0], [13.0]], 2),
    (["carbody_length", "bogie_semi_wheelbase"], [[26.4, 1.28], [22.0, 1.5], [21.0, 1.0]], 1),
    (["bending_frequency"], [[8.0], [2000.0]], 1),
    (["bending_frequency", "carbody_mass"], [[8.0, 3e4], [10.0, 1e8], [1000.0, 1e8]], 2),
    (["primary_damping"], [[1e4], [2e4]], None),
], ids=["geometry", "geometry-two", "bending-stiffness", "bending-and-mass", "valid"])
def test_the_column_check_flags_the_row_the_set_check_refuses(names, rows, expected):
    """Cross-check: first_invalid_row (whole columns) against building each set (VehicleParameters)."""
    from railride import PAPER_VEHICLE
    from railride.errors import RailrideError
    from railride.study.design import first_invalid_row, parameter_set

    def by_sets():
        for i, row in enumerate(rows):
            try:
                parameter_set(PAPER_VEHICLE, names, row)
            except RailrideError:
                return i
        return None

    assert first_invalid_row(PAPER_VEHICLE, names, np.array(rows, dtype=float)) == by_sets() == expected


@pytest.mark.parametrize("reader", ["psd-table", "profile"])
def test_track_tables_are_checked_before_they_are_read(tmp_path, reader):
    from railride.errors import RailrideError
    from railride.track.geometry import read_profile
    from railride.track.tables import PSD_TABLE_MAX_BYTES, read_psd_table

    read = (lambda p: read_psd_table(p, convention="railride")) if reader == "psd-table" else \
        (lambda p: read_profile(p, units="m"))
    fifo = tmp_path / "t.csv"
    os.mkfifo(fifo)
    with pytest.raises(RailrideError, match="t.csv' is a FIFO: allowed is a regular file"):
        read(fifo)                                        # returns at once: the FIFO is never opened
    with pytest.raises(RailrideError, match="is a directory: allowed is a regular file"):
        read(tmp_path)
    if reader == "psd-table":
        big = tmp_path / "big.csv"
        with open(big, "wb") as fh:                       # sparse: the size is refused before reading
            fh.truncate(PSD_TABLE_MAX_BYTES + 1)
        with pytest.raises(RailrideError, match=f"has {PSD_TABLE_MAX_BYTES + 1:,} bytes"):
            read(big)
