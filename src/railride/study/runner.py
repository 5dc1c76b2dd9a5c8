"""Running a study: serially, in local processes, or on a dask.distributed cluster.

The results live in a folder::

    RESULTS/
      manifest.json        study hash, number of sets, chunking
      study.toml           the study file as written
      chunks/chunk-000012.npz   one file per completed chunk of parameter sets
      results.nc           the assembled dataset (netCDF4 through xarray/h5netcdf)
      quarantine/          chunks set aside: unreadable, of another study, or of the wrong shape

The folder repairs itself: a chunk that is not a complete chunk of this study
(truncated, foreign, of the wrong shape, an object array) is moved to
``quarantine/`` — never deleted — and computed again, with a note; the good
chunks are kept. A ``results.nc`` that does not open, or does not hold the
chunks' numbers, is rebuilt from them. A damaged ``manifest.json`` is one line
naming the file and the remedy (``--fresh``).

Only the driving process writes, so it works the same whether the workers
share its disk or not. Every file is written by :mod:`railride.io.atomic`
(a temporary file in the folder, flushed to disk and renamed into place), so
a chunk is either complete or absent: after Ctrl-C, a killed worker or a killed
process, the same command continues with the missing chunks, and no set is
computed twice, duplicated or lost. Each set's numbers depend only on its own
parameters (the engine never mixes sets), so they are the same whatever ran
them and however the sets were chunked.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import threading
import time
import zipfile
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .._extras import require
from ..comfort.indices import comfort_index
from ..comfort.seat import seat_from_dict
from ..errors import ConfigError, InputError, OutputError
from ..frequency.sweep import SweepEngine
from ..io.atomic import (
    atomic_file,
    atomic_path,
    is_temporary,
    remove_temporaries,
    write_bytes,
)
from ..io.outputs import LOCK_NAME, folder_lock, move_aside
from ..io.progress import Progress
from ..track import TrackSpectrum, spectrum_from_dict, track_spectrum
from ..vehicle_file import vehicle_from_dict, vehicle_to_dict
from .design import make_design, validate_design
from .spec import STUDY_SOLVERS

__all__ = [
    "RESULTS_FILE",
    "MANIFEST_FILE",
    "RunSummary",
    "saved_chunks",
    "ResultStore",
    "Progress",
    "evaluate_chunk",
    "chunk_tasks",
    "run_study",
    "open_results",
]

RESULTS_FILE = "results.nc"
MANIFEST_FILE = "manifest.json"
STUDY_COPY = "study.toml"
CHUNK_DIR = "chunks"
QUARANTINE_DIR = "quarantine"
OLD_LOCK = ".lock"
"""The lock file of railride before 2026.12 (its own flock, left in the folder): ignored."""
_CHUNK_RE = re.compile(r"^chunk-(\d{6,})\.npz$")
_MAX_POOL_RESTARTS = 3
SERIAL_BELOW = 256
"""With ``workers`` unset, runs of fewer sets stay in this process: starting worker
processes costs about a second, the time of some 300 sets."""


def _readable_chunk(path, arrays=("values", "n_frequencies")) -> bool:
    """The chunk file is a complete ``.npz`` holding the expected arrays (CRC-checked)."""
    try:
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            return ({f"{a}.npy" for a in arrays} | {"sets.npy", "study_hash.npy"}) <= names and z.testzip() is None
    except (OSError, zipfile.BadZipFile, EOFError, ValueError):
        return False


def _chunk_problem(path, study_hash, sets, shape, layout=None):
    """Why ``path`` is not chunk ``sets`` of the study ``study_hash`` with values of ``shape``; None if it is.

    ``layout`` (name → (shape, dtype kinds)): the arrays of a stability study's chunk instead
    (``StabilityStudy.chunk_layout``). Nothing is unpickled
    (``allow_pickle=False``): an object array is refused unread.
    """
    if layout is not None:
        return _layout_problem(path, study_hash, sets, layout)
    if not _readable_chunk(path):
        return "is not a complete chunk file"
    try:
        with np.load(path, allow_pickle=False) as z:
            h, got_sets, values, nfreq = z["study_hash"], z["sets"], z["values"], z["n_frequencies"]
    except (OSError, ValueError, EOFError, zipfile.BadZipFile):
        return "holds arrays that cannot be read without unpickling"
    if h.shape != () or h.dtype.kind != "U" or str(h) != study_hash:
        return "belongs to another study"
    if not np.array_equal(got_sets, sets):
        return "holds other parameter sets"
    if values.dtype != np.float64 or values.shape != shape:
        return f"holds values of shape {values.shape} ({values.dtype}), not {shape} (float64)"
    if nfreq.dtype.kind not in "iu" or nfreq.shape != (shape[0],):
        return "holds a malformed frequency count"
    return None


def _layout_problem(path, study_hash, sets, layout):
    """:func:`_chunk_problem` for the arrays of ``layout``."""
    if not _readable_chunk(path, tuple(layout)):
        return "is not a complete chunk file"
    try:
        with np.load(path, allow_pickle=False) as z:
            h, got_sets = z["study_hash"], z["sets"]
            arrays = {name: z[name] for name in layout}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile):
        return "holds arrays that cannot be read without unpickling"
    if h.shape != () or h.dtype.kind != "U" or str(h) != study_hash:
        return "belongs to another study"
    if not np.array_equal(got_sets, sets):
        return "holds other parameter sets"
    for name, (shape, kinds) in layout.items():
        a = arrays[name]
        if a.shape != shape or a.dtype.kind not in kinds or (kinds == "f" and a.dtype != np.float64):
            return f"holds {name} of shape {a.shape} ({a.dtype}), not {shape}"
    return None


def _layout(study, k):
    """The arrays of a stability study's chunk of ``k`` sets; None for a ride study (values and n_frequencies)."""
    from .stability import is_stability

    return study.chunk_layout(k) if is_stability(study) else None


class ResultStore:
    """The results folder of one study (see the module notes).

    Parameters
    ----------
    root : str or Path
    study : Study
    n_sets : int
    fresh : bool
        Discard results of a different (or the same) study instead of refusing.

    The store holds a lock on the folder until :meth:`close` (or the end of a
    ``with`` block), so that two runs never write into the same folder.

    Raises
    ------
    ConfigError
        If the folder holds results of a different study and ``fresh`` is False.
    OutputError
        If the folder cannot be used.
    """

    def __init__(self, root, study, n_sets, fresh=False):
        self.root = Path(root)
        self.study = study
        self.n_sets = int(n_sets)
        self.chunk_size = study.chunk_size
        self.n_chunks = -(-self.n_sets // self.chunk_size)
        self.chunks = self.root / CHUNK_DIR
        self.notes = []
        self.created = not self.root.exists()
        self._open(fresh)

    # ----- layout ----------------------------------------------------------
    def _manifest(self):
        return {"format": "railride-study-results", "version": 1, "study_hash": self.study.hash,
                "n_sets": self.n_sets, "chunk_size": self.chunk_size, "n_chunks": self.n_chunks,
                "study_name": self.study.name}

    def _lock(self):
        """Hold the folder's lock (:func:`railride.io.outputs.folder_lock`) so that two runs never write it."""
        lock = folder_lock(self.root, "--out")
        lock.__enter__()
        self._held = lock

    def close(self):
        """Release the folder's lock."""
        lock, self._held = getattr(self, "_held", None), None
        if lock is not None:
            lock.__exit__(None, None, None)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _open(self, fresh):
        root = self.root
        if root.exists() and not root.is_dir():
            raise OutputError(f"--out {root} is a file: allowed is a folder (new, or one railride sweep wrote)")
        manifest = root / MANIFEST_FILE
        if root.exists() and not manifest.exists() and not self._killed_before_manifest():
            raise OutputError(f"--out {root} is not empty and holds no {MANIFEST_FILE}: "
                              "allowed is a new or empty folder, or one railride sweep wrote")
        try:
            root.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"--out {root} cannot be created: {exc.strerror or exc}") from None
        self._lock()
        try:
            self._check(fresh)
        except BaseException:  # a refused or failed open leaves the folder as it found it
            self.close()
            if self.created:
                self.discard()
            raise

    def _killed_before_manifest(self):
        """Whether the folder holds only what a run killed before its manifest leaves: the lock, temporaries,
        a ``chunks/`` folder with no chunk, and beside it the study copy (railride before 2026.12 wrote
        those two before the manifest)."""
        entries = [p for p in self.root.iterdir() if p.name not in (LOCK_NAME, OLD_LOCK) and not is_temporary(p)]
        if not entries:
            return True
        copy = self.root / STUDY_COPY
        return (self.chunks.is_dir() and {p.name for p in entries} <= {CHUNK_DIR, STUDY_COPY}
                and (copy.is_file() or not copy.exists()) and all(is_temporary(p) for p in self.chunks.iterdir()))

    def _check(self, fresh):
        root = self.root
        manifest = root / MANIFEST_FILE
        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
                old_hash = old["study_hash"]
                if not (isinstance(old_hash, str) and re.fullmatch(r"[0-9a-f]{64}", old_hash)):
                    raise TypeError("study_hash")
            except (OSError, ValueError, KeyError, TypeError, RecursionError):
                if not fresh:
                    raise OutputError(f"{manifest} is damaged (not the manifest of a railride study): use --fresh "
                                      "to start the study again in this folder, or another --out") from None
                old_hash, old = None, {}
            if old_hash != self.study.hash and not fresh:
                raise ConfigError(
                    f"{root} holds results of a different study (hash {old_hash[:12]}, this study "
                    f"{self.study.hash[:12]}): the study file or the base vehicle changed; "
                    "use --fresh to discard the old results, or another --out")
            if old.get("n_sets") != self.n_sets and not fresh:
                raise ConfigError(
                    f"{manifest} has n_sets = {old.get('n_sets')!r} sets for this study (hash "
                    f"{self.study.hash[:12]}), whose design has {self.n_sets} sets: the manifest was changed; "
                    "use --fresh to discard the old results, or another --out")
            if fresh:
                self._clear()
        elif root.exists():
            self._clear()  # what a run killed before its manifest left (_killed_before_manifest)
        try:
            # the manifest first: a run killed at any later step leaves a folder the next run continues
            if not manifest.exists():
                write_bytes(manifest, json.dumps(self._manifest(), indent=2).encode(), "--out")
            if not (root / STUDY_COPY).exists():
                write_bytes(root / STUDY_COPY, self.study.text.encode(), "--out")
            self.chunks.mkdir(parents=True, exist_ok=True)
            for folder in (root, self.chunks):
                remove_temporaries(folder)
        except OSError as exc:
            raise OutputError(f"--out {root} cannot be written: {exc.strerror or exc}") from None

    def _clear(self):
        for p in [self.root / MANIFEST_FILE, self.root / STUDY_COPY, self.root / RESULTS_FILE]:
            if p.exists():
                p.unlink()
        if self.chunks.is_dir():
            for p in self.chunks.iterdir():
                if _CHUNK_RE.match(p.name) or is_temporary(p):
                    p.unlink()

    # ----- chunks ----------------------------------------------------------
    def chunk_path(self, index) -> Path:
        return self.chunks / f"chunk-{index:06d}.npz"

    def chunk_range(self, index):
        """``(first, stop)`` set indices of chunk ``index``."""
        start = index * self.chunk_size
        return start, min(start + self.chunk_size, self.n_sets)

    def completed(self) -> set:
        """Indices of the chunks already on disk that are complete chunks of this study.

        A chunk file that is not (truncated by a full disk, of another study,
        of the wrong shape, an object array) is moved to ``quarantine/`` with a
        note in :attr:`notes`, and counted as not done, so it is computed again.
        """
        done = set()
        nv, npts, nq = len(self.study.speeds_kmh), len(self.study.points), len(self.study.quantities)
        for p in sorted(self.chunks.iterdir()):
            m = _CHUNK_RE.match(p.name)
            if m and int(m.group(1)) < self.n_chunks:
                i = int(m.group(1))
                start, stop = self.chunk_range(i)
                problem = _chunk_problem(p, self.study.hash, np.arange(start, stop), (stop - start, nv, npts, nq),
                                         _layout(self.study, stop - start))
                if problem is None:
                    done.add(i)
                else:
                    self._quarantine(p, problem)
        return done

    def _quarantine(self, path, problem):
        """Move a bad chunk to ``quarantine/`` (never deleted), noting why."""
        try:
            target = move_aside(path, self.root / QUARANTINE_DIR)
        except OSError as exc:
            raise OutputError(f"{path} {problem} and cannot be set aside: {exc.strerror or exc}") from None
        self.notes.append(f"{path} {problem}: set aside as {target.relative_to(self.root)} and computed again")

    def results_problem(self):
        """Why ``results.nc`` does not hold this study's chunks (it does not open, or differs); None if it does."""
        import xarray as xr

        path = self.root / RESULTS_FILE
        try:
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                if ds.attrs.get("study_hash") != self.study.hash or ds.sizes.get("set") != self.n_sets:
                    return "belongs to another study"
                stored = ds["value"].values
        except Exception as exc:  # noqa: BLE001 - whatever the file holds, it is rebuilt from the chunks
            return f"cannot be read ({exc.__class__.__name__})"
        for i in range(self.n_chunks):
            start, stop = self.chunk_range(i)
            if not np.array_equal(stored[start:stop], self.read_chunk(i)[0]):
                return f"does not match chunk {i}"
        return None

    def discard(self):
        """Release the lock and remove the folder this run created, when it holds nothing of value (no chunk):
        a failed first run."""
        self.close()
        if not self.created or (self.chunks.is_dir() and any(_CHUNK_RE.match(p.name) for p in self.chunks.iterdir())):
            return
        for p in (self.root / MANIFEST_FILE, self.root / STUDY_COPY):
            p.unlink(missing_ok=True)
        for folder in (self.chunks, self.root):
            if folder.is_dir():
                remove_temporaries(folder)
                try:
                    folder.rmdir()
                except OSError:
                    pass

    def missing(self) -> list:
        """Chunks still to compute, in order."""
        done = self.completed()
        return [i for i in range(self.n_chunks) if i not in done]

    def write_chunk(self, index, values, n_frequencies):
        """Store one completed chunk atomically; a chunk already stored is kept as it is.

        ``n_frequencies``: per set, the frequencies the engine used; of a stability study, the dict of its
        other arrays (``StabilityStudy.chunk_layout``).
        """
        path = self.chunk_path(index)
        if path.exists():
            return
        start, stop = self.chunk_range(index)
        if values.shape[0] != stop - start:  # pragma: no cover - guards against a broken worker
            raise OutputError(f"chunk {index} has {values.shape[0]} sets: expected {stop - start}")
        arrays = n_frequencies if isinstance(n_frequencies, dict) else {"n_frequencies": n_frequencies}
        with atomic_file(path, "wb", "chunk") as fh:
            np.savez(fh, values=values, **arrays, sets=np.arange(start, stop), study_hash=np.array(self.study.hash))

    def read_chunk(self, index):
        """``(values, n_frequencies)`` of a stored chunk; of a stability study ``(values, dict of its arrays)``."""
        start, stop = self.chunk_range(index)
        layout = _layout(self.study, stop - start)
        if not _readable_chunk(self.chunk_path(index), tuple(layout or ("values", "n_frequencies"))):
            raise OutputError(f"{self.chunk_path(index)} is unreadable: run the same command again to recompute it")
        with np.load(self.chunk_path(index), allow_pickle=False) as z:
            start, stop = self.chunk_range(index)
            if str(z["study_hash"]) != self.study.hash or not np.array_equal(z["sets"], np.arange(start, stop)):
                raise OutputError(f"{self.chunk_path(index)} does not belong to this study: use --fresh")
            if layout is not None:
                return z["values"], {name: z[name] for name in layout if name != "values"}
            return z["values"], z["n_frequencies"]

    # ----- the dataset ------------------------------------------------------
    def assemble(self, design):
        """Build the labelled dataset from every chunk and write ``results.nc`` atomically."""
        import xarray as xr

        from .stability import is_stability

        study = self.study
        if is_stability(study):
            return self._assemble_stability(design)
        nv, npts, nq = len(study.speeds_kmh), len(study.points), len(study.quantities)
        values = np.empty((self.n_sets, nv, npts, nq))
        nfreq = np.empty(self.n_sets, dtype=np.int64)
        for i in range(self.n_chunks):
            start, stop = self.chunk_range(i)
            values[start:stop], nfreq[start:stop] = self.read_chunk(i)
        speeds = np.asarray(study.speeds_kmh, dtype=float)
        coords = {
            "set": ("set", np.arange(self.n_sets), {"long_name": "parameter-set index"}),
            "speed": ("speed", speeds, {"units": "km/h"}),
            "point": ("point", np.array(study.points, dtype=object)),
            "quantity": ("quantity", np.array(study.quantities, dtype=object)),
            "unit": ("quantity", np.array([comfort_index(q).unit for q in study.quantities], dtype=object)),
            "block": ("set", design.block.astype(np.int64),
                      {"long_name": "design block (oat: parameter varied, -1 base; saltelli: 0 A, 1 B, 2+i AB_i)"}),
        }
        for k, p in enumerate(study.parameters):
            coords[p.name] = ("set", design.values[:, k], {"units": p.unit})
        data = {
            "value": (("set", "speed", "point", "quantity"), values,
                      {"long_name": "Sperling Wz (wz_rq, wz_rc), unweighted RMS acceleration (rms, m/s^2) and the "
                                   "EN 12299 / ISO 2631-1 vertical indices (units per quantity)"}),
            "n_frequencies": ("set", nfreq, {"long_name": "frequencies the engine used for the set"}),
        }
        if study.max_over_speed:
            data["max_over_speed"] = (("set", "point", "quantity"), values.max(axis=1),
                                      {"long_name": "maximum over the study's speeds"})
            data["speed_at_max"] = (("set", "point", "quantity"), speeds[values.argmax(axis=1)], {"units": "km/h"})
        ds = xr.Dataset(data, coords=coords, attrs=self._attrs(design))
        with atomic_path(self.root / RESULTS_FILE, "--out") as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        return ds

    def _attrs(self, design):
        """The attributes of every study's dataset: its hash, the study (canonical and as written), the design."""
        study = self.study
        return {
            "title": f"railride parameter study{': ' + study.name if study.name else ''}",
            "study_hash": study.hash,
            "study_json": json.dumps(study.canonical(), sort_keys=True),
            "study_toml": study.text,
            "design": design.method,
            "n_base": -1 if design.n_base is None else int(design.n_base),
            "parameters": json.dumps(list(study.names)),
            "railride_version": _version(),
        }

    def _assemble_stability(self, design):
        """:meth:`assemble` for a stability study (:func:`railride.study.stability.stability_dataset`)."""
        from .stability import stability_dataset

        layout = self.study.chunk_layout(self.n_sets)
        values = np.empty(layout["values"][0])
        arrays = {name: np.empty(shape, dtype=np.int64 if kinds == "iu" else float)
                  for name, (shape, kinds) in layout.items() if name != "values"}
        for i in range(self.n_chunks):
            start, stop = self.chunk_range(i)
            values[start:stop], got = self.read_chunk(i)
            for name in arrays:
                arrays[name][start:stop] = got[name]
        ds = stability_dataset(self.study, design, values, arrays, self._attrs(design))
        with atomic_path(self.root / RESULTS_FILE, "--out") as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        return ds


def _version():
    from .. import __version__

    return __version__


# ----- the work of one chunk (runs in any worker) ---------------------------------
def _track_key(t):
    return ((t.roughness, t.cutoff_c, t.cutoff_r, t.name, t.reading) if isinstance(t, TrackSpectrum)
            else json.dumps(t.to_dict(), sort_keys=True))


def _engine_config(study):
    from .stability import is_stability

    if is_stability(study):
        return ("stability", tuple(study.speeds_kmh), tuple(study.quantities), study.case.source)
    levels = next((p.labels for p in study.parameters if p.name == "track"), None)
    track = (_track_key(study.track) if levels is None
             else ("levels",) + tuple(_track_key(track_spectrum(n)) for n in levels))
    seat = None if study.seat is None else json.dumps(study.seat.to_dict(), sort_keys=True)   # hashable, picklable
    return (study.engine, tuple(study.speeds_kmh), tuple(study.points), track, study.method, tuple(study.quantities),
            seat)


@lru_cache(maxsize=1)
def _blas_controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@lru_cache(maxsize=16)
def _engine(config):
    name, speeds, points, track, method, quantities, seat = config
    spec = spectrum_from_dict(json.loads(track)) if isinstance(track, str) else TrackSpectrum(*track)
    return SweepEngine(speeds, points, spec, method, quantities, STUDY_SOLVERS[name],
                       seat=None if seat is None else seat_from_dict(json.loads(seat)))


def evaluate_chunk(config, base, names, rows, index):
    """Evaluate one chunk of parameter sets; a plain, importable function for any executor.

    Parameters
    ----------
    config : tuple
        Engine configuration (from the study; its seat, if any, as JSON text).
    base : dict
        Base vehicle parameters.
    names : tuple of str
    rows : ndarray, shape (k, d)
    index : int
        Chunk index, returned unchanged.

    Returns
    -------
    (index, values (k, nv, npts, nq), n_frequencies (k,))
        Of a stability study (``config[0] == "stability"``, ``base`` the case's file layout):
        :func:`railride.study.stability.evaluate_stability_chunk`.
    """
    if config[0] == "stability":
        from .stability import evaluate_stability_chunk

        with _blas_controller().limit(limits=1, user_api="blas"):
            return evaluate_stability_chunk(config, base, names, rows, index)
    levels = config[3][1:] if config[3][0] == "levels" else None
    engine = _engine(config) if levels is None else None
    vehicle = vehicle_from_dict(base)
    out, nfreq = [], []
    # the matrices are small: BLAS threads only compete with the other workers
    with _blas_controller().limit(limits=1, user_api="blas"):
        for row in rows:
            if levels is not None:  # [parameters] track: the spectrum of this set's level
                k = int(row[list(names).index("track")])
                engine = _engine(config[:3] + (levels[k],) + config[4:])
            v, n = engine.evaluate(vehicle.replace(**{nm: float(x) for nm, x in zip(names, row) if nm != "track"}))
            out.append(v)
            nfreq.append(n)
    return index, np.stack(out), np.asarray(nfreq, dtype=np.int64)


def chunk_tasks(study, design, store, indices):
    """Arguments of :func:`evaluate_chunk` for each chunk in ``indices``.

    Parameters
    ----------
    study : Study
        The study (engine configuration and base vehicle).
    design : Design
        Its parameter sets.
    store : ResultStore
        The results folder (gives each chunk's range of sets).
    indices : iterable of int
        The chunks to compute.

    Yields
    ------
    tuple
        ``(config, base, names, rows, index)``.
    """
    from .stability import is_stability

    config = _engine_config(study)
    base = study.case.to_table() if is_stability(study) else vehicle_to_dict(study.base)
    for i in indices:
        start, stop = store.chunk_range(i)
        yield (config, base, design.names, design.values[start:stop], i)


@dataclass(frozen=True)
class RunSummary:
    """What a run did.

    Attributes
    ----------
    path : Path
        The results file.
    n_sets, n_chunks : int
    computed : int
        Chunks computed by this run.
    reused : int
        Chunks found on disk from an earlier, interrupted run.
    seconds : float
    mode : str
        ``"serial"``, ``"processes(N)"`` or ``"dask(ADDRESS)"``.
    notes : tuple of str
        What the run repaired: chunks set aside in ``quarantine/``, a rebuilt ``results.nc``.
    """

    path: Path
    n_sets: int
    n_chunks: int
    computed: int
    reused: int
    seconds: float
    mode: str
    notes: tuple = ()

    def summary_lines(self, study) -> list:
        """What ``railride sweep`` prints: the study run, the chunks computed and reused, the results file,
        the repairs.

        Parameters
        ----------
        study : Study or StabilityStudy
            The study this run computed.

        Returns
        -------
        list of str
        """
        from .stability import is_stability

        name = f" {study.name!r}" if study.name else ""
        if is_stability(study):
            what = (f"{len(study.speeds_kmh)} speeds ({study.design} design, stability of the {study.case.kind} "
                    f"case {study.case.source}: {', '.join(study.quantities)})")
        else:
            what = (f"{len(study.speeds_kmh)} speeds x {len(study.points)} points ({study.design} design, "
                    f"engine {study.engine!r}: {STUDY_SOLVERS[study.engine]} solver)")
        rate = self.n_sets / self.seconds if self.computed and self.seconds > 0 else math.nan
        return [f"study{name}: {self.n_sets} parameter sets x {what}, {self.mode}",
                f"computed {self.computed} chunk{'' if self.computed == 1 else 's'}, {self.reused} from an earlier "
                f"run, {self.seconds:.2f} s" + (f" ({rate:.0f} sets/s)" if math.isfinite(rate) and self.reused == 0
                                                  else ""),
                f"results: {self.path}", *(f"note: {note}" for note in self.notes)]


def saved_chunks(out):
    """``(saved, total)`` chunks of the run in the results folder ``out``, None before its manifest is written.

    Parameters
    ----------
    out : str or Path
        The results folder (``run_study``'s ``out``).

    Returns
    -------
    tuple of int, or None
    """
    manifest = Path(out) / MANIFEST_FILE
    if not manifest.exists():
        return None
    return len(list((Path(out) / CHUNK_DIR).glob("chunk-*.npz"))), json.loads(manifest.read_text())["n_chunks"]


class _HereExecutor(Executor):
    """A ``concurrent.futures`` executor that runs each call at once, in this process (``mode = "serial"``)."""

    def submit(self, fn, /, *args, **kwargs):
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # noqa: BLE001 - returned through the future, as any executor does
            future.set_exception(exc)
        return future


_PARENT_POLL_S = 0.5


def _exit_when_orphaned(parent):
    while True:
        time.sleep(_PARENT_POLL_S)
        if os.getppid() != parent:
            os._exit(1)


def _worker_init(parent):
    """Set up a worker process.

    Ctrl-C is left to the driving process, which stops the pool and keeps what
    is done. If the driving process dies (SIGKILL, SIGTERM), nothing would read
    the worker's results and the worker would block on the pipe forever: a
    daemon thread ends the worker once its parent process has changed (checked
    every 0.5 s). ``parent`` is the driver's pid, passed in rather than read
    here, so that a driver killed while the worker starts up is noticed too.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_when_orphaned, args=(parent,), daemon=True,
                     name="railride-orphan-watch").start()


def _process_pool(workers):
    """A ``ProcessPoolExecutor`` of ``workers`` spawned processes (:func:`_worker_init`)."""
    import multiprocessing

    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_worker_init, initargs=(os.getpid(),))


def _run_chunks(tasks, executor, window, on_result):
    """Evaluate every task (:func:`evaluate_chunk`) on executors made by ``executor()``, at most ``window``
    in flight; ``on_result(*result)`` for each as it completes, in this thread.

    One loop for every mode: ``executor`` makes a ``concurrent.futures`` executor, this process's
    (:class:`_HereExecutor`), local processes (:func:`_process_pool`) or a Dask cluster's
    (``Client.get_executor``). A pool whose process died (``BrokenProcessPool``) is replaced and its
    unfinished tasks submitted again, up to ``_MAX_POOL_RESTARTS`` times. On any other exception the
    tasks in flight are cancelled and the exception raised; the chunks done are on disk.
    """
    pending = list(tasks)[::-1]
    restarts = 0
    while pending:
        in_flight = {}
        try:
            with executor() as pool:
                try:
                    while pending or in_flight:
                        while pending and len(in_flight) < window:
                            task = pending.pop()
                            in_flight[pool.submit(evaluate_chunk, *task)] = task
                        done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                        for fut in done:
                            result = fut.result()
                            del in_flight[fut]
                            on_result(*result)
                except BaseException:
                    for fut in in_flight:
                        fut.cancel()
                    pool.shutdown(wait=False)
                    raise
        except BrokenProcessPool:
            restarts += 1
            pending.extend(in_flight.values())
            if restarts > _MAX_POOL_RESTARTS:
                raise OutputError(f"a worker process died {restarts} times; the completed chunks are saved: "
                                  "run the same command again to continue") from None


def _connect(scheduler):
    """A ``distributed.Client`` of the scheduler, or a one-line error.

    The address is parsed and resolved, and a TCP address probed, first: so a
    mistyped address fails at once (not after the client's timeout) and
    leaves no half-built client behind.
    """
    import socket

    try:
        from distributed import Client
        from distributed.comm import parse_address, resolve_address
    except ImportError:  # pragma: no cover - dask[distributed] is a dependency
        raise InputError("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from None
    try:
        address = resolve_address(scheduler)
        scheme, loc = parse_address(address)
        if scheme in ("tcp", "tls"):
            host, _, port = loc.rpartition(":")
            socket.create_connection((host.strip("[]"), int(port)), timeout=5).close()
        return Client(address, timeout="10s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"--scheduler {scheduler} is not reachable: {exc} "
                         "(allowed is the address of a running scheduler, e.g. tcp://host:8786)") from None


def default_workers():
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_study(study, out, workers=None, scheduler=None, fresh=False, progress=None, on_chunk=None) -> RunSummary:
    """Run (or continue) a study and write its dataset.

    Every parameter set is validated before any work starts.

    Parameters
    ----------
    study : Study
    out : str or Path
        Results folder.
    workers : int, optional
        Local worker processes; 1 runs in this process. Default: the cores
        available, or this process alone for fewer than ``SERIAL_BELOW`` sets.
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler, e.g. ``tcp://10.0.0.5:8786``.
    fresh : bool
        Discard earlier results in ``out`` instead of continuing (or refusing).
    progress : Progress or bool, optional
        ``True``: a :class:`railride.io.progress.Progress` of the sets on stderr if it is a terminal.
    on_chunk : callable, optional
        ``on_chunk(chunk_index, chunks_done)`` after each chunk is safely on disk.

    Returns
    -------
    RunSummary
    """
    require("study", "a parameter study (railride sweep)")
    if workers is not None and scheduler is not None:
        raise InputError("--workers and --scheduler were both given: the cluster's workers are used with --scheduler")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"workers = {workers!r} is invalid: allowed is an integer >= 1")
    design = make_design(study)
    validate_design(study, design)
    client = _connect(scheduler) if scheduler else None
    try:
        store = ResultStore(out, study, len(design), fresh=fresh)
    except BaseException:
        if client is not None:
            client.close()
        raise
    try:
        todo = store.missing()  # may refuse: a bad chunk that cannot be set aside
    except BaseException:
        store.close()
        if client is not None:
            client.close()
        raise
    reused = store.n_chunks - len(todo)
    n_todo = sum(store.chunk_range(i)[1] - store.chunk_range(i)[0] for i in todo)
    if workers is None:
        workers = default_workers() if n_todo >= SERIAL_BELOW else 1
    if scheduler:
        mode = f"dask({scheduler})"
    elif workers == 1 or len(todo) <= 1:
        mode = "serial"
    else:
        mode = f"processes({min(workers, len(todo))})"
    bar = progress if isinstance(progress, Progress) else Progress(n_todo, enabled=None if progress else False)
    t0 = time.perf_counter()
    count = [0]

    def on_result(index, values, nfreq):
        store.write_chunk(index, values, nfreq)
        count[0] += 1
        bar(values.shape[0])
        if on_chunk is not None:
            on_chunk(index, reused + count[0])

    tasks = chunk_tasks(study, design, store, todo)
    ok = False
    try:
        try:
            if not todo:
                pass
            elif scheduler:
                _run_chunks(tasks, lambda: client.get_executor(pure=False),
                            max(4, 2 * sum(client.nthreads().values())), on_result)
            elif mode == "serial":
                _run_chunks(tasks, _HereExecutor, 1, on_result)
            else:
                n = min(workers, len(todo))
                _run_chunks(tasks, lambda: _process_pool(n), 2 * n, on_result)
        finally:
            bar.close()
        if store.missing():  # pragma: no cover - every executor either finishes or raises
            raise OutputError("some chunks are missing after the run: run the same command again")
        if todo or not (store.root / RESULTS_FILE).exists():
            store.assemble(design)
        else:
            problem = store.results_problem()
            if problem is not None:
                store.notes.append(f"{store.root / RESULTS_FILE} {problem}: rebuilt from the chunks")
                store.assemble(design)
        ok = True
    finally:
        if not ok and count[0] == 0:
            store.discard()
        store.close()
        if client is not None:
            client.close()
    return RunSummary(store.root / RESULTS_FILE, len(design), store.n_chunks, count[0], reused,
                      time.perf_counter() - t0, mode, tuple(store.notes))


def open_results(path):
    """Load a study's dataset from its results folder (or the ``results.nc`` file itself).

    Parameters
    ----------
    path : str or Path
        The results folder or its ``results.nc``.

    Returns
    -------
    xarray.Dataset
    """
    require("study", "reading study results")
    import xarray as xr

    p = Path(path)
    if p.is_dir():
        p = p / RESULTS_FILE
    if not p.exists():
        raise InputError(f"{path} holds no {RESULTS_FILE}: run `railride sweep STUDY --out {path}` to finish it")
    try:
        return xr.load_dataset(p, engine="h5netcdf")
    except (OSError, ValueError) as exc:
        raise InputError(f"{p} is not a readable results file: {exc}") from None

