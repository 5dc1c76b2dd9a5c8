"""The lateral plane driven by the track in time (railride.timedomain.lateral_forced).

Facts asserted: the discrete poles are ``exp(λ dt)`` of the continuous ``state_matrices`` eigenvalues
(``eig`` of the matrix exponential against the exponential of ``eig``); a harmonic alignment and
cross-level under the four delayed wheelsets gives, after the transients, the floor acceleration of an
independent second-order frequency response (``−ω²M + iωC + K`` with each Maxwell branch as its complex
stiffness ``iωc k_s/(k_s + iωc)``, the inputs through ``E_K + iωD``) times the hold's ``sinc²`` with its
images; a constant alignment or cross-level is a static state; the floor rows are the point displacements
of docs/theory/stability.md §1.
"""

import numpy as np
import pytest
from scipy import optimize

from railride.errors import InputError
from railride.frequency.lateral import floor_rows
from railride.model.lateral_vehicle import GRAVITY
from railride.timedomain.lateral_forced import (
    channel_inputs,
    floor_points,
    lateral_outputs,
    lateral_plane,
    lateral_settle_time,
    lateral_static_state,
    simulate_lateral_response,
)
from railride.vehicle_file import preset

FS = 500.0
COACH = preset("paper-lateral")


@pytest.fixture(scope="module")
def plane160():
    return lateral_plane(COACH, 160.0, FS)


@pytest.mark.parametrize("speed", [20.0, 160.0, 400.0], ids=lambda v: f"{v:g}kmh")
def test_discrete_poles_are_exponentials_of_the_continuous_eigenvalues(speed):
    """``eig(Φ)``, Φ from one expm (Padé, scaling and squaring), against ``exp(λ dt)`` with λ from
    ``LateralSystem.state_matrices``: two independent computations of the same numbers."""
    plane = lateral_plane(COACH, speed, FS)
    lam = np.linalg.eigvals(plane.system.state_matrices([speed / 3.6])[0])
    poles = np.linalg.eigvals(plane.model.phi)
    expected = np.exp(lam / FS)
    rows, cols = optimize.linear_sum_assignment(np.abs(poles[:, None] - expected[None, :]))
    np.testing.assert_allclose(poles[rows], expected[cols], rtol=0, atol=1e-11)
    # the recursion's own poles are those of the kept modes, one of each conjugate pair
    kept = np.sort_complex(plane.model.poles)
    np.testing.assert_allclose(kept, np.sort_complex(expected[expected.imag >= 0]), atol=1e-11)
    assert np.all(np.abs(poles) < 1)


def test_an_unstable_speed_is_refused_in_one_line():
    """Above the linear critical speed (487.0 km/h, docs/theory/stability.md §6) a mode grows."""
    with pytest.raises(InputError, match=r"speed = 500 km/h is invalid: .*stable") as e:
        lateral_plane(COACH, 500.0, FS)
    assert "\n" not in str(e.value)
    with pytest.raises(InputError, match="hunts"):
        lateral_settle_time(COACH, 500.0)
    lateral_plane(COACH, 480.0, FS)


def test_floor_points_join_an_offset_to_the_point_before_it():
    """``--points M,y=1.2,B1`` splits at the commas: a lone ``y=`` belongs to the point before it."""
    got = floor_points(COACH, ["M", "y=1.2", "B1", "x=3,y=-0.5", "x=4"])
    assert [(g[1], g[2], g[3]) for g in got] == [("M", "M,y=1.2", True), ("B1", "B1", True),
                                                ("x=3", "x=3,y=-0.5", True), ("x=4", "x=4", True)]
    with pytest.raises(InputError, match=r"point y = 1.2 m is invalid: allowed is 0 on a vehicle without a lateral set"):
        floor_points(preset("paper"), ["M,y=1.2"])


def test_constant_inputs_are_static_states(plane160):
    """A uniform alignment carries the coach sideways; a uniform cross-level leans it: at rest, the floor
    reads ``g φ_c`` only."""
    n = plane160.system.n_dof
    lat = lateral_outputs(COACH, 160.0, FS, ["M"])
    u0 = channel_inputs(np.full((1, 4), 0.003), np.full((1, 4), 0.006), plane160.half_distances)[0]
    x0 = lateral_static_state(plane160, u0)
    np.testing.assert_allclose(plane160.model.A @ x0 + plane160.model.B0 @ u0, 0, atol=1e-9)
    y = simulate_lateral_response(plane160, np.tile(u0, (300, 1)), lat.cy)
    roll = x0[plane160.system.coordinates.index("carbody.roll")]
    np.testing.assert_allclose(y[:, 0], GRAVITY * roll, rtol=1e-9)
    assert roll != 0.0 and np.abs(x0[n:2 * n]).max() < 1e-15


def _frequency_response(system, speed, omega, u):
    """Second-order response ``q(ω)`` to the input amplitudes ``u``: Maxwell branches as complex stiffnesses."""
    iw = 1j * omega
    k = system.K.astype(complex)
    e = system.input_stiffness + iw * (system.input_damping + system.input_creep_damping / speed)
    for b, bu, ks, c in zip(system.series_rows, system.series_input_rows, system.series_stiffness,
                            system.series_damping):
        kstar = iw * c * ks / (ks + iw * c)
        k = k + kstar * np.outer(b, b)
        e = e - kstar * np.outer(b, bu)
    dyn = -omega**2 * system.M + iw * system.damping(speed) + k
    return np.linalg.solve(dyn, e @ u)


@pytest.mark.parametrize("f0", [0.6, 1.3, 4.0, 11.0, 27.0], ids=lambda v: f"{v:g}Hz")
def test_harmonic_track_gives_the_frequency_response_times_the_hold(plane160, f0):
    """``y_a = a cos(Ω x)``, ``u_c = c cos(Ω x + 0.7)`` under wheelsets at ``x + d_j``: after the transients
    the floor's ``a_y`` at M and B1 (and the roll part of ``a_z`` at B1, 1.1 m left of the centre line) is
    ``Re(e^{iωt} Σ_m sinc²((ω + mωs)dt/2) H(ω + mωs))``, ``H = (c0 − ω² c2)·q`` with the frequency domain's
    floor rows and ``q`` of the independent second-order response (module notes)."""
    system, v = plane160.system, plane160.speed
    d, e0 = plane160.positions, plane160.half_distances
    amp_a, amp_c = 2e-3, 1.5e-3
    lat = lateral_outputs(COACH, 160.0, FS, ["M", "B1,y=1.1"])
    t = np.arange(int(110 * FS)) / FS                    # transients e^{−0.19 t}: 1e-9 after 110 s
    w = 2 * np.pi * f0
    phase = w * (t[:, None] + d[None, :] / v)
    u = channel_inputs(amp_a * np.cos(phase), amp_c * np.cos(phase + 0.7), e0)
    y = simulate_lateral_response(plane160, u, lat.cy, lat.d0, lat.d1)
    tail = slice(-int(2 * FS), None)
    basis = np.column_stack([np.cos(w * t[tail]), np.sin(w * t[tail])])
    coef, *_ = np.linalg.lstsq(basis, y[tail], rcond=None)
    fitted = coef[0] - 1j * coef[1]
    assert np.abs(y[tail] - basis @ coef).max() < 1e-7 * np.abs(fitted).max()
    rows = [floor_rows(COACH, ["M", "B1,y=1.1"], "y", True, system), floor_rows(COACH, ["B1,y=1.1"], "z", False, system)]
    c0, c2 = np.vstack([r.c0 for r in rows]), np.vstack([r.c2 for r in rows])
    assert lat.roll_columns.tolist() == [1] and y.shape[1] == 3
    phasor = np.empty(2 * d.size, complex)
    phasor[0::2] = amp_a * np.exp(1j * w * d / v)
    phasor[1::2] = amp_c * np.exp(1j * (w * d / v + 0.7)) / (2 * e0)
    exact = np.zeros(3, complex)
    for m in range(-400, 401):             # the images' sum converges as 1/m (measured 2.5e-7 short at 300)
        om = w + m * 2 * np.pi * FS
        q = _frequency_response(system, v, om, phasor)
        h = (c0 - om**2 * c2) @ q
        exact += np.sinc(om / (2 * np.pi * FS)) ** 2 * h
    np.testing.assert_allclose(fitted, exact, rtol=1e-6, atol=1e-6 * np.abs(exact).max())


def test_bad_inputs_are_one_line():
    with pytest.raises(InputError, match="lateral set") as e:
        lateral_plane(preset("paper"), 160.0, FS)
    assert "\n" not in str(e.value)
    with pytest.raises(InputError, match="track channels"):
        channel_inputs(np.zeros((3, 4)), np.zeros((3, 3)), [0.75] * 4)
    plane = lateral_plane(COACH, 100.0, FS)
    with pytest.raises(InputError, match="u = array of shape"):
        simulate_lateral_response(plane, np.zeros((5, 3)), np.zeros((1, plane.n_states)))


@pytest.mark.parametrize("call", [lambda c: lateral_plane(c, 500.0, FS), lambda c: lateral_settle_time(c, 500.0)],
                         ids=["plane", "settle-time"])
def test_a_run_above_the_critical_speed_is_refused_naming_it(call):
    with pytest.raises(InputError, match=r"^speed = 500 km/h is invalid: allowed is a speed at which the lateral "
                                         r"plane is stable, below the linear critical speed 487\.0 km/h \(bogie "
                                         r"hunting, in phase"):
        call(preset("paper-lateral"))
