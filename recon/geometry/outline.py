"""Plan-view geometry helpers: geometry in, numbers out (numpy and shapely, no pymunk).

Outlines are ``(n, 2)`` float arrays of vertices in counter-clockwise order, *not* closed
(the first vertex is not repeated). Body axes have their origin at the centre of gravity.
"""

from __future__ import annotations

import math
import struct
import sys
from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

__all__ = [
    "rotation",
    "to_world",
    "to_body",
    "relative_pose",
    "relative_transform",
    "as_outline",
    "outline_polygon",
    "polygonal_parts",
    "signed_area",
    "overlap_area",
    "remove_degenerate_vertices",
]


def rotation(angle: float) -> np.ndarray:
    """2x2 matrix rotating a vector counter-clockwise by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def to_world(points: np.ndarray, position: Sequence[float], angle: float) -> np.ndarray:
    """Body-axes points of a body at ``position`` [m], heading ``angle`` [rad] -> global frame."""
    return np.asarray(points, dtype=float) @ rotation(angle).T + np.asarray(position, dtype=float)


def to_body(points: np.ndarray, position: Sequence[float], angle: float) -> np.ndarray:
    """Global points -> body axes of a body at ``position``, heading ``angle`` (inverse of :func:`to_world`)."""
    return (np.asarray(points, dtype=float) - np.asarray(position, dtype=float)) @ rotation(angle)


def relative_pose(pose_a: tuple, pose_b: tuple) -> tuple[float, float, float, float]:
    """``(cos, sin, tx, ty)`` of the rigid motion that takes body B's axes to body A's
    (``recon.geometry.kernels.rigid_transform``'s arguments). ``pose = ((x, y), angle)``."""
    (pa, ta), (pb, tb) = pose_a, pose_b
    dx, dy = float(pb[0]) - float(pa[0]), float(pb[1]) - float(pa[1])
    ca, sa = math.cos(ta), math.sin(ta)
    dtheta = tb - ta
    return math.cos(dtheta), math.sin(dtheta), ca * dx + sa * dy, -sa * dx + ca * dy


def relative_transform(points_b: np.ndarray, pose_a: tuple, pose_b: tuple) -> np.ndarray:
    """Body-axes points of body B expressed in the body axes of body A.

    ``pose = ((x, y), angle)`` for each body.
    """
    global _rigid_transform
    if _rigid_transform is None:  # compiled: loaded on first use, not with a scene
        from recon.geometry.kernels import rigid_transform as _rigid_transform
    return _rigid_transform(np.ascontiguousarray(points_b, dtype=np.float64), *relative_pose(pose_a, pose_b))


_rigid_transform = None


def signed_area(ring: np.ndarray) -> float:
    """Shoelace signed area of an unclosed ring [m^2]; positive when counter-clockwise.

    The arithmetic of :func:`recon.geometry.kernels.ring_signed_area`, term for term, in plain
    Python: loading a scene uses it, and loading a scene starts no compiler (``recon check``).
    """
    pts = np.asarray(ring, dtype=np.float64).tolist()
    n = len(pts)
    s = 0.0
    for i in range(n):
        (xi, yi), (xk, yk) = pts[i], pts[i + 1 if i + 1 < n else 0]
        s += xi * yk - xk * yi
    return 0.5 * s


def as_outline(points: Sequence[Sequence[float]]) -> np.ndarray:
    """A counter-clockwise, unclosed ``(n, 2)`` array from any ring of points."""
    ring = np.asarray(points, dtype=float)
    if len(ring) > 1:
        (x0, y0), (xl, yl) = ring[0].tolist(), ring[-1].tolist()
        if x0 == xl and y0 == yl:
            ring = ring[:-1]
    if signed_area(ring) < 0:
        ring = ring[::-1].copy()
    return ring


#: WKB header of a 2-D polygon with one ring, in this machine's byte order
_WKB_POLYGON = struct.pack("=BII", sys.byteorder == "little", 3, 1)


def outline_polygon(outline: np.ndarray) -> Polygon:
    """shapely Polygon of an outline array (the ring closed as ``shapely.polygons`` closes it).

    Built from WKB, the same coordinates bit for bit at half the cost of ``shapely.polygons``
    on the small outlines of an impact step.
    """
    ring = np.asarray(outline, dtype=float)
    if ring.ndim != 2 or ring.shape[1] != 2 or len(ring) < 3:
        return shapely.polygons(ring)  # shapely's own handling (and errors)
    first = ring[0]
    closed = first.tolist() == ring[-1].tolist()
    n = len(ring) if closed else len(ring) + 1
    body = ring.tobytes() if closed else ring.tobytes() + first.tobytes()
    return shapely.from_wkb(_WKB_POLYGON + struct.pack("=I", n) + body)


def polygonal_parts(geom: shapely.Geometry, min_area: float = 0.0) -> list[Polygon]:
    """The polygons in any overlay result, dropping points, lines and parts of area <= ``min_area``.

    Overlays of touching outlines return LineStrings, Points or mixed collections; only their
    polygonal parts are crushed area.
    """
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom] if geom.area > min_area else []
    return [p for p in shapely.get_parts(geom) if p.geom_type == "Polygon" and p.area > min_area]


def overlap_area(outline_a: np.ndarray, pose_a: tuple, outline_b: np.ndarray, pose_b: tuple) -> float:
    """Area [m^2] common to two outlines at their poses ``((x, y), angle)``."""
    pa = outline_polygon(outline_a)
    pb = outline_polygon(relative_transform(outline_b, pose_a, pose_b))
    if not pa.intersects(pb):
        return 0.0
    return float(sum(p.area for p in polygonal_parts(pa.intersection(pb))))


def remove_degenerate_vertices(ring: np.ndarray, eps: float = 1e-9) -> np.ndarray:
    """Drop repeated vertices, vertices in the middle of a straight run, and zero-width spikes.

    Overlays of outlines whose edges coincide (a vehicle sliding along the wall of the dent it
    cut) return rings with such spurs; they enclose no area but would be taken for boundary.
    A vertex goes when its two edges are parallel to within ``eps`` (the sine of the angle);
    one of each run of such vertices per pass, so that spikes fold up cleanly, until none is
    left or three vertices remain.
    """
    from recon.geometry.kernels import drop_degenerate_vertices

    return drop_degenerate_vertices(np.ascontiguousarray(ring, dtype=np.float64), float(eps))
