"""Comfort maps: any index over carbody position × speed, one evaluation per speed for all positions.

A point's vertical displacement is linear in the modal coordinates,
``uc(x) = c(x)·p`` with ``c(x)`` non-zero only on the carbody coordinates
(bounce, pitch, bending; docs/theory/model.md §1, :func:`railride.model.points.observation_matrix`).
So is its acceleration FRF: ``Ha(x) = Σ_a c_a(x) H_a`` over those ``m`` coordinates (m = 3). The map
solves the receptances of the ``m`` coordinates only, forms per frequency and speed the
``m(m+1)/2`` products ``P_ab = Re(H_a H_b*)``, and gets every position from them:

- ``|Ha(x)|² = Σ_ab q_ab(x) P_ab`` with ``q_aa = c_a²``, ``q_ab = 2 c_a c_b``;
- a quadratic index (RMS, Wb r.m.s., ISO 2631 a_w) integrates ``P_ab`` once per speed, then
  ``q(x)·I``: the cost does not grow with the number of positions;
- the variance of the 5-s mean square (``cc_z``, ``a_zp95``, ``nmv_z``,
  docs/theory/predicted-comfort.md §2) is quartic: ``q(x)ᵀ M q(x)`` with the ``6 × 6`` matrix
  ``M_ab,cd = u_abᵀ K u_cd`` per speed;
- Wz (``|Ha|³`` in the paper form) is formed per position on the Wz band, in single precision:
  ``|Ha(x)|²`` from the pair products, its ``3/2`` power and the quadrature sum are float32, on
  nv × nx × nf values (about 29 million for 231 speeds and 107 positions), three times faster than
  in double precision. Each value then carries a relative error of a few 1e-8, and Wz (the 1/10th
  power of the sum) agrees with :func:`~railride.frequency.sweep.speed_sweep` at the same point to
  within 1e-7 (9.5e-8 measured over that map; tests/frequency/test_comfort_map.py allows 1e-6), far
  below the map's three printed digits. Every other index is formed in double precision.

The grid plan, the speed tables (track PSD, phases, quadrature weights) and the solver are
those of :class:`~railride.frequency.sweep.SweepEngine` for the same speeds, so the map at
``M``, ``B1``, ``B2`` equals ``speed_sweep`` there (tests/frequency/test_comfort_map.py).
Named points (``M``, ``B1``, ``B2``, ``x=…``, and on a described vehicle ``seat:N``,
``passenger:N``, ``equipment:NAME``) are evaluated with the positions and marked on the plot;
their observation rows come from :func:`railride.model.points.point_rows`, so a point with a
coordinate of its own (a passenger, a seat) adds that coordinate to those the map solves.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..comfort.indices import SEATED, comfort_index, require_allowed
from ..comfort.predicted import (
    indices_from_moments,
    weighting_power,
)
from ..comfort.sperling import WZ_EXPONENTS
from ..errors import invalid
from ..model.assembly import assemble
from ..model.points import point_rows, resolve_point
from ..quantities import output_position
from ..units import DIMENSIONLESS, unit_text
from .lateral_sweep import LATERAL_QUANTITIES, lateral_indices
from .solvers import make_solver
from .sweep import (
    ALL_QUANTITIES,
    SweepEngine,
    _coefficients,
    _plan_kernel,
    _refuse_undamped_poles,
)

__all__ = ["MAP_STEP_M", "MAX_MAP_POSITIONS", "ComfortMap", "map_positions", "comfort_map", "map_file_names"]

MAP_STEP_M = 0.25
"""Default spacing of the map's positions along the carbody [m]."""

MAX_MAP_POSITIONS = 10_000
"""Most positions of a map [-] (a 2.6 mm step on the paper's 26.4 m carbody): the map's tables then
hold 2.3 million rows for 231 speeds."""

_BLOCK_VALUES = 131_072  # frequency × position × speed values per block of the Wz path: 1 MB, cache-sized (measured)


@dataclass(frozen=True)
class ComfortMap:
    """An index over carbody position × speed.

    Attributes
    ----------
    speeds_kmh : ndarray, shape (nv,)
        Speeds [km/h].
    positions_m : ndarray, shape (nx,)
        Positions from the rear end of the carbody [m] (docs/theory/model.md §1).
    values : ndarray, shape (nv, nx)
        The index, in the unit ``unit``.
    index : str
        One of :data:`railride.frequency.sweep.ALL_QUANTITIES`, or ``nva`` with a seat.
    unit : str
    points : dict of str to float
        Named points (``M``, ``B1``, ``B2``, ``x=…``) and their positions [m].
    point_values : dict of str to ndarray
        The index at each named point, shape (nv,).
    track, method : str
        Track spectrum name and Wz form.
    bending_frequency_hz : float
    extra : dict
        ``{"solver": ..., "n_frequencies": ...}``; for a lateral index (and ``nva``), ``"lateral_channels"`` (the
        track's lateral channels in words, as ``railride wz`` says them); for ``nva``, ``"seat"`` (the seat's
        description).
    """

    speeds_kmh: np.ndarray
    positions_m: np.ndarray
    values: np.ndarray
    index: str
    unit: str
    points: dict
    point_values: dict
    track: str
    method: str
    bending_frequency_hz: float
    extra: dict = field(default_factory=dict)

    @property
    def worst_positions_m(self):
        """Position of the largest value at each speed [m], shape (nv,)."""
        return self.positions_m[np.argmax(self.values, axis=1)]

    @property
    def worst_values(self):
        """Largest value over the positions at each speed, shape (nv,)."""
        return self.values.max(axis=1)

    @property
    def worst_cell(self):
        """``(speed_kmh, position_m, value)`` of the largest value of the map."""
        i, j = np.unravel_index(int(np.argmax(self.values)), self.values.shape)
        return float(self.speeds_kmh[i]), float(self.positions_m[j]), float(self.values[i, j])

    @property
    def column(self):
        """The index's column name (unit in the name, as in ``railride wz``)."""
        return comfort_index(self.index).column

    def worst_table(self):
        """Per speed: the worst position, its value, and the value at each named point (DataFrame)."""
        import pandas as pd

        columns = {"speed_kmh": self.speeds_kmh, "worst_position_m": output_position(self.worst_positions_m),
                   f"worst_{self.column}": self.worst_values}
        columns.update({f"{self.column}_at_{name}": v for name, v in self.point_values.items()})
        return pd.DataFrame(columns)                 # in one go: column by column fragments the frame

    def to_pandas(self):
        """Tidy DataFrame: one row per speed and position (``speed_kmh, position_m, <column>``)."""
        import pandas as pd

        nv, nx = self.values.shape
        return pd.DataFrame({"speed_kmh": np.repeat(self.speeds_kmh, nx),
                             "position_m": np.tile(output_position(self.positions_m), nv),
                             self.column: self.values.ravel()})

    def to_dict(self, files=None, folder=None):
        """The map's summary as JSON-ready values: its worst cell, the worst position per speed, the units.

        The values over every position and speed are ``to_pandas`` (``railride map`` writes them
        to a CSV file); ``units`` gives the unit of every key whose name does not tell it.

        Parameters
        ----------
        files : sequence of str, optional
            Names of the files the map was written to (:func:`map_file_names`), kept as ``files``.
        folder : str or path, optional
            Their folder, kept as ``folder``.

        Returns
        -------
        dict
        """
        v, x, value = self.worst_cell
        worst = self.worst_table()
        out = {"index": self.index, "unit": self.unit, "track": self.track, "method": self.method,
               "positions": int(self.positions_m.size), "speeds": int(self.speeds_kmh.size),
               "points": {k: output_position(p) for k, p in self.points.items()},
               "worst": {"speed_kmh": v, "position_m": output_position(x), "value": value}}
        if "lateral_channels" in self.extra:
            out["lateral_channels"] = self.extra["lateral_channels"]
        if "seat" in self.extra:
            out["seat"] = self.extra["seat"]
        if files is not None:
            out["files"] = list(files)
        if folder is not None:
            out["folder"] = str(folder)
        out["worst_per_speed"] = worst.to_dict(orient="list")
        out["units"] = {"positions": DIMENSIONLESS, "speeds": DIMENSIONLESS, "points": "m", "value": self.unit,
                        **{c: self.unit for c in worst.columns if c.startswith("worst_") or "_at_" in c},
                        "worst_position_m": "m"}
        return out

    def summary_lines(self, files=(), folder=None):
        """What ``railride map`` prints: the worst cell (with the files written), the named points' positions and,
        for a lateral index, the track's lateral channels.

        Parameters
        ----------
        files : sequence of str
            Names of the files written, said on the first line with ``folder``.
        folder : str or path, optional
            Their folder.

        Returns
        -------
        list of str
        """
        v, x, value = self.worst_cell
        wrote = f"; wrote {', '.join(files)} to {folder}" if files else ""
        return [f"{self.index} [{unit_text(self.unit)}] over {self.positions_m.size} positions x "
                f"{self.speeds_kmh.size} speeds, track {self.track}: worst {value:.4g} at x = {x:.4g} m, "
                f"{v:g} km/h{wrote}",
                "named points: " + ", ".join(f"{k} x = {p:.4g} m" for k, p in self.points.items())] + \
            ([f"lateral plane (floor accelerations, g*phi included; {self.extra['lateral_channels']})"]
             if "lateral_channels" in self.extra else []) + \
            ([f"{self.extra['seat']}, standing on the floor at each position"] if "seat" in self.extra else [])

    def to_xarray(self):
        """:class:`xarray.DataArray` over (speed_kmh, position_m); named points in ``attrs``."""
        import xarray as xr

        return xr.DataArray(self.values, dims=("speed_kmh", "position_m"),
                            coords={"speed_kmh": self.speeds_kmh, "position_m": self.positions_m},
                            name=self.index,
                            attrs={"unit": self.unit, "track": self.track, "method": self.method,
                                   "points": ", ".join(f"{k}={v:g} m" for k, v in self.points.items())})

    def plot(self, ax=None):
        """Heat map over position × speed (:func:`railride.frequency.plots.comfort_map_plot`); returns the Axes.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure if None.
        """
        from .plots import comfort_map_plot

        return comfort_map_plot(self, ax=ax)


def map_file_names(index):
    """``(values CSV, worst-per-speed CSV, PNG)`` of the map of ``index`` (``railride map --index INDEX``).

    Parameters
    ----------
    index : str
        The index name, e.g. ``"nmv_z"``.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> map_file_names("nmv_z")
    ('map_nmv_z.csv', 'map_nmv_z_worst.csv', 'map_nmv_z.png')
    """
    return f"map_{index}.csv", f"map_{index}_worst.csv", f"map_{index}.png"


def map_positions(params, step_m=MAP_STEP_M):
    """Positions every ``step_m`` from the rear end to the front end, both ends included [m].

    The positions are ``i · step_m`` for an integer count ``i``, rounded to the step's decimals (so
    ``0.1`` gives 0.3, not 0.30000000000000004); the last one is the carbody's length when the step
    divides it (within 1e-9 of the length), else the length is appended.

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    step_m : float
        Spacing [m], ``> 0``, giving at most :data:`MAX_MAP_POSITIONS` positions.

    Raises
    ------
    InputError
        If the step is not a positive number up to the carbody's length, or gives more than
        :data:`MAX_MAP_POSITIONS` positions.

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> x = map_positions(PAPER_VEHICLE)
    >>> x.size, float(x[1]), float(x[-1])
    (107, 0.25, 26.4)
    >>> x = map_positions(PAPER_VEHICLE, 0.1)
    >>> x.size, float(x[3]), float(x[-1])
    (265, 0.3, 26.4)
    """
    step = float(step_m)
    lc = float(params.carbody_length)
    if not np.isfinite(step) or step <= 0 or step > lc:
        raise invalid("step", step_m, "m", f"> 0 and <= carbody_length = {lc:g} m")
    if lc / step > MAX_MAP_POSITIONS - 1:
        raise invalid("step", step_m, "m", f">= {lc / (MAX_MAP_POSITIONS - 1):.3g} m for carbody_length = {lc:g} m "
                      f"(at most {MAX_MAP_POSITIONS} positions)")
    count = int(np.floor(lc / step + 1e-9))
    fraction = np.format_float_positional(step, trim="-").partition(".")[2]
    x = np.round(np.arange(count + 1) * step, min(len(fraction), 12))
    if lc - x[-1] <= 1e-9 * lc:
        x[-1] = lc
        return x
    return np.append(x, lc)


def _pairs(m):
    return [(a, a) for a in range(m)] + [(a, b) for a in range(m) for b in range(a + 1, m)]


def comfort_map(params, speeds_kmh, index="nmv_z", positions_m=None, step_m=MAP_STEP_M, points=("B2", "M", "B1"),
                track="low", method="paper", engine="auto", seat=None) -> ComfortMap:
    """An index over carbody position × speed, one evaluation per speed for all positions (module notes).

    Parameters
    ----------
    params : Vehicle or VehicleParameters
    speeds_kmh : array_like
        Speeds [km/h], each > 0.
    index : str
        Any of :data:`railride.frequency.sweep.ALL_QUANTITIES` (``wz_rq``, ``wz_rc``, ``rms``,
        ``wb_rms``, ``cc_z``, ``a_zp95``, ``nmv_z``, ``a_w``, docs/theory/predicted-comfort.md; and, for a
        vehicle with a lateral set, the lateral plane's ``wz_rq_y``, ``wz_rc_y``, ``nmv``, ...,
        docs/theory/lateral-comfort.md §6).
    positions_m : array_like, optional
        Positions from the rear end [m]; default :func:`map_positions` with ``step_m``.
    step_m : float
        Spacing of the default positions [m].
    points : sequence of str
        Named points evaluated and marked as well (``M``, ``B1``, ``B2``, ``x=METRES``).
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    method : {"paper", "rms"}
        Wz form.
    engine : {"auto", "batched", "modal"}
        Solver of the receptances.
    seat : SeatTransmissibility, optional
        A seat on the floor at every position (:class:`railride.comfort.seat.SeatTransmissibility`): then
        ``index`` may be ``"nva"``, EN 12299's seated N_VA (docs/theory/lateral-comfort.md §5), a seat
        placed at each position in turn.

    Returns
    -------
    ComfortMap

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> m = comfort_map(PAPER_VEHICLE, [160.0, 200.0], "a_w", step_m=1.0)
    >>> m.values.shape, sorted(m.points)
    ((2, 28), ['B1', 'B2', 'M'])
    """
    q = str(index).lower()
    require_allowed(q, ALL_QUANTITIES + (SEATED if seat is not None else ()))
    labels, named_x, named_rows = point_rows(params, list(points)) if len(points) else ((), (), None)
    named = dict(zip(labels, (float(x) for x in named_x)))
    if positions_m is None:
        xs = map_positions(params, step_m)
    else:
        xs = np.atleast_1d(np.asarray(positions_m, dtype=float))
        if xs.ndim != 1 or xs.size == 0 or xs.size > MAX_MAP_POSITIONS:
            raise invalid("positions", f"shape {xs.shape}", "m", f"a non-empty list of at most {MAX_MAP_POSITIONS} "
                          f"positions")
        for x in xs:
            resolve_point(params, float(x))
    eng = SweepEngine(speeds_kmh, ["M"], track, method, [q], engine, seat)
    if q in LATERAL_QUANTITIES + SEATED:              # the lateral plane's own engine (frequency.lateral_sweep)
        spots = [f"x={float(x)!r}" for x in xs] + [f"x={x!r}" for x in named.values()]
        values, n_freq = lateral_indices(params, eng.speeds_kmh, spots, track, eng.method, (q,), seat=seat)
        values = values[q]
        from .lateral import lateral_channels_text

        extra = {"solver": "lateral", "n_frequencies": n_freq, "lateral_channels": lateral_channels_text(track),
                 **({"seat": seat.describe()} if q in SEATED else {})}
        return ComfortMap(eng.speeds_kmh.copy(), xs, values[:, :xs.size], q, comfort_index(q).unit, named,
                          {k: values[:, xs.size + i] for i, k in enumerate(named)}, eng.track.name, eng.method,
                          params.bending_frequency, extra)
    rows = point_rows(params, [float(x) for x in xs])[2]
    if named_rows is not None:
        rows = np.vstack([rows, named_rows])
    values, n_freq, solver_name = _evaluate(eng, params, rows, q)
    return ComfortMap(eng.speeds_kmh.copy(), xs, values[:, :xs.size], q, comfort_index(q).unit, named,
                      {k: values[:, xs.size + i] for i, k in enumerate(named)}, eng.track.name, eng.method,
                      params.bending_frequency, {"solver": solver_name, "n_frequencies": n_freq})


def _evaluate(eng, params, c_full, q):
    """``(values (nv, n_rows), n_frequencies, solver name)`` of the observation rows ``c_full``."""
    system = assemble(params, damped=True)
    cols = np.flatnonzero(np.any(c_full != 0, axis=0))                   # the coordinates the rows observe
    c = c_full[:, cols]                                                    # (nx, m)
    m = cols.size
    pairs = _pairs(m)
    qx = np.stack([c[:, a] * c[:, b] * (1.0 if a == b else 2.0) for a, b in pairs], axis=1)   # (nx, npairs)
    d = system.positions
    solver = make_solver(system, np.eye(c_full.shape[1])[cols], eng.solver, rms=eng._rms)
    grids = eng._grids(solver.poles, d, None)
    _refuse_undamped_poles(solver.poles, float(grids[0][1][-1]))
    d1, d2 = float(d[0]), float(d[1])
    out = np.empty((eng.speeds_kmh.size, c_full.shape[0]))
    for grid in grids:
        key, f, sl, idx = grid[0], grid[1], grid[2], grid[-1]
        coef = _coefficients(solver, f)                                   # docs/theory/model.md §4
        block = max(1, 500_000 // f.size)
        for start in range(0, idx.size, block):
            speeds = idx[start:start + block]
            basis, wz, rms = eng._table((key, d1, d2, speeds.tobytes()), grid, d1, d2, speeds)
            parts = np.matmul(coef, basis)                  # (nf, 2m, nv): Re, −Im of sqrt(1e4 G) H per coordinate
            out[speeds] = _index_values(eng, q, f, sl, parts, pairs, qx, wz, rms, key).T
    if not np.all(np.isfinite(out)):
        raise invalid("vehicle", "non-finite map values", "", "parameters of ordinary magnitude")
    return out, int(grids[0][1].size), solver.name


def _pair_products(parts, pairs, sl, dtype):
    """``P_ab = 1e4 G Re(H_a H_b*)`` per coordinate pair on ``f[sl]``, shape (npairs, nf[sl], nv), in
    ``dtype``, from ``parts`` (nf, 2m, nv): Re and −Im of ``sqrt(1e4 G) H`` per coordinate."""
    m = parts.shape[1] // 2
    p = parts[sl].astype(dtype, copy=dtype != parts.dtype)
    out = np.empty((len(pairs), p.shape[0], p.shape[2]), dtype=dtype)
    tmp = np.empty_like(out[0])
    for k, (a, b) in enumerate(pairs):
        np.multiply(p[:, a], p[:, b], out=out[k])
        out[k] += np.multiply(p[:, m + a], p[:, m + b], out=tmp)
    return out


def _index_values(eng, q, f, sl, parts, pairs, qx, wz, rms, key):
    """The index at every position (nx, nv) from ``parts`` (nf, 2m, nv), Re and −Im of ``sqrt(1e4 G) H``
    per coordinate: with the pair products ``P = 1e4 G Re(H_a H_b*)``, ``qx @ P`` is ``1e4 Ga`` at each
    position (SweepEngine's ``power``)."""
    nv = parts.shape[2]
    nx = qx.shape[0]
    if q in ("wz_rq", "wz_rc"):
        # Wz integrand (1e4 Ga)^{3/2} (paper form) or 1e4 Ga (rms form), as in SweepEngine
        if eng.method != "paper":
            return (qx @ np.einsum("f,afv->av", wz[0], _pair_products(parts, pairs, sl, np.float64))) \
                ** WZ_EXPONENTS[eng.method][1]
        # single precision (module notes): the integrand 1e4 G |Ha(x)|^3 on nv × nx × nf_wz values
        g32 = np.ascontiguousarray(_pair_products(parts, pairs, sl, np.float32).transpose(2, 0, 1))  # speeds first
        nfz = g32.shape[2]
        q32 = qx.astype(np.float32)
        w32 = wz[0].astype(np.float32)
        res = np.empty((nv, nx))
        step = max(1, _BLOCK_VALUES // (nfz * nx))
        for s0 in range(0, nv, step):
            y = np.matmul(q32, g32[s0:s0 + step])                         # 1e4 G |Ha(x)|², (speeds, nx, nf)
            root = np.abs(y)                                              # round-off: y < 0 at the notches
            np.sqrt(root, out=root)
            root *= y
            res[s0:s0 + step] = root @ w32
        return res.T ** WZ_EXPONENTS["paper"][1]
    ga = _pair_products(parts, pairs, slice(None), np.float64)  # 1e4 Ga per pair; rms = 2e-4 × weights: σ² = rms @ ga
    if q == "rms":
        return np.sqrt(qx @ np.einsum("f,afv->av", rms, ga))
    if q == "a_w":
        return indices_from_moments([q], None, qx @ np.einsum("f,afv->av", rms * weighting_power(q, f), ga))[q]
    wb = rms * weighting_power("wb_rms", f)
    mean = qx @ np.einsum("f,afv->av", wb, ga)                             # (nx, nv): σ_b² at each position
    if q == "wb_rms":
        return np.sqrt(mean)
    u = np.ascontiguousarray(ga.transpose(2, 0, 1))                        # (nv, npairs, nf), speeds first
    u *= wb                                                                # u sums to σ_b²
    mm = _plan_kernel(key).gram(u)                                         # (nv, npairs, npairs)
    var = np.maximum(np.einsum("xa,vab,xb->xv", qx, mm, qx, optimize=True), 0.0)
    return indices_from_moments([q], (mean, var), None)[q]
