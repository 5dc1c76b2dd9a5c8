"""Bounded search for the stability case parameters with the largest critical speed or least damping ratio.

``railride optimize --stability CASE``: :func:`maximize_stability` minimises ``-J`` with the search every
optimisation of railride uses (:func:`railride.study.optimize.bounded_minimize`: a Sobol' screening with the
base case, then bounded Nelder–Mead in coordinates scaled to the unit box), ``J`` the critical speed or the
least damping ratio of :func:`railride.stability.outputs.evaluate_stability` over a speed range
(:mod:`railride.study.stability` for the study outputs; their notes for a set stable over the whole range).
The sensitivity at the optimum is that of :mod:`railride.study.optimize`: one-sided changes of ``J`` for
1 % of each range and the elasticity.

``railride optimize --stability CASE --subject-to INDEX<=LIMIT``: :func:`maximize_stability_subject_to`
maximises the same output of a whole vehicle subject to comfort limits (:mod:`railride.study.limits`):
the maximum of each limited index over a speed range and the carbody points, evaluated by the study
engine (:class:`railride.frequency.sweep.SweepEngine`) on the vehicle with both planes, at most its
limit. The varied keys are the case's (``dampers.yaw_damping``), set on the vehicle's lateral set
(``lateral.dampers_yaw_damping``), and the stability is that of the same vehicle
(:func:`railride.stability.cases.case_from_vehicle`). The search is SLSQP from the best feasible
Sobol' screening point (:func:`railride.study.constrained.maximize_subject_to`, whose notes say why
not a penalty); :func:`vehicle_of_case` finds the vehicle a case names.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, InputError, ParameterError, RailrideError, invalid
from ..stability.outputs import evaluate_stability, stability_output
from ..units import DIMENSIONLESS
from .optimize import SATISFIED_RTOL, bounded_minimize, local_sensitivity
from .stability import parameter_unit

__all__ = ["StabilityOptimum", "maximize_stability", "maximize_stability_subject_to", "vehicle_of_case",
           "lateral_name"]


@dataclass(frozen=True)
class StabilityOptimum:
    """The bounded case parameters that maximise a stability output over the speed range.

    Attributes
    ----------
    output : str
        The output maximised (``"critical_speed_kmh"`` or ``"least_damping"``).
    names, units : tuple of str
    bounds : tuple of (float, float)
    base_values, optimum_values : tuple of float
    objective_base, objective_optimum : float
        The output of the base case and at the optimum [its unit].
    status_base, status_optimum : str
        ``critical``, ``stable`` (the critical speed is the range's end, a lower bound) or ``unstable``.
    speeds_kmh, base_damping, optimum_damping : numpy.ndarray
        The least damping ratio against speed, base case and optimum.
    sensitivity : tuple of dict
        Per parameter: ``delta_up``, ``delta_down`` (change of the output for ±1 % of the range),
        ``elasticity`` ``(p/J) ∂J/∂p`` and ``bound`` ("lower", "upper" or "").
    n_evaluations : int
    success : bool
    message : str
    case : str
        The case's source.
    constraints : tuple of dict
        The comfort limits (:func:`maximize_stability_subject_to`; empty without them), per limit:
        ``index``, ``unit``, ``limit``, ``base`` and ``optimum`` (the maximum of the index over
        ``speeds_kmh`` of the limit and ``points``, in its unit), ``point`` and ``speed_kmh`` where the
        optimum's maximum lies, ``satisfied`` (within :data:`railride.study.optimize.SATISFIED_RTOL`),
        ``speeds_kmh`` and ``points`` it is taken over, ``track``; for a seated index (``nva``) also ``seat``, the
        seat's ``describe`` line.
    search : str
        ``"Nelder-Mead"`` (bounded, :func:`maximize_stability`) or ``"SLSQP"`` (with limits).
    """

    output: str
    names: tuple
    units: tuple
    bounds: tuple
    base_values: tuple
    optimum_values: tuple
    objective_base: float
    objective_optimum: float
    status_base: str
    status_optimum: str
    speeds_kmh: np.ndarray
    base_damping: np.ndarray
    optimum_damping: np.ndarray
    sensitivity: tuple
    n_evaluations: int
    success: bool
    message: str
    case: str = ""
    constraints: tuple = ()
    search: str = "Nelder-Mead"

    @property
    def change(self) -> float:
        """``J(optimum) − J(base)``: positive when the optimum is more stable [unit of the output]."""
        return self.objective_optimum - self.objective_base

    def to_pandas(self):
        """One row per parameter: bounds, base, optimum and the sensitivity there."""
        import pandas as pd

        return pd.DataFrame([{"parameter": n, "unit": u, "low": b[0], "high": b[1], "base": x0, "optimum": x, **s}
                             for n, u, b, x0, x, s in zip(self.names, self.units, self.bounds, self.base_values,
                                                          self.optimum_values, self.sensitivity)])

    def to_dict(self) -> dict:
        """JSON-able summary (``railride optimize --stability --json``)."""
        out = stability_output(self.output)

        def num(v):
            return float(v) if np.isfinite(v) else None

        return {
            "output": self.output, "objective": f"maximise {out.label} over {self.speeds_kmh[0]:g} to "
                                                f"{self.speeds_kmh[-1]:g} km/h",
            "case": self.case, "speeds_kmh": [float(v) for v in self.speeds_kmh],
            "base": float(self.objective_base), "optimum": float(self.objective_optimum),
            "change": float(self.change), "status_base": self.status_base, "status_optimum": self.status_optimum,
            "parameters": [{"name": n, "unit": u, "low": b[0], "high": b[1], "base": float(x0), "optimum": float(x),
                            **{k: (num(v) if isinstance(v, float) else v) for k, v in s.items()}}
                           for n, u, b, x0, x, s in zip(self.names, self.units, self.bounds, self.base_values,
                                                        self.optimum_values, self.sensitivity)],
            "n_evaluations": int(self.n_evaluations), "success": bool(self.success), "message": self.message,
            "search": self.search,
            "constraints": [{k: (list(v) if isinstance(v, tuple) else v) for k, v in c.items()}
                            for c in self.constraints],
            "units": {"base": out.unit, "optimum": out.unit, "change": out.unit, "delta_up": out.unit,
                      "delta_down": out.unit, "elasticity": DIMENSIONLESS, "n_evaluations": DIMENSIONLESS},
        }

    def summary_lines(self):
        """The lines ``railride optimize --stability`` prints above its table."""
        out = stability_output(self.output)
        unit = f" {out.unit_label}" if out.unit != DIMENSIONLESS else ""

        def shown(value, status):
            if self.output == "critical_speed_kmh" and status == "stable":
                return f">= {value:.4g}{unit} (stable over the range)"
            if self.output == "critical_speed_kmh" and status == "unstable":
                return f"<= {value:.4g}{unit} (unstable from its first speed)"
            return f"{value:.4g}{unit}"

        lines = [f"maximise {out.label} over {len(self.speeds_kmh)} speeds, {self.speeds_kmh[0]:g} to "
                 f"{self.speeds_kmh[-1]:g} km/h, of {self.case}: base {shown(self.objective_base, self.status_base)} "
                 f"-> optimum {shown(self.objective_optimum, self.status_optimum)} (change {self.change:+.4g}{unit}), "
                 f"{self.n_evaluations} evaluations" + (f" ({self.search})" if self.constraints else "")]
        for c in self.constraints:
            u = "" if c["unit"] == DIMENSIONLESS else f" {c['unit']}"
            v = c["speeds_kmh"]
            lines.append(f"subject to max of {c['index']} over {len(v)} speeds, {v[0]:g} to {v[-1]:g} km/h, at "
                         f"{', '.join(c['points'])} <= {c['limit']:g}{u}: base {c['base']:.4f}{u}, optimum "
                         f"{c['optimum']:.4f}{u} at {c['point']}, {c['speed_kmh']:g} km/h "
                         f"({'met' if c['satisfied'] else 'NOT met'})" + (f"; {c['seat']}" if c.get("seat") else ""))
        note = "delta_up/delta_down: change of the output for +/-1 % of the range; elasticity (p/J) dJ/dp"
        if self.constraints:
            note += " (of the output alone: a gain there may be one a limit forbids)"
        return lines + [note]

    def plot(self, ax=None):
        """The least damping ratio against speed, base case and optimum."""
        from .plots import stability_optimum_plot

        return stability_optimum_plot(self, ax=ax)


def maximize_stability(case, bounds, speeds_kmh, output="critical_speed_kmh", seed=0, n_start=16, xatol=1e-3,
                       maxiter=300) -> StabilityOptimum:
    """The bounded case parameters with the largest critical speed (or least damping ratio) over a speed range.

    Minimises ``-J`` by :func:`railride.study.optimize.bounded_minimize` (a Sobol' screening and the base case
    choose the start, then bounded Nelder–Mead), ``J`` the output of :func:`~railride.stability.outputs.evaluate_stability` (the critical
    speed of a set stable over the whole range is the range's end: the search stops improving there, and
    the result's status says so).

    Parameters
    ----------
    case : StabilityCase
        The base case; parameters not optimised keep its values.
    bounds : dict
        ``"section.key" -> (low, high)`` (SI units, as in the case file).
    speeds_kmh : array_like
        The speed range [km/h], increasing.
    output : str
        ``"critical_speed_kmh"`` (alias ``"critical_speed"``) or ``"least_damping"``.
    seed, n_start, xatol, maxiter
        See :func:`~railride.study.optimize.bounded_minimize`.

    Returns
    -------
    StabilityOptimum

    Examples
    --------
    >>> from railride.stability.cases import resolve_case
    >>> r = maximize_stability(resolve_case("bogie_fixed_frame"), {"secondary.yaw_damping": (0.1e6, 0.4e6)},
    ...                        range(20, 801, 10), n_start=4, maxiter=30)
    >>> r.objective_optimum >= r.objective_base
    True
    """
    out = stability_output(output)
    names, units, lo, hi = _check_bounds(case, bounds)
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))    # checked by the first evaluation

    def evaluate(x):
        c = case if x is None else case.replace(**{n: float(v) for n, v in zip(names, x)})
        return evaluate_stability(c.system, speeds)

    def objective(x):
        return evaluate(x).value(out.key)

    base = evaluate(None)
    x_base = np.array([case.to_dict()[n] for n in names])
    res = bounded_minimize(lambda x: -objective(x), lo, hi, x0=np.clip(x_base, lo, hi), n_start=n_start, seed=seed,
                           xatol=xatol, maxiter=maxiter)
    x_opt = res.x
    best = evaluate(x_opt)
    j_opt = best.value(out.key)
    sens = local_sensitivity(objective, x_opt, j_opt, lo, hi)
    return StabilityOptimum(
        output=out.key, names=tuple(names), units=units,
        bounds=tuple((float(a), float(b)) for a, b in zip(lo, hi)), base_values=tuple(float(v) for v in x_base),
        optimum_values=tuple(float(v) for v in x_opt), objective_base=base.value(out.key), objective_optimum=j_opt,
        status_base=base.critical.status, status_optimum=best.critical.status, speeds_kmh=speeds,
        base_damping=base.damping, optimum_damping=best.damping, sensitivity=tuple(sens),
        n_evaluations=res.nfev + 2 * len(names) + 2, success=res.success, message=res.message, case=case.source)


def _check_bounds(case, bounds):
    """``(names, units, low, high)`` of ``bounds`` on the keys of ``case``; every bound builds a valid case."""
    if not bounds:
        raise InputError("no parameter to optimise: give at least one NAME=LOW:HIGH")
    units = case.parameter_units()
    names = list(bounds)
    for n in names:
        if n not in units:
            raise InputError(f"unknown parameter '{n}' of the {case.kind} case {case.source}: allowed are "
                             + ", ".join(units))
        lo, hi = (float(b) for b in bounds[n])
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise invalid(n, f"{lo}:{hi}", parameter_unit(units[n]), "bounds LOW:HIGH with LOW < HIGH")
        for v in (lo, hi):
            case.replace(**{n: v})
    lo = np.array([float(bounds[n][0]) for n in names])
    hi = np.array([float(bounds[n][1]) for n in names])
    return names, tuple(parameter_unit(units[n]) for n in names), lo, hi


def lateral_name(key):
    """The name of a vehicle case's key (``"dampers.yaw_damping"``) on the vehicle: ``"lateral.dampers_yaw_damping"``.

    Parameters
    ----------
    key : str
        A key of ``StabilityCase.parameter_units`` of a vehicle case,
        ``section.key``.

    Returns
    -------
    str
        The dotted name ``Vehicle.replace`` and a ride study take.

    Examples
    --------
    >>> lateral_name("dampers.yaw_series_stiffness")
    'lateral.dampers_yaw_series_stiffness'
    """
    from ..model.lateral_vehicle import vehicle_fields

    sec, _, k = str(key).partition(".")
    f = vehicle_fields().get((sec, k))
    if f is None:
        raise invalid("parameter", repr(key), "", "a key of a vehicle case as section.key, e.g. dampers.yaw_damping")
    return f"lateral.{f.name}"


def vehicle_of_case(name, folder=None):
    """The vehicle with both planes that ``--stability NAME`` names, for a comfort limit, and its track.

    A vehicle file with ``[lateral.*]`` sections is read as it is (its track too). A vehicle case (a
    shipped case such as ``paper_coach``, or a case file of kind vehicle) has the lateral plane only: it
    becomes the paper's coach carrying that lateral set, which holds when the masses and half-distances
    it shares with the vertical parameters are the paper's
    (:data:`~railride.model.lateral_vehicle.SHARED_WITH_VERTICAL`); otherwise the refusal is one line.

    Parameters
    ----------
    name : str or Path
        As :func:`railride.stability.cases.resolve_case` takes it.
    folder : str or Path, optional
        Where a relative file name is looked for.

    Returns
    -------
    Config
        The vehicle and the track of its file (the built-in low track for a case).

    Examples
    --------
    >>> cfg = vehicle_of_case("paper_coach")
    >>> cfg.vehicle.lateral.dampers_yaw_damping, cfg.track.name
    (205714.0, 'low')
    """
    from pathlib import Path

    from ..config import Config, load_config, read_toml
    from ..model.vehicle import Vehicle
    from ..stability.cases import resolve_case

    case = resolve_case(name, folder, field="--stability")
    if case.kind != "vehicle":
        raise invalid("--stability", repr(str(name)), "", f"a whole vehicle for a comfort limit (this is a {case.kind} "
                      "case, without a carbody floor to rate): a vehicle file with [lateral.*] sections or paper_coach",
                      ConfigError)
    path = Path(name) if folder is None or Path(name).is_absolute() else Path(folder) / name
    if path.is_file():
        data = read_toml(path)
        if "case" not in data and ("lateral" in data or "vehicle" in data):
            return load_config(path)
    try:
        vehicle = Vehicle(lateral=case.vehicle)
    except ParameterError as exc:
        raise ConfigError(f"--stability {name}: a comfort limit needs the vertical vehicle too, and this case has "
                          f"the lateral plane only ({exc}): give a vehicle file with both planes (railride params "
                          "--preset paper-lateral writes one)") from None
    return Config(vehicle=vehicle)


def maximize_stability_subject_to(vehicle, bounds, speeds_kmh, subject_to, comfort_speeds_kmh, points=("M", "B1", "B2"),
                                  track="low", method="paper", output="critical_speed_kmh", seed=0, n_start=16,
                                  maxiter=100, source="vehicle", seat=None) -> StabilityOptimum:
    """The bounded lateral parameters of a vehicle with the largest critical speed whose comfort stays within limits.

    Maximises ``J`` (the output of :func:`~railride.stability.outputs.evaluate_stability` over ``speeds_kmh``)
    subject to, for each limit, the maximum of its index over ``comfort_speeds_kmh`` and ``points`` (the
    study engine, :class:`~railride.frequency.sweep.SweepEngine`, on ``track``) at most the limit; by
    :func:`railride.study.constrained.maximize_subject_to` (module notes).

    Parameters
    ----------
    vehicle : Vehicle
        With both planes (:func:`vehicle_of_case`; ``railride params --preset paper-lateral``).
    bounds : dict
        ``"section.key" -> (low, high)``: keys of the vehicle's case (``dampers.yaw_damping``), SI units.
    speeds_kmh : array_like
        The speed range of the critical speed [km/h], increasing.
    subject_to : str, ComfortLimit or sequence of them
        The limits (:func:`railride.study.limits.parse_limit`: ``"wz_rc_y<=2.0"``); each index once.
    comfort_speeds_kmh : array_like
        The speeds [km/h] the limited indices' maximum is taken over.
    points : str or sequence of str
        The carbody points of that maximum (:func:`railride.study.optimize.resolve_points`).
    track : str or spectrum
        The track of the comfort indices: a library name (``"low"``: its lateral channels are
        ``erri-high``'s) or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
        Wz form.
    output : str
        The output maximised, ``"critical_speed_kmh"`` or ``"least_damping"``.
    seed : int
        Seed of the Sobol' screening points.
    n_start : int
        Screening points (a power of 2).
    maxiter : int
        SLSQP iterations.
    source : str
        The vehicle's name in the summary (its file).
    seat : SeatTransmissibility, optional
        A seat on the floor at every point (:class:`railride.comfort.seat.SeatTransmissibility`): needed by,
        and only with, a limit on a seated index (``nva<=1.5``).

    Returns
    -------
    StabilityOptimum
        With ``constraints`` (one per limit) and ``search = "SLSQP"``; ``success`` is False when no
        point within the limits was found (the least violating one is returned).
    """
    from ..comfort.indices import SEATED
    from ..frequency.sweep import SweepEngine
    from ..model.vehicle import as_vehicle
    from ..stability.cases import case_from_vehicle
    from .constrained import maximize_subject_to
    from .limits import ComfortLimit, parse_limit
    from .optimize import check_seat, resolve_points

    out = stability_output(output)
    vehicle = as_vehicle(vehicle)
    case = case_from_vehicle(vehicle, source=str(source))
    names, units, lo, hi = _check_bounds(case, bounds)
    on_vehicle = [lateral_name(n) for n in names]
    items = [subject_to] if isinstance(subject_to, (str, ComfortLimit)) else list(subject_to or ())
    if not items:
        raise InputError("no comfort limit: give at least one INDEX<=LIMIT (without one, maximize_stability)")
    limits = [c if isinstance(c, ComfortLimit) else parse_limit(c, "subject_to") for c in items]
    seen = [c.index for c in limits]
    twice = next((k for k in seen if seen.count(k) > 1), None)
    if twice is not None:
        raise InputError(f"subject_to limits {twice} twice: give each index once")
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    labels = resolve_points(vehicle, points)
    check_seat(seen, seat)
    engine = SweepEngine(comfort_speeds_kmh, labels, track, method, seen, seat=seat)

    def at(x):
        return vehicle if x is None else vehicle.replace(**{n: float(v) for n, v in zip(on_vehicle, x)})

    def comfort(v, x=None):
        try:
            return engine.evaluate(v)[0]                                  # (nv, npts, n_limits)
        except RailrideError as exc:       # e.g. a set that hunts within the comfort speeds: say which set
            where = "the base vehicle" if x is None else "the set " + ", ".join(
                f"{n} = {float(val):.6g} {u}".rstrip() for n, val, u in zip(names, x, units))
            raise type(exc)(f"the comfort limits cannot be evaluated at {where}: {exc}") from None

    def evaluate(x):
        v = at(x)
        return (evaluate_stability(case_from_vehicle(v).system, speeds).value(out.key),
                comfort(v, x).max(axis=(0, 1)))

    x_base = np.array([case.to_dict()[n] for n in names])
    res = maximize_subject_to(evaluate, [c.limit for c in limits], lo, hi, x0=np.clip(x_base, lo, hi),
                              n_start=n_start, seed=seed, maxiter=maxiter)
    x_opt = res.x
    base = evaluate_stability(case.system, speeds)
    best = evaluate_stability(case_from_vehicle(at(x_opt)).system, speeds)
    j_opt = best.value(out.key)
    sens = local_sensitivity(lambda x: evaluate_stability(case_from_vehicle(at(x)).system, speeds).value(out.key),
                             x_opt, j_opt, lo, hi)
    c_base, c_opt = comfort(vehicle).max(axis=(0, 1)), comfort(at(x_opt), x_opt)
    checks = []
    for k, c in enumerate(limits):
        iv, ip = np.unravel_index(int(np.argmax(c_opt[:, :, k])), c_opt.shape[:2])
        checks.append({"index": c.index, "unit": c.unit, "limit": float(c.limit), "base": float(c_base[k]),
                       "optimum": float(c_opt[:, :, k].max()), "point": labels[ip],
                       "speed_kmh": float(engine.speeds_kmh[iv]),
                       "satisfied": c.met(c_opt[:, :, k].max(), SATISFIED_RTOL),
                       "speeds_kmh": tuple(float(v) for v in engine.speeds_kmh), "points": tuple(labels),
                       "track": getattr(engine.track, "name", ""),
                       **({"seat": seat.describe()} if c.index in SEATED else {})})
    return StabilityOptimum(
        output=out.key, names=tuple(names), units=units, bounds=tuple((float(a), float(b)) for a, b in zip(lo, hi)),
        base_values=tuple(float(v) for v in x_base), optimum_values=tuple(float(v) for v in x_opt),
        objective_base=base.value(out.key), objective_optimum=j_opt, status_base=base.critical.status,
        status_optimum=best.critical.status, speeds_kmh=speeds, base_damping=base.damping,
        optimum_damping=best.damping, sensitivity=tuple(sens), n_evaluations=res.nfev + 2 * len(names) + 4,
        success=res.success, message=res.message, case=case.source, constraints=tuple(checks), search="SLSQP")
