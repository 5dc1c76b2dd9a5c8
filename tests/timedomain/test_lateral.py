"""The lateral plane in time (``railride.timedomain.lateral``): facts the run must show.

- **Eigenvalues against the time domain** (issue 21 §5): for the bogie and the Karnopp wheelset
  at 2 % and 3 % below and above their linear critical speed, the growth or decay rate the run
  shows equals Re s of the least damped eigenvalue (``stability.analysis.root_locus``) and its
  frequency Im s/2π. The issue asks for 1 %; the exact stepping and the extremum fit give
  some 1e-8, so the tests hold them to 1e-6, and the sign of the rate to the side of the
  critical speed.
- **Independent integrations:** the stepped record equals scipy's DOP853 on ``M q̈ + C q̇ + K q = 0``
  built from the matrices (not from ``state_matrices``), and the modal sum ``V e^{Λt} V⁻¹ x(0)``.
- **Closed forms:** a mass on a spring and damper to the ground (assembled with
  ``assemble_lateral``, no contact) follows the free response of a single degree of freedom,
  underdamped, critically damped and undamped (Thomson & Dahm §2.6), and the estimator reads
  ``σ = -ζω_n`` and ``ω_n √(1-ζ²)/2π`` off it.
- **Energy:** without damping ``½q̇ᵀMq̇ + ½qᵀKq`` stays constant; with damping it never rises
  and falls by exactly the energy dissipated, ``∫ q̇ᵀ C q̇ dt``.
- **Bad input** is one line naming the field, the value and what is allowed.

Mirror symmetry between the planes (a lateral input moves no bounce or pitch, a vertical input
no lateral coordinate, issue 21 §5) needs one vehicle that carries both planes; the lateral
system here has only lateral coordinates, so that test belongs with the whole 3-D vehicle and
is not faked here.
"""

import math

import numpy as np
import pytest
from scipy import linalg
from scipy.integrate import simpson, solve_ivp

from railride.errors import InputError, RailrideError
from railride.model.lateral import LateralBody, LateralLink, YawLink, assemble_lateral
from railride.stability.analysis import critical_speed, root_locus
from railride.stability.cases import EXAMPLES, load_case
from railride.timedomain.lateral import (
    MAX_INITIAL,
    MAX_RUN_VALUES,
    growth_rate,
    simulate_lateral,
)

CASES = {"karnopp_wheelset": "wheelset.y", "bogie_fixed_frame": "leading wheelset.y"}


@pytest.fixture(scope="module")
def systems():
    """Each example case's system and its linear critical speed [km/h]."""
    out = {}
    for name in CASES:
        system = load_case(EXAMPLES / f"{name}.toml").system
        out[name] = (system, critical_speed(system, np.arange(36.0, 601.0, 1.0)).speed_kmh)
    return out


def _least_damped(system, speed_kmh):
    """The least damped eigenvalue of the stability solver (one of the pair, Im >= 0)."""
    s = root_locus(system, [speed_kmh]).eigenvalues[0]
    return s[np.nanargmax(s.real)]


@pytest.mark.parametrize("factor", [0.97, 0.98, 1.02, 1.03])
@pytest.mark.parametrize("case", list(CASES))
def test_growth_rate_and_frequency_equal_the_least_damped_eigenvalue(systems, case, factor):
    system, vc = systems[case]
    speed = factor * vc
    s = _least_damped(system, speed)
    run = simulate_lateral(system, speed, {CASES[case]: 1e-3}, duration_s=10.0)
    g = run.growth_rate()
    assert (g.rate_1_s > 0) == (factor > 1)                 # decays below the critical speed, grows above
    assert g.rate_1_s == pytest.approx(s.real, rel=1e-6)   # issue 21 §5 asks 1 %
    assert g.frequency_hz == pytest.approx(s.imag / (2 * np.pi), rel=1e-6)
    assert g.extrema > 70 and g.residual < 1e-6            # one mode alone in the window
    # every coordinate shows the same mode, and the window chosen by the eigenvalues does not decide it
    for c in system.coordinates:
        h = run.growth_rate(c, start_s=2.0)
        assert h.rate_1_s == pytest.approx(s.real, rel=1e-5) and h.frequency_hz == pytest.approx(g.frequency_hz,
                                                                                                rel=1e-6)


def test_bogie_measured_numbers_as_the_guide_shows(systems):
    """The numbers printed in docs/guide/lateral-time-domain.md."""
    system, vc = systems["bogie_fixed_frame"]
    assert vc == pytest.approx(350.6, abs=0.05)
    run = simulate_lateral(system, 0.97 * vc, {"leading wheelset.y": 1e-3}, duration_s=10.0)
    g = run.growth_rate()
    assert g.coordinate == "frame.y"
    assert g.rate_1_s == pytest.approx(-0.4211, abs=1e-4) and g.frequency_hz == pytest.approx(5.976, abs=1e-3)


def test_an_early_window_sees_two_modes_and_says_so(systems):
    """Before the fast modes have gone the fit is not one line: the residual shows it."""
    system, vc = systems["karnopp_wheelset"]
    run = simulate_lateral(system, 0.97 * vc, {"wheelset.y": 1e-3}, duration_s=10.0)
    assert run.growth_rate("wheelset.yaw", start_s=0.0).residual > 100 * run.growth_rate("wheelset.yaw").residual


@pytest.mark.parametrize("case", list(CASES))
def test_stepping_equals_an_independent_integrator(systems, case):
    """DOP853 on M q'' + (C_s + C_c/V) q' + K q = 0 from the matrices themselves, tight tolerances."""
    system, vc = systems[case]
    v = vc / 3.6
    n = system.n_dof
    C = system.C_suspension + system.C_creep / v

    def rhs(t, x):
        return np.concatenate([x[n:], np.linalg.solve(system.M, -C @ x[n:] - system.K @ x[:n])])

    run = simulate_lateral(system, vc, {CASES[case]: 1e-3}, duration_s=3.0, dt_s=2e-3)
    x0 = np.concatenate([run.displacement[0], run.velocity[0]])
    sol = solve_ivp(rhs, (0.0, 3.0), x0, method="DOP853", t_eval=run.time_s, rtol=1e-12, atol=1e-16)
    assert sol.success
    for got, want in ((run.displacement, sol.y[:n].T), (run.velocity, sol.y[n:].T)):
        scale = np.abs(want).max(axis=0)
        assert np.max(np.abs(got - want) / scale) < 1e-8


def test_stepping_equals_the_modal_sum(systems):
    system, vc = systems["bogie_fixed_frame"]
    run = simulate_lateral(system, 1.02 * vc, {"frame.yaw": 1e-3}, initial_velocity={"trailing wheelset.y": 0.01},
                           duration_s=4.0)
    w, vec = linalg.eig(system.state_matrices([1.02 * vc / 3.6])[0])
    x0 = np.concatenate([run.displacement[0], run.velocity[0]])
    z = linalg.solve(vec, x0.astype(complex))
    t = run.time_s[::97]
    modal = (vec @ (np.exp(np.outer(w, t)) * z[:, None])).real.T
    n = system.n_dof
    assert np.allclose(run.displacement[::97], modal[:, :n], rtol=0, atol=1e-11)
    assert np.allclose(run.velocity[::97], modal[:, n:], rtol=0, atol=1e-9)


def test_envelope_is_that_of_the_least_damped_mode(systems):
    """After the fast modes have gone the extrema lie on the eigenvalue envelope ±A e^{σt}."""
    system, vc = systems["karnopp_wheelset"]
    run = simulate_lateral(system, 1.03 * vc, {"wheelset.y": 1e-3}, duration_s=6.0)
    y, env = run.column("wheelset.y"), run.envelope("wheelset.y")
    late = run.time_s > 1.0
    assert np.all(np.abs(y[late]) <= env[late] * (1 + 1e-9))
    assert np.max(np.abs(y[late]) / env[late]) > 0.9999   # touched at the extrema (1 ms sampling)


# --- closed forms of one degree of freedom ------------------------------------------------------------------

M, K = 1000.0, 4.0e5                                          # kg, N/m: ω_n = 20 rad/s


def _mass_spring_damper(zeta):
    body = LateralBody("mass", M, 10.0)
    return assemble_lateral([body], [LateralLink("mass", None, K, 2 * zeta * math.sqrt(K * M)),
                                     YawLink("mass", None, 1.0e3)])


@pytest.mark.parametrize("zeta", [0.0, 0.05, 1.0])
def test_single_degree_of_freedom_free_response(zeta):
    """x(t) of Thomson & Dahm §2.6 from x0 and v0: underdamped, undamped and critically damped."""
    wn, x0, v0 = math.sqrt(K / M), 2e-3, -0.03
    run = simulate_lateral(_mass_spring_damper(zeta), 100.0, {"mass.y": x0}, initial_velocity={"mass.y": v0},
                           duration_s=6.0)
    t = run.time_s
    if zeta < 1:
        wd = wn * math.sqrt(1 - zeta**2)
        x = np.exp(-zeta * wn * t) * (x0 * np.cos(wd * t) + (v0 + zeta * wn * x0) / wd * np.sin(wd * t))
    else:
        x = (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)
    assert np.max(np.abs(run.column("mass.y") - x)) < 1e-12
    assert np.all(run.column("mass.yaw") == 0.0)              # nothing couples the yaw


def test_estimator_reads_the_closed_form_rate_and_frequency():
    zeta = 0.02
    wn = math.sqrt(K / M)
    run = simulate_lateral(_mass_spring_damper(zeta), 100.0, {"mass.y": 1e-3}, duration_s=8.0)
    g = run.growth_rate("mass.y", start_s=0.0)
    assert g.rate_1_s == pytest.approx(-zeta * wn, rel=1e-6)
    assert g.frequency_hz == pytest.approx(wn * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=1e-6)


def test_estimator_on_a_motion_without_extrema():
    """An overdamped decay: the slope of ln|q| itself, frequency 0."""
    t = np.arange(0.0, 2.0, 1e-3)
    g = growth_rate(t, 3e-3 * np.exp(-1.5 * t))
    assert g.rate_1_s == pytest.approx(-1.5, rel=1e-9) and g.frequency_hz == 0.0 and g.extrema == 0


# --- energy ------------------------------------------------------------------------------------------------

def _two_masses(damping):
    bodies = [LateralBody("a", 800.0, 5.0), LateralBody("b", 1200.0, 5.0, x=2.0)]
    return assemble_lateral(bodies, [LateralLink("a", None, 3e5, damping), LateralLink("a", "b", 5e5, 0.5 * damping),
                                     LateralLink("b", None, 2e5), YawLink("a", None, 1e3), YawLink("b", None, 1e3)])


def _energy(system, run):
    q, v = run.displacement, run.velocity
    return 0.5 * np.einsum("ti,ij,tj->t", v, system.M, v) + 0.5 * np.einsum("ti,ij,tj->t", q, system.K, q)


def test_energy_is_conserved_without_damping():
    system = _two_masses(0.0)
    run = simulate_lateral(system, 100.0, {"a.y": 1e-3}, initial_velocity={"b.y": 0.02}, duration_s=60.0)
    e = _energy(system, run)
    assert np.max(np.abs(e / e[0] - 1)) < 1e-10


def test_energy_falls_by_the_energy_dissipated():
    system = _two_masses(4e3)
    run = simulate_lateral(system, 100.0, {"a.y": 1e-3}, initial_velocity={"b.y": 0.02}, duration_s=3.0, dt_s=2e-4)
    e = _energy(system, run)
    v = run.velocity
    dissipated = simpson(np.einsum("ti,ij,tj->t", v, system.C_suspension, v), x=run.time_s)
    assert np.all(np.diff(e) <= 1e-15 * e[0])
    assert e[0] - e[-1] == pytest.approx(dissipated, rel=1e-7)
    assert e[-1] < 0.05 * e[0]


# --- the result object -------------------------------------------------------------------------------------

def test_table_and_plot(systems):
    system, vc = systems["bogie_fixed_frame"]
    run = simulate_lateral(system, vc, {"leading wheelset.y": 1e-3}, duration_s=0.5, dt_s=1e-3)
    df = run.to_pandas(velocities=True)
    assert df.columns[:3].tolist() == ["time_s", "frame.y_m", "frame.yaw_rad"]
    assert df.attrs["units"]["leading wheelset.yaw_rad_s"] == "rad/s" and len(df) == 501
    assert df["time_s"].iloc[-1] == pytest.approx(0.5)
    assert df["leading wheelset.y_m"].iloc[0] == 1e-3
    fig, axes = run.plot(coordinates=["frame.y", "leading wheelset.y"])
    assert len(axes) == 1 and axes[0].get_ylabel() == "lateral displacement [mm]"
    fig, axes = run.plot()
    assert [ax.get_ylabel() for ax in axes] == ["lateral displacement [mm]", "angle [mrad]"]


# --- bad input -----------------------------------------------------------------------------------------------

def _karnopp():
    return load_case(EXAMPLES / "karnopp_wheelset.toml").system


@pytest.mark.parametrize("kwargs, pattern", [
    ({"initial": {"wheelset.z": 1e-3}}, "initial = 'wheelset.z' is invalid: allowed is a coordinate of the system: "
                                        "wheelset.y, wheelset.yaw"),
    ({"initial": {"wheelset.y": 1.0}}, f"initial['wheelset.y'] = 1.0 m is invalid: allowed is a finite number >= "
                                       f"-{MAX_INITIAL:g} m and <= {MAX_INITIAL:g} m"),
    ({"initial": {"wheelset.y": "0.001"}}, "initial['wheelset.y'] = '0.001' is invalid: allowed is a number [m]"),
    ({"initial": {"wheelset.y": 0.0}}, "initial = {'wheelset.y': 0.0} is invalid: allowed is at least one non-zero"),
    ({"initial": [0.001, 0.0]}, "initial = a list is invalid: allowed is a dict {coordinate: value}"),
    ({"initial_velocity": {"wheelset.yaw": 20.0}}, "initial_velocity['wheelset.yaw'] = 20.0 rad/s is invalid"),
    ({"speed_kmh": 0.0}, "speed = 0.0 km/h is invalid: allowed is a finite number >= 1 km/h"),
    ({"duration_s": 0.0}, "duration_s = 0.0 s is invalid: allowed is a finite number > 0 s"),
    ({"dt_s": -1e-3}, "dt_s = -0.001 s is invalid"),
    ({"dt_s": 0.2}, "dt_s = 0.2 s is invalid: allowed is < 0.1215 s, half the period of the fastest mode"),
    ({"duration_s": 1.0, "dt_s": 2.0}, "dt_s = 2.0 s is invalid: allowed is <= duration_s = 1 s"),
    ({"duration_s": 1e6, "dt_s": 1e-3}, f"allowed is <= {(MAX_RUN_VALUES // 4 - 1) * 1e-3:.6g} s"),
], ids=["unknown", "too-large", "text", "all-zero", "not-dict", "velocity", "speed", "duration", "dt", "dt-nyquist",
        "dt-duration", "too-many"])
def test_bad_input_is_one_line(kwargs, pattern):
    args = {"speed_kmh": 170.0, "initial": {"wheelset.y": 1e-3}, "duration_s": 2.0, **kwargs}
    with pytest.raises(RailrideError) as info:
        simulate_lateral(_karnopp(), **args)
    text = str(info.value)
    assert "\n" not in text and pattern in text, text


def test_a_run_that_overflows_says_how_long_it_may_be():
    with pytest.raises(InputError, match=r"duration_s = 900 s is invalid: allowed is < \d+(\.\d+)? s: the motion"):
        simulate_lateral(_karnopp(), 1000.0, {"wheelset.y": 1e-3}, duration_s=900.0, dt_s=5e-3)


def test_estimator_refusals_are_one_line(systems):
    system, vc = systems["karnopp_wheelset"]
    short = simulate_lateral(system, vc, {"wheelset.y": 1e-3}, duration_s=0.2)
    with pytest.raises(InputError, match=r"^duration_s = 0.2 s is invalid: allowed is > 0.3\d* s to measure"):
        short.growth_rate()
    with pytest.raises(InputError, match="coordinate = 'frame.y' is invalid: allowed is one of wheelset.y"):
        short.growth_rate("frame.y")
    t = np.arange(0.0, 1.0, 0.05)
    with pytest.raises(InputError, match=r"^dt_s = 0.05 s is invalid: allowed is <= .* samples per period"):
        growth_rate(t, np.cos(2 * np.pi * 3.0 * t))
    with pytest.raises(InputError, match="^signal = 0 extrema between 0 and 0.5 s is invalid: allowed is at least 3"):
        growth_rate(t, np.cos(2 * np.pi * 0.9 * t), end_s=0.5)


@pytest.mark.parametrize("factor", [0.97, 1.03])
def test_the_whole_coach_with_maxwell_dampers_agrees_with_its_eigenvalues(factor):
    """The built-in coach (17 coordinates, 6 dampers with a series stiffness: 40 states) either side of its
    critical speed: the run's rate and frequency are the least damped eigenvalue's. Below it the least damped
    mode is the carbody's lower sway, above it bogie hunting."""
    system = load_case(EXAMPLES / "paper_coach.toml").system
    assert system.n_series == 6 and system.state_matrices([100.0]).shape[1] == 2 * system.n_dof + 6
    vc = critical_speed(system, np.arange(20.0, 601.0, 5.0)).speed_kmh
    s = _least_damped(system, factor * vc)
    run = simulate_lateral(system, factor * vc, {"bogie 1.y": 1e-3}, duration_s=400.0 if factor < 1 else 120.0,
                           dt_s=0.005)
    g = run.growth_rate()
    assert (g.rate_1_s > 0) == (factor > 1)
    assert g.rate_1_s == pytest.approx(s.real, rel=1e-6) and g.frequency_hz == pytest.approx(s.imag / (2 * np.pi),
                                                                                            rel=1e-6)
    assert g.coordinate == ("carbody.y" if factor < 1 else "bogie 1.y")


def test_eigen_check_states_the_comparison(systems):
    """``eigen_check``: the table, the JSON and the line the CLI prints, from one run."""
    from railride.timedomain.lateral import eigen_check

    system, vc = systems["bogie_fixed_frame"]
    check = eigen_check(simulate_lateral(system, 1.02 * vc, {"leading wheelset.y": 1e-3}, duration_s=10.0))
    s = _least_damped(system, 1.02 * vc)
    assert check.eigenvalue == pytest.approx(complex(s)) and check.eigenvalue.real > 0
    assert abs(check.relative_difference["growth_rate"]) < 1e-6 and abs(check.relative_difference["frequency"]) < 1e-6
    d = check.to_dict()
    assert d["least_damped_mode"]["name"] == check.mode and d["units"]["leading wheelset.y"] == "m"
    assert check.table()["time_domain"] == [check.measured.rate_1_s, check.measured.frequency_hz]
    assert "grows" in check.describe() and check.mode in check.describe()
