"""THE number validator, and the shared argument checks built on it (speeds, counts).

Every number railride reads — from a vehicle or study file, a table, a
command-line option or a function argument — goes through :func:`number` (or
:func:`integer` for counts), so that the same value is refused the same way
everywhere, with one line naming the field, the value, its unit and what is
allowed.

:func:`number` refuses, in this order:

- booleans (``true``/``false`` are not numbers) and, unless ``from_text``,
  strings (a quoted ``"8"`` in a file is a typo, not a number);
- anything that is not a real number (lists, tables, None, complex);
- integers outside the float range (a TOML ``1`` followed by 400 zeros);
- NaN and infinities;
- subnormal floats (``0 < |x| < 2.2e-308``: they pass ``> 0`` and then divide by zero);
- values outside the limits: those of ``kind`` (:data:`LIMITS`), or ``low``/``high``.

The physical sanity limits of each kind (:data:`LIMITS`) are wide enough for
any real vehicle, from a 1:10 laboratory model to a heavy locomotive; they
exist to refuse values no vehicle has (a 1e-300 kg wheelset, a 1e300 N/m
spring) before they reach a solver. Both ends of every kind are inclusive.

The API is small and stable::

    number(value, field, unit, kind=None, low=None, high=None,
           low_inclusive=True, high_inclusive=True, cls=InputError, from_text=False) -> float
    integer(value, field, low=None, high=None, cls=InputError, from_text=False) -> int
    positive(field, value, unit, cls=InputError) -> float    # number(..., > 0, from_text=True)

Examples
--------
>>> number(34000, "carbody_mass", "kg", kind="mass")
34000.0
>>> number("120", "speed", "km/h", kind="speed", from_text=True)
120.0
>>> number(True, "carbody_mass", "kg")
Traceback (most recent call last):
...
railride.errors.InputError: carbody_mass = True is invalid: allowed is a number [kg] (not true/false)
"""

from __future__ import annotations

import math
import numbers
import sys
from dataclasses import dataclass

import numpy as np

from .errors import InputError, invalid, shorten

__all__ = [
    "Limits",
    "LIMITS",
    "SPEED_LIMITS_KMH",
    "MAX_SPEEDS",
    "number",
    "integer",
    "positive",
    "validate_speeds",
    "speeds_to_ms",
]

_TINY = sys.float_info.min
"""Smallest positive normal float (2.2e-308); nonzero values below it are subnormal."""


@dataclass(frozen=True)
class Limits:
    """Sanity limits of one kind of parameter (both ends inclusive unless said).

    Attributes
    ----------
    low, high : float
        Smallest and largest value allowed [SI unit of the kind].
    unit : str
        Unit the limits are given in (for the documentation).
    doc : str
        What the kind covers.
    low_inclusive, high_inclusive : bool
        Whether ``low`` and ``high`` themselves are allowed.
    """

    low: float
    high: float
    unit: str
    doc: str
    low_inclusive: bool = True
    high_inclusive: bool = True


LIMITS = {
    "mass": Limits(1e-3, 1e8, "kg or kg m^2", "masses and pitch moments of inertia"),
    "length": Limits(1e-3, 1e3, "m", "lengths and semi-wheelbases"),
    "height": Limits(0.0, 100.0, "m", "heights and depths of the traction link (0 allowed)"),
    "stiffness": Limits(1e-3, 1e15, "N/m or N m^2", "spring stiffnesses and the carbody bending stiffness"),
    "damping": Limits(0.0, 1e12, "N s/m or s", "damping constants and the structural damping time (0 allowed)"),
    "frequency": Limits(1e-2, 1e3, "Hz", "natural frequencies given instead of a stiffness (bending_frequency, "
                                        "equipment and FE modes)"),
    "damping_ratio": Limits(0.0, 10.0, "-", "damping ratios of equipment mounts and FE modes (0 allowed)"),
    "speed": Limits(1.0, 1000.0, "km/h", "vehicle speeds of wz, psd, frf, simulate, optimize and studies"),
    "roughness": Limits(1e-12, 1e-2, "rad m", "track quality constant A of the ORE B176 spectrum"),
    "wavenumber": Limits(1e-6, 1e3, "rad/m", "cut-off wavenumbers of the track spectrum"),
}
"""Physical sanity limits per parameter kind (the ``kind`` of
:class:`~railride.model.parameters.VehicleParameters` fields, and the speed,
frequency and track kinds). docs/guide/reliability.md has them as a table."""

SPEED_LIMITS_KMH = (LIMITS["speed"].low, LIMITS["speed"].high)
"""``(1, 1000)`` km/h: the speeds every command and study accepts, both ends included."""


MAX_SPEEDS = 10_000
"""Largest number of speeds any command or study accepts (counted before any list is built)."""


def _fmt(v):
    return f"{v:g}"


def _allowed(lo, hi, lo_inc, hi_inc, unit):
    u = f" {unit}" if unit and unit not in ("1", "-") else ""
    parts = []
    if lo is not None:
        parts.append(f"{'>=' if lo_inc else '>'} {_fmt(lo)}{u}")
    if hi is not None:
        parts.append(f"{'<=' if hi_inc else '<'} {_fmt(hi)}{u}")
    return "a finite number " + " and ".join(parts) if parts else "a finite number"


def number(value, field, unit="", kind=None, low=None, high=None, low_inclusive=None, high_inclusive=None,
           cls=InputError, from_text=False) -> float:
    """``value`` as a float, or the one-line error (see the module notes for what is refused).

    Parameters
    ----------
    value : object
        The value found (a number; with ``from_text`` also a string to parse).
    field : str
        Its name as the user wrote it (``"carbody_mass"``, ``"study.speeds"``, ``"--fs"``).
    unit : str
        Its unit, shown in the message (empty for dimensionless).
    kind : str, optional
        A key of :data:`LIMITS`: its limits apply unless ``low``/``high`` are given.
    low, high : float, optional
        Smallest and largest value allowed (None: no limit on that side).
    low_inclusive, high_inclusive : bool, optional
        Whether the limits themselves are allowed; default those of ``kind``, else True.
    cls : type
        The error class (``InputError`` for options, ``ParameterError``, ``ConfigError``).
    from_text : bool
        Accept a string and parse it (command-line options); otherwise a string is refused.

    Returns
    -------
    float

    Raises
    ------
    RailrideError
        Of class ``cls``.

    Examples
    --------
    >>> number(0.0, "track_damping", "N s/m", kind="damping")
    0.0
    >>> number(5e-320, "carbody_mass", "kg")
    Traceback (most recent call last):
    ...
    railride.errors.InputError: carbody_mass = 5e-320 kg is invalid: allowed is a normal float (0, or |x| >= 2.2e-308)
    >>> number(0.5, "speed", "km/h", kind="speed")
    Traceback (most recent call last):
    ...
    railride.errors.InputError: speed = 0.5 km/h is invalid: allowed is a finite number >= 1 km/h and <= 1000 km/h
    """
    if kind is not None:
        lim = LIMITS[kind]
        low = lim.low if low is None else low
        high = lim.high if high is None else high
        low_inclusive = lim.low_inclusive if low_inclusive is None else low_inclusive
        high_inclusive = lim.high_inclusive if high_inclusive is None else high_inclusive
    low_inclusive = True if low_inclusive is None else low_inclusive
    high_inclusive = True if high_inclusive is None else high_inclusive
    if isinstance(value, (bool, np.bool_)):
        raise invalid(field, value, unit, "a number (not true/false)", cls)
    if isinstance(value, str):
        if not from_text:
            raise invalid(field, repr(shorten(value)), unit, "a number (not text in quotes)", cls)
        text = value.strip()
        try:
            v = float(text)
        except ValueError:
            raise invalid(field, repr(shorten(value)), unit, "a number", cls) from None
    elif isinstance(value, numbers.Integral):
        try:
            v = float(value)
        except OverflowError:
            raise invalid(field, f"an integer of {int(value).bit_length()} bits", unit,
                          f"a number within the float range (|x| <= {sys.float_info.max:.3g})", cls) from None
    elif isinstance(value, numbers.Real):
        v = float(value)
    else:
        raise invalid(field, repr(shorten(value)) if not isinstance(value, (list, dict, tuple)) else
                      f"a {type(value).__name__}", unit, "a number", cls)
    if not math.isfinite(v):
        raise invalid(field, v, unit, _allowed(low, high, low_inclusive, high_inclusive, unit)
                      + (" (not NaN)" if math.isnan(v) else ""), cls)
    if v != 0 and abs(v) < _TINY:
        raise invalid(field, v, unit, f"a normal float (0, or |x| >= {_TINY:.2g})", cls)
    below = low is not None and (v < low or (v == low and not low_inclusive))
    above = high is not None and (v > high or (v == high and not high_inclusive))
    if below or above:
        raise invalid(field, v, unit, _allowed(low, high, low_inclusive, high_inclusive, unit), cls)
    return v


def positive(field, value, unit, cls=InputError) -> float:
    """:func:`number` ``> 0``: a sampling rate, a length, a step (a number or its text).

    Parameters
    ----------
    field : str
        Name of the field as the user wrote it.
    value : object
        The value found (a number, or a string to parse).
    unit : str
        Its unit.
    cls : type, optional
        Exception class.

    Returns
    -------
    float

    Examples
    --------
    >>> positive("fs", "500", "Hz")
    500.0
    >>> positive("fs", -1.0, "Hz")
    Traceback (most recent call last):
    ...
    railride.errors.InputError: fs = -1.0 Hz is invalid: allowed is a finite number > 0 Hz
    """
    return number(value, field, unit, low=0.0, low_inclusive=False, cls=cls, from_text=True)


def integer(value, field, low=None, high=None, cls=InputError, from_text=False) -> int:
    """``value`` as an int within ``[low, high]``, or the one-line error.

    Booleans, floats (also ``2.0``), strings (unless ``from_text``) and
    integers beyond ``high`` are refused; the bound is checked before the value
    is used, so a 400-digit count costs nothing.

    Parameters
    ----------
    value : object
    field : str
    low, high : int, optional
        Smallest and largest value allowed (both inclusive).
    cls : type
        The error class.
    from_text : bool
        Accept and parse a string (command-line options).

    Returns
    -------
    int

    Examples
    --------
    >>> integer(256, "design.samples", 2, 2_000_000)
    256
    >>> integer(10**400, "design.samples", 2, 2_000_000)
    Traceback (most recent call last):
    ...
    railride.errors.InputError: design.samples = an integer of 1329 bits is invalid: allowed is an integer >= 2 and <= 2000000
    """
    parts = ([f">= {low}"] if low is not None else []) + ([f"<= {high}"] if high is not None else [])
    allowed = "an integer" + (" " + " and ".join(parts) if parts else "")
    if isinstance(value, str) and from_text:
        try:
            value = int(value.strip())
        except ValueError:
            raise invalid(field, repr(shorten(value)), "", allowed, cls) from None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        shown = (f"a {type(value).__name__}" if isinstance(value, (list, dict, tuple)) else
                 repr(shorten(value)) if isinstance(value, str) else value)
        raise invalid(field, shown, "", allowed, cls)
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        shown = v if v.bit_length() <= 64 else f"an integer of {v.bit_length()} bits"
        raise invalid(field, shown, "", allowed, cls)
    return v


def validate_speeds(speeds_kmh):
    """Validate speeds [km/h] and return them as a 1-D float array [km/h].

    Every speed goes through :func:`number` with ``kind="speed"``
    (:data:`SPEED_LIMITS_KMH`, both ends included); strings are parsed.

    Parameters
    ----------
    speeds_kmh : float, str or array_like
        Speeds [km/h].

    Raises
    ------
    InputError
        If a speed is not a number, NaN, infinite or outside 1–1000 km/h, or none is given.

    Examples
    --------
    >>> validate_speeds("120").tolist()
    [120.0]
    """
    arr = np.atleast_1d(np.asarray(speeds_kmh, dtype=object)).ravel()
    if arr.size == 0:
        raise invalid("speed", "[]", "km/h", "at least one speed")
    out = np.empty(arr.size, dtype=float)
    for i, s in enumerate(arr):
        out[i] = number(s, "speed", "km/h", kind="speed", from_text=True)
    return out


def speeds_to_ms(speeds_kmh):
    """Validate speeds in km/h and return them in m/s (1-D array).

    Parameters
    ----------
    speeds_kmh : float, str or array_like
        Speeds [km/h].
    """
    return validate_speeds(speeds_kmh) / 3.6
