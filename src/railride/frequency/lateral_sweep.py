"""The lateral plane's comfort indices over speed: lateral Sperling Wz, r.m.s., EN 12299 and ISO 2631-1 in three axes.

The sweep engine (:class:`railride.frequency.sweep.SweepEngine`) evaluates the indices of the lateral plane
(``direction`` ``"y"``, ``"x"`` or ``"xyz"`` in :data:`railride.comfort.indices.INDICES`, the keys
:data:`railride.comfort.indices.LATERAL`) through :func:`lateral_indices`, so that ``speed_sweep``,
``railride wz``, studies and ``optimize`` take them as they take the vertical ones. Per vehicle:

1. **The plans** (:func:`lateral_plans`, :func:`~railride.frequency.grid.segmented_plans`; docs/theory/grid-rules.md,
   "The lateral plane's plan"): the vertical plane's rules with the resonance rule only in windows around the
   sharp peaks, one plan per group of speeds sharing the ripple rule's base step. The poles are the lateral
   system's at every speed of the group (they move with speed: the creep damping falls as 1/V) and the
   vertical system's, since the three-axis indices integrate the vertical PSD on the same grid. A speed at
   which the lateral plane is not asymptotically stable (at or above the linear critical speed) is refused: a
   stationary response does not exist there.
2. The floor PSDs on each plan's grid: lateral ``a_y`` with the gravity term ``g φ`` of a floor-fixed accelerometer,
   vertical ``a_z`` (:func:`railride.frequency.lateral.floor_psd_sweep`, docs/theory/lateral-response.md) and
   longitudinal ``a_x`` from the sections' pitch and bending slope (:func:`longitudinal_psd`). What does not
   depend on the speed (the split engine's ``Z0⁻¹`` and eigen-decompositions, the vertical model's receptances)
   is solved once on the union of the groups' grids, which share most of their points (on the coach over
   20-250 km/h 1431 frequencies for plans of 1415 and 831), and each group takes its rows; the PSDs are then
   formed block by block of speeds (some 32 MB each, so a map of a carbody with lateral modes stays bounded).
   Off the centre line the vertical and longitudinal PSDs, which take the roll's and the yaw's shares, are
   :func:`~railride.frequency.lateral.floor_psd_sweep`'s per block.
3. The indices: ``wz_rq_y``, ``wz_rc_y`` with the lateral weightings (:func:`~railride.comfort.sperling.wz_kernel`,
   the Wz form of the sweep; docs/theory/lateral-comfort.md §1) over the Wz band, ``rms_y`` over the RMS band
   (paper eqs. 42-43), and the EN 12299 / ISO 2631-1 three-axis indices of
   :func:`railride.comfort.three_axis.three_axis_indices` (docs/theory/lateral-comfort.md §2-4; the linear
   model's longitudinal acceleration, §3, is small: on the coach a_XP95 is about a tenth of a_YP95).
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

import numpy as np

from .._validate import speeds_to_ms
from ..comfort.indices import LATERAL, require_allowed
from ..comfort.predicted import IntervalKernel
from ..comfort.sperling import sperling_rc_y, sperling_rq_y, wz_kernel
from ..comfort.three_axis import SEATED_TERMS, THREE_AXIS_INDICES, seated_comfort, three_axis_indices
from ..errors import ParameterError, invalid
from ..model.assembly import assemble
from ..model.matrices import state_space
from ..model.points import resolve_floor_point
from ..model.vehicle import as_vehicle
from .grid import segmented_plan, segmented_plans
from .lateral import (
    LATERAL_CHANNELS,
    _longitudinal_response,
    _split_factors,
    _split_psd,
    channel_spectra,
    floor_psd_sweep,
    floor_rows,
)
from .response import wheelset_response

__all__ = ["LATERAL_QUANTITIES", "lateral_plan", "lateral_plans", "lateral_indices", "vertical_indices_off_centre", "longitudinal_psd"]

LATERAL_QUANTITIES = LATERAL
"""The indices :func:`lateral_indices` evaluates: every index of the registry that needs the lateral plane."""

_WEIGHTINGS = {"wz_rq_y": sperling_rq_y, "wz_rc_y": sperling_rc_y}

_BLOCK_VALUES = 4_000_000
"""Frequency × speed × point values per block of PSDs (32 MB of float64 each)."""


@lru_cache(maxsize=4)
def _kernel(plan):
    """The interval kernel of a plan's grid, built once per plan (a study's sets share a plan)."""
    return IntervalKernel(plan.grid()[0])


def _lateral(vehicle, quantity):
    if as_vehicle(vehicle).lateral is None:
        needs = ("N_VA needs the lateral plane (the seat pan's y) and a seat" if quantity in SEATED_TERMS else
                 f"the lateral indices need it ({', '.join(LATERAL)})")
        raise invalid("index", repr(quantity), "", "a vertical index for this vehicle: it has no lateral set "
                      f"([lateral.*] sections; railride params --preset paper-lateral prints one); {needs}",
                      ParameterError)
    return vehicle.lateral_system()


def _poles(vehicle, system, v):
    """The lateral poles at each speed ``(nv, ns)`` and the vertical poles; one line for an unstable speed."""
    poles = np.linalg.eigvals(system.state_matrices(v))                    # (nv, ns), the speed axis first
    growth = poles.real.max(axis=1)
    bad = np.flatnonzero(growth >= 0.0)
    if bad.size:
        k = int(bad[0])
        lam = poles[k, int(np.argmax(poles[k].real))]
        from ..stability.analysis import critical_speed_below  # the stability tools on this refusal's path only

        crit = critical_speed_below(system, v[k] * 3.6).describe()
        raise invalid("speed", f"{v[k] * 3.6:g}", "km/h", f"a speed below the {crit}: "
                      f"the lateral plane is unstable there (an eigenvalue {lam.real:.3g}{lam.imag:+.3g}j rad/s, "
                      f"{abs(lam.imag) / (2 * np.pi):.3g} Hz; railride stability gives its root locus)",
                      ParameterError)
    return poles, np.linalg.eigvals(state_space(assemble(vehicle))[0])


def lateral_plan(vehicle, speeds_kmh, system=None):
    """The frequency plan of the lateral indices of one vehicle, one for all the speeds (module notes, step 1).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set.
    speeds_kmh : array_like
        Speeds [km/h].
    system : LateralSystem, optional
        ``vehicle.lateral_system()`` if already built.

    Returns
    -------
    SegmentedPlan

    Raises
    ------
    ParameterError
        A speed at which the lateral plane has an eigenvalue with a real part >= 0 (one line naming the speed
        and the least stable mode's frequency).

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> plan = lateral_plan(preset("paper-lateral"), [80.0, 160.0])
    >>> f, wz_slice, wz_w, rms_w = plan.grid()
    >>> float(f[0]), float(f[-1])
    (0.0, 80.0)
    """
    s = system if system is not None else _lateral(vehicle, LATERAL[0])
    v = speeds_to_ms(speeds_kmh)
    poles, vertical = _poles(vehicle, s, v)
    return segmented_plan(np.concatenate([poles.ravel(), vertical]), float(np.ptp(s.input_positions)), float(v.min()))


def lateral_plans(vehicle, speeds_kmh, system=None):
    """The plans of the lateral indices per group of speeds: ``[(SegmentedPlan, speed indices), …]`` (module notes,
    step 1; :func:`railride.frequency.grid.segmented_plans`): each group's plan takes its own speeds' ripple and
    lateral poles, and the vertical poles.

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set.
    speeds_kmh : array_like
        Speeds [km/h].
    system : LateralSystem, optional
        ``vehicle.lateral_system()`` if already built.

    Returns
    -------
    list of (SegmentedPlan, ndarray)

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> [idx.tolist() for _, idx in lateral_plans(preset("paper-lateral"), [20.0, 80.0, 160.0])]
    [[0], [1, 2]]
    """
    s = system if system is not None else _lateral(vehicle, LATERAL[0])
    v = speeds_to_ms(speeds_kmh)
    poles, vertical = _poles(vehicle, s, v)
    both = np.concatenate([poles, np.broadcast_to(vertical, (v.size, vertical.size))], axis=1)
    return segmented_plans(both, float(np.ptp(s.input_positions)), v)


def lateral_indices(vehicle, speeds_kmh, points, track="low", method="paper", quantities=LATERAL_QUANTITIES,
                    gravity=True, plan=None, seat=None):
    """The lateral plane's indices at floor points over speed (module notes), and N_VA with a seat.

    Many points of the centre line (a comfort map's positions) on a carbody without lateral FE modes take the
    lateral PSD from three points: a rigid carbody's floor acceleration is affine in x in each channel,
    ``a_y(x) = a_0 + x a_1``, so its PSD is a quadratic in x, exactly given by its values at the rear end, the
    centre and the front end (Lagrange interpolation, docs/theory/lateral-comfort.md §6). The indices are then
    formed block by block of speeds (bounded memory).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set.
    speeds_kmh : array_like
        Speeds [km/h], below the linear critical speed.
    points : sequence of str
        Floor points (``"M"``, ``"B1"``, ``"B2"``, ``"x=METRES"``; :func:`railride.model.points.resolve_floor_point`).
    track : str, spectrum or mapping
        The track per channel (:func:`railride.frequency.lateral.channel_spectra`): its level, alignment and
        cross-level (the default ``"low"`` takes ``erri-high``'s lateral channels).
    method : {"paper", "rms"}
        The Wz form (docs/theory/wz-forms.md).
    quantities : sequence of str
        Any of :data:`LATERAL_QUANTITIES` and, with ``seat``, of
        :data:`railride.comfort.three_axis.SEATED_TERMS` (``nva`` and its four percentiles).
    gravity : bool
        Whether the lateral acceleration includes ``g φ`` (a floor-fixed accelerometer's reading).
    plan : FrequencyPlan, optional
        :func:`lateral_plan` of this vehicle and these speeds, if already made.
    seat : SeatTransmissibility, optional
        A seat standing on the floor at every point (:class:`railride.comfort.seat.SeatTransmissibility`):
        its pan and backrest PSDs are ``|T|²`` times the floor's, in the same block loop as the floor's
        indices (:func:`railride.comfort.three_axis.seated_comfort`, docs/theory/lateral-comfort.md §5).

    Returns
    -------
    values : dict of str to ndarray
        Each of shape ``(nv, npts)``, units in :data:`railride.comfort.indices.INDICES`.
    n_frequencies : int
        The plan's number of frequencies.

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> values, nf = lateral_indices(preset("paper-lateral"), [160.0], ["M"], quantities=("wz_rq_y", "nmv"))
    >>> sorted(values), values["wz_rq_y"].shape
    (['nmv', 'wz_rq_y'], (1, 1))
    """
    names = tuple(str(q).lower() for q in quantities)
    for q in names:
        require_allowed(q, LATERAL_QUANTITIES + (SEATED_TERMS if seat is not None else ()), seated=SEATED_TERMS)
    if not names:
        return {}, 0
    system = _lateral(vehicle, names[0])
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    groups = [(plan, np.arange(speeds.size))] if plan is not None else lateral_plans(vehicle, speeds, system)
    three = tuple(q for q in names if q in THREE_AXIS_INDICES)
    seated = tuple(q for q in names if q in SEATED_TERMS and q not in LATERAL_QUANTITIES)
    out = {q: np.empty((speeds.size, len(points))) for q in names}
    grids = [group.grid() for group, _ in groups]
    shared = _SpeedFree(vehicle, system, points, track, _union([g[0] for g in grids]), gravity, bool(three or seated))
    for (group, idx), (f, sl, wz_w, rms_w) in zip(groups, grids):
        for block, gy, gz, gx in _floor_psds(shared, speeds[idx], f):
            rows = idx[block]
            for q in names:
                if q in _WEIGHTINGS:
                    out[q][rows] = wz_kernel(_WEIGHTINGS[q](f[sl]), method, psd=1e4 * gy[sl], weights=wz_w)
                elif q == "rms_y":
                    out[q][rows] = np.sqrt(2.0 * np.tensordot(rms_w, gy, axes=(0, 0)))
            if three:
                for q, v in three_axis_indices(f, gx, gy, gz, rms_w, three, kernel=_kernel(group)).items():
                    out[q][rows] = v
            if seated:
                for q, v in seated_comfort(f, gx, gy, gz, seat, rms_w, seated, kernel=_kernel(group)).items():
                    out[q][rows] = v
    return out, max(group.n_frequencies for group, _ in groups)


def _union(grids):
    """The sorted union of the groups' grids [Hz] (their shared lattice points are equal numbers:
    :meth:`railride.frequency.grid.SegmentedPlan.grid`)."""
    return np.unique(np.concatenate(grids))


class _SpeedFree:
    """What the floor PSDs of :func:`lateral_indices` share between the groups of speeds (module notes, step 2):
    the lateral split engine's speed-free part (:func:`railride.frequency.lateral._split_factors`) and the
    vertical model's receptances, solved once on the union of the groups' grids; a group takes its rows
    (each grid is a subset of the union: the groups' plans share most of their frequencies).

    Parameters
    ----------
    vehicle : Vehicle
    system : LateralSystem
    points : sequence of str
    track : str, spectrum or mapping
    f : ndarray
        The union of the grids [Hz], sorted.
    gravity : bool
    vertical : bool
        Whether the vertical and longitudinal PSDs are needed too.
    """

    def __init__(self, vehicle, system, points, track, f, gravity, vertical):
        resolved = [resolve_floor_point(vehicle, p) for p in points]
        self.centre = all(r[2] == 0.0 for r in resolved)
        self.many = len(points) > 3 and self.centre and not any(c.startswith("carbody.mode")
                                                                   for c in system.coordinates)
        self.vehicle, self.system, self.points, self.track, self.f = vehicle, system, tuple(points), track, f
        self.gravity, self.vertical = gravity, vertical
        self.x = np.array([r[1] for r in resolved])
        lc = vehicle.parameters.carbody_length
        self.nodes = np.array([0.0, lc / 2, lc])
        rows_at = [f"x={float(x)!r}" for x in self.nodes] if self.many else list(points)
        self.autos, self.cross = channel_spectra(track, LATERAL_CHANNELS)
        chans = tuple(c for c in LATERAL_CHANNELS if c in self.autos)
        self.factors = _split_factors(system, floor_rows(vehicle, rows_at, "y", gravity, system=system), f, chans)
        self.level = self.vert = self.along = None
        if vertical:
            self.level = channel_spectra(track, ("level",))[0]["level"]
            if self.centre:     # one solve of the vertical model for a_z and a_x (its rows and its slope rows)
                self.vert = wheelset_response(vehicle, f, tuple(r[0] for r in resolved))
                self.along = _longitudinal_response(vehicle, f, points, self.vert.displacement)

    def on(self, f):
        """``(split factors, vertical response, longitudinal response)`` at the frequencies ``f`` of the union."""
        k = np.searchsorted(self.f, f)                                  # f is one of the grids of the union

        def take(r):
            return None if r is None else dataclasses.replace(
                r, frequency_hz=f, acceleration=r.acceleration[k],
                displacement=None if r.displacement is None else r.displacement[k])

        return self.factors.take(k), take(self.vert), take(self.along)


def _floor_psds(shared, speeds, f):
    """``(speed slice, G_y, G_z, G_x)`` blocks on the grid ``f`` (G_z and G_x None unless ``shared.vertical``),
    each PSD of shape ``(nf, nb, npts)`` [(m/s²)²/(rad/s)]."""
    factors, vert, along = shared.on(f)
    system, vehicle, points, track = shared.system, shared.vehicle, shared.points, shared.track
    w = 2 * np.pi * f
    v_all = speeds / 3.6
    step = max(1, _BLOCK_VALUES // (f.size * len(points)))
    if not shared.many:             # block by block of speeds: many points (a map of a carbody with lateral modes)
        for k in range(0, speeds.size, step):
            block = slice(k, min(k + step, speeds.size))
            v = v_all[block]
            gy = _split_psd(system, factors, v, shared.autos, shared.cross)
            gz = gx = None
            if shared.vertical:
                if shared.centre:
                    g = shared.level.temporal_psd(w[:, None], v[None, :])[:, :, None]
                    gz, gx = vert.power(v) * g, along.power(v) * g
                else:               # off the centre line: the roll's share in z, the yaw's in x
                    gz, gx = (floor_psd_sweep(vehicle, speeds[block], points, track, d, f, system=system).values
                              for d in ("z", "x"))
            yield block, gy, gz, gx
        return
    g3 = _split_psd(system, factors, v_all, shared.autos, shared.cross)
    lagrange = _lagrange(shared.nodes, shared.x)                                  # (npts, 3)
    for k in range(0, speeds.size, step):
        block = slice(k, min(k + step, speeds.size))
        gy = np.maximum(g3[:, block] @ lagrange.T, 0.0)          # round-off below a filtering zero: not < 0
        gz = gx = None
        if shared.vertical:
            v = v_all[block]
            g = shared.level.temporal_psd(w[:, None], v[None, :])[:, :, None]
            gz, gx = vert.power(v) * g, along.power(v) * g
        yield block, gy, gz, gx


def longitudinal_psd(vehicle, speeds_kmh, points, track="low", frequency_hz=None):
    """The longitudinal floor acceleration PSD of the linear model at floor points [(m/s²)²/(rad/s)].

    Neither plane has a longitudinal coordinate; a floor point ``h`` above the carbody's centre of mass (the
    lateral set's floor height less its centre-of-mass height; negative below) moves longitudinally with the
    section's rotation, ``u_x = −h ∂w/∂x`` (plane sections of the carbody beam, the pitch and the bending slope
    of the vertical model), and a floor-fixed accelerometer tilted by that slope reads gravity as well:
    ``a_x = −h ∂ẅ/∂x + g ∂w/∂x``, i.e. ``(h ω² + g) ∂ŵ/∂x`` (docs/theory/lateral-comfort.md §3). The level drives
    it; the slope rows are the vertical model's rows differenced over ±1 mm (exact for the rigid pitch, second
    order for the mode shapes). At a point off the centre line (``,y=``) the yaw adds ``−y ψ̈``, driven by
    alignment and cross-level, independent of the level: the PSDs add
    (:func:`railride.frequency.lateral.floor_psd_sweep`, direction ``"x"``).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set (for the floor height).
    speeds_kmh : array_like
        Speeds [km/h].
    points : sequence of str
        Floor points (``"M"``, ``"B1"``, ``"x=METRES"``, each optionally with ``,y=METRES``).
    track : str, spectrum or mapping
        The track per channel (:func:`railride.frequency.lateral.channel_spectra`): the level and, off the
        centre line, alignment and cross-level.
    frequency_hz : array_like, optional
        Frequencies [Hz]; default :func:`~railride.frequency.grid.frequency_grid`.

    Returns
    -------
    ndarray, shape (nf, nv, npts)

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> g = longitudinal_psd(preset("paper-lateral"), [160.0], ["M", "M,y=1.2"], frequency_hz=[0.0, 1.0])
    >>> g.shape, bool(g[1, 0, 0] > 0), bool(g[1, 0, 1] > g[1, 0, 0])
    ((2, 1, 2), True, True)
    """
    return floor_psd_sweep(vehicle, speeds_kmh, points, track, "x", frequency_hz).values


def _lagrange(nodes, x):
    """Weights ``L[i, j]`` of the quadratic through ``nodes`` at ``x[i]``: ``p(x_i) = Σ_j L_ij p(nodes_j)``."""
    out = np.ones((x.size, nodes.size))
    for j, xj in enumerate(nodes):
        for m, xm in enumerate(nodes):
            if m != j:
                out[:, j] *= (x - xm) / (xj - xm)
    return out


def vertical_indices_off_centre(vehicle, speeds_kmh, points, track="low", method="paper", quantities=("wz_rq",),
                                plan=None):
    """The vertical plane's indices at floor points off the centre line (``"B1,y=1.2"``), roll included.

    A floor point at ``y ≠ 0`` moves vertically by the vertical model's ``z(x)`` and the carbody's roll ``y φ``
    (docs/theory/lateral-response.md §4); the level drives the first, alignment and cross-level the second
    (independent channels). Its PSD (:func:`railride.frequency.lateral.floor_psd_sweep`, direction z) is integrated
    on the lateral plan (:func:`lateral_plan`) by the vertical indices' own formulas: Wz (paper eqs. 47-48 or the
    rms form), the RMS (paper eqs. 42-43) and the EN 12299 / ISO 2631-1 vertical indices
    (:func:`railride.comfort.predicted.predicted_indices`).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set.
    speeds_kmh : array_like
        Speeds [km/h], below the linear critical speed.
    points : sequence of str
        Floor points, ``"M,y=1.2"``, ``"x=5,y=-1"`` ... (:func:`railride.model.points.resolve_floor_point`).
    track : str, spectrum or mapping
        The track per channel (level, alignment, cross-level).
    method : {"paper", "rms"}
        The Wz form.
    quantities : sequence of str
        Any of ``wz_rq``, ``wz_rc``, ``rms`` and :data:`railride.comfort.predicted.INDICES`.
    plan : FrequencyPlan, optional
        :func:`lateral_plan` of this vehicle and these speeds.

    Returns
    -------
    dict of str to ndarray
        Each of shape ``(nv, npts)``.

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> v = vertical_indices_off_centre(preset("paper-lateral"), [160.0], ["M,y=1.2", "M,y=-1.2"], quantities=["rms"])
    >>> bool(v["rms"][0, 0] == v["rms"][0, 1])
    True
    """
    from ..comfort.predicted import INDICES as PREDICTED
    from ..comfort.predicted import predicted_indices
    from ..comfort.sperling import sperling_rc, sperling_rq

    names = tuple(str(q).lower() for q in quantities)
    allowed = ("wz_rq", "wz_rc", "rms") + PREDICTED
    for q in names:
        if q not in allowed:
            raise invalid("index", repr(q), "", ", ".join(allowed))
    system = _lateral(vehicle, "a vertical index off the centre line")
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    plan = plan if plan is not None else lateral_plan(vehicle, speeds, system)
    f, sl, wz_w, rms_w = plan.grid()
    gz = floor_psd_sweep(vehicle, speeds, points, track, "z", f).values                # (nf, nv, npts)
    out = {}
    weights = {"wz_rq": sperling_rq, "wz_rc": sperling_rc}
    for q in names:
        if q in weights:
            out[q] = wz_kernel(weights[q](f[sl]), method, psd=1e4 * gz[sl], weights=wz_w)
        elif q == "rms":
            out[q] = np.sqrt(2.0 * np.tensordot(rms_w, gz, axes=(0, 0)))
    std = tuple(q for q in names if q in PREDICTED)
    if std:
        out.update(predicted_indices(f, gz, rms_w, std, kernel=_kernel(plan)))
    return out
