"""Eigenvalue stability of the lateral plane: root locus, linear critical speed, maps.

For each speed V the lateral system ``M q̈ + (C_s + C_c/V) q̇ + K q = 0``
(:mod:`railride.model.lateral`) has the eigenvalues ``s`` of its first-order matrix ``A(V)``
(docs/theory/stability.md §3). All speeds are solved at once: the matrices are stacked with the
speed axis first and passed to one batched ``numpy.linalg.eig``.

- **Modes.** Of each complex-conjugate pair one eigenvalue is kept, ``Im s ≥ 0``; a real
  eigenvalue (an overdamped motion) is kept as it is. Its frequency is ``|Im s|/(2π)`` [Hz]
  and its damping ratio ``ζ = -Re s/|s|`` [-]. Each mode is named by the coordinate that holds
  most of its kinetic energy, ``M_ii |v_i|²`` (the mass-weighted shape, so that a light body
  cannot claim a heavy body's mode; a vehicle's two bogies' modes in pairs, by their relative
  phase, docs/theory/stability.md §9, :func:`mode_names`), and followed from one speed to the next by an optimal
  assignment (:func:`scipy.optimize.linear_sum_assignment`) on the mass-weighted modal
  assurance criterion and the distance between eigenvalues.
- **Linear critical speed.** The lowest speed at which the largest real part of any eigenvalue
  crosses zero (a damping ratio crossing zero), bracketed on the speed grid and refined by
  Brent's method to 0.01 km/h; the hunting frequency and wavelength are those of the crossing
  eigenvalue. A system unstable at the grid's first speed, or stable at all of them, is
  reported as such (:class:`CriticalSpeed`), not as an error. A window of instability narrower
  than the grid's step can be missed: choose the step accordingly.
- **Certified stable intervals.** The bracket is the first grid speed with an eigenvalue of
  positive real part, but not every grid speed needs its eigenvalues. Only the creep damping
  ``C_c/V`` depends on speed, so ``A(V) = A_∞ + t A_1`` is affine in ``t = 1/V``. Let a
  stable ``A(V_k) = X Λ X⁻¹ + R X⁻¹`` (``R = A X - X Λ``, the residual of the computed
  eigenvectors). An eigenvalue ``s`` of ``A(V_k) + δ A_1`` with ``Re s ≥ 0`` makes
  ``I - (sI - Λ)⁻¹ (δ B + F)`` singular, ``B = X⁻¹ A_1 X``, ``F = X⁻¹ R``; since
  ``|s - λ_i| ≥ -Re λ_i`` there, that needs ``ρ(D (|δ| |B| + |F|)) ≥ 1``,
  ``D = diag(1/(-Re λ_i))`` (the spectral radius of a matrix is at most that of its absolute
  values, and grows with them). For any positive vector ``p``,
  ``ρ(N) ≤ max_i (N p)_i / p_i`` (Collatz–Wielandt), so every speed with
  ``|δ| < (1 - max_i (D|F|p)_i/p_i) / max_i (D|B|p)_i/p_i`` is stable; ``p`` is a few power
  iterations towards the Perron vector of ``D|B|``, and 90 % of that radius is used (slack for
  the round-off of the computed quantities). The grid is walked upwards: the next speed solved
  is placed half the last radius beyond the first speed not yet certified, so that its
  interval reaches back to it; a speed found unstable halves that distance. The index found is
  the one that solving every grid speed gives; near a crossing, where the radius shrinks to
  nothing, the sign of the largest real part is taken from the eigenvalues alone
  (``numpy.linalg.eigvals``, as at every speed without the intervals).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment

from .._validate import number
from ..errors import ParameterError

__all__ = [
    "RootLocus",
    "root_locus",
    "CriticalSpeed",
    "critical_speed",
    "critical_speed_below",
    "StabilityMap",
    "stability_map",
    "mode_names",
    "damping_and_critical_speed",
]

KMH = 1.0 / 3.6
"""One km/h in m/s."""

_IMAG_TOL = 1e-9
"""An eigenvalue whose imaginary part is below this share of its magnitude is real (an overdamped motion)."""

_REFINE_KMH = 0.01
"""Brent's tolerance on the critical speed [km/h] (the result is bracketed to well within 0.1 km/h)."""


def _eig(system, speeds_ms):
    """Eigenvalues ``(n_v, 2n)`` and right eigenvectors ``(n_v, 2n, 2n)`` at every speed, one batched solve."""
    return np.linalg.eig(system.state_matrices(speeds_ms))


def _max_real(system, speed_ms):
    return float(np.max(np.linalg.eigvals(system.state_matrices([speed_ms])[0]).real))


_CERTIFIED_SHARE = 0.9
"""Share of a certified stable interval that is used (module notes): slack for round-off."""

_MARGINAL = 1e-6
"""A largest real part above ``-_MARGINAL`` × the largest eigenvalue modulus is near marginal: its sign is
taken from ``numpy.linalg.eigvals`` (the plain per-speed computation), not from ``numpy.linalg.eig``."""

_POWER_STEPS = 4
"""Power iterations towards the Perron vector of ``D|B|`` for the certified interval (module notes)."""


def _stable_radius(a, a1, w, x):
    """Certified half-width ``|δ|`` [s/m] of stable matrices ``a + δ a1`` about the stable ``a`` (module notes).

    ``w`` and ``x`` are the eigenvalues and right eigenvectors of ``a``; 0 when nothing is certified
    (eigenvectors singular, or their residual too large).
    """
    m = w.size
    try:
        y = np.linalg.solve(x, np.hstack([a1 @ x, a @ x - x * w]))
    except np.linalg.LinAlgError:
        return 0.0
    d = -w.real
    nb = np.abs(y[:, :m]) / d[:, None]
    nf = np.abs(y[:, m:]) / d[:, None]
    p = np.ones(m)
    best = 0.0
    with np.errstate(all="ignore"):     # eigenvectors near singular: inf or NaN, nothing certified
        for _ in range(_POWER_STEPS):
            q = nb @ p
            rb, rf = np.max(q / p), np.max((nf @ p) / p)
            if not (np.isfinite(rb) and np.isfinite(rf)):
                return best
            if rb == 0.0:               # no speed dependence left
                return np.inf if rf < 1.0 else 0.0
            if rf < 1.0:
                best = max(best, (1.0 - rf) / rb)
            p = q / q.max() + 1e-6      # strictly positive: the bounds hold for any positive vector
    return best


def _first_unstable(system, v):
    """Index of the first grid speed ``v`` [km/h] with an eigenvalue of positive real part, else ``v.size``.

    Speeds covered by the certified stable interval of a solved speed are not solved (module notes).
    Returns the index and the number of speeds solved.
    """
    a = system.state_matrices(v * KMH)
    t = 1.0 / (v * KMH)
    a1 = (a[0] - a[-1]) / (t[0] - t[-1]) if v.size > 1 else None
    stable = np.zeros(v.size, dtype=bool)
    limit = v.size              # the lowest index known to be unstable (v.size: none yet)
    reach = 0.0                 # where to solve next: this far in 1/V beyond the first uncertified speed
    first = solved = 0
    while first < limit:
        probe = int(np.searchsorted(-t, reach - t[first], side="left")) - 1
        probe = min(max(probe, first), limit - 1)
        w, x = np.linalg.eig(a[probe])
        solved += 1
        growth = np.max(w.real)
        if growth > -_MARGINAL * np.max(np.abs(w)):
            growth = np.max(np.linalg.eigvals(a[probe]).real)
        if growth > 0:
            limit = probe
            reach = 0.5 * (t[first] - t[probe])
            continue
        radius = _CERTIFIED_SHARE * _stable_radius(a[probe], a1, w, x) if a1 is not None and growth < 0 else 0.0
        stable |= np.abs(t - t[probe]) < radius
        stable[probe] = True
        first = int(np.argmin(stable)) if not stable.all() else v.size
        reach = 0.5 * radius
    return limit, solved


def mode_names(system, shapes, eigenvalues, speed_ms, numbered=True):
    """The name of each mode by its motion (module notes; docs/theory/stability.md §9).

    A mode is named by the body and coordinate that hold most of its kinetic energy,
    ``M_ii |v_i|²`` (``"frame lateral"``, ``"leading wheelset yaw"``); a body's elastic coordinate
    ``NAME.mode K``, whose share is its modal mass times ``|q_k|²``, names it by the mode's kind
    (``"carbody lateral bending"``, ``"carbody torsion"``); an overdamped one (a real eigenvalue)
    gets ``"(overdamped)"``. The words for the motion:

    - a body with a roll coordinate whose lateral displacement and roll each hold at least
      a fifth of their joint energy *sways*: a *lower sway* if its roll centre ``h + y/φ`` is
      below the centre of mass, an *upper sway* above (Iwnicki (ed.), *Handbook of Railway
      Vehicle Dynamics*, 2006, ch. 9: the body modes of a passenger coach); with less of
      either, the motion is its ``lateral`` or its ``roll``;
    - a wheelset mode whose wavelength ``V/f`` lies within a factor 2 of the single wheelset's
      Klingel wavelength (``system.wheelset_wavelength``) is the wheelset's *kinematic* mode.

    A vehicle with two bogies (two bodies of one name numbered 1 and 2, ``bogie 1`` in front,
    each with the bodies nearest it along the track, its wheelsets) has its bogies' modes in
    pairs. A mode whose energy the two bogies share, each at least a quarter, is named by the
    part of a bogie (``bogie frame``, ``leading wheelsets``, ``trailing wheelsets``) and the
    relative phase ``Δφ = arg(q₁/q₂)`` of that coordinate in the two bogies: ``in phase``
    (``|Δφ| ≤ 45°``), ``anti-phase`` (``|Δφ| ≥ 135°``), else ``leading bogie first`` (the front
    bogie's motion ahead in time, ``Δφ > 0``) or ``trailing bogie first``; a mode one bogie
    holds alone is named by its bodies' own names (``"wheelset 3 lateral"``).

    Of the oscillatory modes whose wavelength ``V/f`` lies within a factor 2 of the system's
    kinematic (Klingel) wavelength, the least damped is its hunting mode
    (``system.hunting_name``): with finite creep coefficients the hunting wavelength is longer
    than Klingel's, by some 20 % for the textbook wheelset at its critical speed. On a
    vehicle with two bogies, every mode in that band with the hunting mode's motion is a
    hunting mode too (the other bogie's), each named ``system.hunting_name`` and the phase of
    the two bogie frames' yaw (``"bogie hunting, in phase"``). Repeated names are numbered in
    the order given.

    Parameters
    ----------
    system : LateralSystem
        The system the shapes belong to.
    shapes : numpy.ndarray
        Displacement parts of the eigenvectors, shape ``(n_dof, n_modes)``.
    eigenvalues : numpy.ndarray
        The modes' eigenvalues [rad/s], shape ``(n_modes,)``.
    speed_ms : float
        The speed they belong to [m/s].
    numbered : bool
        Number repeated names (``"frame lateral 1"``, ``"frame lateral 2"``).

    Returns
    -------
    list of str
    """
    shapes = np.asarray(shapes)
    s = np.asarray(eigenvalues)
    energy = _energy(system, shapes)
    hunting = _hunting(system, s, speed_ms)
    votes = np.zeros(s.size, dtype=int)
    if hunting is not None:
        votes[hunting] = 1
    names, _ = _names(system, energy, shapes, s, np.full(s.size, float(speed_ms)), votes)
    return _numbered(names) if numbered else names


def _energy(system, shapes):
    """Each coordinate's share of each mode's kinetic energy ``M_ii |v_i|²``, shape ``(n_dof, n_modes)``."""
    e = np.real(np.diag(system.M))[:, None] * np.abs(shapes) ** 2
    total = e.sum(axis=0, keepdims=True)
    return e / np.where(total > 0, total, 1.0)


_WORDS = {"y": "lateral", "roll": "roll", "yaw": "yaw"}

_MODE_WORDS = {"lateral": "lateral bending", "torsion": "torsion"}
"""Name of a mode dominated by a body's elastic coordinate (``carbody.mode K``), by the mode's kind."""

_SWAY_SHARE = 0.2
"""A body sways when its lateral displacement and its roll each hold at least this share of their energy."""

_SHARED = 0.1
"""A mode of both bogies: each bogie holds at least this share of the two bogies' energy (amplitudes within a
factor 3)."""

_IN_PHASE_DEG, _ANTI_PHASE_DEG = 45.0, 135.0
"""Relative phase of the two bogies: in phase up to the first [deg], anti-phase from the second."""


@dataclass(frozen=True)
class _Bogies:
    """The two bogies of a vehicle: each body's bogie (0 the front one) and its part (``bogie frame``, ...)."""

    unit: dict
    part: dict
    partner: dict
    frames: tuple


def _bogies(system):
    """The vehicle's two bogies (:func:`mode_names`), or None for a system without two like bogies."""
    groups = {}
    for b in system.bodies:
        base, _, number = b.name.rpartition(" ")
        if base and number.isdigit():
            groups.setdefault(base, []).append(b)
    pairs = [base for base, members in groups.items() if len(members) == 2]
    if len(pairs) != 1:
        return None
    base = pairs[0]
    frames = sorted(groups[base], key=lambda b: -b.x)
    if frames[0].x == frames[1].x:
        return None
    unit = {frames[0].name: 0, frames[1].name: 1}
    part = {frames[0].name: f"{base} frame", frames[1].name: f"{base} frame"}
    for other, members in groups.items():
        if other == base:
            continue
        for b in members:
            u = min((0, 1), key=lambda k: abs(b.x - frames[k].x))
            unit[b.name] = u
            part[b.name] = f"{'leading' if b.x > frames[u].x else 'trailing'} {other}s"
    partner = {}
    for name, u in unit.items():
        match = [m for m, v in unit.items() if v != u and part[m] == part[name]]
        if len(match) != 1:
            return None
        partner[name] = match[0]
    return _Bogies(unit=unit, part=part, partner=partner, frames=(frames[0].name, frames[1].name))


def _phase(system, shape, front, rear, coord, bogies):
    """The words of the relative phase ``arg(q_front/q_rear)`` of ``coord`` in the two bogies (:func:`mode_names`)."""
    a = shape[system.coordinates.index(f"{front}.{coord}")]
    b = shape[system.coordinates.index(f"{rear}.{coord}")]
    if a == 0 or b == 0:
        return None
    d = abs(np.degrees(np.angle(a / b)))
    if d <= _IN_PHASE_DEG:
        return "in phase"
    if d >= _ANTI_PHASE_DEG:
        return "anti-phase"
    base = bogies.part[bogies.frames[0]].removesuffix(" frame")
    return f"{'leading' if np.angle(a / b) > 0 else 'trailing'} {base} first"


def _describe(system, bogies, energy, shape, eigenvalue, speed_ms, real=None):
    """``(name, motion)`` of one mode by its motion (:func:`mode_names`); ``motion`` the ``(part, coordinate)``
    it is named by, and whether the two bogies share it; ``real``: overdamped (default: ``eigenvalue`` is real)."""
    coords = system.coordinates
    z = complex(eigenvalue)
    if real is None:
        real = abs(z.imag) <= _IMAG_TOL * max(abs(z), 1.0)
    tail = " (overdamped)" if real else ""
    dominant = int(np.argmax(energy))
    body, coord = coords[dominant].rsplit(".", 1)
    if coord.startswith("mode "):
        number = int(coord.split(" ")[1])
        kind = next(m.kind for b in system.bodies if b.name == body for m in b.modes if m.number == number)
        return f"{body} {_MODE_WORDS[kind]}" + tail, (body, coord, False)
    share = 0.0
    if bogies is not None and body in bogies.unit:
        per = np.zeros(2)
        for i, c in enumerate(coords):
            b = c.rsplit(".", 1)[0]
            if b in bogies.unit:
                per[bogies.unit[b]] += energy[i]
        share = per.min() / per.sum() if per.sum() > 0 else 0.0
    if share >= _SHARED:            # both bogies: the part, its coordinate over both, their phase
        part = bogies.part[body]
        members = [b for b in bogies.unit if bogies.part[b] == part]
        per_coord = {}
        for i, c in enumerate(coords):
            b, q = c.rsplit(".", 1)
            if b in members:
                per_coord[q] = per_coord.get(q, 0.0) + energy[i]
        coord = max(per_coord, key=per_coord.get)
        front = next(b for b in members if bogies.unit[b] == 0)
        motion = _motion(system, members, coord, per_coord, shape, z, real, speed_ms)
        phase = _phase(system, shape, front, bogies.partner[front], coord, bogies)
        name = f"{part} {motion}" + (f", {phase}" if phase else "")
        return name + tail, (part, coord, True)
    per_coord = {c.rsplit(".", 1)[1]: energy[i] for i, c in enumerate(coords) if c.rsplit(".", 1)[0] == body}
    key = (bogies.part[body] if bogies is not None and body in bogies.unit else body, coord, False)
    return f"{body} {_motion(system, [body], coord, per_coord, shape, z, real, speed_ms)}" + tail, key


def _motion(system, members, coord, per_coord, shape, z, real, speed_ms):
    """The motion word of ``coord`` of the bodies ``members`` (one body, or one part of both bogies)."""
    coords = system.coordinates
    rolls = all(f"{b}.roll" in coords for b in members)
    if coord in ("y", "roll") and rolls:
        y, r = per_coord.get("y", 0.0), per_coord.get("roll", 0.0)
        if min(y, r) < _SWAY_SHARE * (y + r):
            return _WORDS[coord]
        body = max(members, key=lambda b: abs(shape[coords.index(f"{b}.roll")]))
        phi = shape[coords.index(f"{body}.roll")]
        if abs(phi) > 0.0:
            above = (shape[coords.index(f"{body}.y")] / phi).real > 0.0   # roll centre h + y/φ above the c.g.
            return f"{'upper' if above else 'lower'} sway"
        return _WORDS[coord]
    if (coord in ("y", "yaw") and not real and z.imag != 0 and speed_ms and getattr(system, "wheelset_wavelength", None)
            and not rolls and all(b.startswith("wheelset") for b in members)):
        wavelength = speed_ms * 2 * np.pi / abs(z.imag)
        if 0.5 * system.wheelset_wavelength <= wavelength <= 2.0 * system.wheelset_wavelength:
            return "kinematic"
    return _WORDS[coord]


def _in_band(system, eigenvalue, speed_ms):
    """Whether an eigenvalue is oscillatory within a factor 2 of Klingel's frequency at ``speed_ms``."""
    if not system.kinematic_wavelength:
        return False
    z = complex(eigenvalue)
    f, f_kin = abs(z.imag) / (2 * np.pi), speed_ms / system.kinematic_wavelength
    return abs(z.imag) > _IMAG_TOL * max(abs(z), 1.0) and 0.5 * f_kin <= f <= 2.0 * f_kin


def _names(system, energy, shapes, eigenvalues, speeds_ms, votes, real=None):
    """The names of modes from their energy shares and shapes (:func:`mode_names`), before numbering.

    ``energy`` and ``shapes`` ``(n_dof, m)``, ``eigenvalues`` and ``speeds_ms`` [m/s] ``(m,)``: each mode's
    share, shape and eigenvalue at the speed it is named at; ``votes`` ``(m,)``: at how many speeds each was
    the hunting mode; ``real`` ``(m,)``: which are overdamped (default: those with a real eigenvalue). Returns
    the names and the indices of the hunting modes (the most voted first).
    """
    bogies = _bogies(system)
    described = [_describe(system, bogies, energy[:, j], shapes[:, j], eigenvalues[j], speeds_ms[j],
                           None if real is None else bool(real[j])) for j in range(len(eigenvalues))]
    names = [d[0] for d in described]
    if votes.max(initial=0) <= 0:
        return names, ()
    h = int(np.argmax(votes))
    hunting = [h]
    if bogies is not None and described[h][1][0] in bogies.part.values():   # the other bogie's: its motion, in band
        hunting += [j for j, d in enumerate(described)
                    if j != h and d[1][:2] == described[h][1][:2] and _in_band(system, eigenvalues[j], speeds_ms[j])]
    for j in hunting:
        words = None
        if bogies is not None and described[j][1][2]:           # both bogies: the phase of their frames' yaw
            words = _phase(system, shapes[:, j], *bogies.frames, "yaw", bogies)
        elif bogies is not None:                                # one bogie: which
            body = system.coordinates[int(np.argmax(energy[:, j]))].rsplit(".", 1)[0]
            base = bogies.part[bogies.frames[0]].removesuffix(" frame")
            words = f"{'leading' if bogies.unit.get(body) == 0 else 'trailing'} {base}"
        names[j] = system.hunting_name + (f", {words}" if words else "")
    return names, tuple(hunting)


def _locus_names(system, speeds_ms, eigenvalues, weighted, raw, votes):
    """Names and hunting modes of tracked modes (:class:`RootLocus`): by their energy shares over speed.

    ``eigenvalues`` ``(n_v, n_modes)`` (NaN where a mode does not exist), ``weighted`` ``(n_v, n_dof, n_modes)``
    the mass-weighted shapes of unit norm and ``raw`` the displacement parts of the eigenvectors (both zero
    where a mode does not exist), ``speeds_ms`` [m/s] ``(n_v,)``, ``votes`` ``(n_modes,)``. A mode is named by
    its energy shares averaged over the speeds where it exists, and its phases and roll centre at the speed
    whose shares are nearest that average (:func:`mode_names`); it is overdamped if its eigenvalue is real at
    most of those speeds.
    """
    energy = np.abs(weighted) ** 2
    mean = energy.sum(axis=0)
    mean /= np.where(mean.sum(axis=0) > 0, mean.sum(axis=0), 1.0)
    score = np.einsum("vnk,nk->vk", energy, mean)
    score[np.isnan(eigenvalues.real)] = -np.inf
    at = score.shape[0] - 1 - np.argmax(score[::-1], axis=0)               # ties: the highest speed
    cols = np.arange(eigenvalues.shape[1])
    exists = ~np.isnan(eigenvalues.real)
    tol = _IMAG_TOL * np.maximum(np.abs(np.where(exists, eigenvalues, 0.0)), 1.0)
    real = 2 * (exists & (np.abs(np.where(exists, eigenvalues.imag, 0.0)) <= tol)).sum(axis=0) > exists.sum(axis=0)
    names, hunting = _names(system, mean, raw[at, :, cols].T, eigenvalues[at, cols], speeds_ms[at], votes, real)
    return tuple(_numbered(names)), hunting


def _hunting(system, eigenvalues, speed_ms):
    """Index of the hunting mode among ``eigenvalues`` at ``speed_ms``, or None (see :func:`mode_names`)."""
    if not system.kinematic_wavelength:
        return None
    s = np.asarray(eigenvalues)
    f_kin = speed_ms / system.kinematic_wavelength
    f = np.abs(s.imag) / (2 * np.pi)
    near = np.flatnonzero((f >= 0.5 * f_kin) & (f <= 2.0 * f_kin))
    return int(near[np.argmax(s.real[near])]) if near.size else None


def _keep(eigenvalues):
    """Indices of one eigenvalue of each conjugate pair (Im ≥ 0) and of every real one."""
    return np.flatnonzero(eigenvalues.imag >= -_IMAG_TOL * np.maximum(np.abs(eigenvalues), 1.0))


@dataclass(frozen=True)
class RootLocus:
    """Eigenvalues of the lateral system over speed, each mode followed across speed (module notes).

    Attributes
    ----------
    speeds_kmh : numpy.ndarray
        Speeds [km/h], shape ``(n_v,)``.
    eigenvalues : numpy.ndarray
        Shape ``(n_v, n_modes)`` complex [rad/s]; NaN where a mode does not exist at a speed (a
        pair that splits into two real eigenvalues, or joins).
    names : tuple of str
        Name of each mode column by its motion (:func:`mode_names`), from its energy shares
        averaged over the speeds where it exists: the hunting mode (the mode identified as
        hunting at the most speeds) and, on a vehicle with two bogies, the other bogie's hunting
        mode are named ``system.hunting_name`` (followed by the phase of the two bogie frames'
        yaw on a vehicle); repeated names are numbered.
    hunting : tuple of int
        The columns of the hunting modes, the one identified as hunting at the most speeds first
        (empty when the system has no kinematic wavelength or no mode near it).
    """

    speeds_kmh: np.ndarray
    eigenvalues: np.ndarray
    names: tuple
    hunting: tuple = ()

    @property
    def frequency_hz(self) -> np.ndarray:
        """``|Im s|/(2π)`` [Hz], shape ``(n_v, n_modes)``."""
        return np.abs(self.eigenvalues.imag) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re s/|s|`` [-], shape ``(n_v, n_modes)``."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return -self.eigenvalues.real / np.abs(self.eigenvalues)

    def least_damping(self) -> np.ndarray:
        """The smallest damping ratio over all modes at each speed [-], shape ``(n_v,)``."""
        return np.nanmin(self.damping_ratio, axis=1)

    def least_damped(self) -> dict:
        """One row per speed: the least damped mode there, as columns ``speed_kmh``, ``least_damped_mode``,
        ``frequency_hz`` [Hz] and ``damping_ratio`` [-] (the table ``railride stability`` prints).

        Returns
        -------
        dict of str to sequence
        """
        zeta = self.damping_ratio
        j = np.nanargmin(zeta, axis=1)
        rows = np.arange(len(j))
        return {"speed_kmh": self.speeds_kmh, "least_damped_mode": [self.names[k] for k in j],
                "frequency_hz": self.frequency_hz[rows, j], "damping_ratio": zeta[rows, j]}

    def to_pandas(self):
        """A long table: ``speed_kmh, mode, name, frequency_hz, damping_ratio, real_rad_s, imag_rad_s``."""
        import pandas as pd

        n_v, n_m = self.eigenvalues.shape
        ok = ~np.isnan(self.eigenvalues.real)
        iv, im = np.nonzero(ok)
        s = self.eigenvalues[iv, im]
        return pd.DataFrame({
            "speed_kmh": self.speeds_kmh[iv],
            "mode": im,
            "name": np.asarray(self.names, dtype=object)[im],
            "frequency_hz": np.abs(s.imag) / (2 * np.pi),
            "damping_ratio": -s.real / np.abs(s),
            "real_rad_s": s.real,
            "imag_rad_s": s.imag,
        })

    def to_xarray(self):
        """An :class:`xarray.Dataset` over ``speed_kmh × mode`` (needs the ``[study]`` extra)."""
        from .._extras import require

        require("study", "RootLocus.to_xarray")
        import xarray as xr

        coords = {"speed_kmh": self.speeds_kmh, "mode": np.arange(len(self.names)),
                  "name": ("mode", list(self.names))}
        return xr.Dataset({"frequency_hz": (("speed_kmh", "mode"), self.frequency_hz),
                           "damping_ratio": (("speed_kmh", "mode"), self.damping_ratio),
                           "real_rad_s": (("speed_kmh", "mode"), self.eigenvalues.real),
                           "imag_rad_s": (("speed_kmh", "mode"), self.eigenvalues.imag)}, coords=coords)

    def to_json(self) -> list:
        """One entry per speed: ``{"speed_kmh", "modes": [{"name", "frequency_hz", "damping_ratio", "eigenvalue"}]}``."""
        out = []
        for i, v in enumerate(self.speeds_kmh):
            modes = []
            for j, name in enumerate(self.names):
                s = self.eigenvalues[i, j]
                if np.isnan(s.real):
                    continue
                modes.append({"name": name, "frequency_hz": float(abs(s.imag) / (2 * np.pi)),
                              "damping_ratio": float(-s.real / abs(s)), "eigenvalue": [float(s.real), float(s.imag)]})
            out.append({"speed_kmh": float(v), "modes": modes})
        return out

    def plot(self, axes=None, **kwargs):
        """The root locus and the damping ratios over speed (:func:`railride.stability.plots.root_locus_plot`)."""
        from .plots import root_locus_plot

        return root_locus_plot(self, axes=axes, **kwargs)


def root_locus(system, speeds_kmh) -> RootLocus:
    """Eigenvalues of ``system`` at every speed, each mode followed across speed (module notes).

    Parameters
    ----------
    system : LateralSystem
        From :func:`railride.model.lateral.assemble_lateral` or :func:`railride.stability.cases.load_case`.
    speeds_kmh : array_like
        Speeds [km/h], increasing, each 1 to 1000.

    Returns
    -------
    RootLocus

    Examples
    --------
    >>> from railride.stability.cases import load_case
    >>> from railride.stability.cases import EXAMPLES
    >>> system = load_case(EXAMPLES / "karnopp_wheelset.toml").system
    >>> locus = root_locus(system, [72, 144, 180])        # 20, 40, 50 m/s
    >>> locus.eigenvalues[:, 0].round(3)
    array([-5.677+12.142j, -2.417+23.831j,  0.371+26.418j])
    """
    v = _speeds(speeds_kmh)
    w, vec = _eig(system, v * KMH)
    n = system.n_dof
    tol = _IMAG_TOL * np.maximum(np.abs(w), 1.0)
    real = np.abs(w.imag) <= tol
    keep = w.imag >= -tol                                                 # one of each pair, every real one
    hunting = _hunting_all(system, w, keep & ~real, v * KMH)             # (n_v,) index or -1
    # the kept eigenvalues of every speed, first in each row in their order, padded to the longest row
    counts = keep.sum(axis=1)
    idx = np.argsort(~keep, axis=1, kind="stable")[:, : counts.max()]    # (n_v, m)
    valid = np.arange(idx.shape[1])[None, :] < counts[:, None]
    s = np.take_along_axis(w, idx, axis=1)
    shapes = np.take_along_axis(vec[:, :n, :], idx[:, None, :], axis=2) * np.sqrt(np.diag(system.M))[None, :, None]
    norms = np.linalg.norm(shapes, axis=1, keepdims=True)                 # mass-weighted, (n_v, n, m)
    shapes /= np.where(norms > 0, norms, 1.0)
    cost = _step_costs(s, shapes)
    ids = np.full(idx.shape, -1)
    ids[0, : counts[0]] = np.arange(counts[0])
    n_modes = int(counts[0])
    for i in range(1, v.size):
        p, q = counts[i - 1], counts[i]
        r, c = linear_sum_assignment(cost[i - 1, :p, :q])
        ids[i, c] = ids[i - 1, r]
        if q > p:                                                         # modes that begin here
            new = np.flatnonzero(ids[i, :q] < 0)
            ids[i, new] = n_modes + np.arange(new.size)
            n_modes += new.size
    iv, jv = np.nonzero(valid)
    out = np.full((v.size, n_modes), np.nan + 1j * np.nan, dtype=complex)
    out[iv, ids[iv, jv]] = s[iv, jv]
    weighted = np.zeros((v.size, n, n_modes), dtype=complex)
    raw = np.zeros((v.size, n, n_modes), dtype=complex)
    weighted[iv, :, ids[iv, jv]] = shapes[iv, :, jv]
    raw[iv, :, ids[iv, jv]] = vec[iv, :n, idx[iv, jv]]
    ih, jh = np.nonzero(valid & (idx == hunting[:, None]))
    votes = np.bincount(ids[ih, jh], minlength=n_modes)
    names, hunting_modes = _locus_names(system, v * KMH, out, weighted, raw, votes)
    return RootLocus(speeds_kmh=v, eigenvalues=out, names=names, hunting=hunting_modes)


def _step_costs(s, shapes):
    """Cost of matching the modes of each speed (rows) to those of the next (columns), every step at once.

    ``1 - MAC`` of the mass-weighted shapes plus the distance of the eigenvalues relative to the first:
    shape ``(n_v - 1, m, m)`` for ``s`` of shape ``(n_v, m)`` and ``shapes`` of shape ``(n_v, n, m)``.
    """
    mac = np.abs(np.matmul(shapes[:-1].conj().transpose(0, 2, 1), shapes[1:])) ** 2
    return (1.0 - mac) + np.abs(s[:-1, :, None] - s[1:, None, :]) / np.maximum(np.abs(s[:-1]), 1.0)[:, :, None]


def _hunting_all(system, w, oscillatory, speeds_ms):
    """Per speed, the index of the hunting eigenvalue (the least damped oscillatory one within a factor 2 of
    Klingel's frequency, :func:`mode_names`), or -1."""
    if not system.kinematic_wavelength:
        return np.full(w.shape[0], -1)
    f = np.abs(w.imag) / (2 * np.pi)
    f_kin = (speeds_ms / system.kinematic_wavelength)[:, None]
    near = oscillatory & (f >= 0.5 * f_kin) & (f <= 2.0 * f_kin)
    best = np.argmax(np.where(near, w.real, -np.inf), axis=1)
    return np.where(near.any(axis=1), best, -1)


def _numbered(names):
    counts = {name: names.count(name) for name in names}
    seen = {}
    out = []
    for name in names:
        if counts[name] > 1:
            seen[name] = seen.get(name, 0) + 1
            name = f"{name} {seen[name]}"
        out.append(name)
    return out


def _speeds(speeds_kmh):
    v = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError("speeds: allowed is a non-empty list of speeds in km/h")
    for x in (v.min(), v.max()):
        number(float(x), "speed", "km/h", kind="speed", cls=ParameterError)
    if v.size > 1 and np.any(np.diff(v) <= 0):
        raise ParameterError("speeds: allowed are increasing speeds in km/h")
    return v


@dataclass(frozen=True)
class CriticalSpeed:
    """The linear critical speed of a system over a speed range (module notes).

    Attributes
    ----------
    speed_kmh : float or None
        The lowest speed at which a damping ratio crosses zero [km/h]; None if the system is
        stable over the whole range or already unstable at its first speed.
    frequency_hz : float or None
        Frequency of the crossing mode there [Hz] (0 for a divergence through a real eigenvalue).
    wavelength_m : float or None
        ``V/f`` [m] (None for a divergence).
    status : str
        ``"critical"``, ``"stable"`` (over the whole range) or ``"unstable"`` (from its first speed).
    range_kmh : tuple of float
        The speed range searched [km/h].
    mode : str or None
        Name of the crossing mode.
    """

    speed_kmh: float | None
    frequency_hz: float | None
    wavelength_m: float | None
    status: str
    range_kmh: tuple
    mode: str | None = None

    def to_dict(self) -> dict:
        """The JSON fields: ``critical_speed_kmh``, ``hunting_frequency_hz``, ``hunting_wavelength_m``, ``status``."""
        return {"critical_speed_kmh": self.speed_kmh, "hunting_frequency_hz": self.frequency_hz,
                "hunting_wavelength_m": self.wavelength_m, "status": self.status,
                "speed_range_kmh": list(self.range_kmh), "critical_mode": self.mode}

    def describe(self) -> str:
        """One sentence for a person."""
        lo, hi = self.range_kmh
        if self.status == "stable":
            return f"stable from {lo:g} to {hi:g} km/h: no damping ratio crosses zero"
        if self.status == "unstable":
            return f"unstable already at {lo:g} km/h, the lowest speed searched ({self.mode})"
        text = f"linear critical speed {self.speed_kmh:.1f} km/h ({self.mode}"
        if self.frequency_hz:
            text += f", {self.frequency_hz:.3f} Hz, wavelength {self.wavelength_m:.2f} m"
        return text + ")"


def critical_speed(system, speeds_kmh, locus: RootLocus | None = None) -> CriticalSpeed:
    """The linear critical speed of ``system``: the lowest speed where a damping ratio crosses zero.

    Bracketed on the grid ``speeds_kmh`` and refined by Brent's method on the largest real part
    of the eigenvalues to 0.01 km/h; grid speeds inside a certified stable interval of a solved
    speed are not solved (module notes).

    Parameters
    ----------
    system : LateralSystem
        The system.
    speeds_kmh : array_like
        The grid searched [km/h], increasing.
    locus : RootLocus, optional
        Its root locus on the same grid, if already computed (saves the batched solve).

    Returns
    -------
    CriticalSpeed

    Examples
    --------
    >>> from railride.stability.cases import EXAMPLES, load_case
    >>> system = load_case(EXAMPLES / "karnopp_wheelset.toml").system
    >>> critical_speed(system, range(36, 361)).describe()
    'linear critical speed 174.8 km/h (wheelset hunting, 4.159 Hz, wavelength 11.68 m)'
    """
    v = _speeds(speeds_kmh)
    if locus is None:
        return _critical_at(system, v, _first_unstable(system, v)[0])
    return _critical_from_growth(system, v, np.nanmax(locus.eigenvalues.real, axis=1))


def critical_speed_below(system, speed_kmh, step_kmh=10.0) -> CriticalSpeed:
    """The linear critical speed at or below ``speed_kmh``: :func:`critical_speed` on the grid
    ``step_kmh, 2 step_kmh, …, speed_kmh``, refined to 0.01 km/h (what a refusal at an unstable speed names).

    Parameters
    ----------
    system : LateralSystem
        The system.
    speed_kmh : float
        The highest speed searched [km/h].
    step_kmh : float
        The grid's step [km/h].

    Returns
    -------
    CriticalSpeed

    Examples
    --------
    >>> from railride.vehicle_file import preset
    >>> critical_speed_below(preset("paper-lateral").lateral_system(), 500.0).describe()
    'linear critical speed 487.0 km/h (bogie hunting, in phase, 4.900 Hz, wavelength 27.61 m)'
    """
    top = float(speed_kmh)
    return critical_speed(system, np.unique(np.append(np.arange(float(step_kmh), top, float(step_kmh)), top)))


def damping_and_critical_speed(system, speeds_kmh):
    """The least damping ratio at each speed and the critical speed, from one batched eigenvalue solve.

    Where every speed's eigenvalues are needed anyway (a map, a study's least damping), the
    bracket of the critical speed is read from them and refined by Brent's method as in
    :func:`critical_speed`, whose result it equals.

    Parameters
    ----------
    system : LateralSystem
        The system.
    speeds_kmh : array_like
        Speeds [km/h], increasing.

    Returns
    -------
    (numpy.ndarray, CriticalSpeed)
        ``min ζ = -Re s/|s|`` over the modes at each speed [-], and the critical speed.

    Examples
    --------
    >>> from railride.stability.cases import EXAMPLES, load_case
    >>> system = load_case(EXAMPLES / "karnopp_wheelset.toml").system
    >>> zeta, crit = damping_and_critical_speed(system, range(36, 361))
    >>> crit.speed_kmh == critical_speed(system, range(36, 361)).speed_kmh, bool(zeta[-1] < 0)
    (True, True)
    """
    v = _speeds(speeds_kmh)
    w = np.linalg.eigvals(system.state_matrices(v * KMH))
    with np.errstate(invalid="ignore", divide="ignore"):
        least = np.min(-w.real / np.abs(w), axis=1)
    return least, _critical_from_growth(system, v, w.real.max(axis=1))


def _critical_from_growth(system, v, growth):
    """The critical speed from the largest real part ``growth`` on the grid ``v`` [km/h] (Brent between nodes)."""
    above = np.flatnonzero(growth > 0)
    return _critical_at(system, v, int(above[0]) if above.size else v.size)


def _critical_at(system, v, k):
    """The critical speed on the grid ``v`` [km/h] whose first unstable speed is ``v[k]`` (``k = v.size``: none)."""
    rng = (float(v[0]), float(v[-1]))
    if k == 0:
        return CriticalSpeed(None, None, None, "unstable", rng, _crossing_mode(system, v[0] * KMH)[0])
    if k == v.size:
        return CriticalSpeed(None, None, None, "stable", rng)
    lo, hi = v[k - 1] * KMH, v[k] * KMH
    vc = brentq(lambda x: _max_real(system, x), lo, hi, xtol=_REFINE_KMH * KMH, rtol=1e-12)
    name, s = _crossing_mode(system, vc)
    f = abs(s.imag) / (2 * np.pi)
    return CriticalSpeed(speed_kmh=vc / KMH, frequency_hz=f, wavelength_m=(vc / f if f > 0 else None),
                         status="critical", range_kmh=rng, mode=name)


def _crossing_mode(system, speed_ms):
    w, vec = np.linalg.eig(system.state_matrices([speed_ms])[0])
    keep = _keep(w)
    names = mode_names(system, vec[: system.n_dof][:, keep], w[keep], speed_ms)
    i = int(np.argmax(w[keep].real))
    return names[i], w[keep][i]


@dataclass(frozen=True)
class StabilityMap:
    """Critical speed and least damping ratio over a parameter (conicity) and speed.

    Attributes
    ----------
    parameter : str
        The parameter varied (``"conicity"``).
    values : numpy.ndarray
        Its values, shape ``(n_p,)``.
    speeds_kmh : numpy.ndarray
        Speeds [km/h], shape ``(n_v,)``.
    least_damping : numpy.ndarray
        The smallest damping ratio over all modes [-], shape ``(n_p, n_v)``.
    critical : tuple of CriticalSpeed
        The critical speed at each value.
    """

    parameter: str
    values: np.ndarray
    speeds_kmh: np.ndarray
    least_damping: np.ndarray
    critical: tuple

    @property
    def critical_speed_kmh(self) -> np.ndarray:
        """Critical speed per value [km/h] (NaN where stable or unstable over the whole range)."""
        return np.array([c.speed_kmh if c.speed_kmh is not None else np.nan for c in self.critical])

    def to_pandas(self):
        """A table per value: ``PARAMETER, critical_speed_kmh, hunting_frequency_hz, status, least_damping``."""
        import pandas as pd

        return pd.DataFrame({self.parameter: self.values, "critical_speed_kmh": self.critical_speed_kmh,
                             "hunting_frequency_hz": [c.frequency_hz if c.frequency_hz is not None else np.nan
                                                      for c in self.critical],
                             "status": [c.status for c in self.critical],
                             "least_damping": self.least_damping.min(axis=1)})

    def to_dict(self) -> dict:
        """The JSON fields: ``speed_range_kmh`` and ``map``, one entry per value: the value (under the
        parameter's name), its critical speed (``CriticalSpeed.to_dict``) and its least damping ratio [-].

        Returns
        -------
        dict
        """
        return {"speed_range_kmh": [float(self.speeds_kmh[0]), float(self.speeds_kmh[-1])],
                "map": [{self.parameter: float(x), **c.to_dict(), "least_damping": float(np.nanmin(zeta))}
                        for x, c, zeta in zip(self.values, self.critical, self.least_damping)]}

    def to_xarray(self):
        """An :class:`xarray.Dataset` of the least damping ratio over ``PARAMETER × speed_kmh``."""
        from .._extras import require

        require("study", "StabilityMap.to_xarray")
        import xarray as xr

        return xr.Dataset({"least_damping": ((self.parameter, "speed_kmh"), self.least_damping),
                           "critical_speed_kmh": ((self.parameter,), self.critical_speed_kmh)},
                          coords={self.parameter: self.values, "speed_kmh": self.speeds_kmh})

    def plot(self, ax=None, **kwargs):
        """Least damping ratio over conicity × speed with the critical-speed line (:func:`~railride.stability.plots.stability_map_plot`)."""
        from .plots import stability_map_plot

        return stability_map_plot(self, ax=ax, **kwargs)


def stability_map(case, conicities, speeds_kmh) -> StabilityMap:
    """Critical speed and least damping ratio over conicity × speed.

    The conicity enters the equations linearly (the longitudinal creep of a displaced wheelset,
    docs/theory/stability.md §2), so each conicity only rebuilds the case; all speeds of one
    conicity are one batched solve.

    Parameters
    ----------
    case : StabilityCase
        The case (:func:`railride.stability.cases.load_case`); its conicity is replaced.
    conicities : array_like
        Equivalent conicities [-], each in (0, 1].
    speeds_kmh : array_like
        Speeds [km/h], increasing.

    Returns
    -------
    StabilityMap
    """
    v = _speeds(speeds_kmh)
    lam = np.atleast_1d(np.asarray(conicities, dtype=float))
    for x in lam:
        number(float(x), "conicity", "-", low=0.0, high=1.0, low_inclusive=False, cls=ParameterError)
    least = np.empty((lam.size, v.size))
    crit = []
    for i, x in enumerate(lam):
        least[i], c = damping_and_critical_speed(case.with_conicity(float(x)).system, v)
        crit.append(c)
    return StabilityMap(parameter="conicity", values=lam, speeds_kmh=v, least_damping=least, critical=tuple(crit))

