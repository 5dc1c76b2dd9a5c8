"""Command-line commands of the time domain: ``simulate`` and ``analyze``.

Every value is checked before any work starts; a bad one gives one line and
exit status 2 (:func:`railride.cli.common.run_main`), and nothing is written.
"""

from __future__ import annotations

import os
import sys

import click

from ..config import load_config
from ..errors import invalid
from ..io.inputs import MAX_TABLE_BYTES
from .common import emit, existing_file, note
from .types import (
    Parsed,
    bending_option,
    config_option,
    format_options,
    fs_option,
    integer_type,
    number_type,
    parse_names,
    points_option,
    speed_option,
    split_names,
    track_option,
)

__all__ = ["COMMANDS", "simulate_cmd", "analyze_cmd"]

@click.command("simulate")
@speed_option("Constant speed [km/h], at least 1.")
@click.option("--length", type=number_type("length", "m"), required=True,
              help="Recorded distance [m] (after an unrecorded lead-in); a run has at most 1e8 samples.")
@click.option("--seed", type=integer_type("seed", 0), default="0", show_default=True,
              help="Track seed: same seed, same track.")
@fs_option("500", "Sampling rate [Hz]: above 60 (analysis to 30 Hz), at most 100 samples per period of the fastest "
                  "mode (70.6 kHz for the paper's vehicle).")
@points_option(help="Carbody points: M, B1, B2, x=METRES, each optionally with ,y=METRES off the centre line "
                    "(a 3-D run).")
@config_option
@bending_option
@track_option
@click.option("--track-profile", "track_profile", type=str, default=None,
              callback=existing_file("profile", MAX_TABLE_BYTES),
              help="Run over a measured record instead of a random track: a level record (CSV: x_m and eta_mm or "
                   "eta_m) or a four-channel one (level, alignment, cross_level, gauge, or the rails); see railride "
                   "track analyze.")
@click.option("--profile-units", type=click.Choice(["mm", "m"]), default=None,
              help="Unit of the --track-profile irregularity column when its name does not say it.")
@click.option("--profile", "profile_method", type=str, default="auto", show_default=True,
              help="Track synthesis: filtered (exact, streamed; ORE/ERRI/German and stable rational spectra), "
                   "spectral (random phases, held in memory; any spectrum) or auto (filtered where it applies).")
@click.option("--coordinates", is_flag=True, help="Also write every coordinate (p_, v_, a_) and the wheelset inputs.")
@click.option("--lateral/--no-lateral", "lateral", default=None,
              help="Run the lateral plane too (ay_ columns) or not [default: when the vehicle has a lateral set and "
                   "the track lateral channels].")
@click.option("--settle", type=number_type("settle", "s"), default=None,
              help="Unrecorded lead-in [s] [default: 60 dB decay of the slowest mode].")
@click.option("--out", "out", type=str, required=True,
              help="Output file: *.csv or *.parquet; an existing file is replaced only if railride wrote it "
                   "(listed in railride-manifest.json beside it).")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON (columns, units, r.m.s.).")
def simulate_cmd(speed, length, seed, fs, points, config_path, bending_frequency, track, track_profile,
                 profile_units, profile_method, coordinates, lateral, settle, out, as_json):
    """Simulate a run over a synthetic random track (exact discrete-time model; both planes with a lateral set)."""
    from ..io.outputs import check_output
    from ..model.vehicle import as_vehicle
    from ..timedomain.simulation import setup_simulation, write_simulation

    cfg = load_config(config_path, bending_frequency, None if track_profile else track)
    if track_profile is not None:
        from ..track import read_track

        if track is not None:
            raise invalid("--track", repr(track), "", "no --track with --track-profile (the record is the track)")
        spec = read_track(track_profile, profile_units)
    else:
        spec = cfg.track
        note(getattr(spec, "conversion", ""))
    setup = setup_simulation(cfg.vehicle, speed, length, seed, fs, split_names(points), spec, coordinates,
                             profile_method, settle, lateral=lateral)
    check_output(out)
    if lateral is None and not setup.lateral and as_vehicle(cfg.vehicle).lateral is not None:
        note(f"the lateral plane was not run: the track {setup.track.name!r} has no alignment and cross-level "
             "(a four-channel record or a track with lateral channels runs it)")
    if sys.stderr.isatty():
        with click.progressbar(length=setup.n_samples, label="simulating", file=sys.stderr) as bar:
            summary = write_simulation(setup, out, progress=bar.update)
    else:
        summary = write_simulation(setup, out)
    if as_json:
        emit({}, summary.to_dict(setup), as_json=True)
        return
    for line in summary.summary_lines(setup):
        click.echo(line)


_PNG = {".png": "png"}
_COLUMNS, _DIRECTIONS = (Parsed("names", lambda text, f=field: parse_names(text, f, "a comma list, e.g. ax,ay,az"))
                         for field in ("column", "direction"))


@click.command("analyze")
@click.argument("file", type=str, callback=existing_file("file", MAX_TABLE_BYTES))
@fs_option()
@click.option("--time-column", type=str, default=None,
              help="Time column: seconds, epoch seconds or ISO 8601 time stamps [default: a column named t, time, "
                   "time_s, t_s or timestamp when --fs is not given].")
@click.option("--column", "columns", type=_COLUMNS, default=None,
              help="Acceleration column(s), comma separated, e.g. ax,ay,az [default: az, else all ax/ay/az/az_*].")
@click.option("--direction", "directions", type=_DIRECTIONS, default=None,
              help="Direction x, y or z of each column, e.g. x,y,z [default: from the names ax, ay, az, az_*].")
@click.option("--units", type=click.Choice(["auto", "m/s2", "g"]), default="auto", show_default=True,
              help="Units of the columns; auto refuses values that look like g.")
@click.option("--sep", type=click.Choice([",", ";", "tab"]), default=None,
              help="CSV separator [default: the one of , ; tab in the header line].")
@click.option("--decimal", type=click.Choice([".", ","]), default=None,
              help="CSV decimal mark [default: comma when the file is not comma separated and holds numbers "
                   "like 0,0125].")
@click.option("--comment", type=str, default="#", show_default=True,
              help="Character of the CSV metadata lines above the header (skipped).")
@click.option("--segment", type=number_type("segment", "s"), default="5", show_default=True,
              help="Wz segment and Welch segment [s] (segment_s of sperling_wz, whose default is the same).")
@click.option("--zone", type=number_type("zone", "s"), default="300", show_default=True,
              help="EN 12299 N_MV zone [s]; the standard's is 300 s.")
@click.option("--realisation", type=click.Choice(["fft", "iir", "periodic"]), default="fft", show_default=True,
              help="Weighting filters: exact on FFT lines of the zero-padded record (filter from rest), prewarped "
                   "bilinear IIR (refused below its 0.5 dB sampling rate), or exact on the periodic extension.")
@click.option("--plot", "plot_path", type=str, default=None,
              help="Write a PNG of the weighted spectra and Cc(t) (replacing a file only if railride wrote it).")
@click.option("--paper-form", is_flag=True, default=False,
              help="Also the paper's spectral Wz form (railride wz's) on the record's PSD: wz_rq_paper, wz_rc_paper.")
@format_options
def analyze_cmd(file, fs, time_column, columns, directions, units, sep, decimal, comment, segment, zone, realisation,
                plot_path, paper_form, as_json, as_csv):
    """Comfort of an acceleration record: Sperling Wz (RQ, RC), EN 12299 Cc and N_MV, ISO 2631-1 a_w.

    Three axes give N_MV: --column ax,ay,az --direction x,y,z (directions default from the names).
    """
    from ..io.outputs import check_output, write_figure
    from ..records import analyze_record, read_record, unit_notes

    target = None if plot_path is None else check_output(plot_path, "--plot", _PNG)[0]
    record = read_record(file, columns, directions, time_column, fs, units, sep, decimal, comment)
    result = analyze_record(record, segment, zone, realisation)
    for line in unit_notes(record, units):
        note(line)
    if record.reading:
        click.echo(f"railride: read {os.path.basename(file)}: {record.reading}", err=True)
    if target is not None:
        write_figure(target, result.plot())
    emit(result.to_pandas(paper_form), result.to_dict(), as_json, as_csv)
    if as_json or as_csv:
        return
    for line in result.summary_lines(paper_form):
        click.echo(line)


COMMANDS: list = [simulate_cmd, analyze_cmd]
"""The click commands of this module, registered by :mod:`railride.cli`."""
