"""The whole vehicle: cross-checks with the bogie case, Klingel's limit, physical trends of the coach.

Facts checked:
- with the carbody held still and every suspension plane at the frame's centre of mass (so that
  the frame's roll decouples), each bogie of the vehicle has exactly the eigenvalues of the
  equivalent bogie case, and the same critical speed; with real heights and a roll restraint a
  million times stiffer, the critical speed tends to it;
- a rigid bogie of the vehicle (creep coefficients and primary → ∞) runs at Klingel's bogie
  wavelength;
- the built-in coach has a linear critical speed from bogie hunting; it rises with the yaw
  dampers' rate; without yaw dampers its hunting wavelength is within 10 % of Klingel's bogie
  wavelength; its carbody modes are named lower sway, upper sway and yaw, the lower sway the
  lower in frequency.
"""

import numpy as np
import pytest

from railride.errors import RailrideError
from railride.model.contact import klingel_wavelength
from railride.model.lateral_vehicle import PAPER_COACH
from railride.stability.analysis import KMH, critical_speed, root_locus, stability_map
from railride.stability.cases import EXAMPLES, case_from_dict, load_case

COACH = EXAMPLES / "paper_coach.toml"
SPEEDS = np.arange(20.0, 601.0, 5.0)


def flat(v=PAPER_COACH, **changes):
    """The coach with every suspension plane at the frame's centre of mass, no wheelset roll, plain dampers."""
    zb = v.bogie_cg_height
    return v.replace(primary_height=zb, primary_seat_height=zb, secondary_bottom_height=zb, secondary_top_height=zb,
                     dampers_lateral_bogie_height=zb, dampers_lateral_carbody_height=zb, traction_height=zb,
                     wheelset_roll_coefficient=0.0, dampers_yaw_series_stiffness=None,
                     dampers_lateral_series_stiffness=None, **changes)


def equivalent_bogie(v):
    """The bogie case of the vehicle's bogie under a fixed carbody (secondary values for the whole bogie)."""
    f11, f22, f23, f33 = v.creep()
    kgy, kgpsi = v.gravitational()
    yb, dt = v.dampers_yaw_bogie_semi_span, v.traction_semi_span
    return case_from_dict({
        "case": {"kind": "bogie"},
        "wheelset": {"mass": v.wheelset_mass, "yaw_inertia": v.wheelset_yaw_inertia,
                     "rolling_radius": v.wheelset_rolling_radius,
                     "contact_half_distance": v.wheelset_contact_half_distance, "conicity": v.wheelset_conicity},
        "contact": {"f11": f11, "f22": f22, "f23": f23, "f33": f33, "spin": v.contact_spin,
                    "lateral_gravitational_stiffness": kgy, "yaw_gravitational_stiffness": kgpsi},
        "bogie": {"mass": v.bogie_mass, "yaw_inertia": v.bogie_yaw_inertia, "semi_wheelbase": v.bogie_semi_wheelbase},
        "primary": {"lateral_stiffness": v.primary_lateral_stiffness,
                    "longitudinal_stiffness": v.primary_longitudinal_stiffness,
                    "longitudinal_semi_span": v.primary_semi_span},
        "secondary": {"lateral_stiffness": 2 * v.secondary_lateral_stiffness + 2 * v.traction_lateral_stiffness,
                      "lateral_damping": v.dampers_lateral_damping,
                      "yaw_stiffness": 2 * v.secondary_longitudinal_stiffness * v.secondary_semi_span**2
                      + 2 * v.traction_longitudinal_stiffness * dt**2,
                      "yaw_damping": 2 * v.dampers_yaw_damping * yb**2 + 2 * v.traction_longitudinal_damping * dt**2},
    })


def test_the_shipped_file_is_the_built_in_coach():
    case = load_case(COACH)
    assert case.kind == "vehicle" and case.vehicle == PAPER_COACH
    assert np.array_equal(case.system.K, PAPER_COACH.system().K)
    assert case.system.coordinates[:3] == ("carbody.y", "carbody.roll", "carbody.yaw") and case.system.n_dof == 17


@pytest.mark.parametrize("speed_kmh", [100.0, 250.0, 400.0])
def test_fixed_carbody_bogie_has_the_bogie_case_eigenvalues(speed_kmh):
    v = flat()
    vehicle = v.system(fixed_carbody=True)
    bogie = equivalent_bogie(v).system
    assert vehicle.n_dof == 2 * 3 + 4 * 2 and vehicle.n_series == 0
    w_v = np.linalg.eigvals(vehicle.state_matrices([speed_kmh * KMH])[0])
    w_b = np.linalg.eigvals(bogie.state_matrices([speed_kmh * KMH])[0])
    for s in w_b:
        close = np.abs(w_v - s) < 1e-7 * max(abs(s), 1.0)
        assert close.sum() >= 2, s          # once for each of the two bogies


def test_fixed_carbody_critical_speed_equals_the_bogie_case():
    v = flat()
    bogie = critical_speed(equivalent_bogie(v).system, SPEEDS)
    assert bogie.status == "critical"
    assert critical_speed(v.system(fixed_carbody=True), SPEEDS).speed_kmh == pytest.approx(bogie.speed_kmh, abs=0.01)
    # real heights, the frame's roll held a million times stiffer: the bogie case again
    stiff = PAPER_COACH.replace(secondary_anti_roll_stiffness=1.5e12, wheelset_roll_coefficient=0.0,
                                dampers_yaw_series_stiffness=None, dampers_lateral_series_stiffness=None)
    got = critical_speed(stiff.system(fixed_carbody=True), SPEEDS).speed_kmh
    assert got == pytest.approx(critical_speed(equivalent_bogie(stiff).system, SPEEDS).speed_kmh, abs=0.05)


def test_rigid_bogie_of_the_vehicle_runs_at_klingels_bogie_wavelength():
    v = flat(contact_f11=1e10, contact_f22=1e10, primary_lateral_stiffness=1e14, primary_longitudinal_stiffness=1e14,
             secondary_lateral_stiffness=0.0, secondary_longitudinal_stiffness=0.0, traction_lateral_stiffness=0.0,
             traction_longitudinal_stiffness=0.0, traction_longitudinal_damping=0.0, dampers_yaw_damping=0.0,
             dampers_lateral_damping=0.0, contact_lateral_gravitational_stiffness=0.0,
             contact_yaw_gravitational_stiffness=0.0)
    s = root_locus(v.system(fixed_carbody=True), [108.0]).eigenvalues[0]
    s = s[~np.isnan(s.real) & (s.imag > 0)]
    f = abs(s[np.argmax(s.real)].imag) / (2 * np.pi)
    expected = klingel_wavelength(v.wheelset_rolling_radius, v.wheelset_contact_half_distance, v.wheelset_conicity,
                                  v.bogie_semi_wheelbase)
    assert 108.0 * KMH / f == pytest.approx(expected, rel=1e-6)


@pytest.fixture(scope="module")
def coach_critical():
    return critical_speed(PAPER_COACH.system(), SPEEDS)


def test_coach_critical_speed_is_bogie_hunting(coach_critical):
    c = coach_critical
    assert c.status == "critical" and c.mode == "bogie hunting, in phase"
    klingel = PAPER_COACH.system().kinematic_wavelength
    assert klingel < c.wavelength_m < 2 * klingel
    assert c.frequency_hz == pytest.approx(c.speed_kmh * KMH / c.wavelength_m, rel=1e-12)


def test_critical_speed_rises_with_the_yaw_dampers():
    rates = [0.0, 50e3, 100e3, 150e3, 205_714.0]
    vc = [critical_speed(PAPER_COACH.replace(dampers_yaw_damping=c).system(), SPEEDS).speed_kmh for c in rates]
    assert all(np.diff(vc) > 0), vc


def test_without_yaw_dampers_hunting_runs_near_klingels_bogie_wavelength():
    system = PAPER_COACH.replace(dampers_yaw_damping=0.0).system()
    c = critical_speed(system, SPEEDS)
    assert c.wavelength_m == pytest.approx(system.kinematic_wavelength, rel=0.10)


def test_carbody_modes_are_named_by_motion():
    locus = root_locus(PAPER_COACH.system(), np.arange(50.0, 301.0, 10.0))
    assert len(set(locus.names)) == len(locus.names)
    for name in ("carbody lower sway", "carbody upper sway", "carbody yaw", "bogie hunting, in phase"):
        assert name in locus.names, locus.names
    assert any("kinematic" in n for n in locus.names)
    f = locus.frequency_hz[-1]
    assert f[locus.names.index("carbody lower sway")] < f[locus.names.index("carbody upper sway")]


def test_vehicle_map_over_conicity():
    case = load_case(COACH)
    smap = stability_map(case, [0.1, 0.3], np.arange(100.0, 601.0, 25.0))
    assert smap.least_damping.shape == (2, 21)
    assert case.conicity == 0.15 and case.with_conicity(0.3).vehicle.wheelset_conicity == 0.3
    assert smap.critical_speed_kmh[1] < smap.critical_speed_kmh[0]


def _coach(section, key, value):
    import tomllib

    data = tomllib.loads(COACH.read_text())
    if value is None:
        del data[section][key]
    else:
        data.setdefault(section, {})[key] = value
    return data


BAD = [
    ("conicity-zero", "wheelset", "conicity", 0.0, r"\[wheelset\] conicity = 0"),
    ("creep-negative", "contact", "f22", -1e6, r"f22 = -1000000.0 N is invalid"),
    ("axle-load", "wheelset", "axle_load", 200e3, r"axle_load = 200000 N does not match the masses above it"),
    ("unknown-key", "dampers", "yaw_dampin", 1.0, r"unknown key '\[dampers\] yaw_dampin'"),
    ("missing-key", "carbody", "roll_inertia", None, r"\[carbody\] roll_inertia \[kg m\^2\] is missing"),
    ("wheelset-section", "secondary", "longitudinal_semi_span", 1.0, r"unknown key '\[secondary\] longitudinal_semi"),
    ("bogie-case-section", "case", "kind", "wheelset", r"section \[carbody\] does not belong to a wheelset case"),
]


@pytest.mark.parametrize("section, key, value, pattern", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_vehicle_file_is_one_line(section, key, value, pattern):
    data = _coach(section, key, value)
    if key == "f22":
        data["contact"] = {"f11": 1e7, "f22": -1e6}
    with pytest.raises(RailrideError, match=pattern) as info:
        case_from_dict(data)
    assert "\n" not in str(info.value)


def test_a_carbody_with_no_lateral_restraint_is_named():
    data = _coach("secondary", "lateral_stiffness", 0.0)
    data["traction"]["lateral_stiffness"] = 0.0
    with pytest.raises(RailrideError, match="the body 'carbody' has no lateral restraint"):
        case_from_dict(data)


def test_the_critical_speed_below_a_speed_is_the_fine_grid_s():
    """``critical_speed_below`` (a 10 km/h grid up to the speed, refined by Brent) against a 1 km/h grid: the same
    crossing to the refinement's 0.01 km/h; below the critical speed it says stable."""
    from railride.stability.analysis import critical_speed_below

    system = PAPER_COACH.system()
    coarse, fine = critical_speed_below(system, 500.0), critical_speed(system, np.arange(10.0, 501.0))
    assert coarse.status == fine.status == "critical" and abs(coarse.speed_kmh - fine.speed_kmh) < 0.02
    assert critical_speed_below(system, 400.0).status == "stable"
