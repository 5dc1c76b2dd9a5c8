"""A seat's transmissibility (railride.comfort.seat): its forms, its file and its refusals.

Facts: the one-DOF form is the base-excited spring-damper's, whose integral over frequency has the closed
form ∫₀^∞ |T|² df = π f_n (1 + 4ζ²) / (4ζ) (the H2 integral of (2ζω_n s + ω_n²)/(s² + 2ζω_n s + ω_n²));
|T(√2 f_n)| = 1 whatever ζ; a table is linear between its points and held outside; a seat's PSD is |T|²
times the floor's; every bad value is one line naming the field, the value, its unit and what is allowed.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from railride.comfort.seat import (
    AxisTransmissibility,
    SeatTransmissibility,
    one_dof_power,
    read_seat,
    seat_from_dict,
)
from railride.errors import ConfigError, RailrideError

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "seat.toml"


@pytest.mark.parametrize("fn, zeta", [(4.0, 0.3), (1.5, 0.1), (8.0, 0.7)])
def test_one_dof_power_integrates_to_its_closed_form(fn, zeta):
    f = np.linspace(0.0, 4000.0 * fn, 2_000_001)
    p = one_dof_power(f, fn, zeta)
    tail = 4 * zeta**2 * fn**2 / f[-1] + (1 + 8 * zeta**2 - 16 * zeta**4) * fn**4 / (3 * f[-1] ** 3)  # ∫_F^∞, r ≫ 1
    closed = math.pi * fn * (1 + 4 * zeta**2) / (4 * zeta)
    assert np.trapezoid(p, f) + tail == pytest.approx(closed, rel=1e-6)


def test_one_dof_power_is_the_modulus_of_the_complex_transmissibility():
    fn, zeta = 4.5, 0.25
    f = np.linspace(0.0, 40.0, 801)
    r = f / fn
    t = (1 + 2j * zeta * r) / (1 - r**2 + 2j * zeta * r)
    np.testing.assert_allclose(one_dof_power(f, fn, zeta), np.abs(t) ** 2, rtol=1e-12)
    assert one_dof_power([0.0, fn * 2**0.5], fn, zeta) == pytest.approx([1.0, 1.0], rel=1e-12)
    assert float(one_dof_power(fn, fn, zeta)) == pytest.approx(1 + 1 / (4 * zeta**2), rel=1e-12)


def test_a_table_is_linear_between_points_held_outside_and_keeps_magnitudes():
    axis = AxisTransmissibility.table([1.0, 3.0, 5.0], [1.0, 2.0 + 0.0j, -3.0j])
    assert axis.magnitude == (1.0, 2.0, 3.0)
    np.testing.assert_allclose(axis.power([0.0, 1.0, 2.0, 4.0, 5.0, 50.0]), [1.0, 1.0, 2.25, 6.25, 9.0, 9.0],
                               rtol=1e-15)


def test_the_seat_psd_is_the_power_times_the_floor_psd_on_each_axis():
    f = np.linspace(0.0, 20.0, 41)
    seat = SeatTransmissibility(AxisTransmissibility.one_dof(4.0, 0.3), AxisTransmissibility.table([0, 20], [1, 0.5]),
                                AxisTransmissibility(), name="test")
    g = np.outer(np.linspace(1.0, 2.0, f.size), [1.0, 3.0])             # two columns
    np.testing.assert_allclose(seat.seat_psd("pan_z", f, g), g * one_dof_power(f, 4.0, 0.3)[:, None], rtol=1e-15)
    np.testing.assert_allclose(seat.seat_psd("pan_y", f, g)[-1], 0.25 * g[-1], rtol=1e-15)
    assert np.array_equal(seat.seat_psd("back_x", f, g), g)
    assert "one-DOF, natural frequency 4 Hz" in seat.describe() and "rigid (T = 1)" in seat.describe()


def test_the_example_seat_file_reads():
    seat = read_seat(EXAMPLE)
    assert seat.pan_z.kind == "one-dof" and seat.pan_y.kind == "table" and seat.back_x.kind == "one-dof"
    assert seat.pan_z.natural_frequency_hz == 5.0 and seat.pan_y.frequency_hz[-1] == 20.0
    assert seat.name == "illustrative cushioned seat"
    assert hash(seat) == hash(read_seat(EXAMPLE)) and seat == read_seat(EXAMPLE)     # frozen, comparable


def test_a_rigid_seat_from_a_file(tmp_path):
    p = tmp_path / "rigid.toml"
    p.write_text("[seat]\n[seat.pan_z]\nrigid = true\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n")
    seat = read_seat(p)
    assert seat == SeatTransmissibility.rigid(name="rigid") and seat.name == "rigid"    # the file's stem


LINE = r"^[^\n]+$"


@pytest.mark.parametrize("make, match", [
    (lambda: AxisTransmissibility.table([0.0, 1.0, 1.0], [1, 1, 1]),
     r"^seat axis\.frequency_hz\[2\] = 1 Hz is invalid: allowed is finite, >= 0, .*increasing"),
    (lambda: AxisTransmissibility.table([-1.0, 1.0], [1, 1]), r"frequency_hz\[0\] = -1 Hz is invalid"),
    (lambda: AxisTransmissibility.table([0.0, 1.0], [1.0, math.nan]), r"magnitude\[1\] = nan is invalid"),
    (lambda: AxisTransmissibility.table([0.0, 1.0], [1.0, 1e3]), r"magnitude\[1\] = 1000 is invalid: allowed is finite"),
    (lambda: AxisTransmissibility.table([0.0, 1.0], [1.0]), r"magnitude = 1 value\(s\) is invalid: allowed is a list of 2"),
    (lambda: AxisTransmissibility.table([0.0], [1.0]), r"frequency_hz = 1 value\(s\) is invalid: allowed is a list of at least two"),
    (lambda: AxisTransmissibility.one_dof(0.0, 0.3), r"natural_frequency_hz = 0 Hz is invalid: allowed is > 0"),
    (lambda: AxisTransmissibility.one_dof(4.0, 0.0), r"damping_ratio = 0 is invalid: allowed is > 0 and at most 10 "
                                                     r"\(0 has an infinite resonance\)"),
    (lambda: AxisTransmissibility.one_dof(4.0, "x"), r"damping_ratio = 'x' is invalid"),
    (lambda: AxisTransmissibility("spring"), r"kind = 'spring' is invalid: allowed is table, one-dof, rigid"),
    (lambda: SeatTransmissibility(pan_z=1.0), r"^seat\.pan_z = 1\.0 is invalid: allowed is an AxisTransmissibility"),
    (lambda: SeatTransmissibility(name=""), r"^seat\.name = '' is invalid"),
])
def test_bad_values_are_one_line(make, match):
    with pytest.raises(ConfigError, match=match) as info:
        make()
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("text, match", [
    ("[seat\n", r"^seat file '.*bad\.toml' is not valid TOML"),
    ("[chair]\n", r"^seat file '.*bad\.toml': 'chair': allowed is a \[seat\] table"),
    ("[seat]\nname = 'x'\ncolour = 'red'\n", r"unknown key 'seat\.colour': allowed are name, pan_z, pan_y, back_x"),
    ("[seat]\n[seat.pan_z]\nrigid = true\n[seat.pan_y]\nrigid = true\n",
     r"^seat file '.*bad\.toml': seat\.back_x = missing is invalid: allowed is every axis stated"),
    ("[seat]\n[seat.pan_z]\nnatural_frequency_hz = 4.0\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n",
     r"seat\.pan_z\.damping_ratio = missing is invalid: allowed is given with natural_frequency_hz and damping_ratio"),
    ("[seat]\n[seat.pan_z]\nrigid = true\ndamping_ratio = 0.2\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n",
     r"seat\.pan_z = keys damping_ratio, rigid is invalid: allowed is one form"),
    ("[seat]\n[seat.pan_z]\nrigid = false\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n",
     r"seat\.pan_z\.rigid = false is invalid: allowed is true"),
    ("[seat]\n[seat.pan_z]\nstiffness = 1\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n",
     r"seat\.pan_z: unknown key 'stiffness'"),
    ("[seat]\n[seat.pan_z]\nfrequency_hz = [0, 1]\nmagnitude = [1, 'a']\n[seat.pan_y]\nrigid = true\n"
     "[seat.back_x]\nrigid = true\n", r"seat\.pan_z\.magnitude = 2 value\(s\) is invalid: allowed is a list of numbers"),
    ("[seat]\n[seat.pan_z]\nfrequency_hz = [0, 2, 1]\nmagnitude = [1, 1, 1]\n[seat.pan_y]\nrigid = true\n"
     "[seat.back_x]\nrigid = true\n", r"seat\.pan_z\.frequency_hz\[2\] = 1 Hz is invalid"),
    ("[seat]\npan_z = 3\n[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n",
     r"seat\.pan_z = 3 is invalid: allowed is a table"),
])
def test_bad_seat_files_are_one_line(tmp_path, text, match):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(RailrideError, match=match) as info:
        read_seat(p)
    assert "\n" not in str(info.value)


def test_equal_seats_give_equal_dicts_and_the_dict_reads_back(tmp_path):
    """Read twice (or rebuilt through pickle, whose NaNs are new objects), a seat gives the same dict, and that
    dict rebuilds a seat with the same |T|² on every axis."""
    import pickle

    a, b = read_seat(EXAMPLE), read_seat(EXAMPLE)
    assert a.to_dict() == b.to_dict() == pickle.loads(pickle.dumps(a)).to_dict()
    again = seat_from_dict(a.to_dict())
    f = np.linspace(0.0, 30.0, 301)
    for axis in ("pan_z", "pan_y", "back_x"):
        np.testing.assert_array_equal(again.power(axis, f), a.power(axis, f))
    assert a.to_dict()["back_x"] == {"kind": "one-dof", "natural_frequency_hz": 6.0, "damping_ratio": 0.35}
    assert SeatTransmissibility.rigid().to_dict()["pan_z"] == {"kind": "rigid"}


@pytest.mark.parametrize("data, match", [
    ({"pan_z": {"kind": "spring"}}, "seat.pan_z = {'kind': 'spring'} is invalid: allowed is a dict with kind"),
    ({"pan_z": {"kind": "one-dof", "natural_frequency_hz": 4.0, "damping_ratio": 0.0},
      "pan_y": {"kind": "rigid"}, "back_x": {"kind": "rigid"}}, "seat.pan_z.damping_ratio = 0 is invalid"),
], ids=["unknown-kind", "bad-value"])
def test_a_bad_stored_seat_is_one_line(data, match):
    with pytest.raises(ConfigError, match=match) as exc:
        seat_from_dict(data)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("axis", [AxisTransmissibility(), AxisTransmissibility.one_dof(4.0, 0.25),
                                  AxisTransmissibility.table([0.0, 4.0], [1.0, 1.5])], ids=["rigid", "one-dof", "table"])
def test_an_axis_pickled_equals_its_original_and_a_changed_one_does_not(axis):
    import pickle

    copy = pickle.loads(pickle.dumps(axis))
    assert copy == axis and hash(copy) == hash(axis)
    seat = SeatTransmissibility(pan_y=axis)
    assert pickle.loads(pickle.dumps(seat)) == seat
    assert AxisTransmissibility.one_dof(4.0, 0.26) != AxisTransmissibility.one_dof(4.0, 0.25)


def test_a_table_from_minus_zero_hz_equals_and_hashes_as_from_zero():
    """-0.0 == 0.0, so the two tables are equal: their hashes and dicts (a study's hash) must be too."""
    a, b = AxisTransmissibility.table([-0.0, 4.0], [1.0, 1.5]), AxisTransmissibility.table([0.0, 4.0], [1.0, 1.5])
    assert a == b and hash(a) == hash(b)
    assert json.dumps(a.to_dict()) == json.dumps(b.to_dict())
