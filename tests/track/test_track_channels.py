"""Track in four channels: the lateral library spectra, their constants and sources, the left/right conversion.

Facts asserted: each new spectrum's closed-form variance (over all wavelengths and over a band) equals the
numerical integral of its PSD; the constants equal the tabulated values of the source (Lei, High Speed
Railway Track Dynamics, Springer 2017, ch. 5, as reproduced in the OpenRailVehicleDynamics docs,
docs/models_and_algorithms/track_irregularity_spectra/TRACK_IRREGULARITY_SPECTRA.en.md: §3.2 ERRI B176
table, §3.1 AAR classes 5 and 6), exactly; every lateral entry has the reading of its vertical sibling;
the rails-to-channels conversion and its inverse round-trip.
"""

import dataclasses
import json
import math
from importlib import resources

import numpy as np
import pytest
from scipy import integrate

from railride.errors import RailrideError
from railride.track import (
    ALIGNMENT,
    CHANNEL_LIBRARY,
    CHANNEL_SOURCES,
    CHANNELS,
    CROSS_LEVEL,
    GAUGE,
    HALF_CONTACT_DISTANCE,
    LATERAL_SIBLINGS,
    LIBRARY,
    ERRICrossLevelSpectrum,
    HamidGrossCrossLevelSpectrum,
    HamidGrossSpectrum,
    TrackSpectrum,
    channels_of,
    channels_to_rails,
    cross_level_angle,
    cross_level_from_angle,
    rails_to_channels,
    spectrum_from_dict,
    track_spectrum,
)

LATERAL = [(ch, name) for ch in ("alignment", "cross-level", "gauge") for name in CHANNEL_LIBRARY[ch]]
IDS = [f"{ch}-{name}" for ch, name in LATERAL]


def quad_variance(spec, lo, hi):
    """``(1/π) ∫ Φ dΩ`` by quadrature, split at the cut-offs, independent of the spectra module."""
    knots = sorted({lo, hi} | {getattr(spec, a) for a in ("cutoff_r", "cutoff_c", "cutoff_s")
                               if lo < getattr(spec, a, -1.0) < hi})
    total = sum(integrate.quad(lambda w: float(spec.spatial_psd(w)), a, b, epsabs=0.0, epsrel=1e-12, limit=400)[0]
                for a, b in zip(knots[:-1], knots[1:]))
    return total / math.pi


# ---- the library -----------------------------------------------------------------------------------------

def test_the_channel_vocabulary():
    assert CHANNELS == ("level", "alignment", "cross-level", "gauge")
    assert CHANNEL_LIBRARY["level"] is LIBRARY
    assert (CHANNEL_LIBRARY["alignment"], CHANNEL_LIBRARY["cross-level"], CHANNEL_LIBRARY["gauge"]) == (
        ALIGNMENT, CROSS_LEVEL, GAUGE)


def test_which_spectra_have_which_channels():
    """ERRI/German low and high and FRA 5-6 have alignment and cross-level; FRA 5-6 gauge; the rest level only."""
    erri = ["erri-low", "erri-high", "german-low", "german-high"]
    assert list(ALIGNMENT) == list(CROSS_LEVEL) == erri + ["fra-5", "fra-6"]
    assert list(GAUGE) == ["fra-5", "fra-6"]
    assert all(channels_of(n) == ("level", "alignment", "cross-level") for n in erri)
    assert channels_of("fra-6:paper") == CHANNELS
    for name in ("fra-1", "fra-4", "sncf-good"):
        assert channels_of(name) == ("level",)


def test_the_default_track_takes_the_lateral_channels_of_the_erri_high_level_each_in_its_own_reading():
    """``low`` (paper-low) is vertical only in its source; its A is the ERRI high level's alignment coefficient
    (6.124e-7 against 6.125e-7): its alignment and cross-level are erri-high's, one-sided, its level the paper's."""
    assert LATERAL_SIBLINGS == {"paper-low": "erri-high", "paper-good": "erri-low"}
    # paper-good's A is the ERRI low level's alignment coefficient: its lateral channels are erri-low's
    assert abs(LIBRARY["paper-good"].roughness - ALIGNMENT["erri-low"].roughness) / 2.119e-7 < 1e-12
    for name in ("good", "paper-good"):
        assert channels_of(name) == ("level", "alignment", "cross-level")
        assert track_spectrum(name, channel="cross-level") is CHANNEL_LIBRARY["cross-level"]["erri-low"]
    for name in ("low", "paper-low", "LOW"):
        assert channels_of(name) == ("level", "alignment", "cross-level")
        for ch in ("alignment", "cross-level"):
            assert track_spectrum(name, channel=ch) is CHANNEL_LIBRARY[ch]["erri-high"]
    assert track_spectrum("low").reading == "paper" and track_spectrum("low", channel="alignment").reading == "one-sided"
    assert abs(LIBRARY["paper-low"].roughness - ALIGNMENT["erri-high"].roughness) / 6.125e-7 < 2e-4
    assert track_spectrum("low:paper", channel="alignment").reading == "paper"
    assert "erri-high" in CHANNEL_SOURCES["alignment"]["paper-low"]
    assert "Lei" in CHANNEL_SOURCES["cross-level"]["paper-low"]
    assert "paper-low" not in CHANNEL_LIBRARY["alignment"] and "paper-low" not in CHANNEL_SOURCES["gauge"]
    with pytest.raises(RailrideError, match=r"^track\.channel = 'gauge' is invalid: allowed is a channel the library "
                                            r"has for paper-low: level, alignment, cross-level$"):
        track_spectrum("low", channel="gauge")


@pytest.mark.parametrize("channel, name", LATERAL, ids=IDS)
def test_each_lateral_entry_has_its_vertical_siblings_reading_channel_and_a_source(channel, name):
    spec = CHANNEL_LIBRARY[channel][name]
    assert spec.reading == LIBRARY[name].reading == "one-sided"
    assert spec.channel == channel and spec.name == name
    assert "Lei" in CHANNEL_SOURCES[channel][name] and "OpenRailVehicleDynamics" in CHANNEL_SOURCES[channel][name]
    assert track_spectrum(name, channel=channel) is spec
    other = track_spectrum(f"{name}:paper", channel=channel)
    assert other.reading == "paper" and other.name == f"{name}:paper" and other.channel == channel
    assert other.variance() == pytest.approx(spec.variance() / math.pi, rel=1e-14)
    assert spectrum_from_dict(spec.to_dict()) == spec


def test_erri_and_german_constants_equal_the_table_of_lei_ch5():
    """Lei (2017) ch. 5 ERRI B176 table (ORVD §3.2): A_a low 2.119e-7, high 6.125e-7 m rad; A_v low 4.032e-7,
    high 10.80e-7 m rad; Ω_r 0.0206, Ω_c 0.8246, Ω_s 0.4380 rad/m (exact: the published digits)."""
    for level, a_a, a_v in (("low", 2.119e-7, 4.032e-7), ("high", 6.125e-7, 10.80e-7)):
        for family in ("erri", "german"):
            name = f"{family}-{level}"
            a, c = ALIGNMENT[name], CROSS_LEVEL[name]
            assert isinstance(a, TrackSpectrum) and isinstance(c, ERRICrossLevelSpectrum)
            assert (a.roughness, a.cutoff_c, a.cutoff_r) == (a_a, 0.8246, 0.0206)
            assert (c.roughness, c.cutoff_c, c.cutoff_r, c.cutoff_s) == (a_v, 0.8246, 0.0206, 0.4380)
            assert c.roughness == LIBRARY[name].roughness       # cross-level uses the level's A_v


def test_fra_constants_equal_the_aar_table_of_lei_ch5():
    """Lei (2017) ch. 5 AAR table (ORVD §3.1): class 5 A_a 0.0762, A_v 0.2095, Ω_s 0.8209; class 6 A_a 0.0339,
    A_v 0.0339, Ω_s 0.4380; Ω_c 0.8245 rad/m, k 0.25; the FRA band 1.524-304.8 m of the vertical classes."""
    for cls_, a_a, a_v, omega_s in ((5, 0.0762, 0.2095, 0.8209), (6, 0.0339, 0.0339, 0.4380)):
        name = f"fra-{cls_}"
        a = ALIGNMENT[name]
        assert isinstance(a, HamidGrossSpectrum)
        assert (a.roughness_cm2, a.cutoff_c, a.k, a.wavelength_min, a.wavelength_max) == (
            a_a, 0.8245, 0.25, 1.524, 304.8)
        for ch in ("cross-level", "gauge"):
            s = CHANNEL_LIBRARY[ch][name]
            assert isinstance(s, HamidGrossCrossLevelSpectrum) and s.channel == ch
            assert (s.roughness_cm2, s.cutoff_s, s.cutoff_c, s.k, s.band) == (
                a_v, omega_s, 0.8245, 0.25, LIBRARY[name].band)
            assert s.roughness_cm2 == LIBRARY[name].roughness_cm2


def test_the_package_data_names_a_source_for_every_constant_group():
    data = json.loads(resources.files("railride.data").joinpath("track_channel_spectra.json").read_text("utf-8"))
    for key in ("half_contact_distance_m", "erri", "fra"):
        assert "Lei" in data[key]["source"] or "Xin" in data[key]["source"]
    assert HALF_CONTACT_DISTANCE == data["half_contact_distance_m"]["value"] == 0.75


# ---- closed forms against the numerical integral ---------------------------------------------------------

@pytest.mark.parametrize("channel, name", LATERAL, ids=IDS)
@pytest.mark.parametrize("band", [None, (3.0, 25.0), (25.0, 70.0)], ids=["whole", "D1", "D2"])
def test_closed_form_variance_equals_the_numerical_integral(channel, name, band):
    spec = CHANNEL_LIBRARY[channel][name]
    b_lo, b_hi = spec.band
    if band is None:
        lo, hi, closed = b_lo, b_hi, spec.variance()
    else:
        lo, hi, closed = max(b_lo, 2 * math.pi / band[1]), min(b_hi, 2 * math.pi / band[0]), spec.variance(*band)
    assert closed == pytest.approx(quad_variance(spec, lo, hi), rel=1e-9)
    assert closed == pytest.approx(spec.band_variance(*(band or (None, None))), rel=1e-9)


def test_erri_cross_level_whole_variance_is_the_three_pole_closed_form():
    """σ² = 2 c A_v Ωc² / ((Ωr + Ωc)(Ωc + Ωs)(Ωs + Ωr)), c = π one-sided: 1.876 mm for the low level."""
    s = CROSS_LEVEL["erri-low"]
    r, c, o = 0.0206, 0.8246, 0.438
    assert s.variance() == pytest.approx(2 * math.pi * 4.032e-7 * c**2 / ((r + c) * (c + o) * (o + r)), rel=1e-15)
    assert 1e3 * math.sqrt(s.variance()) == pytest.approx(1.876, abs=5e-4)


def test_erri_alignment_variance_is_the_ore_closed_form():
    """The alignment is the ORE form with A_a: σ² = π A_a Ωc / (2 Ωr (Ωr + Ωc)) one-sided."""
    s = ALIGNMENT["erri-low"]
    assert s.variance() == pytest.approx(math.pi * 2.119e-7 * 0.8246 / (2 * 0.0206 * (0.0206 + 0.8246)), rel=1e-15)


def test_the_erri_cross_level_height_spectrum_is_2b_squared_times_the_published_angle_spectrum():
    """ORVD §3.2.2: F_φ = A_v Ωc² Ω² / (b² Π(Ω² + p²)) with b = 0.75 m; railride's height difference u = 2bφ."""
    s = track_spectrum("erri-high:paper", channel="cross-level")
    w = np.geomspace(1e-3, 1e2, 50)
    b = HALF_CONTACT_DISTANCE
    f_phi = 10.80e-7 * 0.8246**2 * w**2 / (b**2 * (w**2 + 0.0206**2) * (w**2 + 0.8246**2) * (w**2 + 0.438**2))
    np.testing.assert_allclose(s.spatial_psd(w), (2 * b) ** 2 * f_phi, rtol=1e-14)
    angle_per_height = float(cross_level_angle(1.0))                  # φ = u/(2b): the angle's PSD is Φ/(2b)²
    np.testing.assert_allclose(s.spatial_psd(w) * angle_per_height**2, f_phi, rtol=1e-14)


def test_the_erri_cross_level_rational_form_is_the_spectrum():
    s = CROSS_LEVEL["german-low"]
    num, den = s.rational_form()
    w = np.geomspace(1e-3, 1e2, 40)
    np.testing.assert_allclose(np.polyval(num[::-1], w) / np.polyval(den[::-1], w), s.spatial_psd(w), rtol=1e-13)


def test_fra_cross_level_is_zero_outside_the_fra_band():
    s = CROSS_LEVEL["fra-6"]
    lo, hi = s.band
    assert float(s.spatial_psd(lo * 0.99)) == 0.0 == float(s.spatial_psd(hi * 1.01))
    assert float(s.spatial_psd(lo)) > 0.0


def test_a_rational_spectrum_states_no_channel_and_is_taken_as_given():
    """A user's rational spectrum (or table) is in railride's convention and of the channel the user says."""
    from railride.track import RationalSpectrum

    num, den = CROSS_LEVEL["erri-low"].rational_form()
    user = RationalSpectrum(num, den)
    assert track_spectrum(user, channel="cross-level") is user is track_spectrum(user, channel="gauge")
    assert not hasattr(user, "channel")


# ---- bad input -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: track_spectrum("erri-low", channel="sideways"),
     r"^track\.channel = 'sideways' is invalid: allowed is one of level, alignment, cross-level, gauge$"),
    (lambda: track_spectrum("erri-low", channel="gauge"),
     r"^track\.channel = 'gauge' is invalid: allowed is a channel the library has for erri-low: level, "
     r"alignment, cross-level$"),
    (lambda: track_spectrum("sncf-good", channel="alignment"), r"for sncf-good: level$"),
    (lambda: track_spectrum(ALIGNMENT["fra-5"], channel="level"), r"the channel of the spectrum given"),
    (lambda: ERRICrossLevelSpectrum(4e-7, channel="gauge"), r"^track\.channel = 'gauge'"),
    (lambda: ERRICrossLevelSpectrum(4e-7, cutoff_s=0.8246), r"three distinct cut-offs$"),
    (lambda: HamidGrossCrossLevelSpectrum(0.03, 0.8245), r"^track\.cutoff_s = 0\.8245 rad/m is invalid"),
    (lambda: HamidGrossCrossLevelSpectrum(0.03, 0.4, channel="alignment"), r"'cross-level' or 'gauge'$"),
    (lambda: TrackSpectrum(2e-7, channel="lateral"), r"^track\.channel = 'lateral'"),
    (lambda: channels_of("fra-9"), r"^track = 'fra-9' is invalid: allowed is a library spectrum"),
], ids=["unknown", "not-in-library", "level-only", "object-channel", "erri-form", "erri-poles", "fra-poles",
        "fra-form", "ore", "unknown-name"])
def test_bad_channel_input_is_one_line(call, match):
    with pytest.raises(RailrideError, match=match) as err:
        call()
    assert "\n" not in str(err.value)


# ---- left/right rails and channels -----------------------------------------------------------------------

def test_the_definitions_and_signs_in_railrides_frame():
    """x forward, y left, z up: left rail 1 mm higher is cross-level +1 mm; rails moving apart widen the gauge."""
    c = rails_to_channels(z_left=0.004, z_right=0.003, y_left=0.0005, y_right=-0.0005)
    assert float(c.level) == 0.0035 and float(c.cross_level) == pytest.approx(0.001, rel=1e-12)
    assert float(c.alignment) == 0.0 and float(c.gauge) == 0.001
    assert float(cross_level_angle(c.cross_level)) == pytest.approx(0.001 / 1.5, rel=1e-12)


def test_dyadic_values_round_trip_exactly():
    """Values with few significant bits (multiples of 2⁻²⁰ m) convert both ways without rounding."""
    rng = np.random.default_rng(4)
    z_l, z_r, y_l, y_r = (rng.integers(-2**12, 2**12, 1000) * 2.0**-20 for _ in range(4))
    c = rails_to_channels(z_l, z_r, y_l, y_r)
    back = channels_to_rails(c.level, c.alignment, c.cross_level, c.gauge)
    for got, want in zip((back.z_left, back.z_right, back.y_left, back.y_right), (z_l, z_r, y_l, y_r)):
        assert np.array_equal(got, want)
    again = rails_to_channels(back.z_left, back.z_right, back.y_left, back.y_right)
    for f in dataclasses.fields(c):
        assert np.array_equal(getattr(again, f.name), getattr(c, f.name))


def test_any_values_round_trip_to_a_rounding():
    """Otherwise the round trip is within a few units in the last place of the larger rail value."""
    rng = np.random.default_rng(5)
    z_l, z_r, y_l, y_r = (rng.normal(0.0, 3e-3, 10_000) for _ in range(4))
    c = rails_to_channels(z_l, z_r, y_l, y_r)
    back = channels_to_rails(c.level, c.alignment, c.cross_level, c.gauge)
    for got, want, other in ((back.z_left, z_l, z_r), (back.z_right, z_r, z_l), (back.y_left, y_l, y_r),
                             (back.y_right, y_r, y_l)):
        scale = np.maximum(np.abs(want), np.abs(other))
        assert np.all(np.abs(got - want) <= 4 * np.spacing(scale))
    phi = cross_level_angle(c.cross_level, 0.7175)
    np.testing.assert_allclose(cross_level_from_angle(phi, 0.7175), c.cross_level, rtol=1e-15, atol=0)


@pytest.mark.parametrize("call, match", [
    (lambda: rails_to_channels([0.0, 1e-3], [0.0], [0.0, 0.0], [0.0, 0.0]),
     r"^z_right = an array of shape \(1,\) is invalid: allowed is the shape of z_left, \(2,\)$"),
    (lambda: channels_to_rails(0.0, float("nan"), 0.0, 0.0),
     r"^alignment = nan at index 0 m is invalid: allowed is finite values$"),
    (lambda: cross_level_angle(1e-3, 0.0), r"^half_contact_distance = 0\.0 m is invalid"),
], ids=["shape", "nan", "b"])
def test_bad_rails_are_one_line(call, match):
    with pytest.raises(RailrideError, match=match) as err:
        call()
    assert "\n" not in str(err.value)
