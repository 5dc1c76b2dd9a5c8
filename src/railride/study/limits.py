"""Comfort limits of a constrained optimisation: ``INDEX<=LIMIT``, e.g. ``wz_rc_y<=2.0``.

``railride optimize --stability CASE --subject-to "wz_rc_y<=2.0"`` (and
:func:`railride.study.optimize_stability.maximize_stability_subject_to`) keeps the maximum of a
comfort index over a speed range and the carbody points at most ``LIMIT``. The index is any output
of the study engine (:data:`railride.frequency.sweep.ALL_QUANTITIES`, its words and unit from the
registry :data:`railride.comfort.indices.INDICES`; ``rq`` and ``rc`` for the vertical Wz); the
operator is ``<=`` alone, since every comfort index is better lower and its limit is an upper bound.

A limit must lie in the index's sensible range, :func:`limit_range`: above 0, and at most the top
band of its rating scale (Sperling's ride quality 5, "dangerous", and ride comfort 4; EN 12299's
mean comfort 5, "very uncomfortable" beyond it) or, for an acceleration without a scale,
:data:`MAX_ACCELERATION`, 1 g: a bound above the last band, or above gravity, bounds nothing a
passenger coach may reach. Every refusal is one line naming the text, what was wrong and what is
allowed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .._validate import number
from ..comfort.indices import INDICES, comfort_index
from ..errors import InputError, invalid, shorten
from ..model.lateral_vehicle import GRAVITY
from ..units import ACCELERATION

__all__ = ["OPERATORS", "MAX_ACCELERATION", "ComfortLimit", "limit_range", "parse_limit"]

OPERATORS = ("<=",)
"""The operators a limit takes: an upper bound (every comfort index is better lower)."""

MAX_ACCELERATION = GRAVITY
"""Largest limit of an acceleration index without a rating scale [m/s^2]: 1 g."""

_SPLIT = re.compile(r"(<=|>=|==|=<|=>|!=|<|>|=|\u2264|\u2265)")


def limit_range(index):
    """The sensible range ``(low, high)`` of a limit on ``index``: ``low < limit <= high`` (module notes).

    Parameters
    ----------
    index : str
        A comfort index (:func:`railride.comfort.indices.comfort_index`).

    Returns
    -------
    (float, float)
        In the index's unit.

    Examples
    --------
    >>> limit_range("wz_rc_y"), limit_range("wz_rq"), limit_range("a_w_y")
    ((0.0, 4.0), (0.0, 5.0), (0.0, 9.81))
    """
    entry = comfort_index(index)
    if entry.rating is not None:
        bounds = [b for b, _ in entry.rating.bands if b is not None]
        return 0.0, float(bounds[-1])
    if entry.unit == ACCELERATION:
        return 0.0, float(MAX_ACCELERATION)
    return 0.0, float("inf")


@dataclass(frozen=True)
class ComfortLimit:
    """An upper limit on the maximum of a comfort index over speeds and carbody points.

    Attributes
    ----------
    index : str
        The engine output limited (a key of :data:`railride.frequency.sweep.ALL_QUANTITIES`).
    limit : float
        The largest value allowed [the index's unit, :data:`railride.comfort.indices.INDICES`].
    operator : str
        ``"<="`` (:data:`OPERATORS`).
    """

    index: str
    limit: float
    operator: str = "<="

    @property
    def unit(self) -> str:
        """The index's unit (``"1"`` for Wz, ``"m/s^2"``)."""
        return comfort_index(self.index).unit

    @property
    def text(self) -> str:
        """The limit as the option spells it, ``"wz_rc_y<=2"``."""
        return f"{self.index}{self.operator}{self.limit:g}"

    def met(self, value, rtol=0.0) -> bool:
        """Whether ``value`` [the index's unit] is within the limit, up to ``rtol`` of it.

        Parameters
        ----------
        value : float
            The maximum of the index [its unit].
        rtol : float
            Relative tolerance [-].
        """
        return bool(value <= self.limit * (1.0 + rtol))


def parse_limit(text, field="--subject-to") -> ComfortLimit:
    """``"INDEX<=LIMIT"`` as a :class:`ComfortLimit`; a bad index, operator or value is one line.

    Parameters
    ----------
    text : str
        E.g. ``"wz_rc_y<=2.0"`` (blanks around the parts are ignored).
    field : str
        The option or key named in a refusal.

    Returns
    -------
    ComfortLimit

    Raises
    ------
    InputError
        An unknown index, an operator other than ``<=``, or a value outside :func:`limit_range`.

    Examples
    --------
    >>> parse_limit("wz_rc_y <= 2.05")
    ComfortLimit(index='wz_rc_y', limit=2.05, operator='<=')
    >>> parse_limit("rc<=2.5").index
    'wz_rc'
    """
    from ..comfort.indices import SEATED
    from ..frequency.sweep import ALL_QUANTITIES
    from .optimize import resolve_index

    raw = str(text)
    parts = _SPLIT.split(raw, maxsplit=1)
    if len(parts) != 3 or not parts[0].strip() or not parts[2].strip():
        raise invalid(field, repr(shorten(raw)), "", "INDEX<=LIMIT, e.g. wz_rc_y<=2.0")
    name, op, value = parts[0].strip(), parts[1], parts[2].strip()
    if op not in OPERATORS:
        raise invalid(f"{field} operator", repr(op), "", "<= (a comfort index is better lower: its limit is an "
                      f"upper bound, {shorten(name)}<=LIMIT)")
    try:
        index = resolve_index(name, seated=True)    # a seated one needs a seat: the optimiser checks that
    except InputError:
        raise invalid(f"{field} index", repr(shorten(name)), "",
                      f"an index the engine evaluates: {', '.join(ALL_QUANTITIES)} (or rq, rc), or with a seat "
                      f"{', '.join(SEATED)}") from None
    low, high = limit_range(index)
    unit = INDICES[index].unit
    limit = number(value, f"{field} {index}", unit, low=low, high=high, low_inclusive=False, cls=InputError,
                   from_text=True)
    return ComfortLimit(index, limit, op)
