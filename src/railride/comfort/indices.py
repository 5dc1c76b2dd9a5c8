"""The comfort indices railride predicts: one registry of their names, units, columns, standards and scales.

Every table, JSON document, CSV header, plot label, explorer widget, report row and study output takes
the words of an index from here (:data:`INDICES`): its key (the name a command's ``--index`` and a study's
``outputs`` take), a short label, the label of a plot axis, its unit (one ASCII spelling,
:mod:`railride.units`), the column or JSON name (the unit in the name), a one-line description, the
standard and clause that define it, and the verbal rating scale where one exists. The two spectral
forms of Sperling's Wz, with the text printed wherever a command names them, are :data:`WZ_FORMS`.

An index of the lateral plane is one more entry here; nothing else names it.

This module imports nothing from railride but :mod:`railride.errors`, :mod:`railride.units` and the
package data, so that the standards' modules, the engines and the tools can all use it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources

from ..quantities import Quantity, lookup
from ..units import ACCELERATION, DIMENSIONLESS

__all__ = ["RatingScale", "ComfortIndex", "WzForm", "RIDE_QUALITY", "RIDE_COMFORT", "MEAN_COMFORT", "MEAN_COMFORT_FULL", "INDICES",
           "WZ_FORMS", "ALIASES", "VERTICAL", "LATERAL", "SEATED", "comfort_index", "require_allowed", "index_units",
           "axis_label"]


@dataclass(frozen=True)
class RatingScale:
    """A verbal rating scale: upper bounds of the bands and their meaning.

    Attributes
    ----------
    name : str
        The scale's name, as printed (e.g. ``"Sperling ride quality (paper Figure 2)"``).
    bands : tuple of (float or None, str)
        ``(upper bound, meaning)`` in increasing order; a last bound of None has no upper bound.
    upper_inclusive : bool
        True: a value rates in the first band whose bound it does not exceed (Sperling's scales,
        read conservatively: 2.4 is "satisfactory"); False: in the first band whose bound it is
        below (EN 12299:2009: ``1 ≤ N < 2`` is "comfortable"). A value above every bound rates in
        the last band.
    """

    name: str
    bands: tuple
    upper_inclusive: bool = True

    def rate(self, value):
        """The meaning of the band ``value`` falls in ("" for a non-finite value).

        Parameters
        ----------
        value : float
            The index, in its unit.

        Returns
        -------
        str

        Examples
        --------
        >>> RIDE_QUALITY.rate(2.4), MEAN_COMFORT.rate(2.0)
        ('satisfactory', 'medium')
        """
        v = float(value)
        if not math.isfinite(v):
            return ""
        for bound, text in self.bands:
            if bound is None or (v <= bound if self.upper_inclusive else v < bound):
                return text
        return self.bands[-1][1]


RIDE_QUALITY = RatingScale("Sperling ride quality (paper Figure 2)", (
    (1.0, "very good"),
    (2.0, "good"),
    (3.0, "satisfactory"),
    (4.0, "acceptable for running"),
    (4.5, "not acceptable for running"),
    (5.0, "dangerous"),
))
"""Sperling's ride-quality scale of Wz (paper Figure 2, docs/theory/model.md §7)."""

RIDE_COMFORT = RatingScale("Sperling ride comfort (paper Figure 3)", (
    (1.0, "just noticeable"),
    (2.0, "clearly noticeable"),
    (2.5, "more pronounced but not unpleasant"),
    (3.0, "strong, irregular but still tolerable"),
    (3.25, "very irregular"),
    (3.5, "extremely irregular, unpleasant, annoying; prolonged exposure intolerable"),
    (4.0, "extremely unpleasant; prolonged exposure harmful"),
))
"""Sperling's ride-comfort scale of Wz (paper Figure 3, docs/theory/model.md §7)."""

_EN12299 = json.loads(resources.files("railride.data").joinpath("en12299_comfort.json").read_text(encoding="utf-8"))

MEAN_COMFORT = RatingScale("EN 12299 comfort scale (vertical part only)",
                           tuple((None if b is None else float(b), t) for b, t in _EN12299["scale"]["levels"]),
                           upper_inclusive=False)
"""The comfort scale of the mean comfort index N, EN 12299:2009 (package data ``en12299_comfort.json``,
its ``scale``); its name says that railride rates the vertical part of N_MV with it."""

MEAN_COMFORT_FULL = RatingScale("EN 12299 comfort scale", MEAN_COMFORT.bands, upper_inclusive=False)
"""The same scale (EN 12299:2009, package data ``en12299_comfort.json``) for the complete indices N_MV and N_VD."""


@dataclass(frozen=True)
class ComfortIndex(Quantity):
    """One comfort index: every word railride prints about it (:class:`railride.quantities.Quantity`:
    key, label, axis, unit, column, description, standard), its direction and its rating scale.

    Attributes
    ----------
    key, label, axis, unit, column, description, standard : str
        As :class:`~railride.quantities.Quantity` (``key`` ``"wz_rq"``, ``unit`` ``"1"`` or ``"m/s^2"``).
    direction : str
        Axis of the acceleration it rates: ``"z"`` vertical (``"y"`` lateral, ``"xyz"`` a vector sum).
    rating : RatingScale or None
        Its verbal scale, where one applies.
    position : str
        Where the accelerations it rates are taken: ``"floor"`` (every index the engines evaluate from the
        vehicle's floor response) or ``"seat"`` (also on a seat's pan and backrest: it needs a seat
        transmissibility, :class:`railride.comfort.seat.SeatTransmissibility`).
    """

    direction: str = "z"
    rating: RatingScale | None = None
    position: str = "floor"

    def rate(self, value):
        """The verbal rating of ``value`` ("" without a scale or for a non-finite value).

        Parameters
        ----------
        value : float
            The index [``unit``].

        Returns
        -------
        str
        """
        return "" if self.rating is None else self.rating.rate(value)

    @property
    def scale(self):
        """The name of its rating scale ("" for none)."""
        return "" if self.rating is None else self.rating.name


INDICES = {i.key: i for i in (
    ComfortIndex("wz_rq", "Wz RQ", "Sperling $W_z$ RQ", DIMENSIONLESS, "wz_rq", "Sperling Wz, ride quality (Brq)",
                 "Sperling; paper eqs. 39-40, 47-48", rating=RIDE_QUALITY),
    ComfortIndex("wz_rc", "Wz RC", "Sperling $W_z$ RC", DIMENSIONLESS, "wz_rc", "Sperling Wz, ride comfort (Brc)",
                 "Sperling; paper eqs. 39, 41, 47-48", rating=RIDE_COMFORT),
    ComfortIndex("rms", "RMS acceleration", "r.m.s. acceleration", ACCELERATION, "rms_m_s2",
                 "unweighted r.m.s. acceleration [m/s^2], 0-80 Hz", "paper eqs. 42-43"),
    ComfortIndex("wb_rms", "Wb r.m.s.", "Wb r.m.s. (EN 12299)", ACCELERATION, "wb_rms_m_s2",
                 "EN 12299:2009 Wb-weighted r.m.s. [m/s^2]", "EN 12299:2009 Annex A (Wb)"),
    ComfortIndex("cc_z", "Cc_z (EN 12299, expected)", "expected $C_{cz}$ (EN 12299)", ACCELERATION, "cc_z_m_s2",
                 "EN 12299:2009 expected continuous comfort Cc_z (5-s r.m.s., Wb) [m/s^2]",
                 "EN 12299:2009 6.7.1 continuous comfort Cc(t), 5-s running r.m.s."),
    ComfortIndex("a_zp95", "a_zP95", "$a_{zP95}$ (EN 12299)", ACCELERATION, "a_zp95_m_s2",
                 "EN 12299:2009 a_ZP95^Wb, 95th percentile of the 5-s Wb r.m.s. [m/s^2]",
                 "EN 12299:2009 6.6.3 (95th percentile), 6.7.2 (standard method)"),
    ComfortIndex("nmv_z", "N_MV vertical part 6·a_zP95", "$6\\,a_{zP95}$, vertical part of $N_{MV}$", DIMENSIONLESS, "nmv_z",
                 "EN 12299:2009 6 a_ZP95^Wb, the vertical part of N_MV [-]", "EN 12299:2009 6.7.2 (N_MV)",
                 rating=MEAN_COMFORT),
    ComfortIndex("a_w", "a_w (ISO 2631-1 Wk)", "$a_w$ with $W_k$ (ISO 2631-1)", ACCELERATION, "a_w_m_s2",
                 "ISO 2631-1:1997 Wk-weighted r.m.s. a_w [m/s^2]", "ISO 2631-1:1997 eq. 1, Annex A (Wk)"),
    ComfortIndex("wz_rq_y", "Wz RQ lateral", "Sperling $W_z$ RQ, lateral", DIMENSIONLESS, "wz_rq_y",
                 "Sperling Wz of the lateral acceleration, ride quality (1.25 Brq)",
                 "Sperling, horizontal factor 1.25 (Forstberg 2000, sec. 3.1); paper eqs. 39-40, 47-48",
                 direction="y", rating=RIDE_QUALITY),
    ComfortIndex("wz_rc_y", "Wz RC lateral", "Sperling $W_z$ RC, lateral", DIMENSIONLESS, "wz_rc_y",
                 "Sperling Wz of the lateral acceleration, ride comfort (1.25 Brc)",
                 "Sperling, horizontal factor 1.25 (Forstberg 2000, sec. 3.1); paper eqs. 39, 41, 47-48",
                 direction="y", rating=RIDE_COMFORT),
    ComfortIndex("rms_y", "RMS lateral acceleration", "r.m.s. lateral acceleration", ACCELERATION, "rms_y_m_s2",
                 "unweighted r.m.s. lateral acceleration [m/s^2], 0-80 Hz", "paper eqs. 42-43, lateral",
                 direction="y"),
    ComfortIndex("cc_y", "Cc_y (EN 12299, expected)", "expected $C_{cy}$ (EN 12299)", ACCELERATION, "cc_y_m_s2",
                 "EN 12299:2009 expected continuous comfort Cc_y (5-s r.m.s., Wd) [m/s^2]",
                 "EN 12299:2009 6.7.1 continuous comfort Cc(t), 5-s running r.m.s., Wd", direction="y"),
    ComfortIndex("a_yp95", "a_yP95", "$a_{yP95}$ (EN 12299)", ACCELERATION, "a_yp95_m_s2",
                 "EN 12299:2009 a_YP95^Wd, 95th percentile of the 5-s Wd r.m.s. [m/s^2]",
                 "EN 12299:2009 6.6.3 (95th percentile), 6.7.2 (standard method)", direction="y"),
    ComfortIndex("a_w_y", "a_w,y (ISO 2631-1 Wd)", "$a_{w,y}$ with $W_d$ (ISO 2631-1)", ACCELERATION, "a_w_y_m_s2",
                 "ISO 2631-1:1997 Wd-weighted r.m.s. of the lateral acceleration [m/s^2]",
                 "ISO 2631-1:1997 eq. 1, Annex A (Wd)", direction="y"),
    ComfortIndex("cc_x", "Cc_x (EN 12299, expected)", "expected $C_{cx}$ (EN 12299)", ACCELERATION, "cc_x_m_s2",
                 "EN 12299:2009 expected continuous comfort Cc_x (5-s r.m.s., Wd) [m/s^2]",
                 "EN 12299:2009 6.7.1 continuous comfort Cc(t), 5-s running r.m.s., Wd", direction="x"),
    ComfortIndex("a_xp95", "a_xP95", "$a_{xP95}$ (EN 12299)", ACCELERATION, "a_xp95_m_s2",
                 "EN 12299:2009 a_XP95^Wd, 95th percentile of the 5-s Wd r.m.s. [m/s^2]",
                 "EN 12299:2009 6.6.3 (95th percentile), 6.7.2 (standard method)", direction="x"),
    ComfortIndex("a_w_x", "a_w,x (ISO 2631-1 Wd)", "$a_{w,x}$ with $W_d$ (ISO 2631-1)", ACCELERATION, "a_w_x_m_s2",
                 "ISO 2631-1:1997 Wd-weighted r.m.s. of the longitudinal acceleration [m/s^2]",
                 "ISO 2631-1:1997 eq. 1, Annex A (Wd)", direction="x"),
    ComfortIndex("nmv", "N_MV", "$N_{MV}$ (EN 12299)", DIMENSIONLESS, "nmv",
                 "EN 12299:2009 mean comfort N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2), floor (Wd x, y; Wb z) [-]",
                 "EN 12299:2009 6.7.2 (N_MV, Mean Comfort Standard Method)", direction="xyz", rating=MEAN_COMFORT_FULL),
    ComfortIndex("nvd", "N_VD", "$N_{VD}$ standing (EN 12299)", DIMENSIONLESS, "nvd",
                 "EN 12299:2009 mean comfort standing N_VD = 3 sqrt(16 a_XP50^2 + 4 a_YP50^2 + a_ZP50^2) + 5 a_YP95 [-]",
                 "EN 12299:2009 6.7.3 (Mean Comfort Complete Method), standing (N_VD)", direction="xyz", rating=MEAN_COMFORT_FULL),
    ComfortIndex("a_v", "a_v (ISO 2631-1, comfort)", "$a_v$ vector sum, comfort (ISO 2631-1)", ACCELERATION, "a_v_m_s2",
                 "ISO 2631-1:1997 vibration total value sqrt(kx^2 awx^2 + ky^2 awy^2 + kz^2 awz^2), comfort, floor: "
                 "k = 1, 1, 1 [m/s^2]", "ISO 2631-1:1997 6.5 eq. 10; k of 8.2 (comfort, standing and seat surface)",
                 direction="xyz"),
    ComfortIndex("a_v_health", "a_v (ISO 2631-1, health, seated)", "$a_v$ vector sum, health, seated (ISO 2631-1)",
                 ACCELERATION, "a_v_health_m_s2",
                 "ISO 2631-1:1997 vibration total value, health, seated: kx = ky = 1.4, kz = 1, the floor taken as the "
                 "seat surface (a rigid seat) [m/s^2]", "ISO 2631-1:1997 6.5 eq. 10; k of 7.2.3 (health, seated)",
                 direction="xyz"),
    ComfortIndex("nva", "N_VA", "$N_{VA}$ seated (EN 12299)", DIMENSIONLESS, "nva",
                 "EN 12299:2009 mean comfort seated N_VA = 4 a_ZP95 + 2 sqrt(a_YA95^2 + a_ZA95^2) + 4 a_XD95: floor z "
                 "(Wb), seat pan y (Wd) and z (Wb), backrest x (Wc), through the seat's transmissibility [-]",
                 "EN 12299:2009 clause 6.7.3, complete method, seated (N_VA)", direction="xyz",
                 rating=MEAN_COMFORT_FULL, position="seat"),
)}
"""Every comfort index, key → :class:`ComfortIndex`, in the order tables and reports list them: the vertical
indices (``direction`` ``"z"``) first, then the lateral (``"y"``), the longitudinal (``"x"``) and the
three-axis ones (``"xyz"``), and last the seated one, which needs a seat (``position`` ``"seat"``)."""

VERTICAL = tuple(k for k, i in INDICES.items() if i.direction == "z" and i.position == "floor")
"""The keys of the vertical plane's indices: what a vehicle without a lateral set can give."""

LATERAL = tuple(k for k, i in INDICES.items() if i.direction != "z" and i.position == "floor")
"""The keys of the indices that need the lateral plane (lateral, longitudinal and the three-axis sums)."""

SEATED = tuple(k for k, i in INDICES.items() if i.position == "seat")
"""The keys of the indices that need a seat transmissibility as well as the lateral plane (N_VA): the
engines of the floor (:data:`VERTICAL`, :data:`LATERAL`) do not evaluate them;
:func:`railride.comfort.three_axis.seated_comfort` does, from the floor PSDs and a seat."""

ALIASES = {"rq": "wz_rq", "rc": "wz_rc"}
"""Short names an objective or an option may use for an index."""


def require_allowed(name, allowed, field="index", seated=SEATED):
    """Refuse ``name`` in one line unless it is among ``allowed``; a seated name (``nva`` and N_VA's terms) that
    is not allowed is said to need a seat (the engines allow it only with ``seat=``).

    Parameters
    ----------
    name : str
        The index asked (lower case).
    allowed : sequence of str
        What this call evaluates.
    field : str
        The field named in the refusal.
    seated : sequence of str
        The names that need a seat.

    Raises
    ------
    InputError
        ``index = 'nva' is invalid: allowed is ... (nva: it needs a seat transmissibility, seat=)``.

    Examples
    --------
    >>> require_allowed("nmv", ("nmv", "nvd"))
    """
    if name not in allowed:
        from ..errors import invalid

        why = f" ({name}: it needs a seat transmissibility, seat=)" if name in seated else ""
        raise invalid(field, repr(name), "", ", ".join(allowed) + why)


def comfort_index(name):
    """The index named by its key, an alias (``"rq"``) or its column (``"rms_m_s2"``), else the one-line error.

    Parameters
    ----------
    name : str

    Returns
    -------
    ComfortIndex

    Examples
    --------
    >>> comfort_index("RQ").label, comfort_index("rms_m_s2").unit
    ('Wz RQ', 'm/s^2')
    """
    return lookup(INDICES, name, ALIASES, "index")


def index_units():
    """``{column: unit}`` and ``{key: unit}`` of every index: the names a JSON document prints them under.

    Returns
    -------
    dict

    Examples
    --------
    >>> index_units()["nmv_z"], index_units()["a_w_m_s2"], index_units()["rms"]
    ('1', 'm/s^2', 'm/s^2')
    """
    out = {i.key: i.unit for i in INDICES.values()}
    out.update({i.column: i.unit for i in INDICES.values()})
    return out


def axis_label(name):
    """The label of a plot axis or colour bar for an index: its mathtext name and unit.

    Parameters
    ----------
    name : str
        As :func:`comfort_index` takes it.

    Returns
    -------
    str

    Examples
    --------
    >>> axis_label("a_w")
    '$a_w$ with $W_k$ (ISO 2631-1) [m/s$^2$]'
    """
    return comfort_index(name).axis_label


@dataclass(frozen=True)
class WzForm:
    """A spectral form of Sperling's Wz: ``Wz = [(1/π) ∫ Ga^(n/2) B^n dω]^e`` (docs/theory/model.md §7).

    Attributes
    ----------
    key : str
        ``"paper"`` or ``"rms"``.
    n, e : float
        The weighting power and the outer exponent.
    text : str
        How a command names the form wherever it prints it (ASCII).
    """

    key: str
    n: int
    e: float
    text: str


WZ_FORMS = {f.key: f for f in (
    WzForm("paper", 3, 0.1, "paper form [(1/pi) int Ga^1.5 B^3 dw]^(1/10) (paper eqs. 47-48)"),
    WzForm("rms", 2, 0.15, "rms form [(1/pi) int Ga B^2 dw]^0.15 (weighted r.m.s. in cm/s^2 to the power 0.3)"),
)}
"""The two spectral forms of Wz: the paper's (eq. 39: ``(∫ a³ B³ df)^{1/10}``; eqs. 47–48 on a PSD,
``a³ → G^{3/2}``) and the r.m.s. form (the weighted r.m.s. to the power 0.3)."""
