"""Core commands: ``params``, ``modes``, ``wz``, ``psd``, ``frf``.

The solvers, the modal analysis and pandas are imported inside each command, so
that ``railride COMMAND --help`` starts without them.
"""

from __future__ import annotations

import click
import numpy as np

from ..comfort.indices import INDICES, SEATED
from ..comfort.sperling import sperling_weighting
from ..config import config_to_toml, load_config
from ..errors import invalid
from ..model.points import point_labels, resolve_point
from .common import emit, note
from .types import (
    INDEX_CHOICES,
    POINT_HELP,
    bending_option,
    config_option,
    format_options,
    grid_options,
    index_option,
    load_seat,
    method_option,
    points_option,
    seat_option,
    speed_option,
    speeds_option,
    track_option,
    vehicle_indices,
)

__all__ = ["COMMANDS", "params_cmd", "modes_cmd", "wz_cmd", "psd_cmd", "frf_cmd"]

COMMANDS: list = []


def _command(f):
    COMMANDS.append(f)
    return f


@_command
@click.command("params")
@config_option
@click.option("--preset", type=str, default=None,
              help="Print a preset vehicle file instead: paper, paper-2-modes, paper-with-equipment or paper-lateral "
                   "(the paper's coach with its lateral set, for railride stability too).")
def params_cmd(config_path, preset):
    """Print the vehicle parameters as TOML, with units in comments.

    ``--preset NAME`` prints the complete file of a preset vehicle, a start for your own.
    """
    from ..config import Config
    from ..vehicle_file import PRESETS
    from ..vehicle_file import preset as preset_vehicle

    if preset is None:
        click.echo(config_to_toml(load_config(config_path)), nl=False)
        return
    if config_path is not None:
        raise invalid("--preset", repr(preset), "", "without --config (a preset is a whole vehicle file)")
    config = Config(preset_vehicle(preset))
    click.echo(f"# preset {preset}: {PRESETS[preset][0]}\n" + config_to_toml(config), nl=False)


@_command
@click.command("modes")
@config_option
@bending_option
@click.option("--plot", "plot_path", type=str, default=None,
              help="Write a PNG of the mode shapes along the carbody: every carbody mode and the attached bodies.")
@format_options
def modes_cmd(config_path, bending_frequency, plot_path, as_json, as_csv):
    """Natural frequencies, damped frequencies and damping ratios of all modes.

    ``frequency_hz`` is the undamped natural frequency (``K φ = ω² M φ``);
    ``damped_frequency_hz`` and ``damping_ratio`` come from the damped poles.
    Each mode is named by where its kinetic energy sits; ``energy_share`` is the
    share of the mode's kinetic energy in the named bodies (1 = all of it).
    """
    from ..io.outputs import check_output, write_figure
    from ..model.modes import modal_analysis

    target = None if plot_path is None else check_output(plot_path, "--plot", {".png": "png"})[0]
    cfg = load_config(config_path, bending_frequency)
    ma = modal_analysis(cfg.vehicle)
    if target is not None:
        write_figure(target, ma.plot())
    if not (as_json or as_csv):
        click.echo("frequency_hz: undamped natural frequency; energy_share: share of the mode's kinetic energy "
                   "in the bodies that name it")
    emit(ma.to_pandas(), ma.to_dict(), as_json, as_csv)
    if not (as_json or as_csv):
        for line in ma.carbody_lines():
            click.echo(line)


@_command
@click.command("wz")
@config_option
@bending_option
@track_option
@speeds_option("20:250:10")
@points_option()
@method_option
@index_option("all", f"Indices to give, a comma list of {', '.join(INDEX_CHOICES)}, or all (the lateral ones, "
                     "from wz_rq_y on, for a vehicle with a lateral set: the default coach has one); the EN 12299 / "
                     f"ISO 2631-1 ones are predicted from the PSDs. {', '.join(SEATED)} (seated) comes with --seat.")
@seat_option("Seat transmissibility TOML (seat pan z, y and backrest x from the floor: tables, one-DOF forms or "
             "rigid): adds EN 12299's seated N_VA at every point, the seat standing on the floor there.")
@format_options
def wz_cmd(config_path, bending_frequency, track, speeds, points, method, index, seat_path, as_json, as_csv):
    """Sperling Wz (RQ, RC) and the EN 12299 / ISO 2631-1 indices over speed, both planes.

    The Wz form is printed with the table and carried in the JSON (``method``):
    paper, [(1/pi) int Ga^1.5 B^3 dw]^(1/10) (paper eqs. 47-48), or rms,
    [(1/pi) int Ga B^2 dw]^0.15 = sigma_w^0.3, Ga the acceleration PSD per rad/s
    in cm/s^2 and B the RQ or RC weighting. For a sine the rms form gives
    2^-0.15 times Sperling's (a B)^0.3; railride analyze's PSD form of a record
    is exactly 2^0.15 times the rms form. The EN 12299 and ISO 2631-1 indices
    (Wb r.m.s., expected Cc_z, a_zP95, the vertical part 6 a_zP95 of N_MV, Wk
    a_w) are predicted from the same PSD for a stationary Gaussian acceleration
    (a_zP95 by a two-moment gamma approximation of the 5-s mean square). With a
    lateral set (the default
    coach has one) the lateral plane's indices are given too: Sperling Wz of the
    lateral floor acceleration (1.25 B), its r.m.s., Cc_y, a_yP95, Wd a_w,y, the
    longitudinal ones, the complete N_MV and N_VD and the ISO 2631-1 vector sums,
    on the track's alignment and cross-level (docs: theory, lateral comfort).
    With --seat FILE, EN 12299's seated mean comfort N_VA (complete method:
    floor z, seat pan y and z, backrest x) is given as well, the seat's
    accelerations being its transmissibility times the floor's; without a
    seat it is not given, and the output says why.
    """
    from ..frequency.sweep import QUANTITIES, speed_sweep

    cfg = load_config(config_path, bending_frequency, track)
    seat = load_seat(seat_path, index)
    spec = cfg.track
    note(getattr(spec, "conversion", ""))
    index = vehicle_indices([q for q in index if q not in SEATED], cfg.vehicle, spec)
    if seat is not None:
        index = [*index, *SEATED]
    labels = point_labels(cfg.vehicle, points)
    result = speed_sweep(cfg.vehicle, speeds, labels, spec, method, indices=[q for q in index if q not in QUANTITIES],
                         seat=seat)
    lines = result.summary_lines(index, getattr(spec, "reading", "railride"))
    extra = {}
    if seat is not None:
        lines.append(f"seated ({seat.describe()}; the seat on the floor at each point, not loading it): "
                     + "; ".join(f"{INDICES[q].column} = {INDICES[q].description}" for q in SEATED))
        extra["seat"] = seat.describe()
    elif any(q in result.indices for q in INDEX_CHOICES if INDICES[q].direction != "z"):
        from ..comfort.three_axis import NVA_ABSENT

        lines.append(NVA_ABSENT)
        extra["not_given"] = {q: NVA_ABSENT for q in SEATED}
    text = not (as_json or as_csv)
    if text:
        click.echo("\n".join(lines))
    emit(result.to_columns(index, ratings=text),
         {**result.to_dict(index), "track_reading": getattr(spec, "reading_text", "railride convention"), **extra},
         as_json, as_csv, "{:.3f}")


def _spectrum_common(f):
    f = config_option(f)
    f = bending_option(f)
    f = speed_option()(f)
    f = click.option("--point", type=str, default="M", show_default=True, help=POINT_HELP)(f)
    f = click.option("--undamped", is_flag=True, help="Set every damping constant to zero.")(f)
    return f


@_command
@click.command("psd")
@_spectrum_common
@track_option
@click.option("--weighting", type=str, default="none", show_default=True, help="none, rq or rc.")
@click.option("--per-hz", "per_hz", is_flag=True,
              help="Give the usual one-sided PSD per Hz, (m/s^2)^2/Hz (twice the default per-rad/s value).")
@grid_options(0.0, 30.0, 0.01)
@format_options
def psd_cmd(config_path, bending_frequency, speed, point, undamped, track, weighting, per_hz, fmin, fmax, df,
            as_json, as_csv):
    """Carbody acceleration PSD [(m/s^2)^2/(rad/s)] at one point and speed.

    By default the PSD is per rad/s in railride's convention, variance =
    (1/pi) int_0^inf G dw, which is half the usual one-sided PSD per Hz
    (G1(f) = 2 G(2 pi f)); --per-hz gives the one-sided PSD per Hz, whose
    integral over f is the variance.
    """
    from ..frequency.grid import frequency_grid
    from ..frequency.response import acceleration_psd

    cfg = load_config(config_path, bending_frequency, track)
    spec = cfg.track
    note(getattr(spec, "conversion", ""))
    label, _ = resolve_point(cfg.vehicle, point)
    sperling_weighting(weighting)
    resp = acceleration_psd(cfg.vehicle, speed, label, spec, weighting, frequency_grid(fmin, fmax, df),
                            damped=not undamped)
    _check_finite(resp.values, "PSD")
    resp = resp.per_hz() if per_hz else resp
    payload = resp.to_dict(spec)
    if not (as_json or as_csv):
        click.echo(f"acceleration PSD at {label}, {speed:g} km/h, weighting {resp.weighting}, "
                   f"{'undamped' if undamped else 'damped'}, track {spec.name} ({getattr(spec, 'reading', 'railride')} "
                   f"reading): {resp.unit}, {payload['convention']}")
    emit(resp.to_columns(), payload, as_json, as_csv)


def _check_finite(values, name):
    if not np.all(np.isfinite(values)):
        raise invalid(name, "non-finite", "", "finite values: a vehicle parameter of extreme magnitude makes the "
                      "system singular to working precision")


@_command
@click.command("frf")
@_spectrum_common
@grid_options(0.0, 50.0, 0.01)
@format_options
def frf_cmd(config_path, bending_frequency, speed, point, undamped, fmin, fmax, df, as_json, as_csv):
    """Magnitude of the carbody acceleration FRF [(m/s^2)/m] at one point and speed."""
    from ..frequency.grid import frequency_grid
    from ..frequency.response import acceleration_frf

    cfg = load_config(config_path, bending_frequency)
    label, _ = resolve_point(cfg.vehicle, point)
    frf = acceleration_frf(cfg.vehicle, speed, label, frequency_grid(fmin, fmax, df), damped=not undamped)
    _check_finite(np.abs(frf.values), "FRF")
    if not (as_json or as_csv):
        click.echo(f"acceleration FRF magnitude at {label}, {speed:g} km/h, {'undamped' if undamped else 'damped'}: "
                   f"{frf.unit}, i.e. (m/s^2) per m of irregularity")
    emit(frf.to_columns(), frf.to_dict(), as_json, as_csv)
