"""Command-line commands for parameter studies: ``sweep``, ``sweep-report``, ``optimize``."""

from __future__ import annotations

import json
from pathlib import Path

import click

from ..config import load_config
from ..errors import ConfigError, InputError, RailrideError, invalid, shorten
from ..io.inputs import MAX_TEXT_BYTES, check_input_file
from ..model.parameters import parameter_kind, parameter_unit
from ..ranges import parse_number, parse_speeds
from .common import emit, existing_file, note
from .types import (
    MAP_INDEX,
    SPEEDS,
    Parsed,
    bending_option,
    config_option,
    dpi_option,
    format_options,
    index_option,
    integer_type,
    load_seat,
    method_option,
    seat_option,
    speeds_option,
    track_option,
)


def _existing_results(ctx, param, value):
    """RESULTS, a results folder (its ``results.nc``) or the file itself: refused before the study code is imported."""
    folder = Path(value)
    check_input_file(folder / "results.nc" if folder.is_dir() else folder, "RESULTS")
    return value


@click.command("sweep")
@click.argument("study_file", metavar="STUDY.toml", type=click.Path(dir_okay=False, path_type=str),
                callback=existing_file("TOML file", MAX_TEXT_BYTES, ConfigError))
@click.option("--out", "out", required=True, type=click.Path(path_type=str),
              help="Results folder (created; an interrupted run in it is continued).")
@config_option
@click.option("--workers", type=integer_type("--workers", 1), default=None,
              help="Local worker processes [default: the cores available; in-process below 256 sets].")
@click.option("--scheduler", type=str, default=None,
              help="Address of a running dask.distributed scheduler, e.g. tcp://host:8786.")
@click.option("--fresh", is_flag=True, help="Discard earlier results in --out instead of continuing.")
def sweep_cmd(study_file, out, config_path, workers, scheduler, fresh):
    """Run a parameter study (resumable): Wz RQ/RC and RMS for every parameter set and speed, or with a
    [stability] case the critical speed and least damping ratio of every set."""
    from .._extras import require

    require("study", "railride sweep")
    from ..study.runner import run_study, saved_chunks
    from ..study.spec import load_study
    from ..study.stability import is_stability

    study = load_study(study_file, load_config(config_path))
    if config_path is not None and is_stability(study):
        raise invalid("--config", repr(config_path), "", "none with a [stability] study: its case is stability.case")
    try:
        summary = run_study(study, out, workers=workers, scheduler=scheduler, fresh=fresh, progress=True)
    except KeyboardInterrupt:
        saved = saved_chunks(out)
        if saved is not None:
            click.echo(f"railride sweep: {saved[0]} of {saved[1]} chunks are saved; run the same command again to "
                       "continue", err=True)
        raise
    click.echo("\n".join(summary.summary_lines(study)))


def _parse_pair(text):
    parts = [p.strip() for p in str(text).split(",") if p.strip()]
    if len(parts) != 2:
        raise invalid("--contour", repr(text), "", "two parameter names, A,B")
    return parts


def _study_output(text):
    """A ranked output: a comfort index (:data:`railride.comfort.indices.INDICES`, its aliases) or a stability
    output (:data:`railride.stability.outputs.STABILITY_OUTPUTS`, its aliases)."""
    from ..comfort.indices import INDICES
    from ..stability.outputs import OUTPUT_ALIASES, STABILITY_OUTPUTS, stability_output

    key = str(text).strip().lower()
    if key in STABILITY_OUTPUTS or key in OUTPUT_ALIASES:
        return stability_output(key).key
    try:
        return MAP_INDEX.convert(text, None, None)    # nva too: the study's results hold it if it had a seat
    except RailrideError:
        raise invalid("--quantity", repr(text), "", f"one of {', '.join(INDICES)} (or rq, rc), or of a stability "
                                                    f"study {', '.join(STABILITY_OUTPUTS)}") from None


STUDY_OUTPUT = Parsed("output", _study_output)
"""One study output: a comfort index or a stability output."""


@click.command("sweep-report")
@click.argument("results", metavar="RESULTS", type=click.Path(path_type=str), callback=_existing_results)
@click.option("--out", "out", type=click.Path(path_type=str), default=None,
              help="Report folder [default: RESULTS/report_QUANTITY_POINT; of a stability study RESULTS/report_QUANTITY].")
@click.option("--quantity", type=STUDY_OUTPUT, default=None,
              help="The output ranked: any of the study's outputs (wz_rq, wz_rc, rms, nmv_z, ...; of a stability "
                   "study critical_speed_kmh, least_damping) [default: wz_rq if the study has it, else its first "
                   "output].")
@click.option("--point", type=str, default=None, help="Carbody point [default: the worst of the study's points].")
@click.option("--contour", type=Parsed("a,b", _parse_pair), default=None,
              help="Two parameters A,B for the contour map [default: the two highest ranked].")
@dpi_option("120")
@format_options
def sweep_report_cmd(results, out, quantity, point, contour, dpi, as_json, as_csv):
    """Rank parameters by their effect on max Wz (OAT, Sobol'), map Wz over two, plot best and worst sets."""
    from ..io.outputs import check_folder, portable_name
    from ..study.runner import open_results
    from ..study.summary import write_report

    ds = open_results(results)
    stability = ds.attrs.get("study_kind") == "stability"
    if quantity is None:        # wz_rq when the study has it, else its first output
        quantities = [str(q) for q in ds["quantity"].values]
        quantity = quantities[0] if stability or "wz_rq" not in quantities else "wz_rq"
    if point is not None and stability:
        raise invalid("--point", repr(point), "", "none: a stability study has no carbody points")
    if point is not None:
        from ..model.points import resolve_point
        from ..study.spec import study_from_canonical

        point = resolve_point(study_from_canonical(json.loads(ds.attrs["study_json"])).base, point)[0]
    folder = Path(results) if Path(results).is_dir() else Path(results).parent
    name = f"report_{quantity}" if stability else f"report_{quantity}_{point or 'worst'}"
    target = Path(out) if out else folder / portable_name(name)
    check_folder(target)
    report = write_report(ds, target, quantity, point, contour, dpi)
    if not (as_json or as_csv):
        click.echo(report.headline)
    emit(report.tables["ranking"], report.to_dict(), as_json, as_csv)
    if not (as_json or as_csv):
        click.echo(f"report: {target} ({len(report.files)} files)")


def _vary_item(item):
    """``NAME=LOW:HIGH`` as ``(name, (low, high))``, each bound in the parameter's unit and kind."""
    name, sep, rng = str(item).partition("=")
    lo_hi = rng.split(":")
    if not sep or len(lo_hi) != 2:
        raise invalid("--vary", repr(item), "", "NAME=LOW:HIGH")
    name = name.strip()
    try:
        kind = parameter_kind(name)
    except RailrideError:
        kind = None  # the unknown name is refused by minimize_max_index, with the allowed names
    return name, tuple(parse_number(x, f"--vary {shorten(name)}", parameter_unit(name) if kind else "", kind)
                       for x in lo_hi)


def _stage_item(field, pair):
    """The type of ``STAGE=LOW:HIGH`` (pair) or ``STAGE=METRES`` items: ``(stage, (low, high) or value)`` [m]."""
    allowed = "STAGE=LOW:HIGH" if pair else "STAGE=VALUE"

    def parse(item):
        stage, sep, rest = str(item).partition("=")
        parts = rest.split(":")
        if not sep or len(parts) != (2 if pair else 1):
            raise invalid(field, repr(item), "m", f"{allowed} (stage secondary or primary)")
        stage = stage.strip().lower()
        values = tuple(parse_number(p, f"{field} {shorten(stage)}", "m") for p in parts)
        return stage, values if pair else values[0]

    return Parsed(allowed.lower(), parse)


def _each_once(what):
    """A callback turning repeated ``(key, value)`` items into a dict, refusing a key given twice."""
    def callback(ctx, param, items):
        out = {}
        for key, value in items:
            if key in out:
                raise InputError(f"{param.opts[0]} {key} was given twice: give each {what} once")
            out[key] = value
        return out

    return callback


STABILITY_SPEEDS = "20:600:5"
"""The speed range of ``optimize --stability`` when ``--speeds`` is not given [km/h]."""

_VERTICAL_ONLY = ("config_path", "bending_frequency", "point", "index", "track", "method", "static_deflection",
                  "stroke_limit")


def _maximized(text):
    from ..stability.outputs import stability_output

    return stability_output(text).key


def _limit(text):
    from ..study.limits import parse_limit

    return parse_limit(text)


def _each_index_once(ctx, param, items):
    seen = [c.index for c in items]
    twice = next((k for k in seen if seen.count(k) > 1), None)
    if twice is not None:
        raise InputError(f"--subject-to limits {twice} twice: give each index once")
    return tuple(items)


COMFORT_SPEEDS = "20:250:10"
"""The speeds of ``optimize --subject-to``'s comfort maximum when ``--comfort-speeds`` is not given [km/h]."""

_WITH_LIMITS = ("point", "track", "method")
"""The ride's options ``optimize --stability --subject-to`` takes for the limited comfort indices."""


@click.command("optimize")
@click.option("--vary", "vary", multiple=True, required=True, type=Parsed("name=low:high", _vary_item),
              callback=_each_once("parameter"),
              help="A parameter and its bounds, NAME=LOW:HIGH (SI units; repeat for more).")
@config_option
@bending_option
@speeds_option("20:250:10", "Speeds [km/h] over which the maximum is taken: a:b:s or a comma list.")
@click.option("--point", type=str, default="M", show_default=True,
              help="M, B1, B2, x=METRES, seat:N, a comma list (the maximum over them), worst (every 0.25 m of "
                   "the carbody) or seats (every passenger's seat of a described vehicle).")
@index_option("rq", "The index minimised: rq or rc (Wz), or any study output (wz_rq, wz_rc, rms, ...), or nva "
                   "(EN 12299's seated N_VA) with --seat.", MAP_INDEX)
@track_option
@method_option
@click.option("--static-deflection", "static_deflection", multiple=True,
              type=_stage_item("--static-deflection", pair=True), callback=_each_once("stage"),
              help="Constraint STAGE=LOW:HIGH [m]: the static compression of the secondary or primary "
                   "suspension under the vehicle's weight within LOW..HIGH (repeat per stage).")
@click.option("--stroke-limit", "stroke_limit", multiple=True,
              type=_stage_item("--stroke-limit", pair=False), callback=_each_once("stage"),
              help="Constraint STAGE=METRES: the 3-sigma dynamic stroke of the secondary or primary "
                   "suspension at every speed at most this (repeat per stage).")
@click.option("--stability", "stability", type=str, default=None,
              help="Maximise the stability of this case instead (a case file or a shipped case: paper_coach, "
                   "bogie_fixed_frame, karnopp_wheelset); --vary then names its keys, SECTION.KEY=LOW:HIGH, and "
                   f"--speeds is the range searched [default {STABILITY_SPEEDS}].")
@click.option("--maximize", "maximize", type=Parsed("output", _maximized), default=None,
              help="With --stability: the output maximised, critical_speed (critical_speed_kmh) or least_damping "
                   "[default: critical_speed].")
@click.option("--subject-to", "subject_to", multiple=True, type=Parsed("index<=limit", _limit),
              callback=_each_index_once,
              help="With --stability VEHICLE: a comfort limit INDEX<=LIMIT, e.g. wz_rc_y<=2.0: the maximum of the "
                   "index over --comfort-speeds and --point (with --track and --method) at most LIMIT [its unit] "
                   "(repeat per index; the search is then SLSQP). VEHICLE is a vehicle file with both planes or "
                   "paper_coach.")
@click.option("--comfort-speeds", "comfort_speeds", type=SPEEDS, default=COMFORT_SPEEDS, show_default=True,
              help="With --subject-to: the speeds [km/h] the limited index's maximum is taken over (a:b:s or a "
                   "comma list).")
@click.option("--seed", type=integer_type("--seed", 0), default="0", show_default=True,
              help="Seed of the Sobol' start points.")
@seat_option("Seat transmissibility TOML (as for railride wz): with --index nva, or a limit --subject-to nva<=LIMIT, "
             "EN 12299's seated N_VA of that seat standing on the floor at each --point.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=str), default=None,
              help="Write the index against speed, base and optimum, to this PNG (replacing a file only if "
                   "railride wrote it; with --stability the least damping ratio).")
@format_options
def optimize_cmd(vary, config_path, bending_frequency, speeds, point, index, track, method, static_deflection,
                 stroke_limit, stability, maximize, subject_to, comfort_speeds, seed, seat_path, plot_path, as_json,
                 as_csv):
    """Find the bounded parameters that minimise the maximum of an index over speed and points (scipy.optimize).

    Constraints on the suspension's working space are computed from the model:
    the static deflection of a stage solves K p0 = -g M u (the weight on the
    stage's springs), the dynamic stroke is 3 sigma of the stage's extension,
    sigma from its PSD on the same frequency plan as Wz.
    """
    from ..io.outputs import OutputWriter, check_folder, write_figure
    from ..study.optimize import minimize_max_index

    if plot_path:
        if Path(plot_path).is_dir():
            raise invalid("--plot", repr(plot_path), "", "a PNG file name (it is a folder)")
        check_folder(Path(plot_path).parent, "--plot folder")
        if Path(plot_path).parent.is_dir():  # a folder still to create is made only when writing
            OutputWriter(Path(plot_path).parent, "--plot").preflight([Path(plot_path).name])
    if stability is not None:
        seat = _seat(seat_path, [c.index for c in subject_to], "--subject-to")
        _optimize_stability(vary, speeds, stability, maximize, seed, plot_path, as_json, as_csv, subject_to,
                            comfort_speeds, seat)
        return
    if maximize is not None:
        raise invalid("--maximize", repr(maximize), "", "only with --stability CASE (the ride's index is minimised: --index)")
    if subject_to:
        raise invalid("--subject-to", repr(subject_to[0].text), "", "only with --stability VEHICLE (a comfort limit "
                      "on maximising the critical speed)")
    if click.get_current_context().get_parameter_source("comfort_speeds") is not click.core.ParameterSource.DEFAULT:
        raise InputError("--comfort-speeds is only used with --stability VEHICLE --subject-to INDEX<=LIMIT")
    seat = _seat(seat_path, [index], "--index")   # after the refusals of --stability's own options: they name the mistake
    cfg = load_config(config_path, bending_frequency, track)
    note(getattr(cfg.track, "conversion", ""))
    result = minimize_max_index(cfg.vehicle, vary, speeds, point, index, cfg.track, method,
                                static_deflection=static_deflection, stroke_limit=stroke_limit, seed=seed, seat=seat)
    if plot_path:
        write_figure(plot_path, result.plot())
    if not (as_json or as_csv):
        click.echo("\n".join(result.summary_lines(method)))
    emit(result.to_pandas(), result.to_dict(), as_json, as_csv)


def _seat(seat_path, indices, field):
    """The seat of ``optimize --seat``: refused in one line without a seated index among ``indices`` (``field``
    names them), and a seated index without it (:func:`railride.cli.types.load_seat`)."""
    from ..comfort.indices import SEATED

    seated = [q for q in indices if q in SEATED]
    if seat_path is not None and not seated:
        what = ("a limit --subject-to nva<=LIMIT" if field == "--subject-to" else "--index nva")
        found = f"the {field} is {', '.join(indices)}, rated on the floor" if indices else f"no {field} is given"
        raise invalid("--seat", repr(seat_path), "", f"only with {what} ({found})")
    if seat_path is None and seated and field == "--subject-to":
        from .types import SEAT_NEEDED

        raise invalid(field, ", ".join(seated), "", f"{', '.join(seated)} with --seat FILE only ({SEAT_NEEDED})")
    return load_seat(seat_path, seated)


def _optimize_stability(vary, speeds, case_name, maximize, seed, plot_path, as_json, as_csv, subject_to=(),
                        comfort_speeds=None, seat=None):
    """``optimize --stability CASE``: :func:`railride.study.optimize_stability.maximize_stability`; with
    ``--subject-to``, :func:`railride.study.optimize_stability.maximize_stability_subject_to`."""
    from ..io.outputs import write_figure
    from ..stability.cases import resolve_case
    from ..study.optimize_stability import maximize_stability, maximize_stability_subject_to, vehicle_of_case

    ctx = click.get_current_context()
    if not subject_to and ctx.get_parameter_source("comfort_speeds") is not click.core.ParameterSource.DEFAULT:
        raise InputError("--comfort-speeds is only used with --subject-to INDEX<=LIMIT")
    for name in _VERTICAL_ONLY:
        if subject_to and name in _WITH_LIMITS:
            continue
        if ctx.get_parameter_source(name) is not click.core.ParameterSource.DEFAULT:
            option = "--config" if name == "config_path" else "--" + name.replace("_", "-")
            raise invalid(option, repr(ctx.params[name]), "", "none with --stability (it belongs to the vertical ride)")
    if ctx.get_parameter_source("speeds") is click.core.ParameterSource.DEFAULT:
        speeds = parse_speeds(STABILITY_SPEEDS)
    if subject_to:
        from ..track import track_spectrum

        cfg = vehicle_of_case(case_name)
        spec = cfg.track if ctx.params["track"] is None else track_spectrum(ctx.params["track"])
        note(getattr(spec, "conversion", ""))
        result = maximize_stability_subject_to(cfg.vehicle, vary, speeds, subject_to, comfort_speeds, ctx.params["point"],
                                               spec, ctx.params["method"], maximize or "critical_speed_kmh",
                                               seed=seed, source=shorten(case_name), seat=seat)
    else:
        case = resolve_case(case_name, field="--stability")
        result = maximize_stability(case, vary, speeds, maximize or "critical_speed_kmh", seed=seed)
    if plot_path:
        write_figure(plot_path, result.plot())
    if not (as_json or as_csv):
        click.echo("\n".join(result.summary_lines()))
    emit(result.to_pandas(), result.to_dict(), as_json, as_csv)


COMMANDS: list = [sweep_cmd, sweep_report_cmd, optimize_cmd]
"""The click commands of this module, registered by :mod:`railride.cli`."""
