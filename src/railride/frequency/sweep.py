"""Speed sweeps: Wz and RMS at carbody points over a range of speeds.

:func:`speed_sweep` and the study's per-parameter-set :class:`SweepEngine` are one
code path: the solver of :mod:`railride.frequency.solvers` gives the per-wheelset
receptances once per vehicle on the grid plan of :mod:`railride.frequency.grid`;
each speed then costs only the phase products ``e_j = exp(iω d_j/V)`` (docs/theory/model.md §4),
the track PSD (§5) and the integrals, written once in ``SweepEngine.evaluate`` (the paper
reproduction integrates its PSD maps, on their uniform grid, with
:func:`indices_from_psd`, i.e. :func:`railride.comfort.sperling.wz_from_psd`: the same
formulas on spectra it has already formed):

- Wz, paper eqs. 47–48 (docs/theory/model.md §7): ``[(1/π) ∫ Ga^{3/2} B³ dω]^{1/10}`` (``method="paper"``)
  or ``[(1/π) ∫ Ga B² dω]^{0.15}`` (``"rms"``), Ga in (cm/s²)²/(rad/s), over 0.5–30 Hz;
- RMS, paper eqs. 42–43: ``sqrt((1/π) ∫ Ga dω)`` over 0–80 Hz,

with ``(1/π) ∫ … dω = 2 ∫ … df`` and the plan's quadrature weights.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .._validate import speeds_to_ms, validate_speeds
from ..caching import BoundedCache
from ..comfort.indices import LATERAL as LATERAL_QUANTITIES
from ..comfort.indices import SEATED, WZ_FORMS, comfort_index, require_allowed
from ..comfort.predicted import (
    INDICES,
    IntervalKernel,
    predicted_indices,
)
from ..comfort.sperling import (
    SPECTRAL_WZ_METHODS,
    WZ_BAND_HZ,
    WZ_EXPONENTS,
    band_weights,
    sperling_rc,
    sperling_rq,
    wz_from_psd,
)
from ..errors import ParameterError, invalid
from ..model.assembly import assemble
from ..model.points import carbody_rows, resolve_floor_point, resolve_point
from ..track import track_spectrum
from .grid import _plans, _sizes
from .response import _phasors, rms_acceleration
from .solvers import SOLVERS, make_solver

__all__ = ["QUANTITIES", "ALL_QUANTITIES", "ENGINE_VERSION", "RATING_COLUMNS", "SpeedSweep", "SweepEngine",
           "speed_sweep", "psd_map", "indices_from_psd", "sweep_wheelset_response", "refuse_undamped"]

QUANTITIES = ("wz_rq", "wz_rc", "rms")
"""Quantities an engine evaluates: Sperling Wz (ride quality, ride comfort) and the unweighted RMS."""

ALL_QUANTITIES = QUANTITIES + INDICES + LATERAL_QUANTITIES
"""Every quantity an engine can evaluate: :data:`QUANTITIES` (the default), the EN 12299 /
ISO 2631-1 vertical indices of :mod:`railride.comfort.predicted` (``wb_rms``, ``cc_z``,
``a_zp95``, ``nmv_z``, ``a_w``), integrated on the same plan as the RMS, and the indices of the lateral
plane (:data:`railride.frequency.lateral_sweep.LATERAL_QUANTITIES`: lateral Wz and r.m.s., the three-axis
EN 12299 and ISO 2631-1 indices), for a vehicle with a lateral set. Their names, units and
columns are those of the index registry, :data:`railride.comfort.indices.INDICES`."""

ENGINE_VERSION = "plan-3"
"""Changes whenever the sweep's numbers could change; part of a study's hash."""

_BLOCK_VALUES = 4_000_000  # frequency × speed × point values per block (32 MB of float64)


def psd_map(response, speeds_kmh, track="low"):
    """Unweighted acceleration PSD over frequency × speed (docs/theory/model.md §5).

    Parameters
    ----------
    response : WheelsetResponse
    speeds_kmh : array_like, shape (nv,)
        Speeds [km/h].
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.

    Returns
    -------
    ndarray, shape (nf, nv, npts)
        ``Ga`` [(m/s²)²/(rad/s)].
    """
    v = speeds_to_ms(speeds_kmh)
    spec = track_spectrum(track)
    w = 2 * np.pi * response.frequency_hz
    return response.power(v) * spec.temporal_psd(w[:, None], v[None, :])[:, :, None]


def indices_from_psd(frequency_hz, psd, method="paper"):
    """Wz RQ, Wz RC and RMS of acceleration PSDs (docs/theory/model.md §5, §7).

    Parameters
    ----------
    frequency_hz : array_like, shape (nf,)
        Frequencies [Hz].
    psd : array_like, shape (nf, ...)
        Unweighted ``Ga`` [(m/s²)²/(rad/s)], e.g. a :func:`psd_map`.
    method : {"paper", "rms"}

    Returns
    -------
    (wz_rq, wz_rc, rms) : three ndarrays of shape ``psd.shape[1:]``
    """
    return (wz_from_psd(frequency_hz, psd, "rq", method), wz_from_psd(frequency_hz, psd, "rc", method),
            rms_acceleration(frequency_hz, psd))


RATING_COLUMNS = {"wz_rq": "RQ rating", "wz_rc": "RC rating", "wz_rq_y": "RQ lateral rating",
                  "wz_rc_y": "RC lateral rating", "nmv": "N_MV rating", "nvd": "N_VD rating", "nva": "N_VA rating"}
"""The columns in which ``SpeedSweep.to_columns(ratings=True)`` rates Sperling's indices (vertical and lateral) and
the EN 12299 mean comfort indices N_MV, N_VD and N_VA on their scales."""


@dataclass(frozen=True)
class SpeedSweep:
    """Wz and RMS over speed at several carbody points.

    Attributes
    ----------
    speeds_kmh : ndarray, shape (nv,)
    points : tuple of str
    wz_rq, wz_rc : ndarray, shape (nv, npts)
        Sperling ride-quality and ride-comfort indices [-].
    rms : ndarray, shape (nv, npts)
        Unweighted RMS acceleration over the whole grid [m/s²].
    method : str
    track : str
    bending_frequency_hz : float
    extra : dict
        How the values were computed: ``{"solver": "modal", "n_frequencies": 1234}``.
    indices : dict
        EN 12299 / ISO 2631-1 vertical indices evaluated (``speed_sweep(..., indices=...)``):
        name (``wb_rms``, ``cc_z``, ``a_zp95``, ``nmv_z``, ``a_w``) to an ndarray of shape
        (nv, npts), units in :data:`railride.comfort.indices.INDICES`; see
        :mod:`railride.comfort.predicted`.
    """

    speeds_kmh: np.ndarray
    points: tuple
    wz_rq: np.ndarray
    wz_rc: np.ndarray
    rms: np.ndarray
    method: str
    track: str
    bending_frequency_hz: float
    extra: dict = field(default_factory=dict)
    indices: dict = field(default_factory=dict)

    def values(self, index):
        """The values of one index (``wz_rq``, ``wz_rc``, ``rms`` or one of :attr:`indices`), shape (nv, npts).

        Parameters
        ----------
        index : str
            A key or column of the index registry (:func:`railride.comfort.indices.comfort_index`).
        """
        key = comfort_index(index).key
        named = {"wz_rq": self.wz_rq, "wz_rc": self.wz_rc, "rms": self.rms, **self.indices}
        if key not in named:
            raise invalid("index", repr(index), "", f"one of those computed: {', '.join(named)}")
        return named[key]

    def _shown(self, indices):
        computed = ["wz_rq", "wz_rc", "rms", *self.indices]
        return computed if indices is None else [comfort_index(q).key for q in indices]

    def to_dict(self, indices=None):
        """The ``railride wz --json`` schema: per point, each index under its column
        (:data:`railride.comfort.indices.INDICES`).

        Parameters
        ----------
        indices : list of str, optional
            The indices shown, in this order (default every one computed); when given, the document also
            names the Wz form (``method_description``) and describes each index (``indices``).
        """
        shown = self._shown(indices)
        out = {
            "speeds_kmh": [float(v) for v in self.speeds_kmh],
            "bending_frequency_hz": float(self.bending_frequency_hz),
            "track": self.track,
            "method": self.method,
            "points": {p: {comfort_index(q).column: self.values(q)[:, k].tolist() for q in shown}
                       for k, p in enumerate(self.points)},
        }
        if indices is not None:
            out["method_description"] = WZ_FORMS[self.method].text
            out["indices"] = {comfort_index(q).column: comfort_index(q).description for q in shown}
        if "lateral_channels" in self.extra and any(q in LATERAL_QUANTITIES for q in shown):
            out["lateral_channels"] = self.extra["lateral_channels"]
        return out

    def to_columns(self, indices=None, ratings=False):
        """The tidy table as columns (dict of str to ndarray): one row per speed and point, as
        :meth:`to_pandas`, without pandas.

        Parameters
        ----------
        indices : list of str, optional
            The indices given, in this order (default every one computed).
        ratings : bool
            Also rate Sperling's indices on their scales, in the columns of :data:`RATING_COLUMNS`
            (the table ``railride wz`` prints).
        """
        nv, npts = self.wz_rq.shape
        out = {
            "speed_kmh": np.repeat(self.speeds_kmh, npts),
            "point": np.tile(np.array(self.points, dtype=object), nv),
            **{comfort_index(q).column: self.values(q).ravel() for q in self._shown(indices)},
        }
        for q in self._shown(indices) if ratings else ():
            if q in RATING_COLUMNS:
                out[RATING_COLUMNS[q]] = [comfort_index(q).rate(v) for v in out[comfort_index(q).column]]
        return out

    def summary_lines(self, indices=None, reading="railride"):
        """The lines ``railride wz`` prints above its table: the Wz form, the track and its reading, the bending
        frequency; with predicted or lateral indices among ``indices``, what each one is.

        Parameters
        ----------
        indices : list of str, optional
            The indices shown (default every one computed).
        reading : str
            How the track's formula is read (the spectrum's ``reading``: ``"paper"``, ``"one-sided"`` …).

        Returns
        -------
        list of str
        """
        rms = comfort_index("rms")
        lines = [f"Sperling Wz, {WZ_FORMS[self.method].text}; track {self.track} ({reading} reading), bending "
                 f"{self.bending_frequency_hz:.3g} Hz; {rms.column} = unweighted RMS [{rms.unit}]"]
        predicted = [comfort_index(q) for q in self._shown(indices) if q in INDICES]
        lateral = [comfort_index(q) for q in self._shown(indices) if q in LATERAL_QUANTITIES]
        if predicted:
            head = "EN 12299 / ISO 2631-1, vertical: " if lateral else \
                "EN 12299 / ISO 2631-1, vertical (the lateral indices need a lateral set and a track's alignment " \
                "and cross-level): "
            lines.append(head + "; ".join(f"{i.column} = {i.description}" for i in predicted))
        if lateral:
            channels = self.extra.get("lateral_channels", "the track's alignment and cross-level")
            lines.append(f"lateral plane (floor accelerations, g*phi included; {channels}): "
                         + "; ".join(f"{i.column} = {i.description}" for i in lateral))
        return lines

    def to_pandas(self):
        """Tidy :class:`pandas.DataFrame`: one row per speed and point."""
        import pandas as pd

        return pd.DataFrame(self.to_columns())

    def plot(self, ax=None, points=None):
        """Plot Wz RQ and RC against speed; returns the axes.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on; a new figure if None.
        points : sequence of str, optional
            Points to draw; all by default.
        """
        from .plots import wz_plot

        return wz_plot(self, ax=ax, points=points)


def sweep_wheelset_response(response, speeds_kmh, track="low", method="paper"):
    """Wz RQ, Wz RC and RMS on every point of a precomputed response's grid.

    The integration of :class:`SweepEngine` (one code: ``_quadrature``, ``_integrate``) with
    the trapezoidal weights of :func:`railride.comfort.sperling.band_weights` on
    ``response.frequency_hz``, as ``SweepEngine.evaluate(..., frequency_hz=f)`` does.

    Parameters
    ----------
    response : WheelsetResponse
    speeds_kmh : array_like
        Speeds [km/h].
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}

    Returns
    -------
    (wz_rq, wz_rc, rms) : three ndarrays of shape (nv, npts)

    Raises
    ------
    ParameterError
        If the vehicle gives non-finite results (parameters of extreme magnitude).

    Examples
    --------
    >>> from railride import PAPER_VEHICLE, frequency_grid, wheelset_response
    >>> r = wheelset_response(PAPER_VEHICLE, frequency_grid(0, 80, 0.025), ("M",))
    >>> rq, rc, rms = sweep_wheelset_response(r, [160.0])
    >>> bool(abs(rq[0, 0] / speed_sweep(PAPER_VEHICLE, [160.0], ["M"]).wz_rq[0, 0] - 1) < 1e-3)
    True
    """
    if str(method).lower() not in SPECTRAL_WZ_METHODS:
        raise invalid("method", repr(method), "", "'paper' or 'rms'")
    method = str(method).lower()
    speeds = validate_speeds(speeds_kmh)
    f = response.frequency_hz
    npts = len(response.points)
    wz, rms = _quadrature(f, slice(0, f.size), band_weights(f, WZ_BAND_HZ), band_weights(f, (f[0], f[-1])),
                          method, ("wz_rq", "wz_rc"), True)
    out = np.empty((speeds.size, npts, 3))
    block = max(1, _BLOCK_VALUES // (f.size * npts))
    for i in range(0, speeds.size, block):
        power = 1e4 * np.moveaxis(psd_map(response, speeds[i:i + block], track), 2, 1)    # 1e4 Ga, (nf, npts, nv)
        out[i:i + block] = _integrate(power, slice(0, f.size), wz, rms, method)
    values = tuple(out[..., k] for k in range(3))
    _require_finite(values)
    return values


def _has_y(point):
    return isinstance(point, str) and ",y=" in point.replace(" ", "").lower()


def _off_centre(params, points):
    """The carbody points under the given ones (``"B1,y=1.2"`` → ``"B1"``) and the indices of those off the
    centre line (``y ≠ 0``: their vertical indices take the roll's part, :func:`vertical_indices_off_centre`)."""
    base, off = [], []
    for k, p in enumerate(points):
        if _has_y(p):
            _, _, y = resolve_floor_point(params, p)
            base.append(p.split(",")[0].strip())
            if y != 0.0:
                off.append(k)
        else:
            base.append(p)
    return base, off


def _require_finite(values):
    for name, v in zip((comfort_index(q).label for q in QUANTITIES), values):
        if not np.all(np.isfinite(v)):
            raise ParameterError(f"the vehicle gives a non-finite {name}: a parameter of extreme magnitude makes the "
                                 "15x15 system singular to working precision; check stiffnesses and masses")


def refuse_undamped(system, fmax_hz):
    """Raise if a mode up to ``fmax_hz`` has no damping.

    An undamped resonance makes ``∫|Ha|²G dω`` diverge: Wz and RMS do not exist.

    Parameters
    ----------
    system : SystemMatrices
    fmax_hz : float
        Highest frequency of the integrals [Hz].

    Raises
    ------
    ParameterError
        Naming the lowest undamped mode's frequency.
    """
    from ..model.modes import state_poles

    _refuse_undamped_poles(state_poles(system)[0], fmax_hz)


def _refuse_undamped_poles(poles, fmax_hz):
    f = np.abs(poles) / (2 * np.pi)
    bad = (f <= fmax_hz) & (-poles.real <= 1e-9 * np.abs(poles)) & (poles.imag > 0)
    if bad.any():
        raise ParameterError(f"Wz and RMS diverge: the mode at {f[bad].min():.4g} Hz has no damping; "
                             "allowed is a vehicle whose every mode is damped (use damped=True / nonzero dampers)")


_SYMMETRIC_PAIRS = np.array([[1.0, 0, 1, 0], [0, 1, 0, 1], [0, 1, 0, -1], [1, 0, -1, 0]])
"""``S`` with ``Σ_j h_j e_j = Σ_k c_k b_k``, ``c = (h S)·[1, 1, −i, −i]`` and the real basis
``b = [cos t1, cos t2, −sin t1, −sin t2]``, for ``e_j = exp(iω d_j/V)``, ``d = [d1, d2, −d2, −d1]``,
``t_k = ω d_k / V``: the columns of ``h S`` are ``h1 + h4``, ``h2 + h3``, ``h1 − h4``, ``h2 − h3``."""

_TABLE_VALUES = 500_000
"""Largest speed table [frequency × speed values] of one block, and of the speed tables
:class:`SweepEngine` caches (eight grids at most, about 30 MB each); the tables of more
speeds (thousands) are rebuilt per set in blocks, so the cost stays linear in speeds."""


def _check_common(speeds_kmh, points, track, method, quantities, solver, seat=None):
    speeds = validate_speeds(speeds_kmh)
    if str(method).lower() not in SPECTRAL_WZ_METHODS:
        raise invalid("method", repr(method), "", "'paper' or 'rms'")
    qs = tuple(str(q).lower() for q in quantities)
    if not qs:
        raise invalid("quantities", "[]", "", f"one or more of {', '.join(ALL_QUANTITIES)}")
    for q in qs:
        require_allowed(q, ALL_QUANTITIES + (SEATED if seat is not None else ()), "quantity")
    pts = tuple(points)
    if not pts:
        raise invalid("points", "[]", "", "one or more of M, B1, B2, x=METRES")
    if str(solver).lower() not in SOLVERS:
        raise invalid("engine", repr(solver), "", "'auto', 'batched' or 'modal'")
    return speeds, pts, track_spectrum(track), str(method).lower(), qs, str(solver).lower()


_ROTATE = np.array([False, False, True, True])
"""The columns of :data:`_SYMMETRIC_PAIRS` whose factor in ``c`` is ``−i``."""


_SOLVE_VALUES = 2_000_000
"""Solver values [-] per block of frequencies of :func:`_coefficients`: about ``n²`` complex numbers per
frequency (the batched solve's ``Z(ω)``, n coordinates) or ``4 n`` (the modal sum), so a fine plan of a
vehicle with many bodies takes tens of MB at a time, not ``nf n²``."""


def _coefficients(solver, f):
    """Rows ``[Re c of every output, then −Im c]`` (nf, 2 n_out, 4) with ``Ha = Σ_k c_k b_k`` on the
    speed basis ``b`` of ``SweepEngine._table`` (see ``SweepEngine._evaluate``): the parts of
    ``conj(c)``, ``c = (h S)·[1, 1, −i, −i]``, straight from the solver, block by block of frequencies
    (:data:`_SOLVE_VALUES`; each frequency is solved on its own, so the blocks do not change a number)."""
    n = max(1, solver.poles.size // 2)
    block = max(256, _SOLVE_VALUES // (n * n))
    if f.size <= block:
        return solver.acceleration_parts(f, _SYMMETRIC_PAIRS, rotate=_ROTATE, conjugate=True).reshape(f.size, -1, 4)
    return np.concatenate([_coefficients(solver, f[i:i + block]) for i in range(0, f.size, block)])


def _nesting(fine, f):
    """Where the grid ``f`` sits in the grid ``fine``: a slice (every k-th point), an index array, or None."""
    pos = np.searchsorted(fine, f)
    if pos[-1] >= fine.size or not np.array_equal(fine[pos], f):
        return None
    step = pos[1] - pos[0] if pos.size > 1 else 1
    if step > 0 and np.array_equal(pos, pos[0] + step * np.arange(pos.size)):
        return slice(int(pos[0]), int(pos[-1]) + 1, int(step))
    pos.flags.writeable = False
    return pos


@lru_cache(maxsize=4)
def _plan_kernel(plan):
    """:class:`railride.comfort.predicted.IntervalKernel` of a plan's grid (cached: at most 4 × 32 MB)."""
    return IntervalKernel(_plan_grid(plan)[0])


@lru_cache(maxsize=64)
def _plan_grid(plan):
    """:meth:`FrequencyPlan.grid`, computed once per plan (read-only arrays)."""
    out = plan.grid()
    for a in out:
        if isinstance(a, np.ndarray):
            a.flags.writeable = False
    return out


def _quadrature(f, sl, wz_w, rms_w, method, wz_quantities, rms):
    """The integration weights of :func:`railride.comfort.sperling.wz_kernel` folded with the weightings, for
    one matrix product per block: ``(wz, rms)``, ``wz[q] = 2 w B^n`` (:data:`~railride.comfort.sperling.WZ_EXPONENTS`:
    ``B^3``, ``B^2`` for ``"rms"``) on ``f[sl]`` for each
    Wz quantity (or None), ``rms = 2e-4 w`` on ``f`` (or None); ``(1/π) ∫ … dω = 2 ∫ … df``, and ``1e-4``
    takes ``1e4 Ga`` [(cm/s²)²] back to (m/s²)² (docs/theory/model.md §7)."""
    n = WZ_EXPONENTS[method][0]
    weights = {"wz_rq": sperling_rq, "wz_rc": sperling_rc}
    wz = np.stack([2 * wz_w * weights[q](f[sl]) ** n for q in wz_quantities]) \
        if wz_quantities else None                                                   # (nq, nf_wz)
    return wz, (2e-4 * rms_w if rms else None)


def _integrate(power, sl, wz, rms, method):
    """Wz (paper eqs. 47–48 or the rms form) and RMS from ``power = 1e4 Ga`` [(cm/s²)²/(rad/s)], shape
    (nf, npts, nv), with the weights of :func:`_quadrature`: ``(nv, npts, nq)``, the Wz quantities first."""
    nf, npts, nv = power.shape
    nwz = 0 if wz is None else wz.shape[0]
    out = np.empty((nwz + (rms is not None), npts * nv))
    if nwz:
        z = power[sl]
        if method == "paper":                                  # (1e4 Ga)^{3/2}: |Ha|³ shared by RQ and RC
            integrand = np.sqrt(z)
            integrand *= z
        else:
            integrand = z
        np.matmul(wz, integrand.reshape(z.shape[0], -1), out=out[:nwz])              # (nq, npts·nv)
        np.power(out[:nwz], WZ_EXPONENTS[method][1], out=out[:nwz])
    if rms is not None:
        np.sqrt(rms @ power.reshape(nf, -1), out=out[nwz])
    return out.reshape(-1, npts, nv).transpose(2, 1, 0)


class SweepEngine:
    """Wz RQ, Wz RC and RMS over speed, one parameter set at a time.

    Built once for the speeds, points, track, Wz form and solver; ``evaluate``
    then costs one solver set-up and a few array operations per vehicle. The state is
    a cache of speed-only tables (track PSD times weightings and quadrature weights,
    the geometric phases) for the last few grids, so sets with similar poles (one grid)
    share them; a set's numbers never depend on the cache. Safe to share between threads.

    Parameters
    ----------
    speeds_kmh : array_like
        Speeds [km/h], each > 0.
    points : sequence of str
        ``"M"``, ``"B1"``, ``"B2"`` or ``"x=METRES"``.
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
        Wz form (docs/theory/model.md §7).
    quantities : sequence of str
        Any of :data:`ALL_QUANTITIES`, in the order of the output's last axis.
    solver : {"auto", "batched", "modal"}
        See :func:`railride.frequency.solvers.make_solver`.
    seat : SeatTransmissibility, optional
        A seat on the floor at every point: ``nva`` (EN 12299's seated N_VA) may then be among
        ``quantities``, evaluated with the lateral plane's indices
        (:func:`railride.frequency.lateral_sweep.lateral_indices`).

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> eng = SweepEngine([80.0, 160.0], ["M"])
    >>> values, n_freq = eng.evaluate(PAPER_VEHICLE)
    >>> values.shape
    (2, 1, 3)
    """

    def __init__(self, speeds_kmh, points=("M", "B1", "B2"), track="low", method="paper", quantities=QUANTITIES,
                 solver="auto", seat=None):
        self.speeds_kmh, self.points, self.track, self.method, self.quantities, self.solver = _check_common(
            speeds_kmh, points, track, method, quantities, solver, seat)
        self.seat = seat
        self._v = self.speeds_kmh / 3.6
        self._track_input = track                                         # the lateral plane takes every channel
        self._lat = tuple(q for q in self.quantities if q in LATERAL_QUANTITIES + SEATED)   # the lateral plane's
        self._std = tuple(q for q in self.quantities if q in INDICES)     # EN 12299 / ISO 2631-1 indices
        self._rms = "rms" in self.quantities or bool(self._std)           # the plan's RMS bands
        self._wz = tuple(q for q in self.quantities if q in ("wz_rq", "wz_rc"))
        computed = self._wz + (("rms",) if self._rms else ()) + self._std     # _integrate's output, then the indices
        self._vertical = bool(computed)
        computed += self._lat                                                 # then the lateral plane's
        self._order = [computed.index(q) for q in self.quantities]
        self._natural = self._order == list(range(len(self._order)))
        self._v_min = float(self._v.min())
        self._tables = BoundedCache(8)
        self._schedules = BoundedCache(64)

    def _grids(self, poles, positions, frequency_hz):
        """``[(key, f, wz_slice, wz_weights, rms_weights, segments, speed indices), …]``: the plan of
        each group of speeds (:func:`~railride.frequency.grid.frequency_plans`), or the grid given."""
        return [entry[0] for entry in self._schedule(poles, positions, frequency_hz)]

    def _schedule(self, poles, positions, frequency_hz):
        """``[(grid, nest, blocks), …]``: each grid of :meth:`_grids`, where it sits in the first (finest)
        grid (an index or slice into it, or None), and its blocks of speeds ``[(speed indices, table key)]``.
        A plan depends on the vehicle only through :func:`~railride.frequency.grid._sizes`: the schedule
        of each (sizes, wheelset positions) is built once and shared by every set that has them."""
        d1, d2 = float(positions[0]), float(positions[1])
        span = float(positions[0] - positions[-1])
        if frequency_hz is not None:
            f = np.asarray(frequency_hz, dtype=float)
            sl = slice(0, f.size)
            idx = np.arange(self._v.size)
            grid = (None, f, sl, band_weights(f, WZ_BAND_HZ), band_weights(f, (f[0], f[-1])), [sl], idx)
            return [(grid, None, self._blocks(None, f, idx, d1, d2))]
        sizes = _sizes(poles, span, self._v_min, self._rms)
        key = (sizes, d1, d2)
        schedule = self._schedules.get(key)
        if schedule is None:       # built outside a lock: two threads may both build it (equal results)
            schedule = []
            for plan, idx in _plans(sizes, span, self._v, self._rms):
                f, sl, wz_w, rms_w = _plan_grid(plan)
                segments = [sl] if not plan.low else [slice(0, plan.low), sl, slice(sl.stop, f.size)]
                idx.flags.writeable = False
                grid = (plan, f, sl, wz_w, rms_w, segments, idx)
                schedule.append((grid, _nesting(schedule[0][0][1], f) if schedule else None,
                                 self._blocks(plan, f, idx, d1, d2)))
            self._schedules.put(key, schedule)
        return schedule

    def _blocks(self, key, f, idx, d1, d2):
        block = max(1, _TABLE_VALUES // f.size)
        return [(idx[i:i + block], None if key is None else (key, d1, d2, idx[i:i + block].tobytes()))
                for i in range(0, idx.size, block)]

    def _table(self, key, grid, d1, d2, speeds):
        """Speed tables of one grid for speeds ``self._v[speeds]`` (cached when small)."""
        cached = None if key is None else self._tables.get(key)
        if cached is not None:
            return cached
        _, f, sl, wz_w, rms_w, segments, _ = grid
        v = self._v[speeds]
        w = 2 * np.pi * f
        g = self.track.temporal_psd(w[:, None], v[None, :])                       # (nf, nv), docs/theory/model.md §5
        delays = np.array([d1, d2])[:, None] / v[None, :]                            # (2, nv) [s]
        e = np.concatenate([_phasors(w[seg], delays) for seg in segments])          # (nf, 2, nv)
        # basis b = [cos t1, cos t2, −sin t1, −sin t2] times sqrt(1e4 G): then |Σ c_k b_k|² = 1e4 G |Ha|²,
        # Ga in (cm/s²)²/(rad/s) (1e4 converts (m/s²)², docs/theory/model.md §7)
        basis = np.empty((f.size, 4, v.size))
        basis[:, :2] = e.real
        np.negative(e.imag, out=basis[:, 2:])
        basis *= np.sqrt(1e4 * g)[:, None, :]
        wz, rms = _quadrature(f, sl, wz_w, rms_w, self.method, self._wz, self._rms)
        table = (basis, wz, rms)
        if key is not None and f.size * self._v.size <= _TABLE_VALUES:
            self._tables.put(key, table)
        return table

    def evaluate(self, params, frequency_hz=None, damped=True):
        """Wz and RMS of one vehicle.

        Parameters
        ----------
        params : Vehicle or VehicleParameters
        frequency_hz : array_like, optional
            A grid [Hz] used as given (trapezoidal rule) instead of the plan.
        damped : bool
            False sets every damping constant to zero (then the integrals diverge: refused).

        Returns
        -------
        values : ndarray, shape (nv, npts, nq)
            ``values[..., k]`` is ``quantities[k]``.
        n_frequencies : int
            Number of frequencies the grid of this vehicle used.
        """
        values, n_freq, _ = self._evaluate(params, frequency_hz, damped)
        return values, n_freq

    def _evaluate(self, params, frequency_hz, damped):
        if not self._vertical:
            out, n_freq = self._evaluate_lateral(params, frequency_hz, damped)
            return out, n_freq, "lateral"
        system = assemble(params, damped=damped)
        base, off = _off_centre(params, self.points)
        obs = carbody_rows(params, base)
        d = system.positions
        if not (d[0] == -d[3] and d[1] == -d[2]):  # pragma: no cover - docs/theory/model.md §1 symmetry
            raise invalid("wheelset positions", d.tolist(), "m", "symmetric about the carbody centre")
        solver = make_solver(system, obs, self.solver, rms=self._rms)
        schedule = self._schedule(solver.poles, d, frequency_hz)
        _refuse_undamped_poles(solver.poles, float(schedule[0][0][1][-1]))
        npts, d1, d2 = len(self.points), float(d[0]), float(d[1])
        out = np.empty((self.speeds_kmh.size, npts, len(self.quantities)))
        finest = None
        for grid, nest, blocks in schedule:
            key, f, sl = grid[0], grid[1], grid[2]
            if nest is not None and finest is not None:
                coef = finest[nest]                         # a nested plan: the finest one's solution
            else:
                # Ha = Σ_j h_j e_j = Σ_k c_k b_k, c = (h S)·[1, 1, −i, −i], h = −ω² c(x)ᵀ Z⁻¹ Q
                # (docs/theory/model.md §4); coef rows: Re c of every point, then −Im c (|Ha|² is the same)
                coef = _coefficients(solver, f)
                finest = coef if finest is None else finest
            for speeds, bkey in blocks:
                basis, wz, rms = self._table(bkey, grid, d1, d2, speeds)
                parts = np.matmul(coef, basis).reshape(f.size, 2, -1)   # Re, Im of sqrt(1e4 G) Ha per point and speed
                np.square(parts, out=parts)
                power = np.add(parts[:, 0], parts[:, 1], out=parts[:, 0]).reshape(f.size, npts, -1)  # 1e4 G |Ha|²
                values = _integrate(power, sl, wz, rms, self.method)
                if self._std:  # comfort.predicted: power = 1e4 Ga, so rms/2 = 1e-4 × the plan's weights [Hz]
                    kernel = _plan_kernel(key) if key is not None else IntervalKernel(f)
                    extra = predicted_indices(f, power, rms / 2, self._std, kernel=kernel)     # each (npts, nv)
                    values = np.concatenate([values, np.stack([extra[q].T for q in self._std], axis=-1)], axis=-1)
                if self._lat:
                    values = np.concatenate([values, np.full(values.shape[:2] + (len(self._lat),), np.nan)], axis=-1)
                out[speeds] = values if self._natural else values[..., self._order]
        if off:     # a floor point off the centre line: its vertical acceleration has the roll's part
            shown = [q for q in self.quantities if q not in self._lat]
            from .lateral_sweep import vertical_indices_off_centre  # the lateral plane's modules only when needed

            extra = vertical_indices_off_centre(params, self.speeds_kmh, [self.points[j] for j in off],
                                                self._track_input, self.method, shown)
            for k, q in enumerate(self.quantities):
                if q in extra:
                    out[:, off, k] = extra[q]
        if self._lat:
            lateral, _ = self._evaluate_lateral(params, frequency_hz, damped)
            for k, q in enumerate(self.quantities):
                if q in self._lat:
                    out[..., k] = lateral[..., k]
        if not np.all(np.isfinite(out)):
            _require_finite([out[..., k] for k in range(out.shape[2])])
        return out, int(schedule[0][0][1].size), solver.name

    def _evaluate_lateral(self, params, frequency_hz, damped):
        """The lateral plane's quantities (:func:`railride.frequency.lateral_sweep.lateral_indices`) in the columns
        of ``quantities`` (the others NaN), and the lateral plan's number of frequencies."""
        if frequency_hz is not None or not damped:
            raise invalid("frequency_hz" if frequency_hz is not None else "damped",
                          "given" if frequency_hz is not None else "False", "",
                          "the default (the lateral indices are integrated on their own plan, of the damped vehicle)")
        from .lateral_sweep import lateral_indices

        values, n_freq = lateral_indices(params, self.speeds_kmh, self.points, self._track_input, self.method,
                                         self._lat, seat=self.seat)
        out = np.full((self.speeds_kmh.size, len(self.points), len(self.quantities)), np.nan)
        for k, q in enumerate(self.quantities):
            if q in values:
                out[..., k] = values[q]
        for q in self._lat:
            if not np.all(np.isfinite(values[q])):
                raise ParameterError(f"the vehicle gives a non-finite {comfort_index(q).label}: a parameter of "
                                     "extreme magnitude makes the lateral system singular to working precision; "
                                     "check stiffnesses and masses")
        return out, n_freq

    def sweep(self, params, frequency_hz=None, damped=True) -> SpeedSweep:
        """``evaluate`` as a :class:`SpeedSweep` (quantities not evaluated are NaN).

        Parameters
        ----------
        params : Vehicle or VehicleParameters
        frequency_hz : array_like, optional
        damped : bool

        Examples
        --------
        >>> from railride import PAPER_VEHICLE
        >>> SweepEngine([120.0], ["B1"], quantities=["wz_rc"]).sweep(PAPER_VEHICLE).wz_rq.tolist()
        [[nan]]
        """
        values, n_freq, solver = self._evaluate(params, frequency_hz, damped)
        nan = np.full(values.shape[:2], np.nan)
        get = {q: values[:, :, k] for k, q in enumerate(self.quantities)}
        labels = tuple(resolve_floor_point(params, p)[0] if _has_y(p) else resolve_point(params, p)[0]
                       for p in self.points)
        extra = {"solver": solver, "n_frequencies": n_freq}
        if self.seat is not None and any(q in SEATED for q in self.quantities):
            extra["seat"] = self.seat.describe()
        if self._lat:
            from .lateral import lateral_channels_text

            extra["lateral_channels"] = lateral_channels_text(self._track_input)
        return SpeedSweep(self.speeds_kmh.copy(), labels, get.get("wz_rq", nan), get.get("wz_rc", nan),
                          get.get("rms", nan), self.method, self.track.name, params.bending_frequency,
                          extra, {q: get[q] for q in self._std + self._lat})


def speed_sweep(params, speeds_kmh, points=("M", "B1", "B2"), track="low", method="paper",
                frequency_hz=None, damped=True, engine="auto", indices=(), seat=None) -> SpeedSweep:
    """Wz (RQ and RC) and RMS acceleration at carbody points over speed.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    speeds_kmh : array_like
        Speeds [km/h], each > 0.
    points : sequence
        ``"M"``, ``"B1"``, ``"B2"`` or ``"x=METRES"``.
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
        Wz form, see :func:`railride.comfort.sperling.wz_from_psd`.
    frequency_hz : array_like, optional
        Frequency grid [Hz], used as given (trapezoidal rule). Default: one grid plan per
        group of speeds (:func:`~railride.frequency.grid.frequency_plans`, nested, so a
        speed's numbers do not depend on the others); Wz and RMS converge to 0.1 %
        (tests/frequency/test_convergence.py). ``extra["n_frequencies"]`` is the finest
        plan's size.
    damped : bool
    engine : {"auto", "batched", "modal"}
        Solver of the receptances (:func:`railride.frequency.solvers.make_solver`).
    indices : sequence of str
        Indices to evaluate as well, in ``SpeedSweep.indices``: the EN 12299 / ISO 2631-1 vertical indices
        of :data:`railride.comfort.predicted.INDICES` (docs/theory/predicted-comfort.md) and, for a vehicle with
        a lateral set, the lateral plane's (:data:`railride.frequency.lateral_sweep.LATERAL_QUANTITIES`,
        docs/theory/lateral-comfort.md) and, with ``seat``, ``nva``.
    seat : SeatTransmissibility, optional
        A seat on the floor at every point (:class:`railride.comfort.seat.SeatTransmissibility`): ``nva``,
        EN 12299's seated N_VA, may then be among ``indices`` (docs/theory/lateral-comfort.md §5).

    Returns
    -------
    SpeedSweep
        ``extra`` names the solver, the number of frequencies and, with a seat, the seat.

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> s = speed_sweep(PAPER_VEHICLE, [160.0], ["M"])
    >>> 1.0 < float(s.wz_rq[0, 0]) < 4.0, s.extra["solver"]
    (True, 'modal')
    """
    extra = tuple(str(q).lower() for q in indices)
    for q in extra:
        require_allowed(q, INDICES + LATERAL_QUANTITIES + (SEATED if seat is not None else ()))
    return SweepEngine(speeds_kmh, points, track, method, QUANTITIES + extra, solver=engine, seat=seat).sweep(
        params, frequency_hz, damped)
