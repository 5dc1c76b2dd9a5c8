"""The shared a:b:s rule, number parsing and the one-line errors."""

import numpy as np
import pytest

from railride._validate import positive
from railride.errors import InputError, ParameterError, RailrideError, invalid
from railride.ranges import MAX_POINTS, MAX_SPEEDS, inclusive_range, parse_number, parse_speed, parse_speeds


@pytest.mark.parametrize("a,b,s,expected", [(20, 25, 2, [20, 22, 24, 25]), (0.1, 0.3, 0.1, [0.1, 0.2, 0.3]),
                                            (5, 5, 1, [5]), (0, 1, 0.25, [0, 0.25, 0.5, 0.75, 1])],
                         ids=["off-grid-end", "decimal-step", "single", "exact"])
def test_inclusive_range(a, b, s, expected):
    assert inclusive_range(a, b, s).tolist() == expected


@pytest.mark.parametrize("a,b,s,match", [(0, 1, 0, "step"), (2, 1, 1, "b >= a"), (0, float("inf"), 1, "finite"),
                                         (0, MAX_POINTS, 0.5, "at most")],
                         ids=["zero-step", "inverted", "infinite", "too-many"])
def test_inclusive_range_refuses(a, b, s, match):
    with pytest.raises(InputError, match=match):
        inclusive_range(a, b, s)


def test_number_and_speed_parsing():
    assert parse_number(" 2.5", "fs", "Hz") == 2.5
    assert parse_speed("160") == 160.0
    assert parse_speeds("20:30:5").tolist() == [20.0, 25.0, 30.0]
    with pytest.raises(InputError, match="fs = nan Hz is invalid: allowed is a finite number"):
        parse_number("nan", "fs", "Hz")
    with pytest.raises(InputError, match="one number"):
        parse_speed("100:200:50")
    with pytest.raises(InputError, match=f"at most {MAX_SPEEDS}"):
        parse_speeds(",".join(["100"] * (MAX_SPEEDS + 1)))


def test_errors_are_value_errors_with_one_line():
    err = invalid("carbody_mass", -1.0, "kg", "> 0", ParameterError)
    assert isinstance(err, RailrideError) and isinstance(err, ValueError)
    assert str(err) == "carbody_mass = -1.0 kg is invalid: allowed is > 0"
    assert positive("fs", "500", "Hz") == 500.0
    for bad in ("x", -1, 0, float("nan"), None):
        with pytest.raises(InputError, match="fs"):
            positive("fs", bad, "Hz")


def test_speed_sweep_result_object():
    from railride import PAPER_VEHICLE, speed_sweep

    res = speed_sweep(PAPER_VEHICLE, [100.0, 200.0], ["M", "B1"])
    df = res.to_pandas()
    assert list(df.columns) == ["speed_kmh", "point", "wz_rq", "wz_rc", "rms_m_s2"] and len(df) == 4
    np.testing.assert_array_equal(df["wz_rq"].to_numpy(), res.wz_rq.ravel())
    ax = res.plot()
    assert len(ax.get_lines()) >= 4


def test_refuse_undamped():
    from railride import PAPER_VEHICLE
    from railride.frequency.sweep import refuse_undamped
    from railride.model.assembly import assemble

    refuse_undamped(assemble(PAPER_VEHICLE), 80.0)
    with pytest.raises(ParameterError, match="1.171 Hz has no damping"):
        refuse_undamped(assemble(PAPER_VEHICLE, damped=False), 80.0)


def test_one_line_names_each_kind_of_user_error_and_short_line_cuts_every_word():
    import errno

    from railride.errors import one_line, short_line, user_error_types

    assert one_line(OSError(errno.EPIPE, "Broken pipe")) == "the output pipe was closed (EPIPE)"
    assert one_line(OSError(errno.ENOSPC, "No space", "out.csv")) == "no space left on the device 'out.csv' (ENOSPC)"
    assert one_line(FileNotFoundError(errno.ENOENT, "No such file or directory", "a.csv")) == \
        "cannot read or write 'a.csv': No such file or directory 'a.csv' (ENOENT)"
    assert one_line(MemoryError()).startswith("out of memory (MemoryError)")
    assert one_line(invalid("fs", -1.0, "Hz", "> 0")) == "fs = -1.0 Hz is invalid: allowed is > 0"
    import tomllib

    assert one_line(tomllib.TOMLDecodeError("bad\nkey")).startswith("a file cannot be parsed (TOMLDecodeError: bad")
    kinds = user_error_types()
    assert all(issubclass(k, BaseException) for k in kinds) and RailrideError in kinds and KeyError not in kinds
    word = "/very/long/" + "d" * 200 + "/file_name.csv"
    line = short_line(f"first\n  {word}   last")
    assert line.startswith("first /very/long/") and line.endswith("file_name.csv last") and "\n" not in line
    assert f"({len(word)} chars)" in line and all(len(w) <= 80 + 20 for w in line.split())
    assert len(short_line("word " * 1000)) <= 2000 + 20


@pytest.mark.parametrize("value, unit, allowed, message", [
    (2.5, "m", "> 0", "x = 2.5 m is invalid: allowed is > 0"),
    ("x = 33.2", "m", "within 0 ... 26.4 m", "x = x = 33.2 m is invalid: allowed is within 0 ... 26.4 m"),
    ("[20, 30]", "m", "[x0, x1] with 0 <= x0 < x1", "x = [20, 30] m is invalid: allowed is [x0, x1] with 0 <= x0 < x1"),
    ("'2081 mm'", "m", "a number (not text in quotes)",
     "x = '2081 mm' is invalid: allowed is a number [m] (not text in quotes)"),
    ("'5 Hz'", "Hz", "> 0 and at most 10000", "x = '5 Hz' is invalid: allowed is a number [Hz] > 0 and at most 10000"),
    (True, "kg", "a number (not true/false)", "x = True is invalid: allowed is a number [kg] (not true/false)"),
    ("shape (1,)", "m", "the shape of z_left", "x = shape (1,) is invalid: allowed is the shape of z_left"),
    ("'fast'", "1", "a number", "x = 'fast' is invalid: allowed is a number"),
], ids=["number", "described-number", "list-of-numbers", "quoted", "quoted-range", "bool", "shape", "dimensionless"])
def test_a_unit_follows_a_number_and_goes_with_the_range_after_text(value, unit, allowed, message):
    assert str(invalid("x", value, unit, allowed)) == message


@pytest.mark.parametrize("kind, needle", [
    ("config", "[lateral.carbody] cg_height = '2081 mm' is invalid: allowed is a number [m] (not text in quotes)"),
    ("seat", "seat.pan_z.natural_frequency_hz = '5 Hz' is invalid: allowed is a number [Hz] > 0 and at most 10000"),
], ids=["config-cg-height", "seat-frequency"])
def test_a_value_with_its_unit_in_quotes_is_refused_with_the_unit_in_the_allowed_range(tmp_path, capsys, kind,
                                                                                        needle):
    """A user writing the unit into a file's value (``cg_height = "2081 mm"``) reads one line with the unit
    where the number is asked for, not glued to the text."""
    from pathlib import Path

    from railride.cli import cli
    from railride.cli.common import run_main
    from railride.config import config_to_toml, default_config

    root = Path(__file__).resolve().parents[1]
    if kind == "config":
        text = config_to_toml(default_config())                          # the default coach: a lateral set
        assert "\ncg_height = 2.081" in text
        path = tmp_path / "c.toml"
        path.write_text(text.replace("\ncg_height = 2.081", '\ncg_height = "2081 mm"', 1))
        args = ["wz", "--config", str(path), "--speeds", "100"]
    else:
        text = (root / "examples" / "seat.toml").read_text()
        path = tmp_path / "seat.toml"
        path.write_text(text.replace("natural_frequency_hz = 5.0", 'natural_frequency_hz = "5 Hz"', 1))
        args = ["wz", "--seat", str(path), "--index", "nva", "--speeds", "100"]
    assert run_main(cli, args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err, err
