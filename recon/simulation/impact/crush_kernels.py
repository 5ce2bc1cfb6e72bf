"""Compiled kernels of the crush geometry of sections 2.3-2.4 (numba).

The arithmetic behind :mod:`recon.simulation.impact.crush`, which documents the physics and the
conventions (chains ``alpha`` on A and ``beta`` on B, both from P to Q; rings as in
:mod:`recon.geometry.kernels`). Each kernel here is the compiled loop of the function of the
same name there; call those, not these.
"""

from __future__ import annotations

import math

import numpy as np

from recon.geometry.kernels import (
    chain_and_back,
    clip_ears,
    count_true,
    douglas_peucker_keep,
    exact_sum,
    fma,
    is_clear_ring,
    jit,
    line_centroid,
    line_signed_area_sum,
    locate_on_ring,
    ring_centroid,
    ring_distance2,
    ring_signed_area,
    rows_at,
    rows_where,
    rigid_transform,
    rotated_to_world,
    stacked,
)

_DUPLICATE = 1e-12  #: [m] points closer than this are one point
#: a vehicle's part of an overlap smaller than this fraction of the overlap is no area (rounding)
DEGENERATE_AREA = 1e-12


#: [m] an overlap edge whose midpoint is within this of both outlines lies on both (collinear
#: faces: the sides of two cars of one width in line); which one rounding puts it on must not matter
SHARED_EDGE_GAP = 1e-9


@jit
def edge_owners(ring: np.ndarray, outline_a: np.ndarray, outline_b: np.ndarray) -> np.ndarray:
    """Which outline each edge of an overlap ring lies on: 1 for A, 0 for B (the nearer to the
    edge's midpoint, A on a tie), 2 for both (within :data:`SHARED_EDGE_GAP` of each)."""
    k = ring.shape[0]
    owners = np.empty(k, dtype=np.int64)
    gap2 = SHARED_EDGE_GAP * SHARED_EDGE_GAP
    for i in range(k):
        j = i + 1 if i + 1 < k else 0
        mx = 0.5 * (ring[i, 0] + ring[j, 0])
        my = 0.5 * (ring[i, 1] + ring[j, 1])
        d_a, d_b = ring_distance2(mx, my, outline_a), ring_distance2(mx, my, outline_b)
        owners[i] = 2 if (d_a <= gap2 and d_b <= gap2) else (1 if d_a <= d_b else 0)
    return owners


@jit
def splits_shared_edges(owners: np.ndarray) -> bool:
    """Whether :func:`split_shared_edges` splits: there are shared edges, each alone between an
    edge of A and an edge of B, and every change between A and B happens at one (both ends of
    the chains on shared edges: two faces of one width flush on both sides). Otherwise (one
    side flush, shared edges in a row or between edges of one outline) the nearer-outline rule
    stands: each of its outcomes is the limit of a nearby overlap without shared edges."""
    k = owners.shape[0]
    shared = 0
    for i in range(k):
        before, after = owners[i - 1 if i > 0 else k - 1], owners[i + 1 if i + 1 < k else 0]
        if owners[i] == 2:
            shared += 1
            if before == 2 or after == 2 or before == after:
                return False
        elif after != 2 and after != owners[i]:
            return False  # A meets B at a vertex: not every change is at a shared edge
    return 0 < shared < k


@jit
def split_shared_edges(ring: np.ndarray, owners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ring with the midpoint of each edge on both outlines inserted, and each edge's outline
    (True for A): the first half of a shared edge goes with the nearest edge before it that is
    not shared, the second half with the nearest after it. So the chains change outline in the
    middle of a shared edge, whichever way rounding would have put it (a flat front meeting a
    flat rear of the same width, in line, splits symmetrically). Where
    :func:`splits_shared_edges` says no, the ring and the nearer-outline rule unchanged."""
    k = ring.shape[0]
    if not splits_shared_edges(owners):
        on_a = np.empty(k, dtype=np.bool_)
        for i in range(k):
            on_a[i] = owners[i] != 0
        return ring, on_a
    shared = 0
    for i in range(k):
        if owners[i] == 2:
            shared += 1
    out = np.empty((k + shared, 2))
    on_a = np.empty(k + shared, dtype=np.bool_)
    r = 0
    for i in range(k):
        out[r, 0], out[r, 1] = ring[i, 0], ring[i, 1]
        if owners[i] != 2:
            on_a[r] = owners[i] == 1
            r += 1
            continue
        before, after = 2, 2
        for step in range(1, k):
            if before == 2 and owners[(i - step) % k] != 2:
                before = owners[(i - step) % k]
            if after == 2 and owners[(i + step) % k] != 2:
                after = owners[(i + step) % k]
        j = i + 1 if i + 1 < k else 0
        on_a[r] = before == 1
        out[r + 1, 0] = 0.5 * (ring[i, 0] + ring[j, 0])
        out[r + 1, 1] = 0.5 * (ring[i, 1] + ring[j, 1])
        on_a[r + 1] = after == 1
        r += 2
    return out, on_a


@jit
def chain_ends_of(ring: np.ndarray, on_a: np.ndarray) -> tuple[int, int]:
    """P and Q from each edge's outline (``on_a``).

    With more than two changes of outline, P and Q are the two change points farthest apart,
    P starting the run with more of A's boundary.
    """
    k = ring.shape[0]
    changes = np.empty(k, dtype=np.int64)
    n_changes = 0
    for i in range(k):
        if on_a[i] != on_a[i - 1 if i > 0 else k - 1]:  # vertex i starts a run
            changes[n_changes] = i
            n_changes += 1
    if n_changes == 2:
        if on_a[changes[0]]:
            return changes[0], changes[1]
        return changes[1], changes[0]
    if n_changes < 2:
        n_changes = k
        for i in range(k):
            changes[i] = i
    i_p, i_q, far = changes[0], changes[0], -1.0
    for u in range(n_changes):
        for v in range(n_changes):
            dx = ring[changes[u], 0] - ring[changes[v], 0]
            dy = ring[changes[u], 1] - ring[changes[v], 1]
            d = dx * dx + dy * dy
            if d > far:
                i_p, i_q, far = changes[u], changes[v], d
    if _run_length_on(ring, on_a, i_q, i_p) > _run_length_on(ring, on_a, i_p, i_q):
        return i_q, i_p
    return i_p, i_q


@jit
def _run_length_on(ring: np.ndarray, on_a: np.ndarray, i: int, j: int) -> float:
    """Length of A's edges on the way from vertex ``i`` forward to vertex ``j``."""
    k = ring.shape[0]
    total = 0.0
    for step in range((j - i) % k):
        e = (i + step) % k
        if on_a[e]:
            f = e + 1 if e + 1 < k else 0
            total += math.sqrt((ring[f, 0] - ring[e, 0]) ** 2 + (ring[f, 1] - ring[e, 1]) ** 2)
    return total


@jit
def ring_slice(ring: np.ndarray, i: int, j: int) -> np.ndarray:
    """Vertices ``ring[i], ring[i+1], ..., ring[j]`` going forward, wrapping around (a copy)."""
    k = ring.shape[0]
    n = (j - i) % k + 1
    out = np.empty((n, 2))
    for r in range(n):
        s = (i + r) % k
        out[r, 0], out[r, 1] = ring[s, 0], ring[s, 1]
    return out


@jit
def boundary_chains(ring: np.ndarray, outline_a: np.ndarray, outline_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``alpha`` (on A) and ``beta`` (on B), both from P to Q."""
    ring, on_a = split_shared_edges(ring, edge_owners(ring, outline_a, outline_b))
    i_p, i_q = chain_ends_of(ring, on_a)
    alpha = ring_slice(ring, i_p, i_q)
    beta = ring_slice(ring, i_q, i_p)
    n = beta.shape[0]
    for r in range(n // 2):  # reversed in place: Q to P becomes P to Q
        for c in range(2):
            beta[r, c], beta[n - 1 - r, c] = beta[n - 1 - r, c], beta[r, c]
    return alpha, beta


@jit
def arc_parameters(chain: np.ndarray) -> np.ndarray:
    """Normalised arc length (0 at the first vertex, 1 at the last) of each vertex."""
    n = chain.shape[0]
    s = np.empty(n)
    s[0] = 0.0
    for i in range(1, n):
        s[i] = s[i - 1] + math.sqrt((chain[i, 0] - chain[i - 1, 0]) ** 2 + (chain[i, 1] - chain[i - 1, 1]) ** 2)
    total = s[n - 1]
    if total > 0.0:
        for i in range(n):
            s[i] /= total
    else:
        for i in range(n):
            s[i] = i / (n - 1) if n > 1 else 0.0
    return s


@jit
def chain_length(chain: np.ndarray) -> float:
    total = 0.0
    for i in range(1, chain.shape[0]):
        total += math.sqrt((chain[i, 0] - chain[i - 1, 0]) ** 2 + (chain[i, 1] - chain[i - 1, 1]) ** 2)
    return total


@jit
def _interp(x: float, s: np.ndarray, chain: np.ndarray) -> tuple[float, float]:
    """The point of ``chain`` at normalised arc length ``x`` (np.interp on both coordinates)."""
    n = s.shape[0]
    if x <= s[0]:
        return chain[0, 0], chain[0, 1]
    if x >= s[n - 1]:
        return chain[n - 1, 0], chain[n - 1, 1]
    lo, hi = 0, n - 1  # s[lo] <= x < s[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if s[mid] <= x:
            lo = mid
        else:
            hi = mid
    w = (x - s[lo]) / (s[hi] - s[lo])
    return chain[lo, 0] + w * (chain[hi, 0] - chain[lo, 0]), chain[lo, 1] + w * (chain[hi, 1] - chain[lo, 1])


@jit
def _nearest_on_chain(px: float, py: float, chain: np.ndarray, s: np.ndarray) -> tuple[float, float, float]:
    """The nearest point of a chain to ``(px, py)`` (the first nearest segment), and its arc parameter."""
    best, fx, fy, fs = math.inf, chain[0, 0], chain[0, 1], s[0]
    for j in range(chain.shape[0] - 1):
        ax, ay = chain[j, 0], chain[j, 1]
        dx, dy = chain[j + 1, 0] - ax, chain[j + 1, 1] - ay
        l2 = dx * dx + dy * dy
        t = ((px - ax) * dx + (py - ay) * dy) / (l2 if l2 > 0.0 else 1.0)
        t = min(max(0.0, t), 1.0)
        qx, qy = ax + t * dx, ay + t * dy
        d = (px - qx) * (px - qx) + (py - qy) * (py - qy)
        if d < best:
            best, fx, fy, fs = d, qx, qy, s[j] + t * (s[j + 1] - s[j])
    return fx, fy, fs


@jit
def _lines_from(own: np.ndarray, s_own: np.ndarray, other: np.ndarray, s_other: np.ndarray, even: np.ndarray,
                own_pts: np.ndarray, own_par: np.ndarray, other_pts: np.ndarray, other_par: np.ndarray,
                r: int, skip_first: bool, skip_last: bool) -> int:
    """Transverse lines from each vertex of ``own`` and each ``even`` arc parameter on it to the
    nearest point of ``other``, written into rows ``r, r + 1, ...`` of the end-point arrays
    (points and arc parameters, ``own``'s end and ``other``'s); returns the next free row.
    ``skip_first`` / ``skip_last``: no line from the second / the second-to-last vertex."""
    n = own.shape[0]
    for i in range(n + even.shape[0]):
        if (skip_first and i == 1 and n > 2) or (skip_last and i == n - 2 and n > 2):
            continue
        if i < n:
            px, py, ps = own[i, 0], own[i, 1], s_own[i]
        else:
            ps = even[i - n]
            px, py = _interp(ps, s_own, own)
        fx, fy, fs = _nearest_on_chain(px, py, other, s_other)
        own_pts[r, 0], own_pts[r, 1], own_par[r] = px, py, ps
        other_pts[r, 0], other_pts[r, 1], other_par[r] = fx, fy, fs
        r += 1
    return r


@jit
def _opposite(p: np.ndarray, a: np.ndarray, q: np.ndarray, b: np.ndarray) -> bool:
    """Whether the segments p-a and q-b start at one point and run along one line in opposite
    senses (to within 1e-9 of their lengths)."""
    if (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 > _DUPLICATE * _DUPLICATE:
        return False
    ux, uy = a[0] - p[0], a[1] - p[1]
    vx, vy = b[0] - q[0], b[1] - q[1]
    lu, lv = math.sqrt(ux * ux + uy * uy), math.sqrt(vx * vx + vy * vy)
    if lu <= 0.0 or lv <= 0.0:
        return False
    return abs(ux * vy - uy * vx) <= 1e-9 * lu * lv and ux * vx + uy * vy < 0.0


@jit
def transverse_lines(alpha: np.ndarray, beta: np.ndarray, even: np.ndarray,
                     tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """End points on ``alpha`` and on ``beta`` of the transverse lines, ordered from P to Q.

    A line from every vertex of either chain and from each ``even`` arc parameter on it to the
    nearest point of the other chain; sorted by the sum, then by ``beta``'s, of the two end
    parameters; a line that would cross one kept before it, or repeat it within ``tolerance``,
    is dropped.
    """
    na, nb, ne = alpha.shape[0], beta.shape[0], even.shape[0]
    s_alpha, s_beta = arc_parameters(alpha), arc_parameters(beta)
    n_all = na + nb + 2 * ne
    a_pts = np.empty((n_all, 2))
    b_pts = np.empty((n_all, 2))
    a_s = np.empty(n_all)
    b_s = np.empty(n_all)
    # Where the chains leave P (or reach Q) along one line in opposite senses, the two outlines
    # share that edge (split in its middle by boundary_chains): the first vertex after P of each
    # chain is the end of a shared side, and its line to the other chain would run along the
    # side (to P), crossing its twin from the other chain; which of the two survives would be
    # decided by rounding and fold the interface into a Z. Those lines are left out.
    start_shared = _opposite(alpha[0], alpha[1], beta[0], beta[1]) if na > 2 and nb > 2 else False
    end_shared = _opposite(alpha[na - 1], alpha[na - 2], beta[nb - 1], beta[nb - 2]) if na > 2 and nb > 2 else False
    # lines from alpha's own points (its vertices, then the even points) onto beta, then beta's onto alpha
    r = _lines_from(alpha, s_alpha, beta, s_beta, even, a_pts, a_s, b_pts, b_s, np.int64(0), start_shared,
                    end_shared)  # (np.int64: a literal 0 would compile a copy of _lines_from of its own)
    n_all = _lines_from(beta, s_beta, alpha, s_alpha, even, b_pts, b_s, a_pts, a_s, r, start_shared, end_shared)
    # stable order by (a_s + b_s, b_s): insertion sort, a few dozen lines
    order = np.arange(n_all)
    key = a_s + b_s
    for i in range(1, n_all):
        o = order[i]
        j = i - 1
        while j >= 0 and (key[order[j]] > key[o] or (key[order[j]] == key[o] and b_s[order[j]] > b_s[o])):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = o
    keep = np.empty(n_all, dtype=np.int64)
    n_keep = 0
    last_a = last_b = -1.0
    low_a = low_b = -1.0 - tolerance
    for i in order:
        ai, bi = a_s[i], b_s[i]
        if ai >= low_a and bi >= low_b:
            if n_keep > 0 and ai - last_a <= tolerance and bi - last_b <= tolerance:
                continue  # the same line again
            keep[n_keep] = i
            n_keep += 1
            if ai > last_a:
                last_a = ai
                low_a = last_a - tolerance
            if bi > last_b:
                last_b = bi
                low_b = last_b - tolerance
    a_out = np.empty((n_keep, 2))
    b_out = np.empty((n_keep, 2))
    for r in range(n_keep):
        a_out[r, 0], a_out[r, 1] = a_pts[keep[r], 0], a_pts[keep[r], 1]
        b_out[r, 0], b_out[r, 1] = b_pts[keep[r], 0], b_pts[keep[r], 1]
    for out in (a_out, b_out):
        out[0, 0], out[0, 1] = alpha[0, 0], alpha[0, 1]
        out[n_keep - 1, 0], out[n_keep - 1, 1] = alpha[na - 1, 0], alpha[na - 1, 1]
    return a_out, b_out


@jit
def interface_line(alpha: np.ndarray, beta: np.ndarray, share_1: float, even: np.ndarray,
                   tolerance: float) -> tuple[np.ndarray, float]:
    """The folded interface from P to Q dividing every transverse line at the fraction ``w`` from
    its ``alpha`` end, ``w`` solved so that A's part has ``share_1`` of the area (Eq. 9)."""
    if share_1 >= 1.0:
        return beta.copy(), 1.0
    if share_1 <= 0.0:
        return alpha.copy(), 0.0
    a_s, b_s = transverse_lines(alpha, beta, even, 1e-9)
    d = b_s - a_s
    if tolerance > 0.0 and a_s.shape[0] > 2:
        keep = douglas_peucker_keep(a_s + min(max(share_1, 0.0), 1.0) * d, tolerance)
        if keep.shape[0] < a_s.shape[0]:
            a_s = rows_at(a_s, keep)
            d = rows_at(d, keep)
    # f(w) = signed area of alpha (P -> Q) closed by the interface a_s + w d back to P:
    # 2 f = S_alpha - sum_j cross(I_j, I_j+1) with I = a_s + w d, a quadratic in w
    s_alpha = line_signed_area_sum(alpha)
    s_aa = line_signed_area_sum(a_s)
    s_dd = line_signed_area_sum(d)
    s_ad = 0.0
    for j in range(a_s.shape[0] - 1):
        s_ad += (a_s[j, 0] * d[j + 1, 1] - d[j + 1, 0] * a_s[j, 1]
                 + d[j, 0] * a_s[j + 1, 1] - a_s[j + 1, 0] * d[j, 1])
    c0, c1, c2 = 0.5 * (s_alpha - s_aa), -0.5 * s_ad, -0.5 * s_dd
    # A's part is f(w) (signed), B's the rest of the whole region (alpha, then beta back): Eq. (9)
    target = share_1 * ring_signed_area(chain_and_back(alpha, beta))
    w = share_1
    if abs(c2) > 1e-12 * max(abs(c1), 1e-300):
        disc = c1 * c1 - 4.0 * c2 * (c0 - target)
        if disc >= 0.0:
            root = math.sqrt(disc)
            best, best_gap = -1.0, math.inf
            for x in ((-c1 + root) / (2.0 * c2), (-c1 - root) / (2.0 * c2)):
                if -1e-9 <= x <= 1.0 + 1e-9 and abs(x - share_1) < best_gap:
                    best, best_gap = x, abs(x - share_1)
            if best_gap < math.inf:
                w = min(max(best, 0.0), 1.0)
    elif abs(c1) > 0.0:
        w = min(max((target - c0) / c1, 0.0), 1.0)
    return a_s + w * d, w


@jit
def split_ring(ring: np.ndarray, outline_a: np.ndarray, outline_b: np.ndarray, share_1: float,
               even: np.ndarray, relative_tolerance: float, min_tolerance: float):
    """One overlap polygon divided between the vehicles: ``(interface, region_1, region_2,
    area_1, area_2, centroid_1 x, y, centroid_2 x, y, thickness)``."""
    alpha, beta = boundary_chains(ring, outline_a, outline_b)
    length = max(chain_length(alpha), chain_length(beta))
    thickness = abs(ring_signed_area(ring)) / length if length > 0.0 else 0.0
    inter, _ = interface_line(alpha, beta, share_1, even, max(relative_tolerance * thickness, min_tolerance))
    r1 = chain_and_back(alpha, inter)
    r2 = chain_and_back(beta, inter)
    s1, s2 = abs(ring_signed_area(r1)), abs(ring_signed_area(r2))
    # a rigid side (share 0 or 1) crushes nothing: its region is its chain walked out and back,
    # whose shoelace area is rounding (~1e-17 m^2) and whose "centroid" would be noise over
    # noise. Its area is zero and its centroid that of the chain: the limit of a thin strip.
    floor = DEGENERATE_AREA * abs(ring_signed_area(ring))
    if share_1 <= 0.0 or s1 <= floor:
        s1 = 0.0
        c1x, c1y = line_centroid(alpha)
    else:
        c1x, c1y = ring_centroid(r1)
    if share_1 >= 1.0 or s2 <= floor:
        s2 = 0.0
        c2x, c2y = line_centroid(beta)
    else:
        c2x, c2y = ring_centroid(r2)
    return inter, r1, r2, s1, s2, c1x, c1y, c2x, c2y, thickness


@jit
def _distinct_next(ring: np.ndarray) -> np.ndarray:
    """``keep[i]``: vertex i differs from the one after it (cyclically)."""
    n = ring.shape[0]
    keep = np.empty(n, dtype=np.bool_)
    for i in range(n):
        k = i + 1 if i + 1 < n else 0
        keep[i] = math.sqrt((ring[k, 0] - ring[i, 0]) ** 2 + (ring[k, 1] - ring[i, 1]) ** 2) > _DUPLICATE
    return keep


@jit
def splice(outline: np.ndarray, start: np.ndarray, end: np.ndarray,
           new_boundary: np.ndarray) -> tuple[np.ndarray, int]:
    """``crush.splice_outline``: the kept boundary from ``start`` to ``end``, then
    ``new_boundary`` (without its own ends) back; returns the ring and the kept vertex count."""
    k = outline.shape[0]
    e_s, t_s = locate_on_ring(start[0], start[1], outline)
    e_e, t_e = locate_on_ring(end[0], end[1], outline)
    if e_s == e_e and t_e > t_s:
        n_mid = 0
    else:
        n_mid = (e_e - e_s) % k
        if e_s == e_e:
            n_mid = k
    n_new = max(new_boundary.shape[0] - 2, 0)
    n_start = n_mid + 2  # start, middle, end: the kept boundary before de-duplication
    ring = np.empty((n_start + n_new, 2))
    ring[0, 0], ring[0, 1] = start[0], start[1]
    for r in range(n_mid):
        s = (e_s + 1 + r) % k
        ring[1 + r, 0], ring[1 + r, 1] = outline[s, 0], outline[s, 1]
    ring[n_mid + 1, 0], ring[n_mid + 1, 1] = end[0], end[1]
    for r in range(n_new):
        ring[n_start + r, 0], ring[n_start + r, 1] = new_boundary[1 + r, 0], new_boundary[1 + r, 1]
    keep = _distinct_next(ring)
    if count_true(keep) == ring.shape[0]:
        return ring, n_start  # no repeated points (the usual case)
    if count_true(keep[:n_start - 1]) < n_start - 1:
        # repeated points in the kept boundary: drop the later of each pair first, then as below
        kept = np.empty((n_start, 2))
        kept[0, 0], kept[0, 1] = ring[0, 0], ring[0, 1]
        m = np.int64(1)  # (not a literal: stacked would compile a copy for it)
        for i in range(1, n_start):
            if math.sqrt((ring[i, 0] - ring[i - 1, 0]) ** 2 + (ring[i, 1] - ring[i - 1, 1]) ** 2) > _DUPLICATE:
                kept[m, 0], kept[m, 1] = ring[i, 0], ring[i, 1]
                m += 1
        ring = stacked(kept, ring[n_start:], m, ring.shape[0] - n_start)
        n_start = m
        keep = _distinct_next(ring)
    return rows_where(ring, keep), count_true(keep[:n_start])


@jit
def simplify_kept(ring: np.ndarray, n_kept: int, tolerance: float) -> np.ndarray:
    """``crush.simplify_kept``: Visvalingam-Whyatt thinning of ``ring[:n_kept]``, ends fixed."""
    if n_kept <= 4 or tolerance <= 0.0:
        return ring
    limit = 2.0 * tolerance * tolerance  # twice the area: compare with |cross|
    pts = ring[:n_kept].copy()
    m = n_kept
    changed = False
    cross = np.empty(n_kept)
    small = np.empty(n_kept, dtype=np.bool_)
    out = np.empty((n_kept, 2))
    for _ in range(8):
        if m <= 4:
            break
        n_cross = m - 2
        any_small = False
        for i in range(n_cross):
            x0, y0, x1, y1, x2, y2 = pts[i, 0], pts[i, 1], pts[i + 1, 0], pts[i + 1, 1], pts[i + 2, 0], pts[i + 2, 1]
            cross[i] = abs((x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0))
            small[i] = cross[i] < limit
            any_small = any_small or small[i]
        if not any_small:
            break
        # never two neighbours in one pass (their triangles share an edge); keep the smaller
        last = n_cross - 1
        out[0, 0], out[0, 1] = pts[0, 0], pts[0, 1]
        n_out = 1
        for i in range(n_cross):
            c = cross[i]
            if small[i] and not (i > 0 and small[i - 1] and cross[i - 1] <= c) \
                    and not (i < last and small[i + 1] and cross[i + 1] < c):
                continue  # vertex i + 1 goes
            out[n_out, 0], out[n_out, 1] = pts[i + 1, 0], pts[i + 1, 1]
            n_out += 1
        if n_out == m - 1:
            break  # nothing went
        out[n_out, 0], out[n_out, 1] = pts[m - 1, 0], pts[m - 1, 1]
        n_out += 1
        for r in range(n_out):
            pts[r, 0], pts[r, 1] = out[r, 0], out[r, 1]
        m = n_out
        changed = True
    if not changed:
        return ring
    return stacked(pts, ring[n_kept:], m, ring.shape[0] - n_kept)


#: the interfaces' vector sum shorter than this fraction of their length is no direction
CHORD_FRACTION = 1e-6


@jit
def impact_plane_angle(points: np.ndarray, starts: np.ndarray) -> float:
    """Eq. (11): the length-weighted mean direction of the interface segments [rad].

    ``points[starts[i]:starts[i + 1]]`` is interface ``i``; its segments are directed from P to Q.
    The directions are unwrapped to within pi of the direction of the segments' vector sum (the
    chord P -> Q of a single interface) before the mean, so that the mean is continuous in the
    geometry even when the directions span more than pi (an interface wrapped round a pole);
    without a chord (a closed interface) about the first longest segment. The sums are exact
    (:func:`recon.geometry.kernels.exact_sum`), independent of the order.
    """
    n_seg = 0
    for i in range(starts.shape[0] - 1):
        n_seg += max(starts[i + 1] - starts[i] - 1, 0)
    lengths = np.empty(n_seg)
    angles = np.empty(n_seg)
    dxs = np.empty(n_seg)
    dys = np.empty(n_seg)
    m = 0
    ref, longest = 0.0, -1.0
    for i in range(starts.shape[0] - 1):
        for j in range(starts[i], starts[i + 1] - 1):
            dx = points[j + 1, 0] - points[j, 0]
            dy = points[j + 1, 1] - points[j, 1]
            length = math.sqrt(dx * dx + dy * dy)
            if length > 0.0:
                lengths[m] = length
                angles[m] = math.atan2(dy, dx)
                dxs[m], dys[m] = dx, dy
                if length > longest:
                    ref, longest = angles[m], length
                m += 1
    if m == 0:
        return 0.0
    chord_x, chord_y = exact_sum(dxs[:m]), exact_sum(dys[:m])
    if math.sqrt(chord_x * chord_x + chord_y * chord_y) > CHORD_FRACTION * exact_sum(lengths[:m]):
        ref = math.atan2(chord_y, chord_x)
    weighted = np.empty(m)
    two_pi = 2.0 * math.pi
    for k in range(m):
        weighted[k] = lengths[k] * (ref + (angles[k] - ref + math.pi) % two_pi - math.pi)
    return exact_sum(weighted) / exact_sum(lengths[:m])


@jit
def impact_point(points: np.ndarray, starts: np.ndarray, c1x: float, c1y: float,
                 c2x: float, c2y: float) -> tuple[float, float]:
    """Section 2.4: where the line through the crushed parts' centroids crosses the interface.

    Of several crossings the one nearest the centroids' midpoint; with none (degenerate
    slivers), the interface vertex nearest that midpoint.
    """
    mx, my = 0.5 * (c1x + c2x), 0.5 * (c1y + c2y)
    d0, d1 = c2x - c1x, c2y - c1y
    best_x, best_y, best = 0.0, 0.0, math.inf
    found = False
    if d0 * d0 + d1 * d1 > 0.0:
        for i in range(starts.shape[0] - 1):
            for j in range(starts[i], starts[i + 1] - 1):
                px, py = points[j, 0], points[j, 1]
                ex, ey = points[j + 1, 0] - px, points[j + 1, 1] - py
                den = ex * d1 - ey * d0
                if abs(den) > 1e-300:
                    s = ((c1x - px) * d1 - (c1y - py) * d0) / den
                    if 0.0 <= s <= 1.0:
                        hx, hy = px + s * ex, py + s * ey
                        dist = math.sqrt((hx - mx) ** 2 + (hy - my) ** 2)
                        if math.isfinite(dist) and (not found or dist < best):
                            best_x, best_y, best, found = hx, hy, dist, True
    if found:
        return best_x, best_y
    best = math.inf
    best_x, best_y = points[0, 0], points[0, 1]
    for j in range(points.shape[0]):
        dist = math.sqrt((points[j, 0] - mx) ** 2 + (points[j, 1] - my) ** 2)
        if dist < best:
            best_x, best_y, best = points[j, 0], points[j, 1], dist
    return best_x, best_y


#: what :func:`crush_step` did to an outline
CUT, REPAIR, UNCUT = 0, 1, 2


@jit
def crush_step(points: np.ndarray, starts: np.ndarray, outline_a: np.ndarray, b_in_a: np.ndarray,
               outline_b: np.ndarray, c_ab: float, s_ab: float, tx_ab: float, ty_ab: float, share_1: float,
               even: np.ndarray, relative_tolerance: float, min_tolerance: float, kept_tolerance: float,
               min_kept_tolerance: float, cut_a: bool, cut_b: bool, area_a: float, area_b: float,
               clearance: float, max_vertices: int):
    """One step's crush geometry end to end, in A's body axes: ``crush.crush_step`` (which see).

    The overlap rings are ``points[starts[i]:starts[i + 1]]``; ``(c_ab, s_ab, tx_ab, ty_ab)``
    takes A's body axes to B's (``rigid_transform``). Returns ``(area, area_1, area_2, c1x, c1y,
    c2x, c2y, interface points, interface starts, plane, point x, point y, status A, outline A,
    area of outline A, status B, outline B, area of outline B)``, a status :data:`CUT` (the
    outline cut, thinned and capped), :data:`REPAIR` (the splice failed its checks: the caller
    cuts with shapely) or :data:`UNCUT` (a rigid side: its own outline back).
    """
    n_rings = starts.shape[0] - 1
    n_even = even.shape[0]
    cap = 2 * points.shape[0] + n_rings * (2 * n_even + 4)
    inter_pts = np.empty((cap, 2))
    inter_starts = np.zeros(n_rings + 1, dtype=np.int64)
    a1 = a2 = 0.0
    m1x = m1y = m2x = m2y = 0.0  # area moments of the crushed parts
    f1x = f1y = f2x = f2y = 0.0  # sums of the per-ring centroids (a part without area)
    thinnest = math.inf
    n = 0
    for q in range(n_rings):
        ring = points[starts[q]:starts[q + 1]]
        inter, _, _, s1, s2, c1x, c1y, c2x, c2y, thickness = split_ring(
            ring, outline_a, b_in_a, share_1, even, relative_tolerance, min_tolerance)
        m = inter.shape[0]
        if n + m > cap:  # (cannot happen: an interface has at most one point per transverse line)
            grown = np.empty((2 * (n + m), 2))
            for r in range(n):
                grown[r, 0], grown[r, 1] = inter_pts[r, 0], inter_pts[r, 1]
            inter_pts = grown
            cap = 2 * (n + m)
        for r in range(m):
            inter_pts[n + r, 0], inter_pts[n + r, 1] = inter[r, 0], inter[r, 1]
        n += m
        inter_starts[q + 1] = n
        thinnest = min(thinnest, thickness)
        m1x += s1 * c1x
        m1y += s1 * c1y
        m2x += s2 * c2x
        m2y += s2 * c2y
        a1 += s1
        a2 += s2
        f1x += c1x
        f1y += c1y
        f2x += c2x
        f2y += c2y
    # a part with no area anywhere (a rigid body's) takes the mean of its per-ring centroids
    if a1 > 0.0:
        c1x, c1y = m1x / a1, m1y / a1
    else:
        c1x, c1y = f1x / n_rings, f1y / n_rings
    if a2 > 0.0:
        c2x, c2y = m2x / a2, m2y / a2
    else:
        c2x, c2y = f2x / n_rings, f2y / n_rings
    inter_pts = inter_pts[:n]
    plane = impact_plane_angle(inter_pts, inter_starts)
    px, py = impact_point(inter_pts, inter_starts, c1x, c1y, c2x, c2y)
    # cut each vehicle's part off its outline: A keeps its boundary from Q round to P, B from P to Q
    new_a, new_b = outline_a, outline_b
    kept_a = kept_b = 0
    for q in range(n_rings):
        inter = inter_pts[inter_starts[q]:inter_starts[q + 1]]
        m = inter.shape[0]
        if cut_a:
            new_a, kept_a = splice(new_a, inter[m - 1], inter[0], inter)
        if cut_b:
            inter_b = rigid_transform(inter, c_ab, s_ab, tx_ab, ty_ab)
            back = np.empty((m, 2))
            for r in range(m):
                back[r, 0], back[r, 1] = inter_b[m - 1 - r, 0], inter_b[m - 1 - r, 1]
            new_b, kept_b = splice(new_b, inter_b[0], inter_b[m - 1], back)
    tol = max(kept_tolerance * thinnest, min_kept_tolerance)
    status_a = status_b = UNCUT
    out_a, out_b = outline_a, outline_b
    if cut_a:
        status_a, out_a = _checked_cut(new_a, kept_a, tol, area_a, a1, clearance, max_vertices)
    if cut_b:
        status_b, out_b = _checked_cut(new_b, kept_b, tol, area_b, a2, clearance, max_vertices)
    return (a1 + a2, a1, a2, c1x, c1y, c2x, c2y, inter_pts, inter_starts, plane, px, py,
            status_a, out_a, ring_signed_area(out_a), status_b, out_b, ring_signed_area(out_b))


@jit
def _checked_cut(new: np.ndarray, n_kept: int, tol: float, old_area: float, crushed: float, clearance: float,
                 max_vertices: int) -> tuple[int, np.ndarray]:
    """The spliced outline if it is a simple ring (by ``clearance``) that lost exactly ``crushed``
    of ``old_area``, its kept boundary thinned (``simplify_kept`` at ``tol``) where it stays
    simple, at most ``max_vertices`` vertices (its smallest ears clipped, where that stays
    simple): ``(CUT, ring)``; else ``(REPAIR, new)``."""
    expect = abs(old_area) - crushed
    if new.shape[0] >= 3 and is_clear_ring(new, clearance) \
            and abs(abs(ring_signed_area(new)) - expect) <= 1e-9 + 1e-6 * crushed:
        simple = simplify_kept(new, n_kept, tol)
        if 3 <= simple.shape[0] < new.shape[0] and is_clear_ring(simple, clearance):
            new = simple
        if new.shape[0] > max_vertices:
            capped = clip_ears(new, max_vertices, clearance)
            if is_clear_ring(capped, clearance):
                new = capped
        return CUT, new
    return REPAIR, new


# -- the impulse of a step (section 2.2, Eqs. 2-5): ``crush.sliding_velocity`` and the rest ---------
@jit
def sliding_velocity(u1x: float, u1y: float, w1: float, r1x: float, r1y: float,
                     u2x: float, u2y: float, w2: float, r2x: float, r2y: float) -> tuple[float, float]:
    """``crush.sliding_velocity``: A's velocity relative to B's at the impact point (Eq. 4)."""
    # v_i = velocity_i + yaw_rate_i * (-r_i,y, r_i,x)
    return ((u1x + w1 * -r1y) - (u2x + w2 * -r2y),
            (u1y + w1 * r1x) - (u2y + w2 * r2x))


@jit
def _inverse(x: float) -> float:
    return 0.0 if math.isinf(x) else 1.0 / x


@jit
def effective_compliance(mass_1: float, inertia_1: float, r1x: float, r1y: float, mass_2: float,
                         inertia_2: float, r2x: float, r2y: float, tx: float, ty: float, nx: float,
                         ny: float) -> tuple[float, float, float]:
    """``crush.effective_compliance``: ``(w_tt, w_tn, w_nn)`` of ``dg = -W J`` (Eq. 2)."""
    inv_m = _inverse(mass_1) + _inverse(mass_2)
    # r_i perp = (-r_i,y, r_i,x), projected on t and n
    p1t, p1n = -r1y * tx + r1x * ty, -r1y * nx + r1x * ny
    p2t, p2n = -r2y * tx + r2x * ty, -r2y * nx + r2x * ny
    i1, i2 = _inverse(inertia_1), _inverse(inertia_2)
    w_tt = inv_m + i1 * p1t * p1t + i2 * p2t * p2t
    w_tn = i1 * p1t * p1n + i2 * p2t * p2n
    w_nn = inv_m + i1 * p1n * p1n + i2 * p2n * p2n
    return w_tt, w_tn, w_nn


@jit
def friction_impulse(g_t: float, w_tt: float, w_tn: float, jn: float, mu: float) -> float:
    """``crush.friction_impulse``: Coulomb's tangential impulse with a normal impulse ``jn`` (Eq. 5)."""
    if mu <= 0.0 or w_tt <= 0.0:
        return 0.0
    stick = (g_t - w_tn * jn) / w_tt
    lim = mu * jn
    return min(max(stick, -lim), lim)


@jit
def contact_impulse(g_t: float, g_n: float, w_tt: float, w_tn: float, w_nn: float, jn_max: float,
                    mu: float) -> tuple[float, float]:
    """``crush.contact_impulse``: ``(J_t, J_n)`` of a step, Eqs. (5) and (7) without overshoot."""
    if jn_max <= 0.0 or g_n <= 0.0:
        return 0.0, 0.0
    jn = jn_max
    jt = friction_impulse(g_t, w_tt, w_tn, jn, mu)
    if g_n - w_tn * jt - w_nn * jn >= 0.0:
        return jt, jn
    # The full step would overshoot: find J_n in [0, jn_max] with g_n' = 0 on a consistent branch.
    candidates = np.empty(3)
    n_candidates = 0
    if w_tt > 0.0 and mu > 0.0:
        schur = w_nn - w_tn * w_tn / w_tt
        if schur > 0.0:
            candidates[n_candidates] = (g_n - w_tn * g_t / w_tt) / schur
            n_candidates += 1
    for sigma in (1.0, -1.0):
        den = w_nn + sigma * mu * w_tn
        if den > 0.0:
            candidates[n_candidates] = g_n / den
            n_candidates += 1
    for c in range(n_candidates):
        jn = candidates[c]
        if 0.0 <= jn <= jn_max:
            jt = friction_impulse(g_t, w_tt, w_tn, jn, mu)
            if abs(g_n - w_tn * jt - w_nn * jn) <= 1e-9 * max(abs(g_n), 1e-12):
                return jt, jn
    # Fallback (ill-conditioned case): bisection on the monotone part.
    lo, hi = 0.0, jn_max
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if g_n - w_tn * friction_impulse(g_t, w_tt, w_tn, mid, mu) - w_nn * mid >= 0.0:
            lo = mid
        else:
            hi = mid
    return friction_impulse(g_t, w_tt, w_tn, lo, mu), lo


@jit
def step_impulse(point_x: float, point_y: float, plane: float, angle_a: float, ax: float, ay: float,
                 avx: float, avy: float, aw: float, am: float, aj: float, bx: float, by: float, bvx: float,
                 bvy: float, bw: float, bm: float, bj: float, jn_max: float, mu: float,
                 interfaces: np.ndarray):
    """A step's impulse at its impact point (section 2.2): ``crush.step_impulse`` (which see).

    Returns ``(point x, y, g_t, g_n, w_tt, w_tn, w_nn, J_t, J_n, impulse x, y, interfaces in the
    global frame)``.
    """
    cos_a, sin_a = math.cos(angle_a), math.sin(angle_a)
    one = np.empty((1, 2))
    one[0, 0], one[0, 1] = point_x, point_y
    world = rotated_to_world(one, cos_a, sin_a, ax, ay)  # A's body axes -> global
    px, py = world[0, 0], world[0, 1]
    cos_p, sin_p = math.cos(plane), math.sin(plane)
    tx, ty = cos_p, sin_p
    nx, ny = sin_p, -cos_p  # right of P -> Q: from A into B
    r1x, r1y = px - ax, py - ay
    r2x, r2y = px - bx, py - by
    gx, gy = sliding_velocity(avx, avy, aw, r1x, r1y, bvx, bvy, bw, r2x, r2y)
    w_tt, w_tn, w_nn = effective_compliance(am, aj, r1x, r1y, bm, bj, r2x, r2y, tx, ty, nx, ny)
    g_t = gx * tx + gy * ty
    g_n = gx * nx + gy * ny
    j_t, j_n = contact_impulse(g_t, g_n, w_tt, w_tn, w_nn, jn_max, mu)
    return (px, py, g_t, g_n, w_tt, w_tn, w_nn, j_t, j_n, j_t * tx + j_n * nx, j_t * ty + j_n * ny,
            rotated_to_world(interfaces, cos_a, sin_a, ax, ay))
