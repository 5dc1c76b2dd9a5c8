"""The verdict for a vehicle: per point and index, the maximum over speed, where and how it rates.

:func:`vehicle_verdict` evaluates the vehicle with the study engine
(:class:`railride.frequency.sweep.SweepEngine`, the numbers of ``railride wz``)
at M, B1, B2 and at positions every ``position_step_m`` along the carbody
(one evaluation for all positions: the observation rows of
:func:`railride.model.points.observation_matrix`) and, for a described vehicle with
passengers, at every seat surface (``seat:N``), and gives, per point and
index, the maximum over speed, the speed where it occurs, and the rating on the
index's standard scale: Sperling's ride-quality and ride-comfort scales (paper
Figures 2–3, :mod:`railride.comfort.sperling`) for Wz RQ and RC; the EN 12299
comfort scale for the vertical part of the mean comfort index N_MV when the
engine evaluates it (railride/data/en12299_comfort.json: the scale of N); no scale
for the continuous comfort Cc_z (m/s², no scale railride could verify), the ISO 2631
a_w or the unweighted r.m.s. acceleration. The worst position is the carbody position
with the highest maximum, searched over the passenger area (``[vehicle] passenger_area``,
``passenger_area=``) or, by default, over the whole carbody; the verdict says which
(``Verdict.search_range_m``, ``Verdict.search_range``).

The positions are screened on every ``screen_kmh``-th km/h of the speed grid
(the maxima over speed vary slowly with position, their speeds do not); the
worst position is then evaluated on the full speed grid with M, B1 and B2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..comfort.indices import INDICES as REGISTRY
from ..comfort.indices import SEATED
from ..frequency.sweep import ALL_QUANTITIES, SweepEngine
from ..model.points import resolve_point
from ..quantities import output_position, significant
from ..track import track_spectrum
from ..units import DIMENSIONLESS

__all__ = ["INDICES", "LATERAL_VERDICT", "MAX_POSITIONS", "VERDICT_FILES", "Verdict", "check_search", "vehicle_verdict", "verdict_lines", "verdict_csv",
           "verdict_json", "write_verdict"]

MAX_POSITIONS = 1000
"""Most carbody positions a verdict screens."""

VERDICT_FILES = ("verdict.csv", "verdict.json", "verdict_positions.csv")
"""The files of a verdict (:func:`write_verdict`)."""


INDICES = {q: REGISTRY[q] for q in ("wz_rq", "wz_rc", "nmv_z", "cc_z", "a_w", "rms",
                                    "wz_rq_y", "wz_rc_y", "nmv", "nvd", "a_v", *SEATED)}
"""Every index the verdict knows (:data:`railride.comfort.indices.INDICES`: label, unit, rating scale), in the
order reported (N_VA with a seat only); it reports those the engine evaluates (:data:`railride.frequency.sweep.ALL_QUANTITIES`; the EN 12299 / ISO 2631-1
indices from the PSDs, :mod:`railride.comfort.predicted`)."""


LATERAL_VERDICT = ("wz_rq_y", "wz_rc_y", "nmv", "nvd", "a_v")
"""The lateral verdict, given beside the vertical one for a vehicle with a lateral set on a track with lateral
channels: the lateral Sperling indices, the complete EN 12299 N_MV and N_VD and the ISO 2631-1 vibration total
value (docs/theory/lateral-comfort.md), at the carbody's floor points (attached bodies have no lateral response)."""


def _available():
    return [q for q in INDICES if q in ALL_QUANTITIES and q not in LATERAL_VERDICT]


def _lateral_available(vehicle, track):
    """``(indices, channels, left_out)``: the lateral verdict's indices and the track's lateral channels in words,
    or no index and why (no lateral set: ``""``; a track without lateral channels: the reason)."""
    from ..frequency.lateral import lateral_channels_text, lateral_left_out
    from ..model.vehicle import as_vehicle

    if as_vehicle(vehicle).lateral is None:
        return (), "", ""
    why = lateral_left_out(track)
    if why is not None:
        return (), "", why
    return LATERAL_VERDICT, lateral_channels_text(track), ""


@dataclass(frozen=True)
class Verdict:
    """Per point and index: the maximum over speed, its speed and its rating; the worst position.

    Attributes
    ----------
    source : str
        Where the vehicle came from.
    track : str
        Track name.
    method : str
        Wz form (docs/theory/wz-forms.md).
    speeds_kmh : ndarray
        Speed grid of the maxima [km/h].
    indices : tuple of str
        Index names (keys of :data:`INDICES`).
    rows : tuple of dict
        One per point (M, B1, B2, every passenger's seat ``seat:N`` of a described vehicle, then
        the worst position of each index) and index:
        ``point, x_m, index, unit, max, speed_kmh_at_max, rating, scale``.
    positions_m : ndarray, shape (nx,)
        The screened carbody positions from the rear end [m].
    position_max : ndarray, shape (nx, nq)
        Maximum over the screening speeds of each index at each position.
    screen_speeds_kmh : ndarray
        The screening speeds [km/h].
    search_range_m : (float, float)
        The carbody range searched for the worst position [m from the rear end].
    search_range : {"passenger_area", "carbody"}
        Where that range comes from: ``[vehicle] passenger_area``, or the whole carbody (the default).
    lateral_channels : str
        The track's lateral channels the lateral verdict is computed on, in words (``railride wz``'s wording:
        ``"alignment erri-high (one-sided reading), cross-level erri-high (one-sided reading)"``); empty
        without a lateral verdict.
    lateral_left_out : str
        Why a vehicle with a lateral set has no lateral verdict (the track has no alignment and cross-level);
        empty otherwise.
    seat : str
        The seat N_VA is rated through (``SeatTransmissibility.describe``); empty without one.
    """

    source: str
    track: str
    method: str
    speeds_kmh: np.ndarray
    indices: tuple
    rows: tuple
    positions_m: np.ndarray
    position_max: np.ndarray
    screen_speeds_kmh: np.ndarray
    search_range_m: tuple = (0.0, math.inf)
    search_range: str = "carbody"
    lateral_channels: str = ""
    lateral_left_out: str = ""
    seat: str = ""

    @property
    def search_text(self):
        """Which range was searched for the worst position, in words.

        Examples
        --------
        >>> from railride import PAPER_VEHICLE
        >>> vehicle_verdict(PAPER_VEHICLE, speeds_kmh=[80.0], position_step_m=4.0).search_text
        'x = 0-26.4 m, the whole carbody (set [vehicle] passenger_area to search where passengers are)'
        """
        x0, x1 = self.search_range_m
        if self.search_range == "passenger_area":
            return f"x = {x0:g}-{x1:g} m, [vehicle] passenger_area"
        return f"x = {x0:g}-{x1:g} m, the whole carbody (set [vehicle] passenger_area to search where passengers are)"

    def to_pandas(self):
        """The rows as a :class:`pandas.DataFrame` (``verdict.csv``); the worst rows give the range searched."""
        import pandas as pd

        return pd.DataFrame([_output_row(r) for r in self.rows],
                            columns=["point", "x_m", "index", "unit", "max", "speed_kmh_at_max", "rating", "scale",
                                     "searched_from_m", "searched_to_m", "searched"])

    def positions_to_pandas(self):
        """Maximum over the screening speeds at each position: ``x_m`` and one column per index."""
        import pandas as pd

        return pd.DataFrame({"x_m": output_position(self.positions_m),
                             **{f"max_{q}": self.position_max[:, k] for k, q in enumerate(self.indices)}})

    def worst(self, index):
        """The row of the worst carbody position for ``index``.

        Parameters
        ----------
        index : str
            A name of :attr:`indices`.

        Returns
        -------
        dict
        """
        return next(r for r in self.rows if r["index"] == index and r["point"].startswith("worst"))

    def plot(self, ax=None):
        """The maximum of Wz over speed along the carbody (:func:`railride.paper.plots.verdict_plot`)."""
        from .plots import verdict_plot

        return verdict_plot(self, ax=ax)

    def to_dict(self):
        """JSON-able summary (``verdict.json``)."""
        lateral = ({"lateral_channels": self.lateral_channels} if self.lateral_channels else {}) | (
            {"lateral_left_out": self.lateral_left_out} if self.lateral_left_out else {}) | (
            {"seat": self.seat} if self.seat else {})
        return {"source": self.source, "track": self.track, **lateral, "method": self.method,
                "speeds_kmh": {"min": float(self.speeds_kmh[0]), "max": float(self.speeds_kmh[-1]),
                               "n": int(self.speeds_kmh.size)},
                "indices": {q: {"label": INDICES[q].label, "unit": INDICES[q].unit, "scale": INDICES[q].scale}
                            for q in self.indices},
                "rows": [{k: (float(v) if isinstance(v, (float, np.floating)) else v)
                          for k, v in _output_row(r).items()} for r in self.rows],
                "positions": {"x_m": output_position(self.positions_m).tolist(),
                              "searched_m": [output_position(v) for v in self.search_range_m],
                              "searched": self.search_range,
                              "screen_speed_step_kmh": float(np.diff(self.screen_speeds_kmh[:2])[0])
                              if self.screen_speeds_kmh.size > 1 else None,
                              **{f"max_{q}": self.position_max[:, k].tolist() for k, q in enumerate(self.indices)}}}


_POSITION_KEYS = ("x_m", "searched_from_m", "searched_to_m")


def _output_row(row):
    """A verdict row as tables and JSON give it: its positions rounded (:func:`railride.quantities.output_position`:
    B2's 3.6999999999999993 m is written 3.7)."""
    return {k: (output_position(v) if k in _POSITION_KEYS else v) for k, v in row.items()}


def _seats(vehicle):
    """The ``seat:N`` points of a described vehicle's passengers (none for the paper's coach)."""
    from ..model.vehicle import build_model

    return [n for n in build_model(vehicle).named_points if n.lower().startswith("seat:")]


def _positions(start, end, step):
    xs = start + np.arange(0.0, end - start + 1e-9, step)
    if end - xs[-1] > 1e-9:
        xs = np.append(xs, end)
    return np.round(xs, 9)


def check_search(vehicle, position_step_m, passenger_area=None):
    """The position step and the carbody range a verdict searches, checked (before any work or output).

    Parameters
    ----------
    vehicle : Vehicle or VehicleParameters
    position_step_m : float
        Spacing of the carbody positions screened [m]: finite, > 0, at most :data:`MAX_POSITIONS` positions.
    passenger_area : (float, float), optional
        Carbody range searched [m from the rear end]; default the whole carbody.

    Returns
    -------
    (float, (float, float))
        The step [m] and the range ``(x0, x1)`` [m].

    Raises
    ------
    InputError
        One line naming the value and what is allowed.

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> check_search(PAPER_VEHICLE, 0.5)
    (0.5, (0.0, 26.4))
    """
    from ..config import check_passenger_area
    from ..errors import InputError, invalid

    try:
        step = float(position_step_m)
    except (TypeError, ValueError):
        raise invalid("position step", repr(position_step_m), "m", "a finite number > 0") from None
    if not math.isfinite(step) or step <= 0:
        raise invalid("position step", position_step_m, "m", "a finite number > 0")
    length = vehicle.carbody_length
    x0, x1 = (0.0, length) if passenger_area is None else check_passenger_area(passenger_area, length, InputError)
    if (x1 - x0) / step > MAX_POSITIONS:
        raise invalid("position step", step, "m", f">= {(x1 - x0) / MAX_POSITIONS:.4g} m (at most "
                      f"{MAX_POSITIONS} positions along the {x1 - x0:g} m searched, {x0:g}-{x1:g} m)")
    return step, (x0, x1)


def vehicle_verdict(vehicle, track="low", speeds_kmh=None, method="paper", position_step_m=0.25, screen_kmh=5.0,
                    source="", passenger_area=None, seat=None):
    """The verdict for ``vehicle``: per point and index, max over speed, its speed, its rating; the worst position.

    Parameters
    ----------
    vehicle : Vehicle or VehicleParameters
    track : str or spectrum
        A library name (``"low"``, ``"erri-low"``, ``"fra-4"``, …; :func:`railride.track.spectra.spectrum_names`)
        or any spectrum of :mod:`railride.track`.
    speeds_kmh : array_like, optional
        Speed grid [km/h]; default 20–250 km/h every 1 km/h (the reproduction's).
    method : {"paper", "rms"}
        Wz form (docs/theory/wz-forms.md).
    position_step_m : float
        Spacing of the carbody positions screened [m] (> 0, at most :data:`MAX_POSITIONS`
        positions), both ends included.
    screen_kmh : float
        Speed step of the screening [km/h]: every ``ceil(screen_kmh / step)``-th speed of the grid.
    source : str
        Where the vehicle came from, for the summary.
    passenger_area : (float, float), optional
        Carbody range ``(x0, x1)`` [m from the rear end], ``0 <= x0 < x1 <= carbody_length``,
        searched for the worst position (``[vehicle] passenger_area``); default the whole carbody.
    seat : SeatTransmissibility, optional
        A seat standing on the floor (:class:`railride.comfort.seat.SeatTransmissibility`): EN 12299's seated
        N_VA joins the lateral verdict, at M, B1, B2 and its worst position (a vehicle with a lateral set on a
        track with lateral channels; otherwise one line says why).

    Returns
    -------
    Verdict

    Examples
    --------
    >>> from railride import PAPER_VEHICLE
    >>> v = vehicle_verdict(PAPER_VEHICLE, speeds_kmh=[80.0, 160.0], position_step_m=2.0)
    >>> row = v.to_pandas().query("point == 'M' and index == 'wz_rq'").iloc[0]
    >>> str(row.rating), float(row.speed_kmh_at_max)
    ('good', 80.0)
    """
    speeds = np.arange(20.0, 250.0 + 1e-9, 1.0) if speeds_kmh is None else np.asarray(speeds_kmh, dtype=float)
    step, (x0, x1) = check_search(vehicle, position_step_m, passenger_area)
    search = "carbody" if passenger_area is None else "passenger_area"
    indices = _available()
    spec = track_spectrum(track)
    xs = _positions(x0, x1, step)
    grid_step = float(np.min(np.diff(speeds))) if speeds.size > 1 else 1.0
    stride = max(1, int(math.ceil(float(screen_kmh) / grid_step - 1e-9)))
    screen = speeds[::stride]
    if screen[-1] != speeds[-1]:
        screen = np.append(screen, speeds[-1])
    lateral, channels, left_out = _lateral_available(vehicle, track)
    if seat is not None:
        if not lateral:
            from ..errors import invalid

            why = left_out or ("the vehicle has no lateral set ([lateral.*] sections; railride params --preset "
                               "paper-lateral prints one)")
            raise invalid("seat", repr(seat.name), "", f"a vehicle with a lateral set on a track with alignment and "
                          f"cross-level: N_VA needs the seat pan's lateral acceleration ({why})")
        lateral = lateral + SEATED
    scan = SweepEngine(screen, [f"x={x:.9g}" for x in xs], spec, method, indices).evaluate(vehicle)[0]
    if lateral:                                 # the lateral plane takes every channel of the track given
        scan = np.concatenate([scan, SweepEngine(screen, [f"x={x:.9g}" for x in xs], track, method,
                                                 lateral, seat=seat).evaluate(vehicle)[0]], axis=2)
    position_max = scan.max(axis=0)                                            # (nx, nq)
    worst = [int(np.argmax(position_max[:, k])) for k in range(len(indices) + len(lateral))]
    named = ["M", "B1", "B2"] + _seats(vehicle)
    extra = sorted(set(worst))
    points = named + [f"x={xs[i]:.9g}" for i in extra]
    values = SweepEngine(speeds, points, spec, method, indices).evaluate(vehicle)[0]   # (nv, npts, nq)
    if lateral:                                 # floor points only: a seat's lateral values are not computed
        floor = [p for p in points if not p.lower().startswith("seat:")]
        side = SweepEngine(speeds, floor, track, method, lateral, seat=seat).evaluate(vehicle)[0]
        full = np.full(values.shape[:2] + (len(lateral),), np.nan)
        full[:, [points.index(p) for p in floor]] = side
        values = np.concatenate([values, full], axis=2)
    rows = []

    def row(label, x, k, q):
        j = points.index(label if label in named else f"x={x:.9g}")
        curve = values[:, j, k]
        m = int(np.argmax(curve))
        worst_row = label not in named
        return {"point": label, "x_m": float(x), "index": q, "unit": INDICES[q].unit,
                "max": float(curve[m]), "speed_kmh_at_max": float(speeds[m]),
                "rating": INDICES[q].rate(curve[m]), "scale": INDICES[q].scale,
                "searched_from_m": x0 if worst_row else None, "searched_to_m": x1 if worst_row else None,
                "searched": search if worst_row else None}

    for k, q in enumerate(tuple(indices) + lateral):
        for p in named:
            if q in lateral and p.lower().startswith("seat:"):
                continue
            rows.append(row(p, resolve_point(vehicle, p)[1], k, q))
        x = float(xs[worst[k]])
        rows.append(row(f"worst x={x:g}", x, k, q))
    return Verdict(source, spec.name, method, speeds, tuple(indices) + lateral, tuple(rows), xs, position_max,
                   screen, (x0, x1), search, channels, left_out, seat.describe() if seat is not None else "")


def verdict_lines(verdict):
    """A few lines for the terminal: per index the maxima at M, B1, B2 and the worst position; before the
    lateral indices, the track's lateral channels (``Verdict.lateral_channels``).

    Each maximum is printed to three significant figures (:func:`railride.quantities.significant`:
    ``2.50``, ``0.160``); the JSON and CSV keep every digit.

    Parameters
    ----------
    verdict : Verdict

    Returns
    -------
    list of str
    """
    v = verdict.speeds_kmh
    out = [f"verdict{' for ' + verdict.source if verdict.source else ''}: track {verdict.track}, "
           f"{v[0]:g}-{v[-1]:g} km/h, Wz {verdict.method} form; max over speed (at km/h) and rating; "
           f"worst position searched over {verdict.search_text}"]
    top = False
    for q in verdict.indices:
        if q == LATERAL_VERDICT[0] and verdict.lateral_channels:
            out.append(f"  lateral plane (floor accelerations, g*phi included; {verdict.lateral_channels}):")
        if q in SEATED and verdict.seat:
            out.append(f"  seated ({verdict.seat}; the seat on the floor at each point, not loading it):")
        parts = []
        for r in verdict.rows:
            if r["index"] != q:
                continue
            rating = f", {r['rating']}" if r["rating"] else ""
            where = r["point"].replace("worst ", "worst at ") + (" m" if r["point"].startswith("worst") else "")
            edge = "*" if r["speed_kmh_at_max"] == v[-1] and v.size > 1 else ""
            top = top or bool(edge)
            parts.append(f"{where} {significant(r['max'])} ({r['speed_kmh_at_max']:g}{edge}{rating})")
        unit = "" if INDICES[q].unit == DIMENSIONLESS else f" [{INDICES[q].unit}]"
        out.append(f"  {INDICES[q].label}{unit}: " + "; ".join(parts))
    if top:
        out.append(f"  * at the highest speed computed, {v[-1]:g} km/h: the maximum may lie above it")
    return out


def verdict_csv(verdict):
    """``verdict.csv`` as UTF-8 bytes (every float exact).

    Parameters
    ----------
    verdict : Verdict

    Returns
    -------
    bytes
    """
    from ..io.tables import csv_bytes

    return csv_bytes(verdict.to_pandas())


def verdict_json(verdict):
    """``verdict.json`` as UTF-8 bytes.

    Parameters
    ----------
    verdict : Verdict

    Returns
    -------
    bytes
    """
    import json

    return (json.dumps(verdict.to_dict(), indent=1, ensure_ascii=False, allow_nan=False) + "\n").encode("utf-8")


def write_verdict(writer, verdict):
    """Stage :data:`VERDICT_FILES` in ``writer`` (an :class:`railride.io.outputs.OutputWriter`; commit is the caller's).

    Parameters
    ----------
    writer : OutputWriter
    verdict : Verdict
    """
    from ..io.tables import csv_bytes

    writer.add("verdict.csv", verdict_csv(verdict))
    writer.add("verdict.json", verdict_json(verdict))
    writer.add("verdict_positions.csv", csv_bytes(verdict.positions_to_pandas()))
