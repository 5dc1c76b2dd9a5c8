"""``railride map``: a comfort index over carbody position × speed (CSV tables and a PNG heat map).

Every value is checked and the output folder preflighted before any work; the files are
written together through :class:`railride.io.outputs.OutputWriter` (manifest, atomic).
"""

from __future__ import annotations

import click

from ..config import load_config
from .common import emit
from .types import (
    INDEX_CHOICES,
    MAP_INDEX,
    bending_option,
    config_option,
    dpi_option,
    format_options,
    index_option,
    load_seat,
    method_option,
    number_type,
    points_option,
    seat_option,
    speeds_option,
    split_names,
    track_option,
)

__all__ = ["COMMANDS", "map_cmd"]


@click.command("map")
@config_option
@bending_option
@index_option("wz_rq", f"One of {', '.join(INDEX_CHOICES)} (the EN 12299 / ISO 2631-1 ones predicted from the PSDs; "
                       "the lateral ones, from wz_rq_y on, need a vehicle with a lateral set: the default coach has "
                       "one), or nva (EN 12299's seated N_VA) with --seat.", MAP_INDEX)
@speeds_option("20:250:1")
@click.option("--step", type=number_type("step", "m"), default="0.25", show_default=True,
              help="Spacing of the positions along the carbody [m], from the rear end to the front end.")
@points_option("B2,M,B1", "Named points marked on the map and tabulated: M, B1, B2 (above the bogies), x=METRES.")
@track_option
@method_option
@dpi_option("150")
@click.option("--out", "out", type=str, required=True,
              help="Output folder (files replaced only if railride wrote them, railride-manifest.json).")
@seat_option("Seat transmissibility TOML (as for railride wz): with --index nva, EN 12299's seated N_VA of a seat "
             "standing on the floor at each position in turn.")
@format_options
def map_cmd(config_path, bending_frequency, index, speeds, step, points, track, method, dpi, out, seat_path, as_json,
            as_csv):
    """A comfort index over carbody position x speed: CSV, worst position per speed, PNG heat map."""
    from ..frequency.comfort_map import comfort_map, map_file_names, map_positions
    from ..io.outputs import OutputWriter, check_folder
    from ..io.tables import csv_bytes
    from ..model.points import resolve_point

    cfg = load_config(config_path, bending_frequency, track)
    seat = load_seat(seat_path, index) if index == "nva" or seat_path is None else None
    if seat_path is not None and seat is None:
        from ..errors import invalid

        raise invalid("--seat", repr(seat_path), "", f"only with --index nva (the map's index is {index}, a floor index)")
    points = split_names(points)
    for p in points:
        resolve_point(cfg.vehicle, p)
    positions = map_positions(cfg.vehicle, step)
    files = map_file_names(index)
    check_folder(out, "--out folder")
    with OutputWriter(out) as writer:   # a refusal or failure from here on removes a folder it created
        writer.preflight(files)
        result = comfort_map(cfg.vehicle, speeds, index, positions_m=positions, points=points, track=cfg.track,
                             method=method, seat=seat)
        writer.add(files[0], csv_bytes(result.to_pandas()))
        writer.add(files[1], csv_bytes(result.worst_table()))
        writer.add_figure(files[2], result.plot(), dpi=dpi)
        writer.commit()
    if not (as_json or as_csv):
        click.echo("\n".join(result.summary_lines(files, out)))
        return
    emit(result.worst_table(), result.to_dict(files, out), as_json, as_csv)


COMMANDS: list = [map_cmd]
"""The click commands of this module, registered by :mod:`railride.cli`."""
