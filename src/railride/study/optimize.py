"""Bounded search for the parameter set that minimises the maximum of a ride index over speed and points.

The objective is ``J(p) = max_{v, x} I(p, v, x)`` of one index ``I`` (any output of
the study engine, :data:`railride.frequency.sweep.ALL_QUANTITIES`: Wz RQ, Wz RC, the
RMS, and the EN 12299 / ISO 2631-1 vertical indices ``wb_rms``, ``cc_z``, ``a_zp95``, ``nmv_z``,
``a_w``, docs/theory/predicted-comfort.md, the lateral plane's, and with a seat EN 12299's seated ``nva``,
docs/theory/lateral-comfort.md §5) over the
speeds and over one or several carbody points (``"worst"``: every
:data:`WORST_STEP_M` along the carbody), evaluated by the study engine
(:class:`railride.frequency.sweep.SweepEngine`, solver "auto"), optionally
subject to the suspension's working space (docs/theory/suspension-stroke.md): the
static deflection of each stage within bounds and its 3σ dynamic stroke below a
limit (:mod:`railride.frequency.suspension`), enforced by an exact penalty
(``J + PENALTY · J(base) · Σ relative violations``), so the search stays
gradient-free. A maximum over speeds has kinks where the
worst speed changes, so the search uses no gradients: scrambled Sobol'
points over the box (plus the base vehicle) choose the start, then
Nelder–Mead with bounds (:func:`scipy.optimize.minimize`) refines it, both in
coordinates scaled to the unit box.

The sensitivity at the optimum is reported as one-sided differences of
``J`` for a step of 1 % of each parameter's range in each direction (both
``>= 0`` at a local minimum; a negative one points out of the box through
an active bound) and the elasticity ``(p/J) ∂J/∂p``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize
from scipy.stats import qmc

from ..comfort.indices import ALIASES, SEATED, comfort_index
from ..errors import InputError, invalid
from ..frequency.suspension import STAGES, static_deflections, stroke_sigmas
from ..frequency.sweep import ALL_QUANTITIES, SweepEngine
from ..model.points import resolve_point
from ..model.vehicle import as_vehicle, variable_names, variable_unit
from ..units import DIMENSIONLESS
from .design import base_value, parameter_set

__all__ = ["OptimizationResult", "bounded_minimize", "minimize_max_wz", "minimize_max_index", "resolve_points",
           "resolve_index", "check_seat", "local_sensitivity", "start_points"]

SENSITIVITY_STEP = 0.01
"""Step of the differences at the optimum, as a fraction of each parameter's range."""

WORST_STEP_M = 0.25
"""Spacing of the carbody positions of ``points="worst"`` [m], both ends included."""

PENALTY = 100.0
"""Weight of the constraint violations: a 1 % violation costs as much as ``J(base)``."""

SATISFIED_RTOL = 1e-3
"""A constraint counts as met within this relative tolerance (the penalised search's resolution)."""

def local_sensitivity(objective, x_opt, j_opt, lo, hi):
    """Per parameter at the optimum: the change of ``J`` for ±:data:`SENSITIVITY_STEP` of its range, the
    elasticity ``(p/J) ∂J/∂p`` (central difference where both steps stay inside the bounds, else one-sided)
    and which bound it sits on.

    Parameters
    ----------
    objective : callable
        ``J(x)``.
    x_opt : numpy.ndarray
        The optimum.
    j_opt : float
        ``J(x_opt)``.
    lo, hi : numpy.ndarray
        The bounds.

    Returns
    -------
    list of dict
        ``delta_up``, ``delta_down`` (NaN where the step would leave the bounds), ``elasticity`` (NaN for
        ``J = 0``) and ``bound`` (``"lower"``, ``"upper"`` or ``""``).

    Examples
    --------
    >>> s = local_sensitivity(lambda x: float(x[0] ** 2), np.array([1.0]), 1.0, np.array([0.0]), np.array([2.0]))
    >>> round(s[0]["elasticity"], 6), s[0]["bound"]
    (2.0, '')
    """
    sens = []
    for i in range(len(x_opt)):
        h = SENSITIVITY_STEP * (hi[i] - lo[i])
        up, down = x_opt.copy(), x_opt.copy()
        up[i], down[i] = min(x_opt[i] + h, hi[i]), max(x_opt[i] - h, lo[i])
        j_up = objective(up) if up[i] > x_opt[i] else np.nan
        j_down = objective(down) if down[i] < x_opt[i] else np.nan
        if np.isfinite(j_up) and np.isfinite(j_down):
            slope = (j_up - j_down) / (up[i] - down[i])
        elif np.isfinite(j_up):
            slope = (j_up - j_opt) / (up[i] - x_opt[i])
        else:
            slope = (j_opt - j_down) / (x_opt[i] - down[i])
        at = "lower" if x_opt[i] <= lo[i] + 1e-9 * (hi[i] - lo[i]) else (
            "upper" if x_opt[i] >= hi[i] - 1e-9 * (hi[i] - lo[i]) else "")
        sens.append({"delta_up": float(j_up - j_opt), "delta_down": float(j_down - j_opt),
                     "elasticity": float(slope * x_opt[i] / j_opt) if j_opt else float("nan"), "bound": at})
    return sens


def resolve_index(index, seated=False):
    """The engine output an objective names: ``"rq"``/``"rc"`` (Wz) or any of ``ALL_QUANTITIES``; with ``seated``
    also a seated index (``nva``, which needs a seat).

    Parameters
    ----------
    index : str
    seated : bool
        Whether the seated indices (:data:`railride.comfort.indices.SEATED`) are allowed.

    Returns
    -------
    str

    Examples
    --------
    >>> resolve_index("RQ"), resolve_index("rms"), resolve_index("NVA", seated=True)
    ('wz_rq', 'rms', 'nva')
    """
    key = str(index).strip().lower()
    key = ALIASES.get(key, key)
    if key in SEATED and not seated:
        raise invalid("index", repr(index), "", f"rq, rc or one of {', '.join(ALL_QUANTITIES)} ({key}: it needs a "
                      "seat transmissibility, seat=)")
    if key not in ALL_QUANTITIES + (SEATED if seated else ()):
        raise invalid("index", repr(index), "", f"rq, rc or one of {', '.join(ALL_QUANTITIES)}"
                      + (f", {', '.join(SEATED)}" if seated else ""))
    return key


def check_seat(indices, seat, field="seat"):
    """Refuse, in one line, a seated index without a seat and a seat without a seated index.

    Parameters
    ----------
    indices : sequence of str
        The engine outputs asked for (resolved keys).
    seat : SeatTransmissibility or None
        The seat given.
    field : str
        How the refusal of a seat without a seated index names the seat.

    Examples
    --------
    >>> check_seat(["wz_rq"], None)
    """
    seated = [q for q in indices if q in SEATED]
    if seated and seat is None:
        raise invalid("index", ", ".join(seated), "", f"{', '.join(seated)} with a seat transmissibility only "
                      "(seat=, --seat FILE)")
    if seat is not None and not seated:
        raise invalid(field, repr(getattr(seat, "name", seat)), "", f"only with a seated index ({', '.join(SEATED)}): "
                      f"{', '.join(indices)} is rated on the floor")


def resolve_points(base, points):
    """Labels of the carbody points of an objective.

    Parameters
    ----------
    base : Vehicle or VehicleParameters
    points : str or sequence of str
        ``"M"``, ``"B1"``, ``"B2"``, ``"x=METRES"``, ``"seat:N"``, a comma list of them,
        ``"worst"`` (every :data:`WORST_STEP_M` from end to end) or ``"seats"`` (the seat
        surface of every passenger of a described vehicle, docs/guide/vehicle.md).

    Returns
    -------
    list of str

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> resolve_points(PAPER_VEHICLE, "m, B2")
    ['M', 'B2']
    >>> len(resolve_points(PAPER_VEHICLE, "worst"))
    107
    """
    items = [p.strip() for p in points.split(",")] if isinstance(points, str) else list(points)
    items = [p for p in items if str(p).strip()]
    if not items:
        raise invalid("point", repr(points), "", "M, B1, B2, x=METRES, a comma list of them, or worst")
    out = []
    for p in items:
        if str(p).strip().lower() == "worst":
            lc = base.carbody_length
            xs = np.arange(0.0, lc + 1e-9, WORST_STEP_M)
            xs = np.append(xs, lc) if lc - xs[-1] > 1e-9 else xs
            out += [f"x={x:.9g}" for x in xs]
        elif str(p).strip().lower() == "seats":
            out += _seats(base)
        else:
            out.append(resolve_point(base, p)[0])
    return list(dict.fromkeys(out))


def _seats(base):
    """The ``seat:N`` points of a described vehicle; InputError when it has no passenger."""
    from ..model.vehicle import build_model

    seats = [n for n in build_model(base).named_points if n.lower().startswith("seat:")]
    if not seats:
        raise InputError("point = 'seats' is invalid: the vehicle has no passenger ([[vehicle.passenger]] in its "
                         "file); allowed are M, B1, B2, x=METRES or worst")
    return seats


def _constraint_list(static_bounds, stroke_limits):
    """``[(kind, stage, low, high)]`` from the two constraint dicts, validated."""
    out = []
    for stage, bounds in (static_bounds or {}).items():
        if stage not in STAGES:
            raise invalid("static deflection stage", repr(stage), "", ", ".join(STAGES))
        lo, hi = (float(b) for b in bounds)
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
            raise invalid(f"static deflection {stage}", f"{lo}:{hi}", "m", "LOW:HIGH with 0 <= LOW < HIGH")
        out.append(("static_deflection", stage, lo, hi))
    for stage, limit in (stroke_limits or {}).items():
        if stage not in STAGES:
            raise invalid("stroke stage", repr(stage), "", ", ".join(STAGES))
        lim = float(limit)
        if not (np.isfinite(lim) and lim > 0):
            raise invalid(f"stroke limit {stage}", lim, "m", "a finite number > 0")
        out.append(("stroke_3sigma", stage, 0.0, lim))
    return out


def start_points(x0, lo, hi, n_start, seed):
    """The starting points of a bounded search in the unit cube ``(x − lo)/(hi − lo)``: ``x0`` (clipped to the
    bounds) if given, then ``n_start`` scrambled Sobol' points (a power of 2), else the centre.

    Parameters
    ----------
    x0 : array_like or None
        A start in physical units.
    lo, hi : ndarray
        The bounds.
    n_start : int
        Sobol' points, a power of 2 or 0.
    seed : int
        Seed of the scrambling.

    Returns
    -------
    list of ndarray

    Examples
    --------
    >>> len(start_points(None, np.zeros(2), np.ones(2), 4, 0)), start_points(None, np.zeros(2), np.ones(2), 0, 0)
    (4, [array([0.5, 0.5])])
    """
    starts = []
    if x0 is not None:
        starts.append(np.clip((np.asarray(x0, dtype=float) - lo) / (hi - lo), 0.0, 1.0))
    if n_start:
        m = int(n_start).bit_length() - 1
        if 2**m != n_start:
            raise invalid("n_start", n_start, "", "a power of 2 (Sobol' points) or 0")
        starts.extend(qmc.Sobol(lo.size, scramble=True, rng=np.random.default_rng(seed)).random_base2(m))
    if not starts:
        starts.append(np.full(lo.size, 0.5))
    return starts


def bounded_minimize(fun, lower, upper, x0=None, n_start=16, seed=0, xatol=1e-4, fatol=1e-7, maxiter=400):
    """Minimise ``fun(x)`` over the box ``lower <= x <= upper`` without gradients.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> float`` with ``x`` in physical units.
    lower, upper : array_like, shape (d,)
    x0 : array_like, optional
        A point tried beside the Sobol' screening (clipped into the box).
    n_start : int
        Sobol' screening points (a power of 2; 0 for none).
    seed : int
        Seed of the scrambled Sobol' points.
    xatol : float
        Tolerance on the solution, as a fraction of each range.
    fatol : float
        Tolerance on ``fun``.
    maxiter : int
        Nelder–Mead iterations.

    Returns
    -------
    scipy.optimize.OptimizeResult
        ``x`` in physical units, ``fun``, ``nfev`` (all evaluations), ``success``.

    Examples
    --------
    >>> r = bounded_minimize(lambda x: (x[0] - 0.25) ** 2 + abs(x[1] + 1), [0, -2], [1, 2])
    >>> np.round(r.x, 3).tolist()
    [0.25, -1.0]
    """
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    if lo.shape != hi.shape or lo.ndim != 1 or not np.all(hi > lo):
        raise invalid("bounds", f"{lo.tolist()}..{hi.tolist()}", "", "low < high for every parameter")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise invalid("seed", seed, "", "an integer >= 0")
    d = lo.size
    count = [0]

    def f_unit(u):
        count[0] += 1
        return float(fun(lo + np.clip(u, 0.0, 1.0) * (hi - lo)))

    starts = start_points(x0, lo, hi, n_start, seed)
    values = [f_unit(u) for u in starts]
    u0 = starts[int(np.argmin(values))]
    simplex = [u0]
    for i in range(d):
        u = u0.copy()
        u[i] = u[i] + 0.1 if u[i] + 0.1 <= 1.0 else u[i] - 0.1
        simplex.append(u)
    res = optimize.minimize(f_unit, u0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                            options={"xatol": xatol, "fatol": fatol, "maxiter": maxiter,
                                     "initial_simplex": np.array(simplex)})
    u_best = np.clip(res.x, 0.0, 1.0)
    return optimize.OptimizeResult(x=lo + u_best * (hi - lo), fun=float(res.fun), nfev=count[0],
                                   success=bool(res.success), message=str(res.message), nit=res.nit)


@dataclass(frozen=True)
class OptimizationResult:
    """The optimum of ``max over speed of Wz`` and how it compares with the base vehicle.

    Attributes
    ----------
    names, units : tuple of str
    bounds : tuple of (float, float)
    base_values, optimum_values : tuple of float
    objective_base, objective_optimum : float
        ``max_v Wz`` of the base vehicle and at the optimum (``SweepEngine``, solver "auto").
    objective_reference : float
        The optimum re-evaluated with :func:`railride.frequency.sweep.speed_sweep`.
    speeds_kmh, base_curve, optimum_curve : ndarray
        The index against speed at the optimum's worst point, for the base vehicle and the optimum.
    point : str
        The worst point at the optimum (where ``J`` is reached).
    index : str
        The engine output minimised (``"wz_rq"``, ``"wz_rc"``, ``"rms"``, …).
    sensitivity : tuple of dict
        Per parameter: ``delta_up``, ``delta_down`` (change of J for ±1 % of the
        range), ``elasticity`` and ``bound`` ("lower", "upper" or "").
    n_evaluations : int
    success : bool
    message : str
    points : tuple of str
        The points the maximum is taken over.
    base_point : str
        The worst point of the base vehicle.
    constraints : tuple of dict
        Per constraint: ``kind`` ("static_deflection" or "stroke_3sigma"), ``stage``, ``low``,
        ``high`` [m], ``base``, ``optimum`` [m] and ``satisfied`` (at the optimum, within
        :data:`SATISFIED_RTOL`). With constraints, ``sensitivity`` is that of the penalised objective.
    seat : str
        The seat of a seated index (its ``describe`` line); empty for a floor index.
    """

    names: tuple
    units: tuple
    bounds: tuple
    base_values: tuple
    optimum_values: tuple
    objective_base: float
    objective_optimum: float
    objective_reference: float
    speeds_kmh: np.ndarray
    base_curve: np.ndarray
    optimum_curve: np.ndarray
    point: str
    index: str
    sensitivity: tuple
    n_evaluations: int
    success: bool
    message: str
    points: tuple = ()
    base_point: str = ""
    constraints: tuple = ()
    seat: str = ""

    @property
    def improvement(self) -> float:
        """``J(base) − J(optimum)``: positive when the optimum is better (lower) [unit of the index]."""
        return self.objective_base - self.objective_optimum

    @property
    def improvement_percent(self) -> float:
        """:attr:`improvement` in % of ``J(base)``: positive when the optimum is lower."""
        return 100.0 * self.improvement / self.objective_base

    @property
    def change(self) -> float:
        """``J(optimum) − J(base)``: negative when the optimum is lower [unit of the index]."""
        return self.objective_optimum - self.objective_base

    @property
    def label(self) -> str:
        """Display name of the index minimised."""
        return comfort_index(self.index).label

    def to_pandas(self):
        """One row per parameter: bounds, base, optimum and the sensitivity there."""
        import pandas as pd

        return pd.DataFrame([{"parameter": n, "unit": u, "low": b[0], "high": b[1], "base": x0, "optimum": x,
                              **s} for n, u, b, x0, x, s in zip(self.names, self.units, self.bounds, self.base_values,
                                                                 self.optimum_values, self.sensitivity)])

    def to_dict(self):
        """JSON-able summary (the ``railride optimize --json`` schema); a parameter's own numbers are in its
        ``unit``, the rest in ``units``."""
        unit = comfort_index(self.index).unit
        return {
            "index": self.index, "point": self.point, "points": list(self.points), "base_point": self.base_point,
            "speeds_kmh": [float(v) for v in self.speeds_kmh],
            "objective": f"max over speed and {_points_text(self.points)} of {self.label}",
            "base": float(self.objective_base), "optimum": float(self.objective_optimum),
            "optimum_reference_engine": float(self.objective_reference),
            "improvement": float(self.improvement), "improvement_percent": float(self.improvement_percent),
            "change": float(self.change),
            "constraints": [{k: _json_value(v) for k, v in c.items()} for c in self.constraints],
            "parameters": [{"name": n, "unit": u, "low": b[0], "high": b[1], "base": float(x0), "optimum": float(x),
                            **{k: _json_value(v) for k, v in s.items()},
                            "units": {"delta_up": unit, "delta_down": unit, "elasticity": DIMENSIONLESS}}
                           for n, u, b, x0, x, s in zip(self.names, self.units, self.bounds, self.base_values,
                                                        self.optimum_values, self.sensitivity)],
            "n_evaluations": int(self.n_evaluations), "success": bool(self.success), "message": self.message,
            **({"seat": self.seat} if self.seat else {}),
            "units": {"base": unit, "optimum": unit, "optimum_reference_engine": unit, "improvement": unit,
                      "change": unit, "improvement_percent": "%", "n_evaluations": DIMENSIONLESS},
        }

    def summary_lines(self, method="paper"):
        """The lines ``railride optimize`` prints above its table: the objective, each constraint, the columns.

        Parameters
        ----------
        method : {"paper", "rms"}
            The Wz form the optimum was found with (named for a Wz index).

        Returns
        -------
        list of str
        """
        form = f" ({method} form: railride wz --help)" if self.index.startswith("wz") else ""
        over = self.point if len(self.points) == 1 else (
            f"{len(self.points)} points (worst: base {self.base_point}, optimum {self.point})")
        word = "lower" if self.change < 0 else "higher" if self.change > 0 else "unchanged"
        check = ("checked with the batched solver" if comfort_index(self.index).direction == "z" and
                 comfort_index(self.index).position == "floor" else
                 "re-evaluated at its point alone (the lateral plane has one solver)")
        lines = [f"minimise max over {len(self.speeds_kmh)} speeds of {self.label}{form} at {over}: "
                 f"base {self.objective_base:.4f} -> optimum {self.objective_optimum:.4f} "
                 f"(change {self.change:+.4f}, {-self.improvement_percent:+.2f} %: {word}; optimum {check}: "
                 f"{self.objective_reference:.4f}), {self.n_evaluations} evaluations"]
        if self.seat:
            lines.append(self.seat)
        for c in self.constraints:
            static = c["kind"] == "static_deflection"
            bound = f"{c['low']:.4g}..{c['high']:.4g} m" if static else f"<= {c['high']:.4g} m"
            lines.append(f"constraint {c['stage']} {'static deflection' if static else '3-sigma stroke'} {bound}: "
                         f"base {c['base']:.4g} m, optimum {c['optimum']:.4g} m "
                         f"({'met' if c['satisfied'] else 'NOT met'})")
        return lines + ["delta_up/delta_down: change of the maximum for +/-1 % of the range; elasticity (p/J) dJ/dp"]

    def plot(self, ax=None):
        """Wz against speed, base vehicle and optimum."""
        from .plots import optimum_plot

        return optimum_plot(self, ax=ax)


def _points_text(points):
    """``"M"``, ``"M, B1, B2"`` or ``"107 carbody positions"``: what the maximum is taken over."""
    points = list(points)
    if len(points) > 4:
        return f"{len(points)} carbody positions"
    return ", ".join(points) if points else "the point"


def _json_value(v):
    """A float for JSON; ``None`` (null) for NaN, e.g. ``delta_up`` of a parameter that sits on its upper bound."""
    if isinstance(v, (float, np.floating)):
        return float(v) if np.isfinite(v) else None
    return v


def _check_bounds(base, bounds):
    if not bounds:
        raise InputError("no parameter to optimise: give at least one NAME=LOW:HIGH")
    allowed = variable_names(base)
    names = list(bounds)
    for n in names:
        if n not in allowed:
            raise InputError(f"unknown parameter '{n}': allowed are {', '.join(allowed)}")
        lo, hi = (float(b) for b in bounds[n])
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise invalid(n, f"{lo}:{hi}", variable_unit(n), "bounds LOW:HIGH with LOW < HIGH")
        for v in (lo, hi):
            base.replace(**{n: v})
    if "bending_frequency" in names and "bending_stiffness" in names:
        raise InputError("bending_frequency and bending_stiffness were both given: optimise one of them")
    return names


def minimize_max_wz(base, bounds, speeds_kmh, point="M", index="rq", track="low", method="paper", seed=0,
                    n_start=16, xatol=1e-3, maxiter=300) -> OptimizationResult:
    """The bounded parameter set with the smallest maximum of Wz over speed at one point.

    :func:`minimize_max_index` with one point and ``index`` "rq" or "rc".

    Parameters
    ----------
    base : Vehicle or VehicleParameters
        The base vehicle; parameters not optimised keep its values.
    bounds : dict
        ``name -> (low, high)``; names as in :class:`~railride.model.parameters.VehicleParameters`
        or ``bending_frequency`` [Hz].
    speeds_kmh : array_like
    point : str
    index : {"rq", "rc"}
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
    seed, n_start, xatol, maxiter
        See :func:`bounded_minimize`.

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> r = minimize_max_wz(PAPER_VEHICLE, {"secondary_vertical_damping": (20e3, 60e3)}, [160.0], n_start=4)
    >>> bool(r.objective_optimum <= r.objective_base)
    True
    """
    if str(index).lower() not in ("rq", "rc"):
        raise invalid("index", repr(index), "", "'rq' or 'rc'")
    return minimize_max_index(base, bounds, speeds_kmh, [point], index, track, method, seed=seed, n_start=n_start,
                              xatol=xatol, maxiter=maxiter)


def minimize_max_index(base, bounds, speeds_kmh, points=("M",), index="wz_rq", track="low", method="paper",
                       static_deflection=None, stroke_limit=None, seed=0, n_start=16, xatol=1e-3,
                       maxiter=300, seat=None) -> OptimizationResult:
    """The bounded parameter set with the smallest maximum of an index over speed and points, within constraints.

    Parameters
    ----------
    base : Vehicle or VehicleParameters
        The base vehicle; parameters not optimised keep its values.
    bounds : dict
        ``name -> (low, high)``; names as in :class:`~railride.model.parameters.VehicleParameters`
        or ``bending_frequency`` [Hz].
    speeds_kmh : array_like
        Speeds [km/h] of the maximum (and of the stroke constraint).
    points : str or sequence of str
        See :func:`resolve_points` (``"worst"``: every carbody position).
    index : str
        An engine output (:func:`resolve_index`): ``"wz_rq"`` (or ``"rq"``), ``"wz_rc"``, ``"rms"``, …, or with
        ``seat`` the seated ``"nva"``.
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
        Wz form.
    static_deflection : dict, optional
        ``stage -> (low, high)`` [m]: the static compression of every element of the stage
        (:data:`railride.frequency.suspension.STAGES`) must lie within.
    stroke_limit : dict, optional
        ``stage -> limit`` [m]: the 3σ relative displacement of every element of the stage,
        at every speed, must not exceed it.
    seed, n_start, xatol, maxiter
        See :func:`bounded_minimize`.
    seat : SeatTransmissibility, optional
        A seat on the floor at every point (:class:`railride.comfort.seat.SeatTransmissibility`): needed by,
        and only with, a seated ``index`` (``"nva"``).

    Returns
    -------
    OptimizationResult

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> r = minimize_max_index(PAPER_VEHICLE, {"secondary_vertical_stiffness": (0.6e6, 2.4e6)}, [160.0],
    ...                        "M,B1,B2", "wz_rc", static_deflection={"secondary": (0.0, 0.2)}, n_start=4)
    >>> r.constraints[0]["satisfied"], r.point in ("M", "B1", "B2")
    (True, True)
    """
    index = resolve_index(index, seated=True)
    check_seat([index], seat)
    base = as_vehicle(base)
    names = _check_bounds(base, bounds)
    labels = resolve_points(base, points)
    constraints = _constraint_list(static_deflection, stroke_limit)
    engine = SweepEngine(speeds_kmh, labels, track, method, [index], seat=seat)
    lo = np.array([float(bounds[n][0]) for n in names])
    hi = np.array([float(bounds[n][1]) for n in names])

    def values(x):
        vehicle = base if x is None else parameter_set(base, names, x)
        return engine.evaluate(vehicle)[0][:, :, 0]                             # (nv, npts)

    def measured(x):
        """Per constraint the value it bounds: largest static compression / largest 3σ stroke [m]."""
        vehicle = base if x is None else parameter_set(base, names, x)
        static = static_deflections(vehicle) if any(c[0] == "static_deflection" for c in constraints) else None
        strokes = stroke_sigmas(vehicle, engine.speeds_kmh, engine.track) \
            if any(c[0] == "stroke_3sigma" for c in constraints) else None
        out = []
        for kind, stage, low, high in constraints:
            if kind == "static_deflection":
                d = static[stage]
                out.append(float(d.max()) if d.max() > high else float(d.min()) if d.min() < low else float(d.max()))
            else:
                out.append(float(3 * strokes[stage].max()))
        return out

    def violation(vals):
        total = 0.0
        for (kind, stage, low, high), v in zip(constraints, vals):
            total += max(0.0, (v - high) / high) + (max(0.0, (low - v) / low) if low > 0 else 0.0)
        return total

    j_base = float(values(None).max())

    def objective(x):
        j = float(values(x).max())
        return j + PENALTY * j_base * violation(measured(x)) if constraints else j

    x_base = np.array([base_value(base, n) for n in names])
    res = bounded_minimize(objective, lo, hi, x0=x_base, n_start=n_start, seed=seed, xatol=xatol, maxiter=maxiter)
    x_opt = res.x
    j_opt = objective(x_opt)
    sens = local_sensitivity(objective, x_opt, j_opt, lo, hi)
    base_vals, opt_vals = values(None), values(x_opt)
    k_base, k_opt = int(np.argmax(base_vals.max(axis=0))), int(np.argmax(opt_vals.max(axis=0)))
    vehicle = parameter_set(base, names, x_opt)
    ref = SweepEngine(engine.speeds_kmh, [labels[k_opt]], engine.track, method, [index], solver="batched", seat=seat)
    j_ref = float(ref.evaluate(vehicle)[0].max())
    checks = []
    if constraints:
        m_base, m_opt = measured(None), measured(x_opt)
        for (kind, stage, low, high), b, o in zip(constraints, m_base, m_opt):
            checks.append({"kind": kind, "stage": stage, "low": low if kind == "static_deflection" else None,
                           "high": high, "base": b, "optimum": o,
                           "satisfied": bool(low * (1 - SATISFIED_RTOL) <= o <= high * (1 + SATISFIED_RTOL))})
    return OptimizationResult(
        names=tuple(names), units=tuple(variable_unit(n) for n in names),
        bounds=tuple((float(a), float(b)) for a, b in zip(lo, hi)),
        base_values=tuple(float(v) for v in x_base), optimum_values=tuple(float(v) for v in x_opt),
        objective_base=j_base, objective_optimum=float(opt_vals.max()), objective_reference=j_ref,
        speeds_kmh=engine.speeds_kmh.copy(), base_curve=base_vals[:, k_opt], optimum_curve=opt_vals[:, k_opt],
        point=labels[k_opt], index=index, sensitivity=tuple(sens), n_evaluations=res.nfev + 2 * len(names) + 3,
        success=res.success, message=res.message, points=tuple(labels), base_point=labels[k_base],
        constraints=tuple(checks), seat="" if seat is None else seat.describe())
