"""Figures of parameter studies, in the journal style of :mod:`railride.plotting`.

The numbers come from the compute modules (design, sensitivity, summary,
optimize); the result objects' ``.plot()`` methods delegate here lazily. They
stay beside the study (not in :mod:`railride.plotting`) because they draw
study results only, and the study's own layer may depend on plotting, never
the reverse. Each function takes an optional ``ax`` and returns the Axes.
"""

from __future__ import annotations

from functools import wraps

import numpy as np

from ..comfort.indices import INDICES, comfort_index
from ..plotting import axes_or_new, journal_style
from ..units import unit_text

__all__ = ["design_plot", "oat_plot", "sobol_plot", "contour_plot", "speed_plot", "optimum_plot", "pareto_plot"]


def _styled(plot):
    """Draw ``plot(result, ax)`` in the journal style, into a new figure when ``ax`` is None."""
    @wraps(plot)
    def styled(result, ax=None, **kw):
        with journal_style():
            return plot(result, axes_or_new(ax), **kw)
    return styled


@_styled
def design_plot(design, ax=None):
    """Scatter of a design's first two parameters.

    Parameters
    ----------
    design : Design
        The parameter sets (:func:`railride.study.design.make_design`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    v = design.values
    if v.shape[1] >= 2:
        ax.scatter(v[:, 0], v[:, 1], s=8)
        ax.set_xlabel(design.names[0])
        ax.set_ylabel(design.names[1])
    else:
        ax.plot(np.arange(len(v)), v[:, 0], ".")
        ax.set_xlabel("set")
        ax.set_ylabel(design.names[0])
    ax.set_title(f"{design.method} design, {len(v)} sets")
    return ax


@_styled
def oat_plot(oat, ax=None):
    """Target along each parameter's one-at-a-time line, the parameter scaled to 0–1 over its range.

    Parameters
    ----------
    oat : OATResult
        One-at-a-time effects (:mod:`railride.study.sensitivity`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    for name in oat.names:
        x, y = oat.lines[name]
        span = x.max() - x.min()
        ax.plot((x - x.min()) / span if span > 0 else np.zeros_like(x), y, marker="o", ms=3, label=name)
    ax.set_xlabel("parameter, normalised to its range [-]")
    ax.set_ylabel(oat.target_axis or oat.target_name)
    ax.set_title(f"one at a time ({oat.source})")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return ax


@_styled
def sobol_plot(sobol, ax=None):
    """First-order and total indices with their bootstrap intervals.

    Parameters
    ----------
    sobol : SobolResult
        Sobol' indices (:func:`railride.study.sensitivity.sobol_indices`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    df = sobol.to_pandas()
    x = np.arange(len(df))
    for off, key, label in ((-0.2, "S1", "first order S1"), (0.2, "ST", "total ST")):
        err = np.abs(np.stack([df[key] - df[f"{key}_low"], df[f"{key}_high"] - df[key]]))
        ax.bar(x + off, df[key], width=0.4, label=label,
               yerr=None if np.isnan(err).any() else err, capsize=3)
    ax.set_xticks(x, df["parameter"], rotation=30, ha="right")
    ax.set_ylabel("Sobol' index [-]")
    ax.set_title(f"Sobol' indices of {sobol.target_name}\n(N = {sobol.n_base}, "
                 f"{100 * sobol.confidence:.0f} % bootstrap intervals)", fontsize="medium")
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    return ax


@_styled
def contour_plot(data, ax=None):
    """Contour map of a target over two parameters (grid slice or binned samples).

    Parameters
    ----------
    data : ContourData
        The map (:func:`railride.study.summary.contour_data`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    z = np.ma.masked_invalid(data.z)
    cs = ax.contourf(data.x, data.y, z, levels=12, cmap="viridis")
    ax.contour(data.x, data.y, z, levels=12, colors="k", linewidths=0.4)
    plt.colorbar(cs, ax=ax, label=data.label)
    ax.set_xlabel(f"{data.x_name} [{data.x_unit}]")
    ax.set_ylabel(f"{data.y_name} [{data.y_unit}]")
    ax.set_title(f"{data.label}\n{data.note}", fontsize="medium")
    return ax


@_styled
def speed_plot(curves, ax=None, names=None, ylabel="Wz [-]"):
    """An index against speed for a few sets, two outputs per set (solid and dashed); Wz RQ and RC by default.

    Parameters
    ----------
    curves : list of tuple
        ``(label, speeds [km/h], first or None, second or None)`` per set
        (:func:`railride.study.summary.speed_curves`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.
    names : (str, str or None), optional
        What the first (solid) and second (dashed) curves are; default the labels of Wz RQ and RC
        (:data:`railride.comfort.indices.INDICES`).
    ylabel : str
        The y axis, with the unit of the drawn outputs.

    Returns
    -------
    matplotlib.axes.Axes
    """
    names = (INDICES["wz_rq"].label, INDICES["wz_rc"].label) if names is None else names
    both = any(a is not None and b is not None for _, _, a, b in curves)
    for k, (label, v, first, second) in enumerate(curves):
        color = f"C{k}"
        if first is not None:
            ax.plot(v, first, "-", color=color, label=label if both or names[1] is None else f"{label}: {names[0]}")
        if second is not None:
            ax.plot(v, second, "--", color=color,
                    label="_nolegend_" if both and first is not None else f"{label}: {names[1]}")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize="x-small", title=f"solid: {names[0]}, dashed: {names[1]}" if both else None,
              title_fontsize="x-small")
    ax.grid(alpha=0.3)
    return ax


@_styled
def optimum_plot(result, ax=None):
    """The optimised index against speed, base vehicle and optimum.

    Parameters
    ----------
    result : OptimizationResult
        An optimisation result (:mod:`railride.study.optimize`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    def values(xs):
        # one parameter per line: a legend of several long names stays inside the figure
        return "".join(f"\n  {n} = {x:.4g} {u}".rstrip() for n, x, u in zip(result.names, xs, result.units))

    ax.plot(result.speeds_kmh, result.base_curve, "-",
            label=f"base: max {result.objective_base:.3f} at {result.base_point}{values(result.base_values)}")
    ax.plot(result.speeds_kmh, result.optimum_curve, "-",
            label=f"optimum: max {result.objective_optimum:.3f} at {result.point}{values(result.optimum_values)}")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel(f"{result.label} at {result.point} [{unit_text(comfort_index(result.index).unit, 'unicode')}]")
    ax.legend(fontsize="x-small")
    ax.grid(alpha=0.3)
    return ax


@_styled
def stability_optimum_plot(result, ax=None):
    """The least damping ratio against speed of the base case and the optimum, with the zero line.

    Parameters
    ----------
    result : StabilityOptimum
        From :func:`railride.study.optimize_stability.maximize_stability`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..stability.outputs import STABILITY_OUTPUTS

    label = STABILITY_OUTPUTS["least_damping"]
    speed_plot([("base", result.speeds_kmh, result.base_damping, None),
                ("optimum", result.speeds_kmh, result.optimum_damping, None)], ax=ax,
               names=(label.label, None), ylabel=label.axis_label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    return ax


@_styled
def pareto_plot(front, ax=None, optimum=None):
    """Every set of a study in the plane of two outputs, the Pareto front through its sets, an optimum marked.

    Parameters
    ----------
    front : ParetoFront
        From :class:`railride.study.pareto.ParetoFront` (``ParetoFront.of``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None: a new figure.
    optimum : (float, float), optional
        A point to mark, ``(x, y)`` in the outputs' units.

    Returns
    -------
    matplotlib.axes.Axes
    """
    wx, wy = front.x_words, front.y_words
    rest = ~front.mask
    ax.plot(front.x[rest], front.y[rest], "o", color="0.65", ms=4, label=f"dominated sets ({int(rest.sum())})")
    ax.plot(front.x[front.front], front.y[front.front], "o-", color="C0", ms=5,
            label=f"Pareto front ({front.front.size} sets): {'higher' if front.x_sense == 'max' else 'lower'} "
                  f"{wx.label}, {'higher' if front.y_sense == 'max' else 'lower'} {wy.label}")
    if optimum is not None:
        def shown(value, words):
            return f"{value:.3f}" if words.unit_label == "-" else f"{value:.4g} {words.unit_label}"

        ax.plot([optimum[0]], [optimum[1]], "*", color="C3", ms=13,
                label=f"optimum: {wx.label} {shown(optimum[0], wx)}, {wy.label} {shown(optimum[1], wy)}")
    ax.set_xlabel(wx.axis_label)
    ax.set_ylabel(wy.axis_label)
    ax.legend(fontsize="x-small")
    ax.grid(alpha=0.3)
    return ax
