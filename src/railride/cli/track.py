"""The ``railride track`` commands: show, compare and plot spectra; analyse a measured record.

Every value is checked before any work starts; a bad one gives one line and
exit status 2 (:func:`railride.cli.common.run_main`), and nothing is written.
"""

from __future__ import annotations

import click

from ..errors import invalid
from ..io.inputs import MAX_TABLE_BYTES
from ..ranges import parse_number
from .common import check_formats, emit, existing_file, note
from .types import Parsed, format_options, number_list, number_type

__all__ = ["COMMANDS", "track_group", "show_cmd", "analyze_profile_cmd"]

COMMANDS: list = []
"""The click commands of this module, registered by :mod:`railride.cli`."""

_PNG = {".png": "png"}
_CSV = {".csv": "csv"}
_UNITS = ["m2-per-rad", "cm2-per-rad", "m2-per-cycle", "mm2-per-cycle"]


@click.group("track")
def track_group():
    """Track spectra in four channels (library, tables, rational) and measured records.

    railride track show NAME... prints, compares and plots spectra; railride track analyze FILE estimates a
    measured record's PSD. Units and conventions: railride track show --help.
    """


COMMANDS.append(track_group)


def _band(text):
    parts = str(text).split(":")
    if len(parts) != 2:
        raise invalid("--band", repr(text), "m", "MIN:MAX wavelengths, e.g. 3:25")
    lo, hi = (parse_number(p, "--band", "m") for p in parts)
    if not 0 < lo < hi:
        raise invalid("--band", repr(text), "m", "0 < MIN < MAX")
    return lo, hi


_BAND = Parsed("min:max", _band)


def _channel(text):
    from ..track.spectra import CHANNELS

    if text not in CHANNELS:
        raise invalid("--channel", repr(text), "", "one of " + ", ".join(CHANNELS))
    return text


_CHANNEL = Parsed("channel", _channel)


@track_group.command("show")
@click.argument("names", nargs=-1)
@click.option("--list", "list_only", is_flag=True, help="List the library: name, form, source.")
@click.option("--units", type=click.Choice(_UNITS), default="m2-per-rad", show_default=True,
              help="PSD unit printed and plotted (per rad/m in railride's convention, per cycle/m one-sided).")
@click.option("--wavelengths", type=number_list("--wavelengths", "m", positive=True), default="100,50,25,10,5,3,1",
              show_default=True,
              help="Wavelengths [m] at which the PSD is printed (comma list).")
@click.option("--band", type=_BAND, default="3:25", show_default=True,
              help="Wavelength band MIN:MAX [m] of the printed standard deviation (EN 13848 D1 is 3:25).")
@click.option("--channel", type=_CHANNEL, default="level", show_default=True,
              help="Channel: level, alignment, cross-level (the height difference z_L - z_R) or gauge "
                   "(railride track show --list gives the channels of each spectrum).")
@click.option("--convention", type=click.Choice(["railride", "one-sided", "two-sided"]), default=None,
              help="Convention of a PSD table FILE.csv given as a NAME, if it has no '# convention =' line.")
@click.option("--plot", "plot_path", type=str, default=None,
              help="Write a PNG comparing the spectra (replacing a file only if railride wrote it).")
@format_options
def show_cmd(names, list_only, units, wavelengths, band, channel, convention, plot_path, as_json, as_csv):
    """Print (and plot) track spectra in chosen units, with their standard deviation over a wavelength band.

    NAMES are library names (railride track show --list) or PSD tables FILE.csv; --channel chooses the
    channel of a library name (a table is shown as the channel given; one stating another is refused).
    """
    import pandas as pd

    from ..io.outputs import check_output, write_figure
    from ..track.comparison import CHANNEL_NOTE, READING_NOTE, compare_spectra, library_listing, named_spectra

    if list_only or not names:
        rows, payload = library_listing()
        emit(pd.DataFrame(rows), payload, as_json, as_csv)
        if not (as_json or as_csv):
            click.echo(f"\n{READING_NOTE}\n{CHANNEL_NOTE}")
        return
    check_formats(as_json, as_csv)
    target = None if plot_path is None else check_output(plot_path, "--plot", _PNG)[0]
    spectra = named_spectra(names, convention, channel)
    for spec in spectra:
        note(getattr(spec, "conversion", ""))
    result = compare_spectra(spectra, wavelengths, band, units, channel)
    if target is not None:
        from ..track.plots import track_spectra_plot

        write_figure(target, track_spectra_plot(list(result.spectra), units=units))
    emit(pd.DataFrame(result.rows), result.to_dict(), as_json, as_csv)
    if not (as_json or as_csv):
        click.echo("\n" + "\n".join(result.lines()))


@track_group.command("analyze")
@click.argument("file", type=str, callback=existing_file("profile", MAX_TABLE_BYTES))
@click.option("--units", type=click.Choice(["mm", "m"]), default=None,
              help="Unit of the irregularity columns whose names (eta_mm, eta_m) do not say it.")
@click.option("--column", type=str, default=None, help="Irregularity column, read as the level [default: eta_mm, "
              "eta_m, level_*; or the four channels of a four-channel record].")
@click.option("--position-column", type=str, default=None, help="Position column [m] [default: x_m, position_m].")
@click.option("--channel", type=_CHANNEL, default=None,
              help="One channel of a four-channel record: level, alignment, cross-level or gauge [default: each].")
@click.option("--segment", type=number_type("--segment", "m"), default=None,
              help="Welch segment [m] [default: the record length / 8].")
@click.option("--confidence", type=number_type("confidence", ""), default="0.95", show_default=True,
              help="Confidence level of the interval.")
@click.option("--plot", "plot_path", type=str, default=None,
              help="Write a PNG of the PSD with its interval against ERRI and FRA levels.")
@click.option("--psd-out", type=str, default=None,
              help="Write the estimated PSD as a table usable as [track] psd_file (CSV).")
@format_options
def analyze_profile_cmd(file, units, column, position_column, channel, segment, confidence, plot_path, psd_out,
                        as_json, as_csv):
    """Spatial PSD of a measured record and the nearest standard level per EN 13848 band.

    FILE is a longitudinal level record (x_m, eta_mm) or a four-channel record: the rails (z_left_mm,
    z_right_mm, y_left_mm, y_right_mm) or the channels (level_mm, alignment_mm, cross_level_mm, gauge_mm);
    each channel is compared with the library levels that have it.
    """
    import pandas as pd

    from ..io.outputs import check_output, write_figure, write_file
    from ..track import analyze_profile, read_track

    check_formats(as_json, as_csv)
    target = None if plot_path is None else check_output(plot_path, "--plot", _PNG)[0]
    table_target = None if psd_out is None else check_output(psd_out, "--psd-out", _CSV)[0]
    record = read_track(file, units, position_column, column)
    channels = getattr(record, "channels", ())
    if table_target is not None and channel is None and len(channels) > 1:
        raise invalid("--channel", "missing", "", f"one of {', '.join(channels)} with --psd-out (a PSD table holds one "
                      "channel of the four-channel record)")
    result = analyze_profile(record, segment, confidence, channel=channel)
    if table_target is not None:
        write_file(table_target, result.table_text().encode(), "--psd-out")
    if target is not None:
        write_figure(target, result.plot())
    if as_json or as_csv:
        emit(pd.DataFrame(result.band_rows()), result.to_dict(), as_json, as_csv)
    else:
        for title, rows in result.tables():
            if title:
                click.echo(title)
            emit(pd.DataFrame(rows), {})
        for line in result.summary_lines():
            click.echo(line)
        if table_target is not None:
            click.echo(f"wrote the PSD table to {table_target} (railride convention, m2/(rad/m))")

