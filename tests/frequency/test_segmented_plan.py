"""The lateral plane's segmented plan (railride.frequency.grid.segmented_plan, docs/theory/grid-rules.md).

Facts: Gregory's weights per segment integrate cubics exactly; an isolated resonance integrates to its closed
form ``(1/γ)(atan((f_hi − f_d)/γ) + atan((f_d − f_lo)/γ))`` within the resonance rule's 1.6e-4 wherever the peak
lies; the refined window holds the peak at ``γ/1.5`` and the bands keep their caps outside it; speeds are grouped
by the ripple rule's base step and a speed's numbers depend only on its group; the lateral indices at slow and
fast speeds agree with a fine uniform grid within the grid rules' 0.1 %.
"""

import numpy as np
import pytest

from railride.comfort.sperling import WZ_BAND_HZ, wz_from_psd
from railride.frequency.grid import (
    MAX_STEP_HIGH_HZ,
    MAX_STEP_HZ,
    RMS_BAND_HZ,
    frequency_grid,
    segmented_plan,
    segmented_plans,
)
from railride.frequency.lateral import floor_acceleration_psd
from railride.frequency.lateral_sweep import lateral_indices, lateral_plans
from railride.vehicle_file import preset

SPAN = 21.56


def one_mode(f_d, half):
    return 2 * np.pi * np.array([-half + 1j * f_d, -half - 1j * f_d])


@pytest.mark.parametrize("f_d, half", [(0.45, 0.03), (3.0, 0.01), (12.0, 0.004), (45.0, 0.05)],
                         ids=["low-band-edge", "wz-3Hz", "wz-12Hz", "high-band"])
def test_an_isolated_resonance_integrates_to_its_closed_form(f_d, half):
    plan = segmented_plan(one_mode(f_d, half), SPAN, 50.0)
    f, _, _, rms_w = plan.grid()
    lorentz = 1.0 / ((f - f_d) ** 2 + half**2)
    exact = (np.arctan((RMS_BAND_HZ[1] - f_d) / half) + np.arctan((f_d - RMS_BAND_HZ[0]) / half)) / half
    assert float(rms_w @ lorentz) == pytest.approx(exact, rel=1.6e-4)
    step = np.diff(f)
    near = np.abs(f[:-1] - f_d) < 3 * half
    assert step[near].max() <= half / 1.5 * (1 + 1e-9)
    far = np.abs(f[:-1] - f_d) > 3 * half + 12 * (MAX_STEP_HIGH_HZ if f_d > WZ_BAND_HZ[1] else MAX_STEP_HZ)
    assert np.allclose(step[far & (f[:-1] >= WZ_BAND_HZ[0])], np.where(f[:-1] >= WZ_BAND_HZ[1], MAX_STEP_HIGH_HZ,
                                                                        MAX_STEP_HZ)[far & (f[:-1] >= WZ_BAND_HZ[0])],
                       rtol=0.2)


def test_gregory_weights_per_segment_integrate_cubics_exactly():
    plan = segmented_plan(np.concatenate([one_mode(0.45, 0.03), one_mode(7.0, 0.005)]), SPAN, 30.0)
    f, sl, wz_w, rms_w = plan.grid()
    assert len(plan.edges) > 5 and np.all(np.diff(f) > 0) and f.size == plan.n_frequencies
    cubic = 1.0 + f - 2 * f**2 + 0.5 * f**3
    def exact(a, b):
        return (b - a) + (b**2 - a**2) / 2 - 2 * (b**3 - a**3) / 3 + 0.5 * (b**4 - a**4) / 4
    assert float(rms_w @ cubic) == pytest.approx(exact(*RMS_BAND_HZ), rel=1e-13)
    assert (float(f[sl][0]), float(f[sl][-1])) == WZ_BAND_HZ
    assert float(wz_w @ cubic[sl]) == pytest.approx(exact(*WZ_BAND_HZ), rel=1e-13)


def test_speeds_are_grouped_by_the_ripple_rule_s_base_step():
    """The base step is MAX_STEP_HZ halved until it is within 1/8 of the ripple period V/span."""
    lam = np.tile(one_mode(1.0, 0.2), (4, 1))
    v = np.array([4.0, 5.6, 20.0, 70.0])
    groups = segmented_plans(lam, SPAN, v)
    assert [idx.tolist() for _, idx in groups] == [[0], [1], [2, 3]]
    for plan, idx in groups:
        f = plan.grid()[0]
        wz_step = np.diff(f[(f >= WZ_BAND_HZ[0]) & (f <= WZ_BAND_HZ[1])]).max()
        assert wz_step <= min(MAX_STEP_HZ, v[idx].min() / SPAN / 8) * (1 + 1e-9)
        assert wz_step > min(MAX_STEP_HZ, v[idx].min() / SPAN / 8) / 2 * 0.99


COACH = preset("paper-lateral")


def test_a_speed_s_numbers_depend_only_on_its_group():
    """20 km/h needs a finer base step than the others: its plan is its own, the others' is unchanged by it."""
    among, _ = lateral_indices(COACH, [20.0, 100.0, 160.0, 250.0], ["M", "B1"], quantities=("wz_rq_y", "nmv"))
    assert [idx.tolist() for _, idx in lateral_plans(COACH, [20.0, 100.0, 160.0, 250.0])] == [[0], [1, 2, 3]]
    single, _ = lateral_indices(COACH, [100.0, 160.0, 250.0], ["M", "B1"], quantities=("wz_rq_y", "nmv"))
    assert all(np.array_equal(among[q][1:], single[q]) for q in ("wz_rq_y", "nmv"))


@pytest.mark.parametrize("speed", [20.0, 50.0, 250.0], ids=["20kmh", "50kmh", "250kmh"])
def test_the_lateral_indices_agree_with_a_fine_uniform_grid(speed):
    values, _ = lateral_indices(COACH, [speed], ["B1"], quantities=("wz_rq_y", "rms_y"))
    f = frequency_grid(0.0, 80.0, 0.002)
    g = floor_acceleration_psd(COACH, speed, "B1", frequency_hz=f).values
    assert float(values["rms_y"][0, 0]) == pytest.approx(float(np.sqrt(2 * np.trapezoid(g, f))), rel=1e-3)
    assert float(values["wz_rq_y"][0, 0]) == pytest.approx(float(wz_from_psd(f, g, "rq_y", "paper")), rel=1e-3)


def test_an_unstable_speed_is_refused_naming_the_critical_speed():
    from railride.errors import ParameterError

    with pytest.raises(ParameterError, match=r"^speed = 500 km/h is invalid: allowed is a speed below the linear "
                                             r"critical speed 487\.0 km/h \(bogie hunting, in phase, 4\.900 Hz"):
        lateral_indices(COACH, [160.0, 500.0], ["M"], quantities=("wz_rq_y",))
