"""The track views (railride.track.plots) draw the spectra they are given, and refuse a name in one line."""

import matplotlib
import numpy as np
import pytest

from railride.errors import InputError
from railride.track import ORE_LOW, track_spectrum
from railride.track.plots import track_spectra_plot
from railride.track.spectra import band_variance
from railride.track.tables import TabulatedSpectrum, _table_band_variance

matplotlib.use("Agg")


@pytest.mark.parametrize("given", ["erri-low", ["fra-4"], [ORE_LOW, "fra-4"]], ids=["name", "list-of-name", "mixed"])
def test_a_library_name_is_refused_with_the_way_to_its_spectrum(given):
    with pytest.raises(InputError, match=r"^spectra = .*track_spectrum\(NAME\)"):
        track_spectra_plot(given)


def test_the_drawn_curve_is_the_spectrum_in_the_chosen_unit():
    """A spectrum per cycle/m one-sided is S = Φ/(1e-6 · 0.5) in mm²/(cycle/m) (docs/theory/psd-conventions.md)."""
    spec = track_spectrum("erri-low")
    line = track_spectra_plot(spec, units="mm2-per-cycle", wavelengths=(2.0, 50.0)).get_lines()[0]
    lam = line.get_xdata()
    np.testing.assert_allclose(line.get_ydata(), spec.spatial_psd(2 * np.pi / lam) / 5e-7, rtol=1e-15)
    assert line.get_label() == "erri-low"


@pytest.mark.parametrize("channels, ylabel, labels", [
    (["alignment"] * 2, "alignment PSD [m2/(rad/m)], railride", ["erri-high", "fra-5"]),
    (["level"] * 2, "level PSD [m2/(rad/m)], railride", ["erri-high", "fra-5"]),
    (["level", "cross-level"], "PSD [m2/(rad/m)], railride", ["erri-high (level)", "fra-5 (cross-level)"]),
], ids=["alignment", "level", "mixed"])
def test_the_plot_names_the_channel_of_its_spectra(channels, ylabel, labels):
    """``railride track show ... --channel alignment --plot``: the y label names the channel drawn (each curve's
    label, when the channels differ); the curves are those of the channel's spectra."""
    specs = [track_spectrum(n, channel=c) for n, c in zip(["erri-high", "fra-5"], channels)]
    ax = track_spectra_plot(specs)
    assert ax.get_ylabel() == ylabel and [ln.get_label() for ln in ax.get_lines()] == labels
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), specs[0].spatial_psd(2 * np.pi / line.get_xdata()), rtol=1e-15)


def test_a_table_integrates_its_interpolation_exactly_through_the_spectrum_method():
    """Spectrum.band_variance of a table is the exact integral of its log-log interpolation."""
    w = np.geomspace(0.01, 10.0, 40)
    table = TabulatedSpectrum(w, ORE_LOW.spatial_psd(w), name="ore-table")
    lo, hi = 2 * np.pi / 50.0, 2 * np.pi / 3.0
    assert table.band_variance(3.0, 50.0) == _table_band_variance(table, lo, hi) == band_variance(table, 3.0, 50.0)
