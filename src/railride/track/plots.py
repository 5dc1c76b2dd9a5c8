"""Views of track spectra and measured geometry: spectra against wavelength, a record's PSD against
library levels.

``railride.track.spectra.Spectrum.plot``, ``railride.track.geometry.ProfileAnalysis.plot`` and
``railride.track.geometry.TrackAnalysis.plot`` delegate here lazily; drawn in the journal style of :mod:`railride.plotting`.
"""

from __future__ import annotations

import numpy as np

from ..errors import invalid, shorten
from ..plotting import axes_or_new, journal_style
from .units import PSD_UNITS, convert_psd, psd_column

__all__ = ["LEVEL_COLOURS", "LEVEL_MARGIN", "PLAUSIBLE_RANGE", "level_colours", "track_spectra_plot", "profile_analysis_plot",
           "track_analysis_plot"]


def track_spectra_plot(spectra, ax=None, units="m2-per-rad", wavelengths=(0.5, 1000.0), convention=None):
    """Track spectra against wavelength, in the PSD unit the user chooses, log–log.

    Parameters
    ----------
    spectra : spectrum or sequence of spectra
        Spectra of :mod:`railride.track` (a library name gives its spectrum through
        :func:`railride.track.spectra.track_spectrum`: ``track_spectra_plot([track_spectrum(n) for n in names])``).
    ax : matplotlib Axes, optional
        Drawn into a new figure when omitted.
    units : str
        A PSD unit of :data:`railride.track.units.PSD_UNITS` or its short form.
    wavelengths : (float, float)
        Wavelength range drawn [m].
    convention : str, optional
        Convention of the drawn values; default ``railride`` per rad/m, ``one-sided`` per cycle/m.

    Returns
    -------
    matplotlib Axes
        The y label names the spectra's channel (``level``, ``alignment``, …); spectra of different channels
        name theirs in the legend.

    Examples
    --------
    >>> from railride.track import track_spectrum
    >>> ax = track_spectra_plot([track_spectrum("erri-low"), track_spectrum("fra-4")], units="mm2-per-cycle")
    >>> ax.get_ylabel()
    'level PSD [mm2/(cycle/m)], one-sided'
    >>> track_spectra_plot([track_spectrum("fra-5", channel="alignment")]).get_ylabel()
    'alignment PSD [m2/(rad/m)], railride'
    """
    items = [spectra] if (hasattr(spectra, "spatial_psd") or isinstance(spectra, str)) else list(spectra)
    for item in items:
        if not hasattr(item, "spatial_psd"):
            raise invalid("spectra", shorten(repr(item)), "", "track spectra (railride.track.track_spectrum(NAME) "
                          "gives the spectrum of a library name)")
    col = psd_column(units)
    conv = convention or ("railride" if PSD_UNITS[col][2] == "rad" else "one-sided")
    lam = np.geomspace(wavelengths[0], wavelengths[1], 800)
    w = 2 * np.pi / lam
    channels = [getattr(spec, "channel", None) or "level" for spec in items]
    one = len(set(channels)) == 1                  # the channel in the y label, else in each curve's label
    with journal_style():
        ax = axes_or_new(ax, (6.4, 4.2))
        for spec, channel in zip(items, channels):
            phi = np.asarray(spec.spatial_psd(w), dtype=float)
            y = convert_psd(phi, col, conv, inverse=True)
            name = getattr(spec, "name", "custom")
            ax.loglog(lam, np.where(phi > 0, y, np.nan), label=name if one else f"{name} ({channel})")
        ax.set_xlabel("wavelength [m]")
        ax.set_ylabel(f"{channels[0] + ' ' if one else ''}PSD [{PSD_UNITS[col][0]}], {conv}")
        ax.invert_xaxis()
        ax.legend(ncols=2)
    return ax


LEVEL_COLOURS = ("C1", "C2", "C3", "C4", "C5", "C6", "C8", "C9")
"""The colours of the levels drawn against a record (:func:`level_colours`; C0 shades the EN 13848 bands, C7's
grey is near the interval's)."""

PLAUSIBLE_RANGE = 1e6
"""Bins more than this factor below the record's median PSD (the leakage of the last bins) do not set the y
limits of :func:`profile_analysis_plot`."""

LEVEL_MARGIN = 1e-2
"""With levels drawn, bins below this fraction of the lowest level do not set the y limits either."""


def level_colours(names):
    """One colour per level name, :data:`LEVEL_COLOURS` in the order the names first appear: a figure whose panels
    draw different levels gives each level the colour of the figure's whole set (the panels list the levels in
    the library's order, :func:`railride.track.geometry.comparison_levels`).

    Parameters
    ----------
    names : iterable of str
        Level names (library names, and any other).

    Returns
    -------
    dict of str to str
        In the order of first appearance.

    Examples
    --------
    >>> level_colours(["erri-low", "fra-5", "erri-low", "fra-6"])
    {'erri-low': 'C1', 'fra-5': 'C2', 'fra-6': 'C3'}
    """
    order = list(dict.fromkeys(names))
    return {n: LEVEL_COLOURS[k % len(LEVEL_COLOURS)] for k, n in enumerate(order)}


def _y_limits(values, floor):
    """``(bottom, top)`` over the positive values at or above ``floor``, or None."""
    v = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in values])
    v = v[np.isfinite(v) & (v > 0) & (v >= floor)]
    return (float(v.min()) / 2.0, float(v.max()) * 2.0) if v.size else None


def profile_analysis_plot(analysis, ax=None, levels=None, colours=None, legend=True):
    """A measured record's spatial PSD with its chi-square interval against library levels.

    The EN 13848 wavelength bands are shaded, each a shade of its own named in the legend. Each library
    level has its colour (:func:`level_colours`); the y limits span the record's estimate, its interval and
    the levels, leaving out bins more than :data:`PLAUSIBLE_RANGE` below the estimate's median or, with
    levels drawn, below :data:`LEVEL_MARGIN` times the lowest level (the last bins' leakage).

    Parameters
    ----------
    analysis : railride.track.geometry.ProfileAnalysis
    ax : matplotlib Axes, optional
        Drawn into a new figure when omitted.
    levels : sequence of (str, spectrum), optional
        Levels drawn, each with its legend label (``ProfileAnalysis.plot``
        passes the library's ERRI low/high and FRA classes); default none.
    colours : dict of str to str, optional
        Colour of each level name; default :func:`level_colours` of the levels drawn.
    legend : bool
        Draw the legend (placed where it hides the fewest curves).

    Returns
    -------
    matplotlib Axes
    """
    levels = () if levels is None else levels
    colours = level_colours([name for name, _ in levels]) if colours is None else colours
    lam = 2 * np.pi / analysis.wavenumber
    with journal_style():
        ax = axes_or_new(ax, (6.4, 4.2))
        ax.fill_between(lam, analysis.lower, analysis.upper, color="0.8", lw=0,
                        label=f"{analysis.confidence:.0%} interval ({analysis.dof} dof)")
        channel = getattr(analysis, "channel", "level")
        what = analysis.profile.name if channel == "level" else f"{analysis.profile.name} {channel}"
        ax.loglog(lam, analysis.psd, color="k", lw=0.9, label=f"{what} (Welch)")
        drawn, lowest = [analysis.psd, analysis.lower, analysis.upper], np.inf
        for name, spec in levels:
            phi = np.asarray(spec.spatial_psd(analysis.wavenumber), dtype=float)
            ax.loglog(lam, np.where(phi > 0, phi, np.nan), lw=0.7, ls="--", color=colours.get(name), label=name)
            drawn.append(phi)
            lowest = min(lowest, float(np.min(phi[phi > 0]))) if np.any(phi > 0) else lowest
        psd = np.asarray(analysis.psd, dtype=float)
        positive = psd[np.isfinite(psd) & (psd > 0)]
        if positive.size:           # the estimate's leakage floor (the last bins) does not stretch the axis
            floor = max(float(np.median(positive)) / PLAUSIBLE_RANGE, lowest * LEVEL_MARGIN if levels else 0.0)
            limits = _y_limits(drawn, floor)
            if limits is not None:
                ax.set_ylim(*limits)
        for k, b in enumerate(analysis.bands):   # adjacent bands told apart by their shade, named in the legend
            ax.axvspan(b["wavelength_min"], b["wavelength_max"], color="C0", alpha=(0.05, 0.11, 0.17)[k % 3], lw=0,
                       label=f"EN 13848 {b['band']}: {b['wavelength_min']:g}–{b['wavelength_max']:g} m")
        ax.set_xlabel("wavelength [m]")
        ax.set_ylabel(f"{channel} PSD [m2/(rad/m)], railride convention")
        ax.invert_xaxis()
        if legend:
            ax.legend(ncols=2, fontsize=6, loc="best")
    return ax


def track_analysis_plot(analysis, fig=None):
    """Each channel of a four-channel record's analysis in its own panel, against that channel's library levels.

    Parameters
    ----------
    analysis : railride.track.geometry.TrackAnalysis
    fig : matplotlib Figure, optional
        Drawn into (cleared first); default a new figure, two panels a row.

    Returns
    -------
    matplotlib Figure
        Each library level has one colour in every panel (:func:`level_colours`); one legend below the
        panels names the levels, the interval and the bands.
    """
    from ..plotting import new_figure

    n = len(analysis.channels)
    rows, cols = (n + 1) // 2, min(n, 2)
    levels = {channel: a.level_spectra() for channel, a in analysis.channels.items()}
    colours = level_colours([name for drawn in levels.values() for name, _ in drawn])
    with journal_style():
        if fig is None:
            fig, axes = new_figure((6.4 * cols, 4.2 * rows + 0.6), rows, cols)
        else:
            fig.clear()
            axes = fig.subplots(rows, cols, squeeze=True)
        flat = list(np.ravel(axes))
        shown = {}
        for ax, (channel, a) in zip(flat, analysis.channels.items()):
            profile_analysis_plot(a, ax=ax, levels=levels[channel], colours=colours, legend=False)
            ax.set_title(channel)
            for handle, label in zip(*ax.get_legend_handles_labels()):
                if label.endswith("(Welch)"):
                    label = "the record (Welch)"
                shown.setdefault(label, handle)
        for ax in flat[n:]:
            ax.set_visible(False)
        others = [k for k in shown if k not in colours]          # the interval and the record, then the bands
        order = others[:2] + [k for k in colours if k in shown] + others[2:]
        fig.legend([shown[k] for k in order], order, loc="outside lower center", ncols=min(6, len(order)),
                   fontsize=7)
    return fig
