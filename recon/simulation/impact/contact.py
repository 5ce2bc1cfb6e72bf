"""The overlap of two participants' outlines, in A's body axes: compiled where it can be
certified, shapely (robust for any input) where not."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import shapely
from shapely.errors import GEOSException

from recon.geometry.kernels import clean_ring
from recon.geometry.outline import outline_polygon, polygonal_parts, relative_transform, rotation
from recon.impact import Participant

__all__ = ["MIN_OVERLAP_AREA", "OVERLAPS", "overlap_rings", "overlap_in_a", "a_to_world", "a_to_b"]

#: [m^2] overlaps smaller than this are rounding, not crush (1 mm x 0.1 mm)
MIN_OVERLAP_AREA = 1e-7
#: overlap-ring vertices whose edges are parallel to within this sine go (spurs, straight runs)
DEGENERATE_SINE = 1e-9
#: how many overlaps this process found by the compiled kernel ("certified") and by shapely, by
#: the kernel's reason for refusing (``recon.geometry.overlap_kernels.REFUSALS``: "near", ...)
OVERLAPS = {"certified": 0}

_overlap = _refusals = None  # the compiled kernel, loaded on first use (recon.geometry.overlap_kernels)


def overlap_in_a(a: Participant, b: Participant, clear_a: float = 0.0, clear_b: float = 0.0,
                 polygon_a: shapely.Polygon | Callable[[], shapely.Polygon] | None = None, certify: bool = True,
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """B's outline in A's body axes, and the overlap polygons' rings packed: ``points``, with ring
    ``i`` at ``points[starts[i]:starts[i + 1]]`` (counter-clockwise, unclosed, cleaned of spurs
    and straight runs; the largest first; polygons of no more than :data:`MIN_OVERLAP_AREA` left
    out). Touching outlines (a line or a point in common) give no ring.

    The compiled overlap (:func:`recon.geometry.overlap_kernels.overlap`) answers where it can
    certify its answer (general position by a margin), with the rings shapely would give; the
    rest (shared or collinear edges, a vertex on an edge, nesting, near ties) goes to shapely,
    where invalid input is repaired with ``make_valid`` and the overlay repeated with snap
    rounding, never silently wrong. ``clear_a`` / ``clear_b`` [m]: clearances the outlines are
    known to have (``is_clear_ring``; 0: not known, the kernel tests). ``polygon_a``: A's outline
    as a polygon (or a function that builds it) for shapely. ``certify=False``: straight to
    shapely (the caller has had the kernel's refusal already).
    """
    global _overlap
    if _overlap is None:
        from recon.geometry.overlap_kernels import overlap as _overlap
    b_in_a = relative_transform(b.outline, a.pose, b.pose)
    outline_a = np.ascontiguousarray(a.outline, dtype=np.float64)
    if certify:
        status, points, starts = _overlap(outline_a, b_in_a, MIN_OVERLAP_AREA, DEGENERATE_SINE, clear_a, clear_b)
        count_overlap(status)
        if status == 0:
            return b_in_a, points, starts
    if callable(polygon_a):
        polygon_a = polygon_a()
    rings = _shapely_rings(outline_polygon(outline_a) if polygon_a is None else polygon_a, b_in_a)
    if not rings:
        return b_in_a, np.empty((0, 2)), np.zeros(1, dtype=np.int64)
    return b_in_a, np.concatenate(rings), np.concatenate(([0], np.cumsum([len(r) for r in rings])))


def count_overlap(status: int) -> None:
    """Count one answer of the compiled overlap in :data:`OVERLAPS`: certified, or the reason it refused."""
    global _refusals
    if status == 0:
        OVERLAPS["certified"] += 1
        return
    if _refusals is None:
        from recon.geometry.overlap_kernels import REFUSALS as _refusals
    reason = _refusals[status]
    OVERLAPS[reason] = OVERLAPS.get(reason, 0) + 1


def overlap_rings(a: Participant, b: Participant, polygon_a: shapely.Polygon | None = None,
                  ) -> tuple[np.ndarray, list[np.ndarray]]:
    """B's outline in A's body axes, and the counter-clockwise rings of the overlap polygons
    (:func:`overlap_in_a`, the rings as a list)."""
    b_in_a, points, starts = overlap_in_a(a, b, polygon_a=polygon_a)
    return b_in_a, rings_of(points, starts)


def rings_of(points: np.ndarray, starts: np.ndarray) -> list[np.ndarray]:
    """Packed rings as a list of arrays (views of ``points``)."""
    return [points[starts[i]:starts[i + 1]] for i in range(len(starts) - 1)]


def _shapely_rings(pa: shapely.Polygon, b_in_a: np.ndarray) -> list[np.ndarray]:
    """The overlap's rings by shapely (GEOS's overlay)."""
    pb = outline_polygon(b_in_a)
    try:  # (disjoint outlines give an empty overlay: no intersects() test first, it costs as much)
        inter = pa.intersection(pb)
    except GEOSException:
        pa2 = _valid(pa)
        pb2 = _valid(pb)
        inter = shapely.intersection(pa2, pb2, grid_size=1e-6)
    parts = polygonal_parts(inter, MIN_OVERLAP_AREA)
    if len(parts) > 1:
        parts.sort(key=lambda p: (-p.area, p.centroid.x, p.centroid.y))
    rings = [clean_ring(shapely.get_coordinates(p.exterior), DEGENERATE_SINE) for p in parts]
    return [r for r in rings if len(r) >= 3]


def _valid(p: shapely.Polygon) -> shapely.Geometry:
    parts = polygonal_parts(shapely.make_valid(p))
    return shapely.union_all(parts) if parts else shapely.Polygon()


def a_to_world(points: np.ndarray, a: Participant) -> np.ndarray:
    """Points in A's body axes -> global frame."""
    return np.asarray(points, dtype=float) @ rotation(a.angle).T + a.position


def a_to_b(points: np.ndarray, a: Participant, b: Participant) -> np.ndarray:
    """Points in A's body axes -> B's body axes."""
    return relative_transform(points, b.pose, a.pose)
