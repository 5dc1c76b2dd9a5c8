"""Issue 19, items 11, 12, 14 and 17 (track parts): [track] numbers, PSD tables and measured records.

Each case is one example of the issue (it failed before the change): exit 2 with one line naming the
field, nothing written; PSD tables and records never quote their content; big inputs stay bounded.
"""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from test_hostile_input import one_line as _one_line
from test_hostile_input import run, write

SECRET = "root:x:0:0:secret-first-line:/root:/bin/bash"


def one_line(code, err, *needles):
    """The shared one-line check of the hostile-input suite, and no OverflowError named in the line."""
    line = _one_line(code, err, *needles)
    assert "OverflowError" not in err
    return line


# ----- item 11: the [track] numbers are held to the documented limits (railride._validate.LIMITS) -------
@pytest.mark.parametrize("body, needle", [
    ("roughness = 100", "track.roughness = 100.0 rad m"),
    ("roughness = 6e-7\ncutoff_r = 1e200", "track.cutoff_r = 1e+200 rad/m"),
    ("roughness = 6e-7\ncutoff_c = 1e-300", "track.cutoff_c = 1e-300 rad/m"),
    ("roughness = 1e-13", "track.roughness = 1e-13 rad m"),
    ("roughness = 6e-7\ncutoff_c = 5e3", "track.cutoff_c = 5000.0 rad/m"),
], ids=["roughness-100", "cutoff_r-1e200", "cutoff_c-1e-300", "roughness-tiny", "cutoff_c-big"])
def test_track_numbers_outside_their_limits_are_one_line(capsys, tmp_path, body, needle):
    cfg = write(tmp_path, "t.toml", f"[track]\n{body}\n")
    code, _, err = run(capsys, "wz", "--config", cfg, "--speeds", "100")
    one_line(code, err, needle, "allowed is a finite number >=")


@pytest.mark.parametrize("make, needle", [
    (lambda t: t.HamidGrossSpectrum(1e300), "track.roughness_cm2"),
    (lambda t: t.HamidGrossSpectrum(0.5, k=1e300), "track.k"),
    (lambda t: t.HamidGrossSpectrum(0.5, wavelength_max=1e300), "track.wavelength_max"),
    (lambda t: t.SNCFSpectrum(1e300), "track.amplitude"),
    (lambda t: t.SNCFSpectrum(1e-4, n0=1e-300), "track.n0"),
], ids=["fra-roughness", "fra-k", "fra-band", "sncf-amplitude", "sncf-n0"])
def test_library_forms_are_held_to_limits(make, needle):
    import railride.track as t
    from railride.errors import ParameterError

    with pytest.raises(ParameterError, match=needle) as exc:
        make(t)
    assert "\n" not in str(exc.value)


# ----- item 12: PSD table values ----------------------------------------------------------------------
TABLE_HEAD = "# convention = railride\nwavenumber_rad_per_m,psd_m2_per_rad_per_m\n"


@pytest.mark.parametrize("rows, needle", [
    ("0.001,1e300\n1000,1e300\n", "the PSD at data row 1 is 1e+300"),
    ("0.001,1e-310\n1000,1e-310\n", "the PSD at data row 1 is 1e-310"),
    ("0.001,1e-6\n1e300,1e-6\n", "the wavenumber at data row 2 is 1e+300"),
    ("0.001,1e-6\n5e-320,1e-6\n", "the wavenumber at data row 2 is 4.99994e-320"),
], ids=["psd-1e300", "psd-subnormal", "axis-1e300", "axis-subnormal"])
def test_psd_table_values_outside_limits_are_one_line(capsys, tmp_path, rows, needle):
    write(tmp_path, "p.csv", TABLE_HEAD + rows)
    cfg = write(tmp_path, "t.toml", '[track]\npsd_file = "p.csv"\noutside = "zero"\n')
    code, _, err = run(capsys, "wz", "--config", cfg, "--speeds", "100")
    one_line(code, err, "p.csv", needle)


# ----- item 17: psd_file must be a name; no message quotes a file's content ----------------------------
@pytest.mark.parametrize("value", ["42", "true", "[1, 2]", '""'], ids=["int", "bool", "list", "empty"])
def test_psd_file_must_be_a_file_name(capsys, tmp_path, value):
    write(tmp_path, "42", TABLE_HEAD + "0.1,1e-6\n1,1e-7\n")
    cfg = write(tmp_path, "t.toml", f"[track]\npsd_file = {value}\n")
    code, _, err = run(capsys, "wz", "--config", cfg, "--speeds", "100")
    one_line(code, err, "track.psd_file", "a file name in quotes")


@pytest.mark.parametrize("text", [
    SECRET + "\n",
    f"# convention = railride\n{SECRET},psd_m2_per_rad_per_m\n1,1\n2,2\n",
    TABLE_HEAD + f"0.1,1e-6\n{SECRET},1e-7\n",
    TABLE_HEAD + f"0.1,1e-6\n1,1e-7,{SECRET}\n",
    f"# convention = {SECRET}\nwavenumber_rad_per_m,psd_m2_per_rad_per_m\n0.1,1e-6\n1,1e-7\n",
], ids=["first-line", "header-cell", "data-cell", "extra-cell", "convention"])
def test_psd_table_messages_never_quote_the_file(capsys, tmp_path, text):
    write(tmp_path, "secret.csv", text)
    cfg = write(tmp_path, "t.toml", '[track]\npsd_file = "secret.csv"\n')
    code, _, err = run(capsys, "wz", "--config", cfg, "--speeds", "100")
    line = one_line(code, err, "secret.csv")
    assert "secret-first-line" not in line and "/bin/bash" not in line


def test_profile_messages_never_quote_the_file(capsys, tmp_path):
    rows = "\n".join(f"{i * 0.25},{0.1 * i}" for i in range(40))
    for text in (f"{SECRET}\n{rows}\n", f"x_m,eta_mm\n{rows}\n1000,{SECRET}\n"):
        p = write(tmp_path, "rec.csv", text)
        code, _, err = run(capsys, "track", "analyze", p)
        line = one_line(code, err, "rec.csv")
        assert "secret-first-line" not in line, line


@pytest.mark.parametrize("text", ["", "# a comment only\n"], ids=["empty", "comment-only"])
@pytest.mark.parametrize("command", [["track", "analyze"], ["simulate", "--speed", "100", "--length", "1000",
                                                            "--out", "OUT", "--track-profile"]],
                         ids=["track-analyze", "simulate"])
def test_an_empty_record_says_what_is_allowed(capsys, tmp_path, text, command):
    p = write(tmp_path, "empty.csv", text)
    args = [str(tmp_path / "run.csv") if a == "OUT" else a for a in command]
    code, _, err = run(capsys, *args, p)
    line = one_line(code, err, "is empty: allowed is a CSV file with a header row")
    assert "EmptyDataError" not in line and not (tmp_path / "run.csv").exists()


# ----- item 14: track analyze -------------------------------------------------------------------------
def _record(tmp_path, x, eta, name="r.csv", column="eta_mm"):
    lines = [f"x_m,{column}"] + [f"{float(a)!r},{float(b)!r}" for a, b in zip(x, eta)]
    return write(tmp_path, name, "\n".join(lines) + "\n")


@pytest.mark.parametrize("step, eta, needle", [
    (0.25, 1e200, "irregularity at row 1 is 1e+197 m"),
    (1e-9, 1.0, "the sample step is 1e-09 m"),
    (1e6, 1.0, "the sample step is 1e+06 m"),
], ids=["eta-1e200-mm", "step-1e-9", "step-1e6"])
def test_records_outside_the_limits_are_one_line(capsys, tmp_path, step, eta, needle):
    n = 64
    p = _record(tmp_path, np.arange(n) * step, np.full(n, eta) * np.cos(np.arange(n)))
    code, _, err = run(capsys, "track", "analyze", p, "--psd-out", tmp_path / "psd.csv")
    one_line(code, err, "r.csv", needle)
    assert not (tmp_path / "psd.csv").exists()


@pytest.mark.parametrize("segment", ["1e308", "1e-308", "inf", "2"], ids=["1e308", "tiny", "inf", "short"])
def test_segment_outside_the_record_is_one_line(capsys, tmp_path, segment):
    p = _record(tmp_path, np.arange(400) * 0.25, np.sin(np.arange(400) / 7.0))
    code, _, err = run(capsys, "track", "analyze", p, "--segment", segment)
    one_line(code, err, "segment")


def test_records_are_read_block_by_block_with_the_same_numbers(tmp_path, monkeypatch):
    import railride.track.geometry as geometry

    x = np.arange(5000) * 0.25
    eta = np.sin(x / 3.0) * 2.0
    p = _record(tmp_path, x, eta)
    whole = geometry.read_profile(p)
    monkeypatch.setattr(geometry, "READ_CHUNK_ROWS", 333)
    blocks = geometry.read_profile(p)
    np.testing.assert_array_equal(blocks.x, whole.x)
    np.testing.assert_array_equal(blocks.eta, eta * 1e-3)
    np.testing.assert_array_equal(blocks.eta, whole.eta)


_MEMORY_PROBE = textwrap.dedent("""
    import json, resource, sys
    import numpy, scipy.signal, scipy.stats, scipy.integrate, pandas
    from railride.track import analyze_profile, read_profile
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    result = analyze_profile(read_profile(sys.argv[1]))
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"extra_kib": after - before, "rows": result.profile.x.size}))
""")


@pytest.mark.slow
def test_reading_and_analysing_a_record_holds_a_small_multiple_of_its_numbers(tmp_path):
    """Peak memory above the imports stays within 3x the two numeric columns (16 bytes a row).

    A 3-million-row record (57 MB) is written here; a fresh process imports railride, then reads and
    analyses it, and reports the growth of its peak resident set. Measured: 2.2x (4.2x before the
    record was read in blocks; a 498 MB record peaked at 1.09 GB, against 1.52 GB before)."""
    n = 3_000_000
    path = tmp_path / "big.csv"
    rng = np.random.default_rng(1)
    with open(path, "w") as f:
        f.write("x_m,eta_mm\n")
        for s in range(0, n, 200_000):
            k = np.arange(s, s + 200_000)
            np.savetxt(f, np.column_stack([k * 0.25, rng.normal(0.0, 1.5, k.size)]), fmt=["%.2f", "%.6f"],
                       delimiter=",")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    out = subprocess.run([sys.executable, "-c", _MEMORY_PROBE, str(path)], capture_output=True, text=True, env=env,
                         timeout=900, check=True).stdout
    m = json.loads(out)
    assert m["rows"] == n
    assert m["extra_kib"] * 1024 < 3 * 16 * n, m


# ----- item 17: a table of 10^6 rows is integrated exactly, without a quadrature per row ----------------
def test_table_band_variance_is_exact_for_a_power_law_and_uses_no_quadrature(monkeypatch):
    import scipy.integrate

    from railride.track import TabulatedSpectrum, band_variance

    def refuse(*args, **kwargs):
        raise AssertionError("quad called for a table")

    monkeypatch.setattr(scipy.integrate, "quad", refuse)
    w = np.geomspace(0.01, 10.0, 200_001)
    table = TabulatedSpectrum(w, 1e-6 * w**-2.5, "power law")
    lo, hi = 2 * np.pi / 25, 2 * np.pi / 3
    exact = 1e-6 * (lo**-1.5 - hi**-1.5) / 1.5 / np.pi     # (1/π) ∫ 1e-6 Ω^-2.5 dΩ
    assert band_variance(table, 3, 25) == pytest.approx(exact, rel=1e-12)
    flat = TabulatedSpectrum(w, 1e-6 / w, "1/Omega")          # the slope -1 case: a logarithm
    assert band_variance(flat, 3, 25) == pytest.approx(1e-6 * np.log(hi / lo) / np.pi, rel=1e-12)


def test_track_show_of_a_large_table_prints_its_sigma(capsys, tmp_path):
    w = np.geomspace(1e-3, 1e2, 100_000)
    phi = 6.124e-7 * 0.8246**2 / ((w**2 + 0.8246**2) * (w**2 + 0.0206**2))
    write(tmp_path, "big.csv", TABLE_HEAD + "".join(f"{a:.9g},{b:.9g}\n" for a, b in zip(w, phi)))
    code, out, err = run(capsys, "track", "show", tmp_path / "big.csv", "--json")
    assert code == 0, err
    shown = json.loads(out)["spectra"][0]
    assert shown["sigma_band_mm"] == pytest.approx(0.684381, rel=1e-5)   # paper-low over 3-25 m


# ----- the rational spectrum's coefficients go through the number validator -----------------------------
@pytest.mark.parametrize("body, needle", [
    ("numerator = [1e300]\ndenominator = [1.0, 0.0, 1.0]", "track.numerator[0] = 1e+300"),
    (f"numerator = [{'1' + '0' * 400}]\ndenominator = [1.0, 0.0, 1.0]", "track.numerator[0] = an integer"),
    ("numerator = [1.0]\ndenominator = [5e-324, 0.0, 1.0]", "track.denominator[0] = 5e-324"),
    ("numerator = [1.0]\ndenominator = [" + ", ".join(["1.0"] * 30) + "]", "track.denominator has 30"),
    ("numerator = [1.0]\ndenominator = [1.0, 0.0, 1.0]\nwavelength_min = 1e-300", "track.wavelength_min"),
], ids=["huge", "400-digits", "subnormal", "degree", "band"])
def test_rational_coefficients_are_validated(capsys, tmp_path, body, needle):
    cfg = write(tmp_path, "t.toml", f"[track]\n{body}\n")
    code, _, err = run(capsys, "params", "--config", cfg)
    one_line(code, err, needle)


# ----- found by the fuzz run: --json with --csv was refused only after --psd-out was written ----------------
@pytest.mark.parametrize("command", [["track", "analyze", "REC", "--psd-out", "OUT.csv"],
                                     ["track", "show", "fra-4", "--plot", "OUT.png"]], ids=["analyze", "show"])
def test_json_with_csv_is_refused_before_anything_is_written(capsys, tmp_path, command):
    rec = _record(tmp_path, np.arange(400) * 0.25, np.sin(np.arange(400) / 7.0))
    out = tmp_path / ("OUT.csv" if "OUT.csv" in command else "OUT.png")
    args = [rec if a == "REC" else out if a.startswith("OUT") else a for a in command]
    code, _, err = run(capsys, *args, "--json", "--csv")
    one_line(code, err, "--json and --csv")
    assert not out.exists()
