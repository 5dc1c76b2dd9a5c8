"""Benchmark: the 3-D comfort sweep and the lateral comfort map (issue 22 §7).

On the coach ``preset("paper-lateral")``, 20-250 km/h in 1 km/h steps (231 speeds), the default track ``low``
(its level and erri-high's alignment and cross-level), Wz paper form, in one run:

- **the vertical sweep of today**: ``speed_sweep`` at M, B1, B2 with every vertical index (Wz RQ, RC, RMS and
  the EN 12299 / ISO 2631-1 vertical indices);
- **the 3-D sweep**: the same call asking every index of both planes (the vertical ones and
  ``railride.comfort.indices.LATERAL``: lateral Wz and r.m.s., N_MV, N_VD, Cc, a_P95, a_w, a_v); the issue's
  target is <= 3x the vertical sweep;
- **the lateral comfort map**: ``comfort_map`` of ``wz_rc_y`` over the default 107 positions (0.25 m) and the
  231 speeds, against the lateral 3-point sweep of the same index (target <= 2x), and against the
  straightforward map: every position solved on its own (``lateral_indices`` three positions at a time, the
  direct path; frequency.lateral_sweep notes).

- **where the lateral plane's time goes**: the poles and plans, the split engine's speed-free part (on the union
  of the groups' grids) and its per-(frequency, speed) part, each timed on its own.

The lateral plane's plans are segmented (the resonance rule only around the sharp peaks) and grouped by the
ripple rule's base step (docs/theory/grid-rules.md, "The lateral plane's plan").

Each engine is called once before timing (plans and kernels cached as a study's repeated sets would find them).
One BLAS thread; best and median of repeats; the load average is printed.

Run: ``python benchmarks/bench_lateral_comfort.py``
"""

import os
import time

import numpy as np
from threadpoolctl import threadpool_limits

from railride.comfort.indices import LATERAL, VERTICAL
from railride.comfort.predicted import INDICES as PREDICTED
from railride.frequency.comfort_map import comfort_map, map_positions
from railride.frequency.grid import frequency_plan
from railride.frequency.lateral import floor_psd_sweep
from railride.frequency.lateral_sweep import lateral_indices, lateral_plans
from railride.frequency.sweep import speed_sweep
from railride.model.assembly import assemble
from railride.model.matrices import state_space
from railride.vehicle_file import preset

SPEEDS = np.arange(20.0, 251.0, 1.0)
POINTS = ("M", "B1", "B2")


def timed(fn, repeat):
    fn()
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times)), out


def straightforward_map(coach, xs):
    """Every position on its own: three at a time through the direct path (no interpolation in x), on the
    same plans (each call makes them again)."""
    spots = [f"x={float(x)!r}" for x in xs]
    return np.concatenate([lateral_indices(coach, SPEEDS, spots[k:k + 3], quantities=("wz_rc_y",))[0]
                           ["wz_rc_y"] for k in range(0, len(spots), 3)], axis=1)


def uniform_plan(coach):
    """The plan before segmenting: the vertical plane's rule (the resonance rule over the whole band, one plan)
    on every speed's lateral poles and the vertical poles."""
    s = coach.lateral_system()
    poles = np.linalg.eigvals(s.state_matrices(SPEEDS / 3.6))
    vertical = np.linalg.eigvals(state_space(assemble(coach))[0])
    return frequency_plan(np.concatenate([poles.ravel(), vertical]), float(np.ptp(s.input_positions)),
                          float(SPEEDS.min() / 3.6))


def breakdown(coach, groups, repeat=5):
    """Where the lateral plane's time goes (best of ``repeat``, ms): the poles and plans; the split engine's
    speed-free part on the union of the groups' grids (one speed: its per-speed part is 1/219 of the rest); the
    per-(frequency, speed) part of every group."""
    union = np.unique(np.concatenate([p.grid()[0] for p, _ in groups]))
    plans = timed(lambda: lateral_plans(coach, SPEEDS), repeat)[0]
    free = timed(lambda: floor_psd_sweep(coach, SPEEDS[:1], POINTS, "low", "y", union), repeat)[0]
    pairs = sum(p.n_frequencies * idx.size for p, idx in groups)
    both = sum(timed(lambda p=p, idx=idx: floor_psd_sweep(coach, SPEEDS[idx], POINTS, "low", "y", p.grid()[0]),
                     repeat)[0] for p, idx in groups)
    alone = sum(timed(lambda p=p, idx=idx: floor_psd_sweep(coach, SPEEDS[idx[:1]], POINTS, "low", "y",
                                                           p.grid()[0]), repeat)[0] for p, idx in groups)
    return plans, free, both - alone, union.size, pairs


def main():
    coach = preset("paper-lateral")
    vertical = [q for q in VERTICAL if q in PREDICTED]
    xs = map_positions(coach)
    old = uniform_plan(coach)
    groups = lateral_plans(coach, SPEEDS)
    with threadpool_limits(limits=1, user_api="blas"):
        alone = timed(lambda: lateral_indices(coach, SPEEDS, POINTS), 5)
        before = timed(lambda: lateral_indices(coach, SPEEDS, POINTS, plan=old), 3)
        vert = timed(lambda: speed_sweep(coach, SPEEDS, POINTS, indices=vertical), 7)
        both = timed(lambda: speed_sweep(coach, SPEEDS, POINTS, indices=vertical + list(LATERAL)), 5)
        three = timed(lambda: speed_sweep(coach, SPEEDS, POINTS, indices=["wz_rc_y"]), 5)
        cmap = timed(lambda: comfort_map(coach, SPEEDS, "wz_rc_y", points=()), 3)
        slow = timed(lambda: straightforward_map(coach, xs), 1)
        plans, free, loop, n_union, pairs = breakdown(coach, groups)
    diff = float(np.max(np.abs(cmap[2].values - slow[2]) / slow[2]))
    print(f"3-D comfort: {SPEEDS.size} speeds, the coach paper-lateral on track low; one BLAS thread; "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"  vertical sweep, M/B1/B2, {len(vertical) + 3} vertical indices: {vert[0] * 1e3:8.1f} ms best, "
          f"{vert[1] * 1e3:8.1f} ms median")
    print(f"  3-D sweep, M/B1/B2, {len(vertical) + 3 + len(LATERAL)} indices of both planes: {both[0] * 1e3:8.1f} ms "
          f"best, {both[1] * 1e3:8.1f} ms median   ratio {both[0] / vert[0]:.1f} x (target <= 3 x)")
    sizes = ", ".join(f"{p.n_frequencies} ({idx.size} speeds)" for p, idx in groups)
    print(f"  the lateral indices alone (13): segmented plans {alone[0] * 1e3:8.1f} ms best (frequencies {sizes}); "
          f"one uniform plan, the resonance rule over the whole band ({old.n_frequencies} frequencies): "
          f"{before[0] * 1e3:8.1f} ms   speed-up {before[0] / alone[0]:.1f} x")
    print(f"  where the lateral plane's time goes: poles and plans {plans * 1e3:.1f} ms (the state matrix's eigenvalues "
          f"at {SPEEDS.size} speeds); the split engine's speed-free part on the union of the plans "
          f"({n_union} frequencies: Z0 solves and the 8 x 8 eigen-decompositions) {free * 1e3:.1f} ms; its "
          f"per-(frequency, speed) part ({pairs} pairs) {loop * 1e3:.1f} ms. The first two alone are "
          f"{(plans + free) / vert[0]:.1f} x the vertical sweep")
    print(f"  lateral 3-point sweep (wz_rc_y): {three[0] * 1e3:8.1f} ms best")
    print(f"  lateral map, {xs.size} positions x {SPEEDS.size} speeds (wz_rc_y): {cmap[0] * 1e3:8.1f} ms best, "
          f"{cmap[1] * 1e3:8.1f} ms median   ratio to the 3-point sweep {cmap[0] / three[0]:.2f} x (target <= 2 x)")
    print(f"  straightforward map (every position solved on its own): {slow[0]:8.2f} s   speed-up "
          f"{slow[0] / cmap[0]:.0f} x, max rel. difference {diff:.1e}")


if __name__ == "__main__":
    main()
