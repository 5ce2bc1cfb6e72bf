"""Laws the compiled impact step must obey, whatever its arithmetic (issue 25).

The step's geometry runs in compiled kernels (``overlap_kernels.overlap``, ``crush_kernels.crush_step``,
``crush_kernels.step_impulse``); their differential tests hold them to shapely's and to the pure
functions' numbers. These tests hold them to the laws instead, so that a kernel that drifts in a
way both sides share would still be caught:

* the overlap the step crushes (the paper's total crushed region Delta S_i, section 2.2) obeys
  inclusion-exclusion, ``|A n B| = |A| + |B| - |A u B|``, for generic, nested and apart pairs (a
  pair the kernel cannot certify goes to shapely and must still obey it);
* a step's crush is its overlap, split as Eq. (9) splits it, and every outline loses exactly its
  share (``Delta S_i = Delta S_1i + Delta S_2i``);
* the impulse at the impact point is the one Eq. (2) gives: applied to the two rigid bodies at
  that point it changes their relative velocity there by ``-W J``, with the compliance ``W`` the
  kernel reports, never adds kinetic energy, never pulls (``J_n >= 0``) and never reverses the
  approach it stops; the point is vehicle 1's body-axes point carried to the global frame.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from recon.geometry.kernels import ring_signed_area
from recon.geometry.outline import outline_polygon, relative_pose
from recon.impact import Participant
from recon.simulation.impact import crush
from recon.simulation.impact.contact import DEGENERATE_SINE, MIN_OVERLAP_AREA, overlap_in_a


def star(n: int, rng: np.random.Generator, radius: float = 1.0) -> np.ndarray:
    """A random simple counter-clockwise ring: vertices at sorted angles around the origin."""
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    r = rng.uniform(0.3, 1.0, n) * radius
    ring = np.column_stack((r * np.cos(angles), r * np.sin(angles)))
    return ring if outline_polygon(ring).exterior.is_ccw else np.ascontiguousarray(ring[::-1])


def body(ring: np.ndarray, x: float = 0.0, y: float = 0.0, angle: float = 0.0) -> Participant:
    return Participant("p", 1000.0, 1500.0, 1e6, np.array([x, y]), angle, np.zeros(2), 0.0,
                       np.ascontiguousarray(ring, dtype=float))


def pairs():  # (A, B placed): generic overlaps, B nested in A, A nested in B, apart
    rng = np.random.default_rng(25)
    for _ in range(150):
        yield star(int(rng.integers(3, 20)), rng), star(int(rng.integers(3, 20)), rng), \
            (*rng.uniform(-1.2, 1.2, 2), rng.uniform(0.0, 6.3))
    square = np.array([[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]])
    small = 0.3 * square
    yield square, small, (0.4, -0.3, 0.2)  # B inside A: no crossing, yet all of B is crushed
    yield small, square, (0.1, 0.2, 0.7)  # A inside B
    yield square, small, (9.0, 0.0, 0.0)  # apart


def test_the_crushed_region_obeys_inclusion_exclusion():
    """|A n B| = |A| + |B| - |A u B| for every pair, the overlap as the impact step finds it
    (compiled where certified, shapely where not); nested outlines crush all of the inner one."""
    checked = nested = 0
    for ring_a, ring_b, (x, y, angle) in pairs():
        a, b = body(ring_a), body(ring_b, x, y, angle)
        if not (outline_polygon(ring_a).is_valid and outline_polygon(ring_b).is_valid):
            continue
        b_in_a, points, starts = overlap_in_a(a, b)
        found = sum(abs(ring_signed_area(np.ascontiguousarray(points[starts[i]:starts[i + 1]])))
                    for i in range(len(starts) - 1))
        pa, pb = outline_polygon(ring_a), outline_polygon(b_in_a)
        union = shapely.union(pa, pb).area
        expected = pa.area + pb.area - union
        if expected < 10 * MIN_OVERLAP_AREA:
            assert found <= 10 * MIN_OVERLAP_AREA
            continue
        assert found == pytest.approx(expected, rel=1e-9, abs=1e-12)
        checked += 1
        nested += min(pa.area, pb.area) == pytest.approx(expected, rel=1e-12)
    assert checked >= 60 and nested >= 2


@pytest.mark.parametrize("share", [0.5, 0.25, 0.8])
def test_a_step_crushes_its_overlap_and_each_outline_loses_its_share(share):
    """Through the compiled step (overlap, split, cuts): Delta S_i is the overlap's area,
    Delta S_1i + Delta S_2i = Delta S_i, and each cut outline lost its part (Eq. 9), up to what
    thinning its kept boundary moves (here at the floor tolerance: the step's own tolerance is
    a fraction of the crush thickness, and these overlaps are thick)."""
    rng = np.random.default_rng(3)
    done = 0
    for _ in range(60):
        ring_a = np.array([[-2.2, -0.9], [2.2, -0.9], [2.3, 0.0], [2.2, 0.9], [-2.2, 0.9]])
        ring_b = np.array([[-2.0, -0.85], [2.0, -0.85], [2.0, 0.85], [-2.0, 0.85]])
        x, y, angle = 2.2 + 0.85 + rng.uniform(-0.12, -0.01), rng.uniform(-1.0, 1.0), \
            math.pi / 2 + rng.uniform(-0.4, 0.4)
        a, b = body(ring_a), body(ring_b, x, y, angle)
        area_a, area_b = ring_signed_area(a.outline), ring_signed_area(b.outline)
        status, n_rings, step = crush.overlap_and_split(
            a.outline, b.outline, relative_pose(a.pose, b.pose), relative_pose(b.pose, a.pose), 0.0, 0.0,
            MIN_OVERLAP_AREA, DEGENERATE_SINE, share, 16, crush.INTERFACE_TOLERANCE, 1e-9, True, True,
            area_a, area_b, 1e-9, 64)
        if status != 0 or n_rings == 0:
            continue
        b_in_a, points, starts = overlap_in_a(a, b)
        overlap_area = sum(abs(ring_signed_area(np.ascontiguousarray(points[starts[i]:starts[i + 1]])))
                           for i in range(len(starts) - 1))
        assert step.area == pytest.approx(overlap_area, rel=1e-9)
        assert step.area_1 + step.area_2 == pytest.approx(step.area, rel=1e-12)
        assert step.area_1 == pytest.approx(share * step.area, rel=0.15)  # "approximately" (section 2.3)
        for status_i, outline, before, lost in ((step.status_1, step.outline_1, area_a, step.area_1),
                                                (step.status_2, step.outline_2, area_b, step.area_2)):
            if status_i == crush.kernels.CUT:
                # (the kept boundary thinned at the floor tolerance, 0.1 mm: each vertex it drops
                # moves less than (0.1 mm)^2 of area)
                assert abs(before) - abs(ring_signed_area(outline)) == pytest.approx(lost, abs=1e-6)
        done += 1
    assert done >= 30


def cross(r: np.ndarray, j: np.ndarray) -> float:
    return float(r[0] * j[1] - r[1] * j[0])


def velocity_at(v: np.ndarray, w: float, r: np.ndarray) -> np.ndarray:
    return v + w * np.array([-r[1], r[0]])


@pytest.mark.parametrize("seed", range(40))
def test_the_step_impulse_is_eq_2s_at_the_impact_point(seed):
    """The compiled impulse at the impact point, applied to the two bodies by Eq. (2): the point is
    A's body-axes point in the global frame, the relative velocity there changes by ``-W J``
    (``W`` as reported), the kinetic energy does not grow, ``J_n >= 0``, and an approach it
    stops is not turned into separation (``g_n' >= 0`` when ``J_n`` fell short of ``F_n dt``)."""
    rng = np.random.default_rng(seed)
    m1, m2 = rng.uniform(800.0, 2500.0, 2)
    j1, j2 = rng.uniform(800.0, 4000.0, 2)
    x1, x2 = rng.uniform(-5.0, 5.0, 2), rng.uniform(-5.0, 5.0, 2)
    angle_1 = rng.uniform(-3.0, 3.0)
    v1, v2 = rng.uniform(-15.0, 15.0, 2), rng.uniform(-15.0, 15.0, 2)
    w1, w2 = rng.uniform(-2.0, 2.0, 2)
    point_1 = rng.uniform(-2.0, 2.0, 2)
    plane = rng.uniform(-3.0, 3.0)
    jn_max, mu = rng.uniform(1.0, 3000.0), rng.uniform(0.0, 0.9)
    inter = np.ascontiguousarray(rng.uniform(-2.0, 2.0, (3, 2)))
    hit = crush.step_impulse(tuple(point_1), plane, (x1, angle_1), v1, w1, m1, j1, (x2, 0.3), v2, w2, m2, j2,
                             jn_max, mu, inter)
    c, s = math.cos(angle_1), math.sin(angle_1)
    rot = np.array([[c, -s], [s, c]])
    p = np.array([hit.point_x, hit.point_y])
    assert p == pytest.approx(rot @ point_1 + x1, abs=1e-12)
    assert np.asarray(hit.interfaces) == pytest.approx(inter @ rot.T + x1, abs=1e-12)
    t, n = np.array([math.cos(plane), math.sin(plane)]), np.array([math.sin(plane), -math.cos(plane)])
    r1, r2 = p - x1, p - x2
    g = velocity_at(v1, w1, r1) - velocity_at(v2, w2, r2)
    assert (hit.g_t, hit.g_n) == pytest.approx((g @ t, g @ n), abs=1e-9)
    J = hit.j_t * t + hit.j_n * n
    assert (hit.impulse_x, hit.impulse_y) == pytest.approx(tuple(J), abs=1e-9)
    # Eq. (2): +J on B, -J on A, at the point
    v1b, w1b = v1 - J / m1, w1 - cross(r1, J) / j1
    v2b, w2b = v2 + J / m2, w2 + cross(r2, J) / j2
    after = velocity_at(v1b, w1b, r1) - velocity_at(v2b, w2b, r2)
    expected_t = hit.g_t - hit.w_tt * hit.j_t - hit.w_tn * hit.j_n
    expected_n = hit.g_n - hit.w_tn * hit.j_t - hit.w_nn * hit.j_n
    scale = 1.0 + abs(hit.g_t) + abs(hit.g_n)
    assert after @ t == pytest.approx(expected_t, abs=1e-9 * scale)
    assert after @ n == pytest.approx(expected_n, abs=1e-9 * scale)
    energy = 0.5 * (m1 * v1 @ v1 + j1 * w1 ** 2 + m2 * v2 @ v2 + j2 * w2 ** 2)
    energy_after = 0.5 * (m1 * v1b @ v1b + j1 * w1b ** 2 + m2 * v2b @ v2b + j2 * w2b ** 2)
    assert energy_after <= energy * (1.0 + 1e-12) + 1e-9
    assert hit.j_n >= 0.0
    if hit.g_n > 0.0 and hit.j_n < jn_max * (1.0 - 1e-9):  # the approach ended within the step: no rebound
        assert after @ n >= -1e-9 * scale
