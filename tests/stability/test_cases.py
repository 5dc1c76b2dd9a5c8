"""Stability case files: the shipped examples, the Hertz path, and every refusal as one line."""

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from railride.errors import ConfigError, ParameterError, RailrideError
from railride.model.contact import combined_curvatures, creep_coefficients, hertz_contact
from railride.stability.cases import (
    AXLE_LOAD_TOLERANCE,
    EXAMPLES,
    GRAVITY,
    case_from_dict,
    load_case,
)

REPO_EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "stability"


def bogie():
    return tomllib.loads((EXAMPLES / "bogie_fixed_frame.toml").read_text())


def wheelset():
    return tomllib.loads((EXAMPLES / "karnopp_wheelset.toml").read_text())


@pytest.mark.parametrize("name", ["karnopp_wheelset.toml", "bogie_fixed_frame.toml", "paper_coach.toml"])
def test_repository_examples_are_the_shipped_ones(name):
    if not REPO_EXAMPLES.is_dir():
        pytest.skip("not run from a source tree")
    assert (REPO_EXAMPLES / name).read_bytes() == (EXAMPLES / name).read_bytes()


def test_karnopp_file_builds_the_two_equations():
    s = load_case(EXAMPLES / "karnopp_wheelset.toml").system
    assert s.coordinates == ("wheelset.y", "wheelset.yaw")
    np.testing.assert_allclose(s.M, np.diag([1000.0, 518.4]))
    np.testing.assert_allclose(s.C_creep, np.diag([2e6, 2e6 * 0.72**2]))
    np.testing.assert_allclose(s.K, [[1.3333333e6 + 2 * 13000.0, -2e6],
                                     [2e6 * 0.72 * 0.13380911 / 0.46, 2 * 13000.0 * 0.36**2]], rtol=1e-14)
    assert not s.C_suspension.any()


def test_bogie_file_builds_six_coordinates():
    s = load_case(EXAMPLES / "bogie_fixed_frame.toml").system
    assert s.coordinates == ("frame.y", "frame.yaw", "leading wheelset.y", "leading wheelset.yaw",
                             "trailing wheelset.y", "trailing wheelset.yaw")
    # the frame's lateral row: secondary 0.3e6 + 2 wheelsets x 2 sides x 5e6
    assert s.K[0, 0] == pytest.approx(0.3e6 + 4 * 5e6)
    # the frame yaw: secondary + primary yaw 2 x (2 k d^2) + lateral springs at +-a: 2 x (2 k) a^2
    assert s.K[1, 1] == pytest.approx(0.3e6 + 2 * 2 * 10e6 * 1.0 + 2 * 2 * 5e6 * 1.25**2)
    # a wheelset's lateral displacement couples to the frame's yaw through its arm a (sign: leading at +a)
    assert s.K[2, 1] == pytest.approx(-2 * 5e6 * 1.25) and s.K[4, 1] == pytest.approx(2 * 5e6 * 1.25)
    assert np.allclose(s.K[:2, :2], s.K[:2, :2].T)


def test_hertz_path_gives_kalker_coefficients():
    data = wheelset()
    data["contact"] = {"rail_profile_radius": 0.3, "poisson_ratio": 0.28, "reduction": 0.6,
                       "lateral_gravitational_stiffness": 1e6}
    data["wheelset"]["axle_load"] = 100e3
    s = case_from_dict(data).system
    ellipse = hertz_contact(50e3, *combined_curvatures(0.46, rail_profile_radius=0.3))
    f = creep_coefficients(ellipse, reduction=0.6)
    assert s.C_creep[0, 0] == pytest.approx(2 * f.f22, rel=1e-14)
    assert s.C_creep[1, 1] == pytest.approx(2 * f.f11 * 0.72**2 + 2 * f.f33, rel=1e-14)
    assert s.C_creep[0, 1] == pytest.approx(2 * f.f23, rel=1e-14) and f.f23 > 0
    data["contact"]["spin"] = False
    assert case_from_dict(data).system.C_creep[0, 1] == 0.0


def test_inertial_carbody_and_matching_axle_load():
    data = bogie()
    data["carbody"] = {"mass": 16000.0, "yaw_inertia": 2.0e5}
    implied = GRAVITY * (1500.0 + 0.5 * (2500.0 + 16000.0))
    data["wheelset"]["axle_load"] = implied * (1 + AXLE_LOAD_TOLERANCE / 2)
    s = case_from_dict(data).system
    assert "carbody.y" in s.coordinates and s.n_dof == 8


def _with(data, section, key, value):
    data = copy.deepcopy(data)
    if value is None:
        data.get(section, {}).pop(key, None)
    else:
        data.setdefault(section, {})[key] = value
    return data


BAD = [
    ("conicity-zero", wheelset, "wheelset", "conicity", 0.0, r"\[wheelset\] conicity = 0"),
    ("conicity-negative", wheelset, "wheelset", "conicity", -0.1, r"\[wheelset\] conicity = -0.1"),
    ("creep-negative", wheelset, "contact", "f22", -1e6, r"\[contact\] f22 = -1000000.0 N is invalid: allowed is a finite number >= 0 N"),
    ("creep-zero", wheelset, "contact", "f11", 0.0, r"f11 = 0 N is invalid"),
    ("unknown-key", wheelset, "primary", "lateral_stifness", 1.0, r"unknown key '\[primary\] lateral_stifness'"),
    ("missing-key", wheelset, "wheelset", "mass", None, r"\[wheelset\] mass \[kg\] is missing"),
    ("text-number", wheelset, "wheelset", "mass", "1000", r"\[wheelset\] mass = '1000' is invalid: allowed is a number \[kg\] \(not text in quotes\)"),
    ("bool-number", wheelset, "wheelset", "mass", True, r"\[wheelset\] mass = True is invalid: allowed is a number \[kg\] \(not true/false\)"),
    ("huge-integer", wheelset, "wheelset", "mass", 10**400, r"\[wheelset\] mass = an integer of"),
    ("mixed-sections", wheelset, "secondary", "lateral_stiffness", 1.0,
     r"section \[secondary\] does not belong to a wheelset case"),
    ("vehicle-section", wheelset, "vehicle", "carbody_mass", 3.4e4, r"section \[vehicle\] does not belong"),
    ("vehicle-kind-wheelset-sections", wheelset, "case", "kind", "vehicle",
     r"section \[carbody\] is missing from the vehicle case"),
    ("both-contacts", wheelset, "contact", "rail_profile_radius", 0.3, r"f11 and rail_profile_radius were both"),
    ("spin-not-bool", wheelset, "contact", "spin", 1, r"\[contact\] spin = 1 is invalid: allowed is true or false"),
]


@pytest.mark.parametrize("make, section, key, value, pattern", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_case_is_one_line(make, section, key, value, pattern):
    with pytest.raises(RailrideError, match=pattern) as info:
        case_from_dict(_with(make(), section, key, value))
    assert "\n" not in str(info.value)


def test_axle_load_must_match_the_masses():
    data = bogie()
    data["carbody"] = {"mass": 16000.0, "yaw_inertia": 2.0e5}
    data["wheelset"]["axle_load"] = 200e3
    with pytest.raises(ConfigError, match=r"axle_load = 200000 N does not match the masses above it"):
        case_from_dict(data)


def test_a_body_without_lateral_restraint_is_named():
    data = bogie()
    data["primary"]["lateral_stiffness"] = 0.0
    data["secondary"]["lateral_stiffness"] = 0.0
    with pytest.raises(ParameterError, match="the body 'frame' has no lateral restraint"):
        case_from_dict(data)


def test_case_with_conicity_replaces_only_the_conicity():
    case = load_case(EXAMPLES / "bogie_fixed_frame.toml")
    other = case.with_conicity(0.3)
    assert other.conicity == 0.3 and case.conicity == 0.15
    assert other.system.K[3, 2] == pytest.approx(2 * case.system.K[3, 2])
    with pytest.raises(ParameterError, match="conicity = 0"):
        case.with_conicity(0.0)
