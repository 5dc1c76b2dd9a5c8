"""The view of a vehicle's verdict: the maximum of Wz over speed along the carbody.

``railride.paper.verdict.Verdict.plot`` delegates here lazily; drawn in the journal style of
:mod:`railride.plotting`.
"""

from __future__ import annotations

from ..plotting import POINT_COLOURS, WEIGHTING_STYLES, axes_or_new, journal_style, plain_text, stack_labels
from ..quantities import significant

__all__ = ["LATERAL_STYLES", "verdict_plot"]

LATERAL_STYLES = {"wz_rq_y": {"color": "#2e8b57", "linestyle": "-."},
                  "wz_rc_y": {"color": "#d68910", "linestyle": (0, (5, 1.5, 1, 1.5, 1, 1.5))}}
"""Line style of the lateral verdict's Wz: colours and dashes of their own, unlike the vertical Wz's blue and red
(:data:`railride.plotting.WEIGHTING_STYLES`)."""


def verdict_plot(verdict, ax=None):
    """Maximum over speed of Wz RQ and RC along the carbody, M, B1, B2 and the worst position marked.

    The named points' labels that would overlap go to further rows (``stack_labels``); the
    worst position of each index is a dot named in the legend with its value and position. The lateral
    verdict's Wz (a vehicle with a lateral set) is drawn in colours and dashes of its own
    (:data:`LATERAL_STYLES`), labelled "lateral".

    Parameters
    ----------
    verdict : railride.paper.verdict.Verdict
    ax : matplotlib Axes, optional
        Drawn into a new figure when omitted.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> from railride.paper.verdict import vehicle_verdict
    >>> ax = vehicle_verdict(PAPER_VEHICLE, speeds_kmh=[120.0, 240.0], position_step_m=2.0).plot()
    >>> ax.get_xlabel()
    'position from the rear end $x$ [m]'
    """
    with journal_style():
        wz = [q for q in verdict.indices if q.startswith("wz_")]
        ax = axes_or_new(ax, (5.0, 3.6) if any(q.endswith("_y") for q in wz) else (5.0, 2.8))
        for q in wz:
            k = verdict.indices.index(q)
            lateral = q.endswith("_y")                       # the lateral verdict's Wz: own colours and dashes
            style = LATERAL_STYLES[q] if lateral else {"color": WEIGHTING_STYLES.get(q[3:], {}).get("color"),
                                                       "linestyle": "-" if q == "wz_rq" else "--"}
            name = q[3:5].upper() + (" lateral" if lateral else "")
            (line,) = ax.plot(verdict.positions_m, verdict.position_max[:, k], color=style["color"],
                              linestyle=style["linestyle"], lw=1.0 if lateral else None,
                              label=f"max $W_z$ {name} over speed")
            w = verdict.worst(q)
            ax.plot([w["x_m"]], [w["max"]], "o", color=line.get_color(), ms=4, clip_on=False, zorder=3,
                    label=f"worst {name}: {significant(w['max'])} at x = {w['x_m']:.4g} m")
        marks = []
        for r in verdict.rows:
            if r["index"] == verdict.indices[0] and not r["point"].startswith("worst"):
                ax.axvline(r["x_m"], color=POINT_COLOURS.get(r["point"], "0.6"), lw=0.6, ls=":")
                marks.append(ax.annotate(plain_text(r["point"]), (r["x_m"], 1.0),
                                         xycoords=("data", "axes fraction"), xytext=(1.5, -1.5),
                                         textcoords="offset points", va="top", fontsize=6.5, color="0.3"))
        ax.set_xlabel("position from the rear end $x$ [m]")
        ax.set_ylabel("Sperling index $W_z$ [-]")
        ax.set_xlim(float(verdict.positions_m[0]), float(verdict.positions_m[-1]))
        if any(q.endswith("_y") for q in wz):      # eight entries: below the axes, clear of the points' names
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, fontsize=6)
        else:
            ax.legend(loc="best", fontsize=6.5)
        stack_labels(marks)
    return ax
