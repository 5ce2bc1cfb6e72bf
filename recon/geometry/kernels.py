"""Compiled arithmetic on small plan-view polygons (numba): rings in, numbers out.

An impact step works on outlines of a few dozen vertices, where a numpy or shapely call costs
more in overhead (about a microsecond each) than in arithmetic. These kernels do that
arithmetic in compiled loops. Conventions, shared by every function here:

* a *ring* is a C-contiguous ``(n, 2)`` float64 array, unclosed (the last vertex is not a copy
  of the first), edge ``j`` running from ``ring[j]`` to ``ring[(j + 1) % n]``;
* a *line* (polyline) is an ``(n, 2)`` array whose ``n - 1`` segments join consecutive rows;
* squared distances are compared wherever only the order matters.

They are compiled on first use and cached on disk (numba ``cache=True``: see
:mod:`recon.compiled`); setting the environment variable ``NUMBA_DISABLE_JIT=1`` runs them as
plain Python, for debugging.
"""

from __future__ import annotations

import hashlib
import math
import sys
import types
from fractions import Fraction

import numba
import numpy as np
from llvmlite import ir
from numba.core import types as nbtypes
from numba.core.dispatcher import Dispatcher
from numba.extending import intrinsic, overload

__all__ = [
    "jit",
    "source_stamp",
    "fma",
    "rotated_to_world",
    "point_segment_distance2",
    "ring_distance2",
    "ring_signed_area",
    "line_signed_area_sum",
    "ring_centroid",
    "line_centroid",
    "locate_on_ring",
    "douglas_peucker_keep",
    "is_simple_ring",
    "is_clear_ring",
    "degenerate_vertex_mask",
    "drop_degenerate_vertices",
    "rigid_transform",
    "clean_ring",
    "exact_sum",
    "clip_ears",
]

_OPTIONS = {"nogil": True, "error_model": "numpy", "boundscheck": True}


def jit(function):  # type: ignore[no-untyped-def]
    """Compile ``function`` with numba: without Python's division-by-zero checks (numpy's
    semantics), with index bounds checked (an IndexError rather than memory corruption should an
    index ever be wrong; about 3 % of an impact step), cached on disk.

    Where numba finds no writable place for its cache (a read-only install with no usable home
    directory: numba raises at import), the kernel is compiled in memory in every process instead.
    """
    try:
        kernel = numba.njit(cache=True, **_OPTIONS)(function)
    except RuntimeError:  # "cannot cache function ...: no locator available for file ..."
        return numba.njit(cache=False, **_OPTIONS)(function)
    try:  # numba internals: without them, numba's own check of the kernel's file alone
        kernel._cache._cache_file._source_stamp = source_stamp(function.__module__)
    except AttributeError:
        pass
    return kernel


#: the stamp of each module that defines kernels (:func:`source_stamp`)
_STAMPS: dict[str, tuple] = {}


def source_stamp(module_name: str) -> tuple:
    """What a cached kernel of this module is valid for: the hash of the module's source and
    the stamps of the kernel modules it calls into (the modules of the kernels it imports, or
    those it imports whole), in turn.

    numba checks a cached kernel against the source file of its own function only, and keeps
    the machine code of every kernel it calls inside it: after an edit of
    :mod:`recon.geometry_kernels` a crush kernel would go on running the old geometry. With
    this stamp the edit invalidates every cache that holds its code, and nothing else. Taken
    when the module defines its first kernel, after its imports.
    """
    if module_name in _STAMPS:
        return _STAMPS[module_name]
    module = sys.modules[module_name]
    with open(module.__file__, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()
    calls = set()
    for value in list(vars(module).values()):
        if isinstance(value, Dispatcher) and value.py_func.__module__ != module_name:
            calls.add(value.py_func.__module__)
        elif isinstance(value, types.ModuleType) and value.__name__ in _STAMPS:
            calls.add(value.__name__)
    stamp = (module_name, digest, tuple(source_stamp(name) for name in sorted(calls)))
    _STAMPS[module_name] = stamp
    return stamp


def fma(a: float, b: float, c: float) -> float:
    """``a b + c`` rounded once (a fused multiply-add). Compiled it is the processor's instruction
    (or the C library's exact ``fma`` where there is none); interpreted, exact through fractions."""
    if hasattr(math, "fma"):  # Python 3.13
        return math.fma(a, b, c)
    return float(Fraction(a) * Fraction(b) + Fraction(c))


@intrinsic
def _fused_multiply_add(typingctx, a, b, c):  # type: ignore[no-untyped-def]
    signature = nbtypes.float64(nbtypes.float64, nbtypes.float64, nbtypes.float64)

    def codegen(context, builder, sig, args):  # type: ignore[no-untyped-def]
        double = ir.DoubleType()
        llvm_fma = builder.module.declare_intrinsic("llvm.fma", [double], ir.FunctionType(double, [double] * 3))
        return builder.call(llvm_fma, args)

    return signature, codegen


@overload(fma)
def _fma_compiled(a, b, c):  # type: ignore[no-untyped-def]
    if all(isinstance(x, nbtypes.Float) for x in (a, b, c)):
        return lambda a, b, c: _fused_multiply_add(a, b, c)
    return None


@jit
def rotated_to_world(points: np.ndarray, cos_t: float, sin_t: float, tx: float, ty: float) -> np.ndarray:
    """``points @ rotation(t).T + (tx, ty)``, each product of a row rounded as numpy's matrix
    product rounds it with the OpenBLAS of numpy's wheels on an x86-64 processor with FMA (its
    dgemm fuses one of the two products into the sum: for one row the first, ``x = fma(p0, c,
    -s p1)``; for more rows the second, ``x = fma(p1, -s, c p0)``). So the impact step gives the
    numbers to the bit that it gave when numpy did this product, and the same on every machine
    (numpy's own product follows the machine's BLAS kernel)."""
    n = points.shape[0]
    out = np.empty((n, 2))
    if n == 1:
        p0, p1 = points[0, 0], points[0, 1]
        out[0, 0] = fma(p0, cos_t, p1 * -sin_t) + tx
        out[0, 1] = fma(p0, sin_t, p1 * cos_t) + ty
        return out
    for i in range(n):
        p0, p1 = points[i, 0], points[i, 1]
        out[i, 0] = fma(p1, -sin_t, p0 * cos_t) + tx
        out[i, 1] = fma(p1, cos_t, p0 * sin_t) + ty
    return out


# Array plumbing as explicit loops: numpy's concatenate, fancy indexing and negative-step slices
# cost seconds of compile time each in numba and nothing here.

@jit
def count_true(mask: np.ndarray) -> int:
    """Number of True entries."""
    n = 0
    for m in mask:
        if m:
            n += 1
    return n


@jit
def rows_where(points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """``points[mask]`` for an ``(n, 2)`` array."""
    out = np.empty((count_true(mask), 2))
    r = 0
    for i in range(points.shape[0]):
        if mask[i]:
            out[r, 0], out[r, 1] = points[i, 0], points[i, 1]
            r += 1
    return out


@jit
def rows_at(points: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``points[index]`` for an ``(n, 2)`` array and an integer index array."""
    out = np.empty((index.shape[0], 2))
    for r in range(index.shape[0]):
        out[r, 0], out[r, 1] = points[index[r], 0], points[index[r], 1]
    return out


@jit
def stacked(first: np.ndarray, second: np.ndarray, n_first: int, n_second: int) -> np.ndarray:
    """``first[:n_first]`` followed by ``second[:n_second]`` (``np.concatenate`` of two ``(n, 2)`` arrays)."""
    out = np.empty((n_first + n_second, 2))
    for r in range(n_first):
        out[r, 0], out[r, 1] = first[r, 0], first[r, 1]
    for r in range(n_second):
        out[n_first + r, 0], out[n_first + r, 1] = second[r, 0], second[r, 1]
    return out


@jit
def chain_and_back(chain: np.ndarray, line: np.ndarray) -> np.ndarray:
    """The ring of a chain (P to Q) closed by another line from P to Q walked back, its ends left
    out: ``np.concatenate((chain, line[-2:0:-1]))``."""
    n, m = chain.shape[0], line.shape[0]
    inner = max(m - 2, 0)
    out = np.empty((n + inner, 2))
    for r in range(n):
        out[r, 0], out[r, 1] = chain[r, 0], chain[r, 1]
    for r in range(inner):
        out[n + r, 0], out[n + r, 1] = line[m - 2 - r, 0], line[m - 2 - r, 1]
    return out


@jit
def point_segment_distance2(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Squared distance from ``(px, py)`` to the segment ``(ax, ay) -> (bx, by)``."""
    dx = bx - ax
    dy = by - ay
    l2 = dx * dx + dy * dy
    t = 0.0
    if l2 > 0.0:
        t = ((px - ax) * dx + (py - ay) * dy) / l2
        t = min(max(t, 0.0), 1.0)
    ex = px - (ax + t * dx)
    ey = py - (ay + t * dy)
    return ex * ex + ey * ey


@jit
def ring_distance2(px: float, py: float, ring: np.ndarray) -> float:
    """Squared distance from a point to the boundary of a closed ring."""
    n = ring.shape[0]
    best = math.inf
    for j in range(n):
        k = j + 1 if j + 1 < n else 0
        d = point_segment_distance2(px, py, ring[j, 0], ring[j, 1], ring[k, 0], ring[k, 1])
        if d < best:
            best = d
    return best


@jit
def ring_signed_area(ring: np.ndarray) -> float:
    """Shoelace signed area of a ring [m^2]; positive when counter-clockwise."""
    n = ring.shape[0]
    s = 0.0
    for i in range(n):
        k = i + 1 if i + 1 < n else 0
        s += ring[i, 0] * ring[k, 1] - ring[k, 0] * ring[i, 1]
    return 0.5 * s


@jit
def line_signed_area_sum(line: np.ndarray) -> float:
    """``sum_j cross(p_j, p_j+1)`` over a polyline's segments: the shoelace sum without the
    closing edge (twice the signed area once that edge's term is added)."""
    s = 0.0
    for i in range(line.shape[0] - 1):
        s += line[i, 0] * line[i + 1, 1] - line[i + 1, 0] * line[i, 1]
    return s


@jit
def ring_centroid(ring: np.ndarray) -> tuple[float, float]:
    """Area centroid of a simple ring (either orientation); the vertex mean if it has no area."""
    n = ring.shape[0]
    s = sx = sy = 0.0
    for i in range(n):
        k = i + 1 if i + 1 < n else 0
        x, y, xn, yn = ring[i, 0], ring[i, 1], ring[k, 0], ring[k, 1]
        cross = x * yn - xn * y
        s += cross
        sx += (x + xn) * cross
        sy += (y + yn) * cross
    a = 0.5 * s
    if abs(a) < 1e-300:
        mx = my = 0.0
        for i in range(n):
            mx += ring[i, 0]
            my += ring[i, 1]
        return mx / n, my / n
    return sx / (6.0 * a), sy / (6.0 * a)


@jit
def line_centroid(line: np.ndarray) -> tuple[float, float]:
    """Length-weighted centroid of a polyline (its first vertex if it has no length)."""
    total = sx = sy = 0.0
    for i in range(line.shape[0] - 1):
        length = math.sqrt((line[i + 1, 0] - line[i, 0]) ** 2 + (line[i + 1, 1] - line[i, 1]) ** 2)
        total += length
        sx += length * 0.5 * (line[i, 0] + line[i + 1, 0])
        sy += length * 0.5 * (line[i, 1] + line[i + 1, 1])
    if total > 0.0:
        return sx / total, sy / total
    return line[0, 0], line[0, 1]


@jit
def locate_on_ring(px: float, py: float, ring: np.ndarray) -> tuple[int, float]:
    """The edge ``j`` of a closed ring nearest to a point, and the parameter ``t`` in [0, 1) of the
    point's projection along it.

    The first nearest edge wins; a point at a vertex is located at the start (``t = 0``) of the
    edge leaving it, as a distance along the ring would place it.
    """
    n = ring.shape[0]
    best = math.inf
    best_j = 0
    best_t = 0.0
    for j in range(n):
        k = j + 1 if j + 1 < n else 0
        ax, ay = ring[j, 0], ring[j, 1]
        dx = ring[k, 0] - ax
        dy = ring[k, 1] - ay
        l2 = dx * dx + dy * dy
        t = 0.0
        if l2 > 0.0:
            t = min(max(((px - ax) * dx + (py - ay) * dy) / l2, 0.0), 1.0)
        ex = px - (ax + t * dx)
        ey = py - (ay + t * dy)
        d = ex * ex + ey * ey
        if d < best:
            best, best_j, best_t = d, j, t
    if best_t >= 1.0:  # at the vertex ending the edge: the start of the next non-empty edge
        best_j = best_j + 1 if best_j + 1 < n else 0
        best_t = 0.0
    return best_j, best_t


@jit
def douglas_peucker_keep(line: np.ndarray, tolerance: float) -> np.ndarray:
    """Indices of the vertices Douglas-Peucker at ``tolerance`` [m] keeps (both ends always).

    The distance of a vertex is to the segment joining the section's ends (as GEOS measures it);
    a section whose farthest vertex is within the tolerance is flattened.
    """
    n = line.shape[0]
    keep = np.ones(n, dtype=np.bool_)
    if n > 2 and tolerance > 0.0:
        tol2 = tolerance * tolerance
        stack = np.empty((n, 2), dtype=np.int64)
        stack[0, 0], stack[0, 1] = 0, n - 1
        top = 1
        while top > 0:
            top -= 1
            i, j = stack[top, 0], stack[top, 1]
            if j <= i + 1:
                continue
            far, far_d = i, -1.0
            for k in range(i + 1, j):
                d = point_segment_distance2(line[k, 0], line[k, 1], line[i, 0], line[i, 1], line[j, 0], line[j, 1])
                if d > far_d:
                    far, far_d = k, d
            if far_d <= tol2:
                for k in range(i + 1, j):
                    keep[k] = False
            else:
                stack[top, 0], stack[top, 1] = far, j
                stack[top + 1, 0], stack[top + 1, 1] = i, far
                top += 2
    index = np.empty(count_true(keep), dtype=np.int64)
    r = 0
    for i in range(n):
        if keep[i]:
            index[r] = i
            r += 1
    return index


@jit
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@jit
def _on_segment(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> bool:
    """``p``, collinear with ``a -> b``, lies within the segment's bounding box."""
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@jit
def _segments_meet(ax: float, ay: float, bx: float, by: float,
                   cx: float, cy: float, dx: float, dy: float) -> bool:
    """The closed segments ``a -> b`` and ``c -> d`` have a point in common."""
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if ((o1 > 0.0 and o2 < 0.0) or (o1 < 0.0 and o2 > 0.0)) and ((o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)):
        return True
    return ((o1 == 0.0 and _on_segment(ax, ay, bx, by, cx, cy))
            or (o2 == 0.0 and _on_segment(ax, ay, bx, by, dx, dy))
            or (o3 == 0.0 and _on_segment(cx, cy, dx, dy, ax, ay))
            or (o4 == 0.0 and _on_segment(cx, cy, dx, dy, bx, by)))


#: [m] a vertex this close to a non-adjacent edge counts as touching it (see is_simple_ring)
TOUCH_DISTANCE = 1e-12


@jit
def is_simple_ring(ring: np.ndarray) -> bool:
    """A ring of at least three vertices with no repeated vertex, no edge meeting a non-adjacent
    edge and no spike (an edge doubling back along the previous one): a valid polygon shell.

    Touching counts as meeting (a shell that touches itself is not valid in the OGC sense that
    shapely's ``is_valid`` checks), and so does a vertex within :data:`TOUCH_DISTANCE` of a
    non-adjacent edge: plain floating-point orientation tests cannot tell such a near-touch
    from a touch the way GEOS's robust predicates do, so those rings are called not simple
    (their cost is the repair path, never an invalid shell). O(n^2) in the vertices, for the
    small outlines of a step.
    """
    return is_clear_ring(ring, TOUCH_DISTANCE)


@jit
def is_clear_ring(ring: np.ndarray, clearance: float) -> bool:
    """:func:`is_simple_ring` with every vertex at least ``clearance`` [m] from every edge it is
    not an end of: a ring that stays simple when rounding moves its vertices by less than half
    that (as placing a body-axes outline at a pose far from the origin does)."""
    n = ring.shape[0]
    if n < 3:
        return False
    for i in range(n):
        k = i + 1 if i + 1 < n else 0
        if ring[i, 0] == ring[k, 0] and ring[i, 1] == ring[k, 1]:
            return False
        # adjacent edges i -> k -> m meet only at k unless they are collinear and fold back
        m = k + 1 if k + 1 < n else 0
        ex, ey = ring[k, 0] - ring[i, 0], ring[k, 1] - ring[i, 1]
        fx, fy = ring[m, 0] - ring[k, 0], ring[m, 1] - ring[k, 1]
        if ex * fy - ey * fx == 0.0 and ex * fx + ey * fy < 0.0:
            return False
    for i in range(n):
        i1 = i + 1 if i + 1 < n else 0
        ax, ay, bx, by = ring[i, 0], ring[i, 1], ring[i1, 0], ring[i1, 1]
        eps = clearance
        lo_x, hi_x = min(ax, bx) - eps, max(ax, bx) + eps
        lo_y, hi_y = min(ay, by) - eps, max(ay, by) + eps
        for j in range(i + 2, n):
            j1 = j + 1 if j + 1 < n else 0
            if j1 == i:  # edge j ends where edge i starts: adjacent
                continue
            cx, cy, dx, dy = ring[j, 0], ring[j, 1], ring[j1, 0], ring[j1, 1]
            if max(cx, dx) < lo_x or min(cx, dx) > hi_x or max(cy, dy) < lo_y or min(cy, dy) > hi_y:
                continue
            if _segments_meet(ax, ay, bx, by, cx, cy, dx, dy):
                return False
            eps2 = eps * eps
            if (point_segment_distance2(cx, cy, ax, ay, bx, by) < eps2
                    or point_segment_distance2(dx, dy, ax, ay, bx, by) < eps2
                    or point_segment_distance2(ax, ay, cx, cy, dx, dy) < eps2
                    or point_segment_distance2(bx, by, cx, cy, dx, dy) < eps2):
                return False
    return True


@jit
def degenerate_vertex_mask(ring: np.ndarray, eps: float) -> np.ndarray:
    """Vertices whose incoming edge is empty or whose two edges are parallel to within ``eps``
    (the sine of the angle between them): repeated points, straight-run vertices and spikes."""
    n = ring.shape[0]
    bad = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        p = i - 1 if i > 0 else n - 1
        k = i + 1 if i + 1 < n else 0
        ex, ey = ring[i, 0] - ring[p, 0], ring[i, 1] - ring[p, 1]
        fx, fy = ring[k, 0] - ring[i, 0], ring[k, 1] - ring[i, 1]
        le = math.sqrt(ex * ex + ey * ey)
        lf = math.sqrt(fx * fx + fy * fy)
        bad[i] = le <= 1e-12 or abs(ex * fy - ey * fx) <= eps * le * lf
    return bad


@jit
def drop_degenerate_vertices(ring: np.ndarray, eps: float) -> np.ndarray:
    """Remove degenerate vertices (see :func:`degenerate_vertex_mask`) until none is left or three
    vertices remain, the first of each run of them per pass, so that spikes fold up cleanly."""
    while ring.shape[0] > 3:
        bad = degenerate_vertex_mask(ring, eps)
        n = ring.shape[0]
        count = count_true(bad)
        if count == 0:
            break
        drop = np.zeros(n, dtype=np.bool_)
        if count == n:
            drop[0] = True
        else:
            for i in range(n):
                drop[i] = bad[i] and not bad[i - 1 if i > 0 else n - 1]
        ring = rows_where(ring, ~drop)
    return ring


@jit
def rigid_transform(points: np.ndarray, cos_t: float, sin_t: float, tx: float, ty: float) -> np.ndarray:
    """``points @ R.T + (tx, ty)`` with ``R`` the rotation by the angle whose cosine and sine are given."""
    n = points.shape[0]
    out = np.empty((n, 2))
    for i in range(n):
        x, y = points[i, 0], points[i, 1]
        out[i, 0] = cos_t * x - sin_t * y + tx
        out[i, 1] = sin_t * x + cos_t * y + ty
    return out


@jit
def clean_ring(coords: np.ndarray, eps: float) -> np.ndarray:
    """A ring as the crush functions want it from any ring of points (e.g. a shapely exterior):
    unclosed, counter-clockwise, degenerate vertices dropped (:func:`drop_degenerate_vertices`)."""
    n = coords.shape[0]
    if n > 1 and coords[0, 0] == coords[n - 1, 0] and coords[0, 1] == coords[n - 1, 1]:
        n -= 1
    ring = np.empty((n, 2))
    ccw = ring_signed_area(coords[:n]) >= 0.0
    for i in range(n):
        s = i if ccw else n - 1 - i
        ring[i, 0], ring[i, 1] = coords[s, 0], coords[s, 1]
    return drop_degenerate_vertices(ring, eps)


@jit
def exact_sum(values: np.ndarray) -> float:
    """The sum of floats with one final rounding (Shewchuk's partials, as ``math.fsum``), so that
    it does not depend on the order of the terms."""
    partials = np.empty(values.shape[0] + 1)
    n = 0
    for x in values:
        i = 0
        for j in range(n):
            y = partials[j]
            if abs(x) < abs(y):
                x, y = y, x
            hi = x + y
            lo = y - (hi - x)
            if lo != 0.0:
                partials[i] = lo
                i += 1
            x = hi
        partials[i] = x
        n = i + 1
    # the partials are exact and non-overlapping: add them from the top, rounding half-way
    # cases correctly (CPython's math.fsum)
    if n == 0:
        return 0.0
    n -= 1
    hi = partials[n]
    lo = 0.0
    while n > 0:
        x = hi
        n -= 1
        y = partials[n]
        hi = x + y
        lo = y - (hi - x)
        if lo != 0.0:
            break
    if n > 0 and ((lo < 0.0 and partials[n - 1] < 0.0) or (lo > 0.0 and partials[n - 1] > 0.0)):
        y = lo * 2.0
        x = hi + y
        if y == x - hi:
            hi = x
    return hi


@jit
def _in_closed_triangle(px: float, py: float, ax: float, ay: float, bx: float, by: float,
                        cx: float, cy: float) -> bool:
    """``p`` inside or on the counter-clockwise triangle ``a, b, c``."""
    return (_orient(ax, ay, bx, by, px, py) >= 0.0 and _orient(bx, by, cx, cy, px, py) >= 0.0
            and _orient(cx, cy, ax, ay, px, py) >= 0.0)


@jit
def _point_in_ring(px: float, py: float, ring: np.ndarray) -> bool:
    """Even-odd test: ``p`` strictly inside the ring (a point on it may go either way)."""
    n = ring.shape[0]
    inside = False
    j = n - 1
    for i in range(n):
        xi, yi, xj, yj = ring[i, 0], ring[i, 1], ring[j, 0], ring[j, 1]
        if (yi > py) != (yj > py) and px < (xj - xi) * (py - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


@jit
def clip_ears(ring: np.ndarray, max_vertices: int, clearance: float = 0.0) -> np.ndarray:
    """A counter-clockwise simple ring cut down to ``max_vertices`` by clipping ears, smallest first.

    An ear is a convex vertex whose triangle with its two neighbours holds no other vertex (and
    not the origin, the body's CG, when the ring holds it): cutting it off replaces two edges by
    the diagonal, which lies inside the ring, so the ring stays simple and only ever loses area
    (the triangle) -- a thinned outline never grows back. A vertex on a straight run (no area)
    goes first. No ear goes whose diagonal would pass within ``clearance`` [m] of another vertex
    (see :func:`is_clear_ring`). ``ring`` itself is returned when it has no more than ``max_vertices`` vertices,
    or when no ear is left to cut.
    """
    n = ring.shape[0]
    if n <= max_vertices or max_vertices < 3:
        return ring
    guard = _point_in_ring(0.0, 0.0, ring)
    prev = np.empty(n, dtype=np.int64)
    nxt = np.empty(n, dtype=np.int64)
    for i in range(n):
        prev[i] = i - 1 if i > 0 else n - 1
        nxt[i] = i + 1 if i + 1 < n else 0
    alive = np.ones(n, dtype=np.bool_)
    blocked = np.zeros(n, dtype=np.bool_)
    cross = np.empty(n)
    for i in range(n):
        a, c = prev[i], nxt[i]
        cross[i] = _orient(ring[a, 0], ring[a, 1], ring[i, 0], ring[i, 1], ring[c, 0], ring[c, 1])
    m = n
    while m > max_vertices:
        best = -1
        for i in range(n):
            if alive[i] and not blocked[i] and cross[i] >= 0.0 and (best < 0 or cross[i] < cross[best]):
                best = i
        if best < 0:
            break  # no ear left (cannot happen for a simple ring: it has at least two)
        a, c = prev[best], nxt[best]
        ax, ay, bx, by = ring[a, 0], ring[a, 1], ring[best, 0], ring[best, 1]
        cx, cy = ring[c, 0], ring[c, 1]
        ear = True
        if cross[best] == 0.0:  # collinear: an ear unless it folds back (a spike)
            ear = (bx - ax) * (cx - bx) + (by - ay) * (cy - by) > 0.0
        else:
            if guard and _in_closed_triangle(0.0, 0.0, ax, ay, bx, by, cx, cy):
                ear = False
            k = nxt[c]
            while ear and k != a:
                px, py = ring[k, 0], ring[k, 1]
                if not ((px == ax and py == ay) or (px == cx and py == cy)) \
                        and (_in_closed_triangle(px, py, ax, ay, bx, by, cx, cy)
                             or point_segment_distance2(px, py, ax, ay, cx, cy) < clearance * clearance):
                    ear = False
                k = nxt[k]
        if not ear:
            blocked[best] = True
            continue
        alive[best] = False
        nxt[a], prev[c] = c, a
        m -= 1
        for v in (a, c):
            p, q = prev[v], nxt[v]
            cross[v] = _orient(ring[p, 0], ring[p, 1], ring[v, 0], ring[v, 1], ring[q, 0], ring[q, 1])
        blocked[:] = False
    out = np.empty((m, 2))
    r = 0
    for i in range(n):
        if alive[i]:
            out[r, 0], out[r, 1] = ring[i, 0], ring[i, 1]
            r += 1
    return out
