"""The overlap of two simple rings, compiled, for the rings whose answer it can certify.

An impact step's total crushed region (the paper's Delta S_i, section 2.2) is the overlap of the
two current outlines. shapely (GEOS's OverlayNG) finds it for any input, robustly, but one call
and the Python round trip around it cost some 40 us; :func:`overlap` finds it in a few
microseconds for the pairs of rings whose answer it can certify, and refuses the rest, for which
the caller asks shapely (``recon.simulation.impact.contact.overlap_rings``). It answers
(``status`` :data:`CERTIFIED`) only when both rings are simple with room to spare and the pair is
in general position by a margin ``eps`` (:func:`certification_margin`, about 1e-10 of the
coordinates' size, 1e5 times their rounding):

* no vertex of one ring within ``eps`` of an edge of the other (no shared or collinear edges, no
  vertex on an edge, no touching);
* no crossing point within ``eps`` of an edge other than the two that cross there (two crossings
  on one edge apart, none at a vertex);
* no ring of the overlap lies within rounding of the smallest area kept, no two have areas within
  rounding of each other (shapely's order of the parts would decide), and the outlines are not
  nested (no crossing at all, yet overlapping).

Otherwise it refuses (a status of :data:`REFUSALS`, which says why). In general position the overlap's boundary is the part of
each ring inside the other, joined at the crossings: the walk of :func:`overlap` follows A
(counter-clockwise) from each crossing where A enters B to the next crossing, then B from there to
the next, until it is back where it began. Its decisions are orientation tests that are exact
(the sign of a determinant of the input coordinates, in double-double arithmetic after a
floating-point filter), and the crossing points are those of GEOS 3.13 and later to the bit (the
line intersection in double-double arithmetic, rounded once): so where it answers, its rings are
GEOS's, vertex for vertex, but for where each ring starts (``tests/test_overlap_kernels.py``).
The double-double operations are Dekker's and Knuth's (as in GEOS's ``DD`` class and Shewchuk's
robust predicates); the certification conditions are this module's own.
"""

from __future__ import annotations

import math

import numpy as np

from recon.geometry.kernels import clean_ring, is_clear_ring, jit, point_segment_distance2, ring_signed_area

__all__ = ["overlap", "certification_margin", "orientation_index", "segment_intersection", "CERTIFIED", "REFUSALS"]

CERTIFIED = 0  #: the rings are the overlap's
#: statuses of a refusal (ask shapely), by reason: a ring not simple by the margin, not
#: counter-clockwise, of fewer than 3 vertices or not finite; a vertex or a crossing within the
#: margin of an edge (shared, collinear or touching edges); the rings nested; the walk along the
#: crossings inconsistent (a safety net: it has not been seen); an area within rounding of the
#: threshold or of another's
NOT_SIMPLE, NEAR, NESTED, WALK, AREA = 1, 2, 3, 4, 5
REFUSALS = {NOT_SIMPLE: "not_simple", NEAR: "near", NESTED: "nested", WALK: "walk", AREA: "area"}

#: relative size of the general-position margin: eps = MARGIN * max(1, the largest |coordinate|)
MARGIN = 1e-10
#: [m^2 per m^2 of coordinate size squared, per vertex] the rounding of a shoelace area, widened
AREA_ROUNDING = 1e-14

_SPLIT = 134217729.0  # 2^27 + 1: Dekker's split of a double into two halves
_FILTER = 3.3306690621773724e-16  # the error bound of the floating-point orientation (Ozaki et al.)


# -- double-double arithmetic (a value is hi + lo, |lo| <= ulp(hi) / 2) ---------------------------
@jit
def _dd_add(ahi: float, alo: float, bhi: float, blo: float) -> tuple[float, float]:
    """``a + b`` in double-double (Knuth's two-sum on both parts, renormalised)."""
    s = ahi + bhi
    t = alo + blo
    e = s - ahi
    f = t - alo
    s2 = s - e
    t2 = t - f
    s2 = (bhi - e) + (ahi - s2)
    t2 = (blo - f) + (alo - t2)
    e = s2 + t
    big = s + e
    h = e + (s - big)
    e = t2 + h
    hi = big + e
    return hi, e + (big - hi)


@jit
def _dd_mul(ahi: float, alo: float, bhi: float, blo: float) -> tuple[float, float]:
    """``a b`` in double-double (Dekker's split product of the high parts, plus the cross terms)."""
    c = _SPLIT * ahi
    hx = c - ahi
    d = _SPLIT * bhi
    hx = c - hx
    tx = ahi - hx
    hy = d - bhi
    p = ahi * bhi
    hy = d - hy
    ty = bhi - hy
    q = ((((hx * hy - p) + hx * ty) + tx * hy) + tx * ty) + (ahi * blo + alo * bhi)
    hi = p + q
    return hi, q + (p - hi)


@jit
def _dd_div(ahi: float, alo: float, bhi: float, blo: float) -> tuple[float, float]:
    """``a / b`` in double-double (one correction step of the quotient of the high parts)."""
    q = ahi / bhi
    c = _SPLIT * q
    hc = c - q
    u = _SPLIT * bhi
    hc = c - hc
    tc = q - hc
    hy = u - bhi
    p = q * bhi
    hy = u - hy
    ty = bhi - hy
    u = (((hc * hy - p) + hc * ty) + tc * hy) + tc * ty
    r = ((((ahi - p) - u) + alo) - q * blo) / bhi
    hi = q + r
    return hi, (q - hi) + r


@jit
def orientation_index(p1x: float, p1y: float, p2x: float, p2y: float, qx: float, qy: float) -> int:
    """1 if ``q`` is left of the line ``p1 -> p2``, -1 if right, 0 if on it: the sign of the
    determinant, exact but where double-double cannot tell (never seen: it needs a determinant
    below 1e-30 of its terms). A floating-point filter first, double-double where it cannot
    decide."""
    left = (p1x - qx) * (p2y - qy)
    right = (p1y - qy) * (p2x - qx)
    det = left - right
    if abs(det) >= abs(left + right) * _FILTER:
        return 1 if det > 0.0 else (-1 if det < 0.0 else 0)
    dx1h, dx1l = _dd_add(p2x, 0.0, -p1x, 0.0)
    dy1h, dy1l = _dd_add(p2y, 0.0, -p1y, 0.0)
    dx2h, dx2l = _dd_add(qx, 0.0, -p2x, 0.0)
    dy2h, dy2l = _dd_add(qy, 0.0, -p2y, 0.0)
    ah, al = _dd_mul(dx1h, dx1l, dy2h, dy2l)
    bh, bl = _dd_mul(dy1h, dy1l, dx2h, dx2l)
    dh, dl = _dd_add(ah, al, -bh, -bl)
    if dh > 0.0 or (dh == 0.0 and dl > 0.0):
        return 1
    if dh < 0.0 or (dh == 0.0 and dl < 0.0):
        return -1
    return 0


@jit
def segment_intersection(p1x: float, p1y: float, p2x: float, p2y: float,
                         q1x: float, q1y: float, q2x: float, q2y: float) -> tuple[float, float, bool]:
    """The crossing point of the lines ``p1 p2`` and ``q1 q2`` (homogeneous coordinates, in
    double-double, rounded once) and whether it is finite (parallel lines have none)."""
    pxh, pxl = _dd_add(p1y, 0.0, -p2y, -0.0)
    pyh, pyl = _dd_add(p2x, 0.0, -p1x, -0.0)
    ah, al = _dd_mul(p1x, 0.0, p2y, 0.0)
    bh, bl = _dd_mul(p2x, 0.0, p1y, 0.0)
    pwh, pwl = _dd_add(ah, al, -bh, -bl)
    qxh, qxl = _dd_add(q1y, 0.0, -q2y, -0.0)
    qyh, qyl = _dd_add(q2x, 0.0, -q1x, -0.0)
    ah, al = _dd_mul(q1x, 0.0, q2y, 0.0)
    bh, bl = _dd_mul(q2x, 0.0, q1y, 0.0)
    qwh, qwl = _dd_add(ah, al, -bh, -bl)
    ah, al = _dd_mul(pyh, pyl, qwh, qwl)
    bh, bl = _dd_mul(qyh, qyl, pwh, pwl)
    xh, xl = _dd_add(ah, al, -bh, -bl)
    ah, al = _dd_mul(qxh, qxl, pwh, pwl)
    bh, bl = _dd_mul(pxh, pxl, qwh, qwl)
    yh, yl = _dd_add(ah, al, -bh, -bl)
    ah, al = _dd_mul(pxh, pxl, qyh, qyl)
    bh, bl = _dd_mul(qxh, qxl, pyh, pyl)
    wh, wl = _dd_add(ah, al, -bh, -bl)
    h, lo = _dd_div(xh, xl, wh, wl)
    x = h + lo
    h, lo = _dd_div(yh, yl, wh, wl)
    y = h + lo
    return x, y, math.isfinite(x) and math.isfinite(y)


@jit
def certification_margin(a: np.ndarray, b: np.ndarray) -> float:
    """[m] ``eps`` of the general-position conditions: :data:`MARGIN` times the largest
    coordinate's size (at least 1 m)."""
    size = 1.0
    for ring in (a, b):
        for i in range(ring.shape[0]):
            size = max(size, abs(ring[i, 0]), abs(ring[i, 1]))
    return MARGIN * size


@jit
def _inside(px: float, py: float, ring: np.ndarray) -> bool:
    """``p`` inside the ring (winding number by exact orientations; ``p`` is off its boundary)."""
    n = ring.shape[0]
    winding = 0
    for i in range(n):
        k = i + 1 if i + 1 < n else 0
        ay, by = ring[i, 1], ring[k, 1]
        if ay <= py < by:
            if orientation_index(ring[i, 0], ay, ring[k, 0], by, px, py) > 0:
                winding += 1
        elif by <= py < ay:
            if orientation_index(ring[i, 0], ay, ring[k, 0], by, px, py) < 0:
                winding -= 1
    return winding != 0


@jit
def _bbox(ring: np.ndarray) -> tuple[float, float, float, float]:
    lo_x, lo_y, hi_x, hi_y = math.inf, math.inf, -math.inf, -math.inf
    for i in range(ring.shape[0]):
        lo_x, hi_x = min(lo_x, ring[i, 0]), max(hi_x, ring[i, 0])
        lo_y, hi_y = min(lo_y, ring[i, 1]), max(hi_y, ring[i, 1])
    return lo_x, lo_y, hi_x, hi_y


@jit
def _far_from_other_edges(x: float, y: float, ring: np.ndarray, own: int, eps: float) -> bool:
    """``(x, y)`` at least ``eps`` from every edge of ``ring`` but edge ``own``."""
    n = ring.shape[0]
    eps2 = eps * eps
    for e in range(n):
        if e == own:
            continue
        k = e + 1 if e + 1 < n else 0
        ax, ay, bx, by = ring[e, 0], ring[e, 1], ring[k, 0], ring[k, 1]
        if x < min(ax, bx) - eps or x > max(ax, bx) + eps or y < min(ay, by) - eps or y > max(ay, by) + eps:
            continue
        if point_segment_distance2(x, y, ax, ay, bx, by) < eps2:
            return False
    return True


@jit
def _sort_nodes(edge: np.ndarray, t: np.ndarray, count: int) -> np.ndarray:
    """The crossings ``0 .. count - 1`` ordered along a ring: by edge, then along the edge."""
    order = np.empty(count, dtype=np.int64)
    for i in range(count):
        order[i] = i
    for i in range(1, count):
        o = order[i]
        j = i - 1
        while j >= 0 and (edge[order[j]] > edge[o] or (edge[order[j]] == edge[o] and t[order[j]] > t[o])):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = o
    return order


@jit
def _link(order: np.ndarray, edge: np.ndarray, n_vertices: int, nxt: np.ndarray, between: np.ndarray) -> None:
    """Each crossing's next along the ring, and the number of ring vertices between the two."""
    count = order.shape[0]
    for r in range(count):
        k, m = order[r], order[(r + 1) % count]
        nxt[k] = m
        gap = (edge[m] - edge[k]) % n_vertices
        if gap == 0 and r + 1 == count:  # all the way round, back onto the same edge
            gap = n_vertices
        between[k] = gap


@jit
def overlap(a: np.ndarray, b: np.ndarray, min_area: float, clean_sine: float, clear_a: float,
            clear_b: float) -> tuple[int, np.ndarray, np.ndarray]:
    """The overlap of two counter-clockwise rings in one frame: ``(status, points, starts)``.

    With ``status`` :data:`CERTIFIED`, ``points[starts[i]:starts[i + 1]]`` is the ``i``-th ring
    of the overlap's polygons of area above ``min_area`` [m^2], largest first, each
    counter-clockwise, unclosed and cleaned as ``recon.geometry.kernels.clean_ring`` cleans it
    at ``clean_sine``, rings of fewer than three vertices left out: what
    ``recon.simulation.impact.contact.overlap_rings`` makes of shapely's answer. With
    a refusal (:data:`REFUSALS`) there are no rings: ask shapely. ``clear_a`` / ``clear_b`` [m]: a clearance
    (``is_clear_ring``) the caller knows the ring to have, 0 if none: a ring not known to be
    clear by the margin ``eps`` is tested (an outline the crush model cut is clear by 1 nm).
    """
    na, nb = a.shape[0], b.shape[0]
    no_points = np.empty((0, 2))
    no_starts = np.zeros(1, dtype=np.int64)
    if na < 3 or nb < 3:
        return NOT_SIMPLE, no_points, no_starts
    for ring in (a, b):
        for i in range(ring.shape[0]):
            if not (math.isfinite(ring[i, 0]) and math.isfinite(ring[i, 1])):
                return NOT_SIMPLE, no_points, no_starts
    eps = certification_margin(a, b)
    if (clear_a < eps and not is_clear_ring(a, eps)) or (clear_b < eps and not is_clear_ring(b, eps)):
        return NOT_SIMPLE, no_points, no_starts
    if not (ring_signed_area(a) > 0.0 and ring_signed_area(b) > 0.0):
        return NOT_SIMPLE, no_points, no_starts  # not counter-clockwise
    alo_x, alo_y, ahi_x, ahi_y = _bbox(a)
    blo_x, blo_y, bhi_x, bhi_y = _bbox(b)
    if alo_x > bhi_x + eps or blo_x > ahi_x + eps or alo_y > bhi_y + eps or blo_y > ahi_y + eps:
        return CERTIFIED, no_points, no_starts  # apart
    eps2 = eps * eps
    cap = na + nb
    node_ea = np.empty(cap, dtype=np.int64)  # the crossing's edge of A, of B
    node_eb = np.empty(cap, dtype=np.int64)
    node_x = np.empty(cap)
    node_y = np.empty(cap)
    node_ta = np.empty(cap)  # [-] where along its edge of A, of B
    node_tb = np.empty(cap)
    enters = np.empty(cap, dtype=np.bool_)  # A enters B there
    k = 0
    for i in range(na):
        i1 = i + 1 if i + 1 < na else 0
        p1x, p1y, p2x, p2y = a[i, 0], a[i, 1], a[i1, 0], a[i1, 1]
        lo_x, hi_x = min(p1x, p2x) - eps, max(p1x, p2x) + eps
        lo_y, hi_y = min(p1y, p2y) - eps, max(p1y, p2y) + eps
        if hi_x < blo_x or lo_x > bhi_x or hi_y < blo_y or lo_y > bhi_y:
            continue
        for j in range(nb):
            j1 = j + 1 if j + 1 < nb else 0
            q1x, q1y, q2x, q2y = b[j, 0], b[j, 1], b[j1, 0], b[j1, 1]
            if max(q1x, q2x) < lo_x or min(q1x, q2x) > hi_x or max(q1y, q2y) < lo_y or min(q1y, q2y) > hi_y:
                continue
            # near: every end well off the other edge, and no orientation exactly zero
            if (point_segment_distance2(q1x, q1y, p1x, p1y, p2x, p2y) < eps2
                    or point_segment_distance2(q2x, q2y, p1x, p1y, p2x, p2y) < eps2
                    or point_segment_distance2(p1x, p1y, q1x, q1y, q2x, q2y) < eps2
                    or point_segment_distance2(p2x, p2y, q1x, q1y, q2x, q2y) < eps2):
                return NEAR, no_points, no_starts
            o1 = orientation_index(p1x, p1y, p2x, p2y, q1x, q1y)
            o2 = orientation_index(p1x, p1y, p2x, p2y, q2x, q2y)
            o3 = orientation_index(q1x, q1y, q2x, q2y, p1x, p1y)
            o4 = orientation_index(q1x, q1y, q2x, q2y, p2x, p2y)
            if o1 * o2 >= 0 or o3 * o4 >= 0:
                continue  # no crossing (a zero: an end on the other's line, yet more than eps off the edge)
            x, y, finite = segment_intersection(p1x, p1y, p2x, p2y, q1x, q1y, q2x, q2y)
            if not finite or not (min(p1x, p2x) <= x <= max(p1x, p2x) and min(p1y, p2y) <= y <= max(p1y, p2y)
                                  and min(q1x, q2x) <= x <= max(q1x, q2x) and min(q1y, q2y) <= y <= max(q1y, q2y)):
                return NEAR, no_points, no_starts
            if k == cap:  # more crossings than vertices: grow
                cap *= 2
                node_ea, node_eb = _grown_int(node_ea, cap), _grown_int(node_eb, cap)
                node_x, node_y = _grown(node_x, cap), _grown(node_y, cap)
                node_ta, node_tb = _grown(node_ta, cap), _grown(node_tb, cap)
                enters = _grown_bool(enters, cap)
            dx, dy, ex, ey = p2x - p1x, p2y - p1y, q2x - q1x, q2y - q1y
            node_ea[k], node_eb[k], node_x[k], node_y[k] = i, j, x, y
            node_ta[k] = ((x - p1x) * dx + (y - p1y) * dy) / (dx * dx + dy * dy)
            node_tb[k] = ((x - q1x) * ex + (y - q1y) * ey) / (ex * ex + ey * ey)
            enters[k] = o3 < 0  # A's edge starts right of B's edge (outside B) and ends left of it
            k += 1
    if k == 0:  # no crossing: apart, or one ring inside the other (not certified: ask shapely)
        if _inside(a[0, 0], a[0, 1], b) or _inside(b[0, 0], b[0, 1], a):
            return NESTED, no_points, no_starts
        return CERTIFIED, no_points, no_starts
    if k % 2 == 1:
        return WALK, no_points, no_starts
    # every crossing well off the edges other than its own two (crossings on one edge apart, none
    # near a vertex, none within rounding of a third edge)
    for m in range(k):
        if not (_far_from_other_edges(node_x[m], node_y[m], a, node_ea[m], eps)
                and _far_from_other_edges(node_x[m], node_y[m], b, node_eb[m], eps)):
            return NEAR, no_points, no_starts
    order_a = _sort_nodes(node_ea, node_ta, k)
    order_b = _sort_nodes(node_eb, node_tb, k)
    next_a = np.empty(k, dtype=np.int64)
    next_b = np.empty(k, dtype=np.int64)
    gap_a = np.empty(k, dtype=np.int64)
    gap_b = np.empty(k, dtype=np.int64)
    _link(order_a, node_ea, na, next_a, gap_a)
    _link(order_b, node_eb, nb, next_b, gap_b)
    # the walk: from a crossing where A enters B along A to the next crossing (A leaves B, B
    # enters A), along B to the next (B leaves A), ... back to the first
    size = na + nb + k
    loop_pts = np.empty((size, 2))
    loop_starts = np.zeros(k + 1, dtype=np.int64)
    loop_of = np.empty(k, dtype=np.int64)  # the loop of each crossing
    visited = np.zeros(k, dtype=np.bool_)
    at = np.empty(k, dtype=np.int64)  # where each crossing is in loop_pts
    n_pts = n_loops = n_nodes = 0
    for r in range(k):
        first = order_a[r]
        if visited[first] or not enters[first]:
            continue
        cur = first
        while True:
            if visited[cur] or not enters[cur] or n_pts + 2 > size:
                return WALK, no_points, no_starts
            visited[cur] = True
            loop_of[cur] = n_loops
            n_nodes += 1
            loop_pts[n_pts, 0], loop_pts[n_pts, 1] = node_x[cur], node_y[cur]
            at[cur] = n_pts
            n_pts += 1
            if n_pts + gap_a[cur] > size:
                return WALK, no_points, no_starts
            for s in range(gap_a[cur]):
                v = (node_ea[cur] + 1 + s) % na
                loop_pts[n_pts, 0], loop_pts[n_pts, 1] = a[v, 0], a[v, 1]
                n_pts += 1
            out = next_a[cur]
            if visited[out] or enters[out] or n_pts + 1 + gap_b[out] > size:
                return WALK, no_points, no_starts
            visited[out] = True
            loop_of[out] = n_loops
            n_nodes += 1
            loop_pts[n_pts, 0], loop_pts[n_pts, 1] = node_x[out], node_y[out]
            at[out] = n_pts
            n_pts += 1
            for s in range(gap_b[out]):
                v = (node_eb[out] + 1 + s) % nb
                loop_pts[n_pts, 0], loop_pts[n_pts, 1] = b[v, 0], b[v, 1]
                n_pts += 1
            cur = next_b[out]
            if cur == first:
                break
        n_loops += 1
        loop_starts[n_loops] = n_pts
    if n_nodes != k:
        return WALK, no_points, no_starts
    # the loops: no hole, areas clear of the threshold and of each other; the largest first
    areas = np.empty(n_loops)
    margins = np.empty(n_loops)
    for q in range(n_loops):
        ring = loop_pts[loop_starts[q]:loop_starts[q + 1]]
        areas[q] = ring_signed_area(ring)
        lo_x, lo_y, hi_x, hi_y = _bbox(ring)
        size2 = max(1.0, lo_x * lo_x, hi_x * hi_x, lo_y * lo_y, hi_y * hi_y)
        margins[q] = AREA_ROUNDING * ring.shape[0] * size2
        if areas[q] <= 0.0:
            return WALK, no_points, no_starts  # a hole (cannot be: two simple rings overlap in simple parts)
        if abs(areas[q] - min_area) <= margins[q]:
            return AREA, no_points, no_starts
    kept = np.empty(n_loops, dtype=np.int64)
    n_kept = 0
    for q in range(n_loops):
        if areas[q] > min_area:
            kept[n_kept] = q
            n_kept += 1
    for i in range(1, n_kept):  # by area, largest first
        o = kept[i]
        j = i - 1
        while j >= 0 and areas[kept[j]] < areas[o]:
            kept[j + 1] = kept[j]
            j -= 1
        kept[j + 1] = o
    for i in range(1, n_kept):
        if areas[kept[i - 1]] - areas[kept[i]] <= margins[kept[i - 1]] + margins[kept[i]]:
            return AREA, no_points, no_starts  # a near tie: shapely's order would decide
    # each ring begins where GEOS's does. Its shell is traced clockwise from the first of its edges
    # in the overlay graph: A's pieces inside B, in order from A's first vertex (clipping A's ring
    # to the overlay's envelope moves that start only within A's stretch outside the envelope,
    # where no crossing is), walked backwards from their end, the crossing where A leaves B; that
    # crossing is written last (the walk writes each edge but its first point, then closes the
    # ring). Turned counter-clockwise (as clean_ring does) the ring begins at that crossing.
    first_out = np.full(n_loops, -1, dtype=np.int64)
    for r in range(k):
        node = order_a[r]
        if not enters[node]:
            q = loop_of[node]
            if first_out[q] < 0:
                first_out[q] = node
    points = np.empty((n_pts, 2))
    starts = np.zeros(n_kept + 1, dtype=np.int64)
    rotated = np.empty((n_pts, 2))
    m = 0
    n_out = 0
    for i in range(n_kept):
        q = kept[i]
        lo, hi = loop_starts[q], loop_starts[q + 1]
        begin = at[first_out[q]]
        for r in range(hi - lo):
            src = begin + r
            if src >= hi:
                src -= hi - lo
            rotated[r, 0], rotated[r, 1] = loop_pts[src, 0], loop_pts[src, 1]
        ring = clean_ring(rotated[:hi - lo], clean_sine)
        if ring.shape[0] < 3:
            continue
        for r in range(ring.shape[0]):
            points[m, 0], points[m, 1] = ring[r, 0], ring[r, 1]
            m += 1
        n_out += 1
        starts[n_out] = m
    return CERTIFIED, points[:m], starts[:n_out + 1]


@jit
def _grown(values: np.ndarray, cap: int) -> np.ndarray:
    out = np.empty(cap)
    for i in range(values.shape[0]):
        out[i] = values[i]
    return out


@jit
def _grown_int(values: np.ndarray, cap: int) -> np.ndarray:
    out = np.empty(cap, dtype=np.int64)
    for i in range(values.shape[0]):
        out[i] = values[i]
    return out


@jit
def _grown_bool(values: np.ndarray, cap: int) -> np.ndarray:
    out = np.empty(cap, dtype=np.bool_)
    for i in range(values.shape[0]):
        out[i] = values[i]
    return out
