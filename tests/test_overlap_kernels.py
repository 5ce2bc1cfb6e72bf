"""The compiled overlap of two outlines against shapely (GEOS) as the oracle.

Where the kernel certifies its answer it must be shapely's, vertex for vertex and from the same
first vertex (so that an impact step through it is the step through shapely to the bit); where it
refuses, the caller asks shapely. Both halves are tested: generic pairs are certified (and equal),
degenerate pairs (shared and collinear edges, a vertex on an edge, touching, nesting, holes) are
refused or equal.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from recon.geometry import overlap_kernels as ok
from recon.geometry.outline import outline_polygon
from recon.simulation.impact import contact
from recon.simulation.impact.contact import DEGENERATE_SINE, MIN_OVERLAP_AREA


def kernel_rings(a: np.ndarray, b: np.ndarray) -> tuple[int, list[np.ndarray]]:
    status, points, starts = ok.overlap(np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float),
                                        MIN_OVERLAP_AREA, DEGENERATE_SINE, 0.0, 0.0)
    return status, [points[starts[i]:starts[i + 1]] for i in range(len(starts) - 1)]


def shapely_rings(a: np.ndarray, b: np.ndarray) -> list[np.ndarray]:
    """What the impact step made of shapely's overlay before the kernel (contact's fallback)."""
    return contact._shapely_rings(outline_polygon(a), np.ascontiguousarray(b, dtype=float))


def star(n: int, rng: np.random.Generator, radius: float = 1.0) -> np.ndarray:
    """A random simple ring, counter-clockwise: vertices at sorted angles around the origin."""
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    r = rng.uniform(0.3, 1.0, n) * radius
    ring = np.column_stack((r * np.cos(angles), r * np.sin(angles)))
    return ring if outline_polygon(ring).exterior.is_ccw else np.ascontiguousarray(ring[::-1])


def placed(ring: np.ndarray, angle: float, dx: float, dy: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.ascontiguousarray(ring @ np.array([[c, s], [-s, c]]) + np.array([dx, dy]))


def assert_same_rings(mine: list[np.ndarray], theirs: list[np.ndarray]) -> None:
    assert len(mine) == len(theirs)
    for m, t in zip(mine, theirs):
        assert m.shape == t.shape and np.array_equal(m, t)  # the same vertices, from the same first one


# -- the predicates -------------------------------------------------------------------------------
def exact_orientation(p1, p2, q) -> int:
    (ax, ay), (bx, by), (cx, cy) = ([Fraction(v) for v in p] for p in (p1, p2, q))
    det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (det > 0) - (det < 0)


def within_double_double(p1, p2, q) -> bool:
    """Whether the determinant is within double-double's reach, where the kernel's sign must be
    exact: not below 1e-30 of its terms (about 106 bits), and not so small that its products
    underflow (below 1e-260: coordinates near the smallest doubles, 1e-308)."""
    (ax, ay), (bx, by), (cx, cy) = ([Fraction(v) for v in p] for p in (p1, p2, q))
    left, right = (bx - ax) * (cy - by), (by - ay) * (cx - bx)
    det = abs(left - right)
    return det >= Fraction(1, 10 ** 30) * (abs(left) + abs(right)) and det >= Fraction(1, 10 ** 260)


def assert_orientation(p1, p2, q) -> None:
    """The exact sign within double-double's reach; beyond it (a determinant under 1e-30 of its
    terms, e.g. a coordinate of 1e-158 beside ones of order 1, or products that underflow) the
    exact sign or 0, never the wrong sign: 0 reads as collinear, which the overlap kernel refuses
    to certify (hypothesis found both kinds among floats in [-1e3, 1e3])."""
    got, exact = ok.orientation_index(*p1, *p2, *q), exact_orientation(p1, p2, q)
    if within_double_double(p1, p2, q):
        assert got == exact
    else:
        assert got in (exact, 0)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3, allow_nan=False, width=64), min_size=6, max_size=6),
       st.integers(-1024, 2048), st.sampled_from([0.0, 1e-17, 1e-14, 1e-9]))
def test_orientation_is_the_exact_sign_of_the_determinant(xy, k, nudge):
    """Exact where the determinant is not below about 1e-30 of its terms (double-double's reach,
    as GEOS's): here for points on, or a hair off, a line through two arbitrary points, where the
    floating-point filter cannot decide."""
    p1, p2 = (xy[0], xy[1]), (xy[2], xy[3])
    t = k / 1024.0
    q = (p1[0] + t * (p2[0] - p1[0]) + nudge * max(abs(p1[0]), 1.0), p1[1] + t * (p2[1] - p1[1]))
    assert_orientation(p1, p2, q)
    assert_orientation(p1, p2, (xy[4], xy[5]))


def test_orientation_of_exactly_collinear_points_is_zero():
    assert ok.orientation_index(0.0, 0.0, 1.0, 1.0, 0.5, 0.5) == 0
    assert ok.orientation_index(0.1, 0.2, 0.7, 0.5, 1.3, 0.8) == exact_orientation((0.1, 0.2), (0.7, 0.5), (1.3, 0.8))
    assert ok.orientation_index(0.0, 0.0, 1.0, 0.0, 0.5, 1e-300) == 1


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(-3.0, 3.0), st.floats(-1e3, 1e3))
def test_crossing_points_are_those_of_geos(seed, log_scale, offset):
    rng = np.random.default_rng(seed)
    p = rng.uniform(-1.0, 1.0, (4, 2)) * 10.0 ** log_scale + offset
    a, b = shapely.LineString(p[:2]), shapely.LineString(p[2:])
    assume(a.crosses(b))
    hit = a.intersection(b)
    assume(hit.geom_type == "Point")
    x, y, finite = ok.segment_intersection(*p.ravel())
    assert finite and (x, y) == (hit.x, hit.y)


# -- the overlap ------------------------------------------------------------------------------------
@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 30), st.integers(3, 30), st.floats(0.2, 2.0),
       st.floats(0.0, 2.0 * math.pi), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5))
def test_a_certified_overlap_is_shapelys(seed, na, nb, size, angle, dx, dy):
    rng = np.random.default_rng(seed)
    a = star(na, rng)
    b = placed(star(nb, rng, size), angle, dx, dy)
    assume(outline_polygon(a).is_valid and outline_polygon(b).is_valid)
    status, mine = kernel_rings(a, b)
    if status == ok.CERTIFIED:
        assert_same_rings(mine, shapely_rings(a, b))


def test_generic_pairs_are_certified():
    """Random pairs of simple rings (many non-convex, many with overlaps of several parts): the
    kernel answers nearly all, and every answer is shapely's."""
    rng = np.random.default_rng(1)
    certified = multi = total = 0
    for _ in range(1500):
        a = star(int(rng.integers(3, 30)), rng)
        b = placed(star(int(rng.integers(3, 30)), rng, rng.uniform(0.3, 1.5)), rng.uniform(0, 6.3),
                   *rng.uniform(-1.2, 1.2, 2))
        if not (outline_polygon(a).is_valid and outline_polygon(b).is_valid):
            continue
        total += 1
        status, mine = kernel_rings(a, b)
        if status == ok.CERTIFIED:
            certified += 1
            multi += len(mine) > 1
            assert_same_rings(mine, shapely_rings(a, b))
    assert certified >= 0.95 * total
    assert multi >= 0.1 * total  # overlaps of several polygons, ordered as shapely orders them


@pytest.mark.parametrize("scale, offset", [(1.0, 0.0), (1.0, 1e3), (0.2, 0.0), (50.0, -2e3)])
def test_thin_overlaps_of_car_outlines_far_from_the_origin(scale, offset):
    """An impact step's overlap: a corner a few millimetres into a side, cars anywhere."""
    rng = np.random.default_rng(7)
    car = np.array([[-2.0, -0.8], [2.0, -0.8], [2.1, -0.6], [2.1, 0.6], [2.0, 0.8], [-2.0, 0.8]]) * scale
    certified = 0
    for _ in range(200):
        depth = 10.0 ** rng.uniform(-3, -1.5) * scale
        angle = rng.uniform(0.3, 1.2)
        other = placed(car, angle, 0.0, 0.0)
        tip = other[np.argmin(other[:, 1])]  # the other's lowest corner goes depth into car's top side
        other = np.ascontiguousarray(other + np.array([rng.uniform(-1.5, 1.5) * scale, 0.8 * scale - depth]) - tip
                                     + offset)
        a = np.ascontiguousarray(car + offset)
        status, mine = kernel_rings(a, other)
        if status == ok.CERTIFIED:
            certified += 1
            assert_same_rings(mine, shapely_rings(a, other))
            exact = outline_polygon(a).intersection(outline_polygon(other)).area
            if exact > 2.0 * MIN_OVERLAP_AREA:
                assert len(mine) == 1
                assert outline_polygon(mine[0]).area == pytest.approx(exact, rel=1e-12)
            elif exact < 0.5 * MIN_OVERLAP_AREA:
                assert mine == []  # rounding, not crush
    assert certified >= 195


def grid_polygon(cells: list[tuple[int, int, int, int]], turn: bool) -> np.ndarray | None:
    """A union of rectangles on a grid of 1/4 m (optionally turned by 45 deg, exactly): edges that
    overlap, vertices on edges, outlines touching and nested; None unless one simple polygon."""
    union = shapely.union_all([shapely.box(x / 4, y / 4, (x + w) / 4, (y + h) / 4) for x, y, w, h in cells])
    if union.geom_type != "Polygon" or union.interiors:
        return None
    ring = shapely.get_coordinates(union.exterior)[:-1]
    if turn:  # (x - y, x + y): exact on the grid, a rotation by 45 deg and a scale by sqrt 2
        ring = np.column_stack((ring[:, 0] - ring[:, 1], ring[:, 0] + ring[:, 1]))
    return ring if outline_polygon(ring).exterior.is_ccw else np.ascontiguousarray(ring[::-1])


cells = st.lists(st.tuples(st.integers(-6, 6), st.integers(-6, 6), st.integers(1, 6), st.integers(1, 6)),
                 min_size=1, max_size=3)


@settings(max_examples=400, deadline=None)
@given(cells, cells, st.booleans())
def test_degenerate_pairs_are_refused_or_shapelys(ca, cb, turn):
    """On a coarse grid edges overlap, vertices lie on edges, outlines touch and nest: whatever
    the kernel certifies is still shapely's answer."""
    a, b = grid_polygon(ca, False), grid_polygon(cb, turn)
    assume(a is not None and b is not None)
    status, mine = kernel_rings(a, b)
    if status == ok.CERTIFIED:
        assert_same_rings(mine, shapely_rings(a, b))


def square(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


@pytest.mark.parametrize("b, reason", [
    (square(1.0, 0.0, 2.0, 1.0), ok.NEAR),  # a shared edge
    (square(0.5, 0.0, 1.5, 1.0), ok.NEAR),  # collinear overlapping edges (two cars of one width in line)
    (square(1.0, 1.0, 2.0, 2.0), ok.NEAR),  # touching at a corner
    (np.array([[0.5, 1.0], [1.5, 2.0], [-0.5, 2.0]]), ok.NEAR),  # a vertex on an edge
    (square(0.25, 0.25, 0.75, 0.75), ok.NESTED),  # inside
    (square(-1.0, -1.0, 2.0, 2.0), ok.NESTED),  # around
    (square(1.0 - 1e-11, 0.25, 2.0, 0.75), ok.NEAR),  # corners within the margin of an edge
])
def test_degenerate_pairs_are_refused(b, reason):
    a = square(0.0, 0.0, 1.0, 1.0)
    assert kernel_rings(a, b)[0] == reason


def test_apart_and_generic_pairs_are_certified():
    a = square(0.0, 0.0, 1.0, 1.0)
    assert kernel_rings(a, square(2.0, 0.0, 3.0, 1.0)) == (ok.CERTIFIED, [])  # apart
    assert kernel_rings(a, square(1.0 + 1e-6, 0.2, 2.0, 0.8)) == (ok.CERTIFIED, [])  # close, apart
    status, rings = kernel_rings(a, square(0.5, 0.25, 1.5, 0.75))
    assert status == ok.CERTIFIED
    assert_same_rings(rings, shapely_rings(a, square(0.5, 0.25, 1.5, 0.75)))


def test_an_overlap_of_several_parts_comes_largest_first():
    comb = np.array([[0, 0], [5, 0], [5, 1], [4, 1], [4, 0.5], [3, 0.5], [3, 1], [2, 1], [2, 0.5], [1, 0.5],
                     [1, 1], [0, 1]], dtype=float)
    bar = np.array([[-0.5, 0.7], [5.5, 0.6], [5.5, 1.5], [-0.5, 1.5]])  # a bar over the comb's three teeth
    status, rings = kernel_rings(comb, bar)
    assert status == ok.CERTIFIED and len(rings) == 3
    areas = [outline_polygon(r).area for r in rings]
    assert areas == sorted(areas, reverse=True)
    assert_same_rings(rings, shapely_rings(comb, bar))


def test_a_ring_not_simple_or_clockwise_is_refused():
    a = square(0.0, 0.0, 1.0, 1.0)
    bow_tie = np.array([[0.5, 0.5], [1.5, 1.5], [1.5, 0.5], [0.5, 1.5]])
    assert kernel_rings(a, bow_tie)[0] == ok.NOT_SIMPLE
    assert kernel_rings(a[::-1].copy(), square(0.5, 0.25, 1.5, 0.75))[0] == ok.NOT_SIMPLE
    assert kernel_rings(a, np.array([[0.5, 0.5], [math.nan, 0.5], [1.5, 1.5]]))[0] == ok.NOT_SIMPLE


def test_the_impact_step_asks_shapely_where_the_kernel_refuses(monkeypatch):
    """contact.overlap_in_a: a refused pair (a shared side) still gets shapely's overlap, and the
    counts say which way each went."""
    from recon.impact import Participant

    def participant(outline, x):
        return Participant("p", 1000.0, 1000.0, 1e5, np.array([x, 0.0]), 0.0, np.zeros(2), 0.0, outline)

    car = square(-2.0, -0.8, 2.0, 0.8)
    before = dict(contact.OVERLAPS)
    a, b = participant(car, 0.0), participant(car, 3.9)  # in line, sides collinear: 10 cm of overlap
    b_in_a, points, starts = contact.overlap_in_a(a, b)
    assert contact.OVERLAPS.get("near", 0) == before.get("near", 0) + 1
    assert len(starts) == 2 and outline_polygon(points).area == pytest.approx(0.1 * 1.6, rel=1e-12)
    c = participant(placed(car, 0.3, 0.0, 0.0), 3.9)  # turned: general position
    b_in_a, points, starts = contact.overlap_in_a(a, c)
    assert contact.OVERLAPS["certified"] == before["certified"] + 1
    assert_same_rings([points[starts[i]:starts[i + 1]] for i in range(len(starts) - 1)],
                      shapely_rings(car, b_in_a))
