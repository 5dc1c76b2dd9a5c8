"""Typed command-line options: one click parameter type per kind of value, and every option that repeats.

Each type's ``convert`` is a parser of :mod:`railride.ranges` (or beside it) built on THE number validator
(``railride._validate.number``, ``railride._validate.integer``), so that a bad value is
refused while click parses the arguments, before any work. The refusal is the validator's own
:class:`~railride.errors.RailrideError`, which click lets through untouched:
:func:`~railride.cli.common.run_main` prints it as one line, ``railride: error: ...``, status 2.
Every option that more than one command has (``--config``, ``--bending-frequency``, ``--track``,
``--method``, ``--speeds``, ``--speed``, ``--points``, ``--index``, ``--dpi``, ``--format``,
``--fs``, ``--fmin``/``--fmax``/``--df``, ``--json``/``--csv``) is defined here once.

Only click, numpy and railride's validators are imported, so that ``railride --help`` stays fast.
"""

from __future__ import annotations

import click

from .._validate import integer
from ..comfort.indices import LATERAL, SEATED, VERTICAL, WZ_FORMS, comfort_index
from ..errors import ConfigError, invalid
from ..io.inputs import MAX_TEXT_BYTES
from ..ranges import parse_list, parse_number, parse_speed, parse_speeds
from .common import existing_file

__all__ = ["Parsed", "number_type", "integer_type", "number_list", "SPEEDS", "SPEED", "METHOD", "INDICES", "INDEX",
           "MAP_INDEX", "DPI", "FORMATS", "INDEX_CHOICES", "SEAT_NEEDED", "seat_option", "load_seat", "parse_indices",
           "vehicle_indices", "parse_method", "parse_names", "split_names", "speeds_option", "speed_option", "points_option", "index_option",
           "dpi_option", "fs_option", "grid_options", "format_options", "TRACK_HELP",
           "POINT_HELP"]


class Parsed(click.ParamType):
    """A click parameter type whose ``convert`` is ``parse(value)``.

    A refusal is the parser's :class:`~railride.errors.RailrideError`, unchanged (one line, status 2).

    Parameters
    ----------
    name : str
        Shown upper-case as the option's metavar in ``--help``.
    parse : callable
        ``parse(text) -> value``.

    Examples
    --------
    >>> Parsed("hz", lambda t: parse_number(t, "fs", "Hz")).convert("500", None, None)
    500.0
    """

    def __init__(self, name, parse):
        self.name = name
        self.parse = parse

    def convert(self, value, param, ctx):
        return self.parse(value)


def number_type(field, unit, kind=None, name=None):
    """A number [``unit``] through :func:`~railride.ranges.parse_number` (``kind``: its sanity limits).

    Parameters
    ----------
    field, unit : str
        Name and unit in the refusal.
    kind : str, optional
        A key of ``railride._validate.LIMITS``.
    name : str, optional
        Metavar [default: the unit, or NUMBER].
    """
    return Parsed(name or {"Hz": "hz", "km/h": "kmh", "m": "metres", "s": "seconds"}.get(unit, "number"),
                  lambda text: parse_number(text, field, unit, kind))


def integer_type(field, low=None, high=None, name="integer"):
    """An integer within ``[low, high]`` through ``railride._validate.integer``.

    Parameters
    ----------
    field : str
        Name in the refusal.
    low, high : int, optional
        Smallest and largest value allowed (both inclusive).
    name : str
        Metavar.
    """
    return Parsed(name, lambda text: integer(str(text), field, low, high, from_text=True))


def parse_method(text):
    """The spectral Wz form, ``"paper"`` or ``"rms"`` (any case).

    Parameters
    ----------
    text : str

    Examples
    --------
    >>> parse_method("RMS")
    'rms'
    """
    if str(text).lower() not in WZ_FORMS:
        raise invalid("method", repr(text), "", " or ".join(f"'{k}'" for k in WZ_FORMS))
    return str(text).lower()


INDEX_CHOICES = VERTICAL + LATERAL
"""Every index ``railride wz --index`` and ``railride map --index`` accept: the index registry's keys
(:data:`railride.comfort.indices.INDICES`, which also gives each one's description); the lateral ones
(:data:`railride.comfort.indices.LATERAL`) need a vehicle with a lateral set. The seated N_VA
(:data:`railride.comfort.indices.SEATED`) is not among them: it needs a seat, ``--seat FILE`` of
``railride wz`` and ``railride map``."""

SEAT_NEEDED = "it needs a seat transmissibility: --seat FILE of railride wz, map or optimize gives it"
"""Why ``--index nva`` is refused (N_VA needs the seat pan's and backrest's accelerations)."""


def seat_option(help):
    """``--seat FILE``: a seat transmissibility TOML (:func:`railride.comfort.seat.read_seat`), checked to be a
    readable file while the arguments are parsed; :func:`load_seat` reads it.

    Parameters
    ----------
    help : str
        The option's help.
    """
    return click.option("--seat", "seat_path", type=click.Path(dir_okay=True, path_type=str), default=None,
                        callback=existing_file("seat file", MAX_TEXT_BYTES, ConfigError), help=help)


def load_seat(seat_path, index):
    """The seat of ``--seat`` (None without one); a seated index (``nva``) asked without a seat is refused in one
    line (:data:`SEAT_NEEDED`).

    Parameters
    ----------
    seat_path : str or None
        ``--seat``.
    index : str or list of str
        ``--index``.

    Returns
    -------
    SeatTransmissibility or None

    Examples
    --------
    >>> load_seat(None, ["wz_rq"]) is None
    True
    """
    names = [index] if isinstance(index, str) else list(index)
    seated = [q for q in names if q in SEATED]
    if seat_path is None:
        if seated:
            raise invalid("--index", ", ".join(seated), "", f"{', '.join(seated)} with --seat FILE only ({SEAT_NEEDED})")
        return None
    from ..comfort.seat import read_seat

    return read_seat(seat_path)


def vehicle_indices(index, vehicle, track):
    """The indices ``--index`` asks of this vehicle on this track: ``all`` is every vertical index and, for a
    vehicle with a lateral set on a track with alignment and cross-level, every lateral one (on a track without
    them a note says the lateral indices are left out); a list is kept as it is (a lateral index the vehicle or
    the track cannot give is then the engine's one-line refusal).

    Parameters
    ----------
    index : list of str
        :func:`parse_indices`'s result (``["all"]`` for ``all``).
    vehicle : Vehicle
    track : str or spectrum
        The track (its lateral channels, :func:`railride.frequency.lateral.channel_spectra`).

    Returns
    -------
    list of str
    """
    if index != ["all"]:
        return list(index)
    if vehicle.lateral is None:
        return list(VERTICAL)
    from ..frequency.lateral import lateral_left_out
    from .common import note

    why = lateral_left_out(track)
    if why is not None:
        note(f"the lateral indices are left out: {why}")
        return list(VERTICAL)
    return list(VERTICAL) + list(LATERAL)


def parse_indices(text):
    """The indices named by ``--index``: a comma list of :data:`INDEX_CHOICES`, or ``all``.

    Parameters
    ----------
    text : str

    Returns
    -------
    list of str
        In the order of :data:`INDEX_CHOICES`, then the seated ones (``nva``: the command refuses it without a
        seat); ``["all"]`` for ``all`` (:func:`vehicle_indices` says which).

    Examples
    --------
    >>> parse_indices("nmv_z, wz_rq")
    ['wz_rq', 'nmv_z']
    """
    names = [p.strip().lower() for p in str(text).split(",") if p.strip()]
    if names == ["all"]:
        return ["all"]
    for q in names or [""]:
        if q not in INDEX_CHOICES and q not in SEATED:
            raise invalid("index", repr(q if names else text), "", f"all or a comma list of {', '.join(INDEX_CHOICES)}"
                          f" (and {', '.join(SEATED)} with --seat FILE)")
    return [q for q in INDEX_CHOICES if q in names] + [q for q in SEATED if q in names]


def _one_index(text, seated=False):
    """One index by its key, an alias (``rq``, ``rc``) or its column (:func:`railride.comfort.indices.comfort_index`);
    the seated one is refused (:data:`SEAT_NEEDED`) unless ``seated`` (the command then needs ``--seat``)."""
    try:
        key = comfort_index(text).key
    except ValueError:
        extra = f", or {', '.join(SEATED)} with --seat FILE" if seated else ""
        raise invalid("index", repr(str(text)), "", f"one of {', '.join(INDEX_CHOICES)} (or rq, rc{extra})") from None
    if key in SEATED and not seated:
        raise invalid("index", repr(str(text)), "", f"one of {', '.join(INDEX_CHOICES)} ({key}: {SEAT_NEEDED})")
    return key


def _map_index(text):
    return _one_index(text, seated=True)


def split_names(text):
    """The names of a comma list (``--points``), blanks dropped; a point is resolved on the vehicle.

    Parameters
    ----------
    text : str

    Examples
    --------
    >>> split_names("M, B1,")
    ['M', 'B1']
    """
    return [p.strip() for p in str(text).split(",") if p.strip()]


def parse_names(text, field, allowed):
    """A non-empty comma list of names (``--column``, ``--direction``).

    Parameters
    ----------
    text : str
    field, allowed : str
        The option's name and what is allowed, in the refusal.
    """
    names = split_names(text)
    if not names:
        raise invalid(field, repr(text), "", allowed)
    return names


def _dpi(text):
    from ..paper.reproduction import validate_dpi  # THE resolution range (no scipy, pandas or matplotlib)

    return validate_dpi(text)


def _formats(text):
    from ..paper.reproduction import parse_formats

    return parse_formats(text)


SPEEDS = Parsed("kmh", parse_speeds)
"""Speeds [km/h]: ``a:b:s`` (both ends included), ``a,b,c`` or ``a``; THE speed limits."""
SPEED = Parsed("kmh", parse_speed)
"""Exactly one speed [km/h]."""
METHOD = Parsed("form", parse_method)
"""The spectral Wz form, paper or rms."""
INDICES = Parsed("indices", parse_indices)
"""A comma list of indices, or all."""
INDEX = Parsed("index", _one_index)
"""One index of :data:`INDEX_CHOICES`."""
MAP_INDEX = Parsed("index", _map_index)
"""One index of :data:`INDEX_CHOICES`, or a seated one (``nva``: the command needs ``--seat``, :func:`load_seat`)."""
DPI = Parsed("dpi", _dpi)
"""Resolution [dots per inch], :func:`railride.paper.reproduction.validate_dpi`."""
FORMATS = Parsed("formats", _formats)
"""Image formats, a comma list of png, svg, pdf."""


def number_list(field, unit, max_values=None, positive=False):
    """A list of numbers, ``a:b:s``, ``a,b,c`` or ``a`` (:func:`~railride.ranges.parse_list`).

    Parameters
    ----------
    field, unit : str
    max_values : int, optional
    positive : bool
        Refuse values <= 0.
    """
    def parse(text):
        values = parse_list(text, field, unit) if max_values is None else parse_list(text, field, unit, max_values)
        if positive and any(v <= 0 for v in values):
            raise invalid(field, repr(text), unit, f"{field.lstrip('-')} > 0")
        return values

    return Parsed("list", parse)


TRACK_HELP = ("Track spectrum: a library name (paper-low, paper-good, erri-low, erri-high, german-low, german-high, "
              "fra-1..fra-6, sncf-good, sncf-poor; low and good are paper-low and paper-good; railride track show "
              "--list); NAME:paper or NAME:one-sided chooses how its formula is read (default: the paper's for "
              "paper-low/good, one-sided for the others) [default: paper-low, or the config's [track]].")
"""Help of every ``--track`` option."""

POINT_HELP = "M (centre), B1 (above the leading bogie), B2, or x=METRES from the rear end of the carbody towards B1."
"""Help of ``--point``."""

_WZ_FORM_HELP = "Wz form: " + " or ".join(f"{k} ({f.text})" for k, f in WZ_FORMS.items()) + "."


config_option = click.option("--config", "config_path", type=click.Path(dir_okay=True, path_type=str), default=None,
                             callback=existing_file("TOML file", MAX_TEXT_BYTES, ConfigError),
                             help="Vehicle configuration TOML (see `railride params`).")
"""``--config FILE``, checked to be a readable TOML file while the arguments are parsed."""

bending_option = click.option("--bending-frequency", "bending_frequency", default=None,
                              type=number_type("bending_frequency", "Hz", kind="frequency"),
                              help="Carbody free-free bending frequency [Hz]; derives the bending stiffness.")
"""``--bending-frequency HZ``, within the frequency kind's limits."""

track_option = click.option("--track", type=str, default=None, help=TRACK_HELP)
"""``--track NAME``, a library spectrum (:func:`railride.config.load_config`)."""

method_option = click.option("--method", type=METHOD, default="paper", show_default=True, help=_WZ_FORM_HELP)
"""``--method paper|rms``."""

# config_option, bending_option, track_option and method_option are click's option decorators (data, not in __all__).


def speeds_option(default, help="Speeds [km/h]: a:b:s (both ends included) or a comma list."):
    """``--speeds`` [km/h].

    Parameters
    ----------
    default : str
        Its default text, e.g. ``"20:250:10"``.
    help : str
        The option's help.
    """
    return click.option("--speeds", type=SPEEDS, default=default, show_default=True, help=help)


def speed_option(help="Speed [km/h]."):
    """``--speed`` [km/h], required.

    Parameters
    ----------
    help : str
        The option's help.
    """
    return click.option("--speed", type=SPEED, required=True, help=help)


def points_option(default="M,B1,B2", help="Carbody points: M (centre), B1 (above the leading bogie), B2, or "
                  "x=METRES measured from the rear end of the carbody towards B1; a point followed by y=METRES "
                  "(M,y=1.2: left of the centre line) is a floor point off the centre line (a lateral set)."):
    """``--points``, a comma list of carbody point names (resolved on the vehicle by the command).

    Parameters
    ----------
    default : str
    help : str
        The option's help.
    """
    return click.option("--points", type=str, metavar="POINTS", default=default, show_default=True, help=help)


def index_option(default, help, type=INDICES):
    """``--index``.

    Parameters
    ----------
    default : str
    help : str
    type : click.ParamType or type
        :data:`INDICES` (a list), :data:`INDEX` (one) or ``str`` (a name the command resolves).
    """
    return click.option("--index", "index", type=type, default=default, show_default=True, help=help)


def dpi_option(default):
    """``--dpi`` [dots per inch], 30 to 1200.

    Parameters
    ----------
    default : str
    """
    return click.option("--dpi", type=DPI, default=default, show_default=True,
                        help="Resolution of the images [dots per inch], 30 to 1200.")


def fs_option(default=None, help="Sampling rate [Hz] (instead of a time column)."):
    """``--fs`` [Hz].

    Parameters
    ----------
    default : str, optional
    help : str
        The option's help.
    """
    return click.option("--fs", type=number_type("fs", "Hz"), default=default, show_default=default is not None,
                        help=help)


def grid_options(default_fmin, default_fmax, default_df):
    """``--fmin``, ``--fmax``, ``--df`` [Hz] of a frequency grid (checked together by ``frequency_grid``).

    Parameters
    ----------
    default_fmin, default_fmax, default_df : float
        Their defaults [Hz].
    """
    def deco(f):
        for name, default, text in (("df", default_df, "Frequency step"), ("fmax", default_fmax, "Last frequency"),
                                    ("fmin", default_fmin, "First frequency")):
            f = click.option(f"--{name}", type=number_type(name, "Hz"), default=str(default), show_default=True,
                             help=f"{text} [Hz].")(f)
        return f
    return deco


def format_options(f):
    """Add ``--json`` and ``--csv``.

    Parameters
    ----------
    f : callable
        The click command to decorate.
    """
    f = click.option("--csv", "as_csv", is_flag=True, help="Print CSV instead of a table.")(f)
    return click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")(f)
