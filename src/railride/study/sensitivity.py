"""Which parameters move Wz, and how far: one-at-a-time effects and Sobol' indices.

The target of a ranking is the maximum over speed of Wz (or the RMS) at a
carbody point, or over all the study's points (the worst place in the car).

- One-at-a-time (OAT): each parameter through its levels with the others at a
  reference; the effect is the range of the target along that line. On a grid
  the reference is the level nearest the base vehicle's value; an ``oat``
  design holds the lines itself; for sampled designs they are computed with
  the study's engine between the bounds, through the base vehicle.
- Variance-based: first-order ``S_i`` (Saltelli et al. 2010, Table 2 (b)) and
  total ``S_Ti`` (Jansen 1999; Saltelli et al. 2010, Table 2 (f)) indices from
  a ``saltelli`` design, through :func:`scipy.stats.sobol_indices`, with
  seeded percentile-bootstrap confidence intervals.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .design import base_value, parameter_set

__all__ = [
    "target",
    "OATResult",
    "target_axis_label",
    "oat_effects",
    "oat_from_engine",
    "SobolResult",
    "sobol_indices",
    "sobol_from_results",
    "ranking",
    "target_label",
]


def _max_over_speed(ds):
    if "max_over_speed" in ds:
        return ds["max_over_speed"]
    return ds["value"].max("speed")


def target(ds, quantity="wz_rq", point=None):
    """Per set, the maximum over speed of ``quantity`` at ``point`` (None: over all points).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    quantity : str
        The target, one of the study's ``outputs`` (any of
        :data:`railride.frequency.sweep.ALL_QUANTITIES`: Sperling Wz ``wz_rq``, ``wz_rc`` [-], the
        unweighted r.m.s. ``rms`` [m/s²], the EN 12299 / ISO 2631-1 indices; units in
        :data:`railride.comfort.indices.INDICES`); its maximum over speed per set.
    point : str, optional
        A study point label (``"M"``, ``"x=12"`` …); None: the maximum over all points.

    Returns
    -------
    ndarray, shape (n_sets,)
        Of a stability study (``value (set, quantity)``): the output itself, the critical speed or
        least damping ratio over the study's speeds (``point`` must be None).
    """
    quantities = [str(q) for q in ds["quantity"].values]
    if quantity not in quantities:
        raise InputError(f"quantity = {quantity!r} is invalid: allowed are {', '.join(quantities)} "
                         "(the study's outputs)")
    if "speed" not in ds["value"].dims:      # a stability study: one number per set over the speed range
        if point is not None:
            raise InputError(f"point = {point!r} is invalid: a stability study has no carbody points")
        return ds["value"].sel(quantity=quantity).values
    m = _max_over_speed(ds).sel(quantity=quantity)
    if point is None:
        return m.max("point").values
    points = [str(p) for p in ds["point"].values]
    if point not in points:
        raise InputError(f"point = {point!r} is invalid: allowed are {', '.join(points)} (the study's points)")
    return m.sel(point=point).values


@dataclass(frozen=True)
class OATResult:
    """One-at-a-time effects on a target.

    Attributes
    ----------
    names : tuple of str
    units : tuple of str
    lines : dict
        ``name -> (values, target)`` along each parameter's line, sorted by value.
    reference : dict
        Value of every parameter on the other parameters' lines.
    target_name : str
    source : str
        ``"grid"``, ``"oat"`` or ``"engine"`` (computed between the bounds).
    target_axis : str
        The target as a plot axis names it, with its unit (:func:`target_axis_label`); empty: ``target_name``.
    """

    names: tuple
    units: tuple
    lines: dict
    reference: dict
    target_name: str
    source: str
    target_axis: str = ""

    def to_pandas(self):
        """One row per parameter, largest effect first."""
        import pandas as pd

        rows = []
        for name, unit in zip(self.names, self.units):
            x, y = self.lines[name]
            lo, hi = int(np.argmin(y)), int(np.argmax(y))
            rows.append({"parameter": name, "unit": unit, "reference": self.reference[name],
                         "value_at_min": x[lo], "target_min": y[lo], "value_at_max": x[hi], "target_max": y[hi],
                         "effect": y[hi] - y[lo]})
        df = pd.DataFrame(rows).sort_values("effect", ascending=False, kind="stable").reset_index(drop=True)
        df.insert(0, "rank", np.arange(1, len(df) + 1))
        return df

    def plot(self, ax=None):
        """Target along each parameter's line, against the parameter normalised to its range."""
        from .plots import oat_plot

        return oat_plot(self, ax=ax)


def target_axis_label(quantity, point=None):
    """The target as a plot axis names it: the index registry's label and unit (the stability outputs' for a
    stability study).

    Parameters
    ----------
    quantity : str
        A study output (:data:`railride.comfort.indices.INDICES` or a stability output).
    point : str, optional
        The point (None: the worst point).

    Returns
    -------
    str

    Examples
    --------
    >>> target_axis_label("wz_rq_y"), target_axis_label("a_w", "B1")
    ('max Wz RQ lateral over speed at the worst point [-]', 'max a_w (ISO 2631-1 Wk) over speed at B1 [m/s$^2$]')
    >>> target_axis_label("critical_speed_kmh")
    "linear critical speed V_cr over the study's speeds [km/h]"
    """
    from ..comfort.indices import INDICES, comfort_index
    from ..stability.outputs import STABILITY_OUTPUTS
    from ..units import unit_text

    if quantity in STABILITY_OUTPUTS:
        out = STABILITY_OUTPUTS[quantity]
        return f"{out.label} over the study's speeds [{unit_text(out.unit, 'tex')}]"
    if quantity not in INDICES:
        return target_label(quantity, point)
    q = comfort_index(quantity)
    return f"max {q.label} over speed at {point or 'the worst point'} [{unit_text(q.unit, 'tex')}]"


def target_label(quantity, point=None):
    """What a ranking's target is: ``"max wz_rq over speed at B1"``; a stability output's label over the speeds.

    Parameters
    ----------
    quantity : str
        A study output.
    point : str, optional
        A study point label; None: the worst point.

    Returns
    -------
    str

    Examples
    --------
    >>> target_label("wz_rq"), target_label("critical_speed_kmh")
    ('max wz_rq over speed at the worst point', "linear critical speed V_cr over the study's speeds")
    """
    from ..stability.outputs import STABILITY_OUTPUTS

    if quantity in STABILITY_OUTPUTS:
        return f"{STABILITY_OUTPUTS[quantity].label} over the study's speeds"
    return f"max {quantity} over speed at {point or 'the worst point'}"


def _grid_levels(ds, names, base_values):
    levels = {n: np.unique(ds[n].values) for n in names}
    ref = {n: float(levels[n][np.argmin(np.abs(levels[n] - base_values[n]))]) for n in names}
    return levels, ref


def oat_effects(ds, quantity="wz_rq", point=None) -> OATResult:
    """OAT effects from the results of a ``grid`` or ``oat`` design.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`railride.study.runner.open_results`.
    quantity : str
    point : str, optional

    Returns
    -------
    OATResult
    """
    from .spec import study_from_canonical

    names = tuple(json.loads(ds.attrs["parameters"]))
    design = ds.attrs["design"]
    study = study_from_canonical(json.loads(ds.attrs["study_json"]))
    units = tuple(p.unit for p in study.parameters)
    y = target(ds, quantity, point)
    cols = {n: ds[n].values for n in names}
    label = target_label(quantity, point)
    lines = {}
    if design == "oat":
        block = ds["block"].values
        ref = {n: base_value(study.base, n) for n in names}
        base_rows = np.flatnonzero(block == -1)
        for i, n in enumerate(names):
            rows = np.concatenate([base_rows, np.flatnonzero(block == i)])
            order = np.argsort(cols[n][rows], kind="stable")
            lines[n] = (cols[n][rows][order], y[rows][order])
        return OATResult(names, units, lines, ref, label, "oat", target_axis_label(quantity, point))
    if design != "grid":
        raise InputError(f"design = {design!r} has no one-at-a-time lines: use oat_from_engine")
    _, ref = _grid_levels(ds, names, {n: base_value(study.base, n) for n in names})
    for n in names:
        mask = np.ones(y.size, dtype=bool)
        for m in names:
            if m != n:
                mask &= cols[m] == ref[m]
        order = np.argsort(cols[n][mask], kind="stable")
        lines[n] = (cols[n][mask][order], y[mask][order])
    return OATResult(names, units, lines, ref, label, "grid", target_axis_label(quantity, point))


def oat_from_engine(study, quantity="wz_rq", point=None, levels=9) -> OATResult:
    """OAT effects computed with the study's engine between each parameter's bounds.

    The other parameters stay at the base vehicle's values.

    Parameters
    ----------
    study : Study
        With bounds on every parameter (a sampled design).
    quantity : str
    point : str, optional
    levels : int
        Values per parameter, spread as the bounds' scale.

    Returns
    -------
    OATResult
    """
    from .stability import is_stability

    if quantity not in study.quantities:
        raise InputError(f"quantity = {quantity!r} is invalid: allowed are {', '.join(study.quantities)}")
    if point is not None and point not in study.points:
        raise InputError(f"point = {point!r} is invalid: allowed are {', '.join(study.points) or 'none'}")
    engine = study.make_engine()
    k = study.quantities.index(quantity)
    ref = {p.name: base_value(study.base, p.name) for p in study.parameters}
    lines = {}
    for p in study.parameters:
        lo, hi = p.bounds
        xs = np.geomspace(lo, hi, levels) if p.scale == "log" else np.linspace(lo, hi, levels)
        ys = []
        for x in xs:
            row = [x if q.name == p.name else ref[q.name] for q in study.parameters]
            if is_stability(study):
                ys.append(engine.outputs(study.case_of(row))[k])
                continue
            values, _ = engine.evaluate(parameter_set(study.base, study.names, row))
            v = values[:, :, k].max(axis=0)
            ys.append(v.max() if point is None else v[study.points.index(point)])
        lines[p.name] = (xs, np.array(ys))
    label = target_label(quantity, point)
    return OATResult(study.names, tuple(p.unit for p in study.parameters), lines, ref, label, "engine",
                     target_axis_label(quantity, point))


@dataclass(frozen=True)
class SobolResult:
    """First-order and total Sobol' indices with bootstrap confidence intervals.

    Attributes
    ----------
    names : tuple of str
    first_order, total_order : ndarray, shape (d,)
    first_order_ci, total_order_ci : ndarray, shape (d, 2)
        Percentile-bootstrap intervals (``confidence``).
    n_base : int
    confidence : float
    target_name : str
    """

    names: tuple
    first_order: np.ndarray
    total_order: np.ndarray
    first_order_ci: np.ndarray
    total_order_ci: np.ndarray
    n_base: int
    confidence: float
    target_name: str = ""

    def to_pandas(self):
        """One row per parameter, largest total index first."""
        import pandas as pd

        df = pd.DataFrame({
            "parameter": list(self.names),
            "S1": self.first_order, "S1_low": self.first_order_ci[:, 0], "S1_high": self.first_order_ci[:, 1],
            "ST": self.total_order, "ST_low": self.total_order_ci[:, 0], "ST_high": self.total_order_ci[:, 1],
        }).sort_values("ST", ascending=False, kind="stable").reset_index(drop=True)
        df.insert(0, "rank", np.arange(1, len(df) + 1))
        return df

    def plot(self, ax=None):
        """Bar chart of S1 and ST with their intervals."""
        from .plots import sobol_plot

        return sobol_plot(self, ax=ax)


def sobol_indices(f_a, f_b, f_ab, names, confidence=0.95, n_resamples=200, seed=0, target_name="") -> SobolResult:
    """Sobol' indices from model outputs on the Saltelli matrices.

    Parameters
    ----------
    f_a, f_b : array_like, shape (N,)
        Outputs on A and B (N a power of 2).
    f_ab : array_like, shape (d, N)
        Outputs on AB_i (A with column i from B).
    names : sequence of str
    confidence : float
    n_resamples : int
        Bootstrap resamples; 0 skips the intervals (NaN).
    seed : int
        Seed of the bootstrap.
    target_name : str
        Label of the target, carried into the result (for tables and plots).

    Returns
    -------
    SobolResult

    Examples
    --------
    ``f = x1 + 2 x2`` on the unit square: ``S = (1/5, 4/5)``.

    >>> from railride.study.design import saltelli_design
    >>> v, b = saltelli_design([(0, 1), (0, 1)], 1024, seed=1)
    >>> y = v[:, 0] + 2 * v[:, 1]
    >>> r = sobol_indices(y[b == 0], y[b == 1], np.stack([y[b == 2], y[b == 3]]), ["x1", "x2"], n_resamples=0)
    >>> np.round(r.first_order, 2).tolist()
    [0.2, 0.8]
    """
    from scipy import stats

    f_a, f_b, f_ab = (np.asarray(x, dtype=float) for x in (f_a, f_b, f_ab))
    n = f_a.size

    def indices(idx):
        res = stats.sobol_indices(func={"f_A": f_a[None, idx], "f_B": f_b[None, idx], "f_AB": f_ab[:, None, idx]},
                                  n=n)
        return np.atleast_1d(res.first_order), np.atleast_1d(res.total_order)

    s1, st = indices(np.arange(n))
    d = len(names)
    if n_resamples:
        rng = np.random.default_rng(seed)
        draws = np.array([np.concatenate(indices(rng.integers(0, n, n))) for _ in range(int(n_resamples))])
        alpha = (1 - confidence) / 2
        lo, hi = np.quantile(draws, [alpha, 1 - alpha], axis=0)
        s1_ci, st_ci = np.stack([lo[:d], hi[:d]], axis=1), np.stack([lo[d:], hi[d:]], axis=1)
    else:
        s1_ci = st_ci = np.full((d, 2), np.nan)
    return SobolResult(tuple(names), s1, st, s1_ci, st_ci, n, confidence, target_name)


def sobol_from_results(ds, quantity="wz_rq", point=None, **kwargs) -> SobolResult:
    """Sobol' indices of a study run with ``design.method = "saltelli"``.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    quantity : str
        The target, one of the study's ``outputs`` (any of
        :data:`railride.frequency.sweep.ALL_QUANTITIES`: Sperling Wz ``wz_rq``, ``wz_rc`` [-], the
        unweighted r.m.s. ``rms`` [m/s²], the EN 12299 / ISO 2631-1 indices; units in
        :data:`railride.comfort.indices.INDICES`); its maximum over speed per set.
    point : str, optional
        A study point label (``"M"``, ``"x=12"`` …); None: the worst point.
    **kwargs
        Passed to :func:`sobol_indices` (``confidence``, ``n_resamples``, ``seed``).

    Returns
    -------
    SobolResult
    """
    if ds.attrs.get("design") != "saltelli":
        raise InputError(f"Sobol' indices need design.method = 'saltelli': this study is "
                         f"'{ds.attrs.get('design')}'")
    names = tuple(json.loads(ds.attrs["parameters"]))
    y = target(ds, quantity, point)
    block = ds["block"].values
    f_ab = np.stack([y[block == 2 + i] for i in range(len(names))])
    label = target_label(quantity, point)
    return sobol_indices(y[block == 0], y[block == 1], f_ab, names, target_name=label, **kwargs)


def ranking(oat: OATResult, sobol: SobolResult | None = None):
    """One table: the OAT effect and, when available, S1 and ST, largest effect first.

    Parameters
    ----------
    oat : OATResult
        One-at-a-time effects (:func:`oat_effects` or :func:`oat_from_engine`).
    sobol : SobolResult, optional
        Sobol' indices; when given, the table is sorted by total index ST.

    Returns
    -------
    pandas.DataFrame
        One row per parameter, ranked.
    """
    df = oat.to_pandas()[["parameter", "unit", "effect", "value_at_min", "target_min", "value_at_max", "target_max"]]
    if sobol is not None:
        s = sobol.to_pandas()[["parameter", "S1", "ST", "ST_low", "ST_high"]]
        df = df.merge(s, on="parameter", how="left").sort_values("ST", ascending=False, kind="stable")
    df = df.reset_index(drop=True)
    df.insert(0, "rank", np.arange(1, len(df) + 1))
    return df
