"""A seat's transmissibility from the floor: seat pan in z and y, backrest in x, for the seated index N_VA.

EN 12299:2009's complete method rates a seated passenger (N_VA, clause 6.7.3) with the accelerations of
the seat pan (vertical and lateral) and of the backrest (longitudinal) as well as the floor's. railride's
linear model gives the floor's; a seat comes in as a **transmissibility**, one per axis, the ratio of
the seat's acceleration to the floor's at each frequency (docs/theory/lateral-comfort.md §5)::

    G_seat,d(f) = |T_d(f)|² G_floor,d(f),        d = pan_z, pan_y, back_x

(pan z from the floor's z, pan y from the floor's y, backrest x from the floor's x). The assumptions:
the seat does not load the floor (the seat's and passenger's reaction is already in, or left out of,
the vehicle model: the transmissibility is a filter on the floor's response), the floor point is the
seat's position, each seat axis is driven by the same floor axis only (no cross-axis terms), and
only ``|T|`` matters (the PSD of a filtered stationary process; the phase of T is not needed).

Each axis is one of

- a **table** of frequencies [Hz] and transmissibilities (magnitudes, or complex values of which the
  magnitude is kept), interpolated linearly in frequency; outside the table the end values are held;
- a **one-degree-of-freedom** seat (natural frequency ``f_n`` [Hz], damping ratio ``ζ``), a mass on a
  spring and a viscous damper driven at its base: ``T(r) = (1 + 2jζr) / (1 − r² + 2jζr)``, ``r = f/f_n``,
  ``|T|² = (1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)`` (Rao, *Mechanical Vibrations*, ch. 3, sec. 3.6:
  harmonic motion of the base);
- **rigid**: ``T = 1`` (the seat moves with the floor).

A seat file (TOML, :func:`read_seat`) states the three axes::

    [seat]
    name = "suspension seat"

    [seat.pan_z]
    natural_frequency_hz = 4.5
    damping_ratio = 0.3

    [seat.pan_y]
    frequency_hz = [0.0, 1.0, 2.0, 4.0, 8.0, 16.0]
    magnitude = [1.0, 1.05, 1.3, 1.1, 0.6, 0.3]

    [seat.back_x]
    rigid = true

A bad value is refused in one line that names the field, the value, its unit and what is allowed.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError, invalid, shorten
from ..io.inputs import MAX_TEXT_BYTES, read_text

__all__ = ["SEAT_AXES", "AXIS_KINDS", "MAGNITUDE_LIMIT", "FREQUENCY_LIMIT_HZ", "DAMPING_LIMIT", "AxisTransmissibility",
           "SeatTransmissibility", "one_dof_power", "read_seat", "seat_from_dict"]

SEAT_AXES = {"pan_z": "z", "pan_y": "y", "back_x": "x"}
"""The seat's axes and the floor axis each is driven by: seat pan vertical and lateral, backrest longitudinal."""

AXIS_KINDS = ("table", "one-dof", "rigid")
"""The forms of an axis's transmissibility (module notes)."""

MAGNITUDE_LIMIT = 100.0
"""The largest transmissibility magnitude [-] a table may hold (a seat amplifies a few times at most)."""

FREQUENCY_LIMIT_HZ = 10_000.0
"""The largest frequency [Hz] of a table or a natural frequency."""

DAMPING_LIMIT = 10.0
"""The largest damping ratio [-] of a one-degree-of-freedom axis."""


def one_dof_power(frequency_hz, natural_frequency_hz, damping_ratio):
    """``|T(f)|²`` [-] of a one-degree-of-freedom seat driven at its base (module notes).

    ``|T|² = (1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)``, ``r = f / f_n`` (Rao, *Mechanical Vibrations*, ch. 3,
    sec. 3.6, the displacement transmissibility of a base-driven spring–damper; for a harmonic motion the
    accelerations' ratio is the same).

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies [Hz].
    natural_frequency_hz : float
        Undamped natural frequency ``f_n`` [Hz], > 0.
    damping_ratio : float
        ``ζ`` [-], > 0.

    Returns
    -------
    ndarray

    Examples
    --------
    At resonance ``|T|² = 1 + 1/(4ζ²)``; at ``r = √2`` it is 1 whatever ``ζ``:

    >>> p = one_dof_power([4.0, 4.0 * 2 ** 0.5], 4.0, 0.25)
    >>> [round(float(v), 12) for v in p]
    [5.0, 1.0]
    """
    r = np.asarray(frequency_hz, dtype=float) / float(natural_frequency_hz)
    d = (2.0 * float(damping_ratio) * r) ** 2
    return (1.0 + d) / ((1.0 - r * r) ** 2 + d)


def _number(value, field, unit, allowed, ok):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or not ok(value):
        raise invalid(field, shorten(repr(value)) if not isinstance(value, (int, float)) else f"{value:g}",
                      unit, allowed, ConfigError)
    return float(value)


@dataclass(frozen=True, eq=False)
class AxisTransmissibility:
    """One seat axis's transmissibility from the floor (module notes): a table, a one-DOF form or rigid.

    Validated on construction: a bad value raises :class:`~railride.errors.ConfigError` in one line naming
    ``source`` and the field. Two axes are equal when their forms and numbers are (``to_dict``; the NaN of a
    form's unused fields does not enter, so a copy, pickled or not, equals its original).

    Attributes
    ----------
    kind : {"table", "one-dof", "rigid"}
        The form (:data:`AXIS_KINDS`).
    frequency_hz : tuple of float
        A table's frequencies [Hz]: at least two, finite, ``>= 0``, strictly increasing, at most
        :data:`FREQUENCY_LIMIT_HZ` (empty for the other forms).
    magnitude : tuple of float
        A table's ``|T|`` [-] at those frequencies, finite, in ``[0,`` :data:`MAGNITUDE_LIMIT` ``]``; complex
        values given are kept as their magnitudes (only ``|T|`` enters a PSD).
    natural_frequency_hz : float
        A one-DOF axis's undamped natural frequency [Hz], in ``(0,`` :data:`FREQUENCY_LIMIT_HZ` ``]`` (NaN for
        the other forms).
    damping_ratio : float
        A one-DOF axis's damping ratio [-], in ``(0,`` :data:`DAMPING_LIMIT` ``]`` (NaN for the other forms).
    source : str
        How messages name this axis (e.g. ``"seat.pan_z"``).
    """

    kind: str = "rigid"
    frequency_hz: tuple = ()
    magnitude: tuple = ()
    natural_frequency_hz: float = math.nan
    damping_ratio: float = math.nan
    source: str = field(default="seat axis", compare=False)

    def __post_init__(self):
        s = self.source
        if self.kind not in AXIS_KINDS:
            raise invalid(f"{s}: kind", shorten(repr(self.kind)), "", ", ".join(AXIS_KINDS), ConfigError)
        if self.kind == "table":
            f = np.asarray(self.frequency_hz, dtype=float).ravel() if _numeric(self.frequency_hz) else None
            t = np.abs(np.asarray(self.magnitude, dtype=complex)).ravel() if _numeric(self.magnitude) else None
            if f is None or f.size < 2:
                raise invalid(f"{s}.frequency_hz", _shown(self.frequency_hz), "",
                              "a list of at least two numbers", ConfigError)
            if t is None or t.size != f.size:
                raise invalid(f"{s}.magnitude", _shown(self.magnitude), "",
                              f"a list of {f.size} numbers, one per frequency", ConfigError)
            for i, v in enumerate(f):
                if not (math.isfinite(v) and 0.0 <= v <= FREQUENCY_LIMIT_HZ) or (i and v <= f[i - 1]):
                    raise invalid(f"{s}.frequency_hz[{i}]", f"{v:g}", "Hz", f"finite, >= 0, at most "
                                  f"{FREQUENCY_LIMIT_HZ:g} and increasing (above the one before)", ConfigError)
            for i, v in enumerate(t):
                if not (math.isfinite(v) and v <= MAGNITUDE_LIMIT):
                    raise invalid(f"{s}.magnitude[{i}]", f"{v:g}", "1", f"finite, between 0 and {MAGNITUDE_LIMIT:g}",
                                  ConfigError)
            object.__setattr__(self, "frequency_hz", tuple(float(v) + 0.0 for v in f))   # -0.0 is 0.0: one hash
            object.__setattr__(self, "magnitude", tuple(float(v) for v in t))
        elif self.frequency_hz or self.magnitude:
            raise invalid(f"{s}: frequency_hz", "given", "", f"a table only (this axis is {self.kind})", ConfigError)
        if self.kind == "one-dof":
            fn = _number(self.natural_frequency_hz, f"{s}.natural_frequency_hz", "Hz",
                         f"> 0 and at most {FREQUENCY_LIMIT_HZ:g}", lambda v: 0 < v <= FREQUENCY_LIMIT_HZ)
            zeta = _number(self.damping_ratio, f"{s}.damping_ratio", "1", f"> 0 and at most {DAMPING_LIMIT:g} "
                           "(0 has an infinite resonance)", lambda v: 0 < v <= DAMPING_LIMIT)
            object.__setattr__(self, "natural_frequency_hz", fn)
            object.__setattr__(self, "damping_ratio", zeta)
        elif not (_is_nan(self.natural_frequency_hz) and _is_nan(self.damping_ratio)):
            raise invalid(f"{s}: natural_frequency_hz", "given", "", f"a one-DOF axis only (this axis is "
                          f"{self.kind})", ConfigError)

    @classmethod
    def table(cls, frequency_hz, transmissibility, source="seat axis"):
        """A tabulated axis: ``|T|`` at frequencies, linear in between, the end values held outside.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies [Hz], increasing.
        transmissibility : array_like
            ``T`` [-] at those frequencies, magnitudes or complex values.
        source : str
            How messages name the axis.

        Returns
        -------
        AxisTransmissibility
        """
        return cls("table", _tuple(frequency_hz), _tuple(transmissibility, complex), source=source)

    @classmethod
    def one_dof(cls, natural_frequency_hz, damping_ratio, source="seat axis"):
        """A one-degree-of-freedom axis (:func:`one_dof_power`).

        Parameters
        ----------
        natural_frequency_hz : float
            ``f_n`` [Hz].
        damping_ratio : float
            ``ζ`` [-].
        source : str
            How messages name the axis.

        Returns
        -------
        AxisTransmissibility
        """
        return cls("one-dof", natural_frequency_hz=natural_frequency_hz, damping_ratio=damping_ratio, source=source)

    def power(self, frequency_hz):
        """``|T(f)|²`` [-] at the frequencies.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        ndarray

        Examples
        --------
        >>> axis = AxisTransmissibility.table([0.0, 10.0], [1.0, 3.0])
        >>> axis.power([5.0, 20.0]).tolist()
        [4.0, 9.0]
        """
        f = np.asarray(frequency_hz, dtype=float)
        if self.kind == "table":
            return np.interp(f, self.frequency_hz, self.magnitude) ** 2
        if self.kind == "one-dof":
            return one_dof_power(f, self.natural_frequency_hz, self.damping_ratio)
        return np.ones_like(f)

    def __eq__(self, other):
        if not isinstance(other, AxisTransmissibility):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    def __hash__(self):
        return hash(repr(self.to_dict()))

    def to_dict(self):
        """The axis as plain JSON-able data: its form and only that form's numbers (no NaN), so that equal
        axes give equal dicts (:func:`seat_from_dict` reads it back).

        Returns
        -------
        dict
            ``{"kind": "table", "frequency_hz": [...], "magnitude": [...]}`` (frequencies [Hz], ``|T|`` [-]),
            ``{"kind": "one-dof", "natural_frequency_hz": ..., "damping_ratio": ...}`` ([Hz], [-]) or
            ``{"kind": "rigid"}``.

        Examples
        --------
        >>> AxisTransmissibility.one_dof(4.0, 0.25).to_dict()
        {'kind': 'one-dof', 'natural_frequency_hz': 4.0, 'damping_ratio': 0.25}
        """
        if self.kind == "table":
            return {"kind": "table", "frequency_hz": list(self.frequency_hz), "magnitude": list(self.magnitude)}
        if self.kind == "one-dof":
            return {"kind": "one-dof", "natural_frequency_hz": self.natural_frequency_hz,
                    "damping_ratio": self.damping_ratio}
        return {"kind": "rigid"}

    def describe(self):
        """One line: the form and its numbers.

        Returns
        -------
        str
        """
        if self.kind == "table":
            return (f"table of {len(self.frequency_hz)} points, {self.frequency_hz[0]:g}-{self.frequency_hz[-1]:g} Hz "
                    f"(|T| up to {max(self.magnitude):.3g}; linear, the end values held outside)")
        if self.kind == "one-dof":
            return f"one-DOF, natural frequency {self.natural_frequency_hz:g} Hz, damping ratio {self.damping_ratio:g}"
        return "rigid (T = 1)"


def _is_nan(value):
    return isinstance(value, float) and math.isnan(value)


def _numeric(values):
    try:
        a = np.asarray(values)
    except (TypeError, ValueError):
        return False
    return a.ndim == 1 and a.dtype.kind in "biufc" and a.dtype.kind != "b"


def _tuple(values, kind=float):
    a = np.atleast_1d(np.asarray(values))
    return tuple(kind(v) for v in a.ravel()) if a.dtype.kind in "iufc" else tuple(np.ravel(a).tolist())


def _shown(values):
    return shorten(repr(values)) if not isinstance(values, (tuple, list)) else f"{len(values)} value(s)"


@dataclass(frozen=True)
class SeatTransmissibility:
    """A seat: the transmissibility from the floor of its pan in z and y and its backrest in x (module notes).

    Attributes
    ----------
    pan_z : AxisTransmissibility
        Seat pan, vertical, driven by the floor's z acceleration.
    pan_y : AxisTransmissibility
        Seat pan, lateral, driven by the floor's y acceleration.
    back_x : AxisTransmissibility
        Backrest, longitudinal, driven by the floor's x acceleration.
    name : str
        What reports call the seat.

    Examples
    --------
    A rigid seat passes the floor's PSD unchanged:

    >>> seat = SeatTransmissibility.rigid()
    >>> seat.seat_psd("pan_y", [1.0, 2.0], [3.0, 4.0]).tolist()
    [3.0, 4.0]
    """

    pan_z: AxisTransmissibility = AxisTransmissibility()
    pan_y: AxisTransmissibility = AxisTransmissibility()
    back_x: AxisTransmissibility = AxisTransmissibility()
    name: str = "seat"

    def __post_init__(self):
        for axis in SEAT_AXES:
            if not isinstance(getattr(self, axis), AxisTransmissibility):
                raise invalid(f"seat.{axis}", shorten(repr(getattr(self, axis))), "",
                              "an AxisTransmissibility (a table, a one-DOF form or rigid)", ConfigError)
        if not isinstance(self.name, str) or not self.name.strip():
            raise invalid("seat.name", shorten(repr(self.name)), "", "a non-empty text", ConfigError)

    @classmethod
    def rigid(cls, name="rigid seat"):
        """The seat that moves with the floor (``T = 1`` on every axis).

        Parameters
        ----------
        name : str
            What reports call it.

        Returns
        -------
        SeatTransmissibility
        """
        return cls(name=name)

    def power(self, axis, frequency_hz):
        """``|T_axis(f)|²`` [-] of one axis.

        Parameters
        ----------
        axis : {"pan_z", "pan_y", "back_x"}
            The seat's axis (:data:`SEAT_AXES`).
        frequency_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        ndarray
        """
        if axis not in SEAT_AXES:
            raise invalid("seat axis", shorten(repr(axis)), "", ", ".join(SEAT_AXES))
        return getattr(self, axis).power(frequency_hz)

    def seat_psd(self, axis, frequency_hz, floor_psd):
        """The seat's acceleration PSD of one axis, ``|T(f)|² G_floor(f)``, in the floor PSD's unit.

        Parameters
        ----------
        axis : {"pan_z", "pan_y", "back_x"}
            The seat's axis; ``floor_psd`` is the PSD of its floor axis (:data:`SEAT_AXES`).
        frequency_hz : array_like, shape (nf,)
            Frequencies [Hz].
        floor_psd : array_like, shape (nf, ...)
            The floor acceleration PSD [(m/s²)²/(rad/s), or per Hz], frequency axis first.

        Returns
        -------
        ndarray, the shape of ``floor_psd``
        """
        g = np.asarray(floor_psd, dtype=float)
        p = self.power(axis, frequency_hz)
        if g.shape[:1] != p.shape:
            raise invalid("floor_psd", f"shape {g.shape}", "(m/s^2)^2/(rad/s)",
                          f"frequency axis first, {p.size} frequencies")
        return g * p.reshape((-1,) + (1,) * (g.ndim - 1))

    def to_dict(self):
        """The seat's full content as plain JSON-able data: its name and each axis's
        ``AxisTransmissibility.to_dict`` (what a study's hash holds; :func:`seat_from_dict` reads it back).

        Returns
        -------
        dict
            ``{"name": ..., "pan_z": {...}, "pan_y": {...}, "back_x": {...}}``.

        Examples
        --------
        >>> SeatTransmissibility.rigid().to_dict()["pan_y"]
        {'kind': 'rigid'}
        """
        return {"name": self.name, **{a: getattr(self, a).to_dict() for a in SEAT_AXES}}

    def describe(self):
        """One line: the seat's name and each axis's form.

        Returns
        -------
        str
        """
        return f"seat {self.name}: " + "; ".join(f"{a} {getattr(self, a).describe()}" for a in SEAT_AXES)


_AXIS_KEYS = {"table": ("frequency_hz", "magnitude"), "one-dof": ("natural_frequency_hz", "damping_ratio"),
              "rigid": ("rigid",)}


def _axis_from(table, where):
    if not isinstance(table, dict):
        raise invalid(where, shorten(repr(table)), "", "a table: frequency_hz and magnitude lists, or "
                      "natural_frequency_hz and damping_ratio, or rigid = true", ConfigError)
    keys = set(table)
    allowed = sorted({k for v in _AXIS_KEYS.values() for k in v})
    unknown = sorted(keys - set(allowed))
    if unknown:
        raise ConfigError(f"{where}: unknown key '{shorten(unknown[0])}': allowed are {', '.join(allowed)}")
    kinds = [k for k, names in _AXIS_KEYS.items() if keys & set(names)]
    if len(kinds) != 1:
        raise invalid(where, "keys " + (", ".join(sorted(keys)) or "none"), "", "one form: frequency_hz and "
                      "magnitude (a table), natural_frequency_hz and damping_ratio (one DOF), or rigid = true",
                      ConfigError)
    kind = kinds[0]
    missing = [k for k in _AXIS_KEYS[kind] if k not in table]
    if missing:
        raise invalid(f"{where}.{missing[0]}", "missing", "", f"given with {' and '.join(_AXIS_KEYS[kind])}",
                      ConfigError)
    if kind == "rigid":
        if table["rigid"] is not True:
            value = table["rigid"]
            shown = str(value).lower() if isinstance(value, bool) else shorten(repr(value))     # TOML's spelling
            raise invalid(f"{where}.rigid", shown, "", "true (or another form)", ConfigError)
        return AxisTransmissibility(source=where)
    if kind == "one-dof":
        return AxisTransmissibility("one-dof", natural_frequency_hz=table["natural_frequency_hz"],
                                    damping_ratio=table["damping_ratio"], source=where)
    for k in ("frequency_hz", "magnitude"):
        v = table[k]
        if not isinstance(v, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise invalid(f"{where}.{k}", _shown(v) if isinstance(v, list) else shorten(repr(v)),
                          "Hz" if k == "frequency_hz" else "1", "a list of numbers", ConfigError)
    return AxisTransmissibility("table", tuple(float(x) for x in table["frequency_hz"]),
                                tuple(float(x) for x in table["magnitude"]), source=where)


def read_seat(path):
    """Read a seat file (TOML, module notes) into a :class:`SeatTransmissibility`.

    Parameters
    ----------
    path : str or Path
        The file: a ``[seat]`` table with ``name`` (optional) and the three axes ``[seat.pan_z]``,
        ``[seat.pan_y]``, ``[seat.back_x]``, each a table (``frequency_hz``, ``magnitude``), a one-DOF
        form (``natural_frequency_hz``, ``damping_ratio``) or ``rigid = true``.

    Returns
    -------
    SeatTransmissibility

    Raises
    ------
    ConfigError
        One line: the file, the field, the value, its unit and what is allowed.
    """
    p = Path(path)
    text = read_text(p, "seat file", MAX_TEXT_BYTES, ConfigError)
    try:
        data = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, ValueError, RecursionError):
        raise ConfigError(f"seat file '{shorten(p)}' is not valid TOML: allowed is a [seat] table with "
                          "[seat.pan_z], [seat.pan_y] and [seat.back_x]") from None
    unknown = sorted(set(data) - {"seat"})
    if unknown or "seat" not in data or not isinstance(data["seat"], dict):
        found = f"'{shorten(unknown[0])}'" if unknown else "no [seat] table"
        raise ConfigError(f"seat file '{shorten(p)}': {found}: allowed is a [seat] table with name, "
                          f"{', '.join(SEAT_AXES)}")
    seat = data["seat"]
    extra = sorted(set(seat) - {"name", *SEAT_AXES})
    if extra:
        raise ConfigError(f"seat file '{shorten(p)}': unknown key 'seat.{shorten(extra[0])}': allowed are name, "
                          f"{', '.join(SEAT_AXES)}")
    where = f"seat file '{shorten(p)}': seat"
    missing = [a for a in SEAT_AXES if a not in seat]
    if missing:
        raise invalid(f"{where}.{missing[0]}", "missing", "", "every axis stated (rigid = true for a seat axis "
                      "that moves with the floor)", ConfigError)
    axes = {a: _axis_from(seat[a], f"{where}.{a}") for a in SEAT_AXES}
    return SeatTransmissibility(**axes, name=seat.get("name", p.stem))


def seat_from_dict(data, source="seat"):
    """The seat of ``SeatTransmissibility.to_dict`` (as a study's results store it).

    Parameters
    ----------
    data : dict
        ``{"name": ..., "pan_z": {"kind": ..., ...}, "pan_y": {...}, "back_x": {...}}``: frequencies [Hz],
        magnitudes and damping ratios [-].
    source : str
        How messages name the seat.

    Returns
    -------
    SeatTransmissibility

    Raises
    ------
    ConfigError
        One line when ``data`` is not such a dict or a value is out of range.

    Examples
    --------
    >>> seat = SeatTransmissibility(pan_z=AxisTransmissibility.one_dof(4.5, 0.3), name="s")
    >>> seat_from_dict(seat.to_dict()) == seat
    True
    """
    def axis(a):
        d = data.get(a) if isinstance(data, dict) else None
        kind = d.get("kind") if isinstance(d, dict) else None
        where = f"{source}.{a}"
        if kind == "table":
            return AxisTransmissibility.table(d.get("frequency_hz", ()), d.get("magnitude", ()), source=where)
        if kind == "one-dof":
            return AxisTransmissibility.one_dof(d.get("natural_frequency_hz", math.nan),
                                                d.get("damping_ratio", math.nan), source=where)
        if kind == "rigid":
            return AxisTransmissibility(source=where)
        raise invalid(where, shorten(repr(d)), "", "a dict with kind table, one-dof or rigid", ConfigError)

    axes = {a: axis(a) for a in SEAT_AXES}
    return SeatTransmissibility(**axes, name=data.get("name", "seat"))
