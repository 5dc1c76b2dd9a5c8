"""The lateral plane of a vehicle driven by the track in time: alignment and cross-level under each wheelset.

The forced lateral equations (docs/theory/lateral-response.md §1), in first-order form at a
constant speed V,

    ẋ = A(V) x + B₀ u + B₁(V) u̇,   x = (q, q̇, s),   u = (y_a,1, θ_1, …, y_a,4, θ_4),

``y_a`` the alignment [m] and ``θ = u_c/(2e0)`` the cross-level angle [rad] under each wheelset
(``u_c`` the cross-level height difference [m] of the track channels, docs/theory/track-channels.md),
are discretised exactly for inputs linear between samples (:func:`railride.timedomain.discrete.forced_hold`,
docs/theory/time-domain-3d.md §1) and run by the same modal recursion as the vertical plane,
block by block. Each wheelset sees the track at its own position, ``x_c + d_j``.

**Outputs** come from the state equation, as in the vertical plane, through the floor rows of the
frequency domain (:func:`railride.frequency.lateral.floor_rows`, ``a = (c0 − ω² c2)·q̂`` there, so
``a = c2·q̈ + c0·q`` here): the floor's lateral acceleration at a carbody point ``(x, y)`` on the
floor, the one a floor accelerometer reads,

    a_y = ü_y + g φ_s,   u_y = y_c + p_x ψ_c − p_z φ_c (+ the lateral bending and torsion modes),

with ``φ_s`` the roll of the carbody's section at the point (``φ_c`` plus its torsion modes) and
``p_z`` the floor's height above the carbody's centre of mass (``[lateral.carbody] floor_height``,
docs/theory/time-domain-3d.md §2); and the roll part ``ü_z = y φ̈_s`` of the vertical acceleration
at a point off the centre line.
The carbody's rows of ``B₀`` and ``B₁`` are zero (the carbody touches the frames only), so these
outputs have no feedthrough of the input.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import positive
from ..errors import InputError, invalid
from ..model.vehicle import as_vehicle
from ..units import DIMENSIONLESS
from .discrete import DEFAULT_CHUNK, ForcedModel, _Recursion, discretize_forced

__all__ = [
    "LATERAL_CHANNELS",
    "lateral_channel_spectra",
    "LateralOutputs",
    "lateral_outputs",
    "LateralPlane",
    "lateral_plane",
    "lateral_settle_time",
    "channel_inputs",
    "floor_points",
    "column_label",
    "lateral_static_state",
    "simulate_lateral_response",
]

LATERAL_CHANNELS = ("alignment", "cross-level")
"""The track channels the lateral plane runs over (docs/theory/track-channels.md)."""



@dataclass(frozen=True, eq=False)
class LateralPlane:
    """The lateral plane of a vehicle at one speed, discretised at one sampling rate.

    Attributes
    ----------
    system : LateralSystem
        The assembled lateral equations with their input matrices.
    speed : float
        Speed [m/s].
    model : ForcedModel
        The exact discretisation (:func:`~railride.timedomain.discrete.discretize_forced`).
    positions : ndarray, shape (nw,)
        Position of each input wheelset from the carbody centre, forward positive [m]: wheelset j
        sees the track at ``x_c + positions[j]``.
    half_distances : ndarray, shape (nw,)
        Each wheelset's contact half distance e0 [m]: ``θ = u_c / (2 e0)``.
    """

    system: object
    speed: float
    model: ForcedModel
    positions: np.ndarray
    half_distances: np.ndarray

    @property
    def n_states(self) -> int:
        """Size of the state ``(q, q̇, s)``."""
        return self.model.A.shape[0]


def _system(vehicle):
    v = as_vehicle(vehicle)
    if v.lateral is None:
        raise invalid("vehicle", "one without a lateral set", "",
                      "a vehicle with [lateral.*] sections (railride params --preset paper-lateral) for lateral "
                      "columns")
    return v.lateral_system()


def _speed(speed_kmh):
    return positive("speed", speed_kmh, "km/h") / 3.6


def _state(system, speed):
    a = system.state_matrices([speed])[0]
    b0, b1 = system.input_matrices([speed])
    if not all(np.all(np.isfinite(m)) for m in (a, b0, b1)):
        raise invalid("vehicle parameters", "too large", "", "values whose lateral state matrices are finite")
    return a, b0[0], b1[0]


def lateral_plane(vehicle, speed_kmh, fs) -> LateralPlane:
    """The lateral plane of ``vehicle`` at ``speed_kmh``, discretised at ``fs`` (module notes).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set (``Vehicle.lateral``).
    speed_kmh : float
        Speed [km/h].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    LateralPlane

    Raises
    ------
    InputError
        The vehicle has no lateral set, or its lateral plane is unstable at this speed (a run over a
        random track needs every mode to decay; the line gives the least damped eigenvalue).

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> plane = lateral_plane(preset("paper-lateral"), 160.0, 500.0)
    >>> plane.n_states, plane.model.B0.shape, plane.positions.tolist()
    (40, (40, 8), [10.78, 8.22, -8.22, -10.78])
    """
    system = _system(vehicle)
    speed = _speed(speed_kmh)
    a, b0, b1 = _state(system, speed)
    model = discretize_forced(a, b0, b1, fs)
    _require_stable(system, speed_kmh, model.eigenvalues)
    return LateralPlane(system, speed, model, np.asarray(system.input_positions, dtype=float),
                        np.asarray(system.input_half_distances, dtype=float))


def _require_stable(system, speed_kmh, eigenvalues):
    """One line naming the linear critical speed when an eigenvalue ``s`` [1/s] of the lateral plane's ``A(V)`` does
    not decay at ``speed_kmh``."""
    worst = eigenvalues[np.argmax(eigenvalues.real)]
    if worst.real >= 0:
        from ..stability.analysis import critical_speed_below  # the stability tools on this refusal's path only

        crit = critical_speed_below(system, float(speed_kmh)).describe()
        raise InputError(f"speed = {speed_kmh:g} km/h is invalid: allowed is a speed at which the lateral plane is "
                         f"stable, below the {crit} (here an eigenvalue has Re s = {worst.real:.4g} 1/s at "
                         f"{abs(worst.imag) / 2 / math.pi:.4g} Hz: the vehicle hunts); a run over a random "
                         f"track needs every mode to decay")


def lateral_settle_time(vehicle, speed_kmh, decay=1e-3):
    """Lead-in time [s] over which the lateral plane's slowest mode decays by ``decay`` (60 dB).

    ``ln(1/decay) / min_k(−Re λ_k)`` of ``A(V)``, as
    :func:`railride.timedomain.simulation.default_settle_time` for the vertical plane.

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set.
    speed_kmh : float
        Speed [km/h] (the creep damping falls as 1/V).
    decay : float
        Amplitude ratio the slowest mode must reach, ``0 < decay < 1``.

    Returns
    -------
    float
        Lead-in time [s]; an InputError if a mode does not decay.

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> round(lateral_settle_time(preset("paper-lateral"), 160.0), 1)    # the slowest mode: 0.19 1/s
    36.3
    """
    system = _system(vehicle)
    speed = _speed(speed_kmh)
    eigenvalues = np.linalg.eigvals(_state(system, speed)[0])
    _require_stable(system, speed_kmh, eigenvalues)
    rate = float(np.min(-eigenvalues.real))
    if not 0 < decay < 1:
        raise invalid("decay", decay, "", "0 < decay < 1")
    return math.log(1.0 / decay) / rate


def channel_inputs(alignment, cross_level, half_distances):
    """The lateral plane's input ``u = (y_a,1, θ_1, …)`` from the channels under each wheelset.

    Parameters
    ----------
    alignment : array_like, shape (n, nw)
        Alignment under each wheelset [m].
    cross_level : array_like, shape (n, nw)
        Cross-level height difference ``z_L − z_R`` under each wheelset [m].
    half_distances : array_like, shape (nw,)
        Contact half distance e0 of each wheelset [m]: ``θ = u_c / (2 e0)`` [rad]
        (docs/theory/lateral-response.md §1).

    Returns
    -------
    ndarray, shape (n, 2 nw)
        Interleaved, in the order of ``LateralSystem.inputs``.

    Examples
    --------
    >>> channel_inputs([[0.001, 0.002]], [[0.0015, 0.0]], [0.75, 0.75]).tolist()
    [[0.001, 0.001, 0.002, 0.0]]
    """
    a = np.asarray(alignment, dtype=float)
    c = np.asarray(cross_level, dtype=float)
    e0 = np.asarray(half_distances, dtype=float)
    if a.ndim != 2 or a.shape != c.shape or a.shape[1] != e0.size:
        raise invalid("track channels", f"arrays of shapes {a.shape}, {c.shape}", "m",
                      f"alignment and cross-level of the same shape (n, {e0.size})")
    u = np.empty((a.shape[0], 2 * a.shape[1]))
    u[:, 0::2] = a
    u[:, 1::2] = c / (2.0 * e0)
    return u


def lateral_static_state(plane: LateralPlane, u0):
    """Static equilibrium under constant inputs ``u0``: ``x = −A⁻¹ B₀ u0`` (``u̇ = 0``).

    Parameters
    ----------
    plane : LateralPlane
    u0 : array_like, shape (2 nw,)
        Alignment [m] and cross-level angle [rad] under each wheelset (:func:`channel_inputs`).

    Returns
    -------
    ndarray, shape (n_states,)

    Examples
    --------
    A uniform alignment carries the whole coach with it, at rest:

    >>> from railride.vehicle_file import preset
    >>> plane = lateral_plane(preset("paper-lateral"), 120.0, 500.0)
    >>> x = lateral_static_state(plane, [0.002, 0.0] * 4)
    >>> n = plane.system.n_dof
    >>> round(float(x[0]), 12), bool(np.abs(x[n:2 * n]).max() < 1e-20)
    (0.002, True)
    """
    u0 = np.asarray(u0, dtype=float).ravel()
    return -np.linalg.solve(plane.model.A, plane.model.B0 @ u0)


class _ForcedRecursion(_Recursion):
    """The modal recursion of a :class:`ForcedModel`; outputs ``Cy x + D0 u + D1 u̇`` with the held rate's
    left limit ``(u_n − u_{n−1})/dt`` (0 at the first sample, which starts at rest)."""

    def __init__(self, model, cy, d0, d1, state0):
        super().__init__(model, cy, d0, state0)
        self.d1 = d1 if np.any(d1) else None
        self.dt = model.dt

    def run(self, u):
        u = np.asarray(u, dtype=float)
        last = u[:1] if self.u is None else self.u[None, :]
        y = super().run(u)
        if self.d1 is not None:
            rate = np.diff(np.vstack([last, u]), axis=0) / self.dt
            y += rate @ self.d1.T
        return y


def simulate_lateral_response(plane: LateralPlane, u, cy, d0=None, d1=None, initial="static",
                              chunk=DEFAULT_CHUNK):
    """Outputs ``Cy x + D0 u + D1 u̇`` of the lateral plane for given inputs sampled at its rate.

    Parameters
    ----------
    plane : LateralPlane
    u : array_like, shape (n, 2 nw)
        Inputs at ``t_n = n·dt`` (:func:`channel_inputs`), joined linearly between samples (exact hold).
    cy : array_like, shape (ny, n_states)
        Output rows over the state.
    d0, d1 : array_like, shape (ny, 2 nw), optional
        Feedthrough of ``u`` and of its rate (default none).
    initial : "static", "rest" or array_like
        Initial state: :func:`lateral_static_state` under ``u[0]``, zero, or given.
    chunk : int
        Samples per block.

    Returns
    -------
    ndarray, shape (n, ny)

    Examples
    --------
    A constant cross-level leaves the coach leaning at rest, with no floor acceleration:

    >>> from railride.vehicle_file import preset
    >>> plane = lateral_plane(preset("paper-lateral"), 120.0, 500.0)
    >>> n = plane.system.n_dof
    >>> cy = plane.model.A[n:n + 1]                    # carbody.y acceleration
    >>> y = simulate_lateral_response(plane, np.tile([0.0, 0.002] * 4, (100, 1)), cy)
    >>> float(np.abs(y).max()) < 1e-9
    True
    """
    u = np.asarray(u, dtype=float)
    k = plane.model.B0.shape[1]
    if u.ndim != 2 or u.shape[1] != k or u.shape[0] < 1 or not np.all(np.isfinite(u)):
        raise invalid("u", f"array of shape {u.shape}", "m or rad", f"finite values of shape (n >= 1, {k})")
    cy = np.atleast_2d(np.asarray(cy, dtype=float))
    d0 = np.zeros((cy.shape[0], k)) if d0 is None else np.asarray(d0, dtype=float)
    d1 = np.zeros((cy.shape[0], k)) if d1 is None else np.asarray(d1, dtype=float)
    if isinstance(initial, str):
        if initial not in ("static", "rest"):
            raise invalid("initial", repr(initial), "", "'static', 'rest' or a state")
        x0 = lateral_static_state(plane, u[0]) if initial == "static" else np.zeros(plane.n_states)
    else:
        x0 = np.asarray(initial, dtype=float).ravel()
    rec = _ForcedRecursion(plane.model, cy, d0, d1, x0)
    return np.vstack([rec.run(u[i:i + chunk]) for i in range(0, u.shape[0], chunk)])


# --- the 3-D run of railride.timedomain.simulation: tracks, points, output matrices -----------------------------

def _is_channel_record(track) -> bool:
    """Whether ``track`` is a four-channel record (:class:`railride.track.channel_records.MeasuredTrack`)."""
    from ..track.channel_records import MeasuredTrack

    return isinstance(track, MeasuredTrack)


def _record_channel(record, channel):
    """One channel of a four-channel record as a level-type record, or the one-line InputError naming it."""
    if channel not in record.channels:
        raise invalid("track record", repr(record.name), "",
                      f"a record with the {channel} channel (it holds " + ", ".join(record.channels) + ")")
    return record.channel(channel)


def _level_spectrum(track):
    """The level spectrum of a library name, a spectrum, or a dict channel → spectrum."""
    from ..track import track_spectrum

    if isinstance(track, dict):
        if "level" not in track:
            raise invalid("track", "channels " + ", ".join(map(str, track)), "",
                          "a dict with the level channel (the vertical plane's input) and, for a 3-D run, "
                          "alignment and cross-level")
        return track_spectrum(track["level"], channel="level")
    return track_spectrum(track)


def lateral_channel_spectra(track):
    """The alignment and cross-level spectra that go with a track, or None when it has none.

    The frequency domain's rule (:func:`railride.frequency.lateral.channel_spectra`): a library name
    gives the lateral channels the library has for it (``low``, the default track, those of
    ``erri-high``, :data:`railride.track.spectra.LATERAL_SIBLINGS`), a dict channel → spectrum its
    own entries; a library level spectrum as it comes from a configuration (equal to the library's
    entry of its name) is taken by its name. A channel the track does not have is left at zero, as
    in the frequency domain. A cross-spectrum is refused: the run draws each channel from its own
    stream.

    Parameters
    ----------
    track : str, spectrum or dict
        As :func:`railride.timedomain.simulation.setup_simulation` takes it.

    Returns
    -------
    dict or None
        Channel → spectrum, for the lateral channels the track has.

    Examples
    --------
    >>> [(c, s.name) for c, s in lateral_channel_spectra("low").items()]
    [('alignment', 'erri-high'), ('cross-level', 'erri-high')]
    >>> lateral_channel_spectra("fra-4") is None
    True
    """
    from ..frequency.lateral import channel_spectra
    from ..track import channels_of, track_spectrum

    if isinstance(track, dict):
        if not any(isinstance(k, str) and k in LATERAL_CHANNELS for k in track):
            return None
        pairs = [k for k in track if isinstance(k, tuple)]
        if pairs:
            raise invalid("track cross-spectrum", repr(pairs[0]), "", "none in a run in time (each channel is drawn "
                          "from its own random stream, independent of the others; the frequency domain takes it)")
        autos, _ = channel_spectra(track, LATERAL_CHANNELS)
        return autos
    name = track if isinstance(track, str) else getattr(track, "name", None)
    if not isinstance(name, str):
        return None
    try:
        library = track_spectrum(name)
        have = channels_of(name)
    except InputError:
        return None
    if not isinstance(track, str) and track != library:
        return None
    if not any(c in have for c in LATERAL_CHANNELS):
        return None
    return channel_spectra(name, LATERAL_CHANNELS)[0]


def _lateral_track(params, track, record, requested):
    """``(run the lateral plane?, its channels)`` for a run (the rule of ``setup_simulation(lateral=...)``)."""
    has_set = as_vehicle(params).lateral is not None
    if requested is False:
        return False, None
    if not has_set:
        if requested:
            _system(params)
        return False, None
    if record is not None:
        missing = [c for c in LATERAL_CHANNELS if c not in record.channels]
        if missing:
            raise invalid("track record", repr(record.name), "",
                          "a four-channel record with alignment and cross-level for the lateral plane (it lacks "
                          + ", ".join(missing) + "); lateral=False runs its level alone")
        return True, {c: record.channel(c) for c in LATERAL_CHANNELS}
    if hasattr(track, "iter_wheelset_inputs"):             # a level record: the vertical plane only
        if requested:
            raise invalid("track record", repr(getattr(track, "name", "profile")), "",
                          "a four-channel record (alignment and cross-level) for the lateral plane; a level "
                          "record runs the vertical plane alone")
        return False, None
    spectra = lateral_channel_spectra(track)
    if spectra is None:
        if requested:
            raise invalid("track", repr(getattr(track, "name", track)), "",
                          "a track with alignment and cross-level spectra for the lateral plane (e.g. erri-low, "
                          "fra-6, or a dict channel -> spectrum)")
        return False, None
    return True, spectra


def _check_lateral_synthesis(spectra, positions, step, n, seed, method):
    """Everything the lateral channels' synthesis checks, before any work (memory, method, span)."""
    from .track4 import _prepare

    _prepare(spectra, positions, step, n, seed, method, DEFAULT_CHUNK)


@dataclass(frozen=True, eq=False)
class LateralOutputs:
    """The lateral plane of a 3-D run: its discretisation, output rows and columns.

    Attributes
    ----------
    plane : LateralPlane
        The discretised plane.
    cy, d0, d1 : ndarray
        Output rows over the state, the input and its rate: the ``ay`` columns, then the roll part
        of the off-centre ``az`` columns, then the coordinates.
    columns : tuple of str
        ``ay_<point>`` of every carbody point.
    n_ay : int
        Number of ``ay`` columns.
    roll_columns : ndarray of int
        Which ``az`` columns (by their place among the run's points) are off the centre line and
        take the roll part.
    coordinate_columns : tuple of str
        ``p_``, ``v_``, ``a_`` of every lateral coordinate (with ``coordinates``), else empty.
    input_columns : tuple of str
        ``alignment_w1`` …, ``cross_level_w1`` … [m] (written with ``coordinates``).
    coordinate_units : dict
        Lateral coordinate → the unit of its displacement (``"m"``, ``"rad"``; a torsion mode's
        modal coordinate ``"1"``).
    """

    plane: LateralPlane
    cy: np.ndarray
    d0: np.ndarray
    d1: np.ndarray
    columns: tuple
    n_ay: int
    roll_columns: np.ndarray
    coordinate_columns: tuple
    input_columns: tuple
    coordinate_units: dict


def _coordinate_units(system):
    units = {}
    for name in system.coordinates:
        body, coord = name.rsplit(".", 1)
        if coord.startswith("mode "):
            mode = next(m for b in system.bodies if b.name == body for m in b.modes if f"mode {m.number}" == coord)
            units[name] = "m" if mode.kind == "lateral" else DIMENSIONLESS
        else:
            units[name] = "m" if coord == "y" else "rad"
    return units


def floor_points(params, points):
    """The run's points resolved: ``[(given, vertical point, label, floor)]``, ``floor`` True for a carbody point.

    A floor point may carry its lateral offset, ``"B1,y=1.2"`` (:func:`railride.model.points.resolve_floor_point`);
    in a list of names split at the commas (``--points M,y=1.2,B1``) a lone ``y=METRES`` belongs to the point
    before it. The vertical plane sees the point without its offset.

    Parameters
    ----------
    params : Vehicle
        The vehicle.
    points : sequence of str or float
        The run's points.

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> [p[1:] for p in floor_points(preset("paper-lateral"), ["M", "y=1.2", "x=3"])]
    [('M', 'M,y=1.2', True), ('x=3', 'x=3', True)]
    """
    from ..model.points import join_offsets, resolve_floor_point, resolve_point

    joined = join_offsets(points)
    out = []
    for p in joined:
        base = p.split(",")[0].strip() if isinstance(p, str) else p
        if isinstance(p, str) and "," in p:
            label = resolve_floor_point(params, p)[0]
            out.append((p, base, label, True))
            continue
        label, _ = resolve_point(params, base)
        floor = label in ("M", "B1", "B2") or label.startswith("x=")
        out.append((p, base, label, floor))
    return out


def column_label(label):
    """A point's label as it names a column: ``"B1,y=1.2"`` → ``"B1_y=1.2"`` (no comma in a CSV header).

    Parameters
    ----------
    label : str
        A point's label (:func:`railride.model.points.resolve_floor_point`).

    Returns
    -------
    str

    Examples
    --------
    >>> column_label("x=5,y=-0.8")
    'x=5_y=-0.8'
    """
    return label.replace(",", "_")


def lateral_outputs(params, speed_kmh, fs, points, coordinates=False) -> LateralOutputs:
    """The lateral plane of a 3-D run and its output rows (module notes).

    Parameters
    ----------
    params : Vehicle
        With a lateral set.
    speed_kmh : float
        Speed [km/h].
    fs : float
        Sampling rate [Hz].
    points : sequence of str
        The run's points (:func:`floor_points`): each carbody point gets an ``ay_`` column, each off the
        centre line the roll part of its ``az_`` column.
    coordinates : bool
        Also every lateral coordinate's displacement, velocity and acceleration.

    Returns
    -------
    LateralOutputs

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> lat = lateral_outputs(preset("paper-lateral"), 160.0, 500.0, ["M", "x=3,y=1"])
    >>> lat.columns, lat.roll_columns.tolist(), float(np.abs(lat.d0).max()), float(np.abs(lat.d1).max())
    (('ay_M', 'ay_x=3_y=1'), [1], 0.0, 0.0)
    """
    from ..frequency.lateral import floor_rows

    plane = lateral_plane(params, speed_kmh, fs)
    system, model = plane.system, plane.model
    n, ns = system.n_dof, model.A.shape[0]
    acc, acc0, acc1 = model.A[n:2 * n], model.B0[n:2 * n], model.B1[n:2 * n]
    resolved = floor_points(params, points)
    floor = [(j, r) for j, r in enumerate(resolved) if r[3]]
    given = [r[0] for _, r in floor]
    rows_c, rows_0, rows_1, cols, roll = [], [], [], [], []

    def add(c2, c0):
        position = np.zeros(ns)
        position[:n] = c0
        rows_c.append(c2 @ acc + position)
        rows_0.append(c2 @ acc0)
        rows_1.append(c2 @ acc1)

    if floor:
        lateral = floor_rows(params, given, "y", True, system=system)
        vertical = floor_rows(params, given, "z", False, system=system)
        for k, (_, r) in enumerate(floor):
            add(lateral.c2[k], lateral.c0[k])
            cols.append(f"ay_{column_label(r[2])}")
        for k, (j, _) in enumerate(floor):
            if vertical.y_m[k] != 0.0:
                add(vertical.c2[k], vertical.c0[k])
                roll.append(j)
    coord_cols = ()
    if coordinates:
        eye = np.eye(n, ns)
        zeros = np.zeros_like(acc0)
        for block, b0, b1 in ((eye, zeros, zeros), (np.roll(eye, n, axis=1), zeros, zeros), (acc, acc0, acc1)):
            rows_c += list(block)
            rows_0 += list(b0)
            rows_1 += list(b1)
        coord_cols = tuple(f"{kind}_{name}" for kind in ("p", "v", "a") for name in system.coordinates)
    k = model.B0.shape[1]
    inputs = tuple(f"{c}_w{j + 1}" for c in ("alignment", "cross_level") for j in range(plane.positions.size))
    return LateralOutputs(plane, _stack(rows_c, ns), _stack(rows_0, k), _stack(rows_1, k),
                          tuple(cols), len(cols), np.array(roll, dtype=int), coord_cols, inputs,
                          _coordinate_units(system))


def _stack(rows, width):
    return np.array(rows, dtype=float).reshape(len(rows), width)


def _recursion(outputs: LateralOutputs, u0):
    """The streamed recursion of a 3-D run's lateral plane, from the static state under ``u0``."""
    return _ForcedRecursion(outputs.plane.model, outputs.cy, outputs.d0, outputs.d1,
                            lateral_static_state(outputs.plane, u0))
