"""The reproduction report: ``index.html`` and ``findings.json``.

``index.html`` is one self-contained static page (no script, no network):
every table and figure with its caption, links to its data, and under each
one line per finding of docs/paper/figures.md saying whether the computed data shows it,
with the numbers that decide it. ``findings.json`` holds the same findings,
machine-readable, in the schema shipped as ``railride/data/findings.schema.json``.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

__all__ = ["ReportItem", "finding_anchor", "findings_json", "findings_schema", "not_shown_html", "report_html",
           "verdict_html", "verdict_page", "write_verdict_report"]

BROWSER_FORMATS = ("png", "svg")
"""Image formats an ``<img>`` element shows, in order of preference."""

_CSS = """
body{font-family:Georgia,'DejaVu Serif',serif;max-width:1060px;margin:2em auto;padding:0 1em;color:#1b1b1b;
line-height:1.45}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.15em;margin-top:2.2em;border-bottom:1px solid #ccc}
figure{margin:.6em 0}img{max-width:100%;height:auto;border:1px solid #eee}
figcaption,.meta,.data{font-size:.9em;color:#444}
ul.findings{list-style:none;padding-left:0;font-size:.92em}
ul.findings li{margin:.35em 0;padding:.3em .6em;border-left:4px solid #999;background:#fafafa}
li.shown{border-left-color:#2e8b57!important}li.not-shown{border-left-color:#c0392b!important}
.verdict{font-weight:bold}li.shown .verdict{color:#2e8b57}li.not-shown .verdict{color:#c0392b}
table.data{border-collapse:collapse;font-size:.85em}table.data td,table.data th{border:1px solid #ddd;
padding:.15em .5em;text-align:left}
nav a{margin-right:.7em;font-size:.9em}
ul.not-shown-list{font-size:.9em;margin-top:.2em}ul.not-shown-list a{color:#c0392b}
"""


@dataclass(frozen=True)
class ReportItem:
    """One section of the report.

    Attributes
    ----------
    kind : {"table", "figure", "conclusions"}
    name : str
        File stem and HTML anchor.
    title, caption : str
    images : dict
        ``{format: file name}``.
    data : tuple of str
        CSV file names.
    findings : tuple of Finding
    figsize : tuple of float or None
        Figure size [inches].
    table : DataFrame or None
        Shown as an HTML table (Tables 1–2).
    """

    kind: str
    name: str
    title: str
    caption: str
    images: dict
    data: tuple
    findings: tuple
    figsize: tuple | None
    table: object | None


def findings_schema():
    """The JSON schema of ``findings.json`` (package data).

    Examples
    --------
    >>> findings_schema()["type"]
    'array'
    """
    text = resources.files("railride").joinpath("data/findings.schema.json").read_text(encoding="utf-8")
    return json.loads(text)


def findings_json(findings):
    """``findings.json``: ``[{"figure", "finding", "holds", "evidence"}, ...]`` as UTF-8 bytes.

    Parameters
    ----------
    findings : sequence of Finding

    Returns
    -------
    bytes
        Indented JSON (non-ASCII kept), ending in a newline; see :func:`findings_schema`.
    """
    return (json.dumps([f.to_dict() for f in findings], indent=1, ensure_ascii=False) + "\n").encode("utf-8")


def _esc(text):
    return html.escape(str(text), quote=True)


def finding_anchor(item, k):
    """HTML id of the ``k``-th finding of report item ``item`` (the header links to it).

    Parameters
    ----------
    item : ReportItem
    k : int
        Index of the finding in ``item.findings``.

    Returns
    -------
    str

    Examples
    --------
    >>> finding_anchor(ReportItem("figure", "fig07_psd_map_unweighted", "", "", {}, (), (), None, None), 2)
    'fig07_psd_map_unweighted-finding-3'
    """
    return f"{item.name}-finding-{k + 1}"


def _finding_items(item):
    findings = item.findings
    if not findings:
        return '<p class="meta">No finding is checked on this item.</p>'
    lines = []
    for k, f in enumerate(findings):
        cls, verdict = ("shown", "shown") if f.holds else ("not-shown", "not shown")
        lines.append(f'<li id="{_esc(finding_anchor(item, k))}" class="{cls}" data-figure="{_esc(f.figure)}">'
                     f'[{_esc(f.figure)}] {_esc(f.finding)}: '
                     f'<span class="verdict">{verdict}</span> — {_esc(f.evidence)}</li>')
    return '<ul class="findings">' + "".join(lines) + "</ul>"


def _image(item):
    for ext in BROWSER_FORMATS:
        if ext in item.images:
            width = int(round(item.figsize[0] * 130)) if item.figsize else 800
            return (f'<img src="{_esc(item.images[ext])}" alt="{_esc(item.title)}" width="{width}" '
                    f'loading="eager">')
    first = next(iter(item.images.values()))
    return f'<p><a href="{_esc(first)}">open {_esc(first)}</a></p>'


def _section(item):
    parts = [f'<section id="{_esc(item.name)}" data-kind="{item.kind}">', f"<h2>{_esc(item.title)}</h2>"]
    if item.kind == "figure":
        parts.append(f"<figure>{_image(item)}<figcaption>{_esc(item.caption)}</figcaption></figure>")
    else:
        parts.append(f'<p class="meta">{_esc(item.caption)}</p>')
    if item.table is not None:
        parts.append(item.table.to_html(index=False, classes="data", border=0, na_rep="",
                                        float_format=lambda v: f"{v:.6g}"))
    links = [f'<a href="{_esc(n)}">{_esc(n)}</a>' for n in item.data]
    others = [f'<a href="{_esc(n)}">{_esc(ext.upper())}</a>' for ext, n in item.images.items()]
    if links or others:
        parts.append('<p class="data">' + ("Data: " + ", ".join(links) if links else "")
                     + ("; image: " + ", ".join(others) if others else "") + "</p>")
    parts.append(_finding_items(item))
    parts.append("</section>")
    return "\n".join(parts)


def not_shown_html(items):
    """The header's list of every finding not shown, each linked to its line under its figure or table.

    Parameters
    ----------
    items : sequence of ReportItem

    Returns
    -------
    str
        An HTML ``<ul class="not-shown-list">`` (or a sentence when every finding is shown).
    """
    lines = []
    for item in items:
        for k, f in enumerate(item.findings):
            if not f.holds:
                lines.append(f'<li><a href="#{_esc(finding_anchor(item, k))}">[{_esc(f.figure)}] '
                             f'{_esc(f.finding)}</a> ({_esc(item.title.split(".")[0])})</li>')
    if not lines:
        return '<p class="meta">Every finding is shown.</p>'
    return (f'<p class="meta">Not shown ({len(lines)}; each links to its numbers):</p>'
            f'<ul class="not-shown-list">{"".join(lines)}</ul>')


def verdict_html(verdict, files=("verdict.csv", "verdict.json", "verdict_positions.csv")):
    """The verdict section: per index a table of the points' maxima over speed, speeds and ratings.

    Parameters
    ----------
    verdict : Verdict
        From :func:`railride.paper.verdict.vehicle_verdict`.
    files : sequence of str
        The verdict's data files, linked.

    Returns
    -------
    str
        A ``<section id="verdict">``.
    """
    from ..quantities import significant
    from ..units import DIMENSIONLESS
    from .verdict import INDICES

    v = verdict.speeds_kmh
    head = ("<tr><th>index</th>" + "".join(f"<th>{_esc(r['point'].split(' ')[0])}</th>" for r in verdict.rows
                                         if r["index"] == verdict.indices[0]) + "</tr>")
    lines, top = [], False
    for q in verdict.indices:
        cells = []
        for r in verdict.rows:
            if r["index"] != q:
                continue
            where = f" at x = {r['x_m']:g} m" if r["point"].startswith("worst") else ""
            rating = f"<br><i>{_esc(r['rating'])}</i>" if r["rating"] else ""
            edge = "*" if r["speed_kmh_at_max"] == v[-1] and v.size > 1 else ""
            top = top or bool(edge)
            cells.append(f"<td><b>{significant(r['max'])}</b>{where} at {r['speed_kmh_at_max']:g}{edge} km/h"
                         f"{rating}</td>")
        unit = "" if INDICES[q].unit == DIMENSIONLESS else f" [{_esc(INDICES[q].unit)}]"
        scale = f"<br><span class=\"meta\">{_esc(INDICES[q].scale)}</span>" if INDICES[q].scale else ""
        lines.append(f"<tr><th>{_esc(INDICES[q].label)}{unit}{scale}</th>{''.join(cells)}</tr>")
    step = np.diff(verdict.positions_m[:2])[0] if verdict.positions_m.size > 1 else 0.0
    links = ", ".join(f'<a href="{_esc(n)}">{_esc(n)}</a>' for n in files)
    lateral = (f'<p class="meta">Lateral indices: the lateral plane (floor accelerations, g*phi included) on '
               f"{_esc(verdict.lateral_channels)}.</p>" if verdict.lateral_channels else "") + (
        f'<p class="meta">The lateral verdict is left out: {_esc(verdict.lateral_left_out)}.</p>'
        if verdict.lateral_left_out else "") + (
        f'<p class="meta">N_VA (seated): {_esc(verdict.seat)}; the seat on the floor at each point, not loading '
        f"it.</p>" if verdict.seat else "")
    return (f'<section id="verdict" data-kind="verdict"><h2>Verdict for this vehicle</h2>'
            f'<p class="meta">Maximum over {v[0]:g}–{v[-1]:g} km/h ({v.size} speeds; track {_esc(verdict.track)}; '
            f"Wz {_esc(verdict.method)} form, as <code>railride wz</code>), the speed where it occurs and "
            f"its rating, at M, B1, B2 and at the worst of {verdict.positions_m.size} carbody positions "
            f"{step:g} m apart over {_esc(verdict.search_text)}"
            f" (screened every {np.diff(verdict.screen_speeds_kmh[:2])[0] if verdict.screen_speeds_kmh.size > 1 else 0:g} km/h, "
            f"then on the full speed grid).</p>{lateral}"
            f'<table class="data verdict">{head}{"".join(lines)}</table>'
            + (f'<p class="meta">* at the highest speed computed, {v[-1]:g} km/h: the maximum may lie above it.</p>'
               if top else "")
            + f'<p class="data">Data: {links}</p></section>')


def verdict_page(verdict, source, files=("verdict.csv", "verdict.json", "verdict_positions.csv"), image=None,
                 command="railride reproduce --config FILE"):
    """``index.html`` of ``railride report``: the verdict alone.

    Parameters
    ----------
    verdict : Verdict
    source : str
        Where the vehicle came from.
    files : sequence of str
        The verdict's data files, linked.
    image : str, optional
        File name of the verdict's figure (``Verdict.plot()``), shown below the table.
    command : str
        The command that writes the paper's figures and findings for this vehicle, shown in the header.

    Returns
    -------
    str
    """
    from .. import __version__

    head = (f"<h1>Ride verdict: {_esc(source)}</h1><p class=\"meta\">railride {__version__}. The paper's figures "
            f"and findings for this vehicle: <code>{_esc(command)}</code>.</p>")
    named = [r["point"] for r in verdict.rows if r["index"] == verdict.indices[0] and not r["point"].startswith("worst")]
    seats = " and the seats" if any(p.lower().startswith("seat:") for p in named) else ""
    lateral = ("; the lateral Wz RQ (green, dash-dotted) and RC (orange, dash-dot-dotted)"
               if "wz_rq_y" in verdict.indices else "")
    figure = (f'<figure><img src="{_esc(image)}" alt="max Wz over speed along the carbody" width="650">'
              f"<figcaption>Maximum of Wz RQ (solid) and RC (dashed) over the speeds at each screened carbody "
              f"position{lateral}; dots: the worst positions; dotted lines: M, B1, B2{seats}.</figcaption></figure>"
              if image else "")
    return _page("railride ride verdict", head, verdict_html(verdict, files) + figure)


def _page(title, head, body):
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{_esc(title)}</title><style>{_CSS}</style></head>\n"
            f"<body>\n<header>{head}</header>\n{body}\n</body></html>\n")


def report_html(items, meta, verdict=None):
    """The report page.

    Parameters
    ----------
    items : sequence of ReportItem
    meta : dict
        ``source``, ``track`` (TrackSpectrum), ``dpi``, ``formats``, ``settings``, ``counts``, ``seconds``.
    verdict : Verdict, optional
        Shown first (:func:`verdict_html`).

    Returns
    -------
    str
    """
    from .. import __version__

    findings = [f for it in items for f in it.findings]
    shown = sum(f.holds for f in findings)
    s = meta["settings"]
    t = meta["track"]
    counts = ", ".join(f"{v} {k}" for k, v in meta["counts"].items())
    nav = ('<a href="#verdict">Verdict</a>' if verdict is not None else "") + "".join(
        f'<a href="#{_esc(it.name)}">{_esc(it.title.split(".")[0])}</a>' for it in items)
    head = (f"<h1>Reproduction of Apostol, Dumitriu &amp; Mazilu, <i>Appl. Sci.</i> 2025, 15, 507</h1>"
            f'<p class="meta">railride {__version__}; vehicle: {_esc(meta["source"])}; track: '
            + (f"ORE B176, {_esc(t.name)} (A = {t.roughness:.4g} rad m)" if hasattr(t, "roughness") else _esc(t.name))
            + f", {_esc(getattr(t, 'reading_text', 'railride convention'))}"
            + f"; speeds {s.speed_min_kmh:g}–{s.speed_max_kmh:g} km/h; "
            f"images {_esc(', '.join(meta['formats']))} at {meta['dpi']} dpi. Engine evaluations: {_esc(counts)}; "
            f"computed and drawn in {meta['seconds']:.1f} s.</p>"
            f'<p class="meta">{len(findings)} findings checked on the computed data: {shown} shown, '
            f"{len(findings) - shown} not shown. A finding is never forced: each line gives the numbers that "
            f"decide it; the thresholds are stated in railride.paper.checks._rules.</p>{not_shown_html(items)}"
            f"<nav>{nav}</nav>")
    body = "\n".join(([verdict_html(verdict)] if verdict is not None else []) + [_section(it) for it in items])
    return _page("railride reproduction report", head, body)


def write_verdict_report(out_dir, vehicle, track, speeds_kmh, position_step_m=0.25, source="", passenger_area=None,
                         command="railride reproduce", seat=None):
    """``railride report``: the vehicle's verdict, its data files, its figure and ``index.html`` in ``out_dir``.

    The position step and the passenger area are checked, then the folder (``OutputWriter.preflight``: a file
    railride did not write is never replaced), before the verdict is computed; the files
    (``railride.paper.verdict.VERDICT_FILES``, ``verdict_positions.png``, ``index.html``) are written together
    at the end. A refusal or failure on the way removes the folder if this call created it.

    Parameters
    ----------
    out_dir : str or Path
        The output folder, created if missing.
    vehicle : Vehicle
        The vehicle.
    track : str or spectrum
        The track spectrum.
    speeds_kmh : sequence of float
        Speeds over which the maxima are taken [km/h].
    position_step_m : float
        Spacing of the carbody positions searched for the worst one [m].
    source : str
        Where the vehicle came from (said in the verdict and on the page).
    passenger_area : tuple of float, optional
        The carbody span passengers occupy [m] (``railride.paper.verdict.vehicle_verdict``).
    command : str
        The command that writes the paper's figures and findings for this vehicle, shown on the page.
    seat : SeatTransmissibility, optional
        A seat: N_VA joins the lateral verdict (``railride.paper.verdict.vehicle_verdict``).

    Returns
    -------
    (Verdict, list of str)
        The verdict and the names of the files written.
    """
    from ..io.outputs import OutputWriter, check_folder
    from .verdict import VERDICT_FILES, check_search, vehicle_verdict, write_verdict

    check_search(vehicle, position_step_m, passenger_area)
    check_folder(out_dir, "--out folder")
    with OutputWriter(out_dir) as writer:       # a refusal or failure from here on removes a folder it created
        writer.preflight([*VERDICT_FILES, "verdict_positions.png", "index.html"])
        verdict = vehicle_verdict(vehicle, track, speeds_kmh, position_step_m=position_step_m, source=source,
                                  passenger_area=passenger_area, seat=seat)
        write_verdict(writer, verdict)
        writer.add_figure("verdict_positions.png", verdict.plot(), dpi=150)
        writer.add("index.html", verdict_page(verdict, source, image="verdict_positions.png",
                                              command=command).encode("utf-8"))
        files = writer.commit()
    return verdict, files
