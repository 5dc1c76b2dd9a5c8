"""The lateral plane's forced response: receptances to the track, floor-point accelerations and their PSD.

docs/theory/lateral-response.md states it. The lateral system driven by the track
(:class:`~railride.model.lateral.LateralSystem`, docs/theory/lateral-response.md §1) has, at speed V
and angular frequency ω, the receptances

    R(ω, V) = Z(ω, V)⁻¹ F(ω, V),
    Z = K − ω²M + iω(C_s + C_c/V) + Σ_b k_b(ω) b bᵀ,
    F = E_K + iω(D_s + D_c/V) − Σ_b k_b(ω) b b_uᵀ,

``k_b = iω c k_s/(k_s + iω c)`` the dynamic stiffness of a Maxwell branch (its stroke eliminated),
one column per input (the alignment and the cross-level angle under each wheelset).
:func:`lateral_receptance` solves them for all frequencies at once, frequency axis first: one
batched ``numpy.linalg.solve`` per speed (``solver="batched"``) or the pole–residue sum over the
eigenvalues of ``A(V)``, the stability problem's own matrix (``solver="modal"``). Unlike the
vertical plane's, they depend on the speed: the creep forces fall as 1/V.

Wheelset j sees a channel delayed by its position: ``e_j = exp(iω x_j/V)``, ``x_j`` forward from
the carbody centre, the phase referred to the carbody centre as in the vertical plane
(docs/theory/model.md §4). A floor point's lateral acceleration, as a floor-fixed accelerometer
reads it, is ``a_y = ÿ + x ψ̈ − h φ̈ + g φ`` (``h`` its height above the carbody's centre of mass,
the modes' shapes added), its vertical one off the centre line the vertical model's plus
``y φ̈`` (docs/theory/lateral-response.md §3–4). The PSD sums the channels, independent unless a
cross-spectrum is given (§5).

:func:`floor_psd_sweep` evaluates many speeds. Only the creep terms depend on speed, and they act on
the wheelsets' ``p`` coordinates (8 on the coach): ``Z = Z0(ω) + τ S W Sᵀ``, ``τ = iω/V``. The
speed-independent ``Z0⁻¹`` is solved once; with the eigen-decomposition ``G W = T Λ T⁻¹`` of the
``p × p`` matrix ``G = Sᵀ Z0⁻¹ S`` (times ``W``) the Woodbury identity gives every speed as
``(I + τ G W)⁻¹ = T (I + τ Λ)⁻¹ T⁻¹``: a diagonal per speed (Golub & Van Loan, *Matrix
Computations*, 4th ed., 2013, §2.1.4 for the identity, §7.1 for the eigen-decomposition). A frequency
whose ``T`` is ill conditioned is solved directly instead.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .._validate import speeds_to_ms
from ..errors import invalid
from ..model.assembly import assemble
from ..model.lateral import LateralSystem
from ..model.lateral_vehicle import GRAVITY, LateralVehicle
from ..model.points import point_rows, resolve_floor_point, resolve_point
from ..model.vehicle import as_vehicle
from ..track.spectra import CHANNELS, channels_of, track_spectrum
from .grid import frequency_grid
from .response import (
    PSD_CONVENTION,
    FrequencyResponse,
    WheelsetResponse,
    _phasors,
    acceleration_frf,
    wheelset_response,
)
from .solvers import BatchedSolver

__all__ = [
    "LATERAL_CHANNELS",
    "DIRECTIONS",
    "LATERAL_SOLVERS",
    "SWEEP_ENGINES",
    "MAX_EIGEN_CONDITION",
    "LateralReceptance",
    "lateral_receptance",
    "FloorRows",
    "floor_rows",
    "channel_spectra",
    "lateral_channels_text",
    "lateral_left_out",
    "floor_acceleration_frf",
    "floor_acceleration_psd",
    "FloorSweep",
    "floor_psd_sweep",
]

LATERAL_CHANNELS = ("alignment", "cross-level")
"""The track channels that drive the lateral plane (gauge does not: docs/theory/lateral-response.md §6)."""

DIRECTIONS = ("x", "y", "z")
"""Directions of a floor point's acceleration: longitudinal (positive forward), lateral (positive to the left)
and vertical (up)."""

LATERAL_SOLVERS = ("batched", "modal")
"""Solvers of :func:`lateral_receptance` (module notes)."""

SWEEP_ENGINES = ("split", "batched")
"""Engines of :func:`floor_psd_sweep`: the speed-independent solve and a diagonal per speed (module notes),
or one batched solve per speed."""

MAX_EIGEN_CONDITION = 1e8
"""Largest ``‖T‖₁ ‖T⁻¹‖₁`` of the split engine's eigenvectors at one frequency; above it that frequency is
solved directly at every speed (module notes)."""

_SPEED_CHUNK = 16
"""Speeds evaluated together by the split engine (its arrays stay some MB)."""


# ----- the system and its receptances --------------------------------------------------------------------------

def _lateral_vehicle(vehicle):
    """The :class:`~railride.model.vehicle.Vehicle` with its lateral set, or one line naming what is missing."""
    v = as_vehicle(vehicle)
    if v.lateral is None:
        raise invalid("vehicle.lateral", "None", "", "a vehicle with [lateral.*] sections (railride params --preset "
                      "paper-lateral writes one; in Python Vehicle(lateral=PAPER_COACH))")
    return v


def _as_system(system):
    if isinstance(system, LateralSystem):
        return system
    if isinstance(system, LateralVehicle):
        return system.system()
    return _lateral_vehicle(system).lateral_system()


def _frequencies(frequency_hz):
    f = frequency_grid() if frequency_hz is None else np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    if f.ndim != 1 or f.size == 0:
        raise invalid("frequency_hz", f"an array of shape {f.shape}", "Hz", "a 1-D array of frequencies")
    bad = np.flatnonzero(~np.isfinite(f) | (f < 0))
    if bad.size:
        raise invalid("frequency_hz", f"{f[bad[0]]:g} Hz at index {int(bad[0])}", "", "finite frequencies >= 0")
    return f


def _speed(speed_kmh):
    v = speeds_to_ms(speed_kmh)
    if v.size != 1:
        raise invalid("speed", f"{v.size} speeds", "km/h", "one speed (floor_psd_sweep takes many)")
    return float(v[0])


def _check(name, value, allowed):
    if value not in allowed:
        raise invalid(name, repr(value), "", " or ".join(f"'{a}'" for a in allowed))
    return value


def _maxwell_stiffness(system, w):
    """``k_b(ω) = iω c k_s/(k_s + iω c)`` of each Maxwell branch, shape (nf, m)."""
    ks, c = system.series_stiffness, system.series_damping
    iw = 1j * w[:, None]
    return iw * c * ks / (ks + iw * c)


def _speed_free(system, w):
    """``Z0(ω)`` and ``F0(ω)``: the dynamic stiffness and the input forces without the creep terms."""
    n = system.n_dof
    iw = (1j * w)[:, None, None]
    Z0 = system.K[None] - (w**2)[:, None, None] * system.M[None] + iw * system.C_suspension[None]
    F0 = system.input_stiffness[None] + iw * system.input_damping[None]
    if system.n_series:
        kb = _maxwell_stiffness(system, w)
        b, bu = system.series_rows, system.series_input_rows
        bk = b.T[None] * kb[:, None, :]                                 # (nf, n, m)
        Z0 = Z0 + bk @ b
        F0 = F0 - bk @ bu
    return Z0.reshape(w.size, n, n), F0


@dataclass(frozen=True, eq=False)
class LateralReceptance:
    """Receptances of the lateral coordinates to each track input at one speed, frequency axis first.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Shape ``(nf,)`` [Hz].
    speed_kmh : float
        Speed [km/h].
    coordinates : tuple of str
        The system's coordinates (``carbody.y`` …).
    inputs : tuple of str
        The system's inputs (``wheelset 1.alignment``, ``wheelset 1.cross-level angle`` …).
    values : numpy.ndarray
        Complex, shape ``(nf, n_dof, n_inputs)``: ``q̂`` per unit input [m/m, rad/m, m/rad, rad/rad].
    input_positions : numpy.ndarray
        x of each input wheelset from the carbody centre, forward positive [m].
    input_half_distances : numpy.ndarray
        Each input wheelset's contact half distance e0 [m].
    solver : str
        ``"batched"`` or ``"modal"``.
    """

    frequency_hz: np.ndarray
    speed_kmh: float
    coordinates: tuple
    inputs: tuple
    values: np.ndarray
    input_positions: np.ndarray
    input_half_distances: np.ndarray
    solver: str = "batched"

    def phases(self):
        """``e_j = exp(iω x_j/V)`` of each input wheelset, shape ``(nf, n_wheelsets)`` (module notes)."""
        w = 2 * np.pi * self.frequency_hz
        return np.exp(1j * w[:, None] * self.input_positions[None, :] / (self.speed_kmh / 3.6))

    def channel(self, channel, delays=True):
        """The coordinates' receptance to one track channel, every wheelset with its delay, shape ``(nf, n_dof)``.

        Per metre of alignment, or per metre of cross-level height difference ``z_L − z_R`` (each wheelset's
        angle ``θ_j = (z_L − z_R)/(2 e0_j)``, docs/theory/lateral-response.md §1–2).

        Parameters
        ----------
        channel : {"alignment", "cross-level"}
        delays : bool
            False drives every wheelset in phase (no delay ``x_j/V``; a check of rigid following).

        Returns
        -------
        numpy.ndarray
            Complex [m/m, rad/m].
        """
        _check("channel", channel, LATERAL_CHANNELS)
        cols = np.arange(0 if channel == "alignment" else 1, len(self.inputs), 2)
        scale = np.ones(cols.size) if channel == "alignment" else 1.0 / (2.0 * self.input_half_distances)
        e = self.phases() if delays else np.ones((self.frequency_hz.size, cols.size))
        return np.einsum("fij,fj->fi", self.values[:, :, cols], e * scale[None, :])

    def coordinate(self, name):
        """Index of coordinate ``name`` in ``coordinates`` (one line if unknown).

        Parameters
        ----------
        name : str
        """
        if name not in self.coordinates:
            raise invalid("coordinate", repr(name), "", "one of " + ", ".join(self.coordinates))
        return self.coordinates.index(name)


def lateral_receptance(system, speed_kmh, frequency_hz=None, solver="batched") -> LateralReceptance:
    """The lateral coordinates' receptances to every track input at one speed (module notes).

    Parameters
    ----------
    system : LateralSystem, LateralVehicle or Vehicle
        The lateral plane (a vehicle needs its lateral set).
    speed_kmh : float
        Speed [km/h].
    frequency_hz : array_like, optional
        Frequencies [Hz], ≥ 0; default :func:`~railride.frequency.grid.frequency_grid`.
    solver : {"batched", "modal"}
        One batched solve of ``Z R = F``, or the pole–residue sum over the eigenvalues of ``A(V)``
        (equal to round-off).

    Returns
    -------
    LateralReceptance

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> r = lateral_receptance(PAPER_COACH, 120.0, [0.0, 1.0])
    >>> r.values.shape, round(float(abs(r.channel("alignment", delays=False)[0, 0])), 9)   # carbody.y at 0 Hz
    ((2, 17, 8), 1.0)
    """
    s = _as_system(system)
    _check("solver", solver, LATERAL_SOLVERS)
    v = _speed(speed_kmh)
    f = _frequencies(frequency_hz)
    w = 2 * np.pi * f
    if solver == "batched":
        Z0, F0 = _speed_free(s, w)
        iwv = (1j * w / v)[:, None, None]
        values = np.linalg.solve(Z0 + iwv * s.C_creep[None], F0 + iwv * s.input_creep_damping[None])
    else:
        A = s.state_matrices([v])[0]
        B0, B1 = s.input_matrices([v])
        lam, X = np.linalg.eig(A)
        Xi = np.linalg.inv(X)
        P0, P1 = Xi @ B0[0], Xi @ B1[0]                                      # modal inputs
        modal = (P0[None] + (1j * w)[:, None, None] * P1[None]) / (1j * w[:, None, None] - lam[None, :, None])
        values = X[None, :s.n_dof] @ modal
    return LateralReceptance(f, float(speed_kmh), s.coordinates, s.inputs, values, s.input_positions,
                             s.input_half_distances, solver)


# ----- floor points ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class FloorRows:
    """The observation rows of carbody floor points: the acceleration is ``(c0 − ω² c2) · q̂``.

    Attributes
    ----------
    points : tuple of str
        Labels (``"M"``, ``"B1,y=1.2"`` …).
    x_m : numpy.ndarray
        Positions from the rear end [m].
    y_m : numpy.ndarray
        Lateral offsets from the centre line [m], positive to the left.
    direction : {"x", "y", "z"}
    c0 : numpy.ndarray
        Shape ``(npts, n_dof)``: the gravity term ``g`` times the section's roll (lateral, ``gravity=True``),
        else zero [m/s² per rad].
    c2 : numpy.ndarray
        Shape ``(npts, n_dof)``: the point's displacement in ``direction`` [m/m, m/rad].
    """

    points: tuple
    x_m: np.ndarray
    y_m: np.ndarray
    direction: str
    c0: np.ndarray
    c2: np.ndarray

    def at(self, frequency_hz):
        """``c0 − ω² c2`` at each frequency, shape ``(nf, npts, n_dof)``.

        Parameters
        ----------
        frequency_hz : array_like
            [Hz].
        """
        w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
        return self.c0[None] - (w**2)[:, None, None] * self.c2[None]


def floor_rows(vehicle, points, direction="y", gravity=True, system=None) -> FloorRows:
    """Observation rows of carbody floor points in the lateral plane (docs/theory/lateral-response.md §3–4).

    A point ``(x, y)`` of the floor, ``h = floor_height − cg_height`` above the carbody's centre of mass
    (negative: below), at ``px = x − lc/2`` ahead of it:

    - ``direction="y"``: ``u_y = y_c + px ψ − h φ`` plus the lateral bending and torsion modes' shapes, and
      with ``gravity`` the term ``g (φ + Σ Θ_k q_k)`` a floor-fixed accelerometer reads (its y axis tilts
      with the section's roll);
    - ``direction="z"``: the lateral plane's share ``y (φ + Σ Θ_k q_k)`` of the vertical displacement
      (the vertical model's share is separate);
    - ``direction="x"``: the lateral plane's share ``−y ψ`` of the longitudinal displacement (the yaw turns
      the floor about the vertical: no gravity term; the vertical model's share, the sections' pitch and
      bending slope, is separate).

    Parameters
    ----------
    vehicle : Vehicle
        With its lateral set.
    points : sequence of str
        Floor points (:func:`railride.model.points.resolve_floor_point`: ``"M"``, ``"B1,y=1.2"``, ``"x=5"``).
    direction : {"x", "y", "z"}
    gravity : bool
        Include ``g φ`` (direction y only).
    system : LateralSystem, optional
        The vehicle's lateral system, if already built.

    Returns
    -------
    FloorRows

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> from railride.model.vehicle import Vehicle
    >>> rows = floor_rows(Vehicle(lateral=PAPER_COACH), ["B1"])
    >>> [round(float(c), 3) for c in rows.c2[0, :3]], [float(c) for c in rows.c0[0, :3]]   # y, roll, yaw
    ([1.0, 0.831, 9.5], [0.0, 9.81, 0.0])
    """
    v = _lateral_vehicle(vehicle)
    _check("direction", direction, DIRECTIONS)
    s = v.lateral_system() if system is None else system
    lat = v.lateral
    lc = v.parameters.carbody_length
    h = lat.carbody_floor_height - lat.carbody_cg_height
    resolved = [resolve_floor_point(v, p) for p in points]
    c0 = np.zeros((len(resolved), s.n_dof))
    c2 = np.zeros((len(resolved), s.n_dof))
    for k, (_, x, y) in enumerate(resolved):
        px = x - lc / 2
        c2[k] = s.point_row("carbody", direction, (px, y, h))
        if direction == "y" and gravity:
            c0[k] = GRAVITY * s.rotation_row("carbody", "roll", px)
    return FloorRows(tuple(r[0] for r in resolved), np.array([r[1] for r in resolved]),
                     np.array([r[2] for r in resolved]), direction, c0, c2)


# ----- the track per channel --------------------------------------------------------------------------------

def _spectrum_of(value, channel):
    if isinstance(value, str):
        return track_spectrum(value, channel=channel)
    if not hasattr(value, "spatial_psd") and not hasattr(value, "temporal_psd"):
        raise invalid(f"track[{channel!r}]", type(value).__name__, "", "a spectrum or a library name")
    own = getattr(value, "channel", None)
    if own is not None and own != channel:
        raise invalid(f"track[{channel!r}]", f"a spectrum of the channel {own!r}", "", f"a spectrum of {channel!r}")
    return value


def _library_name(spectrum):
    """The library name of a spectrum that is a library entry (``track_spectrum("low")``, a configuration's
    ``[track] quality``), else None: a user table, a scaled or hand-made spectrum has no other channels."""
    name = getattr(spectrum, "name", None)
    if not isinstance(name, str):
        return None
    try:
        entry = track_spectrum(name)
    except ValueError:
        return None
    return name if entry is spectrum or entry == spectrum else None


LATERAL_LIBRARY_TRACKS = "low, good, erri-low, erri-high, fra-5, fra-6"
"""Library tracks with alignment and cross-level, named when a track has none (:func:`lateral_left_out`)."""


def lateral_channels_text(track):
    """The lateral channels a track gives the lateral plane, in words (``railride wz``'s wording).

    Parameters
    ----------
    track : str, spectrum or mapping
        As for :func:`channel_spectra`.

    Returns
    -------
    str
        ``"alignment erri-high (one-sided reading), cross-level erri-high (one-sided reading)"``: per channel its
        spectrum's name (``given`` without one) and reading.

    Raises
    ------
    InputError
        The track has no lateral channel (:func:`channel_spectra`).

    Examples
    --------
    >>> lateral_channels_text("low")
    'alignment erri-high (one-sided reading), cross-level erri-high (one-sided reading)'
    """
    autos = channel_spectra(track, LATERAL_CHANNELS)[0]
    return ", ".join(f"{c} {getattr(autos[c], 'name', 'given')}"
                     + (f" ({autos[c].reading} reading)" if getattr(autos[c], "reading", None) else "")
                     for c in autos)


def lateral_left_out(track):
    """Why the lateral indices are left out on ``track``, or None when it has the lateral channels.

    Parameters
    ----------
    track : str, spectrum or mapping
        As for :func:`channel_spectra`.

    Returns
    -------
    str or None
        ``"track fra-1 has no alignment and cross-level (a library track with them: ...)"``.

    Examples
    --------
    >>> lateral_left_out("fra-1")
    'track fra-1 has no alignment and cross-level (a library track with them: low, good, erri-low, erri-high, fra-5, fra-6)'
    >>> lateral_left_out("low") is None
    True
    """
    try:
        channel_spectra(track, LATERAL_CHANNELS)
    except ValueError:
        return (f"track {getattr(track, 'name', track)} has no alignment and cross-level (a library track with "
                f"them: {LATERAL_LIBRARY_TRACKS})")
    return None


def channel_spectra(track, channels):
    """The track's spectra of the channels a response needs: ``({channel: spectrum}, {(c, d): cross-spectrum})``.

    The channels are independent (docs/theory/track-channels.md §3) unless a cross-spectrum is given.

    Parameters
    ----------
    track : str, spectrum or mapping
        A library name (its channels, :func:`railride.track.spectra.channels_of`; ``"low"``, the default,
        has ``erri-high``'s alignment and cross-level); a spectrum of one channel (its ``channel``; a library
        entry's level, ``track_spectrum("low")``, brings the entry's other channels); or a
        mapping ``{channel: spectrum or name}``, which may hold cross-spectra under a key
        ``("alignment", "cross-level")``: an object with ``temporal_psd(omega, v)`` or ``spatial_psd``,
        ``E[Â X̂*]`` in railride's convention [m²/(rad/m)]. Channels the response does not need (gauge) are
        ignored.
    channels : sequence of str
        The channels the response needs (:data:`railride.track.spectra.CHANNELS`).

    Returns
    -------
    (dict, dict)

    Raises
    ------
    InputError
        One line when the track has none of the lateral channels needed (naming the track and the channels
        it has), or a mapping names an unknown channel.

    Examples
    --------
    >>> autos, cross = channel_spectra("low", ("alignment", "cross-level"))
    >>> [s.name for s in autos.values()], cross
    (['erri-high', 'erri-high'], {})
    """
    lateral = [c for c in channels if c in LATERAL_CHANNELS]
    autos, cross = {}, {}
    if isinstance(track, str):
        have = channels_of(track)
        autos = {c: track_spectrum(track, channel=c) for c in channels if c in have}
        name = track
    elif isinstance(track, Mapping):
        for key, value in track.items():
            if isinstance(key, tuple):
                if len(key) != 2 or not all(k in LATERAL_CHANNELS for k in key) or key[0] == key[1]:
                    raise invalid("track cross-spectrum", repr(key), "", "('alignment', 'cross-level')")
                cross[key] = value
            elif key in CHANNELS:
                if key in channels:
                    autos[key] = _spectrum_of(value, key)
            else:
                raise invalid("track channel", repr(key), "", "one of " + ", ".join(CHANNELS)
                              + " or ('alignment', 'cross-level') for a cross-spectrum")
        have = tuple(k for k in track if isinstance(k, str))
        name = "the mapping given"
        for pair in cross:
            if not all(c in autos for c in pair):
                raise invalid("track cross-spectrum", repr(pair), "", "beside the auto-spectra of both channels")
    else:
        own = getattr(track, "channel", None) or "level"
        have = (own,)
        autos = {own: track} if own in channels else {}
        name = getattr(track, "name", type(track).__name__)
        library = _library_name(track) if own == "level" else None
        if library is not None:          # a library entry's level (a configuration's track): its other channels too
            have = channels_of(library)
            autos.update({c: track_spectrum(library, channel=c) for c in channels if c in have and c != "level"})
    if lateral and not any(c in autos for c in lateral):
        raise invalid("track", repr(name) if isinstance(track, str) else name, "",
                      f"a track with the {' and '.join(lateral)} channel{'s' * (len(lateral) > 1)} the lateral plane "
                      f"needs ({name} has {', '.join(have) or 'none'}; e.g. low, erri-low, fra-6, or a mapping "
                      "{'alignment': ..., 'cross-level': ...})")
    return autos, cross


def _temporal(spectrum, w, v):
    """``G(ω) = Φ(ω/V)/V`` of a spectrum or cross-spectrum (its own ``temporal_psd`` when it has one)."""
    if hasattr(spectrum, "temporal_psd"):
        return spectrum.temporal_psd(w, v)
    return np.asarray(spectrum.spatial_psd(w / v)) / v


def _channel_psd(h, autos, cross, w, v):
    """``Σ_c |H_c|² G_c + 2 Re Σ H_c G_cd H_d*`` over the channels of ``h`` ({channel: FRF, axis 0 frequency})."""
    out = 0.0
    for c, hc in h.items():
        g = np.asarray(_temporal(autos[c], w, v))
        out = out + (hc.real**2 + hc.imag**2) * g.reshape(g.shape + (1,) * (hc.ndim - g.ndim))
    for (c, d), spec in cross.items():
        g = np.asarray(_temporal(spec, w, v))
        out = out + 2.0 * np.real(h[c] * g.reshape(g.shape + (1,) * (h[c].ndim - g.ndim)) * np.conj(h[d]))
    return out


def _longitudinal_response(vehicle, f, points, displacement=None):
    """The vertical model's share of the longitudinal floor acceleration, per wheelset (docs/theory/
    lateral-comfort.md §3): ``a_x = (h ω² + g) ∂ŵ/∂x``, ``h`` the floor above the carbody's centre of mass, the
    slope rows the vertical model's rows differenced over ±1 mm. A point's ``,y=`` part does not enter (its
    yaw share is the lateral plane's, :func:`floor_rows` in x). ``displacement``: the vertical model's
    receptances on ``f`` (``WheelsetResponse.displacement``, (nf, n, 4)) if already solved."""
    v = _lateral_vehicle(vehicle)
    lat = v.lateral
    lc, step = v.parameters.carbody_length, 1e-3
    rows = []
    for p in points:
        _, x = resolve_point(v, _base(p))
        lo, hi = max(0.0, x - step), min(lc, x + step)
        rows.append((point_rows(v, [hi])[2] - point_rows(v, [lo])[2])[0] / (hi - lo))
    slope = np.array(rows)                                                   # (npts, n): ∂w/∂x per coordinate
    system = assemble(v)
    w = 2 * np.pi * f
    h = lat.carbody_floor_height - lat.carbody_cg_height
    disp = BatchedSolver(system).receptance(f) if displacement is None else displacement    # (nf, n, 4)
    acc = (h * w**2 + GRAVITY)[:, None, None] * np.einsum("pi,fij->fpj", slope, disp)
    return WheelsetResponse(f, tuple(points), np.zeros(len(points)), acc, system.positions, None, system)


# ----- one speed: FRF and PSD --------------------------------------------------------------------------------

def floor_acceleration_frf(vehicle, speed_kmh, point="M", channel="alignment", direction="y", frequency_hz=None,
                           gravity=True, solver="batched") -> FrequencyResponse:
    """Acceleration FRF of a carbody floor point per metre of one track channel (docs/theory/lateral-response.md).

    Parameters
    ----------
    vehicle : Vehicle
        With its lateral set (``[lateral.*]``; ``railride params --preset paper-lateral``).
    speed_kmh : float
        Speed [km/h].
    point : str
        A floor point: ``"M"``, ``"B1"``, ``"B2"``, ``"x=METRES"``, each optionally with ``,y=METRES``
        (:func:`railride.model.points.resolve_floor_point`).
    channel : {"alignment", "cross-level", "level"}
        The channel [m]; cross-level is the height difference ``z_L − z_R``. ``"level"`` drives the
        vertical model only: the vertical acceleration (:func:`railride.frequency.response.acceleration_frf`)
        and the longitudinal one of the sections' pitch and bending slope (docs/theory/lateral-comfort.md §3).
    direction : {"x", "y", "z"}
        Longitudinal (positive forward; alignment and cross-level through the yaw, ``−y ψ̈``, off the centre
        line only), lateral (positive to the left) or vertical acceleration.
    frequency_hz : array_like, optional
        Frequencies [Hz]; default :func:`~railride.frequency.grid.frequency_grid`.
    gravity : bool
        Add ``g φ``, what a floor-fixed lateral accelerometer reads as its axis tilts with the roll
        (direction y).
    solver : {"batched", "modal"}
        :func:`lateral_receptance`.

    Returns
    -------
    FrequencyResponse
        ``quantity="acceleration FRF"`` [(m/s^2)/m], with ``direction``, ``y_m`` and ``channel``.

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> from railride.model.vehicle import Vehicle
    >>> h = floor_acceleration_frf(Vehicle(lateral=PAPER_COACH), 120.0, "B1", frequency_hz=[0.0, 1.0])
    >>> h.direction, h.channel, h.unit, round(float(abs(h.values[0])), 12)   # 0 Hz: the coach follows the track
    ('y', 'alignment', '(m/s^2)/m', 0.0)
    """
    v = _lateral_vehicle(vehicle)
    _check("direction", direction, DIRECTIONS)
    _check("channel", channel, LATERAL_CHANNELS + ("level",))
    _speed(speed_kmh)
    label, x, y = resolve_floor_point(v, point)
    f = _frequencies(frequency_hz)
    if channel == "level":
        if direction == "y":
            raise invalid("channel", "'level'", "", "'alignment' or 'cross-level' for a lateral acceleration (the "
                          "level drives no lateral motion of a left-right symmetric vehicle)")
        if direction == "x":
            values = _longitudinal_response(v, f, [point]).acceleration_frf(speed_kmh).values
        else:
            values = acceleration_frf(v, speed_kmh, _base(point), f).values
    else:
        s = v.lateral_system()
        rows = floor_rows(v, [point], direction, gravity, system=s)
        r = lateral_receptance(s, speed_kmh, f, solver).channel(channel)
        values = np.einsum("fi,fi->f", rows.at(f)[:, 0, :], r)
    return FrequencyResponse(f, values, float(speed_kmh), label, x, "acceleration FRF", direction=direction, y_m=y,
                             channel=channel)


def _base(point):
    """The carbody point without its ``,y=`` part (the vertical model's point)."""
    return point.split(",")[0].strip() if isinstance(point, str) else point


def floor_acceleration_psd(vehicle, speed_kmh, point="M", track="low", direction="y", frequency_hz=None,
                           gravity=True) -> FrequencyResponse:
    """Acceleration PSD [(m/s²)²/(rad/s)] of a carbody floor point, summed over the track channels.

    ``G_a = Σ_c |H_c|² G_c`` (+ ``2 Re H_c G_cd H_d*`` for a cross-spectrum given), ``G_c(ω) = Φ_c(ω/V)/V``
    in railride's convention (docs/theory/lateral-response.md §5, docs/theory/model.md §5). Lateral
    (``direction="y"``): alignment and cross-level. Vertical (``"z"``): the vertical model's PSD of the
    level at the point's x and, off the centre line (``,y=`` ≠ 0), the roll's share from alignment and
    cross-level; on the centre line it is the vertical model's
    :func:`~railride.frequency.response.acceleration_psd`, bit for bit. Longitudinal (``"x"``): the level
    through the sections' pitch and bending slope (docs/theory/lateral-comfort.md §3) and, off the centre
    line, the yaw's share ``−y ψ̈`` from alignment and cross-level.

    Parameters
    ----------
    vehicle : Vehicle
        With its lateral set (needed for ``"y"`` and for ``"z"`` off the centre line).
    speed_kmh : float
        Speed [km/h].
    point : str
        A floor point (:func:`railride.model.points.resolve_floor_point`).
    track : str, spectrum or mapping
        The track per channel (:func:`channel_spectra`); default ``"low"``.
    direction : {"x", "y", "z"}
    frequency_hz : array_like, optional
        Frequencies [Hz]; default :func:`~railride.frequency.grid.frequency_grid`.
    gravity : bool
        Add ``g φ`` (direction y).

    Returns
    -------
    FrequencyResponse
        ``quantity="acceleration PSD"``, ``PSD_CONVENTION``, ``channel`` the channels summed
        (``"alignment+cross-level"`` …).

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> from railride.model.vehicle import Vehicle
    >>> g = floor_acceleration_psd(Vehicle(lateral=PAPER_COACH), 120.0, "M", frequency_hz=[0.5, 1.0])
    >>> g.channel, g.unit, bool((g.values > 0).all())
    ('alignment+cross-level', '(m/s^2)^2/(rad/s)', True)
    """
    _check("direction", direction, DIRECTIONS)
    w_speed = _speed(speed_kmh)
    f = _frequencies(frequency_hz)
    w = 2 * np.pi * f
    vehicle = as_vehicle(vehicle)
    if direction in ("x", "z"):
        label, x, y = resolve_floor_point(vehicle, point)
        needed = ("level",) + (LATERAL_CHANNELS if y != 0.0 else ())
        autos, cross = channel_spectra(track, needed)
        if "level" not in autos:
            raise invalid("track", repr(track) if isinstance(track, str) else "the track given", "",
                          f"a track with a level channel for a {_WORD[direction]} acceleration")
        response = _longitudinal_response(vehicle, f, [point]) if direction == "x" else \
            wheelset_response(vehicle, f, (_base(point),))
        vertical = response.acceleration_psd(speed_kmh, autos["level"])
        if y == 0.0:
            return FrequencyResponse(f, vertical.values, float(speed_kmh), label, x, "acceleration PSD", "none",
                                     vertical.unit, PSD_CONVENTION, direction, 0.0, "level")
        h = _lateral_frfs(vehicle, speed_kmh, point, direction, gravity, f, autos)
        values = vertical.values + _channel_psd(h, autos, cross, w, w_speed)
        names = ["level"] + list(h)
    else:
        v = _lateral_vehicle(vehicle)
        label, x, y = resolve_floor_point(v, point)
        autos, cross = channel_spectra(track, LATERAL_CHANNELS)
        h = _lateral_frfs(v, speed_kmh, point, "y", gravity, f, autos)
        values = _channel_psd(h, autos, cross, w, w_speed)
        names = list(h)
    return FrequencyResponse(f, np.asarray(values, dtype=float), float(speed_kmh), label, x, "acceleration PSD",
                             "none", "(m/s^2)^2/(rad/s)", PSD_CONVENTION, direction, y, "+".join(names))


_WORD = {"x": "longitudinal", "y": "lateral", "z": "vertical"}


def _lateral_frfs(vehicle, speed_kmh, point, direction, gravity, f, autos):
    """{channel: FRF} of the lateral channels the track has, at one point (one solve for all of them)."""
    v = _lateral_vehicle(vehicle)
    s = v.lateral_system()
    rows = floor_rows(v, [point], direction, gravity, system=s).at(f)[:, 0, :]
    r = lateral_receptance(s, speed_kmh, f)
    return {c: np.einsum("fi,fi->f", rows, r.channel(c)) for c in LATERAL_CHANNELS if c in autos}


# ----- many speeds -------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class FloorSweep:
    """Floor-point acceleration PSDs over frequency and speed (:func:`floor_psd_sweep`).

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Shape ``(nf,)`` [Hz].
    speeds_kmh : numpy.ndarray
        Shape ``(nv,)`` [km/h].
    points : tuple of str
        Point labels.
    x_m, y_m : numpy.ndarray
        Each point's position from the rear end and lateral offset [m].
    direction : {"x", "y", "z"}
    channels : tuple of str
        The channels summed.
    values : numpy.ndarray
        Shape ``(nf, nv, npts)``: the PSD [(m/s^2)^2/(rad/s)], ``convention``.
    engine : str
        ``"split"`` or ``"batched"``.
    unit : str
    convention : str
    """

    frequency_hz: np.ndarray
    speeds_kmh: np.ndarray
    points: tuple
    x_m: np.ndarray
    y_m: np.ndarray
    direction: str
    channels: tuple
    values: np.ndarray
    engine: str = "split"
    unit: str = "(m/s^2)^2/(rad/s)"
    convention: str = PSD_CONVENTION

    def at(self, speed_kmh, point=0) -> FrequencyResponse:
        """The PSD at one of the speeds and points as a :class:`~railride.frequency.response.FrequencyResponse`.

        Parameters
        ----------
        speed_kmh : float
            One of ``speeds_kmh`` [km/h].
        point : int
            Index in ``points``.
        """
        k = np.flatnonzero(np.isclose(self.speeds_kmh, float(speed_kmh), rtol=0, atol=1e-9))
        if k.size == 0:
            raise invalid("speed", speed_kmh, "km/h", "one of the sweep's speeds")
        return FrequencyResponse(self.frequency_hz, self.values[:, k[0], point], float(self.speeds_kmh[k[0]]),
                                 self.points[point], float(self.x_m[point]), "acceleration PSD", "none", self.unit,
                                 self.convention, self.direction, float(self.y_m[point]), "+".join(self.channels))


def floor_psd_sweep(vehicle, speeds_kmh, points=("M", "B1", "B2"), track="low", direction="y", frequency_hz=None,
                    gravity=True, engine="split", system=None) -> FloorSweep:
    """Floor-point acceleration PSDs for many speeds at once (module notes).

    The same PSD as :func:`floor_acceleration_psd` at every speed (equal to round-off). The split engine
    solves the speed-independent part once and each speed as a diagonal (module notes); ``"batched"``
    solves every speed on its own (:func:`lateral_receptance`).

    Parameters
    ----------
    vehicle : Vehicle
        With its lateral set (a vertical sweep on the centre line needs none).
    speeds_kmh : array_like
        Speeds [km/h].
    points : sequence of str
        Floor points (:func:`railride.model.points.resolve_floor_point`).
    track : str, spectrum or mapping
        The track per channel (:func:`channel_spectra`).
    direction : {"x", "y", "z"}
        As in :func:`floor_acceleration_psd`.
    frequency_hz : array_like, optional
        Frequencies [Hz]; default :func:`~railride.frequency.grid.frequency_grid`.
    gravity : bool
        Add ``g φ`` (direction y).
    engine : {"split", "batched"}
    system : LateralSystem, optional
        ``vehicle.lateral_system()`` if already built.

    Returns
    -------
    FloorSweep

    Examples
    --------
    >>> from railride.model.lateral_vehicle import PAPER_COACH
    >>> from railride.model.vehicle import Vehicle
    >>> sweep = floor_psd_sweep(Vehicle(lateral=PAPER_COACH), [80, 160], frequency_hz=[0.5, 1.0, 2.0])
    >>> sweep.values.shape, sweep.points
    ((3, 2, 3), ('M', 'B1', 'B2'))
    """
    v = as_vehicle(vehicle)
    _check("direction", direction, DIRECTIONS)
    _check("engine", engine, SWEEP_ENGINES)
    speeds = speeds_to_ms(speeds_kmh)
    f = _frequencies(frequency_hz)
    w = 2 * np.pi * f
    resolved = [resolve_floor_point(v, p) for p in points]
    lateral = direction == "y" or any(r[2] != 0.0 for r in resolved)
    if direction == "x":
        v = _lateral_vehicle(v)                    # the floor height is the lateral set's
    if lateral:
        v = _lateral_vehicle(v)
        s = v.lateral_system() if system is None else system
        rows = floor_rows(v, points, direction, gravity, system=s)
    else:                   # the vertical model alone, on the centre line: no lateral set needed
        rows = FloorRows(tuple(r[0] for r in resolved), np.array([r[1] for r in resolved]),
                         np.zeros(len(resolved)), direction, np.zeros((len(resolved), 0)),
                         np.zeros((len(resolved), 0)))
    needed = (LATERAL_CHANNELS if lateral else ()) + (("level",) if direction in ("x", "z") else ())
    autos, cross = channel_spectra(track, needed)
    out = np.zeros((f.size, speeds.size, len(rows.points)))
    names = []
    if direction in ("x", "z"):
        if "level" not in autos:
            raise invalid("track", repr(track) if isinstance(track, str) else "the track given", "",
                          f"a track with a level channel for a {_WORD[direction]} acceleration")
        vert = _longitudinal_response(v, f, points) if direction == "x" else \
            wheelset_response(v, f, tuple(_base(p) for p in points))
        g = np.stack([autos["level"].temporal_psd(w, sp) for sp in speeds], axis=1)
        out += vert.power(speeds) * g[:, :, None]
        names.append("level")
    if lateral:
        chans = tuple(c for c in LATERAL_CHANNELS if c in autos)
        names += list(chans)
        if engine == "batched":
            cw = rows.at(f)
            for k, sp in enumerate(speeds):
                r = lateral_receptance(s, sp * 3.6, f)
                h = {c: np.einsum("fpi,fi->fp", cw, r.channel(c)) for c in chans}
                out[:, k] += _channel_psd(h, autos, cross, w, sp)
        else:
            out += _split_psd(s, _split_factors(s, rows, f, chans), speeds, autos, cross)
    return FloorSweep(f, speeds * 3.6, rows.points, rows.x_m, rows.y_m, direction, tuple(names), out, engine)


@dataclass(frozen=True, eq=False)
class _SplitFactors:
    """The split engine's speed-free part on a grid (module notes), frequency axis first: what
    :func:`_split_psd` needs per frequency, so a grid nested in another takes its rows (:meth:`take`)."""

    f: np.ndarray           # (nf,) [Hz]
    lam: np.ndarray         # (nf, p) eigenvalues of G W
    LtT: np.ndarray         # (nf, p, npts)
    Mm: np.ndarray          # (nf, 2 nw, nch q): the phasors' and τ-phasors' rows of the outputs and T⁻¹ a
    bad: np.ndarray         # (nf,) bool: ill-conditioned T, solved directly
    cw: np.ndarray          # (nf, npts, n) the floor rows
    chans: tuple
    npts: int

    def take(self, index):
        """The factors at ``f[index]``."""
        return _SplitFactors(self.f[index], self.lam[index], self.LtT[index], self.Mm[index], self.bad[index],
                             self.cw[index], self.chans, self.npts)


def _split_factors(s, rows, f, chans):
    """The speed-free part of the split engine on ``f`` (module notes): ``Z0⁻¹``, the eigen-decomposition of
    ``G W`` and the rows the phasors multiply."""
    w = 2 * np.pi * f
    nf, n, npts = f.size, s.n_dof, rows.c2.shape[0]
    Cc, Dc = s.C_creep, s.input_creep_damping
    P = np.flatnonzero(np.any(Cc != 0.0, axis=0) | np.any(Cc != 0.0, axis=1) | np.any(Dc != 0.0, axis=1))
    p = P.size
    Z0, F0 = _speed_free(s, w)
    S = np.zeros((n, p))
    S[P, np.arange(p)] = 1.0
    Y = np.linalg.solve(Z0, np.concatenate([np.broadcast_to(S, (nf, n, p)), F0], axis=2))
    YS, YF = Y[:, :, :p], Y[:, :, p:]
    Wc, Dw = Cc[np.ix_(P, P)], Dc[P]
    G = YS[:, P, :]
    cw = rows.at(f)                                                   # (nf, npts, n)
    Ly = cw @ YS
    A0, A1 = cw @ YF, Ly @ Dw                                         # c q̂0 = (A0 + τ A1) u
    lam, T = np.linalg.eig(G @ Wc)
    Ti = np.linalg.inv(T)
    bad = np.linalg.norm(T, 1, axis=(1, 2)) * np.linalg.norm(Ti, 1, axis=(1, 2)) > MAX_EIGEN_CONDITION
    bad |= ~np.all(np.isfinite(lam), axis=1)
    if np.any(bad):     # solved directly in _split_psd; keep the well-conditioned ones' arrays finite
        T[bad], Ti[bad], lam[bad] = np.eye(p), np.eye(p), 0.0
    LtT = np.swapaxes(Ly @ Wc @ T, 1, 2)                              # (nf, p, npts)
    R0, R1 = Ti @ YF[:, P, :], Ti @ (G @ Dw)                          # T⁻¹ a = (R0 + τ R1) u
    blocks = []
    for c in chans:
        cols = np.arange(0 if c == "alignment" else 1, s.n_inputs, 2)
        scale = np.ones(cols.size) if c == "alignment" else 1.0 / (2.0 * s.input_half_distances)
        top = np.concatenate([A0[:, :, cols], R0[:, :, cols]], axis=1) * scale
        low = np.concatenate([A1[:, :, cols], R1[:, :, cols]], axis=1) * scale
        blocks.append(np.concatenate([top, low], axis=2))              # (nf, q, 2 nw): (e, τ e)
    Mm = np.ascontiguousarray(np.swapaxes(np.concatenate(blocks, axis=1), 1, 2))   # (nf, 2 nw, nch q)
    return _SplitFactors(f, lam, LtT, Mm, bad, cw, tuple(chans), npts)


def _split_psd(s, factors, speeds, autos, cross):
    """The split engine (module notes): the PSD of the lateral channels at every speed, shape ``(nf, nv, npts)``,
    from the speed-free :func:`_split_factors` and a diagonal per speed."""
    f, lam, LtT, Mm, bad, chans, npts = (factors.f, factors.lam, factors.LtT, factors.Mm, factors.bad,
                                         factors.chans, factors.npts)
    w = 2 * np.pi * f
    nf, p = f.size, lam.shape[1]
    q = npts + p
    nw, nch = s.input_positions.size, len(chans)
    # a pair of wheelsets at ±x shares one exponential: e(-x) = conj(e(x))
    x = s.input_positions
    dist = np.unique(np.abs(x))
    which, negative = np.searchsorted(dist, np.abs(x)), x < 0
    out = np.empty((nf, speeds.size, npts))
    for k0 in range(0, speeds.size, _SPEED_CHUNK):
        v = speeds[k0:k0 + _SPEED_CHUNK]
        tau = 1j * w[:, None] / v[None, :]                             # (nf, nv)
        e = np.empty((nf, v.size, 2 * nw), dtype=complex)
        e[:, :, :nw] = _phasors(w, dist[None, :] / v[:, None])[:, :, which]
        e[:, :, :nw][:, :, negative] = np.conj(e[:, :, :nw][:, :, negative])
        np.multiply(e[:, :, :nw], tau[:, :, None], out=e[:, :, nw:])
        y = (e @ Mm).reshape(nf, v.size, nch, q)
        beta = y[..., npts:] * (tau[:, :, None] / (1.0 + tau[:, :, None] * lam[:, None, :]))[:, :, None, :]
        H = y[..., :npts] - (beta.reshape(nf, v.size * nch, p) @ LtT).reshape(nf, v.size, nch, npts)
        if np.any(bad):
            H[bad] = _direct(s, factors.cw[bad], w[bad], v, chans)
        h = {c: H[:, :, j, :] for j, c in enumerate(chans)}
        out[:, k0:k0 + v.size] = _channel_psd(h, autos, cross, w[:, None], v[None, :])
    return out


def _direct(s, cw, w, speeds, chans):
    """The outputs ``(nf, nv, nch, npts)`` at a few frequencies, every speed solved on its own."""
    out = np.empty((w.size, speeds.size, len(chans), cw.shape[1]), dtype=complex)
    for k, sp in enumerate(speeds):
        r = lateral_receptance(s, sp * 3.6, w / (2 * np.pi))
        for j, c in enumerate(chans):
            out[:, k, j, :] = np.einsum("fpi,fi->fp", cw, r.channel(c))
    return out

