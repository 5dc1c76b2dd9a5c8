"""THE number validator is the only one (issue 20, item 8): checks that had their own float() test go through
``railride._validate.number`` and refuse what it refuses (booleans, text, subnormals), with one line."""

import dataclasses

import numpy as np
import pytest

from railride._validate import positive
from railride.comfort.iso8041 import get_weighting
from railride.comfort.sperling_records import sperling_wz
from railride.errors import InputError, ParameterError
from railride.model.absorber import den_hartog_tuning
from railride.model.parameters import PAPER_VEHICLE
from railride.records import analyze_record, record_from_arrays

RECORD = 0.1 * np.random.default_rng(0).standard_normal(100 * 12)

POSITIVE_REFUSED = {"true": (True, "not true/false"), "numpy-true": (np.True_, "not true/false"),
                    "subnormal": (5e-320, "normal float"), "nan": (float("nan"), "not NaN"),
                    "zero": (0, "> 0 Hz"), "text-word": ("fast", "a number")}


@pytest.mark.parametrize("value, words", POSITIVE_REFUSED.values(), ids=POSITIVE_REFUSED)
def test_positive_is_the_number_validator(value, words):
    with pytest.raises(InputError, match=f"^fs = .* is invalid: allowed is .*{words}") as e:
        positive("fs", value, "Hz")
    number_like = not isinstance(value, (bool, np.bool_, str))     # the unit after a number, else with the range
    assert (" Hz is invalid" in str(e.value)) == number_like and (("[Hz]" in str(e.value)) != number_like)


def test_a_record_sampling_rate_of_true_is_refused_by_name():
    """``float(True)`` is 1.0: the old check took it as 1 Hz; the validator refuses a boolean as such."""
    with pytest.raises(InputError, match="fs = True is invalid: allowed is a number \\[Hz\\]"):
        sperling_wz(RECORD, True)


def test_analyze_zone_goes_through_the_validator():
    record = record_from_arrays({"az": RECORD}, 100.0, {"az": "z"})
    with pytest.raises(InputError, match="zone = True is invalid: allowed is a number \\[s\\]"):
        analyze_record(record, zone_s=True)
    with pytest.raises(InputError, match="zone = '300' is invalid: allowed is a number \\[s\\]"):
        analyze_record(record, zone_s="300")


@pytest.mark.parametrize("field, value", [("q1", True), ("k", "1.0"), ("f1_hz", np.True_), ("f2_hz", 5e-320)],
                         ids=["q1-true", "k-text", "f1-true", "f2-subnormal"])
def test_a_weighting_parameter_goes_through_the_validator(field, value):
    with pytest.raises(ParameterError, match=f"^Wb.{field} = "):
        dataclasses.replace(get_weighting("en12299_2009", "Wb"), **{field: value})


def test_the_absorber_mass_is_any_real_number_the_validator_takes():
    """A numpy integer is a number (the old isinstance check refused it); a subnormal is not."""
    assert den_hartog_tuning(PAPER_VEHICLE, np.int64(2000), 13.2) == den_hartog_tuning(PAPER_VEHICLE, 2000.0, 13.2)
    with pytest.raises(ParameterError, match="absorber mass = 5e-320 kg is invalid: allowed is a normal float"):
        den_hartog_tuning(PAPER_VEHICLE, 5e-320, 13.2)
