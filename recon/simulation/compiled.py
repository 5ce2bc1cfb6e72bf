"""The compiled kernels on a new machine: whether numba's on-disk cache has them, and filling it.

numba compiles a kernel the first time a process calls it, and keeps the machine code in its
cache beside the sources (``__pycache__``, or ``NUMBA_CACHE_DIR``); every later process loads it
from there in milliseconds. The kernels are those of :mod:`recon.geometry.kernels`,
:mod:`recon.simulation.impact.crush_kernels`, :mod:`recon.simulation.vehicle.kernels`,
:mod:`recon.simulation.engine.proximity` and :mod:`recon.geometry.overlap_kernels`. Compiling
them all takes about 45 s of one core's time (53.8 s measured at a load of 12 on 2 cores; the
set before the compiled overlap and step of issue 25, 36 s at a load of 7), most of it in
numba's own type inference and lowering, a fixed cost of a few tenths of a second per function;
LLVM's optimisation is a small part (measured: ``NUMBA_OPT=1`` compiles about a tenth faster for
the same run time; ``NUMBA_OPT=0`` a fifth faster, but the paper's scene then runs 1.2-2.4 times
slower and numba cannot cache the kernels at all). So the first command that needs
them compiles them all at once in parallel processes (:func:`compile_kernels`), one line on
standard error saying so, and no later run compiles anything (``tests/test_compile_once.py``).
Kernels compile once per specialization: a literal integer argument (``f(x, 3)``) makes one of
its own, so the kernels pass ``np.int64`` values.

The kernels are grouped in *units* (:data:`UNITS`): each calls its kernels through the functions
the engine calls them with, with the argument types a run gives them, so that the cache holds
exactly the specializations a run asks for. A unit is the grain of the parallel compile; a new
kernel goes into a unit (or a new one), with its measured cost in :data:`UNIT_SECONDS`, and
``tools/bench_compile.py`` measures them all. The workers hold a lock while they write a cache
entry (numba's own writes assume one writer per kernel).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

__all__ = ["uncached_kernels", "load_kernels", "compile_kernels", "compile_jobs", "compile_estimate",
           "skip_blas_probe", "COMPILE_NOTICE", "UNITS", "UNIT_SECONDS"]

#: the line on standard error before the first compile; ``{estimate}`` from :func:`compile_estimate`
COMPILE_NOTICE = ("recon: compiling the numba kernels for this machine, once "
                  "(about {estimate:.0f} s on {jobs} core{plural})...")


def _entry_points() -> tuple:
    """Every kernel recon calls from Python: those of every impact step (:func:`_impact_entry_points`)
    and those only some impacts need (an outline past its vertex bound, a rigid first contact), and the
    pre-impact phase's lone runs."""
    from recon.geometry import kernels as gk
    from recon.simulation.impact import crush_kernels as ck
    from recon.simulation.vehicle import kernels as vk

    return _impact_entry_points() + (gk.clip_ears, ck.edge_owners, ck.sliding_velocity, ck.effective_compliance,
                                     ck.contact_impulse, ck.friction_impulse, vk.lone_run)


def _impact_entry_points() -> tuple:
    """The kernels every incremental impact step and every engine step call from Python."""
    from recon.geometry import kernels as gk
    from recon.geometry import overlap_kernels as ok
    from recon.simulation.engine import proximity as pk
    from recon.simulation.impact import crush_kernels as ck
    from recon.simulation.vehicle import kernels as vk

    return (ok.overlap, ck.crush_step, ck.step_impulse, ck.split_ring, ck.splice, ck.simplify_kept, ck.impact_plane_angle,
            ck.impact_point, ck.boundary_chains, gk.is_clear_ring, gk.ring_signed_area, gk.rigid_transform,
            gk.clean_ring, vk.tire_phase, vk.all_finite, vk.rest_candidates, pk.near_contact, pk.pack_outline,
            pk.outlines_apart, pk.after_step)


def uncached_kernels(impact_only: bool = False) -> list[str]:
    """Names of the kernels recon calls (with ``impact_only``, those of every impact step) that the
    next process will have to compile: nothing in the cache for them, or only entries of older
    sources (:func:`recon.geometry.kernels.source_stamp`), or no cache at all (compiled in memory
    in every process)."""
    missing = []
    for kernel in (_impact_entry_points() if impact_only else _entry_points()):
        cache = getattr(kernel, "_cache", None)
        if type(cache).__name__ == "NullCache":
            missing.append(kernel.__name__)
            continue
        try:
            entries = cache._cache_file._load_index()  # numba internals: {} if none, or stale
        except AttributeError:  # (no notice if they move)
            continue
        except Exception:  # an unreadable index: numba will compile and write it again
            entries = {}
        if not entries:
            missing.append(kernel.__name__)
    return missing


# -- the units: each calls its kernels as a run does --------------------------------------------
def _square(dx: float = 0.0, dy: float = 0.0):  # type: ignore[no-untyped-def]
    import numpy as np

    return np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]) + np.array([dx, dy])


def _crush_unit() -> None:
    """The crush of an impact step (sections 2.3-2.4): chains, interface, plane, point, and the
    crushed parts cut off the outlines, one step end to end (``crush_step``) and each part alone.
    One unit: ``crush_step`` calls every kernel of the split and of the cut, which a worker of
    their own would compile over again."""
    import numpy as np

    from recon.geometry import kernels as gk
    from recon.simulation.impact import crush

    a, b = _square(), _square(1.5, 0.5)
    ring = np.array([[1.5, 0.5], [2.0, 0.5], [2.0, 2.0], [1.5, 2.0]])  # their overlap
    split = crush.split_crushed_region([ring], a, b, 0.5, 16)
    crush.boundary_chains(ring, a, b)
    crush.has_shared_edges(ring, a, b)
    crush.impact_plane_angle(split.interfaces)
    crush.impact_point(split.interfaces, split.centroid_1, split.centroid_2)
    crush.crush_step(ring, np.array([0, 4], dtype=np.int64), a, b, a, (1.0, 0.0, -1.5, -0.5), 0.5, 16, 0.1, 1.0,
                     True, True, 4.0, 4.0, 1e-9, 64)
    inter = np.array([[2.0, 0.5], [1.75, 1.25], [1.5, 2.0]])  # an interface, from P to Q
    cut, kept = crush.splice_outline(a, inter[-1], inter[0], inter)
    crush.simplify_kept(cut, kept, 1e-3)
    gk.is_clear_ring(cut, 1e-9)
    gk.clip_ears(np.ascontiguousarray(cut), 3, 1e-9)
    gk.ring_signed_area(cut)
    gk.rigid_transform(a, 1.0, 0.0, 0.0, 0.0)
    gk.clean_ring(np.concatenate((ring, ring[:1])), 1e-9)


def _overlap_unit() -> None:
    """The compiled overlap of two outlines (certified, or refused for shapely), and the impulse
    at the impact point (Eqs. 2-5): a step's, and the rigid model's and the unloading's parts."""
    import numpy as np

    from recon.geometry import overlap_kernels as ok
    from recon.simulation.impact import crush

    a, b = _square(), _square(1.5 + 1e-3, 0.5 + 1e-3)
    ok.overlap(a, b, 1e-7, 1e-9, 0.0, 0.0)
    crush.step_impulse((1.75, 1.25), 0.1, ((0.0, 0.0), 0.0), np.zeros(2), 0.0, 1.0, 1.0, ((1.5, 0.5), 0.0),
                       np.zeros(2), 0.0, 1.0, 1.0, 1.0, 0.5, np.array([[2.0, 0.5], [1.5, 2.0]]))
    t, n = np.array([1.0, 0.0]), np.array([0.0, -1.0])
    crush.sliding_velocity(np.zeros(2), 0.0, t, np.zeros(2), 0.0, n)
    crush.effective_compliance(1.0, 1.0, t, 1.0, 1.0, n, t, n)
    crush.contact_impulse(0.1, 1.0, 1.0, 0.0, 1.0, 1.0, 0.5)
    crush.friction_impulse(0.1, 1.0, 0.0, 1.0, 0.5)


def _tire_unit() -> None:
    """The tire phase and the engine's per-step checks, with the argument types the engine gives them."""
    import numpy as np

    from recon.simulation.vehicle import kernels as vk

    state = np.zeros((2, 6))
    rows = np.arange(2, dtype=np.int64)
    vk.tire_phase(state, np.zeros((0, vk.V_COLUMNS)), np.zeros((0, 4, vk.W_COLUMNS)), np.zeros((0, 3)),
                  np.zeros((0, vk.Z_COLUMNS)), np.zeros((0, 2)), 0.8, 0.0, 0.005, np.zeros((0, 2)), np.zeros((2, 3)))
    vk.all_finite(state)
    vk.rest_candidates(state, rows, np.zeros(2, dtype=np.bool_), 0.02, 0.01, np.zeros(2, dtype=np.int64))
    # the pre-impact phase's lone runs (recon.simulation.engine.solo.LoneVehicle)
    vk.lone_run(np.zeros(vk.V_COLUMNS), np.zeros((4, vk.W_COLUMNS)), np.zeros((1, 3)), np.zeros((0, vk.Z_COLUMNS)),
                np.zeros((0, 2)), 0.8, 1500.0, 2500.0, np.array([0.0, 0.005]), np.zeros((2, 6)))


def _proximity_unit() -> None:
    """The engine's near-contact test (when the fine step begins and ends)."""
    import numpy as np

    from recon.simulation.engine import proximity as pk

    a, b = _square(), _square(1.5, 0.5)
    state = np.zeros((2, 6))
    rows = np.arange(2, dtype=np.int64)
    hulls, outlines = np.zeros((2, 4, 2)), np.zeros((2, 4, 2))
    hull_counts, counts = np.zeros(2, dtype=np.int64), np.zeros(2, dtype=np.int64)
    for slot, ring in enumerate((a, b)):
        pk.pack_outline(np.ascontiguousarray(ring), slot, hulls, hull_counts, outlines, counts)
    pk.near_contact(state, rows, np.ones(2), hulls, hull_counts, outlines, counts, np.zeros((0, 3, 2)),
                    np.zeros((0, 3)), 0.005, 0.01, np.zeros(2, dtype=np.int64), np.full(2, -1, dtype=np.int64))
    pk.after_step(state, rows, np.zeros(2, dtype=np.bool_), 0.02, 0.01, np.zeros(2, dtype=np.int64), np.ones(2), hulls,
                  hull_counts, outlines, counts, np.zeros((0, 3, 2)), np.zeros((0, 3)), 0.005, 0.01, True,
                  np.zeros(2, dtype=np.int64), np.full(2, -1, dtype=np.int64))
    pk.outlines_apart(np.ascontiguousarray(a), (0.0, 0.0, 0.0), np.ascontiguousarray(b), (5.0, 0.0, 0.0), 1e-6)


#: the units of the compile, by name
UNITS: dict[str, Callable[[], None]] = {
    "crush": _crush_unit,
    "overlap": _overlap_unit,
    "tires": _tire_unit,
    "proximity": _proximity_unit,
}

#: [s] one core's time to compile each unit alone with a cold cache (``python tools/bench_compile.py``,
#: its "alone" part, on a 2-core AMD EPYC machine); for the notice's estimate and the units' order.
#: crush and overlap measured at a load of 12 (31.0 and 13.6 s CPU, tires there 6.0 against 5.1
#: quiet), scaled by that ratio
UNIT_SECONDS: dict[str, float] = {"crush": 26.0, "overlap": 10.0, "tires": 5.1, "proximity": 6.8}
#: [s] a worker's start: Python, numpy, numba, the kernel modules
_WORKER_START = 1.0


def load_kernels() -> None:
    """Compile, or load from the cache, every kernel recon calls, in this process.

    Called before forking worker processes, so that they start with the kernels in memory and
    never have to compile (or touch numba's compiler, whose threads a fork does not copy).
    """
    for unit in UNITS.values():
        unit()


def compile_jobs() -> int:
    """The processes :func:`compile_kernels` would start: the cores this process may use, at
    most one per unit."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, len(UNITS)))


def _plan(jobs: int) -> list[list[str]]:
    """The units of each worker: longest first, each to the worker with the least so far."""
    loads: list[tuple[float, list[str]]] = [(0.0, []) for _ in range(jobs)]
    for name in sorted(UNITS, key=lambda n: -UNIT_SECONDS.get(n, 5.0)):
        k = min(range(jobs), key=lambda i: loads[i][0])
        seconds, names = loads[k]
        loads[k] = (seconds + UNIT_SECONDS.get(name, 5.0), names + [name])
    return [names for _, names in loads if names]


def compile_estimate(jobs: int) -> float:
    """[s] the measured compile time of every unit spread over ``jobs`` processes."""
    return _WORKER_START + max(sum(UNIT_SECONDS.get(n, 5.0) for n in names) for names in _plan(jobs))


def compile_kernels(jobs: int | None = None, stream=None) -> bool:  # type: ignore[no-untyped-def]
    """Fill numba's cache with every kernel recon calls, if it lacks any, then load them here.

    With more than one job the units are compiled in that many fresh processes at once (numba
    compiles one function at a time in a process); :data:`COMPILE_NOTICE` goes to ``stream``
    first (standard error by default; None: nothing), finished on the same line with the time
    it took. Returns whether anything was compiled. Without a cache (numba found no writable
    place for one) there is nothing to fill: the kernels compile in memory as they are called.
    """
    missing = uncached_kernels()
    if not missing or any(type(getattr(k, "_cache", None)).__name__ == "NullCache" for k in _entry_points()):
        return False
    jobs = compile_jobs() if jobs is None else max(1, int(jobs))
    out = sys.stderr if stream is None else stream
    start = time.monotonic()
    out.write(COMPILE_NOTICE.format(estimate=compile_estimate(jobs), jobs=jobs, plural="s" if jobs > 1 else ""))
    out.flush()
    done = False
    try:
        if jobs > 1:
            _compile_in_workers(_plan(jobs))
        load_kernels()  # whatever a worker could not do is compiled here; the rest loads from the cache
        done = True
    finally:
        out.write(f" done in {time.monotonic() - start:.0f} s\n" if done else "\n")
        out.flush()
    return True


def _compile_in_workers(plan: Sequence[Sequence[str]]) -> None:
    """Run each worker's units in a fresh interpreter that imports this recon; wait for all.

    A worker that fails leaves its units to the caller (its error shows again there)."""
    root = str(Path(__file__).resolve().parents[2])  # the folder that holds recon/
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH", "")) if p))
    workers = [subprocess.Popen([sys.executable, "-c", "import sys; from recon.simulation.compiled import _worker; "
                                 "_worker(sys.argv[1:])", *names], env=env, stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for names in plan]
    try:
        for w in workers:
            w.wait()
    finally:
        for w in workers:
            if w.poll() is None:
                w.kill()
                w.wait()


def _worker(names: Sequence[str]) -> None:
    """In a compile worker: the named units, each cache entry written under a lock."""
    skip_blas_probe()
    _lock_cache_writes()
    for name in names:
        UNITS[name]()


def _lock_cache_writes() -> None:
    """Make numba write each cache entry under an exclusive file lock in its cache folder.

    numba reads a kernel's index, picks a data file name and writes both without a lock: two
    processes that compile two specializations of one kernel at once could pair one's index with
    the other's data. Under the lock each writer sees the other's entries. Only in this process
    (a compile worker); on a platform without ``fcntl`` nothing changes.
    """
    try:
        import fcntl

        from numba.core.caching import IndexDataCacheFile
    except ImportError:
        return
    save = IndexDataCacheFile.save

    def locked_save(self, key, data):  # type: ignore[no-untyped-def]
        with open(os.path.join(self._cache_path, "recon-compile.lock"), "a") as lock:  # one per cache folder
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                return save(self, key, data)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)

    IndexDataCacheFile.save = locked_save


def skip_blas_probe() -> bool:
    """Start numba without its BLAS probe, in a process of the ``recon`` command only.

    The first kernel a process loads sets up numba's compiler, whose array library asks whether
    a BLAS is there for ``np.dot`` and the like by importing ``scipy.linalg.cython_blas``: with
    scipy installed that imports all of scipy.linalg, 0.2-0.4 s of a ``recon run`` that takes
    about a second. No recon kernel calls BLAS, so the command lets numba find none (the import
    fails for that one moment; scipy works as usual afterwards). A library user's process is left
    alone: their own numba code may want BLAS. Returns whether the probe was skipped (False if
    numba's array library was loaded already).
    """
    if "numba.np.arraymath" in sys.modules:
        return False
    probe = "scipy.linalg.cython_blas"
    if probe in sys.modules:  # scipy.linalg is loaded already: nothing to gain
        return False
    sys.modules[probe] = None  # type: ignore[assignment]  # an import of it raises ImportError
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules[probe]
    return True
