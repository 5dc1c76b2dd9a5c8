"""Measured track geometry: reading a level record, the spatial PSD of each channel, the nearest standard levels.

A record is a CSV file with a position column [m] and one vertical
irregularity column [mm or m]: ``x_m`` (or ``position_m``) and ``eta_mm`` /
``eta_m`` (``level_mm`` / ``level_m`` also), or any two columns with the unit
given by ``units``.  Bad records give one line each and nothing is computed:
a position that is not strictly increasing, a gap (a step more than 1 % away
from the median step: the PSD needs uniform sampling), NaN or infinite
values, mixed units (a header unit that disagrees with ``units``, or two
irregularity columns), and values outside :data:`PROFILE_LIMITS` (a step of
0.1 mm to 100 m, positions within ±10⁸ m, an irregularity within ±10 m).
No message quotes the file's content.  The file is read in blocks of
:data:`READ_CHUNK_ROWS` rows into arrays allocated once (a count of its lines
bounds the rows), so that reading holds the two numeric columns (16 bytes a
row) and one block, not the whole file as text.

The spatial PSD (:func:`analyze_profile`) is Welch's estimate in space:
segments of ``segment_length`` without overlap, each linearly detrended and
Hann-windowed (``scipy.signal.welch``).  ``scipy`` returns the one-sided PSD
per cycle/m ``P(n)``; railride's ``Φ(Ω) = P(Ω/2π)/2``
(docs/theory/psd-conventions.md).  With ``K`` independent segments, each
estimate has ``ν = 2K`` degrees of freedom and the ``1 − α`` confidence
interval ``[ν Φ̂ / χ²_ν(1 − α/2), ν Φ̂ / χ²_ν(α/2)]`` (Bendat & Piersol,
*Random Data*, 4th ed., §8.5.4).

The nearest standard level per wavelength band compares the record's band
variance ``(1/π) ∫_band Φ̂ dΩ`` with each library level's, on a log scale.
The bands are those of EN 13848-1 for the longitudinal level: D1 3–25 m,
D2 25–70 m, D3 70–150 m (:data:`EN13848_BANDS`).

A record of four channels (:class:`railride.track.channel_records.MeasuredTrack`, read by
:func:`railride.track.channel_records.read_track_record`) is analysed channel by channel
(:class:`TrackAnalysis`): each channel's estimate is compared with the library entries that have
that channel (:func:`railride.track.spectra.channels_of`), over the same bands
(docs/theory/track-channels.md §6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._validate import number
from ..errors import InputError, invalid, shorten
from ..io.inputs import MAX_TABLE_BYTES, check_input_file
from ..units import DIMENSIONLESS
from .spectra import CHANNEL_TEXT, CHANNELS, channels_of, track_spectrum
from .tables import TabulatedSpectrum, band_variance, psd_table_text

__all__ = [
    "EN13848_BANDS",
    "COMPARISON_LEVELS",
    "comparison_levels",
    "MeasuredProfile",
    "read_profile",
    "ProfileAnalysis",
    "TrackAnalysis",
    "analyze_profile",
]

EN13848_BANDS = {"D1": (3.0, 25.0), "D2": (25.0, 70.0), "D3": (70.0, 150.0)}
"""EN 13848-1 wavelength ranges of the longitudinal level [m]."""

COMPARISON_LEVELS = ("erri-low", "erri-high", "fra-1", "fra-2", "fra-3", "fra-4", "fra-5", "fra-6")
"""Library levels a measured PSD is drawn against and compared with (each channel: those of them that have
it, :func:`comparison_levels`)."""


def comparison_levels(channel="level"):
    """The names of :data:`COMPARISON_LEVELS` that the library has for a channel.

    Parameters
    ----------
    channel : {"level", "alignment", "cross-level", "gauge"}
        A channel of :data:`railride.track.spectra.CHANNELS`.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> comparison_levels("alignment"), comparison_levels("gauge")
    (('erri-low', 'erri-high', 'fra-5', 'fra-6'), ('fra-5', 'fra-6'))
    """
    channel = _channel(channel)
    return tuple(name for name in COMPARISON_LEVELS if channel in channels_of(name))


def _channel(value, field="channel"):
    if not isinstance(value, str) or value not in CHANNELS:
        raise invalid(field, repr(shorten(value)), "", "one of " + ", ".join(CHANNELS))
    return value

PROFILE_LIMITS = {"step": (1e-4, 100.0), "position": 1e8, "irregularity": 10.0}
"""Sanity limits of a record [m]: the sample step (0.1 mm to 100 m), the largest ``|x|`` and the largest
``|η|`` (a longitudinal level is millimetres to centimetres; 10 m is no level but an elevation)."""

READ_CHUNK_ROWS = 1 << 18
"""Rows parsed at a time by :func:`read_profile`."""

_POSITION = ("x_m", "position_m", "x", "position")
_LEVEL = {"eta_mm": "mm", "eta_m": "m", "level_mm": "mm", "level_m": "m", "z_mm": "mm", "z_m": "m"}
_GAP_TOL = 0.01


@dataclass(frozen=True)
class MeasuredProfile:
    """A measured irregularity record of one channel on a uniform grid.

    Parameters
    ----------
    x : ndarray
        Position [m], strictly increasing, uniform.
    eta : ndarray
        Irregularity [m].
    name : str
        Label (the file name).
    channel : {"level", "alignment", "cross-level", "gauge"}
        The channel it holds (:data:`railride.track.spectra.CHANNELS`); default ``"level"``, the longitudinal
        level :func:`read_profile` reads. :func:`analyze_profile` compares it with the library entries of that
        channel.

    Examples
    --------
    >>> p = MeasuredProfile(np.arange(20.0), np.zeros(20))
    >>> p.step, p.length, p.channel
    (1.0, 19.0, 'level')
    """

    x: np.ndarray
    eta: np.ndarray
    name: str = "profile"
    channel: str = "level"

    def __post_init__(self):
        x = np.asarray(self.x, dtype=float).ravel()
        eta = np.asarray(self.eta, dtype=float).ravel()
        _check_record(x, eta, self.name)
        _channel(self.channel, "profile channel")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "eta", eta)

    @property
    def step(self) -> float:
        """Mean sample spacing [m]."""
        return float((self.x[-1] - self.x[0]) / (self.x.size - 1))

    @property
    def length(self) -> float:
        """Record length ``x_last − x_first`` [m]."""
        return float(self.x[-1] - self.x[0])

    def iter_wheelset_inputs(self, positions, step, n, chunk=32768):
        """``η(x₀ + k·step + d_j − min d)`` for ``k < n``, in blocks (linear interpolation).

        The rearmost wheelset starts at the record's first position.

        Parameters
        ----------
        positions : array_like
            Wheelset positions ``d_j`` [m].
        step : float
            Distance per sample [m].
        n : int
            Samples.
        chunk : int
            Rows per block.

        Yields
        ------
        ndarray, shape (k, nw)
        """
        off = np.asarray(positions, dtype=float) - np.min(positions)
        need = (n - 1) * step + off.max()
        if need > self.length * (1 + 1e-12):
            raise InputError(f"the run needs {need:.6g} m of track (lead-in and record, plus the {off.max():g} m "
                             f"wheelset span) but the profile '{self.name}' is {self.length:.6g} m long: shorten "
                             f"--length or --settle, or give a longer record")
        for start in range(0, n, chunk):
            k = np.arange(start, min(n, start + chunk))
            xs = self.x[0] + k[:, None] * step + off[None, :]
            yield np.interp(xs, self.x, self.eta)

    def to_pandas(self):
        """:class:`pandas.DataFrame` with ``x_m`` and ``eta_m``."""
        import pandas as pd

        return pd.DataFrame({"x_m": self.x, "eta_m": self.eta})


def _check_record(x, eta, name):
    _check_columns(x, {"irregularity": eta}, f"profile '{name}'")


def _check_columns(x, values, where):
    """The checks of a record (module docstring): the positions, then each column of ``values`` (label → array
    [m]), in the order given; one line naming the first bad value, never the file's content."""
    for arr in values.values():
        if x.size != arr.size:
            raise InputError(f"{where}: {x.size} positions and {arr.size} values: allowed is as many of each")
    if x.size < 16:
        raise InputError(f"{where} has {x.size} samples: allowed is at least 16")
    for label, arr, limit in (("position", x, PROFILE_LIMITS["position"]),
                              *((label, arr, PROFILE_LIMITS["irregularity"]) for label, arr in values.items())):
        bad = ~np.isfinite(arr)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(f"{where}: {label} at row {i + 1} is {arr[i]}: allowed are finite numbers "
                             "(no NaN, no empty cells)")
        big = (arr > limit) | (arr < -limit)
        if big.any():
            i = int(np.flatnonzero(big)[0])
            raise InputError(f"{where}: {label} at row {i + 1} is {arr[i]:.6g} m: allowed is |{label}| <= {limit:g} m"
                             + (" (a longitudinal level, not an elevation)" if label == "irregularity" else ""))
    lo, hi = PROFILE_LIMITS["step"]
    mean_step = (x[-1] - x[0]) / (x.size - 1)
    if not lo <= mean_step <= hi:
        raise InputError(f"{where}: the sample step is {mean_step:.6g} m: allowed is {lo:g}..{hi:g} m")
    dx = np.diff(x)
    if np.any(dx <= 0):
        i = int(np.flatnonzero(dx <= 0)[0])
        raise InputError(f"{where}: position {x[i + 1]:g} m at row {i + 2} follows {x[i]:g} m: allowed is a "
                         "strictly increasing position")
    med = float(np.median(dx, overwrite_input=True))    # reorders dx: it is taken again below
    del dx
    dx = np.diff(x)
    dx -= med                                   # in place: a record of 10^7 rows holds one step array
    np.abs(dx, out=dx)
    off = dx > _GAP_TOL * med
    if off.any():
        i = int(np.flatnonzero(off)[0])
        step = float(x[i + 1] - x[i])
        raise InputError(f"{where}: a step of {step:.6g} m after {x[i]:g} m (row {i + 1}) against the median "
                         f"{med:.6g} m: allowed is uniform sampling within 1 % (fill or split the record at gaps)")


def read_profile(path, units=None, position_column=None, value_column=None):
    """Read a longitudinal level record (module docstring).

    Parameters
    ----------
    path : str or Path
        CSV file.
    units : {"mm", "m"}, optional
        Unit of the irregularity column; required when its name does not say it.
    position_column, value_column : str, optional
        Column names; default ``x_m``/``position_m`` and the one ``eta_*``/``level_*``/``z_*`` column.

    Returns
    -------
    MeasuredProfile
        Irregularity in metres.
    """
    p = Path(path)
    where = f"profile '{shorten(p)}'"
    if units is not None and units not in ("mm", "m"):
        raise invalid("units", repr(units), "", "'mm' or 'm'")
    check_input_file(p, "profile", MAX_TABLE_BYTES)
    cols = _header_columns(p, where)
    pos = position_column or next((c for c in _POSITION if c in cols), None)
    if pos is None or pos not in cols:
        raise InputError(f"{where}: its header names no position column: allowed are {', '.join(_POSITION)} "
                         "(metres) or --position-column")
    if value_column is not None:
        if value_column not in cols:
            raise InputError(f"{where}: column {shorten(repr(value_column))} (--column) is not in its header")
        level = [value_column]
    else:
        level = [c for c in cols if c in _LEVEL]
        if not level:
            others = [c for c in cols if c != pos]
            level = others if len(others) == 1 else []
    if len(level) != 1 or level[0] == pos:
        found = f"{len(level)} irregularity columns" if len(level) > 1 else "no irregularity column"
        raise InputError(f"{where}: {found}: allowed is one of {', '.join(_LEVEL)} (mixed units are refused), "
                         "or --column")
    col = level[0]
    header_unit = _LEVEL.get(col)
    if header_unit and units and header_unit != units:
        raise InputError(f"{where}: column {col!r} is in {header_unit} but units = {units!r}: mixed units "
                         "are refused, allowed is one unit")
    unit = header_unit or units
    if unit is None:
        raise InputError(f"{where}: the unit of its irregularity column is not stated: name it <name>_mm or "
                         "<name>_m, or give --units mm|m")
    x, eta = _read_columns(p, len(cols), [(cols.index(pos), "position"), (cols.index(col), "irregularity")], where)
    if unit == "mm":
        eta *= 1e-3
    return MeasuredProfile(x, eta, shorten(p.name))


def _header_columns(p, where):
    """The stripped column names of a record's header row (comment lines ``#`` skipped); one line if unreadable."""
    import pandas as pd

    read_errors = (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError)
    try:
        return [str(c).strip() for c in pd.read_csv(p, comment="#", nrows=0).columns]
    except FileNotFoundError:
        raise InputError(f"{where} does not exist") from None
    except pd.errors.EmptyDataError:
        raise InputError(f"{where} is empty: allowed is a CSV file with a header row (x_m and the channels' "
                         "columns) and data rows") from None
    except read_errors as exc:
        raise InputError(f"{where} cannot be read as CSV ({type(exc).__name__})") from None


def _read_columns(p, ncols, wanted, where):
    """The columns ``wanted`` (``[(index, label)]``) of a record as float arrays, read in blocks of
    :data:`READ_CHUNK_ROWS` rows into arrays allocated once (a count of the file's lines bounds the rows)."""
    import pandas as pd

    read_errors = (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError)
    capacity = _count_lines(p)                 # an upper bound of the data rows: the arrays are allocated once
    out, rows = [np.empty(capacity) for _ in wanted], 0
    indices = [i for i, _ in wanted]

    def blocks(dtype):
        return pd.read_csv(p, comment="#", header=0, names=list(range(ncols)), usecols=indices,
                           dtype=dtype, chunksize=READ_CHUNK_ROWS)

    try:
        with blocks(float) as reader:
            for block in reader:
                k = len(block)
                for arr, i in zip(out, indices):
                    arr[rows:rows + k] = block[i].to_numpy(dtype=float)
                rows += k
    except (ValueError, TypeError, OverflowError):
        del out
        with blocks(str) as reader:
            _raise_first_text_cell(reader, wanted, where)
        raise InputError(f"{where} holds a value that is not a number: allowed are plain numbers") from None
    except pd.errors.ParserError as exc:
        raise InputError(f"{where} cannot be read as CSV ({shorten(str(exc).splitlines()[0])})") from None
    except read_errors as exc:
        raise InputError(f"{where} cannot be read as CSV ({type(exc).__name__})") from None
    if not rows:
        raise InputError(f"{where} has no data rows")
    return [arr[:rows] for arr in out]


def _count_lines(path, block=1 << 20):
    """Number of line ends in a file, plus one (read in 1 MiB blocks)."""
    count = 1
    with open(path, "rb") as f:
        while chunk := f.read(block):
            count += chunk.count(b"\n") + chunk.count(b"\r") - chunk.count(b"\r\n")
    return count


def _raise_first_text_cell(blocks, wanted, where):
    """Find the first cell that is not a number (the slow path, after the fast read failed) and say where."""
    import pandas as pd

    rows = 0
    for block in blocks:
        for j, label in wanted:
            values = block[j]
            num = pd.to_numeric(values, errors="coerce").to_numpy(dtype=float)
            for i in np.flatnonzero(np.isnan(num)):
                cell = values.iat[int(i)]
                if isinstance(cell, str) and cell.strip().lower() not in ("nan", "+nan", "-nan", ""):
                    raise InputError(f"{where}: {label} at row {rows + int(i) + 1} is not a number; units inside "
                                     "cells are refused (mixed units), allowed are plain numbers")
        rows += len(block)


@dataclass(frozen=True)
class ProfileAnalysis:
    """The spatial PSD of a measured record of one channel and its comparison with the library.

    Attributes
    ----------
    profile : MeasuredProfile
    wavenumber : ndarray
        Ω [rad/m] (the zero line dropped).
    psd, lower, upper : ndarray
        Φ̂ and its confidence bounds [m²/(rad/m)], railride's convention.
    dof : int
        Degrees of freedom ``2K`` of each estimate.
    confidence : float
    segment_length : float
        Welch segment [m].
    bands : list of dict
        Per EN 13848 band: ``band``, ``wavelength_min``, ``wavelength_max``, ``sigma_mm`` (record),
        ``nearest`` (library name), ``ratio`` (record σ / level σ), ``levels`` (name → level σ [mm]);
        ``nearest`` and ``ratio`` are None where the estimate has no power in the band.
    readings : dict
        Library level name → its reading (``"paper"`` or ``"one-sided"``, :data:`~railride.track.spectra.READINGS`).
    channel : str
        The channel analysed (:data:`~railride.track.spectra.CHANNELS`); the library levels compared are
        that channel's.
    """

    profile: MeasuredProfile
    wavenumber: np.ndarray
    psd: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    dof: int
    confidence: float
    segment_length: float
    bands: list
    readings: dict = None
    channel: str = "level"

    def spectrum(self, outside="error"):
        """The estimate as a :class:`~railride.track.tables.TabulatedSpectrum` (of this channel).

        Parameters
        ----------
        outside : {"error", "zero"}
        """
        return TabulatedSpectrum(self.wavenumber, self.psd, f"{self.profile.name} (measured)", outside,
                                 channel=self.channel)

    def table_text(self):
        """The estimate as a PSD table (readable by :func:`~railride.track.tables.read_psd_table`); a channel
        other than the level is stated in its header (``# channel = ...``)."""
        from .tables import TABLE_PSD_LIMITS

        return psd_table_text(self.wavenumber, np.maximum(self.psd, TABLE_PSD_LIMITS[0]),
                              extra={"ci_lower_m2_per_rad_per_m": self.lower,
                                     "ci_upper_m2_per_rad_per_m": self.upper},
                              comment=f"Welch PSD of {self.profile.name}: {self.dof} dof, "
                                      f"{self.confidence:.0%} chi-square interval (ci_ columns)",
                              channel=None if self.channel == "level" else self.channel)

    def to_pandas(self):
        """:class:`pandas.DataFrame`: wavenumber, wavelength, PSD and bounds."""
        import pandas as pd

        return pd.DataFrame({"wavenumber_rad_per_m": self.wavenumber, "wavelength_m": 2 * np.pi / self.wavenumber,
                             "psd_m2_per_rad_per_m": self.psd, "ci_lower": self.lower, "ci_upper": self.upper})

    def to_dict(self):
        """Summary: the record, the estimate's settings and the band comparison (``channel`` when it is not the
        level: a level record's summary is as it was before channels existed)."""
        return {"profile": self.profile.name, "length_m": self.profile.length, "step_m": self.profile.step,
                "segment_length_m": self.segment_length, "dof": self.dof, "confidence": self.confidence,
                "convention": "railride: sigma^2 = (1/pi) int Phi dOmega, Phi in m2/(rad/m)",
                **({} if self.channel == "level" else {"channel": self.channel}),
                "level_readings": dict(self.readings or {}), "bands": self.bands,
                "units": {"dof": DIMENSIONLESS, "confidence": DIMENSIONLESS, "ratio": DIMENSIONLESS, "levels": "mm"}}

    def band_rows(self):
        """The table ``railride track analyze`` prints: per EN 13848 band its range, σ and the nearest level."""
        return [{"band": b["band"], "wavelength_m": f"{b['wavelength_min']:g}-{b['wavelength_max']:g}",
                 "sigma_mm": b["sigma_mm"], "nearest": b["nearest"], "ratio": b["ratio"], "covered": b["covered"]}
                for b in self.bands]

    def tables(self):
        """The tables printed, as ``[(title, rows)]``: one, untitled (``band_rows``)."""
        return [("", self.band_rows())]

    def summary_lines(self):
        """The lines printed under that table: the estimate's settings and the readings of the levels compared."""
        p = self.profile
        readings = ", ".join(f"{n} {r}" for n, r in (self.readings or {}).items())
        what = p.name if self.channel == "level" else f"{p.name} ({self.channel})"
        return [f"\n{what}: {p.length:.6g} m at {p.step:.4g} m; Welch {self.segment_length:g} m segments, linear "
                f"detrend, Hann, no overlap: {self.dof} dof, {self.confidence:.0%} chi-square interval; sigma over "
                "each EN 13848 band; nearest = library level (ERRI, FRA) with the closest band sigma; covered = False "
                "where the record or segment is too short for the band",
                f"levels compared, with their readings (railride track show --help): {readings}"]

    def level_spectra(self, levels=None):
        """``[(name, spectrum)]`` of library levels in this channel (what ``plot`` draws).

        Parameters
        ----------
        levels : sequence of str, optional
            Library names; default the levels compared (``readings``).
        """
        names = list(self.readings or {}) if levels is None else list(levels)
        return [(name, track_spectrum(name, channel=self.channel)) for name in names]

    def plot(self, ax=None, levels=None):
        """Plot the estimate with its interval against library levels; returns the axes.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
        levels : sequence of str, optional
            Library names to draw (in this channel); default the levels compared.
        """
        from .plots import profile_analysis_plot

        return profile_analysis_plot(self, ax=ax, levels=self.level_spectra(levels))


@dataclass(frozen=True)
class TrackAnalysis:
    """The spatial PSD of each channel of a four-channel record, each compared with its channel's library levels.

    Attributes
    ----------
    record : railride.track.channel_records.MeasuredTrack
        The record analysed.
    channels : dict
        Channel → its :class:`ProfileAnalysis`, in :data:`~railride.track.spectra.CHANNELS` order; every channel
        with the same segments, degrees of freedom and bands.
    """

    record: object
    channels: dict

    def analysis(self, channel):
        """One channel's :class:`ProfileAnalysis`.

        Parameters
        ----------
        channel : str
            A channel of the record.
        """
        if channel not in self.channels:
            raise invalid("channel", repr(shorten(channel)), "", "a channel of the record: " + ", ".join(self.channels))
        return self.channels[channel]

    @property
    def _first(self):
        return next(iter(self.channels.values()))

    def band_rows(self):
        """All channels' band rows in one table, each with its ``channel`` first (what ``--csv`` writes)."""
        return [{"channel": ch, **row} for ch, a in self.channels.items() for row in a.band_rows()]

    def tables(self):
        """The tables printed, as ``[(title, rows)]``: one per channel, titled with its definition (a blank line
        before each but the first)."""
        return [(f"{'' if i == 0 else chr(10)}{ch}: {CHANNEL_TEXT[ch]}", a.band_rows())
                for i, (ch, a) in enumerate(self.channels.items())]

    def table_text(self, channel=None):
        """One channel's estimate as a PSD table (a table holds one channel).

        Parameters
        ----------
        channel : str
            A channel of the record; required.
        """
        if channel is None:
            raise invalid("channel", "missing", "", "a channel for a PSD table, which holds one: "
                          + ", ".join(self.channels) + " (railride track analyze --channel)")
        return self.analysis(channel).table_text()

    def to_dict(self):
        """Summary: the record, the estimate's settings, and per channel its definition, the levels compared
        and the band comparison."""
        a, r = self._first, self.record
        return {"profile": r.name, "length_m": r.length, "step_m": r.step, "columns": list(r.columns),
                "segment_length_m": a.segment_length, "dof": a.dof, "confidence": a.confidence,
                "convention": "railride: sigma^2 = (1/pi) int Phi dOmega, Phi in m2/(rad/m)",
                "channels": {ch: {"definition": CHANNEL_TEXT[ch], "level_readings": dict(x.readings or {}),
                                  "bands": x.bands} for ch, x in self.channels.items()},
                "units": {"dof": DIMENSIONLESS, "confidence": DIMENSIONLESS, "ratio": DIMENSIONLESS, "levels": "mm"}}

    def summary_lines(self):
        """The lines printed under the tables: the record, the estimate's settings, the levels compared."""
        a, r = self._first, self.record
        read = f"columns {', '.join(r.columns)}" if r.columns else "channels given"
        lines = [f"\n{r.name}: {r.length:.6g} m at {r.step:.4g} m, {len(self.channels)} channels ({read}); Welch "
                 f"{a.segment_length:g} m segments, linear detrend, Hann, no overlap: {a.dof} dof, "
                 f"{a.confidence:.0%} chi-square interval; sigma over each EN 13848 band; nearest = the library "
                 "level (ERRI, FRA) of that channel with the closest band sigma; covered = False where the record or "
                 "segment is too short for the band; the channels are analysed independently",
                 "levels compared, with their readings (railride track show --help):"]
        for ch, x in self.channels.items():
            lines.append(f"  {ch}: " + ", ".join(f"{n} {rd}" for n, rd in (x.readings or {}).items()))
        return lines

    def plot(self, fig=None):
        """Plot each channel's estimate against its library levels, one panel a channel; returns the figure.

        Parameters
        ----------
        fig : matplotlib.figure.Figure, optional
            Drawn into (its axes replaced); default a new figure.
        """
        from .plots import track_analysis_plot

        return track_analysis_plot(self, fig=fig)


def analyze_profile(profile, segment_length=None, confidence=0.95, levels=None, bands=None, channel=None):
    """Spatial PSD of a measured record with its chi-square interval, and the nearest levels per band.

    A record of one channel (:class:`MeasuredProfile`) gives its :class:`ProfileAnalysis`; a four-channel
    record (:class:`railride.track.channel_records.MeasuredTrack`) gives a :class:`TrackAnalysis` of every
    channel it holds, or with ``channel`` the :class:`ProfileAnalysis` of that one. Each channel is compared
    with the library levels that have it.

    Parameters
    ----------
    profile : MeasuredProfile or MeasuredTrack
    segment_length : float, optional
        Welch segment [m]; default the record length / 8 (at least 16 samples).
    confidence : float
        Confidence level of the interval, ``0 < confidence < 1``.
    levels : sequence of str, optional
        Library levels to compare with (``NAME:paper`` for the other reading); default
        :func:`comparison_levels` of the channel. For one channel every name must have it; for a
        four-channel record each channel takes the names that have it (at least one).
    bands : dict, optional
        Name → (λ_min, λ_max) [m]; default :data:`EN13848_BANDS`, for every channel.
    channel : str, optional
        The channel to analyse (:data:`~railride.track.spectra.CHANNELS`): for a four-channel record one of
        its channels; for a :class:`MeasuredProfile` it must be the profile's own (its ``channel``).

    Returns
    -------
    ProfileAnalysis or TrackAnalysis

    Examples
    --------
    >>> from railride.timedomain.profile import synthesize_profile
    >>> s = synthesize_profile("erri-low", 8000.0, 0.25, seed=2)
    >>> a = analyze_profile(MeasuredProfile(s.x, s.eta), segment_length=500.0)
    >>> a.dof, a.bands[0]["band"]
    (32, 'D1')
    """
    if hasattr(profile, "channels"):                        # a four-channel record
        have = tuple(profile.channels)
        if channel is not None:
            if _channel(channel) not in have:
                raise invalid("channel", repr(channel), "", f"a channel of the record '{profile.name}': "
                              + ", ".join(have))
            return analyze_profile(profile.channel(channel), segment_length, confidence, levels, bands)
        per = {}
        for ch in have:
            names = comparison_levels(ch) if levels is None else tuple(n for n in levels if ch in channels_of(n))
            if not names:
                raise invalid("levels", repr(tuple(levels)), "", f"at least one library name with the {ch} channel "
                              f"(the record has it): e.g. " + ", ".join(comparison_levels(ch)))
            per[ch] = analyze_profile(profile.channel(ch), segment_length, confidence, names, bands)
        return TrackAnalysis(profile, per)
    own = getattr(profile, "channel", "level")
    if channel is not None and _channel(channel) != own:
        raise invalid("channel", repr(channel), "", f"the channel of the record '{profile.name}', {own!r} (a record of "
                      "one channel; a four-channel record is read by railride.track.read_track)")
    names = comparison_levels(own) if levels is None else tuple(levels)
    for name in names:
        if own not in channels_of(name):
            raise invalid("levels", repr(shorten(name)), "", f"a library name with the {own} channel: "
                          + ", ".join(comparison_levels(own)))
    return _analyze_one(profile, own, segment_length, confidence, names, bands)


def _analyze_one(profile, channel, segment_length, confidence, levels, bands):
    from scipy import signal, stats

    if not 0 < float(confidence) < 1:
        raise invalid("confidence", confidence, "", "0 < confidence < 1")
    h = profile.step
    if segment_length is None:
        seg = profile.length / 8
    else:
        seg = number(segment_length, "segment", "m", low=16 * h * (1 - 1e-9), high=profile.x.size * h * (1 + 1e-9),
                     from_text=True)
    nper = int(round(seg / h))
    if nper < 16 or nper > profile.x.size:
        raise invalid("segment", f"{seg:.6g}", "m", f"{16 * h:.4g}..{profile.x.size * h:.6g} m (16 samples to the "
                      "record length)")
    k = profile.x.size // nper
    # Welch's mean of the K segments' periodograms, one segment at a time (scipy.signal.welch on each), so
    # that a long record needs one segment's work arrays, not the record's.
    pxx = 0.0
    for i in range(k):
        n, p = signal.welch(profile.eta[i * nper:(i + 1) * nper], fs=1.0 / h, window="hann", nperseg=nper,
                            noverlap=0, detrend="linear")
        pxx = pxx + p
    n, pxx = n[1:], pxx[1:] / k
    w, phi = 2 * np.pi * n, pxx / 2.0
    dof = 2 * k
    alpha = 1 - float(confidence)
    lower = dof * phi / stats.chi2.ppf(1 - alpha / 2, dof)
    upper = dof * phi / stats.chi2.ppf(alpha / 2, dof)
    est = TabulatedSpectrum(w, np.maximum(phi, np.finfo(float).tiny), profile.name, "zero")
    rows = []
    specs = {name: track_spectrum(name, channel=channel) for name in levels}
    for band, (lmin, lmax) in (bands or EN13848_BANDS).items():
        covered = lmin >= 2 * np.pi / w[-1] and lmax <= 2 * np.pi / w[0]
        sig = math.sqrt(band_variance(est, lmin, lmax)) * 1e3
        lv = {name: math.sqrt(band_variance(spec, lmin, lmax)) * 1e3 for name, spec in specs.items()}
        nearest = min(lv, key=lambda m: abs(math.log(sig / lv[m]))) if sig > 0 else None
        rows.append({"band": band, "wavelength_min": lmin, "wavelength_max": lmax, "sigma_mm": sig,
                     "covered": bool(covered), "nearest": nearest,
                     "ratio": sig / lv[nearest] if nearest else None, "levels": lv})
    return ProfileAnalysis(profile, w, phi, lower, upper, dof, float(confidence), nper * h, rows,
                           {name: spec.reading for name, spec in specs.items()}, channel)
