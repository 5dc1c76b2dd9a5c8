"""THE number validator (railride._validate.number, integer): each refusal, and each boundary of each kind."""

import math
import sys

import pytest

from railride._validate import LIMITS, integer, number
from railride.errors import InputError, ParameterError


@pytest.mark.parametrize("kind", sorted(LIMITS))
def test_every_boundary_is_inclusive_and_one_step_beyond_is_refused(kind):
    lim = LIMITS[kind]
    assert lim.low_inclusive and lim.high_inclusive
    assert number(lim.low, "x", "u", kind=kind) == lim.low
    assert number(lim.high, "x", "u", kind=kind) == lim.high
    below = math.nextafter(lim.low, -math.inf) if lim.low != 0 else -1e-300
    above = math.nextafter(lim.high, math.inf)
    for bad in (below, above):
        with pytest.raises(InputError, match=f"x = {bad!r} u is invalid"):
            number(bad, "x", "u", kind=kind)


def test_exclusive_boundaries_when_asked():
    assert number(1.0, "x", "", low=0.0, low_inclusive=False) == 1.0
    with pytest.raises(InputError, match="allowed is a finite number > 0"):
        number(0.0, "x", "", low=0.0, low_inclusive=False)
    with pytest.raises(InputError, match="allowed is a finite number < 5"):
        number(5.0, "x", "", high=5.0, high_inclusive=False)


@pytest.mark.parametrize("value,needle", [
    (True, "x = True is invalid: allowed is a number [kg] (not true/false)"),
    ("34000", "x = '34000' is invalid: allowed is a number [kg] (not text in quotes)"),
    ([1.0], "x = a list is invalid: allowed is a number [kg]"),
    (None, "x = 'None' is invalid: allowed is a number [kg]"),
    (10**400, "x = an integer of 1329 bits is invalid: allowed is a number [kg] within the float range"),
    (float("nan"), "x = nan kg is invalid: allowed is a finite number (not NaN)"),
    (float("inf"), "x = inf kg is invalid: allowed is a finite number"),
    (5e-324, "x = 5e-324 kg is invalid: allowed is a normal float"),
    (-sys.float_info.min / 2, "allowed is a normal float"),
], ids=["bool", "string", "list", "none", "huge-int", "nan", "inf", "subnormal", "negative-subnormal"])
def test_each_refusal_is_the_same_line_everywhere(value, needle):
    with pytest.raises(ParameterError) as exc:
        number(value, "x", "kg", cls=ParameterError)
    assert needle in str(exc.value) and "\n" not in str(exc.value)


def test_text_is_parsed_only_from_the_command_line():
    assert number(" 120 ", "speed", "km/h", kind="speed", from_text=True) == 120.0
    with pytest.raises(InputError, match="allowed is a number"):
        number("fast", "speed", "km/h", from_text=True)
    assert number(sys.float_info.min, "x", "") == sys.float_info.min and number(0.0, "x", "") == 0.0


@pytest.mark.parametrize("value,ok", [(2, True), (2_000_000, True), (1, False), (2_000_001, False), (2.0, False),
                                      (True, False), ("8", False), (10**400, False)],
                         ids=["low", "high", "below", "above", "float", "bool", "text", "huge"])
def test_integer_boundaries(value, ok):
    if ok:
        assert integer(value, "design.samples", 2, 2_000_000) == value
    else:
        with pytest.raises(InputError, match="design.samples = .* is invalid: allowed is an integer >= 2 and "
                                             "<= 2000000"):
            integer(value, "design.samples", 2, 2_000_000)
