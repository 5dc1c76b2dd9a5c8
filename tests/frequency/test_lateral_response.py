"""The lateral plane's forced response (docs/theory/lateral-response.md): receptances, floor points, PSD, sweep.

Facts asserted: a uniform alignment at zero frequency carries every body with it (y → 1, yaw and roll → 0) and
the limit is approached linearly in ω; the batched solve equals the pole–residue sum over the stability
eigenvalues of A(V) to 1e-9; a textbook wheelset's receptances equal a hand-derived 2 × 2 solve; the gravity
option adds exactly g times the roll; the vertical roll share is antisymmetric in y and the vertical response
on the centre line is the vertical model's bit for bit; the PSD is the sum over the independent channels, a
fully correlated cross-spectrum makes it |H_a + c H_x|² G_a; the sweep equals the per-speed PSD; bad input is
one line.
"""

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

import railride.frequency.lateral as lateral_module
from railride.errors import RailrideError
from railride.frequency.lateral import (
    LATERAL_CHANNELS,
    channel_spectra,
    floor_acceleration_frf,
    floor_acceleration_psd,
    floor_psd_sweep,
    floor_rows,
    lateral_receptance,
)
from railride.frequency.response import acceleration_frf, acceleration_psd
from railride.model.assembly import assemble
from railride.model.lateral import LateralBody, LateralLink, WheelRailContact, YawLink, assemble_lateral
from railride.model.lateral_vehicle import GRAVITY, PAPER_COACH
from railride.model.vehicle import Vehicle
from railride.track import track_spectrum

COACH = Vehicle(lateral=PAPER_COACH)
F = np.linspace(0.0, 12.0, 241)


# ----- (a) rigid following -------------------------------------------------------------------------------------

def test_at_zero_frequency_a_uniform_alignment_carries_every_body_with_it():
    r = lateral_receptance(COACH, 100.0, [0.0])
    for delays in (False, True):
        h = r.channel("alignment", delays=delays)[0]
        for name, value in zip(r.coordinates, h):
            assert abs(value - (1.0 if name.endswith(".y") else 0.0)) < 1e-12, name


def test_rigid_following_is_approached_linearly_in_frequency():
    """Each body's y → e^{iωx/V} (it follows the track under it) and its yaw → the track's slope iω/V, to O(ω²)
    relative; the deviation of the in-phase drive from 1 is O(ω): ten times smaller at a tenth of the frequency."""
    speed = 100.0 / 3.6
    r = lateral_receptance(COACH, 100.0, [1e-4, 1e-3])
    w = 2 * np.pi * r.frequency_hz
    x = {b.name: b.x for b in PAPER_COACH.system().bodies}
    inphase = r.channel("alignment", delays=False)
    dev = [max(abs(inphase[k, i] - (1.0 if c.endswith(".y") else 0.0)) for i, c in enumerate(r.coordinates))
           for k in range(2)]
    assert 0 < dev[0] < 1e-4 and dev[1] / dev[0] == pytest.approx(10.0, rel=1e-3)
    h = r.channel("alignment")
    for i, c in enumerate(r.coordinates):
        body, coord = c.rsplit(".", 1)
        if coord == "y":
            expected = np.exp(1j * w * x[body] / speed)
            assert np.all(np.abs(h[:, i] - expected) <= 1.1 * np.array(dev)), c
    yaw = h[:, r.coordinate("carbody.yaw")]
    assert abs(yaw[0] / (1j * w[0] / speed) - 1) < 0.05


# ----- (b) the poles are the stability eigenvalues -------------------------------------------------------------

@pytest.mark.parametrize("speed", [40.0, 200.0, 480.0])
def test_the_batched_solve_is_the_pole_residue_sum_over_the_eigenvalues_of_A(speed):
    f = np.linspace(0.0, 30.0, 301)
    batched = lateral_receptance(COACH, speed, f).values
    modal = lateral_receptance(COACH, speed, f, solver="modal").values
    np.testing.assert_allclose(modal, batched, rtol=0, atol=1e-9 * np.abs(batched).max())


# ----- (e) a single wheelset by hand ---------------------------------------------------------------------------

def test_a_textbook_wheelset_is_a_hand_derived_two_by_two_solve():
    """Karnopp's wheelset (Γ = 0, no spin) on lateral and yaw springs, with k_gy, k_gψ and the axle load W:
    Z = [[k_gy + k_y - ω²m + iω 2f/V, -2f], [2f e0 λ/r0, k_ψ + k_gψ - ω²I + iω 2f e0²/V]],
    F_align = [k_gy, 2f e0 λ/r0 + iω k_gψ/V], F_θ = [-k_gy r0 - W - iω 2f r0/V, -2f e0 λ]: the wheelset rolls
    with the track, its contact points r0 below the axle move by r0 θ̇ (docs/theory/lateral-response.md §1)."""
    m, inertia, r0, e0, lam, f = 1000.0, 518.4, 0.46, 0.72, 0.13380911, 1e6
    kgy, kgpsi, W, ky, kpsi = 1.3333333e6, -504.0, 4e4, 2 * 13e3, 2 * 13e3 * 0.36 ** 2
    system = assemble_lateral([LateralBody("w", m, inertia)], [
        LateralLink("w", None, ky), YawLink("w", None, kpsi),
        WheelRailContact("w", r0, e0, lam, f, f, 0.0, 0.0, kgy, kgpsi, axle_load=W)])
    v = 30.0
    freq = np.array([0.0, 0.7, 3.1, 9.0])
    r = lateral_receptance(system, v * 3.6, freq)
    for k, fk in enumerate(freq):
        w = 2 * np.pi * fk
        z = np.array([[kgy + ky - w * w * m + 2j * w * f / v, -2 * f],
                      [2 * f * e0 * lam / r0, kpsi + kgpsi - w * w * inertia + 2j * w * f * e0 * e0 / v]])
        det = z[0, 0] * z[1, 1] - z[0, 1] * z[1, 0]
        for col, force in ((0, (kgy, 2 * f * e0 * lam / r0 + 1j * w * kgpsi / v)), (1, (-kgy * r0 - W - 2j * w * f * r0 / v, -2 * f * e0 * lam))):
            y = (force[0] * z[1, 1] - z[0, 1] * force[1]) / det                   # Cramer's rule
            psi = (z[0, 0] * force[1] - z[1, 0] * force[0]) / det
            np.testing.assert_allclose(r.values[k, :, col], [y, psi], rtol=1e-12)
    # the creep forces steer the wheelset onto the track: at 0 Hz it follows an alignment almost entirely
    assert abs(r.values[0, 0, 0]) == pytest.approx(1.0, abs=2e-2)


# ----- (c) the gravity term ------------------------------------------------------------------------------------

@pytest.mark.parametrize("channel", LATERAL_CHANNELS)
def test_the_gravity_term_is_g_times_the_sections_roll(channel):
    on = floor_acceleration_frf(COACH, 160.0, "B2", channel, frequency_hz=F)
    off = floor_acceleration_frf(COACH, 160.0, "B2", channel, frequency_hz=F, gravity=False)
    roll = lateral_receptance(COACH, 160.0, F).channel(channel)[:, 1]              # carbody.roll
    assert PAPER_COACH.system().coordinates[1] == "carbody.roll"
    np.testing.assert_allclose(on.values - off.values, GRAVITY * roll, rtol=0, atol=1e-13 * np.abs(on.values).max())
    low = F <= 1.0                                                                 # the term matters there
    assert np.abs(GRAVITY * roll[low]).max() > 0.1 * np.abs(on.values[low]).max()


def test_a_floor_points_rows_are_its_rigid_motion_at_the_floor_height():
    rows = floor_rows(COACH, ["M", "B1,y=1.2", "x=2"], "y")
    s = COACH.lateral_system()
    h = PAPER_COACH.carbody_floor_height - PAPER_COACH.carbody_cg_height
    i = {c: s.coordinates.index(f"carbody.{c}") for c in ("y", "roll", "yaw")}
    for k, px in enumerate((0.0, 9.5, 2.0 - 13.2)):
        assert (rows.c2[k, i["y"]], rows.c2[k, i["roll"]], rows.c2[k, i["yaw"]]) == pytest.approx((1.0, -h, px))
        assert rows.c0[k, i["roll"]] == GRAVITY and np.count_nonzero(rows.c0[k]) == 1
    assert rows.points == ("M", "B1,y=1.2", "x=2") and rows.y_m.tolist() == [0.0, 1.2, 0.0]
    z = floor_rows(COACH, ["M,y=-0.7"], "z")
    assert z.c2[0, i["roll"]] == -0.7 and np.count_nonzero(z.c2) == 1 and not np.any(z.c0)


def test_a_floor_point_moves_with_the_carbodys_lateral_and_torsion_modes():
    """u_y gains Y_k(s) q_k - h Θ_k(s) q_k, the gravity row Θ_k(s), u_z gains y Θ_k(s) (docs/theory/stability.md §8)."""
    from railride.model.vehicle import ModalTable

    example = Path(__file__).resolve().parents[2] / "examples" / "fe_modal_table" / "shapes.csv"
    samples = np.genfromtxt(example, delimiter=",", names=True)
    table = ModalTable((8.0, 9.0, 11.0), (0.015,) * 3, (35222.0, 35222.0, 20000.0), samples["x_m"],
                       (samples["mode1"],) * 3, kind=("vertical", "lateral", "torsion"))
    vehicle = Vehicle(modal_table=table, lateral=PAPER_COACH)
    s = vehicle.lateral_system()
    h = PAPER_COACH.carbody_floor_height - PAPER_COACH.carbody_cg_height
    x = 20.0
    shape = float(np.interp(x, samples["x_m"], samples["mode1"]))
    y_rows = floor_rows(vehicle, [f"x={x}"], "y", system=s)
    z_rows = floor_rows(vehicle, [f"x={x},y=1.1"], "z", system=s)
    lat, tor = s.coordinates.index("carbody.mode 2"), s.coordinates.index("carbody.mode 3")
    assert y_rows.c2[0, lat] == pytest.approx(shape, rel=1e-3) and y_rows.c2[0, tor] == pytest.approx(-h * shape, rel=1e-3)
    assert y_rows.c0[0, tor] == pytest.approx(GRAVITY * shape, rel=1e-3) and y_rows.c0[0, lat] == 0.0
    assert z_rows.c2[0, tor] == pytest.approx(1.1 * shape, rel=1e-3) and z_rows.c2[0, lat] == 0.0
    g = floor_acceleration_psd(vehicle, 160.0, f"x={x}", frequency_hz=F)
    assert np.all(np.isfinite(g.values)) and g.values.max() > 0


# ----- (d) the vertical acceleration off the centre line -------------------------------------------------------

@pytest.mark.parametrize("channel", LATERAL_CHANNELS)
def test_the_vertical_roll_share_is_antisymmetric_in_y(channel):
    b = PAPER_COACH.carbody_half_width
    up = floor_acceleration_frf(COACH, 120.0, f"B1,y={b}", channel, "z", F)
    down = floor_acceleration_frf(COACH, 120.0, f"B1,y={-b}", channel, "z", F)
    assert np.array_equal(up.values, -down.values) and np.abs(up.values).max() > 0
    assert not np.any(floor_acceleration_frf(COACH, 120.0, "B1", channel, "z", F).values)
    g_up = floor_acceleration_psd(COACH, 120.0, f"B1,y={b}", direction="z", frequency_hz=F)
    g_down = floor_acceleration_psd(COACH, 120.0, f"B1,y={-b}", direction="z", frequency_hz=F)
    np.testing.assert_allclose(g_up.values, g_down.values, rtol=1e-13)


def test_on_the_centre_line_the_vertical_response_is_the_vertical_models_bit_for_bit():
    for point in ("M", "B1", "x=4"):
        old = acceleration_frf(COACH, 160.0, point, F)
        new = floor_acceleration_frf(COACH, 160.0, point, "level", "z", F)
        assert np.array_equal(new.values, old.values) and (new.direction, new.y_m, new.channel) == ("z", 0.0, "level")
        off = floor_acceleration_frf(COACH, 160.0, f"{point},y=1.0", "level", "z", F)
        assert np.array_equal(off.values, old.values)                           # the level drives no roll
        assert np.array_equal(floor_acceleration_psd(COACH, 160.0, point, direction="z", frequency_hz=F).values,
                              acceleration_psd(COACH, 160.0, point, frequency_hz=F).values)
    plain = floor_acceleration_psd(Vehicle(), 160.0, "B2", track="fra-1", direction="z", frequency_hz=F)   # no lateral set
    assert np.array_equal(plain.values, acceleration_psd(Vehicle(), 160.0, "B2", "fra-1", frequency_hz=F).values)


def test_off_the_centre_line_the_vertical_psd_adds_the_rolls_share_to_the_vertical_models():
    y = 1.2
    total = floor_acceleration_psd(COACH, 160.0, f"M,y={y}", direction="z", frequency_hz=F)
    vertical = acceleration_psd(COACH, 160.0, "M", frequency_hz=F).values
    roll = sum(np.abs(floor_acceleration_frf(COACH, 160.0, f"M,y={y}", c, "z", F).values) ** 2
               * track_spectrum("low", channel=c).temporal_psd(2 * np.pi * F, 160.0 / 3.6) for c in LATERAL_CHANNELS)
    assert total.channel == "level+alignment+cross-level"
    np.testing.assert_allclose(total.values, vertical + roll, rtol=1e-13)
    assert np.max(roll / np.maximum(vertical, 1e-300)) > 0.01


def test_off_the_centre_line_the_longitudinal_acceleration_adds_the_yaw():
    """x: the yaw turns the floor about the vertical, u_x = −y ψ; on the rigid carbody ψ̈ is the lateral
    acceleration's change per metre along the body (gravity off, the same height). The PSD adds the yaw's share
    to the pitch's (independent channels): G(2y) − G(0) = 4 (G(y) − G(0)), and ±y give the same."""
    y = 0.75
    for c in LATERAL_CHANNELS:
        hx = floor_acceleration_frf(COACH, 160.0, f"B1,y={y}", c, "x", F).values
        a5 = floor_acceleration_frf(COACH, 160.0, "x=5", c, "y", F, gravity=False).values
        a6 = floor_acceleration_frf(COACH, 160.0, "x=6", c, "y", F, gravity=False).values
        np.testing.assert_allclose(hx, -y * (a6 - a5), rtol=1e-9, atol=1e-12 * np.abs(hx).max())
        assert np.all(floor_acceleration_frf(COACH, 160.0, "B1", c, "x", F).values == 0.0)
    g = {d: floor_acceleration_psd(COACH, 160.0, f"B1,y={d}", direction="x", frequency_hz=F).values
         for d in (0.0, y, -y, 2 * y)}
    np.testing.assert_allclose(g[2 * y] - g[0.0], 4 * (g[y] - g[0.0]), rtol=1e-9, atol=1e-14 * g[2 * y].max())
    np.testing.assert_allclose(g[-y], g[y], rtol=1e-12)
    assert np.max((g[y] - g[0.0]) / np.maximum(g[0.0], 1e-300)) > 0.01
    level = floor_acceleration_frf(COACH, 160.0, "B1", "level", "x", F)
    pitch = floor_acceleration_psd(COACH, 160.0, "B1", "low", "x", F)
    np.testing.assert_allclose(pitch.values, np.abs(level.values) ** 2
                               * track_spectrum("low").temporal_psd(2 * np.pi * F, 160.0 / 3.6), rtol=1e-12)
    sweep = floor_psd_sweep(COACH, [160.0], (f"B1,y={y}", "B1"), direction="x", frequency_hz=F)
    np.testing.assert_allclose(sweep.values[:, 0, 0], g[y], rtol=1e-11, atol=1e-14 * g[y].max())
    np.testing.assert_allclose(sweep.values[:, 0, 1], g[0.0], rtol=1e-11, atol=1e-14 * g[y].max())


# ----- the PSD over the channels -------------------------------------------------------------------------------

def test_the_psd_sums_the_independent_channels_and_the_default_track_has_both():
    g = floor_acceleration_psd(COACH, 200.0, "B1", frequency_hz=F)
    parts = [floor_acceleration_frf(COACH, 200.0, "B1", c, frequency_hz=F).to_psd("low") for c in LATERAL_CHANNELS]
    np.testing.assert_allclose(g.values, parts[0].values + parts[1].values, rtol=1e-13)
    assert g.channel == "alignment+cross-level" and g.direction == "y"
    assert all(p.values.max() > 0.01 * g.values.max() for p in parts)


def test_a_fully_correlated_cross_spectrum_makes_the_psd_of_the_sum():
    """cross-level = c · alignment: G_x = c² G_a, G_ax = c G_a, so G = |H_a + c H_x|² G_a."""
    c = 0.4
    ga = track_spectrum("erri-low", channel="alignment")

    class Scaled:
        def __init__(self, factor):
            self.factor = factor

        def temporal_psd(self, omega, v):
            return self.factor * ga.temporal_psd(omega, v)

    track = {"alignment": ga, "cross-level": Scaled(c * c), ("alignment", "cross-level"): Scaled(c)}
    g = floor_acceleration_psd(COACH, 140.0, "M", track, frequency_hz=F)
    ha, hx = (floor_acceleration_frf(COACH, 140.0, "M", ch, frequency_hz=F).values for ch in LATERAL_CHANNELS)
    expected = np.abs(ha + c * hx) ** 2 * ga.temporal_psd(2 * np.pi * F, 140.0 / 3.6)
    np.testing.assert_allclose(g.values, expected, rtol=1e-10, atol=1e-14 * expected.max())


def test_the_track_per_channel_is_a_name_a_spectrum_or_a_mapping():
    autos, cross = channel_spectra("fra-6", ("alignment", "cross-level"))
    assert set(autos) == {"alignment", "cross-level"} and cross == {}
    one = track_spectrum("erri-low", channel="cross-level")
    assert channel_spectra(one, LATERAL_CHANNELS)[0] == {"cross-level": one}
    autos, _ = channel_spectra({"alignment": "erri-low", "gauge": "fra-6"}, LATERAL_CHANNELS)
    assert autos == {"alignment": track_spectrum("erri-low", channel="alignment")}      # gauge does not enter


# ----- the sweep -----------------------------------------------------------------------------------------------

def test_the_sweep_equals_the_per_speed_psd_with_either_engine():
    speeds = [30.0, 120.0, 250.0]
    points = ("M", "B1,y=1.0", "B2")
    split = floor_psd_sweep(COACH, speeds, points, frequency_hz=F)
    batched = floor_psd_sweep(COACH, speeds, points, frequency_hz=F, engine="batched")
    np.testing.assert_allclose(split.values, batched.values, rtol=0, atol=1e-12 * batched.values.max())
    for k, speed in enumerate(speeds):
        for j, point in enumerate(points):
            one = floor_acceleration_psd(COACH, speed, point, frequency_hz=F).values
            np.testing.assert_allclose(split.values[:, k, j], one, rtol=0, atol=1e-12 * one.max())
    assert split.at(120.0, 1).point == "B1,y=1" and split.at(120.0, 1).y_m == 1.0


def test_the_vertical_sweep_off_the_centre_line_equals_the_per_speed_psd():
    sweep = floor_psd_sweep(COACH, [60.0, 200.0], ("M,y=1.5", "B1"), direction="z", frequency_hz=F)
    for k, speed in enumerate((60.0, 200.0)):
        for j, point in enumerate(("M,y=1.5", "B1")):
            one = floor_acceleration_psd(COACH, speed, point, direction="z", frequency_hz=F).values
            np.testing.assert_allclose(sweep.values[:, k, j], one, rtol=1e-11, atol=1e-14 * one.max())
    assert sweep.channels == ("level", "alignment", "cross-level")
    plain = floor_psd_sweep(Vehicle(), [60.0, 200.0], ("B1",), "fra-1", direction="z", frequency_hz=F)
    for k, speed in enumerate((60.0, 200.0)):
        one = acceleration_psd(Vehicle(), speed, "B1", "fra-1", frequency_hz=F).values
        np.testing.assert_allclose(plain.values[:, k, 0], one, rtol=1e-11, atol=1e-14 * one.max())
    assert plain.channels == ("level",)


def test_a_frequency_whose_eigenvectors_are_ill_conditioned_is_solved_directly(monkeypatch):
    """With the conditioning limit at 0 every frequency takes the direct path: the same PSD."""
    speeds = [50.0, 180.0]
    split = floor_psd_sweep(COACH, speeds, frequency_hz=F)
    monkeypatch.setattr(lateral_module, "MAX_EIGEN_CONDITION", 0.0)
    direct = floor_psd_sweep(COACH, speeds, frequency_hz=F)
    np.testing.assert_allclose(direct.values, split.values, rtol=0, atol=1e-12 * split.values.max())


def test_the_delays_are_the_vertical_planes_wheelset_positions():
    r = lateral_receptance(COACH, 90.0, [1.0])
    np.testing.assert_array_equal(r.input_positions, assemble(COACH).positions)
    e = r.phases()[0]
    assert e[0] == np.exp(1j * 2 * np.pi * r.input_positions[0] / 25.0)


# ----- (f) bad input -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: floor_acceleration_psd(Vehicle(), 100.0), r"^vehicle\.lateral = None is invalid: allowed is a vehicle "
                                                       r"with \[lateral\.\*\] sections \(railride params --preset "
                                                       r"paper-lateral"),
    (lambda: floor_acceleration_psd(COACH, 100.0, track="fra-1"), r"^track = 'fra-1' is invalid: allowed is a track "
                                                                 r"with the alignment and cross-level channels .*fra-1 "
                                                                 r"has level"),
    (lambda: floor_acceleration_psd(COACH, 100.0, track="sncf-good", direction="z", point="M,y=1"),
     r"sncf-good has level"),
    (lambda: floor_acceleration_frf(COACH, 100.0, "M,y=1.6"), r"^point y = 1\.6 m is invalid: allowed is -1\.5525 <= "
                                                              r"y <= 1\.5525 m"),
    (lambda: floor_acceleration_frf(COACH, 100.0, channel="level"), r"^channel = 'level' is invalid"),
    (lambda: floor_acceleration_frf(COACH, 100.0, channel="gauge"), r"^channel = 'gauge' is invalid: allowed is "
                                                                    r"'alignment' or 'cross-level' or 'level'$"),
    (lambda: floor_acceleration_frf(COACH, 100.0, direction="w"), r"^direction = 'w' is invalid: allowed is 'x' or "
                                                                   r"'y' or 'z'$"),
    (lambda: floor_acceleration_psd(COACH, 100.0, track="sncf-good", direction="x", point="M,y=1"),
     r"^track = 'sncf-good' is invalid: .*sncf-good has level"),
    (lambda: floor_acceleration_psd(Vehicle(), 100.0, direction="x"), r"^vehicle\.lateral = None is invalid"),
    (lambda: lateral_receptance(COACH, 100.0, solver="lu"), r"^solver = 'lu' is invalid"),
    (lambda: lateral_receptance(COACH, [100.0, 120.0]), r"^speed = 2 speeds is invalid: allowed is one speed"),
    (lambda: lateral_receptance(COACH, 100.0, [1.0, -2.0]), r"^frequency_hz = -2 Hz at index 1 is invalid"),
    (lambda: floor_psd_sweep(COACH, [100.0], engine="fast"), r"^engine = 'fast' is invalid"),
    (lambda: floor_acceleration_psd(COACH, 100.0, track={"sideways": "erri-low"}), r"^track channel = 'sideways'"),
    (lambda: floor_acceleration_psd(COACH, 100.0, direction="z", frequency_hz=[1.0]).weighted("rq_y"),
     r"^weighting = 'rq_y' is invalid: allowed is 'none', 'rq' or 'rc' for a vertical PSD"),
])
def test_bad_input_is_one_line(call, match):
    with pytest.raises(RailrideError, match=match) as e:
        call()
    assert "\n" not in str(e.value)


def test_a_speed_independent_system_needs_no_split():
    """A system without contacts has no creep: its receptances do not depend on the speed."""
    system = assemble_lateral([LateralBody("box", 1e3, 5e2)], [LateralLink("box", None, 1e5), YawLink("box", None, 1e5)])
    a, b = (lateral_receptance(system, v, [0.5, 2.0]).values for v in (50.0, 300.0))
    assert a.shape == (2, 2, 0) and np.array_equal(a, b)


def test_the_guides_example_prints_what_the_guide_says():
    page = (Path(__file__).resolve().parents[2] / "docs" / "guide" / "lateral-response.md").read_text(encoding="utf-8")
    code, printed = re.search(r"```python\n(.*?)```\n\nprints\n\n```text\n(.*?)```", page, re.S).groups()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "lateral-response.md", "exec"), {})
    assert out.getvalue() == printed


def test_a_lateral_psd_takes_the_lateral_sperling_weightings():
    """``weighted("rq")`` of a direction-y PSD is ``1.25² Brq²`` times it (docs/theory/lateral-comfort.md §1)."""
    from railride.comfort.sperling import sperling_rq

    g = floor_acceleration_psd(COACH, 100.0, frequency_hz=[1.0, 4.0])
    w = g.weighted("rq")
    assert w.weighting == "rq_y" and np.allclose(w.values, g.values * (1.25 * sperling_rq([1.0, 4.0])) ** 2)
    assert np.array_equal(g.weighted("rc_y").values, g.weighted("rc").values)
