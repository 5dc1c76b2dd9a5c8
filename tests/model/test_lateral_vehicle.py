"""The 3-D lateral elements and the whole vehicle's matrices: closed forms and structure.

Facts checked:
- a body on a pair of vertical springs at ±b has the roll frequency √(2 k b²/I); with the
  lateral spring a height h below its centre of mass and its weight on the springs, its two
  sway frequencies, its static response to a lateral force and its stiffness matrix are the
  closed forms of docs/theory/stability.md §1 (the gravitational term -m g h included);
- a body hanging from springs above its centre of mass gains the pendulum stiffness +P h;
- longitudinal springs at ±d give the yaw stiffness 2 k d²;
- a damper in series with a spring (Maxwell) has the eigenvalues of the characteristic
  equation m s² + k + c ks s/(ks + c s) = 0, and the plain damper's as ks grows;
- the wheelset's gravitational stiffness of circular profiles is Karnopp's 2N/(R - R');
- the whole vehicle's suspension matrices are symmetric, positive semi-definite and invariant
  under the fore-and-aft mirror that swaps the bogies and reverses yaw.
"""

import math

import numpy as np
import pytest

from railride.errors import ParameterError
from railride.model.contact import gravitational_stiffness
from railride.model.lateral import (
    LateralBody,
    LateralLink,
    RollLink,
    SpringDamper,
    WheelRailContact,
    YawLink,
    assemble_lateral,
)
from railride.model.lateral_vehicle import GRAVITY, PAPER_COACH

M, I, B, H, KZ, KY = 2000.0, 900.0, 0.9, 0.8, 2.0e5, 1.5e5


def box(h=H, preload=True, kz=KZ):
    """A box of mass M on two vertical springs at ±B and a lateral spring, both h below its centre of mass."""
    body = LateralBody("box", M, 500.0, roll_inertia=I, height=1.0 + h)
    p = 0.5 * M * GRAVITY if preload else 0.0
    els = [SpringDamper("box", None, "z", kz, at_a=(0.0, s, -h), at_b=(0.0, s, 1.0), preload=p) for s in (B, -B)]
    els += [SpringDamper("box", None, "y", KY, at_a=(0.0, 0.0, -h), at_b=(0.0, 0.0, 1.0)),
            YawLink("box", None, 1e5)]
    return assemble_lateral([body], els)


def test_roll_frequency_on_a_spring_pair():
    s = box(h=0.0)  # springs at the height of the centre of mass: roll alone, no gravitational term
    w2 = np.linalg.eigvals(np.linalg.solve(s.M[:2, :2], s.K[:2, :2]))
    assert sorted(w2) == pytest.approx(sorted([KY / M, 2 * KZ * B**2 / I]), rel=1e-12)


def test_sway_of_a_body_on_springs_below_its_centre_of_mass():
    s = box()
    kroll = 2 * KZ * B**2 - M * GRAVITY * H                    # springs' roll stiffness and the weight's
    K = np.array([[KY, KY * H], [KY * H, KY * H**2 + kroll]])  # u_y at the springs = y + h phi
    np.testing.assert_allclose(s.K[:2, :2], K, rtol=1e-14)
    # det(K - w^2 M) = 0 by hand
    a, b, c = M * I, -(M * (KY * H**2 + kroll) + I * KY), KY * kroll
    w2 = sorted([(-b - math.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)])
    got = np.linalg.eigvals(np.linalg.solve(s.M[:2, :2], s.K[:2, :2]))
    assert sorted(got.real) == pytest.approx(w2, rel=1e-12)
    # a lateral force F at the centre of mass: phi = -F h / kroll, y = F/KY - h phi
    F = 1000.0
    y, phi = np.linalg.solve(s.K[:2, :2], [F, 0.0])
    assert phi == pytest.approx(-F * H / kroll, rel=1e-12)
    assert y == pytest.approx(F / KY + F * H * H / kroll, rel=1e-12)


def test_pendulum_term_of_a_body_hanging_from_springs():
    hung = box(h=-H)                                           # the springs H above the centre of mass
    free = box(h=-H, preload=False)
    assert hung.K[1, 1] - free.K[1, 1] == pytest.approx(+M * GRAVITY * H, rel=1e-12)
    assert box().K[1, 1] - box(preload=False).K[1, 1] == pytest.approx(-M * GRAVITY * H, rel=1e-12)


def test_longitudinal_springs_at_an_offset_give_yaw_stiffness():
    body = LateralBody("b", 100.0, 50.0)
    k, d = 3.0e5, 1.1
    s = assemble_lateral([body], [LateralLink("b", None, 1e5)] + [
        SpringDamper("b", None, "x", k, at_a=(0.3, side, 0.2), at_b=(0.0, side, 0.0)) for side in (d, -d)])
    assert s.K[1, 1] == pytest.approx(2 * k * d * d, rel=1e-14) and s.K[0, 1] == 0.0


def test_anti_roll_bar_needs_roll_coordinates():
    s = box()
    bar = assemble_lateral([LateralBody("box", M, 500.0, roll_inertia=I)],
                           [RollLink("box", None, 7e5), LateralLink("box", None, 1e5), YawLink("box", None, 1e5)])
    assert bar.K[1, 1] == 7e5 and s.coordinates == ("box.y", "box.roll", "box.yaw")
    with pytest.raises(ParameterError, match="has no roll coordinate"):
        assemble_lateral([LateralBody("w", 1.0, 1.0)], [RollLink("w", None, 1.0), LateralLink("w", None, 1.0),
                                                        YawLink("w", None, 1.0)])


@pytest.mark.parametrize("ks", [2e5, 5e6])
def test_maxwell_branch_characteristic_equation(ks):
    m, k, c = 50.0, 4e4, 1.2e3
    body = LateralBody("m", m, 1.0)
    s = assemble_lateral([body], [LateralLink("m", None, k), YawLink("m", None, 1.0),
                                  SpringDamper("m", None, "y", 0.0, c, series_stiffness=ks)])
    assert s.n_series == 1 and s.n_states == 5 and not s.C_suspension.any()
    lam = np.linalg.eigvals(s.state_matrices([10.0])[0])
    lam = lam[np.abs(lam) > 1.5]                                  # drop the yaw pair (1 rad/s)
    residual = m * lam**2 + k + c * ks * lam / (ks + c * lam)
    assert np.max(np.abs(residual)) < 1e-8 * k
    assert lam.size == 3                                          # a complex pair and the branch's real root


def test_maxwell_tends_to_the_plain_damper():
    def lateral(ks):
        s = assemble_lateral([LateralBody("m", 50.0, 1.0)], [
            LateralLink("m", None, 4e4), YawLink("m", None, 1.0), SpringDamper("m", None, "y", 0.0, 1.2e3,
                                                                             series_stiffness=ks)])
        lam = np.linalg.eigvals(s.state_matrices([10.0])[0])
        return lam[np.argmax(lam.imag)]
    plain = -1.2e3 / 100.0 + 1j * math.sqrt(4e4 / 50.0 - (1.2e3 / 100.0) ** 2)
    assert abs(lateral(1e12) - plain) < 1e-6 * abs(plain)
    assert abs(lateral(1e5) - plain) > 1e-2 * abs(plain)


def test_gravitational_stiffness_of_circular_profiles_is_karnopps():
    W, R, Rr, e0 = 40e3, 0.23, 0.2, 0.72                      # 2N = 40 kN, Karnopp's wheel and rail radii
    kgy, kgpsi = gravitational_stiffness(W, e0, math.radians(1.0), e0 / (R - Rr))
    assert kgy == pytest.approx(2 * 20e3 / (R - Rr), rel=1e-14)
    assert kgpsi == pytest.approx(-W * e0 * math.radians(1.0), rel=1e-14)


def test_roll_coefficient_adds_the_contact_points_roll_velocity():
    def creep(gamma):
        return assemble_lateral([LateralBody("w", 1.0, 1.0)], [
            WheelRailContact("w", 0.46, 0.75, 0.2, 1e7, 9e6, roll_coefficient=gamma)]).C_creep[0, 0]
    assert creep(0.2) == pytest.approx(creep(0.0) * (1 + 0.46 * 0.2 / 0.75), rel=1e-14)


def _mirror(system):
    """Fore-and-aft mirror: bogie 1 <-> 2, wheelset 1 <-> 4, 2 <-> 3, yaw -> -yaw."""
    swap = {"bogie 1": "bogie 2", "bogie 2": "bogie 1", "wheelset 1": "wheelset 4", "wheelset 4": "wheelset 1",
            "wheelset 2": "wheelset 3", "wheelset 3": "wheelset 2", "carbody": "carbody"}
    c = system.coordinates
    P = np.zeros((len(c), len(c)))
    for i, name in enumerate(c):
        body, coord = name.rsplit(".", 1)
        P[c.index(f"{swap[body]}.{coord}"), i] = -1.0 if coord == "yaw" else 1.0
    return P


def test_vehicle_matrices_structure_and_fore_aft_mirror():
    s = PAPER_COACH.system()
    assert s.n_dof == 17 and np.count_nonzero(s.M - np.diag(np.diag(s.M))) == 0
    Ks = s.K_suspension
    np.testing.assert_allclose(Ks, Ks.T, rtol=0, atol=1e-6 * np.abs(Ks).max())
    P = _mirror(s)
    for A in (s.M, Ks, s.C_suspension, s.series_rows.T @ s.series_rows):
        np.testing.assert_allclose(P @ A @ P.T, A, rtol=0, atol=1e-9 * max(np.abs(A).max(), 1.0))
    # the carbody's roll stiffness by hand: air springs and anti-roll bars, the lateral stiffness of
    # air springs (at mid-height) and traction rods below the centre of mass, and the weight on the
    # air springs' upper faces 1.122 m below it (-m g h)
    v, zc = PAPER_COACH, PAPER_COACH.carbody_cg_height
    mid = 0.5 * (v.secondary_top_height + v.secondary_bottom_height)
    by_hand = (4 * v.secondary_vertical_stiffness * v.secondary_semi_span**2 + 2 * v.secondary_anti_roll_stiffness
               + 4 * v.secondary_lateral_stiffness * (mid - zc) ** 2
               + 4 * v.traction_lateral_stiffness * (v.traction_height - zc) ** 2
               + v.carbody_mass * GRAVITY * (v.secondary_top_height - zc))
    i = s.coordinates.index("carbody.roll")
    assert s.K[i, i] == pytest.approx(by_hand, rel=1e-12)
    assert v.carbody_mass * GRAVITY * (v.secondary_top_height - zc) < 0


def test_axle_load_must_match_the_vehicle_masses():
    with pytest.raises(ParameterError, match=r"\[wheelset\] axle_load = 200000 N does not match") as info:
        PAPER_COACH.replace(wheelset_axle_load=200e3)
    assert "\n" not in str(info.value)
    assert PAPER_COACH.replace(wheelset_axle_load=1.01 * PAPER_COACH.implied_axle_load).axle_load > 0


def _edge_values(limits):
    """Values just inside and just outside each end of ``limits`` (relative steps of 1e-9, or 1e-9 absolute at 0)."""
    def step(x):
        return 1e-9 * max(abs(x), 1.0)

    inside = [limits.low if limits.low_inclusive else limits.low + step(limits.low),
              limits.high if limits.high_inclusive else limits.high - step(limits.high)]
    outside = [limits.low - step(limits.low) if limits.low_inclusive else limits.low,
               limits.high + step(limits.high) if limits.high_inclusive else limits.high]
    return inside, outside


@pytest.mark.parametrize("name", ["wheelset_conicity", "dampers_yaw_damping", "dampers_yaw_series_stiffness",
                                  "dampers_lateral_damping", "carbody_mass", "primary_height",
                                  "carbody_half_width"])
def test_field_limits_are_what_the_vehicle_accepts(name):
    """field_limits reads the same check the validation applies: each end is accepted or refused as it says."""
    from railride.model.lateral_vehicle import field_limits

    limits = field_limits(name)
    inside, outside = _edge_values(limits)
    for value in inside:
        assert getattr(PAPER_COACH.replace(**{name: value}), name) == value
    for value in outside:
        with pytest.raises(ParameterError, match="is invalid: allowed is"):
            PAPER_COACH.replace(**{name: value})


def test_field_limits_of_an_unknown_or_boolean_field_is_refused():
    from railride.model.lateral_vehicle import field_limits

    for name in ("wheelset_conicty", "contact_spin"):
        with pytest.raises(ParameterError, match=f"unknown lateral vehicle parameter '{name}'"):
            field_limits(name)
    assert field_limits("wheelset_conicity").doc.startswith("equivalent conicity")


def test_a_carbody_half_width_beyond_any_loading_gauge_is_refused():
    """15.525 m (a slipped decimal point of 1.5525 m) would rate floor points 10 m off the centre line."""
    from railride.model.lateral_vehicle import field_limits

    assert (field_limits("carbody_half_width").low, field_limits("carbody_half_width").high) == (0.0, 2.5)
    with pytest.raises(ParameterError, match=r"half_width = 15.525 m is invalid: allowed is .*<= 2.5 m"):
        PAPER_COACH.replace(carbody_half_width=15.525)
