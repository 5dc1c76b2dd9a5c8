"""Command-line command ``railride reproduce``: the paper end to end (imported lazily: matplotlib)."""

from __future__ import annotations

import click

from ..config import load_config
from .common import emit, note
from .types import (
    FORMATS,
    config_option,
    dpi_option,
    format_options,
    integer_type,
    load_seat,
    number_type,
    seat_option,
    speeds_option,
    track_option,
)

__all__ = ["COMMANDS", "reproduce_cmd", "report_cmd"]

_PAPER_SOURCE = "the paper's vehicle (Table 1, errata applied)"


@click.command("reproduce")
@click.option("--out", "out_dir", type=str, default="railride-output", show_default=True,
              help="Output folder; created if missing. Only files railride wrote there are ever replaced.")
@click.option("--format", "formats", type=FORMATS, default="png", show_default=True,
              help="Image formats: a comma list of png, svg, pdf.")
@config_option
@dpi_option("150")
@click.option("--jobs", type=integer_type("jobs", 1, 64), default="2", show_default=True,
              help="Processes that draw the figures (1: draw them in this process); the output does not depend on it.")
def reproduce_cmd(out_dir, formats, config_path, dpi, jobs):
    """Write Tables 1-2 and Figures 2-15 of the paper, their data (CSV), findings.json and index.html.

    With --config, the same analysis runs for your own vehicle. The report
    page starts with the vehicle's verdict (maximum over speed per point and
    index, its speed and rating, the worst carbody position), also printed
    here. Progress is shown figure by figure when stderr is a terminal.
    """
    from ..config import Config
    from ..paper.reproduction import reproduce

    cfg = load_config(config_path) if config_path else Config()     # the paper's coach: the paper is vertical
    source = f"--config {config_path}" if config_path else _PAPER_SOURCE
    result = reproduce(out_dir, formats, cfg.vehicle, cfg.track, dpi, source=source, jobs=jobs,
                       passenger_area=cfg.passenger_area)
    if result.verdict is not None and result.verdict.lateral_left_out:
        note(f"the lateral verdict is left out: {result.verdict.lateral_left_out}")
    click.echo("\n".join(result.summary_lines()))


@click.command("report")
@config_option
@click.option("--out", "out_dir", type=str, default="railride-report", show_default=True,
              help="Output folder; created if missing. Only files railride wrote there are ever replaced.")
@speeds_option("20:250:1", "Speeds [km/h] over which the maxima are taken: a:b:s or a comma list.")
@click.option("--position-step", "position_step", type=number_type("position step", "m"), default="0.25",
              show_default=True,
              help="Spacing of the carbody positions searched for the worst one [m].")
@track_option
@seat_option("Seat transmissibility TOML (as for railride wz): EN 12299's seated N_VA joins the lateral verdict, "
             "the seat standing on the floor at each point.")
@format_options
def report_cmd(config_path, out_dir, speeds, position_step, track, seat_path, as_json, as_csv):
    """The vehicle's ride verdict: per point and index the maximum over speed, its speed and rating, the worst position.

    Writes verdict.csv, verdict.json, verdict_positions.csv, verdict_positions.png
    (max Wz over speed along the carbody) and index.html to --out and prints the
    verdict (--json / --csv: the verdict's JSON or CSV).
    """
    from ..paper.report import write_verdict_report
    from ..paper.verdict import verdict_lines

    cfg = load_config(config_path, None, track)
    seat = load_seat(seat_path, [])
    source = f"--config {config_path}" if config_path else _PAPER_SOURCE + (
        " with railride's built-in lateral set (railride params --preset paper-lateral)"
        if cfg.vehicle.lateral is not None else "")
    command = f"railride reproduce --config {config_path}" if config_path else "railride reproduce"
    verdict, files = write_verdict_report(out_dir, cfg.vehicle, cfg.track, speeds, position_step, source,
                                          cfg.passenger_area, command, seat)
    if verdict.lateral_left_out:
        note(f"the lateral verdict is left out: {verdict.lateral_left_out}")
    if as_json or as_csv:
        emit(verdict.to_pandas(), verdict.to_dict(), as_json, as_csv)
        return
    click.echo("\n".join(verdict_lines(verdict)))
    shown = out_dir.rstrip("/") or out_dir
    click.echo(f"railride: wrote {len(files)} files to {shown}/ (report: {shown}/index.html)")


COMMANDS: list = [reproduce_cmd, report_cmd]
