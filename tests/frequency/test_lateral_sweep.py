"""The lateral plane's indices over speed (railride.frequency.lateral_sweep, docs/theory/lateral-comfort.md).

Facts: the plan's integrals against an independent per-speed PSD (floor_acceleration_psd) on a fine uniform grid;
the exact scaling with track quality (every channel's A times k: Wz × k^0.15 in both forms, the r.m.s. and every
EN 12299 / ISO 2631-1 index × √k, since the 5-s mean square's gamma law keeps its shape); the sweep engine's
vertical numbers unchanged by asking lateral ones too; speeds of two plan groups, solved on the union of their
grids, equal the PSDs solved on each group's own grid; refusals in one line.
"""

import dataclasses

import numpy as np
import pytest

from railride.comfort.sperling import wz_from_psd
from railride.comfort.three_axis import three_axis_indices
from railride.errors import RailrideError
from railride.frequency.grid import frequency_grid
from railride.frequency.lateral import floor_acceleration_psd
from railride.frequency.lateral_sweep import LATERAL_QUANTITIES, lateral_indices, lateral_plan, longitudinal_psd
from railride.frequency.sweep import SweepEngine, speed_sweep
from railride.track import track_spectrum
from railride.vehicle_file import preset

COACH = preset("paper-lateral")
SPEEDS = [80.0, 160.0]


@pytest.fixture(scope="module")
def coach_indices():
    return lateral_indices(COACH, SPEEDS, ["M", "B1"])[0]


@pytest.mark.parametrize("method", ["paper", "rms"])
def test_lateral_wz_and_rms_equal_an_independent_psd_on_a_fine_uniform_grid(method):
    """The plan (the vertical plane's rules on the lateral poles) against the per-speed PSD of
    floor_acceleration_psd on a 0.005 Hz grid, integrated by the trapezoidal rule: within 0.2 %."""
    values, _ = lateral_indices(COACH, [160.0], ["B1"], method=method, quantities=("wz_rq_y", "wz_rc_y", "rms_y"))
    f = frequency_grid(0.0, 80.0, 0.005)
    g = floor_acceleration_psd(COACH, 160.0, "B1", frequency_hz=f).values
    assert float(values["wz_rq_y"][0, 0]) == pytest.approx(float(wz_from_psd(f, g, "rq_y", method)), rel=2e-3)
    assert float(values["wz_rc_y"][0, 0]) == pytest.approx(float(wz_from_psd(f, g, "rc_y", method)), rel=2e-3)
    rms = np.sqrt(2 * np.trapezoid(g, f))                     # (1/π) ∫ G dω = 2 ∫ G df
    assert float(values["rms_y"][0, 0]) == pytest.approx(rms, rel=2e-3)


def test_three_axis_indices_equal_those_of_the_independent_psds(coach_indices):
    f = frequency_grid(0.0, 80.0, 0.01)
    gy = floor_acceleration_psd(COACH, 80.0, "M", frequency_hz=f).values
    gz = floor_acceleration_psd(COACH, 80.0, "M", direction="z", frequency_hz=f).values
    gx = longitudinal_psd(COACH, [80.0], ["M"], frequency_hz=f)[:, 0, 0]
    ref = three_axis_indices(f, gx, gy, gz)
    for q in ("nmv", "nvd", "a_v", "a_v_health", "a_yp95", "cc_y", "a_w_y", "a_xp95", "cc_x", "a_w_x"):
        assert float(coach_indices[q][0, 0]) == pytest.approx(float(ref[q]), rel=5e-3), q


def scaled_track(k):
    return {"level": track_spectrum("low").scaled(k),
            "alignment": track_spectrum("low", channel="alignment").scaled(k),
            "cross-level": dataclasses.replace(track_spectrum("low", channel="cross-level"),
                                               roughness=k * track_spectrum("low", channel="cross-level").roughness)}


@pytest.mark.parametrize("method", ["paper", "rms"])
def test_every_index_scales_exactly_with_the_track_quality(method):
    """All three channels' A times 4: Wz × 4^0.15, the r.m.s. and the EN 12299 / ISO 2631-1 indices × 2."""
    plan = lateral_plan(COACH, SPEEDS)
    a, _ = lateral_indices(COACH, SPEEDS, ["M", "B2"], scaled_track(1.0), method, plan=plan)
    b, _ = lateral_indices(COACH, SPEEDS, ["M", "B2"], scaled_track(4.0), method, plan=plan)
    for q in LATERAL_QUANTITIES:
        expect = 4.0 ** 0.15 if q.startswith("wz_") else 2.0
        if np.all(a[q] == 0.0):                       # the longitudinal axis, taken as zero
            assert np.all(b[q] == 0.0), q
            continue
        assert np.allclose(b[q] / a[q], expect, rtol=1e-9), q


def test_the_default_track_is_the_low_track_with_its_lateral_channels(coach_indices):
    explicit = {"level": track_spectrum("low"), "alignment": track_spectrum("erri-high", channel="alignment"),
                "cross-level": track_spectrum("erri-high", channel="cross-level")}
    values, _ = lateral_indices(COACH, SPEEDS, ["M", "B1"], explicit)
    assert all(np.array_equal(values[q], coach_indices[q]) for q in LATERAL_QUANTITIES)


def test_comfort_worsens_with_speed_and_from_the_centre_to_the_bogies(coach_indices):
    for q in ("wz_rc_y", "nmv", "a_yp95"):
        assert np.all(coach_indices[q][1] > coach_indices[q][0]), q     # 160 km/h against 80 km/h
        assert np.all(coach_indices[q][:, 1] > coach_indices[q][:, 0]), q  # B1 against M


def test_the_sweep_engine_gives_the_lateral_indices_and_keeps_its_vertical_numbers():
    vertical = SweepEngine(SPEEDS, ["M", "B1"], quantities=("wz_rq", "wz_rc", "rms", "nmv_z")).evaluate(COACH)[0]
    both = SweepEngine(SPEEDS, ["M", "B1"], quantities=("wz_rq", "wz_rq_y", "wz_rc", "rms", "nmv_z", "nmv"))
    values, _ = both.evaluate(COACH)
    assert np.array_equal(values[..., [0, 2, 3, 4]], vertical)
    alone, _ = lateral_indices(COACH, SPEEDS, ["M", "B1"], quantities=("wz_rq_y", "nmv"))
    assert np.array_equal(values[..., 1], alone["wz_rq_y"]) and np.array_equal(values[..., 5], alone["nmv"])
    only = SweepEngine(SPEEDS, ["M"], quantities=("a_v",)).sweep(COACH)
    assert only.extra["solver"] == "lateral" and np.all(np.isnan(only.wz_rq))
    s = speed_sweep(COACH, SPEEDS, ["M"], indices=["wz_rc_y"])
    assert s.to_dict()["points"]["M"]["wz_rc_y"] == s.values("wz_rc_y")[:, 0].tolist()


def test_a_lateral_index_of_a_vertical_only_vehicle_is_one_line():
    with pytest.raises(RailrideError, match=r"^index = 'nmv' is invalid: allowed is a vertical index for this "
                                            r"vehicle: it has no lateral set .*paper-lateral"):
        speed_sweep(preset("paper"), SPEEDS, ["M"], indices=["nmv"])


def test_a_speed_above_the_critical_speed_is_one_line():
    with pytest.raises(RailrideError, match=r"^speed = 500 km/h is invalid: allowed is a speed below the linear "
                                            r"critical speed"):
        lateral_indices(COACH, [160.0, 500.0], ["M"], quantities=("wz_rq_y",))


def test_unknown_lateral_quantity_and_grid_options_are_refused():
    with pytest.raises(RailrideError, match="index = 'wz_rq' is invalid"):
        lateral_indices(COACH, SPEEDS, ["M"], quantities=("wz_rq",))
    with pytest.raises(RailrideError, match="frequency_hz = given is invalid"):
        SweepEngine(SPEEDS, ["M"], quantities=("nmv",)).evaluate(COACH, frequency_hz=[1.0, 2.0])


def test_many_points_from_three_equal_each_point_solved_on_its_own():
    """A rigid carbody's lateral floor PSD is a quadratic in x: the map's positions from three points against
    every position solved directly (three at a time), to round-off."""
    xs = [f"x={x}" for x in (0.5, 4.0, 9.7, 13.2, 18.0, 25.9)]
    plan = lateral_plan(COACH, SPEEDS)
    many, _ = lateral_indices(COACH, SPEEDS, xs, plan=plan)
    for k in range(0, len(xs), 3):
        direct, _ = lateral_indices(COACH, SPEEDS, xs[k:k + 3], plan=plan)
        for q in LATERAL_QUANTITIES:
            assert np.allclose(many[q][:, k:k + 3], direct[q], rtol=1e-9, atol=1e-12), q


def test_off_centre_points_add_the_roll_to_the_vertical_indices():
    """At y the vertical PSD is the centre's plus y² times the roll's (independent channels): on one grid
    rms²(2y) − rms²(0) = 4 (rms²(y) − rms²(0)) exactly; ±y give the same numbers; the sweep takes ",y=" points."""
    from railride.frequency.lateral_sweep import vertical_indices_off_centre

    plan = lateral_plan(COACH, SPEEDS)
    pts = ["B1,y=0.6", "B1,y=1.2", "B1,y=-1.2"]
    off = vertical_indices_off_centre(COACH, SPEEDS, pts, quantities=("rms", "wz_rq", "nmv_z"), plan=plan)
    centre = vertical_indices_off_centre(COACH, SPEEDS, ["B1,y=0"], quantities=("rms",), plan=plan)["rms"][:, 0]
    r2 = off["rms"] ** 2
    assert np.allclose(r2[:, 1] - centre**2, 4 * (r2[:, 0] - centre**2), rtol=1e-9)
    assert np.array_equal(off["rms"][:, 1], off["rms"][:, 2]) and np.all(off["wz_rq"][:, 1] > off["wz_rq"][:, 0])
    s = speed_sweep(COACH, SPEEDS, ["B1", "B1,y=1.2"], indices=["nmv_z", "nmv"])
    assert s.points == ("B1", "B1,y=1.2")
    assert np.allclose(s.values("rms")[:, 1], off["rms"][:, 1], rtol=1e-12)
    assert np.allclose(s.values("nmv_z")[:, 1], off["nmv_z"][:, 1], rtol=1e-12)
    assert np.all(s.values("rms")[:, 1] > s.values("rms")[:, 0])
    # the centre line's numbers through the lateral plan agree with the vertical engine's own plan
    assert np.allclose(centre, s.values("rms")[:, 0], rtol=2e-3)


def test_off_centre_points_add_the_yaw_to_the_longitudinal_indices():
    """1.2 m off the centre line the yaw's −y ψ̈ adds to a_x (the pitch's share unchanged): a_XP95 and N_MV
    rise, ±y give the same numbers, the lateral axis is unchanged (the floor's y acceleration does not
    depend on its own y)."""
    v, _ = lateral_indices(COACH, SPEEDS, ["B1", "B1,y=1.2", "B1,y=-1.2"], quantities=("a_xp95", "a_yp95", "nmv"))
    assert np.all(v["a_xp95"][:, 1] > 1.2 * v["a_xp95"][:, 0]) and np.all(v["nmv"][:, 1] > v["nmv"][:, 0])
    assert np.allclose(v["a_xp95"][:, 1], v["a_xp95"][:, 2], rtol=1e-12)
    assert np.allclose(v["a_yp95"][:, 1], v["a_yp95"][:, 0], rtol=1e-12)


def test_the_longitudinal_acceleration_at_the_centre_is_the_pitch_times_h_omega2_plus_g():
    """At M the bending slope of the symmetric mode is zero: a_x = (h ω² + g) θ̂, θ the pitch, h the floor above
    the centre of mass. Against a direct solve of Z(ω) with the wheelsets' phases e^{iωd/V}; then small: a_XP95
    is under a fifth of a_YP95 on the coach."""
    from railride.model.assembly import assemble

    f, kmh = np.array([0.5, 1.3, 4.0, 9.0]), 160.0
    g = longitudinal_psd(COACH, [kmh], ["M"], frequency_hz=f)[:, 0, 0]
    s, v, w = assemble(COACH), kmh / 3.6, 2 * np.pi * f
    h = COACH.lateral.carbody_floor_height - COACH.lateral.carbody_cg_height
    expect = []
    for wk in w:
        disp = np.linalg.solve(s.K - wk**2 * s.M + 1j * wk * s.C, s.Q)
        theta = disp[1] @ np.exp(1j * wk * s.positions / v)
        expect.append((h * wk**2 + 9.81) ** 2 * abs(theta) ** 2 * float(track_spectrum("low").temporal_psd(wk, v)))
    assert np.allclose(g, expect, rtol=1e-9)
    values, _ = lateral_indices(COACH, [kmh], ["M", "B1"], quantities=("a_xp95", "a_yp95"))
    assert np.all(0 < values["a_xp95"]) and np.all(values["a_xp95"] < 0.2 * values["a_yp95"])


def test_a_library_entrys_level_spectrum_brings_its_lateral_channels():
    """A configuration's track is the library entry's level spectrum: it rates the lateral plane as its name does;
    a scaled (custom) spectrum has no lateral channels."""
    by_name, _ = lateral_indices(COACH, [120.0], ["M"], "good", quantities=("wz_rc_y", "nmv"))
    by_object, _ = lateral_indices(COACH, [120.0], ["M"], track_spectrum("good"), quantities=("wz_rc_y", "nmv"))
    assert all(np.array_equal(by_name[q], by_object[q]) for q in by_name)
    with pytest.raises(RailrideError, match=r"^track = custom is invalid: allowed is a track with the alignment"):
        lateral_indices(COACH, [120.0], ["M"], track_spectrum("good").scaled(2.0), quantities=("wz_rc_y",))


@pytest.mark.parametrize("points", [["M", "B1"], ["M,y=1.2"], ["x=1", "x=6", "x=13.2", "x=20", "x=25"]],
                         ids=["centre", "off-centre", "many-from-three"])
def test_speeds_of_two_plan_groups_equal_the_psds_solved_on_each_groups_own_grid(points):
    """The speed-free part is solved once on the union of the groups' grids and each group takes its rows: the
    indices equal those of floor_psd_sweep and longitudinal_psd solved on each group's own grid alone (the
    same frequencies, so to round-off), N_VA through a seat too."""
    from railride.comfort.predicted import IntervalKernel
    from railride.comfort.seat import AxisTransmissibility, SeatTransmissibility
    from railride.comfort.three_axis import seated_comfort
    from railride.frequency.lateral import floor_psd_sweep
    from railride.frequency.lateral_sweep import lateral_plans

    speeds = np.array([160.0, 25.0, 240.0])
    groups = lateral_plans(COACH, speeds)
    assert len(groups) == 2                                    # 25 km/h has a plan of its own
    seat = SeatTransmissibility(pan_y=AxisTransmissibility.one_dof(1.5, 0.2), pan_z=AxisTransmissibility.one_dof(5, 0.3))
    names = ("nmv", "nvd", "a_v", "a_xp95")
    values, _ = lateral_indices(COACH, speeds, points, quantities=names + ("wz_rq_y", "nva"), seat=seat)
    for plan, idx in groups:
        f, sl, wz_w, rms_w = plan.grid()
        v = speeds[idx]
        gy = floor_psd_sweep(COACH, v, points, frequency_hz=f).values
        gz = floor_psd_sweep(COACH, v, points, direction="z", frequency_hz=f).values
        gx = longitudinal_psd(COACH, v, points, frequency_hz=f)
        kernel = IntervalKernel(f)
        ref = three_axis_indices(f, gx, gy, gz, rms_w, names, kernel=kernel)
        ref |= seated_comfort(f, gx, gy, gz, seat, rms_w, ("nva",), kernel=kernel)
        for q in names + ("nva",):
            np.testing.assert_allclose(values[q][idx], ref[q], rtol=1e-9, err_msg=q)


@pytest.mark.parametrize("points", [["M", "B1"], ["M,y=1.2", "B2,y=-1"], ["x=1", "x=6", "x=13.2", "x=20", "x=25"]],
                         ids=["centre", "off-centre", "many-from-three"])
def test_the_floor_psds_in_blocks_of_speeds_give_the_indices_of_one_block(monkeypatch, points):
    """The PSDs are formed block by block of speeds (bounded memory for many points): three speeds per block give
    the indices of the whole sweep in one block, to round-off."""
    import railride.frequency.lateral_sweep as ls

    speeds = np.arange(100.0, 180.0, 10.0)
    names = ("wz_rc_y", "nmv", "nvd", "a_v")
    whole, _ = lateral_indices(COACH, speeds, points, quantities=names)
    monkeypatch.setattr(ls, "_BLOCK_VALUES", 3 * 831 * len(points))
    blocked, _ = lateral_indices(COACH, speeds, points, quantities=names)
    for q in names:
        np.testing.assert_allclose(blocked[q], whole[q], rtol=1e-12, err_msg=q)
