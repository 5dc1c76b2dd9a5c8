"""Study files (TOML): what to vary, how to sample it, and what to compute.

A study file has three tables; unknown tables and keys are errors::

    [study]
    name = "secondary suspension"        # optional label
    speeds = "20:250:10"                 # km/h: "a:b:s" (both ends), a list, or one number;
                                         # distinct, stored in ascending order
    points = ["M", "B1", "B2"]           # M, B1, B2 or "x=METRES"        (default M, B1, B2)
    track = "low"                        # a library spectrum ("paper-low", "erri-low", "fra-4", ...;
                                         # "low"/"good" are the paper's) or {roughness, cutoff_c, cutoff_r}
                                         # (default: the base configuration's track)
    method = "paper"                     # Wz form: "paper" (eqs. 47–48) or "rms"
    outputs = ["wz_rq", "wz_rc", "rms"]  # any of these, or of the EN 12299 / ISO 2631-1 vertical
                                         # indices wb_rms, cc_z, a_zp95, nmv_z, a_w  (default these three)
    max_over_speed = true                # also the maximum over speed    (default true)
    engine = "fast"                      # "fast" (solver "auto": modal where accurate) or "reference" (batched)
    chunk_size = 50                      # parameter sets per stored chunk
    seat = "seat.toml"                   # a seat transmissibility (relative to the study file): outputs
                                         # may then include "nva", EN 12299's seated N_VA (and must)

    [design]
    method = "grid"                      # grid, oat, lhs, sobol or saltelli
    samples = 256                        # lhs, sobol: sets; saltelli: base samples N
    seed = 1                             # lhs, sobol, saltelli: required

    [parameters]
    secondary_vertical_damping = [20e3, 30e3, 40e3]                       # a list (distinct levels)
    primary_damping = { start = 10e3, stop = 40e3, step = 10e3 }          # a range
    bending_frequency = { bounds = [6.0, 10.0] }                          # bounds
    secondary_vertical_stiffness = { bounds = [0.6e6, 2.4e6], scale = "log" }

Parameter names are the public :class:`~railride.model.parameters.VehicleParameters`
field names plus ``bending_frequency`` [Hz]; values are SI as in
``railride params``. The base vehicle is the built-in one or a ``--config``
file; its values are part of the study's hash, so results are never mixed
across base vehicles. So is a seat's full content (``study.seat``, read with
:func:`railride.comfort.seat.read_seat`): a changed table is a different study.
"""

from __future__ import annotations

import hashlib
import json
import math
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path

from .._validate import MAX_SPEEDS, integer, number
from ..comfort.indices import SEATED
from ..comfort.seat import SeatTransmissibility, read_seat, seat_from_dict
from ..config import Config, parse_config, parse_toml
from ..errors import ConfigError, RailrideError, shorten
from ..frequency.sweep import ALL_QUANTITIES, ENGINE_VERSION, QUANTITIES, SweepEngine
from ..io.inputs import MAX_TEXT_BYTES, read_text
from ..model.parameters import parameter_kind
from ..model.points import resolve_point
from ..model.vehicle import Vehicle, as_vehicle, variable_names, variable_unit
from ..ranges import inclusive_range as _shared_range
from ..track import (
    TrackSpectrum,
    spectrum_from_dict,
    spectrum_names,
    track_spectrum,
)
from ..vehicle_file import vehicle_from_dict, vehicle_to_dict

__all__ = [
    "DESIGNS",
    "SAMPLING_DESIGNS",
    "ENGINES",
    "MAX_SETS",
    "MAX_SPEEDS",
    "MAX_VALUES",
    "ParameterSpec",
    "Study",
    "inclusive_range",
    "parse_study",
    "study_from_canonical",
    "load_study",
]

DESIGNS = ("grid", "oat", "lhs", "sobol", "saltelli")
"""Design methods: full factorial grid, one-at-a-time about the base, Latin
hypercube, scrambled Sobol' points, and the Saltelli A/B/AB scheme that gives
Sobol' indices."""
SAMPLING_DESIGNS = ("lhs", "sobol", "saltelli")
ENGINES = ("fast", "reference")
STUDY_SOLVERS = {"fast": "auto", "reference": "batched"}
"""The solver of :func:`railride.frequency.solvers.make_solver` behind each study engine name."""
MAX_VALUES = 500_000_000
"""Largest number of result values a study may define (sets x speeds x points x
outputs): the assembled dataset holds them in memory as float64 (4 GB at the limit)."""
MAX_SETS = 2_000_000
"""Largest number of parameter sets a study may define. The assembled results
(and the design itself) are held in memory, so the design's size is checked
from the level counts and ``samples`` before any set is built."""

_STUDY_KEYS = ("name", "speeds", "points", "track", "method", "outputs", "max_over_speed", "engine", "chunk_size",
               "seat")
_DESIGN_KEYS = ("method", "samples", "seed")
_PARAM_KEYS = ("values", "start", "stop", "step", "bounds", "scale")
_TRACK_KEYS = ("roughness", "cutoff_c", "cutoff_r", "reading")


@dataclass(frozen=True)
class ParameterSpec:
    """One varied parameter.

    Attributes
    ----------
    name : str
        Public parameter name (``VehicleParameters`` field or ``bending_frequency``).
    unit : str
    values : tuple of float or None
        The levels (from a list or an expanded range), for grid and oat designs.
    bounds : (float, float) or None
        ``(low, high)`` for the sampling designs.
    scale : {"linear", "log"}
        How samples are spread between the bounds.
    labels : tuple of str or None
        For ``name = "track"``: the library spectra of the levels ``0, 1, …``.
    """

    name: str
    unit: str
    values: tuple | None = None
    bounds: tuple | None = None
    scale: str = "linear"
    labels: tuple | None = None

    def canonical(self) -> dict:
        out = {"name": self.name}
        if self.labels is not None:
            out["labels"] = list(self.labels)
        if self.values is not None:
            out["values"] = [float(v) for v in self.values]
        else:
            out["bounds"] = [float(b) for b in self.bounds]
            out["scale"] = self.scale
        return out


@dataclass(frozen=True)
class Study:
    """A validated study (see the module notes for the file format).

    Attributes
    ----------
    parameters : tuple of ParameterSpec
    design : str
    samples, seed : int or None
    speeds_kmh : tuple of float
    points : tuple of str
        Canonical point labels (``"M"``, ``"x=12"`` …).
    track : TrackSpectrum or spectrum
        Any spectrum of :mod:`railride.track` (a library name in the file).
    method : str
    quantities : tuple of str
    max_over_speed : bool
    engine : str
    chunk_size : int
    base : Vehicle
        The base vehicle (a ``VehicleParameters`` given here is that coach,
        :func:`~railride.model.vehicle.as_vehicle`).
    name : str
    source : str
        Where the study came from (for messages).
    seat : SeatTransmissibility or None
        The seat on the floor at every point (``study.seat``), for the seated index ``nva``; None without one.
    text : str
        The study file as written (stored with the results; not hashed).
    """

    parameters: tuple
    design: str
    samples: int | None
    seed: int | None
    speeds_kmh: tuple
    points: tuple
    track: TrackSpectrum
    method: str
    quantities: tuple
    max_over_speed: bool
    engine: str
    chunk_size: int
    base: Vehicle
    name: str = ""
    source: str = "study"
    seat: SeatTransmissibility | None = None
    text: str = field(default="", compare=False)

    def __post_init__(self):
        object.__setattr__(self, "base", as_vehicle(self.base))

    @property
    def names(self) -> tuple:
        """Names of the varied parameters, in file order."""
        return tuple(p.name for p in self.parameters)

    @property
    def varies_described_field(self) -> bool:
        """Whether a field beyond the parameters varies (``bending_modes`` or a dotted name such as
        ``equipment.NAME.frequency``): the study's hash then holds every field of the base vehicle, not
        its parameters alone."""
        return any(p.name == "bending_modes" or "." in p.name for p in self.parameters)

    def canonical(self) -> dict:
        """Everything that determines the results, as plain JSON-able data."""
        t = self.track
        return {
            "format": "railride-study-1",
            "engine": self.engine,
            "engine_version": ENGINE_VERSION,
            "parameters": [p.canonical() for p in self.parameters],
            "design": {"method": self.design, "samples": self.samples, "seed": self.seed},
            "speeds_kmh": [float(v) for v in self.speeds_kmh],
            "points": list(self.points),
            "track": ({"name": t.name, "roughness": t.roughness, "cutoff_c": t.cutoff_c, "cutoff_r": t.cutoff_r,
                       **({} if t.reading == "paper" else {"reading": t.reading})}
                      if isinstance(t, TrackSpectrum) else t.to_dict()),
            "method": self.method,
            "quantities": list(self.quantities),
            "max_over_speed": self.max_over_speed,
            "chunk_size": self.chunk_size,
            "base_vehicle": vehicle_to_dict(self.base, full=self.varies_described_field),
            **({} if self.seat is None else {"seat": self.seat.to_dict()}),    # a study without one hashes as before
        }

    @property
    def hash(self) -> str:
        """SHA-256 of ``canonical`` (floats written exactly, keys sorted)."""
        text = json.dumps(self.canonical(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def make_engine(self):
        """The engine that evaluates one parameter set of this study."""
        return SweepEngine(self.speeds_kmh, self.points, self.track, self.method, self.quantities,
                           STUDY_SOLVERS[self.engine], seat=self.seat)


def _err(source, text):
    return ConfigError(f"{source}: {text}")


def _number(value, where, unit, source, kind=None):
    """THE number validator (``railride._validate.number``), the message prefixed with the file."""
    try:
        return number(value, where, unit, kind=kind, cls=ConfigError)
    except ConfigError as exc:
        raise _err(source, str(exc)) from None


def _integer(value, where, source, minimum, maximum=None):
    try:
        return integer(value, where, minimum, maximum, cls=ConfigError)
    except ConfigError as exc:
        raise _err(source, str(exc)) from None


def inclusive_range(start, stop, step):
    """``start, start+step, …`` up to ``stop`` with both ends included.

    The rule of :func:`railride.ranges.inclusive_range` (the one of
    ``railride wz --speeds a:b:s``): when ``stop`` is not on the step grid it is
    appended.

    Parameters
    ----------
    start, stop : float
        First and last value, ``start <= stop`` [the range's unit: km/h for
        speeds, the parameter's unit for levels].
    step : float
        Spacing, > 0 [same unit].

    Returns
    -------
    ndarray

    Examples
    --------
    >>> inclusive_range(20.0, 40.0, 10.0).tolist()
    [20.0, 30.0, 40.0]
    >>> inclusive_range(0.0, 1.0, 0.4).tolist()
    [0.0, 0.4, 0.8, 1.0]
    """
    return _shared_range(start, stop, step, "range", "", max_points=MAX_SETS + 1)


def _range(table, where, unit, source, kind=None, max_values=MAX_SETS):
    missing = [k for k in ("start", "stop", "step") if k not in table]
    if missing:
        raise _err(source, f"{where} needs start, stop and step; '{missing[0]}' is missing")
    a, b = (_number(table[k], f"{where}.{k}", unit, source, kind) for k in ("start", "stop"))
    s = _number(table["step"], f"{where}.step", unit, source)
    if s <= 0:
        raise _err(source, f"{where}.step = {s} {unit} is invalid: allowed is > 0".replace("  ", " "))
    if b < a:
        raise _err(source, f"{where} is an empty range: start = {a} > stop = {b} {unit}".rstrip())
    if (b - a) / s > max_values:
        raise _err(source, f"{where} has {(b - a) / s:.3g} steps: allowed is at most {max_values}")
    return tuple(float(v) for v in inclusive_range(a, b, s))


def _flatten_dotted(table, prefix=""):
    """``{"equipment": {"c": {"frequency": {...}}}}`` (TOML's dotted keys) → ``{"equipment.c.frequency": {...}}``;
    a table holding a parameter's own keys (values, start, bounds …) is a parameter."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value and not set(value) & set(_PARAM_KEYS):
            out.update(_flatten_dotted(value, name + "."))
        else:
            out[name] = value
    return out


def _track_levels(raw, source):
    """``[parameters] track = ["erri-low", "fra-4"]``: library spectra as the levels 0, 1, … of a grid."""
    if not isinstance(raw, list) or not raw or not all(isinstance(v, str) for v in raw):
        raise _err(source, f"parameters.track = {raw!r} is invalid: allowed is a list of library spectra, e.g. "
                           "[\"erri-low\", \"fra-4\"]")
    try:
        names = tuple(track_spectrum(v).name for v in raw)
    except RailrideError:
        raise _err(source, f"parameters.track = {raw!r} is invalid: allowed are library spectra ("
                           + ", ".join(spectrum_names()) + ")") from None
    if len(set(names)) != len(names):
        raise _err(source, "parameters.track lists a spectrum twice: allowed are distinct spectra")
    return ParameterSpec("track", "", values=tuple(float(i) for i in range(len(raw))),
                         labels=tuple(str(v).lower() for v in raw))


def _kind(name):
    """The sanity-limit kind of a varied parameter (``railride._validate.LIMITS``); None for others."""
    try:
        return parameter_kind(name)
    except RailrideError:
        return None


def _parameter(name, raw, source, base=None, units=None) -> ParameterSpec:
    """One ``[parameters]`` entry; ``units`` (name → unit) instead of the vehicle's names: a stability case's."""
    if units is not None:
        if name not in units:
            raise _err(source, f"unknown parameter '{name}' in [parameters]: a [stability] study varies the keys "
                               f"of its case as section.key; allowed are {', '.join(units)}")
        unit, kind = units[name], None
    elif name == "track":
        return _track_levels(raw, source)
    else:
        allowed = variable_names(base if base is not None else Vehicle())
        if name not in allowed:
            raise _err(source, f"unknown parameter '{name}' in [parameters]: allowed are {', '.join(allowed)} "
                               "and track (library spectra as grid levels)")
        unit, kind = variable_unit(name), _kind(name)
    where = f"parameters.{name}"
    if isinstance(raw, list):
        raw = {"values": raw}
    if not isinstance(raw, dict):
        raise _err(source, f"{where} = {raw!r} is invalid: allowed is a list, "
                           "{ start, stop, step } or { bounds = [low, high] }")
    for key in raw:
        if key not in _PARAM_KEYS:
            raise _err(source, f"unknown key '{where}.{key}': allowed are {', '.join(_PARAM_KEYS)}")
    kinds = [k for k, keys in (("values", ("values",)), ("range", ("start", "stop", "step")), ("bounds", ("bounds",)))
             if any(key in raw for key in keys)]
    if len(kinds) != 1:
        raise _err(source, f"{where} needs exactly one of: values = [...], start/stop/step, or bounds = [low, high]"
                           + (f" (found {' and '.join(kinds)})" if kinds else ""))
    if "scale" in raw and kinds[0] != "bounds":
        raise _err(source, f"{where}.scale applies only to bounds")
    if kinds[0] == "values":
        vals = raw["values"]
        if not isinstance(vals, list) or not vals:
            raise _err(source, f"{where}.values = {vals!r} is invalid: allowed is a non-empty list of numbers")
        if len(vals) > MAX_SETS:
            raise _err(source, f"{where}.values lists {len(vals)} levels: allowed is at most {MAX_SETS}")
        levels = tuple(_number(v, f"{where}.values", unit, source, kind) for v in vals)
        if len(set(levels)) != len(levels):
            twice = next(v for v in levels if levels.count(v) > 1)
            raise _err(source, f"{where}.values lists {twice:g} {unit} twice: allowed are distinct levels"
                       .replace("  ", " "))
        return ParameterSpec(name, unit, values=levels)
    if kinds[0] == "range":
        return ParameterSpec(name, unit, values=_range(raw, where, unit, source, kind))
    b = raw["bounds"]
    if not isinstance(b, list) or len(b) != 2:
        raise _err(source, f"{where}.bounds = {b!r} is invalid: allowed is [low, high]")
    lo, hi = (_number(v, f"{where}.bounds", unit, source, kind) for v in b)
    if not lo < hi:
        raise _err(source, f"{where}.bounds = [{lo}, {hi}] {unit} is an empty range: allowed is low < high")
    scale = raw.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise _err(source, f"{where}.scale = {scale!r} is invalid: allowed is 'linear' or 'log'")
    if scale == "log" and lo <= 0:
        raise _err(source, f"{where}.bounds = [{lo}, {hi}] {unit} is invalid for scale = 'log': allowed is low > 0")
    return ParameterSpec(name, unit, bounds=(lo, hi), scale=scale)


def _speeds(raw, source):
    """The study's speeds [km/h]: THE speed limits (``railride._validate.SPEED_LIMITS_KMH``) and at most
    :data:`MAX_SPEEDS`, counted before any list is built."""
    where = "study.speeds"
    if isinstance(raw, str):
        parts = raw.split(":")
        if len(parts) == 3:
            a, b, s = (_text_number(p, where, raw, source) for p in parts)
            vals = _range({"start": a, "stop": b, "step": s}, where, "km/h", source, "speed", MAX_SPEEDS)
            if len(vals) > MAX_SPEEDS:
                raise _err(source, f"{where} = {raw!r} gives {len(vals)} speeds: allowed is at most {MAX_SPEEDS}")
        else:
            items = raw.split(",")
            if len(items) > MAX_SPEEDS:
                raise _err(source, f"{where} lists {len(items)} speeds: allowed is at most {MAX_SPEEDS}")
            vals = tuple(_text_number(p, where, raw, source) for p in items)
    elif isinstance(raw, list):
        if len(raw) > MAX_SPEEDS:
            raise _err(source, f"{where} lists {len(raw)} speeds: allowed is at most {MAX_SPEEDS}")
        vals = tuple(_number(v, where, "km/h", source) for v in raw)
    else:
        vals = (_number(raw, where, "km/h", source),)
    if not vals:
        raise _err(source, f"{where} is empty: allowed is at least one speed")
    vals = tuple(_number(v, where, "km/h", source, "speed") for v in vals)
    if len(set(vals)) != len(vals):
        raise _err(source, f"{where} lists a speed twice: allowed are distinct speeds")
    return tuple(sorted(vals))


def _text_number(part, where, raw, source):
    try:
        return number(part, where, "km/h", cls=ConfigError, from_text=True)
    except ConfigError:
        raise _err(source, f"{where} = {shorten(repr(raw))} is invalid: allowed is 'a:b:s', a list or a "
                           "number [km/h]") from None


def _track(raw, default, source):
    if raw is None:
        return default
    if isinstance(raw, str):
        try:
            return track_spectrum(raw)
        except RailrideError:
            raise _err(source, f"study.track = {raw!r} is invalid: allowed is a library spectrum ("
                               + ", ".join(spectrum_names()) + ") or a table {roughness, cutoff_c, cutoff_r}") from None
    if not isinstance(raw, dict):
        raise _err(source, f"study.track = {raw!r} is invalid: allowed is a library spectrum name or a table")
    for key in raw:
        if key not in _TRACK_KEYS:
            raise _err(source, f"unknown key 'study.track.{key}': allowed are {', '.join(_TRACK_KEYS)}")
    try:
        return parse_config({"track": raw}, source=source).track
    except RailrideError as exc:
        raise ConfigError(str(exc)) from None


def _seat(raw, folder, source):
    """``study.seat``: a seat file (:func:`railride.comfort.seat.read_seat`) relative to the study file's folder;
    None when not given. A bad file is one line naming study.seat."""
    if raw is None:
        return None
    if not isinstance(raw, str) or not raw.strip():
        raise _err(source, f"study.seat = {shorten(repr(raw))} is invalid: allowed is a seat file's path "
                           "(relative to the study file), e.g. \"seat.toml\"")
    path = Path(raw)
    if folder is not None and not path.is_absolute():
        path = Path(folder) / path
    try:
        return read_seat(path)
    except RailrideError as exc:
        raise _err(source, f"study.seat = {shorten(repr(raw))}: {exc}") from None


def _design_size(design, params, samples):
    """Number of parameter sets of a design, from level counts and ``samples`` only (nothing is built)."""
    if design == "grid":
        return math.prod(len(p.values) for p in params)
    if design == "oat":
        return 1 + sum(len(p.values) for p in params)
    if design == "saltelli":
        return samples * (len(params) + 2)
    return samples


def _design(de, params, st, source):
    """``design.method``, ``samples``, ``seed`` and the number of sets, checked against the parameters."""
    design = de.get("method", "grid")
    if design not in DESIGNS:
        raise _err(source, f"design.method = {design!r} is invalid: allowed are {', '.join(DESIGNS)}")
    track_levels = next((p for p in params if p.name == "track"), None)
    if track_levels is not None:
        if design != "grid":
            raise _err(source, f"parameters.track (spectra as levels) needs design.method = 'grid', not '{design}'")
        if "track" in st:
            raise _err(source, "study.track and parameters.track were both given: give the spectra in one of them")
    samples, seed = de.get("samples"), de.get("seed")
    if design in SAMPLING_DESIGNS:
        for p in params:
            if p.bounds is None:
                raise _err(source, f"parameters.{p.name} needs bounds = [low, high] for design.method = "
                                   f"'{design}' (lists and ranges are for 'grid' and 'oat')")
        if samples is None:
            raise _err(source, f"design.samples is missing: design.method = '{design}' needs a number of samples")
        samples = _integer(samples, "design.samples", source, 2, MAX_SETS)
        if seed is None:
            raise _err(source, f"design.seed is missing: design.samples = {samples} with design.method = "
                               f"'{design}' needs a seed (an integer) so that the study can be repeated")
        seed = _integer(seed, "design.seed", source, 0, 2**64 - 1)
        if design in ("sobol", "saltelli") and samples & (samples - 1):
            raise _err(source, f"design.samples = {samples} is invalid for design.method = '{design}': "
                               "allowed is a power of 2 (the balance of Sobol' points)")
    else:
        for p in params:
            if p.values is None:
                raise _err(source, f"parameters.{p.name} has bounds, which need design.method = 'lhs', 'sobol' "
                                   f"or 'saltelli': give values or start/stop/step for '{design}'")
        for key, val in (("samples", samples), ("seed", seed)):
            if val is not None:
                raise _err(source, f"design.{key} is not used by design.method = '{design}': "
                                   "allowed only for lhs, sobol and saltelli")

    n_sets = _design_size(design, params, samples)
    if n_sets > MAX_SETS:
        shown = f"{float(n_sets):.4g}" if n_sets < 10**300 else "more than 1e300"
        raise _err(source, f"design.method = '{design}' gives {shown} parameter sets: allowed is at most "
                           f"{MAX_SETS} (fewer levels or samples)")
    return design, samples, seed, n_sets


def _name(name, source):
    """``study.name``: a string without control characters (a NUL cannot be stored in results.nc)."""
    if not isinstance(name, str):
        raise _err(source, f"study.name = {name!r} is invalid: allowed is a string")
    if any(unicodedata.category(c) == "Cc" for c in name):
        raise _err(source, f"study.name = {shorten(name)!r} is invalid: allowed is a string without control "
                           "characters (\\u0000 ... \\u001f, \\u007f ... \\u009f)")
    return name


def _stability_study(data, source, text, folder):
    """A ``[stability]`` study (:mod:`railride.study.stability`), its parameters, design, speeds, name and chunk
    size read by the checks of every study."""
    from .stability import parameter_unit, stability_study

    def table(key):
        t = data.get(key, {})
        if not isinstance(t, dict):
            raise _err(source, f"'{key}' must be a table [{key}], found {type(t).__name__}")
        return t

    def params_of(_, units):
        pa = table("parameters")
        if not pa:
            raise _err(source, "[parameters] is empty: name at least one parameter of the case to vary")
        units = {n: parameter_unit(u) for n, u in units.items()}
        return tuple(_parameter(name, raw, source, units=units) for name, raw in _flatten_dotted(pa).items())

    def design_of(_, params):
        de = table("design")
        for key in de:
            if key not in _DESIGN_KEYS:
                raise _err(source, f"unknown key 'design.{key}': allowed are {', '.join(_DESIGN_KEYS)}")
        return _design(de, params, {}, source)

    return stability_study(data, params_of, design_of, lambda raw: _speeds(raw, source), lambda raw: _name(raw, source),
                           lambda raw: _integer(raw, "study.chunk_size", source, 1, MAX_SETS), MAX_VALUES, source, text,
                           folder)


def parse_study(data: dict, base: Config | None = None, source: str = "study", text: str = "",
                folder=None):
    """Validate parsed TOML into a :class:`Study`; every mistake is one line.

    Parameters
    ----------
    data : dict
        Parsed TOML.
    base : Config, optional
        Base vehicle and default track (``--config``); default the built-in.
    source : str
        Name used in messages.
    text : str
        The original file text, kept with the results.
    folder : Path, optional
        Where the case file of a ``[stability]`` study and ``study.seat`` are looked for (the study file's
        folder; default the working folder).

    Returns
    -------
    Study or StabilityStudy
        A :class:`~railride.study.stability.StabilityStudy` for a file with ``[stability]``.

    Examples
    --------
    >>> s = parse_study({"study": {"speeds": "20:40:10"},
    ...                  "parameters": {"primary_damping": [20e3, 30e3]}})
    >>> s.speeds_kmh, s.names, s.design
    ((20.0, 30.0, 40.0), ('primary_damping',), 'grid')
    """
    if "stability" in data:  # a stability case's eigenvalues over speed instead of the vertical ride
        return _stability_study(data, source, text, folder)
    base = base or Config()
    for key in data:
        if key not in ("study", "design", "parameters"):
            raise _err(source, f"unknown table '[{key}]': allowed are [study], [design], [parameters] "
                               "(and [stability] for a stability study)")
    tables = {}
    for key in ("study", "design", "parameters"):
        t = data.get(key, {})
        if not isinstance(t, dict):
            raise _err(source, f"'{key}' must be a table [{key}], found {type(t).__name__}")
        tables[key] = t
    st, de, pa = tables["study"], tables["design"], tables["parameters"]
    for key in st:
        if key not in _STUDY_KEYS:
            raise _err(source, f"unknown key 'study.{key}': allowed are {', '.join(_STUDY_KEYS)}")
    for key in de:
        if key not in _DESIGN_KEYS:
            raise _err(source, f"unknown key 'design.{key}': allowed are {', '.join(_DESIGN_KEYS)}")
    if "speeds" not in st:
        raise _err(source, "study.speeds is missing: give speeds in km/h, e.g. speeds = \"20:250:10\"")
    if not pa:
        raise _err(source, "[parameters] is empty: name at least one parameter to vary")
    pa = _flatten_dotted(pa)
    params = tuple(_parameter(name, raw, source, base.vehicle) for name, raw in pa.items())
    names = [p.name for p in params]
    if "bending_frequency" in names and "bending_stiffness" in names:
        raise _err(source, "parameters bending_frequency and bending_stiffness were both given: vary one of them")

    design, samples, seed, n_sets = _design(de, params, st, source)
    track_levels = next((p for p in params if p.name == "track"), None)
    speeds = _speeds(st["speeds"], source)
    raw_points = st.get("points", ["M", "B1", "B2"])
    if not isinstance(raw_points, list) or not raw_points or not all(isinstance(p, str) for p in raw_points):
        raise _err(source, f"study.points = {raw_points!r} is invalid: allowed is a list of M, B1, B2, \"x=METRES\"")
    try:
        points = tuple(resolve_point(base.vehicle, p)[0] for p in raw_points)
    except RailrideError as exc:
        raise _err(source, f"study.points: {exc}") from None
    if len(set(points)) != len(points):
        raise _err(source, "study.points lists a point twice: allowed are distinct points")
    method = st.get("method", "paper")
    if method not in ("paper", "rms"):
        raise _err(source, f"study.method = {method!r} is invalid: allowed is 'paper' or 'rms'")
    seat = _seat(st.get("seat"), folder, source)
    outputs = st.get("outputs", list(QUANTITIES))
    if isinstance(outputs, list) and seat is None and any(q in SEATED for q in outputs):
        q = next(q for q in outputs if q in SEATED)
        raise _err(source, f"study.outputs has {q!r}, which needs a seat transmissibility: give study.seat = "
                           "\"FILE\" (a seat file, as for railride wz --seat)")
    allowed = ALL_QUANTITIES + (SEATED if seat is not None else ())
    if not isinstance(outputs, list) or not outputs or any(q not in allowed for q in outputs):
        raise _err(source, f"study.outputs = {outputs!r} is invalid: allowed is a list of "
                           f"{', '.join(allowed)}" + ("" if seat is not None else f" ({', '.join(SEATED)} with "
                                                       "study.seat)"))
    if seat is not None and not any(q in SEATED for q in outputs):
        raise _err(source, f"study.seat is given but study.outputs has no seated index: add {', '.join(SEATED)} "
                           "to outputs or drop study.seat (a seat changes only the seated index)")
    if len(set(outputs)) != len(outputs):
        raise _err(source, "study.outputs lists a quantity twice")
    n_values = n_sets * len(speeds) * len(points) * len(outputs)
    if n_values > MAX_VALUES:
        raise _err(source, f"the study has {n_sets:,} sets x {len(speeds)} speeds x {len(points)} points x "
                           f"{len(outputs)} outputs = {n_values:,} values: allowed is at most {MAX_VALUES:,} "
                           "(held in memory as the assembled results): fewer sets, speeds, points or outputs")
    mos = st.get("max_over_speed", True)
    if not isinstance(mos, bool):
        raise _err(source, f"study.max_over_speed = {mos!r} is invalid: allowed is true or false")
    engine = st.get("engine", "fast")
    if engine not in ENGINES:
        raise _err(source, f"study.engine = {engine!r} is invalid: allowed is 'fast' or 'reference'")
    chunk = _integer(st.get("chunk_size", 50), "study.chunk_size", source, 1, MAX_SETS)
    name = _name(st.get("name", ""), source)
    track = (_track(st.get("track"), base.track, source) if track_levels is None
             else track_spectrum(track_levels.labels[0]))
    return Study(parameters=params, design=design, samples=samples, seed=seed, speeds_kmh=speeds, points=points,
                 track=track, method=method, quantities=tuple(outputs), max_over_speed=mos, engine=engine,
                 chunk_size=chunk, base=base.vehicle, name=name, source=source, seat=seat, text=text)


def study_from_canonical(data: dict, text: str = "", source: str = "results") -> Study:
    """Rebuild a :class:`Study` from ``canonical`` (as stored with the results).

    Parameters
    ----------
    data : dict
        The canonical study (the results' ``study_json`` attribute, parsed).
    text : str
        The study file as written (kept as ``Study.text``).
    source : str
        Where the study came from (for messages).

    Returns
    -------
    Study

    Raises
    ------
    ConfigError
        If ``data`` is incomplete.

    Examples
    --------
    >>> s = parse_study({"study": {"speeds": [100]}, "parameters": {"track_damping": [1e4, 2e4]}})
    >>> study_from_canonical(s.canonical()).hash == s.hash
    True
    """
    if data.get("format") == "railride-stability-study-1":
        from .stability import stability_study_from_canonical

        return stability_study_from_canonical(data, ParameterSpec, text, source)
    try:
        params = tuple(
            ParameterSpec(p["name"], "" if p["name"] == "track" else variable_unit(p["name"]),
                          values=tuple(p["values"]) if "values" in p else None,
                          bounds=tuple(p["bounds"]) if "bounds" in p else None,
                          scale=p.get("scale", "linear"),
                          labels=tuple(p["labels"]) if "labels" in p else None)
            for p in data["parameters"])
        t = data["track"]
        d = data["design"]
        return Study(parameters=params, design=d["method"], samples=d["samples"], seed=d["seed"],
                     speeds_kmh=tuple(data["speeds_kmh"]), points=tuple(data["points"]),
                     track=(spectrum_from_dict(t) if "kind" in t else
                            TrackSpectrum(t["roughness"], t["cutoff_c"], t["cutoff_r"], t["name"],
                                          t.get("reading", "paper"))),
                     method=data["method"], quantities=tuple(data["quantities"]),
                     max_over_speed=data["max_over_speed"], engine=data["engine"], chunk_size=data["chunk_size"],
                     base=vehicle_from_dict(data["base_vehicle"]), name="", source=source,
                     seat=seat_from_dict(data["seat"], f"{source}: seat") if "seat" in data else None, text=text)
    except (KeyError, TypeError) as exc:
        raise ConfigError(f"{source}: the stored study is incomplete ({exc}): rerun railride sweep") from None


def load_study(path, base: Config | None = None) -> Study:
    """Read and validate a study file (TOML).

    Parameters
    ----------
    path : str or Path
    base : Config, optional
        The base vehicle and default track (``--config``).

    Returns
    -------
    Study
    """
    text = read_text(path, "TOML file", MAX_TEXT_BYTES, ConfigError)
    return parse_study(parse_toml(text, path), base, source=shorten(path), text=text, folder=Path(path).parent)
