"""Acceleration records from files, checked, and their comfort analysis.

:func:`read_record` reads a CSV or Parquet file and refuses, with one line
naming the column, the value, the unit and what is allowed, anything the
analysis cannot use: a missing column, non-numeric cells, NaN gaps, a time
column that decreases or is not uniform, a record too short for the
methods, a sampling rate too low for analysis up to 30 Hz, and values that
look like g rather than m/s² (unless the units are given).

:func:`analyze_record` evaluates every column of a record by the three
methods of the project: Sperling Wz (RQ and RC, :mod:`railride.comfort.sperling_records`;
vertical columns only, as the weightings of :mod:`railride.comfort.sperling` are
the vertical ones), ISO 2631-1:1997 (a_w with Wk for z and Wd for x and y,
VDV, MTVV, crest factor and the basic-method rule) and EN 12299:2009
(Cc(t); N_MV when one column each of x, y and z is given, otherwise the
parts ``6 a_P95``, the vertical part for z). The mean of each column is
removed first (every weighting used has a high-pass or, for Wz, a band
starting at 0.5 Hz, so this only matters to the start of the IIR
realisation and to the unit check).
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field

import numpy as np

from ._validate import number, positive
from .comfort import en12299_2009, iso2631_1997
from .comfort.indices import INDICES, WZ_FORMS
from .comfort.iso8041 import REALISATIONS, apply_weighting
from .comfort.sperling_records import (
    WZ_SEGMENT_S,
    minimum_duration_s,
    minimum_fs_hz,
    sperling_wz_summary,
)
from .errors import InputError, invalid
from .io.tables import read_table
from .units import DIMENSIONLESS

__all__ = [
    "G_STANDARD",
    "UNITS",
    "PLAUSIBLE_PEAK_M_S2",
    "QUIET_RMS_M_S2",
    "QUIET_PEAK_M_S2",
    "unit_notes",
    "TIME_TOLERANCE",
    "Record",
    "read_record",
    "record_from_arrays",
    "ChannelAnalysis",
    "RecordAnalysis",
    "analyze_record",
]

G_STANDARD = 9.80665
"""Standard acceleration of gravity [m/s²] (conversion of records in g)."""

UNITS = ("auto", "m/s2", "g")
"""Accepted unit settings: check for g-like values, trust m/s², or convert from g."""

PLAUSIBLE_PEAK_M_S2 = 1000.0
"""Largest acceleration ``units="auto"`` accepts [m/s²] (about 100 g).  Carbody and
floor accelerations stay below about 10 m/s²; values far above are another
unit (mm/s², raw counts) or another place (an axle box), and are refused with a
unit hint unless ``units="m/s2"`` is given."""

QUIET_RMS_M_S2 = 0.001
"""Below this r.m.s. [m/s²] (mean removed), with a peak below :data:`QUIET_PEAK_M_S2`, a column read as m/s²
looks like g (:func:`unit_notes`): no running carbody floor is this still."""

QUIET_PEAK_M_S2 = 0.01
"""Peak [m/s²] (mean removed) below which a column of r.m.s. below :data:`QUIET_RMS_M_S2` looks like g."""

_TIME_NAMES = ("t", "time", "time_s", "t_s", "timestamp")
_DIRECTION_PREFIX = {"ax": "x", "ay": "y", "az": "z"}


@dataclass(frozen=True)
class Record:
    """Uniformly sampled acceleration channels in m/s².

    Attributes
    ----------
    fs_hz : float
        Sampling rate [Hz].
    channels : dict of str to ndarray
        Column name to acceleration [m/s²].
    directions : dict of str to str
        Column name to ``"x"``, ``"y"`` or ``"z"``.
    source : str
        File name or description.
    reading : str
        How the file was read, where it differs from a plain CSV file with a time column
        in seconds (``"';' separator, decimal comma, 3 '#' lines skipped"``); "" otherwise.
    """

    fs_hz: float
    channels: dict = field(repr=False)
    directions: dict
    source: str = ""
    reading: str = ""

    @property
    def n_samples(self):
        return int(next(iter(self.channels.values())).size)

    @property
    def duration_s(self):
        """Record length ``n / fs`` [s]."""
        return self.n_samples / self.fs_hz


def _direction_of(name):
    key = name.lower()
    for prefix, d in _DIRECTION_PREFIX.items():
        if key == prefix or key.startswith(prefix + "_"):
            return d
    return None


def _check_units(name, x, units):
    if units == "g":
        return x * G_STANDARD
    if units == "m/s2":
        return x
    peak = float(np.max(np.abs(x)))
    if peak > PLAUSIBLE_PEAK_M_S2:
        raise InputError(f"column {name}: values reach {peak:.3g}, more than {PLAUSIBLE_PEAK_M_S2:g} m/s^2 "
                         f"({PLAUSIBLE_PEAK_M_S2 / G_STANDARD:.0f} g), which is no vehicle-body vibration: check the "
                         f"units (mm/s^2? divide by 1000), or pass --units m/s2 to keep the values")
    mean = float(np.mean(x))
    dyn = float(np.std(x))
    if 0.9 <= abs(mean) <= 1.1 and dyn < 0.5:
        raise InputError(f"column {name}: mean {mean:.4g} with spread {dyn:.3g} looks like g (1 g of gravity), not "
                         f"m/s^2: pass --units g to convert, or --units m/s2 to keep the values")
    return x


def unit_notes(record, units="auto"):
    """Notes on columns whose level is implausible for a carbody floor (a hint to check the units, not a refusal).

    A column whose r.m.s. (mean removed) is above 1 g (:data:`G_STANDARD`) is no carbody floor's vibration
    (mm/s² read as m/s²?); one read as m/s² (``units`` ``"auto"`` or ``"m/s2"``) with an r.m.s. below
    :data:`QUIET_RMS_M_S2` and a peak below :data:`QUIET_PEAK_M_S2` looks like g.

    Parameters
    ----------
    record : Record
        The record, in m/s² (:func:`read_record`).
    units : {"auto", "m/s2", "g"}
        How the record was read (a column read in g is not said to look like g).

    Returns
    -------
    list of str
        One line per implausible column, each naming it, its level and ``--units``.

    Examples
    --------
    >>> rec = record_from_arrays({"az": 300 * np.sin(np.arange(1000) / 7)}, 500.0)
    >>> unit_notes(rec)[0][:60]
    'column az: r.m.s. 212 m/s^2 is above 1 g (9.81 m/s^2), impla'
    """
    out = []
    for name, x in record.channels.items():
        dev = np.asarray(x, dtype=float) - float(np.mean(x))
        rms, peak = float(np.sqrt(np.mean(dev ** 2))), float(np.max(np.abs(dev)))
        if rms > G_STANDARD:
            out.append(f"column {name}: r.m.s. {rms:.3g} m/s^2 is above 1 g ({G_STANDARD:.3g} m/s^2), implausible "
                       f"for a carbody floor: check --units (mm/s^2 read as m/s^2? divide by 1000)")
        elif units != "g" and rms < QUIET_RMS_M_S2 and peak < QUIET_PEAK_M_S2:
            out.append(f"column {name}: r.m.s. {rms:.3g} m/s^2 with a peak of {peak:.3g} m/s^2 (below "
                       f"{QUIET_RMS_M_S2:g} and {QUIET_PEAK_M_S2:g} m/s^2) looks like g: check --units "
                       f"(--units g converts)")
    return out


def record_from_arrays(channels, fs_hz, directions=None, units="m/s2", source="arrays"):
    """A checked :class:`Record` from arrays (simulated runs, tests).

    Parameters
    ----------
    channels : mapping of str to array_like
        Column name to acceleration, equal lengths.
    fs_hz : float
        Sampling rate [Hz]; must exceed 60 Hz.
    directions : mapping of str to str, optional
        Column to ``"x"``/``"y"``/``"z"``; default from the names
        (``ax``, ``ay``, ``az``, ``az_M``, …).
    units : {"auto", "m/s2", "g"}
        ``"auto"`` refuses values that look like g (mean 1 ± 0.1 with
        little spread) or exceed :data:`PLAUSIBLE_PEAK_M_S2`, with a unit hint.
    source : str
        Where the record came from (kept in the results).

    Returns
    -------
    Record

    Examples
    --------
    >>> import numpy as np
    >>> rec = record_from_arrays({"az_M": np.zeros(1000)}, 100.0)
    >>> rec.directions, rec.duration_s
    ({'az_M': 'z'}, 10.0)
    """
    fs = positive("sampling rate", fs_hz, "Hz")
    if fs <= minimum_fs_hz():
        raise invalid("sampling rate", f"{fs:.6g}", "Hz",
                      f"> {minimum_fs_hz():g} Hz: analysis up to 30 Hz needs a Nyquist frequency above 30 Hz")
    if units not in UNITS:
        raise invalid("units", repr(units), "", "'auto', 'm/s2' or 'g'")
    if not channels:
        raise invalid("columns", "none", "", "at least one acceleration column")
    directions = dict(directions or {})
    out, dirs, lengths = {}, {}, set()
    for name, values in channels.items():
        x = np.asarray(values, dtype=float)
        if x.ndim != 1:
            raise invalid(f"column {name}", f"shape {x.shape}", "", "a 1-D series")
        if x.size < 2:
            raise invalid(f"column {name}", f"{x.size} sample(s)", "", "at least 2 samples")
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise InputError(f"column {name} has {bad.size} non-finite value(s) (NaN or inf), the first at row "
                             f"{bad[0] + 1}: fill or cut the gap (the analysis needs a gap-free, uniformly sampled "
                             f"record of finite values)")
        d = directions.get(name) or _direction_of(name)
        if d is None:
            raise invalid(f"direction of column {name}", "unknown", "",
                          "x, y or z: pass --direction (names ax, ay, az, az_* are recognised)")
        d = str(d).lower()
        if d not in ("x", "y", "z"):
            raise invalid(f"direction of column {name}", repr(d), "", "'x', 'y' or 'z'")
        out[name] = _check_units(name, x, units)
        dirs[name] = d
        lengths.add(x.size)
    if len(lengths) != 1:
        raise invalid("columns", f"lengths {sorted(lengths)}", "samples", "columns of equal length")
    return Record(fs_hz=fs, channels=out, directions=dirs, source=str(source))


TIME_TOLERANCE = 0.01
"""Largest deviation of a time step from the mean step, as a fraction of it (1 %); time stamps
may deviate by their resolution more (a 512 Hz record stamped in whole milliseconds)."""


def _fs_from_time(column, name):
    """The sampling rate [Hz] of a :class:`~railride.io.tables.TimeColumn`, checked increasing and uniform."""
    t = column.seconds
    if t.size < 2:
        raise invalid(f"time column {name}", f"{t.size} sample(s)", "", "at least 2 samples")
    dt = np.diff(t)
    down = np.flatnonzero(dt <= 0)
    unit = f"s ({column.kind} from the first)" if column.stamps else "s"
    if down.size:
        i = int(down[0])
        word = "repeats" if dt[i] == 0 else "decreases"
        coarse = (f" (stamps of resolution {column.resolution_s:g} s cannot resolve the sampling: pass --fs)"
                  if column.stamps and dt[i] == 0 and column.resolution_s > 0 else "")
        raise InputError(f"time column {name} {word} at row {i + 2}: {t[i + 1]:.9g} {unit} after {t[i]:.9g} s; "
                         f"allowed is strictly increasing time{coarse}")
    step = (t[-1] - t[0]) / (t.size - 1)
    slack = column.resolution_s if column.stamps else 0.0
    worst = int(np.argmax(np.abs(dt - step)))
    if abs(dt[worst] - step) > TIME_TOLERANCE * step + slack:
        plus = f" plus the stamps' resolution {slack:g} s" if slack else ""
        raise InputError(f"time column {name} is not uniform: step {dt[worst]:.6g} s at row {worst + 2} against a "
                         f"mean step of {step:.6g} s; allowed is a uniform step within {TIME_TOLERANCE:.0%}{plus} "
                         f"(resample first, or pass --fs)")
    return 1.0 / step


def read_record(path, columns=None, directions=None, time_column=None, fs_hz=None, units="auto", sep=None,
                decimal=None, comment="#"):
    """Read acceleration columns from a CSV or Parquet file, with checks.

    Parameters
    ----------
    path : str
        ``*.csv`` (header row; ``,``, ``;`` or tab separated, decimal point or comma,
        ``#`` lines above the header skipped: :func:`railride.io.tables.sniff_csv`) or
        ``*.parquet``.
    columns : sequence of str, optional
        Acceleration columns [m/s², or g with ``units="g"``]. Default: ``az``
        if present, else every ``ax``/``ay``/``az``/``az_*`` column.
    directions : sequence of str, optional
        ``x``/``y``/``z`` per column; default from the column names.
    time_column : str, optional
        Time [s], epoch seconds or ISO 8601 time stamps
        (``Table.time_column``); its uniform step gives the sampling
        rate: every step within :data:`TIME_TOLERANCE` (1 %) of the mean step, time stamps
        within 1 % plus their resolution.
    fs_hz : float, optional
        Sampling rate [Hz] instead of a time column. With neither, a column
        named ``t`` or ``time`` is used as time.
    units : {"auto", "m/s2", "g"}
        ``"auto"`` refuses columns that look like g.
    sep : {",", ";", "\\t", "tab"}, optional
        CSV separator; default detected from the header line.
    decimal : {".", ","}, optional
        CSV decimal mark; default detected from the first data lines.
    comment : str
        Character of the metadata lines above the CSV header.

    Returns
    -------
    Record
        With ``Record.reading`` saying what was detected.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "rec.csv"
    >>> rows = "\\n".join(f"{i * 0.005:.3f};{0.1 * (-1) ** i:.4f}".replace(".", ",") for i in range(1000))
    >>> _ = p.write_text("# logger 7\\n# channel az [m/s2]\\nt;az\\n" + rows + "\\n")
    >>> rec = read_record(p)
    >>> rec.fs_hz, rec.reading
    (200.0, "';' separator, decimal comma, 2 '#' lines skipped")
    """
    table = read_table(path, sep, decimal, comment)
    names = list(table.columns)
    listed = ", ".join(names) if names else "none"
    if time_column is not None and fs_hz is not None:
        raise InputError("--fs and --time-column were both given: give the sampling rate or the time column, not both")
    if columns is None:
        if "az" in names:
            columns = ["az"]
        else:
            columns = [n for n in names if _direction_of(n) is not None]
        if not columns:
            raise invalid("column", "none given", "", f"one of the file's columns ({listed}): pass --column")
    columns = list(columns)
    repeated = sorted({c for c in columns if columns.count(c) > 1})
    if repeated:
        raise invalid("column", ",".join(columns), "", f"distinct columns ({', '.join(repeated)} given twice)")
    for c in columns + ([time_column] if time_column is not None else []):
        if c not in names:
            raise invalid("column", repr(c), "", f"one of the columns of {os.path.basename(str(path))}: {listed}")
    if directions is not None:
        directions = list(directions)
        if len(directions) != len(columns):
            raise invalid("directions", ",".join(directions), "",
                          f"one per column ({len(columns)}: {','.join(columns)})")
    if fs_hz is not None:
        fs = positive("fs", fs_hz, "Hz")
    else:
        if time_column is None:
            time_column = next((n for n in names if n.lower() in _TIME_NAMES and n not in columns), None)
            if time_column is None:
                raise InputError(f"no sampling rate: pass --fs HZ or --time-column NAME (columns: {listed})")
    reading = [] if table.dialect is None or not table.dialect.describe() else [table.dialect.describe()]
    if fs_hz is None:
        clock = table.time_column(time_column)
        fs = _fs_from_time(clock, time_column)
        if clock.stamps:
            reading.append(f"time column {time_column}: {clock.kind}"
                           + (f" (resolution {clock.resolution_s:g} s)" if clock.resolution_s else "")
                           + f", {fs:.6g} Hz")
    data = {c: table.numeric(c) for c in columns}
    dirs = dict(zip(columns, directions)) if directions is not None else None
    rec = record_from_arrays(data, fs, dirs, units, source=str(path))
    return dataclasses.replace(rec, reading="; ".join(reading))


@dataclass(frozen=True)
class ChannelAnalysis:
    """Comfort indices of one column of a record.

    Attributes
    ----------
    column : str
        The column's name in the record.
    direction : {"x", "y", "z"}
        Its direction.
    wz : dict or None
        Sperling Wz ``rq_fft``, ``rc_fft``, ``rq_psd``, ``rc_psd`` [-]
        (:class:`~railride.comfort.sperling_records.WzSummary`): the vertical weightings for a z column, the
        lateral ones (1.25 B, docs/theory/lateral-comfort.md §1) for a y column; None for x columns.
    wz_segment_s : float
        Segment length of the fft form (tenth-power mean over segments) and of the Welch
        segments of the psd form [s]: ``sperling_wz(x, fs, w, method, segment_s=wz_segment_s)``
        gives the same numbers.
    iso2631 : VibrationEvaluation
        ISO 2631-1 indices (Wk for z, Wd for x and y).
    cc : ContinuousComfort
        EN 12299 continuous comfort Cc(t) [m/s²].
    frequency_hz : ndarray
        Frequencies of ``psd`` [Hz].
    psd : ndarray
        One-sided Welch PSD of the unweighted, mean-removed column [(m/s²)²/Hz].
    part : ndarray or None
        EN 12299 ``6 a_P95`` per zone [-, on the N scale]; None when the record
        is shorter than a zone.
    """

    column: str
    direction: str
    wz: dict | None
    iso2631: iso2631_1997.VibrationEvaluation
    cc: en12299_2009.ContinuousComfort
    frequency_hz: np.ndarray = field(repr=False)
    psd: np.ndarray = field(repr=False)
    part: np.ndarray | None = field(default=None, repr=False)
    wz_segment_s: float = WZ_SEGMENT_S

    def finite(self):
        """True when every index of the column is a finite number."""
        values = list((self.wz or {}).values()) + [self.cc.maximum, self.cc.mean, self.iso2631.a_w,
                                                    self.iso2631.vdv, self.iso2631.mtvv, self.iso2631.crest_factor]
        parts = [] if self.part is None else list(self.part)
        return bool(np.all(np.isfinite(np.array(values + parts, dtype=float))))

    def to_dict(self):
        """JSON-ready values of the column."""
        return {"column": self.column, "direction": self.direction, "wz": self.wz,
                "wz_segment_s": None if self.wz is None else self.wz_segment_s,
                "iso2631_1": self.iso2631.to_dict(),
                "en12299": {"weighting": self.cc.weighting, "cc_max_m_s2": self.cc.maximum,
                            "cc_mean_m_s2": self.cc.mean,
                            "part_6a_p95": None if self.part is None else self.part.tolist()}}


@dataclass(frozen=True)
class RecordAnalysis:
    """Sperling, ISO 2631-1 and EN 12299 indices of every column of a record.

    Attributes
    ----------
    source : str
        The record's source (file name or description).
    fs_hz : float
        Sampling rate [Hz].
    duration_s : float
        Record length [s].
    segment_s : float
        Segment length of the Wz forms [s].
    realisation : {"fft", "iir", "periodic"}
        Realisation of the ISO/EN weightings.
    channels : tuple of ChannelAnalysis
    mean_comfort : MeanComfort or None
        EN 12299 zone values (None when the record is shorter than a zone).
    notes : tuple of str
        What was not computed, and why.
    reading : str
        How the record's file was read (``Record.reading``).
    """

    source: str
    fs_hz: float
    duration_s: float
    segment_s: float
    realisation: str
    channels: tuple
    mean_comfort: object
    notes: tuple
    reading: str = ""

    @property
    def n_mv(self):
        """EN 12299 N_MV per zone (None unless one column each of x, y, z and a full zone)."""
        return None if self.mean_comfort is None else self.mean_comfort.n_mv

    def to_pandas(self, paper_form=False):
        """One row per column: Wz, ISO 2631-1 and EN 12299 values, units in the names.

        Parameters
        ----------
        paper_form : bool
            Also the columns ``wz_rq_paper``, ``wz_rc_paper``: the paper's spectral form on the
            record's PSD (:class:`railride.comfort.sperling_records.WzSummary`).

        Notes
        -----
        ``wz_rq_fft``, ``wz_rc_fft``, ``wz_rq_psd``, ``wz_rc_psd`` (Sperling Wz,
        vertical columns only) [-]; ``wz_segment_s``, their segment length [s] (the fft form is
        the tenth-power mean over segments of this length, as :func:`~railride.comfort.sperling_records.sperling_wz`
        by default); ``cc_max_m_s2``, the largest EN 12299
        Cc(t) [m/s²]; ``N_MV_part_6aP95``, the column's term ``6 a_P95`` of
        the EN 12299 mean comfort index N_MV (largest over zones; for z the
        vertical part) [-, on the N scale]; ``a_w_m_s2``, ``vdv_m_s175``
        [m/s^1.75], ``mtvv_m_s2``, ``crest_factor`` [-] and
        ``basic_method_sufficient`` of ISO 2631-1.
        """
        import pandas as pd

        rows = []
        for ch in self.channels:
            r = {"column": ch.column, "dir": ch.direction}
            for key in ("rq_fft", "rc_fft", "rq_psd", "rc_psd") + (("rq_paper", "rc_paper") if paper_form else ()):
                r[f"wz_{key}"] = np.nan if ch.wz is None else ch.wz[key]
            r["wz_segment_s"] = np.nan if ch.wz is None else ch.wz_segment_s
            r["cc_max_m_s2"] = ch.cc.maximum
            r["N_MV_part_6aP95"] = np.nan if ch.part is None else float(np.max(ch.part))
            r["a_w_m_s2"] = ch.iso2631.a_w
            r["vdv_m_s175"] = ch.iso2631.vdv
            r["mtvv_m_s2"] = ch.iso2631.mtvv
            r["crest_factor"] = ch.iso2631.crest_factor
            r["basic_method_sufficient"] = ch.iso2631.basic_method_sufficient
            rows.append(r)
        return pd.DataFrame(rows)

    def summary_lines(self, paper_form=False):
        """The lines ``railride analyze`` prints under its table: each Wz form, named with its factor to the
        paper form and rated; N_MV and its parts; the notes.

        Parameters
        ----------
        paper_form : bool
            Also the paper's spectral form on the record's PSD.

        Returns
        -------
        list of str
        """
        t = self.segment_s
        fft_factor = (4 * math.gamma(2.5) / math.sqrt(t)) ** 0.1
        forms = [("fft", f"fft form (discrete Sperling sum, {t:g} s segments, 10th-power mean; "
                         f"sperling_wz(acc, fs, w, segment_s={t:g})): about "
                         f"{fft_factor:.4f} x paper form for Gaussian vibration, (4 Gamma(5/2)/sqrt(T))^(1/10)"),
                 ("psd", f"psd form ((2 int B^2 G df)^0.15, Welch {t:g} s): 2^0.15 = 1.1096 x rms form = "
                         "1.1096 x B_e^(1/20) x paper form (B_e the weighted spectrum's bandwidth [Hz])")]
        if paper_form:
            forms.append(("paper", f"{WZ_FORMS['paper'].text} on the record's PSD"))
        lines = [f"\n{self.duration_s:.6g} s at {self.fs_hz:.6g} Hz. Sperling Wz forms, "
                 f"each against the paper form of railride wz (railride wz --help):"]
        rq_index, rc_index = INDICES["wz_rq"], INDICES["wz_rc"]
        for key, text in forms:
            lines.append(f"  {text}")
            for ch in self.channels:
                if ch.wz is None:
                    continue
                rq, rc = ch.wz[f"rq_{key}"], ch.wz[f"rc_{key}"]
                ratio = ""
                if paper_form and key != "paper":
                    ratio = f"  (x{rq / ch.wz['rq_paper']:.4f}, x{rc / ch.wz['rc_paper']:.4f} the paper form here)"
                name = f"{ch.column} (lateral weightings)" if ch.direction == "y" else ch.column
                lines.append(f"    {name}: RQ {rq:.3f} ({rq_index.rate(rq)}), RC {rc:.3f} ({rc_index.rate(rc)}){ratio}")
        mc = self.mean_comfort
        if mc is not None:
            if mc.n_mv is not None:
                lines.append(f"EN 12299 N_MV ({mc.n_zones} zone(s) of {mc.zone_s:g} s): "
                             + ", ".join(f"{v:.3g} ({INDICES['nmv'].rate(v)})" for v in mc.n_mv))
            if mc.n_vd is not None:
                lines.append(f"EN 12299 N_VD, standing ({mc.n_zones} zone(s) of {mc.zone_s:g} s): "
                             + ", ".join(f"{v:.3g} ({INDICES['nvd'].rate(v)})" for v in mc.n_vd))
            lines += [f"EN 12299 part 6 a_{d}P95: " + ", ".join(f"{v:.3g}" for v in mc.part(d)) for d in mc.directions]
        return lines + [f"note: {note}" for note in self.notes]

    def to_dict(self):
        """JSON-ready summary."""
        mc = self.mean_comfort
        return {
            "source": self.source,
            "reading": self.reading,
            "fs_hz": self.fs_hz,
            "duration_s": self.duration_s,
            "segment_s": self.segment_s,
            "realisation": self.realisation,
            "channels": [ch.to_dict() for ch in self.channels],
            "en12299_mean_comfort": None if mc is None else mc.to_dict(),
            "notes": list(self.notes),
            "units": {"wz": DIMENSIONLESS, "crest_factor": DIMENSIONLESS, "mtvv_ratio": DIMENSIONLESS,
                      "vdv_ratio": DIMENSIONLESS, "part_6a_p95": DIMENSIONLESS},
        }

    def plot(self):
        """Weighted spectra of every column and Cc(t); returns :class:`~railride.plotting.FigureAxes`.

        Save with ``analysis.plot().figure.savefig(path)``.
        """
        from .records_plots import record_analysis_plot

        return record_analysis_plot(self)


def _seconds(field, value, minimum):
    return number(value, field, "s", low=minimum)


def _analyze_channel(name, x, d, fs, segment_s, zone_s, realisation, duration_s):
    summary = sperling_wz_summary(x, fs, segment_s, "y" if d == "y" else "z")
    wz = None if d == "x" else summary.wz
    ev = iso2631_1997.evaluate(x, fs, "Wk" if d == "z" else "Wd", realisation)
    w_en = en12299_2009.WEIGHTINGS[en12299_2009.DIRECTION_WEIGHTING[d]]
    aw = apply_weighting(x, fs, w_en, realisation)
    cc = en12299_2009.continuous_comfort(aw, fs, d, weighting=w_en, weighted=True)
    part = None
    if duration_s >= zone_s:
        part = en12299_2009.mean_comfort({d: aw}, fs, zone_s, weighted=True).part(d)
    return ChannelAnalysis(name, d, wz, ev, cc, summary.frequency_hz, summary.psd, part, summary.segment_s), aw


def analyze_record(record, segment_s=WZ_SEGMENT_S, zone_s=en12299_2009.ZONE_S, realisation="fft"):
    """Comfort indices of every column of a record.

    Parameters
    ----------
    record : Record
    segment_s : float
        Segment length of the fft-form Wz (tenth-power mean over segments)
        and of the Welch segments of the psd form [s]; default 5 s, the default of
        :func:`~railride.comfort.sperling_records.sperling_wz`, which gives the same numbers.
    zone_s : float
        EN 12299 zone [s] (300 s in the standard).
    realisation : {"fft", "iir", "periodic"}
        Realisation of the ISO/EN weightings.

    Returns
    -------
    RecordAnalysis

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 30, 1 / 200.0)
    >>> rec = record_from_arrays({"az": 0.3 * np.sin(2 * np.pi * 1.5 * t)}, 200.0)
    >>> res = analyze_record(rec, realisation="periodic")   # whole periods: exact, no start transient
    >>> round(res.channels[0].iso2631.crest_factor, 2)
    1.41
    >>> res.n_mv is None
    True
    """
    segment_s = _seconds("segment", segment_s, minimum_duration_s())
    zone_s = _seconds("zone", zone_s, en12299_2009.INTERVAL_S)
    per = zone_s / en12299_2009.INTERVAL_S
    if abs(per - round(per)) > 1e-9 * per:
        raise invalid("zone", zone_s, "s", f"a whole number of {en12299_2009.INTERVAL_S:g} s intervals")
    if str(realisation).lower() not in REALISATIONS:
        raise invalid("realisation", repr(realisation), "", " or ".join(repr(r) for r in REALISATIONS))
    need = max(segment_s, en12299_2009.INTERVAL_S, minimum_duration_s())
    if record.duration_s < need:
        raise invalid("record length", f"{record.duration_s:g}", "s",
                      f">= {need:g} s (one {segment_s:g} s Wz segment and the 5 s EN 12299 window)")
    fs = record.fs_hz
    notes = []
    channels = []
    weighted = {}
    for name, raw in record.channels.items():
        if np.ptp(raw) == 0:
            raise InputError(f"column {name} is constant ({raw[0]:g} throughout): there is no vibration to analyse")
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"):
                ch, weighted[name] = _analyze_channel(name, raw - np.mean(raw), record.directions[name], fs,
                                                      segment_s, zone_s, realisation, record.duration_s)
        except FloatingPointError:
            ch = None
        if ch is None or not ch.finite():
            raise InputError(f"column {name}: values up to {np.max(np.abs(raw)):.3g} m/s^2 overflow the comfort "
                             f"indices (squares, cubes and fourth powers of the accelerations): check the units; "
                             f"allowed are accelerations in m/s^2")
        channels.append(ch)
    if any(ch.wz is None for ch in channels):
        notes.append("Sperling Wz is given for vertical (z) and lateral (y) columns, with the vertical and the lateral "
                     "(1.25 B) weightings; not for longitudinal (x) columns")
    mc = None
    if record.duration_s < zone_s:
        notes.append(f"EN 12299 N_MV not computed: the record is {record.duration_s:g} s, a zone needs {zone_s:g} s "
                     f"(the standard's is 300 s = 60 intervals of 5 s; --zone sets a shorter one outside the standard)")
    else:
        by_dir = {}
        for name, d in record.directions.items():
            by_dir.setdefault(d, []).append(name)
        single = {d: names[0] for d, names in by_dir.items() if len(names) == 1}
        if single:
            mc = en12299_2009.mean_comfort({d: weighted[n] for d, n in single.items()}, fs, zone_s,
                                           weighted=True)
        if set(single) != {"x", "y", "z"}:
            notes.append("EN 12299 N_MV needs exactly one column each of x, y and z; the parts 6 a_P95 are given "
                         "per column (z: the vertical part)")
    return RecordAnalysis(source=record.source, fs_hz=fs, duration_s=record.duration_s, segment_s=float(segment_s),
                          realisation=str(realisation), channels=tuple(channels), mean_comfort=mc, notes=tuple(notes),
                          reading=record.reading)
