"""Output points: named carbody points, ``x=`` positions and attached bodies, and their observation rows.

Positions ``x`` are measured from the rear end of the carbody, growing towards the
leading bogie B1 (docs/theory/model.md §1): M at ``lc/2``, B1 at ``lc/2 + ac``, B2 at ``lc/2 − ac``.
A described vehicle (:class:`~railride.model.vehicle.Vehicle`) adds the points of its attached
bodies (docs/theory/model.md §9): ``seat:N`` (the seat surface of passenger N), ``passenger:N``
(the person's upper mass) and ``equipment:NAME``.

A carbody **floor point** (:func:`resolve_floor_point`, the lateral plane's response,
docs/theory/lateral-response.md §3) is a carbody point followed by ``,y=METRES``, its lateral offset
from the centre line, positive to the left: ``"M,y=1.2"``, ``"x=5,y=-0.8"``; without it ``y = 0``.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..errors import InputError, invalid
from .assembly import N_DOF, index
from .beam import mode_shape
from .vehicle import as_vehicle, build_model

__all__ = [
    "resolve_point",
    "point_labels",
    "join_offsets",
    "observation_matrix",
    "point_rows",
    "carbody_rows",
    "resolve_floor_point",
]


_X_RE = re.compile(r"^x\s*=\s*(.+)$", re.IGNORECASE)
_Y_RE = re.compile(r"^(.*?)\s*,\s*y\s*=\s*([^,]*)$", re.IGNORECASE)


def resolve_point(params, point):
    """Name and position [m] of a carbody point.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    point : str or float
        ``"M"`` (centre), ``"B1"`` (above the leading bogie), ``"B2"``,
        ``"x=METRES"`` or a number: position from the rear end [m]; on a described vehicle
        also ``seat:N``, ``passenger:N`` and ``equipment:NAME``.

    Returns
    -------
    (str, float)
        The label and the position along the carbody [m] (of the attached body, for its points).

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> resolve_point(PAPER_VEHICLE, "B1")
    ('B1', 22.7)
    """
    p = as_vehicle(params).parameters
    lc = p.carbody_length
    named = {"M": lc / 2, "B1": lc / 2 + p.carbody_semi_wheelbase, "B2": lc / 2 - p.carbody_semi_wheelbase}
    attached = _attached(params)
    allowed = "M, B1, B2 or x=METRES" + "".join(f", {name}" for name in attached)
    if isinstance(point, str):
        key = point.strip()
        if key.upper() in named:
            return key.upper(), named[key.upper()]
        if key.lower() in attached:
            return key.lower(), attached[key.lower()][1]
        m = _X_RE.match(key)
        if not m and key.lower().startswith("y") and "=" in key:
            raise invalid("point", repr(point), "", f"{allowed}, a point on the centre line (where a command takes "
                          "points off it, railride wz and simulate, an offset follows its point: M,y=1.2)")
        if not m:
            raise invalid("point", repr(point), "", allowed)
        raw = m.group(1)
    else:
        raw = point
    try:
        x = float(raw)
    except (TypeError, ValueError):
        raise invalid("point", repr(point), "", allowed) from None
    if not math.isfinite(x) or x < 0 or x > lc:
        raise invalid("point x", x, "m", f"0 <= x <= carbody_length = {lc} m")
    return f"x={x:g}", x


def join_offsets(names):
    """A list of point names split at the commas, with each lone ``y=METRES`` joined to the point before it.

    ``--points M,y=1.2,B1`` names two points, ``M,y=1.2`` and ``B1`` (:func:`resolve_floor_point`).

    Parameters
    ----------
    names : sequence of str or float

    Returns
    -------
    list

    Examples
    --------
    >>> join_offsets(["M", "y=1.2", "B1", " y = -0.5"])
    ['M,y=1.2', 'B1,y = -0.5']
    """
    joined = []
    for p in names:
        if isinstance(p, str) and p.strip().lower().startswith("y") and "=" in p and joined:
            joined[-1] = f"{joined[-1]},{p.strip()}"
        else:
            joined.append(p)
    return joined


def _listed_point(params, name):
    """:func:`resolve_point`'s label of one name of a ``--points`` list; its refusal adds that a carbody point
    may be followed by ``,y=METRES``."""
    try:
        return resolve_point(params, name)[0]
    except InputError as e:
        raise InputError(f"{e} (a carbody point may be followed by ,y=METRES, its lateral offset)") from None


def point_labels(params, points):
    """The labels of a comma list of distinct carbody points (``railride wz --points``), each one resolved by
    :func:`resolve_point`.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    points : str
        A comma list of ``M``, ``B1``, ``B2``, ``x=METRES`` (positions from the rear end [m]) and, on a
        described vehicle, the points of its attached bodies; blanks are dropped. A ``y=METRES`` after a
        carbody point is its lateral offset (:func:`join_offsets`, :func:`resolve_floor_point`).

    Returns
    -------
    list of str

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> point_labels(PAPER_VEHICLE, "m, B1,x=3.50,")
    ['M', 'B1', 'x=3.5']
    """
    names = join_offsets([p.strip() for p in str(points).split(",") if p.strip()])
    if not names:
        raise invalid("points", repr(points), "", "a comma list of M, B1, B2 or x=METRES")
    if names[0].lower().startswith("y") and "=" in names[0]:
        raise invalid("point", repr(names[0]), "", "a lateral offset after a carbody point: M,y=1.2 (a floor point "
                      "off the centre line)")
    labels = [resolve_floor_point(params, p)[0] if "," in p else _listed_point(params, p) for p in names]
    for label in labels:
        if labels.count(label) > 1:
            raise invalid("points", repr(points), "", f"each point once ({label} is repeated)")
    return labels


def _attached(params):
    """The named points of attached bodies, by lower-case name: none on the paper's coach (no model built)."""
    vehicle = as_vehicle(params)
    if not vehicle.vertical_extensions:
        return {}
    return {name.lower(): value for name, value in build_model(vehicle).named_points.items()}


def observation_matrix(params, xs):
    """Rows ``c(x)`` with ``uc(x) = c(x)·p`` (docs/theory/model.md §1, §9).

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    xs : array_like
        Positions from the rear end [m].

    Returns
    -------
    ndarray, shape (len(xs), n)
        ``n`` coordinates (15 for the paper's coach).
    """
    vehicle = as_vehicle(params)
    if vehicle.vertical_extensions:
        return build_model(vehicle).carbody_rows(xs)
    lc = vehicle.parameters.carbody_length
    xs = np.atleast_1d(np.asarray(xs, dtype=float))
    c = np.zeros((xs.size, N_DOF))
    c[:, index("zc")] = 1.0
    c[:, index("theta_c")] = xs - lc / 2
    c[:, index("Tc")] = mode_shape(xs, lc)
    return c


def point_rows(params, points):
    """Labels, positions [m] and observation rows of output points, attached bodies included.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    points : sequence of str or float
        See :func:`resolve_point`.

    Returns
    -------
    labels : tuple of str
    xs : ndarray, shape (npts,)
        Positions along the carbody [m].
    rows : ndarray, shape (npts, n)
        ``u = rows · p``: the displacement of each point.

    Examples
    --------
    >>> from railride.model.vehicle import Passenger, Vehicle
    >>> v = Vehicle(passengers=(Passenger(13.2, mass=60.0),))
    >>> labels, xs, rows = point_rows(v, ["M", "seat:1", "passenger:1"])
    >>> labels, rows.shape
    (('M', 'seat:1', 'passenger:1'), (3, 16))
    """
    resolved = [resolve_point(params, p) for p in points]
    labels = tuple(r[0] for r in resolved)
    xs = np.array([r[1] for r in resolved], dtype=float)
    attached = _attached(params)
    if not attached:
        return labels, xs, observation_matrix(params, xs)
    model = build_model(params)
    rows = [model.row(attached[lab][0]) if lab in attached else model.carbody_rows(x)[0] for lab, x in resolved]
    return labels, xs, np.array(rows).reshape(len(resolved), model.n_dof)


_ROWS = {}
"""Observation rows of :func:`carbody_rows` by ``(carbody_length, carbody_semi_wheelbase, points)``."""


def carbody_rows(params, points):
    """The observation rows ``c(x)`` of carbody points: ``point_rows(params, points)[2]``, read-only.

    For the paper's coach (no ``Vehicle.vertical_extensions``) computed once per carbody
    geometry (the rows depend on ``lc`` and ``ac`` only, docs/theory/model.md §2), so a parameter study builds
    them once.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    points : tuple of str or float
        Carbody points, see :func:`resolve_point`.

    Returns
    -------
    ndarray, shape (npts, n_dof)
        Displacement of each point per generalised coordinate [m/m or m/rad].

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> carbody_rows(PAPER_VEHICLE, ("M", "B1")).shape
    (2, 15)
    """
    vehicle = as_vehicle(params)
    if vehicle.vertical_extensions:
        return point_rows(vehicle, points)[2]
    p = vehicle.parameters
    key = (p.carbody_length, p.carbody_semi_wheelbase, tuple(points))
    rows = _ROWS.get(key)
    if rows is None:
        rows = point_rows(vehicle, points)[2]
        rows.flags.writeable = False
        if len(_ROWS) >= 64:
            _ROWS.clear()
        _ROWS[key] = rows
    return rows


def resolve_floor_point(params, point):
    """Name, position along the carbody [m] and lateral offset [m] of a carbody floor point (module notes).

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    point : str or float
        A carbody point of :func:`resolve_point` (``"M"``, ``"B1"``, ``"B2"``, ``"x=METRES"`` or a
        number), optionally followed by ``,y=METRES``: the lateral offset from the centre line [m],
        positive to the left, within the carbody's half-width (``[lateral.carbody] half_width``,
        which needs the vehicle's lateral set). Attached bodies' points are not floor points.

    Returns
    -------
    (str, float, float)
        The label (``"M"``, ``"M,y=1.2"``), the position from the rear end [m] and ``y`` [m].

    Raises
    ------
    InputError
        One line: the point is not a carbody point, ``y`` is not a number or outside the
        half-width, or ``y ≠ 0`` on a vehicle without a lateral set.

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> from railride.model.vehicle import Vehicle
    >>> coach = Vehicle(lateral=PAPER_COACH)
    >>> resolve_floor_point(coach, "B1,y=1.2")
    ('B1,y=1.2', 22.7, 1.2)
    >>> resolve_floor_point(coach, "M")
    ('M', 13.2, 0.0)
    """
    vehicle = as_vehicle(params)
    base, y = point, 0.0
    text = None
    if isinstance(point, str):
        m = _Y_RE.match(point.strip())
        if m:
            base, text = m.group(1), m.group(2).strip()
            try:
                y = float(text)
            except ValueError:
                raise invalid("point", repr(point), "", "a carbody point M, B1, B2 or x=METRES, optionally "
                              "followed by ,y=METRES") from None
    try:
        label, x = resolve_point(vehicle, base)
    except InputError:
        if not (isinstance(point, str) and "," in point):
            raise
        raise invalid("point", repr(point), "", "a carbody point M, B1, B2 or x=METRES, followed by at most one "
                      ",y=METRES (the lateral offset from the centre line)") from None
    if label in _attached(vehicle):
        raise invalid("point", repr(point), "", "a carbody floor point: M, B1, B2 or x=METRES, optionally followed "
                      "by ,y=METRES (attached bodies have no lateral response)")
    if text is None:
        return label, x, 0.0
    if not math.isfinite(y):
        raise invalid("point y", text, "m", "a finite lateral offset from the centre line")
    if vehicle.lateral is None:
        if y != 0.0:
            raise invalid("point y", y, "m", "0 on a vehicle without a lateral set (a floor point off the centre "
                          "line moves with the carbody's roll: give the vehicle [lateral.*] sections, railride "
                          "params --preset paper-lateral)")
        return f"{label},y=0", x, 0.0
    half = vehicle.lateral.carbody_half_width
    if abs(y) > half:
        raise invalid("point y", y, "m", f"-{half:g} <= y <= {half:g} m, within the carbody's half-width "
                      "([lateral.carbody] half_width)")
    return f"{label},y={y:g}", x, y
