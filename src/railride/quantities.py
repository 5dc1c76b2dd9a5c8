"""The words of a quantity railride reports, and the one lookup of a registry of them.

A :class:`Quantity` is every word printed about one reported number: its key, a short label, the
label of a plot axis, its unit (:mod:`railride.units`), its column in tables and key in JSON, a
one-line description and where it is defined. Two registries hold them: the comfort indices
(:data:`railride.comfort.indices.INDICES`, whose entries add a direction and a rating scale) and
the stability outputs of a study (:data:`railride.stability.outputs.STABILITY_OUTPUTS`, which add
which way is better). :func:`lookup` finds an entry by its key, an alias or its column in either.

This module imports nothing from railride but :mod:`railride.errors` and :mod:`railride.units`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import invalid
from .units import unit_text

__all__ = ["POSITION_DECIMALS", "Quantity", "lookup", "output_position", "significant"]


@dataclass(frozen=True)
class Quantity:
    """The words of one reported quantity.

    Attributes
    ----------
    key : str
        Its name in commands, studies and the engines.
    label : str
        Short label of tables, legends and widgets.
    axis : str
        Label of a plot axis or colour bar, matplotlib mathtext, without the unit.
    unit : str
        Its unit (:mod:`railride.units`: ``"1"`` dimensionless, ``"m/s^2"``, ``"km/h"``).
    column : str
        Its column in tables and CSV files and its key in JSON (the unit in the name where it has one).
    description : str
        One line: what it is, with its standard, for table headers and JSON.
    standard : str
        The standard, paper or theory section that defines it.
    """

    key: str
    label: str
    axis: str
    unit: str
    column: str
    description: str
    standard: str

    @property
    def unit_label(self):
        """The unit as tables print it (``"-"`` for a dimensionless quantity)."""
        return unit_text(self.unit)

    @property
    def axis_label(self):
        """The label of a plot axis: the mathtext name and the unit."""
        return f"{self.axis} [{unit_text(self.unit, 'tex')}]"


def lookup(registry, name, aliases=None, field="quantity"):
    """The entry of ``registry`` named by its key, an alias or its column, else the one-line error.

    Parameters
    ----------
    registry : dict of str to Quantity
    name : str
        Case and surrounding blanks are ignored for keys and aliases; a column is matched as written.
    aliases : dict of str to str, optional
        Short names → keys.
    field : str
        The field named in the error.

    Returns
    -------
    Quantity

    Examples
    --------
    >>> q = Quantity("v", "speed", "$V$", "km/h", "v_kmh", "running speed", "-")
    >>> lookup({"v": q}, "V") is q, lookup({"v": q}, "v_kmh") is q, q.axis_label
    (True, True, '$V$ [km/h]')
    """
    aliases = aliases or {}
    key = str(name).strip().lower()
    key = aliases.get(key, key)
    if key in registry:
        return registry[key]
    for entry in registry.values():
        if entry.column == str(name).strip():
            return entry
    short = f" (or {', '.join(aliases)})" if aliases else ""
    raise invalid(field, repr(name), "", f"one of {', '.join(registry)}{short}")


def significant(value, digits=3):
    """``value`` to ``digits`` significant figures, trailing zeros kept (``2.50``, not ``2.5``).

    The printed form of a reported number (the verdict of ``railride report``): ``format(value, ".3g")``
    would drop the zeros that are significant and print ``2.5`` for 2.502; this keeps them and drops
    only a bare trailing point (``250``, not ``250.``). Exponent form as ``g`` chooses it (below 1e-4,
    at or above ``10**digits``); ``nan`` and ``inf`` as Python spells them.

    Parameters
    ----------
    value : float
        The number, in any unit (the caller prints its unit).
    digits : int
        Significant figures, ``>= 1``.

    Returns
    -------
    str

    Examples
    --------
    >>> [significant(v) for v in (2.502, 1.9, 0.16, 0.15549, 250.0, 0.0, -1.0)]
    ['2.50', '1.90', '0.160', '0.155', '250', '0.00', '-1.00']
    >>> significant(12345.0), significant(2.5e-5), significant(2.502, 2)
    ('1.23e+04', '2.50e-05', '2.5')
    """
    digits = int(digits)
    if digits < 1:
        raise invalid("digits", digits, "", "an integer >= 1")
    v = float(value)
    if not math.isfinite(v):
        return str(v)
    text = format(v, f"#.{digits}g")
    mantissa, e, exponent = text.partition("e")
    return mantissa.rstrip(".") + e + exponent


POSITION_DECIMALS = 9
"""Decimals [m] a carbody position is written with in tables and JSON (1 nm: the round-off of a position
computed from the vehicle's lengths, 3.6999999999999993 for 3.7, is not written)."""


def output_position(x):
    """A carbody position [m] as tables and JSON give it: rounded to :data:`POSITION_DECIMALS` decimals.

    Only the written value is rounded; the computation keeps every digit.

    Parameters
    ----------
    x : float or array_like or None
        Position(s) [m]; None is kept (a row without a position).

    Returns
    -------
    float or ndarray or None

    Examples
    --------
    >>> output_position(26.4 / 2 - 9.5)
    3.7
    >>> output_position([0.1 + 0.2, 1.0]).tolist()
    [0.3, 1.0]
    """
    if x is None:
        return None
    if isinstance(x, (int, float)) or getattr(x, "ndim", 1) == 0:
        return round(float(x), POSITION_DECIMALS) + 0.0
    import numpy as np

    return np.round(np.asarray(x, dtype=float), POSITION_DECIMALS) + 0.0
