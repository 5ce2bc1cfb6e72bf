"""Whether the compiled kernels are in numba's on-disk cache yet (the first run compiles them).

A fresh install spends about 20 s compiling :mod:`recon.simulation.impact.crush_kernels`,
:mod:`recon.geometry.kernels`, :mod:`recon.simulation.vehicle.kernels` and :mod:`recon.simulation.engine.proximity`
the first time a run needs them; every later process loads them from the cache beside the
sources. The command line says so once, on a terminal, instead of
appearing to hang.
"""

from __future__ import annotations

import os

__all__ = ["uncached_kernels", "load_kernels", "skip_blas_probe", "COMPILE_NOTICE"]

COMPILE_NOTICE = "recon: compiling the impact kernels for this machine (first run only, about 20 s)"


def _entry_points() -> tuple:
    """Every kernel recon calls from Python: those of every impact step (:func:`_impact_entry_points`)
    and those only some impacts need (an outline past its vertex bound, a rigid first contact)."""
    from recon.geometry import kernels as gk
    from recon.simulation.impact import crush_kernels as ck

    return _impact_entry_points() + (gk.clip_ears, ck.edge_owners)


def _impact_entry_points() -> tuple:
    """The kernels every incremental impact step and every engine step call from Python."""
    from recon.geometry import kernels as gk
    from recon.geometry import overlap_kernels as ok
    from recon.simulation.engine import proximity as pk
    from recon.simulation.impact import crush_kernels as ck
    from recon.simulation.vehicle import kernels as vk

    return (ok.overlap, ck.crush_step, ck.split_ring, ck.splice, ck.simplify_kept, ck.impact_plane_angle,
            ck.impact_point, ck.boundary_chains, gk.is_clear_ring, gk.ring_signed_area, gk.rigid_transform,
            gk.clean_ring, vk.tire_phase, vk.all_finite, vk.rest_candidates, pk.near_contact, pk.pack_outline,
            pk.outlines_apart)


def uncached_kernels(impact_only: bool = False) -> list[str]:
    """Names of the kernels recon calls (with ``impact_only``, those of every impact step) that the
    next process will have to compile: no cache index on disk yet, or no cache at all (compiled in
    memory in every process)."""
    missing = []
    for kernel in (_impact_entry_points() if impact_only else _entry_points()):
        cache = getattr(kernel, "_cache", None)
        if type(cache).__name__ == "NullCache":
            missing.append(kernel.__name__)
            continue
        try:
            index = cache._cache_file._index_path  # numba internals: no notice if they move
        except AttributeError:
            continue
        if not os.path.exists(index):
            missing.append(kernel.__name__)
    return missing


def load_kernels() -> None:
    """Compile, or load from the cache, every kernel an impact step calls, in this process.

    Called before forking worker processes, so that they start with the kernels in memory and
    never have to compile (or touch numba's compiler, whose threads a fork does not copy).
    """
    import numpy as np

    from recon.geometry import kernels as gk
    from recon.geometry import overlap_kernels as ok
    from recon.simulation.impact import crush

    a = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    b = a + np.array([1.5, 0.5])
    ring = np.array([[1.5, 0.5], [2.0, 0.5], [2.0, 2.0], [1.5, 2.0]])  # their overlap
    _, points, starts = ok.overlap(a, b + 1e-3, 1e-7, 1e-9, 0.0, 0.0)
    crush.crush_step(points, starts, a, b, b, (1.0, 0.0, 0.0, 0.0), 0.5, 16, 0.1, 1.0, True, True, 4.0, 4.0, 1e-9, 64)
    split = crush.split_crushed_region([ring], a, b, 0.5, 16)
    crush.boundary_chains(ring, a, b)
    crush.has_shared_edges(ring, a, b)
    crush.impact_plane_angle(split.interfaces)
    crush.impact_point(split.interfaces, split.centroid_1, split.centroid_2)
    inter = split.interfaces[0]
    cut, kept = crush.splice_outline(a, inter[-1], inter[0], inter)
    crush.simplify_kept(cut, kept, 1e-3)
    gk.is_clear_ring(cut, 1e-9)
    gk.clip_ears(np.ascontiguousarray(cut), 3, 1e-9)
    gk.ring_signed_area(cut)
    gk.rigid_transform(a, 1.0, 0.0, 0.0, 0.0)
    gk.clean_ring(np.concatenate((ring, ring[:1])), 1e-9)
    _load_engine_kernels(a, b)


def _load_engine_kernels(a, b) -> None:  # type: ignore[no-untyped-def]
    """The tire phase's and the engine's kernels, with the argument types the engine gives them."""
    import numpy as np

    from recon.simulation.engine import proximity as pk
    from recon.simulation.vehicle import kernels as vk

    state = np.zeros((2, 6))
    rows = np.arange(2, dtype=np.int64)
    vk.tire_phase(state, np.zeros((0, vk.V_COLUMNS)), np.zeros((0, 4, vk.W_COLUMNS)), np.zeros((0, 3)),
                  np.zeros((0, vk.Z_COLUMNS)), np.zeros((0, 2)), 0.8, 0.0, 0.005, np.zeros((0, 2)), np.zeros((2, 3)))
    vk.all_finite(state)
    vk.rest_candidates(state, rows, np.zeros(2, dtype=np.bool_), 0.02, 0.01, np.zeros(2, dtype=np.int64))
    hulls, outlines = np.zeros((2, 4, 2)), np.zeros((2, 4, 2))
    hull_counts, counts = np.zeros(2, dtype=np.int64), np.zeros(2, dtype=np.int64)
    for slot, ring in enumerate((a, b)):
        pk.pack_outline(np.ascontiguousarray(ring), slot, hulls, hull_counts, outlines, counts)
    pk.near_contact(state, rows, np.ones(2), hulls, hull_counts, outlines, counts, np.zeros((0, 3, 2)),
                    np.zeros((0, 3)), 0.005, 0.01)
    pk.outlines_apart(np.ascontiguousarray(a), (0.0, 0.0, 0.0), np.ascontiguousarray(b), (5.0, 0.0, 0.0), 1e-6)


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
    import sys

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
