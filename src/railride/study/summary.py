"""``railride sweep-report``: rankings, maps and extreme sets from a study's results."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..comfort.indices import INDICES, SEATED, comfort_index
from ..errors import InputError
from ..io.outputs import OutputWriter, check_folder, portable_name
from ..io.tables import csv_bytes
from ..stability.outputs import STABILITY_OUTPUTS
from ..units import unit_text
from .sensitivity import (
    oat_effects,
    oat_from_engine,
    ranking,
    sobol_from_results,
    target,
    target_label,
)

__all__ = ["ContourData", "contour_data", "extreme_sets", "speed_curves", "Report", "study_report", "write_report",
           "target_column", "worst_points"]

def _unit(quantity):
    """The unit of a study output as a report prints it ("-" dimensionless; "" for an output neither the index
    registry nor the stability outputs' know)."""
    if quantity in STABILITY_OUTPUTS:
        return STABILITY_OUTPUTS[quantity].unit_label
    return comfort_index(quantity).unit_label if quantity in INDICES else ""


def target_column(quantity, point=None):
    """Column name of a report's target: ``max_<quantity>`` (worst point) or ``max_<quantity>_at_<point>``.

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
    >>> target_column("wz_rq"), target_column("rms", "B1"), target_column("critical_speed_kmh")
    ('max_wz_rq', 'max_rms_at_B1', 'critical_speed_kmh')
    """
    if quantity in STABILITY_OUTPUTS:      # one number per set over the speed range: its own column
        return STABILITY_OUTPUTS[quantity].column
    return f"max_{quantity}" if point is None else f"max_{quantity}_at_{point}"


def _target_text(quantity, point):
    unit = _unit(quantity)
    if quantity in STABILITY_OUTPUTS:
        return target_label(quantity) + (f" [{unit}]" if unit else "")
    where = "the worst point" if point is None else point
    return f"max of {quantity} over speed at {where}" + (f" [{unit}]" if unit else "")


def worst_points(ds, quantity="wz_rq"):
    """Per set, the study point where the maximum over speed of ``quantity`` is largest.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    quantity : str
        A study output.

    Returns
    -------
    list of str
    """
    points = [str(p) for p in ds["point"].values]
    m = ds["value"].sel(quantity=quantity).max("speed").values                      # (set, point)
    return [points[k] for k in np.argmax(m, axis=1)]


@dataclass(frozen=True)
class ContourData:
    """A target over two parameters.

    ``kind == "grid"``: ``x`` (nx,), ``y`` (ny,), ``z`` (ny, nx), the other
    parameters at their reference levels; ``"binned"`` (sampled designs): the
    mean of the target in rectangular bins, ``x`` and ``y`` the bin centres,
    i.e. the expected target given the two parameters, the others varying.

    Attributes
    ----------
    x_name, y_name : str
        The two parameters (x along the columns of ``z``, y along its rows).
    x_unit, y_unit : str
        Their units (SI; Hz for ``bending_frequency``).
    x : ndarray, shape (nx,)
        Levels or bin centres of ``x_name`` [``x_unit``].
    y : ndarray, shape (ny,)
        Levels or bin centres of ``y_name`` [``y_unit``].
    z : ndarray, shape (ny, nx)
        The target (NaN where no set falls) [unit of the quantity].
    kind : {"grid", "binned"}
    label : str
        What the target is (quantity, max over speed, point).
    note : str
        Where the other parameters are (for the plot title).
    target : str
        Column name of ``z`` in ``to_pandas()`` (:func:`target_column`).
    """

    x_name: str
    y_name: str
    x_unit: str
    y_unit: str
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    kind: str
    label: str
    note: str
    target: str = "target"

    def to_pandas(self):
        import pandas as pd

        xx, yy = np.meshgrid(self.x, self.y)
        return pd.DataFrame({self.x_name: xx.ravel(), self.y_name: yy.ravel(), self.target: self.z.ravel()})

    def plot(self, ax=None):
        from .plots import contour_plot

        return contour_plot(self, ax=ax)


def _study(ds):
    from .spec import study_from_canonical

    return study_from_canonical(json.loads(ds.attrs["study_json"]), ds.attrs.get("study_toml", ""))


def contour_data(ds, x_name, y_name, quantity="wz_rq", point=None) -> ContourData:
    """The target (max over speed) over two varied parameters.

    On a grid, the other parameters are held at the level nearest the base
    vehicle; on sampled designs the target is averaged in bins over the
    other parameters (:func:`scipy.stats.binned_statistic_2d`).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    x_name, y_name : str
        Two different varied parameters.
    quantity : str
        The target, one of the study's ``outputs`` (any of
        :data:`railride.frequency.sweep.ALL_QUANTITIES`: Sperling Wz ``wz_rq``, ``wz_rc`` [-], the
        unweighted r.m.s. ``rms`` [m/s²], the EN 12299 / ISO 2631-1 indices; units in
        :data:`railride.comfort.indices.INDICES`); its maximum over speed per set.
    point : str, optional
        A study point label (``"M"``, ``"x=12"`` …); None: the worst point.

    Returns
    -------
    ContourData
    """
    names = json.loads(ds.attrs["parameters"])
    for n in (x_name, y_name):
        if n not in names:
            raise InputError(f"contour parameter {n!r} is invalid: allowed are {', '.join(names)} (the varied ones)")
    if x_name == y_name:
        raise InputError(f"contour parameters are both {x_name!r}: give two different parameters")
    study = _study(ds)
    units = {p.name: p.unit for p in study.parameters}
    y = target(ds, quantity, point)
    label = _target_text(quantity, point)
    column = target_column(quantity, point)
    design = ds.attrs["design"]
    if design == "oat":
        raise InputError("design 'oat' varies one parameter at a time: a two-parameter map needs a grid or a sample")
    if design == "grid":
        oat = oat_effects(ds, quantity, point)
        mask = np.ones(y.size, dtype=bool)
        for m in names:
            if m not in (x_name, y_name):
                mask &= ds[m].values == oat.reference[m]
        xs, ys = np.unique(ds[x_name].values[mask]), np.unique(ds[y_name].values[mask])
        z = np.full((ys.size, xs.size), np.nan)
        ix = np.searchsorted(xs, ds[x_name].values[mask])
        iy = np.searchsorted(ys, ds[y_name].values[mask])
        z[iy, ix] = y[mask]
        others = [m for m in names if m not in (x_name, y_name)]
        note = ("others at " + ", ".join(f"{m} = {oat.reference[m]:g} {units[m]}".rstrip() for m in others)
                if others else "full grid")
        return ContourData(x_name, y_name, units[x_name], units[y_name], xs, ys, z, "grid", label, note, column)
    from scipy.stats import binned_statistic_2d

    bins = int(np.clip(np.sqrt(y.size / 10), 3, 12))
    stat = binned_statistic_2d(ds[x_name].values, ds[y_name].values, y, "mean", bins=bins)
    xc = 0.5 * (stat.x_edge[1:] + stat.x_edge[:-1])
    yc = 0.5 * (stat.y_edge[1:] + stat.y_edge[:-1])
    return ContourData(x_name, y_name, units[x_name], units[y_name], xc, yc, stat.statistic.T, "binned", label,
                       f"mean over the other parameters, {bins} x {bins} bins of {y.size} sets", column)


def extreme_sets(ds, quantity="wz_rq", point=None, n=1):
    """Indices of the ``n`` best (lowest target; of a stability output, the highest) and ``n`` worst sets.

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
    n : int
        How many sets of each.

    Returns
    -------
    best, worst : list of int
        Set indices, best first and worst first.
    """
    y = target(ds, quantity, point)
    if quantity in STABILITY_OUTPUTS and STABILITY_OUTPUTS[quantity].better == "higher":
        y = -y
    order = np.argsort(y, kind="stable")
    return order[:n].tolist(), order[::-1][:n].tolist()


def speed_curves(ds, sets, point=None, quantity="wz_rq", drawn=("wz_rq", "wz_rc")):
    """Per set, ``(label, speeds, first, second)``: the ``drawn`` outputs at ``point`` (None: where ``quantity`` peaks).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    sets : sequence of int
        Set indices.
    point : str, optional
        A study point label (``"M"``, ``"x=12"`` …); None: the point where ``quantity`` is largest.
    quantity : str
        Picks the point when ``point`` is None: one of the study's ``outputs`` (any of
        :data:`railride.frequency.sweep.ALL_QUANTITIES`).
    drawn : (str or None, str or None)
        The two outputs returned per set (units in :data:`railride.comfort.indices.INDICES`); default Wz RQ and RC.

    Returns
    -------
    list of tuple
        ``(label, speeds [km/h], first or None, second or None)``: None for an output the study lacks.
    """
    quantities = [str(q) for q in ds["quantity"].values]
    points = [str(p) for p in ds["point"].values]
    curves = []
    for s in sets:
        if point is None:
            m = ds["value"].sel(set=s, quantity=quantity).max("speed").values
            pt = points[int(np.argmax(m))]
        else:
            pt = point
        val = ds["value"].sel(set=s, point=pt)
        first, second = (val.sel(quantity=q).values if q in quantities else None for q in drawn)
        curves.append((f"set {s} at {pt}", ds["speed"].values, first, second))
    return curves


@dataclass
class Report:
    """What ``sweep-report`` computed and wrote.

    Attributes
    ----------
    tables : dict of str to pandas.DataFrame
        ``"ranking"``, ``"oat"``, ``"extremes"`` and, for saltelli designs, ``"sobol"``.
    files : list of Path
        The files written.
    quantity : str
        The output ranked.
    point : str or None
        The study point ranked; None: the worst point (and for a stability study, which has none).
    design : str
        The study's design (``"grid"``, ``"saltelli"`` …).
    headline : str
        One line: what the parameters are ranked by, the design and the number of sets.
    """

    tables: dict
    files: list = field(default_factory=list)
    quantity: str = "wz_rq"
    point: str | None = None
    design: str = ""
    headline: str = ""

    def to_dict(self) -> dict:
        """The ``railride sweep-report --json`` document: the target, the design, the ranking's rows, the files.

        Returns
        -------
        dict
        """
        point = None if self.quantity in STABILITY_OUTPUTS else self.point or "worst"
        return {"quantity": self.quantity, "point": point, "design": self.design,
                "ranking": self.tables["ranking"].to_dict(orient="records"), "files": [str(f) for f in self.files]}


def _named_columns(table, quantity, point):
    """The ranking's generic columns named after the target (``effect`` -> ``effect_on_max_wz_rq`` …)."""
    t = target_column(quantity, point)
    return table.rename(columns={"effect": f"effect_on_{t}", "value_at_min": f"value_at_lowest_{t}",
                                 "target_min": f"lowest_{t}", "value_at_max": f"value_at_highest_{t}",
                                 "target_max": f"highest_{t}"})


def study_report(ds, quantity="wz_rq", point=None, contour=None, oat_levels=9) -> tuple:
    """Compute the report's pieces (no files).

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
    contour : (str, str), optional
        The two parameters of the contour map; default the two ranked first.
    oat_levels : int
        Levels per parameter of the one-at-a-time lines computed by the engine
        for sampled designs (:func:`~railride.study.sensitivity.oat_from_engine`).

    Returns
    -------
    (ranking DataFrame, OATResult, SobolResult or None, ContourData or None, best, worst)
        The ranking's columns name the target (:func:`target_column`): ``effect_on_<t>`` (its
        range along the parameter's one-at-a-time line), ``lowest_<t>`` and
        ``value_at_lowest_<t>``, ``highest_<t>`` and ``value_at_highest_<t>``, then ``S1``, ``ST`` ….
    """
    design = ds.attrs["design"]
    oat = oat_effects(ds, quantity, point) if design in ("grid", "oat") else oat_from_engine(
        _study(ds), quantity, point, oat_levels)
    sobol = sobol_from_results(ds, quantity, point) if design == "saltelli" else None
    table = _named_columns(ranking(oat, sobol), quantity, point)
    names = json.loads(ds.attrs["parameters"])
    cont = None
    if contour is not None:
        cont = contour_data(ds, contour[0], contour[1], quantity, point)
    elif len(names) >= 2 and design != "oat":
        top = table["parameter"].tolist()[:2]
        cont = contour_data(ds, top[0], top[1], quantity, point)
    best, worst = extreme_sets(ds, quantity, point)
    return table, oat, sobol, cont, best, worst


def write_report(ds, out_dir, quantity="wz_rq", point=None, contour=None, dpi=120) -> Report:
    """Write the ranking table, OAT and Sobol' tables, the contour map and best/worst curves.

    Files: ``ranking.csv``, ``oat.csv``, ``sobol.csv`` (saltelli designs),
    ``extremes.csv``, ``oat.png``, ``sobol.png``, ``contour_<a>__<b>.png``,
    ``wz_best_worst.png``, written together at the end by
    :class:`railride.io.outputs.OutputWriter` (all or none; a file railride
    did not write is never replaced; ``railride-manifest.json`` lists them).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's results (:func:`railride.study.runner.open_results`).
    out_dir : str or Path
        The report folder.
    quantity : str
        The target, one of the study's ``outputs`` (any of
        :data:`railride.frequency.sweep.ALL_QUANTITIES`: Sperling Wz ``wz_rq``, ``wz_rc`` [-], the
        unweighted r.m.s. ``rms`` [m/s²], the EN 12299 / ISO 2631-1 indices; units in
        :data:`railride.comfort.indices.INDICES`); its maximum over speed per set.
    point : str, optional
        A study point label (``"M"``, ``"x=12"`` …); None: the worst point.
    contour : (str, str), optional
        The two parameters of the contour map; default the two ranked first.
    dpi : int
        Resolution of the figures [dots per inch].

    Returns
    -------
    Report
    """
    import pandas as pd

    out = Path(out_dir)
    check_folder(out)
    table, oat, sobol, cont, best, worst = study_report(ds, quantity, point, contour)
    writer = OutputWriter(out)
    names_written = []

    def save_csv(df, name):
        writer.add(name, csv_bytes(df))
        names_written.append(name)

    def save_fig(ax, name):
        writer.add_figure(name, ax, dpi=dpi)
        names_written.append(name)

    names = json.loads(ds.attrs["parameters"])
    y = target(ds, quantity, point)
    stability = quantity in STABILITY_OUTPUTS
    where = worst_points(ds, quantity) if point is None and not stability else None
    column = target_column(quantity, point)
    rows = []
    for kind, sets in (("best", best), ("worst", worst)):
        for s in sets:
            place = {"status": str(ds["status"].values[s])} if stability else {
                "point": where[s] if where else point}
            rows.append({"kind": kind, "set": s, column: y[s], **place, **{n: float(ds[n].values[s]) for n in names}})
    extremes = pd.DataFrame(rows)
    save_csv(table, "ranking.csv")
    save_csv(oat.to_pandas(), "oat.csv")
    save_csv(extremes, "extremes.csv")
    save_fig(oat.plot(), "oat.png")
    if sobol is not None:
        save_csv(sobol.to_pandas(), "sobol.csv")
        save_fig(sobol.plot(), "sobol.png")
    if cont is not None:
        stem = portable_name(f"contour_{cont.x_name}__{cont.y_name}")
        save_csv(cont.to_pandas(), f"{stem}.csv")
        save_fig(cont.plot(), f"{stem}.png")
    from .plots import speed_plot

    units = {p.name: p.unit for p in _study(ds).parameters}
    if stability:
        _stability_curves(ds, best, worst, names, units, save_fig)
        writer.commit()
        return _finish(out, names_written, table, oat, extremes, sobol, ds, quantity, point)
    wz = quantity in ("wz_rq", "wz_rc")      # the sets ranked by another index: that index is drawn, in its unit
    drawn = ("wz_rq", "wz_rc") if wz else (quantity, None)
    curves = speed_curves(ds, best + worst, point, quantity, drawn)
    curves = [(("best " if i < len(best) else "worst ") + c[0] + "\n"
               + "\n".join(f"{n} = {float(ds[n].values[s]):.4g} {units.get(n, '')}".rstrip() for n in names),
               *c[1:]) for i, (s, c) in enumerate(zip(best + worst, curves))]
    unit = unit_text(comfort_index(quantity).unit, "unicode") if quantity in INDICES else ""
    label = comfort_index(quantity).label if quantity in INDICES else quantity
    save_fig(speed_plot(curves, names=None if wz else (label, None),
                        ylabel="Wz [-]" if wz else label + (f" [{unit}]" if unit else "")),
             "wz_best_worst.png")
    writer.commit()
    return _finish(out, names_written, table, oat, extremes, sobol, ds, quantity, point)


def _finish(out, names_written, table, oat, extremes, sobol, ds, quantity, point):
    tables = {"ranking": table, "oat": oat.to_pandas(), "extremes": extremes}
    if sobol is not None:
        tables["sobol"] = sobol.to_pandas()
    design, sets = ds.attrs["design"], ds.sizes["set"]
    if quantity in STABILITY_OUTPUTS:
        headline = (f"parameters ranked by their effect on the {target_label(quantity)} ({design} design, {sets} sets; "
                    f"{ds.attrs['case_kind']} case {ds.attrs['case']})")
    else:
        stored = json.loads(ds.attrs["study_json"])
        form = stored.get("method", "paper")
        seat = f"; seat {stored['seat']['name']}" if quantity in SEATED and "seat" in stored else ""
        headline = (f"parameters ranked by their effect on max {quantity} over speed at {point or 'the worst point'} "
                    f"({design} design, {sets} sets; Wz {form} form: railride wz --help{seat})")
    return Report(tables, [out / name for name in names_written], quantity, point, design, headline)


def _stability_curves(ds, best, worst, names, units, save_fig):
    """``damping_best_worst.png``: the least damping ratio against speed of the best and worst sets."""
    from .plots import speed_plot

    label = STABILITY_OUTPUTS["least_damping"]
    curves = [(f"{'best' if i < len(best) else 'worst'} set {s}\n"
               + "\n".join(f"{n} = {float(ds[n].values[s]):.4g} {units.get(n, '')}".rstrip() for n in names),
               ds["speed"].values, ds["damping"].values[s], None) for i, s in enumerate(best + worst)]
    ax = speed_plot(curves, names=(label.label, None), ylabel=label.axis_label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    save_fig(ax, "damping_best_worst.png")
