"""Whether the compiled kernels are in numba's on-disk cache yet (the first run compiles them).

A fresh install spends about 15 s compiling :mod:`recon.impact.crush_kernels` and
:mod:`recon.geometry_kernels` the first time an impact runs; every later process loads them
from the cache beside the sources. The command line says so once, on a terminal, instead of
appearing to hang.
"""

from __future__ import annotations

import os

__all__ = ["uncached_kernels", "COMPILE_NOTICE"]

COMPILE_NOTICE = "recon: compiling the impact kernels for this machine (first run only, about 15 s)"


def uncached_kernels() -> list[str]:
    """Names of the kernels an impact step calls that have no cache index on disk yet."""
    from recon import geometry_kernels as gk
    from recon.impact import crush_kernels as ck

    entry_points = (ck.split_ring, ck.splice, ck.simplify_kept, ck.impact_plane_angle, ck.impact_point,
                    gk.is_simple_ring, gk.ring_signed_area, gk.rigid_transform, gk.clean_ring)
    missing = []
    for kernel in entry_points:
        try:
            index = kernel._cache._cache_file._index_path  # numba internals: no notice if they move
        except AttributeError:
            continue
        if not os.path.exists(index):
            missing.append(kernel.__name__)
    return missing
