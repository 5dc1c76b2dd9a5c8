"""EN 12299 complete indices and ISO 2631-1 vector sums from PSDs in x, y, z (railride.comfort.three_axis,
docs/theory/lateral-comfort.md).

Facts: the closed forms of a pure tone (the 5-s mean square of a tone of Rayleigh amplitude is exponential:
P95² = −σ² ln 0.05, P50² = σ² ln 2); the exchange of the x and y axes; the time-domain cross-check
(Gaussian records synthesised with the PSDs, rated through the standard's filters and 5-s r.m.s. values);
the lateral Sperling weighting's exact factor 1.25^0.3 on Wz.
"""

import numpy as np
import pytest

from railride.comfort.en12299_2009 import WEIGHTINGS as EN
from railride.comfort.en12299_2009 import interval_rms
from railride.comfort.indices import INDICES, LATERAL, VERTICAL
from railride.comfort.iso2631_1997 import WEIGHTINGS as ISO
from railride.comfort.iso8041 import apply_weighting
from railride.comfort.sperling import (
    LATERAL_FACTOR,
    sperling_rc,
    sperling_rc_y,
    sperling_rq,
    sperling_rq_y,
    wz_from_psd,
)
from railride.comfort.three_axis import (
    NVD,
    THREE_AXIS_INDICES,
    VECTOR_SUM_K,
    X_ABSENT,
    axis_weighting_power,
    three_axis_indices,
)
from railride.errors import RailrideError
from railride.frequency.grid import frequency_grid

TONE_F = np.array([3.9, 4.0, 4.1])
TONE_W = np.array([0.0, 0.1, 0.0])


def tone(variance):
    """A narrow PSD at 4 Hz of total variance ``variance`` [(m/s²)²] (railride's convention: 2 ∫ Ga df)."""
    return np.array([0.0, 0.5 * variance, 0.0]) / 0.1


def test_a_pure_tone_in_three_axes_gives_the_closed_forms():
    sx, sy, sz = 0.01, 0.04, 0.09                                  # variances [(m/s²)²]
    ix = three_axis_indices(TONE_F, tone(sx), tone(sy), tone(sz), TONE_W)
    wd, wb, wk = (float(t[n].magnitude(4.0)) ** 2 for t, n in ((EN, "Wd"), (EN, "Wb"), (ISO, "Wk")))
    p95, p50 = -np.log(0.05), np.log(2.0)
    x95, y95, z95 = (np.sqrt(p95 * w * s) for w, s in ((wd, sx), (wd, sy), (wb, sz)))
    assert float(ix["a_xp95"]) == pytest.approx(x95, rel=1e-9)
    assert float(ix["a_yp95"]) == pytest.approx(y95, rel=1e-9)
    assert float(ix["nmv"]) == pytest.approx(6 * np.sqrt(x95**2 + y95**2 + z95**2), rel=1e-9)
    nvd = 3 * np.sqrt(p50 * (16 * wd * sx + 4 * wd * sy + wb * sz)) + 5 * y95
    assert float(ix["nvd"]) == pytest.approx(nvd, rel=1e-9)
    assert float(ix["a_w_y"]) == pytest.approx(np.sqrt(wd * sy), rel=1e-12)
    assert float(ix["a_v"]) == pytest.approx(np.sqrt(wd * sx + wd * sy + wk * sz), rel=1e-12)
    assert float(ix["a_v_health"]) == pytest.approx(np.sqrt(1.96 * wd * (sx + sy) + wk * sz), rel=1e-12)
    # E√X of an exponential X of mean m: √(π m)/2
    assert float(ix["cc_y"]) == pytest.approx(np.sqrt(np.pi * wd * sy) / 2, rel=1e-9)


def test_constants_are_the_standards():
    assert NVD == {"outer": 3.0, "x": 16.0, "y": 4.0, "z": 1.0, "peak_y": 5.0}
    assert VECTOR_SUM_K["a_v"] == {"x": 1.0, "y": 1.0, "z": 1.0}
    assert VECTOR_SUM_K["a_v_health"] == {"x": 1.4, "y": 1.4, "z": 1.0}
    f = [0.5, 2.0, 8.0]
    assert np.array_equal(axis_weighting_power("en12299", "y", f), EN["Wd"].magnitude(f) ** 2)
    assert np.array_equal(axis_weighting_power("iso2631", "z", f), ISO["Wk"].magnitude(f) ** 2)


F = frequency_grid(0.0, 30.0, 0.02)


def band(lo, hi, level):
    return np.where((F >= lo) & (F <= hi), level, 0.0)


def test_exchanging_x_and_y_exchanges_their_indices():
    gx, gy, gz = band(0.5, 3.0, 2e-3), band(1.0, 8.0, 1e-3), band(1.0, 10.0, 3e-3)
    a = three_axis_indices(F, gx, gy, gz)
    b = three_axis_indices(F, gy, gx, gz)
    for kx, ky in (("cc_x", "cc_y"), ("a_xp95", "a_yp95"), ("a_w_x", "a_w_y")):
        assert float(a[kx]) == pytest.approx(float(b[ky]), rel=1e-12)
    for q in ("nmv", "a_v", "a_v_health"):
        assert float(a[q]) == pytest.approx(float(b[q]), rel=1e-12)
    assert float(a["nvd"]) != pytest.approx(float(b["nvd"]), rel=1e-3)   # N_VD weighs x 16, y 4: not symmetric


def test_no_longitudinal_psd_is_zero():
    gy, gz = band(1.0, 8.0, 1e-3), band(1.0, 10.0, 3e-3)
    a = three_axis_indices(F, None, gy, gz)
    b = three_axis_indices(F, np.zeros(F.size), gy, gz)
    assert all(np.array_equal(a[q], b[q]) for q in THREE_AXIS_INDICES)
    assert float(a["a_xp95"]) == 0.0 and "zero" in X_ABSENT


def test_indices_agree_with_gaussian_records_rated_in_the_time_domain():
    """Records synthesised with the PSDs (random phases, 6000 s at 64 Hz), weighted by the standards' filters and
    cut into 5-s r.m.s. values: the empirical P95 and P50 against the predicted ones (gamma law), within 3 %."""
    fs, duration = 64.0, 6000.0
    n = int(fs * duration)
    f = np.fft.rfftfreq(n, 1 / fs)
    shapes = {"x": ((0.5, 3.0), 2e-3), "y": ((1.0, 8.0), 1e-3), "z": ((1.0, 10.0), 3e-3)}
    rng = np.random.default_rng(20261225)
    records, psds = {}, {}
    for axis, ((lo, hi), level) in shapes.items():
        ga = np.where((f >= lo) & (f <= hi), level, 0.0)             # per rad/s; one-sided per Hz 2 Ga
        amp = np.sqrt(2 * ga * 2 * (f[1] - f[0]))                   # a line of variance G1 Δf has amplitude √(2 G1 Δf)
        spec = amp * np.exp(2j * np.pi * rng.random(f.size)) * n / 2
        records[axis] = np.fft.irfft(spec, n)
        psds[axis] = np.where((F >= lo) & (F <= hi), level, 0.0)
    pred = three_axis_indices(F, psds["x"], psds["y"], psds["z"])
    rms = {a: interval_rms(apply_weighting(records[a], fs, EN["Wb" if a == "z" else "Wd"]), fs, 5.0) for a in "xyz"}
    for a in "xy":
        assert np.percentile(rms[a], 95) == pytest.approx(float(pred[f"a_{a}p95"]), rel=0.03)
    p50 = {a: np.percentile(rms[a], 50) for a in "xyz"}
    nvd = 3 * np.sqrt(16 * p50["x"] ** 2 + 4 * p50["y"] ** 2 + p50["z"] ** 2) + 5 * np.percentile(rms["y"], 95)
    assert nvd == pytest.approx(float(pred["nvd"]), rel=0.03)
    nmv = 6 * np.sqrt(sum(np.percentile(rms[a], 95) ** 2 for a in "xyz"))
    assert nmv == pytest.approx(float(pred["nmv"]), rel=0.03)
    awy = np.sqrt(np.mean(apply_weighting(records["y"], fs, ISO["Wd"]) ** 2))
    assert awy == pytest.approx(float(pred["a_w_y"]), rel=0.02)


@pytest.mark.parametrize("weighting,vertical", [("rq_y", "rq"), ("rc_y", "rc")], ids=["rq", "rc"])
@pytest.mark.parametrize("method", ["paper", "rms"])
def test_lateral_wz_is_the_vertical_form_with_the_factor_1_25(weighting, vertical, method):
    g = band(0.5, 20.0, 1e-3)
    ratio = wz_from_psd(F, g, weighting, method) / wz_from_psd(F, g, vertical, method)
    assert float(ratio) == pytest.approx(LATERAL_FACTOR ** 0.3, rel=1e-12)
    assert float(sperling_rq_y(2.0)) == pytest.approx(1.25 * float(sperling_rq(2.0)))


def test_lateral_comfort_weighting_is_0_735_times_the_vertical_form():
    f = np.array([0.5, 1.0, 5.0, 20.0])
    assert np.allclose(sperling_rc_y(f) / 0.735, sperling_rc(f) / 0.588, rtol=1e-12)


def test_registry_knows_every_three_axis_index_and_the_planes():
    assert set(THREE_AXIS_INDICES) <= set(LATERAL)
    assert not set(VERTICAL) & set(LATERAL)
    assert {INDICES[q].direction for q in LATERAL} == {"x", "y", "xyz"}
    assert INDICES["nmv"].rate(1.5) == "comfortable" and INDICES["nvd"].scale == "EN 12299 comfort scale"


def test_bad_input_is_one_line():
    with pytest.raises(RailrideError, match="index = 'n_va' is invalid"):
        three_axis_indices(F, None, band(1, 2, 1e-3), band(1, 2, 1e-3), indices=("n_va",))
    with pytest.raises(RailrideError, match=r"psd_z = None is invalid"):
        three_axis_indices(F, None, band(1, 2, 1e-3), None)
    with pytest.raises(RailrideError, match="psd_x = shape"):
        three_axis_indices(F, np.zeros(3), band(1, 2, 1e-3), band(1, 2, 1e-3))
    with pytest.raises(RailrideError, match="axis = 'w' is invalid"):
        axis_weighting_power("en12299", "w", [1.0])
