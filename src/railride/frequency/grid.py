"""The frequency grid of the spectral integrals: ONE plan (docs/theory/grid-rules.md).

Every Wz and RMS railride computes over speed (``speed_sweep``, the study engine,
``optimize``) is integrated on the grid of :func:`frequency_plan`, whichever solver
supplies the receptances (:mod:`railride.frequency.solvers`). The plan has three
uniform bands:

- ``low``  ``RMS_BAND_HZ[0]`` … ``WZ_BAND_HZ[0]`` (RMS only),
- ``wz``   ``WZ_BAND_HZ`` (Wz and RMS),
- ``high`` ``WZ_BAND_HZ[1]`` … ``RMS_BAND_HZ[1]`` (RMS only).

Each band's step is the smallest of its cap (``MAX_STEP_HZ``, or ``MAX_STEP_HIGH_HZ``
above the Wz band), the **ripple rule** (``POINTS_PER_RIPPLE`` steps per period
``V_min / (2(ac + ab))`` of the geometric filtering, docs/theory/model.md §4; the low and Wz bands)
and the **resonance rule** (the narrowest half-power half-width ``−Re(s)/2π`` of a mode
that reaches the band, divided by ``HALF_WIDTHS_PER_STEP``). The integrals use the
trapezoidal rule with Gregory's end corrections per band (:func:`gregory_weights`).

:func:`converged_grid` is the same ripple and resonance rules on one uniform 0–80 Hz
grid capped at ``DEFAULT_GRID["df"]``: the grid of the paper reproduction's maps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import speeds_to_ms
from ..comfort.sperling import WZ_BAND_HZ
from ..errors import invalid
from ..model.assembly import assemble
from ..ranges import inclusive_range

__all__ = [
    "DEFAULT_GRID",
    "RMS_BAND_HZ",
    "frequency_grid",
    "converged_grid",
    "resonance_step",
    "FrequencyPlan",
    "frequency_plan",
    "frequency_plans",
    "SegmentedPlan",
    "segmented_plan",
    "segmented_plans",
    "min_step_binds",
    "gregory_weights",
]

DEFAULT_GRID = {"fmin": 0.0, "fmax": 80.0, "df": 0.025}
"""Default uniform frequency grid [Hz] of the FRF/PSD commands and the paper maps."""

RMS_BAND_HZ = (float(DEFAULT_GRID["fmin"]), float(DEFAULT_GRID["fmax"]))
"""Band of the unweighted RMS [Hz]: the whole default spectrum."""

POINTS_PER_RIPPLE = 8
"""Grid steps per period ``V / (2(ac + ab))`` of the geometric-filtering ripple."""

HALF_WIDTHS_PER_STEP = 1.5
"""The step stays below the narrowest resonance half-width ``−Re(s)/2π`` divided by this.
The trapezoidal rule's relative error on a resonance of half-width γ sampled at step h
is about ``exp(−2πγ/h)``: below 1e-4 for h ≤ γ/1.5."""

MAX_STEP_HZ = 0.05
"""Largest step [Hz] up to the top of the Wz band (tests/frequency/test_convergence.py)."""

MAX_STEP_HIGH_HZ = 0.25
"""Largest step [Hz] above the Wz band, where only the RMS integrates."""

MIN_STEP_HZ = 0.0025
"""Floor of the modal solver's step [Hz]: a mode needing a finer step makes ``"auto"``
choose the batched solve (:func:`min_step_binds`)."""

MIN_INTERVALS = 10
"""Fewest intervals per band (Gregory's corrections need at least 6 points)."""

MAX_GRID_POINTS = 200_000
"""Largest frequency grid [points]: the per-wheelset responses then take 190 MB."""

WINDOW_HALF_STEPS = 6
"""A segmented plan's refined window reaches this many base steps, and at least 3 half-widths, either side of
the peak that needs it (:func:`segmented_plan`)."""

LADDER_RATIO = 2.0 ** 0.25
"""Interval counts are rounded up to ``n_min · LADDER_RATIO**j`` so that vehicles
with similar poles share one grid (and its speed tables)."""


def frequency_grid(fmin=None, fmax=None, df=None):
    """A uniform frequency grid [Hz] that includes both ends.

    Parameters
    ----------
    fmin, fmax : float, optional
        First and last frequency [Hz]; ``0 <= fmin < fmax``.
    df : float, optional
        Step [Hz], ``> 0``.  Defaults come from :data:`DEFAULT_GRID`.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> frequency_grid(0.5, 1.0, 0.25)
    array([0.5 , 0.75, 1.  ])
    """
    fmin = DEFAULT_GRID["fmin"] if fmin is None else fmin
    fmax = DEFAULT_GRID["fmax"] if fmax is None else fmax
    df = DEFAULT_GRID["df"] if df is None else df
    vals = {}
    for name, v in (("fmin", fmin), ("fmax", fmax), ("df", df)):
        try:
            vals[name] = float(v)
        except (TypeError, ValueError):
            raise invalid(name, repr(v), "Hz", "a number") from None
        if not math.isfinite(vals[name]):
            raise invalid(name, vals[name], "Hz", "a finite number")
    fmin, fmax, df = vals["fmin"], vals["fmax"], vals["df"]
    if fmin < 0:
        raise invalid("fmin", fmin, "Hz", ">= 0")
    if fmax <= fmin:
        raise invalid("fmax", fmax, "Hz", f"> fmin = {fmin} Hz (the grid is empty or inverted)")
    if df <= 0:
        raise invalid("df", df, "Hz", "> 0")
    if df > fmax - fmin:
        raise invalid("df", df, "Hz", f"<= fmax - fmin = {fmax - fmin} Hz (the grid has one point)")
    if (fmax - fmin) / df + 1 > MAX_GRID_POINTS:
        raise invalid("df", df, "Hz", f">= {(fmax - fmin) / (MAX_GRID_POINTS - 1):.3g} Hz for {fmin:g}..{fmax:g} Hz "
                      f"(at most {MAX_GRID_POINTS} frequencies)")
    return inclusive_range(fmin, fmax, df, "frequency grid", "Hz", MAX_GRID_POINTS)


def _half_widths(poles, lo, hi):
    """Half-power half-widths [Hz] of the oscillating modes whose peak ``fd ± 3γ`` reaches ``lo..hi``.

    A loop over the few poles of a vehicle in plain floats (the same IEEE arithmetic as the array
    form, without its per-call overhead on 15 numbers)."""
    lam = np.asarray(poles)
    two_pi = 2 * np.pi
    out = []
    for z in lam[lam.imag > 0].tolist():
        fd, half = z.imag / two_pi, -z.real / two_pi
        if fd + 3 * half > lo and fd - 3 * half < hi and half > 1e-9 * abs(z) / two_pi:
            out.append(half)
    return np.array(out)


def _step(poles, band, cap, ripple_hz=None):
    """The one step rule [Hz]: cap, ripple period / POINTS_PER_RIPPLE, half-width / HALF_WIDTHS_PER_STEP."""
    limits = [cap, *(h / HALF_WIDTHS_PER_STEP for h in _half_widths(poles, *band).tolist())]
    if ripple_hz is not None:
        limits.append(ripple_hz / POINTS_PER_RIPPLE)
    return float(min(limits))


def resonance_step(params, fmax=None):
    """Largest step [Hz] that resolves every damped resonance below ``fmax`` (the resonance rule).

    ``min(−Re(s)/2π) / HALF_WIDTHS_PER_STEP`` over the poles ``s`` of the damped
    system whose peak reaches ``0 … fmax``; ``inf`` for an undamped vehicle (whose
    resonances no grid resolves).

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    fmax : float, optional
        Highest frequency of interest [Hz]; default ``DEFAULT_GRID["fmax"]``.

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> round(resonance_step(PAPER_VEHICLE), 3)   # carbody bounce: ζ f = 0.105 Hz
    0.07
    """
    from ..model.modes import state_poles

    fmax = DEFAULT_GRID["fmax"] if fmax is None else fmax
    system = assemble(params, damped=True)
    if not system.C.any():
        return math.inf
    return _step(state_poles(system)[0], (0.0, fmax), math.inf)


def _ripple_hz(params_or_span, min_speed_kmh):
    v = float(speeds_to_ms(min_speed_kmh).min())
    span = params_or_span if isinstance(params_or_span, float) else \
        2 * (params_or_span.carbody_semi_wheelbase + params_or_span.bogie_semi_wheelbase)
    return v, span, v / span


def _refuse_too_fine(step, v, span, what):
    df_min = (RMS_BAND_HZ[1] - RMS_BAND_HZ[0]) / (MAX_GRID_POINTS - 1)
    if step >= df_min:
        return
    if what == "ripple":
        v_min = df_min * POINTS_PER_RIPPLE * span * 3.6
        raise invalid("speed", f"{v * 3.6:g}", "km/h",
                      f">= {v_min:.3g} km/h (slower runs need more than {MAX_GRID_POINTS} frequencies)")
    raise invalid("vehicle damping", f"resonance half-width {step * HALF_WIDTHS_PER_STEP:.3g}", "Hz",
                  f">= {df_min * HALF_WIDTHS_PER_STEP:.3g} Hz (a sharper resonance needs more than "
                  f"{MAX_GRID_POINTS} frequencies)")


def converged_grid(params, min_speed_kmh):
    """One uniform 0–80 Hz grid [Hz] under the ripple and resonance rules (the paper's maps).

    Step ``min(DEFAULT_GRID df, period / POINTS_PER_RIPPLE, resonance_step)`` at the
    slowest speed, the period of the geometric-filtering ripple being
    ``V / (2(ac + ab))`` (docs/theory/model.md §4).

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    min_speed_kmh : float
        Slowest speed [km/h].

    Raises
    ------
    InputError
        If the speed or a resonance is so sharp that the grid would exceed ``MAX_GRID_POINTS``.

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> float(converged_grid(PAPER_VEHICLE, 200.0)[1])
    0.025
    """
    v, span, ripple = _ripple_hz(params, min_speed_kmh)
    _refuse_too_fine(ripple / POINTS_PER_RIPPLE, v, span, "ripple")
    step = min(DEFAULT_GRID["df"], ripple / POINTS_PER_RIPPLE, resonance_step(params))
    _refuse_too_fine(step, v, span, "resonance")
    return frequency_grid(df=step)


def gregory_weights(n_points, step):
    """Quadrature weights of the trapezoidal rule with Gregory's end corrections.

    ``h [3/8, 7/6, 23/24, 1, …, 1, 23/24, 7/6, 3/8]``: exact for cubics, error
    ``O(h⁴)`` at the ends (Press et al., *Numerical Recipes*, eq. 4.1.14).

    Parameters
    ----------
    n_points : int
        Number of equally spaced points, ``>= 6``.
    step : float
        Spacing ``h``.

    Returns
    -------
    ndarray, shape (n_points,)

    Examples
    --------
    >>> import numpy as np
    >>> x = np.linspace(0.0, 1.0, 11)
    >>> float(np.round(gregory_weights(11, 0.1) @ x**3, 12))
    0.25
    """
    if n_points < 6:
        raise invalid("n_points", n_points, "", ">= 6 for Gregory's end corrections")
    w = np.full(n_points, float(step))
    ends = np.array([3.0 / 8.0, 7.0 / 6.0, 23.0 / 24.0]) * step
    w[:3] = ends
    w[-3:] = ends[::-1]
    return w


@dataclass(frozen=True)
class FrequencyPlan:
    """Intervals of the three uniform bands (see the module notes).

    ``low`` and ``high`` are 0 when the RMS is not wanted: only the Wz band is sampled.

    Attributes
    ----------
    low : int
        Intervals of the band ``RMS_BAND_HZ[0]`` … ``WZ_BAND_HZ[0]`` (RMS only).
    wz : int
        Intervals of the Wz band ``WZ_BAND_HZ``.
    high : int
        Intervals of the band ``WZ_BAND_HZ[1]`` … ``RMS_BAND_HZ[1]`` (RMS only).
    """

    low: int
    wz: int
    high: int

    @property
    def n_frequencies(self) -> int:
        """Number of distinct frequencies evaluated."""
        return self.wz + 1 + self.low + self.high

    def grid(self):
        """``(frequency_hz, wz_slice, wz_weights, rms_weights or None)``; weights in Hz."""
        f_lo, f_hi = RMS_BAND_HZ
        b_lo, b_hi = WZ_BAND_HZ
        fz = b_lo + (b_hi - b_lo) * np.arange(self.wz + 1) / self.wz
        wz_w = gregory_weights(self.wz + 1, (b_hi - b_lo) / self.wz)
        if not self.low:
            return fz, slice(0, fz.size), wz_w, None
        f0 = f_lo + (b_lo - f_lo) * np.arange(self.low + 1) / self.low
        f2 = b_hi + (f_hi - b_hi) * np.arange(self.high + 1) / self.high
        f = np.concatenate([f0[:-1], fz, f2[1:]])
        rms_w = np.zeros(f.size)
        rms_w[:self.low + 1] += gregory_weights(self.low + 1, (b_lo - f_lo) / self.low)
        rms_w[self.low:self.low + fz.size] += wz_w
        rms_w[self.low + fz.size - 1:] += gregory_weights(self.high + 1, (f_hi - b_hi) / self.high)
        return f, slice(self.low, self.low + fz.size), wz_w, rms_w


def _intervals(length, step, cap):
    n_min = max(MIN_INTERVALS, math.ceil(length / cap - 1e-9))
    need = math.ceil(length / step - 1e-9)
    j = max(0, math.ceil(math.log(need / n_min) / math.log(LADDER_RATIO) - 1e-9)) if need > n_min else 0
    return max(need, math.ceil(n_min * LADDER_RATIO**j - 1e-9))


def min_step_binds(poles, rms=True) -> bool:
    """Whether the resonance rule asks for a step below ``MIN_STEP_HZ`` in a band of the plan.

    Then ``solver="auto"`` uses the batched solve (see :mod:`railride.frequency.solvers`).

    Parameters
    ----------
    poles : array_like, complex
        Eigenvalues of the first-order system [rad/s].
    rms : bool
        Whether the RMS bands (up to ``RMS_BAND_HZ[1]``) count, or only the Wz band.

    Examples
    --------
    >>> import numpy as np
    >>> bool(min_step_binds(2 * np.pi * np.array([-0.09 + 1j, -0.09 - 1j])))
    False
    >>> bool(min_step_binds(2 * np.pi * np.array([-0.001 + 1j, -0.001 - 1j])))
    True
    """
    band = RMS_BAND_HZ if rms else WZ_BAND_HZ
    return _step(poles, band, math.inf) < MIN_STEP_HZ


def _sizes(poles, span, min_speed_ms, rms):
    """``(n_base, n_high)``: the Wz-band intervals under the resonance rule and the cap (rounded up the
    ladder) and the high band's (0 without the RMS): all a plan takes from the vehicle's poles. Refuses
    a ripple (at the slowest speed ``min_speed_ms``), then a resonance, that needs too fine a grid."""
    v = float(min_speed_ms)
    _refuse_too_fine(v / span / POINTS_PER_RIPPLE, v, span, "ripple")
    band = (RMS_BAND_HZ[0], WZ_BAND_HZ[1]) if rms else WZ_BAND_HZ
    h = _step(poles, band, MAX_STEP_HZ)
    _refuse_too_fine(h, v, span, "resonance")
    n_base = _intervals(WZ_BAND_HZ[1] - WZ_BAND_HZ[0], h, MAX_STEP_HZ)
    if not rms:
        return n_base, 0
    h2 = _step(poles, (WZ_BAND_HZ[1], RMS_BAND_HZ[1]), MAX_STEP_HIGH_HZ)
    _refuse_too_fine(h2, 1.0, 1.0, "resonance")
    return n_base, _intervals(RMS_BAND_HZ[1] - WZ_BAND_HZ[1], h2, MAX_STEP_HIGH_HZ)


def _levels(n_base, span, speeds_ms):
    """Per speed, the doublings ``2**level`` of the base intervals that the ripple rule asks for."""
    h_ripple = np.atleast_1d(np.asarray(speeds_ms, dtype=float)) / span / POINTS_PER_RIPPLE
    length = WZ_BAND_HZ[1] - WZ_BAND_HZ[0]
    return np.maximum(0, np.ceil(np.log2(length / (n_base * h_ripple)) - 1e-9)).astype(int)


def _plan(n_base, n_high, level, rms):
    """The plan at ``2**level`` times the base intervals of the low and Wz bands (nested grids)."""
    if not rms:
        return FrequencyPlan(0, n_base << level, 0)
    b_lo, b_hi = WZ_BAND_HZ
    low = _intervals(b_lo - RMS_BAND_HZ[0], (b_hi - b_lo) / n_base, MAX_STEP_HZ)   # the Wz band's step, or finer
    return FrequencyPlan(low << level, n_base << level, n_high)


def _plans(sizes, span, speeds_ms, rms):
    """:func:`frequency_plans` from the vehicle's :func:`_sizes` (the rest depends on the speeds only)."""
    levels = _levels(sizes[0], span, speeds_ms)
    return [(_plan(*sizes, int(k), rms), np.flatnonzero(levels == k)) for k in np.unique(levels)[::-1]]


def frequency_plan(poles, wheelbase_span, min_speed_ms, rms=True) -> FrequencyPlan:
    """THE grid plan of one vehicle at one (the slowest) speed, from its poles (see the module notes).

    Parameters
    ----------
    poles : ndarray, complex
        Eigenvalues of the first-order system [rad/s].
    wheelbase_span : float
        Distance between the outermost wheelsets ``2(ac + ab)`` [m].
    min_speed_ms : float
        Speed [m/s] whose ripple the grid resolves.
    rms : bool
        Whether the RMS bands are needed.

    Returns
    -------
    FrequencyPlan

    Raises
    ------
    InputError
        If the grid would exceed ``MAX_GRID_POINTS`` (a very slow speed or a nearly undamped mode).

    Examples
    --------
    A pole with a 0.06 Hz half-width at 1 Hz asks for a 0.04 Hz step:

    >>> import numpy as np
    >>> lam = 2 * np.pi * np.array([-0.06 + 1j, -0.06 - 1j])
    >>> plan = frequency_plan(lam, 21.56, 69.4)
    >>> bool(29.5 / plan.wz <= 0.04), plan.wz
    (True, 835)
    """
    span = float(wheelbase_span)
    sizes = _sizes(poles, span, min_speed_ms, rms)
    return _plan(*sizes, int(_levels(sizes[0], span, [min_speed_ms])[0]), rms)


def frequency_plans(poles, wheelbase_span, speeds_ms, rms=True):
    """The plan of every speed, grouped: ``[(FrequencyPlan, speed indices), …]``, finest first.

    Each speed gets the plan of its own ripple (so its numbers do not depend on the other
    speeds); fast speeds, whose ripple does not bind, share the coarsest plan. The ripple
    rule doubles the intervals of the low and Wz bands: the plans are nested, a coarser
    one is every 2nd, 4th, … frequency of a finer one there (the high band is common).

    Parameters
    ----------
    poles : ndarray, complex
        Eigenvalues of the first-order system [rad/s].
    wheelbase_span : float
        ``2(ac + ab)`` [m].
    speeds_ms : array_like
        Speeds [m/s].
    rms : bool

    Examples
    --------
    >>> import numpy as np
    >>> lam = 2 * np.pi * np.array([-0.2 + 1j, -0.2 - 1j])
    >>> [(p.wz, idx.tolist()) for p, idx in frequency_plans(lam, 21.56, np.array([5.6, 60.0, 70.0]))]
    [(1180, [0]), (590, [1, 2])]
    """
    span = float(wheelbase_span)
    speeds = np.atleast_1d(np.asarray(speeds_ms, dtype=float))
    return _plans(_sizes(poles, span, speeds.min(), rms), span, speeds, rms)


@dataclass(frozen=True)
class SegmentedPlan:
    """Uniform segments from ``RMS_BAND_HZ[0]`` to ``RMS_BAND_HZ[1]``: a plan refined only near its sharp peaks
    (:func:`segmented_plan`, docs/theory/grid-rules.md, "The lateral plane's plan").

    Attributes
    ----------
    edges : tuple of float
        Segment edges [Hz], increasing; ``WZ_BAND_HZ`` are among them.
    intervals : tuple of int
        Intervals of each segment (``len(edges) - 1`` of them, each ``>= MIN_INTERVALS``).
    """

    edges: tuple
    intervals: tuple

    @property
    def n_frequencies(self) -> int:
        """Number of distinct frequencies evaluated."""
        return sum(self.intervals) + 1

    def grid(self):
        """``(frequency_hz, wz_slice, wz_weights, rms_weights)``; weights in Hz (Gregory's per segment)."""
        parts, rms_w, start = [np.zeros(1)], np.zeros(self.n_frequencies), 0
        starts = []
        for lo, hi, n in zip(self.edges[:-1], self.edges[1:], self.intervals):
            seg = lo + (hi - lo) * np.arange(n + 1) / n
            parts.append(seg[1:])
            parts[0][0] = self.edges[0]
            rms_w[start:start + n + 1] += gregory_weights(n + 1, (hi - lo) / n)
            starts.append(start)
            start += n
        # on the dyadic lattice of 2⁻³⁶ Hz (1.5e-11 Hz): a point two plans share is the same number in both, however
        # its segment's ends made it, so their union takes it once (lateral_sweep)
        f = np.round(np.concatenate(parts) * _DYADIC) / _DYADIC
        b_lo, b_hi = WZ_BAND_HZ
        i0, i1 = self.edges.index(b_lo), self.edges.index(b_hi)
        sl = slice(starts[i0], starts[i1 - 1] + self.intervals[i1 - 1] + 1)
        wz_w = np.zeros(sl.stop - sl.start)
        for k in range(i0, i1):
            a = starts[k] - sl.start
            n = self.intervals[k]
            wz_w[a:a + n + 1] += gregory_weights(n + 1, (self.edges[k + 1] - self.edges[k]) / n)
        return f, sl, wz_w, rms_w


_DYADIC = 2.0**36
"""Frequencies of a segmented plan are multiples of ``1/_DYADIC`` Hz (exact in binary floating point)."""


def _base_step(span, speed_ms):
    """The base step [Hz] of the low and Wz bands at a speed: ``MAX_STEP_HZ`` halved until it is within the ripple
    rule (``MAX_STEP_HZ / 2**k``, so that speeds and vehicles share grids)."""
    ripple = float(speed_ms) / span / POINTS_PER_RIPPLE
    k = max(0, math.ceil(math.log2(MAX_STEP_HZ / ripple) - 1e-9)) if ripple < MAX_STEP_HZ else 0
    return MAX_STEP_HZ / 2**k


def _windows(poles, base):
    """``[(lo, hi, step)]`` [Hz]: the windows of the peaks whose resonance rule asks for a step below their band's
    (``base`` below ``WZ_BAND_HZ[1]``, ``MAX_STEP_HIGH_HZ`` above), sorted; a gap narrower than
    ``2 WINDOW_HALF_STEPS`` steps of the next window's band is filled by extending the window before it."""
    lam = np.asarray(poles).ravel()
    lam = lam[lam.imag > 0]
    fd, half = lam.imag / (2 * np.pi), -lam.real / (2 * np.pi)
    need = half / HALF_WIDTHS_PER_STEP
    cap = np.where(fd > WZ_BAND_HZ[1], MAX_STEP_HIGH_HZ, base)
    keep = (half > 1e-9 * np.abs(lam) / (2 * np.pi)) & (fd + 3 * half > RMS_BAND_HZ[0]) \
        & (fd - 3 * half < RMS_BAND_HZ[1]) & (need < cap)
    fd, half, need, cap = fd[keep], half[keep], need[keep], cap[keep]
    reach = np.maximum(3 * half, WINDOW_HALF_STEPS * cap)
    lo = np.floor((fd - reach) / cap + 1e-9) * cap             # edges on the lattice of the band's step
    hi = np.ceil((fd + reach) / cap - 1e-9) * cap
    order = np.lexsort((hi, lo))
    out = [[round(float(lo[k]), 9), round(float(hi[k]), 9), float(need[k])] for k in order.tolist()]
    gap = 2 * WINDOW_HALF_STEPS * cap[order]
    reach_hi = -math.inf
    for k in range(len(out) - 1):
        reach_hi = max(reach_hi, out[k][1])
        if reach_hi < out[k + 1][0] < reach_hi + gap[k + 1]:
            out[k][1] = out[k + 1][0]                           # no coarse sliver between two windows
    return [tuple(w) for w in out]


def segmented_plan(poles, wheelbase_span, min_speed_ms) -> SegmentedPlan:
    """The plan of the lateral plane: the caps and the ripple rule everywhere, the resonance rule only near the
    peaks that need it (docs/theory/grid-rules.md, "The lateral plane's plan").

    Each oscillating mode whose resonance rule asks for a step ``γ/HALF_WIDTHS_PER_STEP`` below the band's step
    ``h`` gets a window ``f_d ± max(3γ, WINDOW_HALF_STEPS h)`` (edges on the lattice of ``h``) sampled at that
    step; a gap narrower than ``2 WINDOW_HALF_STEPS h`` between two windows is refined too. Outside the windows the
    Wz and high bands keep the caps and the ripple rule at the slowest speed (the base step ``MAX_STEP_HZ / 2**k``).
    The low band (0-0.5 Hz, where a slow run has most of its lateral mean square) stays uniform at the finest step
    of the windows below the top of the Wz band, as in :func:`frequency_plan`. Each segment's interval count is
    rounded up the ladder (``LADDER_RATIO``); Gregory's end corrections per segment.

    Parameters
    ----------
    poles : ndarray, complex
        Eigenvalues of the first-order systems [rad/s] (any shape: all speeds' poles together).
    wheelbase_span : float
        Distance between the outermost wheelsets [m].
    min_speed_ms : float
        Slowest speed [m/s] (its ripple sets the base step).

    Returns
    -------
    SegmentedPlan

    Raises
    ------
    InputError
        If the grid would exceed ``MAX_GRID_POINTS`` (a very slow speed or a nearly undamped mode).

    Examples
    --------
    A 0.03 Hz half-width at 0.45 Hz refines 0-0.75 Hz to about 0.02 Hz (the low band uniformly); the rest keeps
    the caps:

    >>> import numpy as np
    >>> plan = segmented_plan(2 * np.pi * np.array([-0.03 + 0.45j, -0.03 - 0.45j]), 21.56, 50.0)
    >>> plan.edges, plan.intervals, plan.n_frequencies
    ((0.0, 0.5, 0.75, 30.0, 80.0), (29, 15, 585, 200), 830)
    """
    span, v = float(wheelbase_span), float(min_speed_ms)
    _refuse_too_fine(v / span / POINTS_PER_RIPPLE, v, span, "ripple")
    base = _base_step(span, v)
    f_lo, f_hi = RMS_BAND_HZ
    b_lo, b_hi = WZ_BAND_HZ
    windows = _windows(poles, base)
    for _, _, h in windows:
        _refuse_too_fine(h, v, span, "resonance")
    low = min([base, *(h for a, b, h in windows if a < b_hi)])      # the low band: uniform, the finest step below b_hi
    cuts = sorted({b_lo, b_hi, f_hi} | {min(max(x, b_lo), f_hi) for w in windows for x in w[:2]})
    pieces = [(f_lo, b_lo, low, base)]            # (lo, hi, step, cap): one step between consecutive cuts
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        cap = MAX_STEP_HIGH_HZ if lo >= b_hi else base
        step = min([cap, *(h for a, b, h in windows if a < hi and b > lo)])
        if pieces and pieces[-1][2] == step and lo not in (b_lo, b_hi):
            pieces[-1] = (pieces[-1][0], hi, step, cap)    # the same step goes on: one segment
        else:
            pieces.append((lo, hi, step, cap))
    return SegmentedPlan(tuple(float(p[0]) for p in pieces) + (float(f_hi),),
                         tuple(_intervals(hi - lo, step, cap) for lo, hi, step, cap in pieces))


def segmented_plans(poles, wheelbase_span, speeds_ms):
    """:func:`segmented_plan` per group of speeds of one base step: ``[(SegmentedPlan, speed indices), …]``,
    finest first. Each group's plan takes the poles of its own speeds.

    Parameters
    ----------
    poles : ndarray, complex, shape (nv, n)
        Eigenvalues at each speed [rad/s] (the speed axis first); extra speed-independent poles may be
        appended to each row.
    wheelbase_span : float
        Distance between the outermost wheelsets [m].
    speeds_ms : array_like, shape (nv,)
        Speeds [m/s].

    Returns
    -------
    list of (SegmentedPlan, ndarray)

    Examples
    --------
    >>> import numpy as np
    >>> lam = np.tile(2 * np.pi * np.array([-0.2 + 1j, -0.2 - 1j]), (3, 1))
    >>> [(p.n_frequencies, idx.tolist()) for p, idx in segmented_plans(lam, 21.56, np.array([5.6, 60.0, 70.0]))]
    [(1401, [0]), (801, [1, 2])]
    """
    span = float(wheelbase_span)
    v = np.atleast_1d(np.asarray(speeds_ms, dtype=float))
    lam = np.asarray(poles).reshape(v.size, -1)
    steps = np.array([_base_step(span, x) for x in v])
    out = []
    for h in np.unique(steps):
        idx = np.flatnonzero(steps == h)
        out.append((segmented_plan(lam[idx], span, float(v[idx].min())), idx))
    return out
