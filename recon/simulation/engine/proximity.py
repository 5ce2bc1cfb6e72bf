"""Which bodies could touch soon: the engine's near-contact test, compiled (numba).

The engine takes the fine (impact) time step while two bodies could come into contact within
the next step. Two convex hulls that are ``d`` apart cannot touch within a time ``h`` if
``d > h (|v_i - v_j| + |w_i| R_i + |w_j| R_j) + margin``: no point of either body moves towards
the other faster than that (``R`` the reach of a body's outline from its CG, the velocities held
over ``h``; ``margin`` covers the small change the tires make). The bound holds for any two rigid
outlines, convex or not. Each pair is tested with its bounding circles first, then with its
convex hulls, and only the pairs still close with the outlines themselves: a crushed outline is
concave, and its hull would keep a pair "close" while one body slides out of the other's dent.
So the fine step ends as soon as a separated pair has moved apart. A fixed obstacle is tested
against its triangles the same way.

Every pair is tested in one compiled loop (a few nanoseconds for a distant pair).

Arrays (float64): ``state`` one row per pymunk body as ``pymunk.batch`` reads it (angle, x, y, vx,
vy, w); ``rows[k]`` vehicle k's row; ``hulls[k, :hull_counts[k]]`` its convex hull in body axes
(counter-clockwise) and ``outlines[k, :counts[k]]`` its outline; ``triangles[t]`` the obstacles' triangles (global frame) with their bounding
circles ``tri_circles[t] = (cx, cy, r)``.
"""

from __future__ import annotations

import math

import numpy as np

from recon.geometry.kernels import _point_in_ring, _segments_meet, jit, point_segment_distance2
from recon.simulation.vehicle.kernels import all_finite, rest_candidates

__all__ = ["convex_hull", "pack_outline", "reach", "convex_distance", "outline_distance", "outlines_within", "near_contact",
           "outlines_apart", "after_step"]


@jit
def _cross(ox: float, oy: float, ax: float, ay: float, bx: float, by: float) -> float:
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


@jit
def convex_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of ``(n, 2)`` points, counter-clockwise, without collinear vertices
    (Andrew's monotone chain)."""
    n = points.shape[0]
    # by x, then by y, ties in input order: a stable insertion sort (a few dozen points; numpy's
    # argsort would cost seconds of compile time)
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        px, py = points[i, 0], points[i, 1]
        j = i - 1
        while j >= 0 and (points[order[j], 0] > px or (points[order[j], 0] == px and points[order[j], 1] > py)):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = i
    hull = np.empty((2 * n + 1, 2))
    k = 0
    for idx in range(n):
        px, py = points[order[idx], 0], points[order[idx], 1]
        while k >= 2 and _cross(hull[k - 2, 0], hull[k - 2, 1], hull[k - 1, 0], hull[k - 1, 1], px, py) <= 0.0:
            k -= 1
        hull[k, 0], hull[k, 1] = px, py
        k += 1
    lower = k + 1
    for idx in range(n - 2, -1, -1):
        px, py = points[order[idx], 0], points[order[idx], 1]
        while k >= lower and _cross(hull[k - 2, 0], hull[k - 2, 1], hull[k - 1, 0], hull[k - 1, 1], px, py) <= 0.0:
            k -= 1
        hull[k, 0], hull[k, 1] = px, py
        k += 1
    m = max(k - 1, 1)
    out = np.empty((m, 2))
    for r in range(m):
        out[r, 0], out[r, 1] = hull[r, 0], hull[r, 1]
    return out


@jit
def pack_outline(outline: np.ndarray, slot: int, hulls: np.ndarray, hull_counts: np.ndarray, outlines: np.ndarray,
                 counts: np.ndarray) -> tuple[int, float, bool]:
    """Store an outline and its convex hull in row ``slot`` of the packed arrays (wide enough);
    returns the hull's vertex count, the outline's reach from the origin (at a hull corner) and
    whether the hull differs from the one the row held (a cut often leaves the hull as it was)."""
    n = outline.shape[0]
    for r in range(n):
        outlines[slot, r, 0], outlines[slot, r, 1] = outline[r, 0], outline[r, 1]
    counts[slot] = n
    hull = convex_hull(outline)
    m = hull.shape[0]
    changed = m != hull_counts[slot]
    for r in range(m):
        if not changed and (hulls[slot, r, 0] != hull[r, 0] or hulls[slot, r, 1] != hull[r, 1]):
            changed = True
        hulls[slot, r, 0], hulls[slot, r, 1] = hull[r, 0], hull[r, 1]
    hull_counts[slot] = m
    return m, reach(hull), changed


@jit
def reach(points: np.ndarray) -> float:
    """[m] the largest distance of a point from the origin (a body's CG)."""
    best = 0.0
    for r in range(points.shape[0]):
        d = math.sqrt(points[r, 0] * points[r, 0] + points[r, 1] * points[r, 1])
        if d > best:
            best = d
    return best


@jit
def _separation(a: np.ndarray, na: int, b: np.ndarray, nb: int) -> float:
    """Largest signed gap of ``b``'s vertices beyond an edge line of the convex CCW polygon ``a``
    (positive: an edge of ``a`` separates them)."""
    best = -math.inf
    for i in range(na):
        j = i + 1 if i + 1 < na else 0
        ex, ey = a[j, 0] - a[i, 0], a[j, 1] - a[i, 1]
        length = math.sqrt(ex * ex + ey * ey)
        if length <= 0.0:
            continue
        nx, ny = ey / length, -ex / length  # outward for a counter-clockwise ring
        gap = math.inf
        for k in range(nb):
            d = nx * (b[k, 0] - a[i, 0]) + ny * (b[k, 1] - a[i, 1])
            if d < gap:
                gap = d
        if gap > best:
            best = gap
    return best


@jit
def convex_distance(a: np.ndarray, na: int, b: np.ndarray, nb: int) -> float:
    """Distance between two convex counter-clockwise polygons (their first ``na``, ``nb`` rows);
    0 when they overlap or touch."""
    if _separation(a, na, b, nb) <= 0.0 and _separation(b, nb, a, na) <= 0.0:
        return 0.0  # no separating edge of either: convex polygons that overlap
    best = math.inf
    for i in range(na):
        for j in range(nb):
            j2 = j + 1 if j + 1 < nb else 0
            d = point_segment_distance2(a[i, 0], a[i, 1], b[j, 0], b[j, 1], b[j2, 0], b[j2, 1])
            if d < best:
                best = d
    for j in range(nb):
        for i in range(na):
            i2 = i + 1 if i + 1 < na else 0
            d = point_segment_distance2(b[j, 0], b[j, 1], a[i, 0], a[i, 1], a[i2, 0], a[i2, 1])
            if d < best:
                best = d
    return math.sqrt(best)


@jit
def outline_distance(a: np.ndarray, na: int, b: np.ndarray, nb: int) -> float:
    """Distance between two simple polygons (their first ``na``, ``nb`` rows, either winding,
    convex or not); 0 when they overlap, touch or one holds the other."""
    best = math.inf
    for i in range(na):
        i2 = i + 1 if i + 1 < na else 0
        for j in range(nb):
            j2 = j + 1 if j + 1 < nb else 0
            if _segments_meet(a[i, 0], a[i, 1], a[i2, 0], a[i2, 1], b[j, 0], b[j, 1], b[j2, 0], b[j2, 1]):
                return 0.0
            # segments that do not meet are closest at an end of one of them
            d = min(point_segment_distance2(a[i, 0], a[i, 1], b[j, 0], b[j, 1], b[j2, 0], b[j2, 1]),
                    point_segment_distance2(b[j, 0], b[j, 1], a[i, 0], a[i, 1], a[i2, 0], a[i2, 1]))
            if d < best:
                best = d
    if _point_in_ring(a[0, 0], a[0, 1], b[:nb]) or _point_in_ring(b[0, 0], b[0, 1], a[:na]):
        return 0.0
    return math.sqrt(best)


@jit
def _gap_to_hull(px: float, py: float, qx: float, qy: float, hull: np.ndarray, nh: int) -> float:
    """A lower bound of the distance from the segment ``p -> q`` to a convex counter-clockwise
    polygon: the largest gap of both ends beyond one of its edge lines (the polygon lies behind
    every one of them)."""
    best = -math.inf
    for e in range(nh):
        f = e + 1 if e + 1 < nh else 0
        ex, ey = hull[f, 0] - hull[e, 0], hull[f, 1] - hull[e, 1]
        length = math.sqrt(ex * ex + ey * ey)
        if length <= 0.0:
            continue
        nx, ny = ey / length, -ex / length
        gap = min(nx * (px - hull[e, 0]) + ny * (py - hull[e, 1]), nx * (qx - hull[e, 0]) + ny * (qy - hull[e, 1]))
        if gap > best:
            best = gap
    return best


@jit
def outlines_within(a: np.ndarray, na: int, hull_a: np.ndarray, nha: int, b: np.ndarray, nb: int,
                    hull_b: np.ndarray, nhb: int, distance: float) -> bool:
    """Whether two simple polygons (first ``na``, ``nb`` rows; their convex hulls given) come
    within ``distance`` of each other (or overlap, or one holds the other):
    :func:`outline_distance` ``<= distance``, testing only the edges of each that come that close
    to the other's hull."""
    keep_b = np.empty(nb, dtype=np.int64)
    kb = 0
    for j in range(nb):
        j2 = j + 1 if j + 1 < nb else 0
        if _gap_to_hull(b[j, 0], b[j, 1], b[j2, 0], b[j2, 1], hull_a, nha) <= distance:
            keep_b[kb] = j
            kb += 1
    d2 = distance * distance
    if kb:
        for i in range(na):
            i2 = i + 1 if i + 1 < na else 0
            if _gap_to_hull(a[i, 0], a[i, 1], a[i2, 0], a[i2, 1], hull_b, nhb) > distance:
                continue
            for r in range(kb):
                j = keep_b[r]
                j2 = j + 1 if j + 1 < nb else 0
                if _segments_meet(a[i, 0], a[i, 1], a[i2, 0], a[i2, 1], b[j, 0], b[j, 1], b[j2, 0], b[j2, 1]) \
                        or point_segment_distance2(a[i, 0], a[i, 1], b[j, 0], b[j, 1], b[j2, 0], b[j2, 1]) <= d2 \
                        or point_segment_distance2(b[j, 0], b[j, 1], a[i, 0], a[i, 1], a[i2, 0], a[i2, 1]) <= d2:
                    return True
    return _point_in_ring(a[0, 0], a[0, 1], b[:nb]) or _point_in_ring(b[0, 0], b[0, 1], a[:na])


@jit
def _placed(hull: np.ndarray, n: int, angle: float, x: float, y: float, out: np.ndarray) -> None:
    c, s = math.cos(angle), math.sin(angle)
    for r in range(n):
        px, py = hull[r, 0], hull[r, 1]
        out[r, 0] = x + c * px - s * py
        out[r, 1] = y + s * px + c * py


@jit
def near_contact(state: np.ndarray, rows: np.ndarray, radii: np.ndarray, hulls: np.ndarray, hull_counts: np.ndarray,
                 outlines: np.ndarray, counts: np.ndarray, triangles: np.ndarray, tri_circles: np.ndarray,
                 horizon: float, margin: float, groups: np.ndarray, partner: np.ndarray) -> bool:
    """Whether any two vehicles, or a moving vehicle and an obstacle, could touch within
    ``horizon`` [s] (or already do), by the bound of the module docstring: the bounding circles,
    then the hulls, then the outlines themselves (``outlines[k, :counts[k]]``, body axes), each
    test only for the pairs the one before could not rule out. Two vehicles of one combination
    (``groups[k]``, the same nonzero number: a tractor and its semitrailer) never touch.
    ``partner[i]`` is the vehicle welded to vehicle i (-1: none; an engaged pair,
    recon.simulation.engine.welds): that pair touches for good and is skipped."""
    n = rows.shape[0]
    m = max(hulls.shape[1], outlines.shape[1])
    hull_a = np.empty((m, 2))
    hull_b = np.empty((m, 2))
    ring_a = np.empty((m, 2))
    ring_b = np.empty((m, 2))
    three = np.int64(3)  # a triangle's vertex count as a plain integer: a literal 3 would compile its own copies
    for i in range(n):
        ri = rows[i]
        ai, xi, yi, vxi, vyi, wi = state[ri, 0], state[ri, 1], state[ri, 2], state[ri, 3], state[ri, 4], state[ri, 5]
        spin_i = abs(wi) * radii[i]
        own = math.sqrt(vxi * vxi + vyi * vyi) + spin_i
        hull_placed = False
        ring_placed = False
        for j in range(i + 1, n):
            if partner[i] == j or (groups[i] != 0 and groups[i] == groups[j]):
                continue
            rj = rows[j]
            dvx, dvy = vxi - state[rj, 3], vyi - state[rj, 4]
            reach = math.sqrt(dvx * dvx + dvy * dvy) + spin_i + abs(state[rj, 5]) * radii[j]
            allowed = reach * horizon + margin
            dx, dy = state[rj, 1] - xi, state[rj, 2] - yi
            if math.sqrt(dx * dx + dy * dy) - radii[i] - radii[j] > allowed:
                continue
            if not hull_placed:
                _placed(hulls[i], hull_counts[i], ai, xi, yi, hull_a)
                hull_placed = True
            _placed(hulls[j], hull_counts[j], state[rj, 0], state[rj, 1], state[rj, 2], hull_b)
            if convex_distance(hull_a, hull_counts[i], hull_b, hull_counts[j]) > allowed:
                continue
            if not ring_placed:
                _placed(outlines[i], counts[i], ai, xi, yi, ring_a)
                ring_placed = True
            _placed(outlines[j], counts[j], state[rj, 0], state[rj, 1], state[rj, 2], ring_b)
            if outlines_within(ring_a, counts[i], hull_a, hull_counts[i], ring_b, counts[j], hull_b, hull_counts[j],
                               allowed):
                return True
        if own > 0.0:
            allowed = own * horizon + margin
            for t in range(triangles.shape[0]):
                dx, dy = tri_circles[t, 0] - xi, tri_circles[t, 1] - yi
                if math.sqrt(dx * dx + dy * dy) - radii[i] - tri_circles[t, 2] > allowed:
                    continue
                if not hull_placed:
                    _placed(hulls[i], hull_counts[i], ai, xi, yi, hull_a)
                    hull_placed = True
                if convex_distance(hull_a, hull_counts[i], triangles[t], three) > allowed:
                    continue
                if not ring_placed:
                    _placed(outlines[i], counts[i], ai, xi, yi, ring_a)
                    ring_placed = True
                if outlines_within(ring_a, counts[i], hull_a, hull_counts[i], triangles[t], three, triangles[t], three,
                                   allowed):
                    return True
    return False


@jit
def after_step(state: np.ndarray, rows: np.ndarray, at_rest: np.ndarray, rest_speed: float, rest_yaw_rate: float,
               candidates: np.ndarray, radii: np.ndarray, hulls: np.ndarray, hull_counts: np.ndarray,
               outlines: np.ndarray, counts: np.ndarray, triangles: np.ndarray, tri_circles: np.ndarray,
               horizon: float, margin: float, need_near: bool, groups: np.ndarray, partner: np.ndarray,
               ) -> tuple[bool, int, bool]:
    """The engine's checks after a step, in one call: ``(finite, n, near)`` -- whether every
    number of the state is finite (:func:`~recon.simulation.vehicle.kernels.all_finite`; if not,
    nothing else is done), the vehicles that may be put to rest
    (:func:`~recon.simulation.vehicle.kernels.rest_candidates` into ``candidates``, ``n`` of
    them) and, with ``need_near``, whether a contact could come within ``horizon``
    (:func:`near_contact` on this state: a caller that puts a vehicle to rest asks again)."""
    if not all_finite(state):
        return False, 0, False
    n = rest_candidates(state, rows, at_rest, rest_speed, rest_yaw_rate, candidates)
    near = False
    if need_near:
        near = near_contact(state, rows, radii, hulls, hull_counts, outlines, counts, triangles, tri_circles, horizon,
                            margin, groups, partner)
    return True, n, near


@jit
def outlines_apart(a: np.ndarray, pose_a: tuple, b: np.ndarray, pose_b: tuple, clearance: float) -> bool:
    """Whether two simple outlines (body axes, each placed at its pose ``(x, y, angle)``) are
    more than ``clearance`` [m] apart: no edge of one meets or comes within ``clearance`` of an
    edge of the other, and neither holds the other. The engine skips the impact model for such a
    pair (the model would find no overlap); a pair that may touch goes to it."""
    na, nb = a.shape[0], b.shape[0]
    pa = np.empty((na, 2))
    pb = np.empty((nb, 2))
    _placed(a, na, pose_a[2], pose_a[0], pose_a[1], pa)
    _placed(b, nb, pose_b[2], pose_b[0], pose_b[1], pb)
    lo_ax, lo_ay, hi_ax, hi_ay = pa[0, 0], pa[0, 1], pa[0, 0], pa[0, 1]
    for i in range(na):
        lo_ax, hi_ax = min(lo_ax, pa[i, 0]), max(hi_ax, pa[i, 0])
        lo_ay, hi_ay = min(lo_ay, pa[i, 1]), max(hi_ay, pa[i, 1])
    lo_bx, lo_by, hi_bx, hi_by = pb[0, 0], pb[0, 1], pb[0, 0], pb[0, 1]
    for j in range(nb):
        lo_bx, hi_bx = min(lo_bx, pb[j, 0]), max(hi_bx, pb[j, 0])
        lo_by, hi_by = min(lo_by, pb[j, 1]), max(hi_by, pb[j, 1])
    if lo_bx > hi_ax + clearance or lo_ax > hi_bx + clearance or lo_by > hi_ay + clearance \
            or lo_ay > hi_by + clearance:
        return True
    # only edges whose box comes within the clearance of the other outline's box can meet it or
    # come that close (a segment is no nearer than its box); the 1e-9 m beyond the clearance is
    # far more than the rounding of the distances below, so the pairs left out are never the ones
    # that decide
    reach = clearance + 1e-9
    near_a = np.empty(na, dtype=np.int64)
    ka = 0
    for i in range(na):
        i2 = i + 1 if i + 1 < na else 0
        if min(pa[i, 0], pa[i2, 0]) <= hi_bx + reach and max(pa[i, 0], pa[i2, 0]) >= lo_bx - reach \
                and min(pa[i, 1], pa[i2, 1]) <= hi_by + reach and max(pa[i, 1], pa[i2, 1]) >= lo_by - reach:
            near_a[ka] = i
            ka += 1
    near_b = np.empty(nb, dtype=np.int64)
    kb = 0
    for j in range(nb):
        j2 = j + 1 if j + 1 < nb else 0
        if min(pb[j, 0], pb[j2, 0]) <= hi_ax + reach and max(pb[j, 0], pb[j2, 0]) >= lo_ax - reach \
                and min(pb[j, 1], pb[j2, 1]) <= hi_ay + reach and max(pb[j, 1], pb[j2, 1]) >= lo_ay - reach:
            near_b[kb] = j
            kb += 1
    c2 = clearance * clearance
    for r in range(ka):
        i = near_a[r]
        i2 = i + 1 if i + 1 < na else 0
        for q in range(kb):
            j = near_b[q]
            j2 = j + 1 if j + 1 < nb else 0
            if _segments_meet(pa[i, 0], pa[i, 1], pa[i2, 0], pa[i2, 1], pb[j, 0], pb[j, 1], pb[j2, 0], pb[j2, 1]):
                return False
            # segments that do not meet are closest at an end of one of them
            if point_segment_distance2(pa[i, 0], pa[i, 1], pb[j, 0], pb[j, 1], pb[j2, 0], pb[j2, 1]) <= c2 \
                    or point_segment_distance2(pb[j, 0], pb[j, 1], pa[i, 0], pa[i, 1], pa[i2, 0], pa[i2, 1]) <= c2:
                return False
    return not (_point_in_ring(pa[0, 0], pa[0, 1], pb) or _point_in_ring(pb[0, 0], pb[0, 1], pa))
