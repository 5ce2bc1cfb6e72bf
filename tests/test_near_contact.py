"""The engine's near-contact test: never misses a contact, and lets the fine step end once a pair
has separated (recon/simulation/engine/proximity.py, World.near_contact)."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
import shapely

import recon
from recon.simulation.engine import proximity as pk
from recon.simulation.engine.world import NEAR_MARGIN
from tests.scenes import PAPER


def _convex(rng: random.Random, n: int, scale: float = 2.0) -> np.ndarray:
    """A random convex counter-clockwise polygon around the origin."""
    angles = sorted(rng.uniform(0.0, 2.0 * math.pi) for _ in range(n))
    pts = np.array([[scale * rng.uniform(0.5, 1.0) * math.cos(a), scale * rng.uniform(0.5, 1.0) * math.sin(a)]
                    for a in angles])
    return pk.convex_hull(pts)


def _world(ring: np.ndarray, x: float, y: float, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack((x + c * ring[:, 0] - s * ring[:, 1], y + s * ring[:, 0] + c * ring[:, 1]))


def test_convex_hull_is_shapelys_hull():
    rng = random.Random(1)
    for _ in range(300):
        pts = np.array([[rng.uniform(-3, 3), rng.uniform(-3, 3)] for _ in range(rng.randint(3, 40))])
        hull = pk.convex_hull(pts)
        expected = shapely.MultiPoint(pts).convex_hull
        assert shapely.Polygon(hull).area == pytest.approx(expected.area, rel=1e-12)
        assert shapely.Polygon(hull).exterior.is_ccw
        assert pk.reach(hull) == pytest.approx(float(np.max(np.hypot(pts[:, 0], pts[:, 1]))), rel=1e-15)


def test_convex_distance_is_the_distance_between_the_polygons():
    rng = random.Random(2)
    for _ in range(500):
        a = _world(_convex(rng, rng.randint(3, 9)), 0.0, 0.0, rng.uniform(-3, 3))
        b = _world(_convex(rng, rng.randint(3, 9)), rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-3, 3))
        expected = shapely.Polygon(a).distance(shapely.Polygon(b))
        assert pk.convex_distance(a, len(a), b, len(b)) == pytest.approx(expected, abs=1e-12)


def test_outline_distance_is_the_distance_between_concave_outlines():
    rng = random.Random(6)
    for _ in range(500):
        rings = []
        for _ in range(2):
            n = rng.randint(4, 12)
            angles = sorted(rng.uniform(0.0, 2.0 * math.pi) for _ in range(n))
            ring = np.array([[r * math.cos(t), r * math.sin(t)]
                             for t, r in zip(angles, (rng.uniform(0.3, 2.0) for _ in angles))])
            rings.append(_world(ring, rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-3, 3)))
        pa, pb = shapely.Polygon(rings[0]), shapely.Polygon(rings[1])
        if pa.is_valid and pb.is_valid:
            distance = pa.distance(pb)
            assert pk.outline_distance(rings[0], len(rings[0]), rings[1], len(rings[1])) == \
                pytest.approx(distance, abs=1e-12)
            hulls = [pk.convex_hull(r) for r in rings]
            for limit in (0.0, 0.05, 0.3, 1.0):
                if abs(distance - limit) > 1e-9:
                    assert pk.outlines_within(rings[0], len(rings[0]), hulls[0], len(hulls[0]), rings[1],
                                              len(rings[1]), hulls[1], len(hulls[1]), limit) == (distance <= limit)


def test_an_outline_inside_another_is_at_distance_zero():
    """No edge of either comes near the other's, yet one holds the other: they overlap."""
    big = np.array([[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]])
    small = np.array([[1.0, 1.0], [1.5, 1.0], [1.5, 1.5], [1.0, 1.5]])
    for a, b in ((big, small), (small, big)):
        assert pk.outline_distance(a, 4, b, 4) == 0.0
        assert pk.outlines_within(a, 4, pk.convex_hull(a), 4, b, 4, pk.convex_hull(b), 4, 0.0)
        assert not pk.outlines_apart(a, (0.0, 0.0, 0.0), b, (0.0, 0.0, 0.0), 1e-6)


def test_outlines_apart_agrees_with_shapely_on_concave_outlines():
    rng = random.Random(3)
    for _ in range(500):
        rings = []
        for _ in range(2):  # star-shaped, so concave but simple
            n = rng.randint(4, 12)
            angles = sorted(rng.uniform(0.0, 2.0 * math.pi) for _ in range(n))
            rings.append(np.array([[r * math.cos(t), r * math.sin(t)]
                                   for t, r in zip(angles, (rng.uniform(0.3, 2.0) for _ in angles))]))
        pose_a = (0.0, 0.0, rng.uniform(-3, 3))
        pose_b = (rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-3, 3))
        pa = shapely.Polygon(_world(rings[0], pose_a[0], pose_a[1], pose_a[2]))
        pb = shapely.Polygon(_world(rings[1], pose_b[0], pose_b[1], pose_b[2]))
        if not (pa.is_valid and pb.is_valid):
            continue
        distance = pa.distance(pb)
        if abs(distance - 1e-3) < 1e-9:
            continue
        assert pk.outlines_apart(rings[0], pose_a, rings[1], pose_b, 1e-3) == (distance > 1e-3)


def _state(poses_velocities):  # type: ignore[no-untyped-def]
    """Rows (angle, x, y, vx, vy, w) as the engine reads them."""
    return np.array([[a, x, y, vx, vy, w] for (x, y, a), (vx, vy, w) in poses_velocities], dtype=float)


def test_a_pair_found_far_apart_cannot_touch_within_the_horizon():
    """Whatever the poses and velocities: if near_contact says no, moving both bodies on at their
    velocities for the horizon never brings the outlines together (checked every 1/50 of it).
    The outlines here are convex (their own hulls); the concave case is the same bound on the
    outline distance, tested above."""
    rng = random.Random(4)
    horizon = 0.01
    checked = 0
    for _ in range(400):
        hulls = [_convex(rng, rng.randint(3, 8)) for _ in range(2)]
        radii = np.array([pk.reach(h) for h in hulls])
        width = max(len(h) for h in hulls)
        packed = np.zeros((2, width, 2))
        for k, h in enumerate(hulls):
            packed[k, :len(h)] = h
        counts = np.array([len(h) for h in hulls], dtype=np.int64)
        rows = np.array([0, 1], dtype=np.int64)
        pv = [((0.0, 0.0, rng.uniform(-3, 3)), (rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-8, 8))),
              ((rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3, 3)),
               (rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-8, 8)))]
        state = _state(pv)
        near = pk.near_contact(state, rows, radii, packed, counts, packed, counts, np.zeros((0, 3, 2)),
                               np.zeros((0, 3)), horizon, 0.0, np.zeros(2, dtype=np.int64), np.full(2, -1, dtype=np.int64))
        if near:
            continue
        checked += 1
        for f in np.linspace(0.0, 1.0, 51):
            t = f * horizon
            placed = [shapely.Polygon(_world(h, x + vx * t, y + vy * t, a + w * t))
                      for h, ((x, y, a), (vx, vy, w)) in zip(hulls, pv)]
            assert placed[0].distance(placed[1]) > 0.0
    assert checked > 100  # the test saw many pairs called apart


def test_a_moving_vehicle_near_an_obstacle_triangle_is_near():
    hull = np.array([[2.0, 1.0], [-2.0, 1.0], [-2.0, -1.0], [2.0, -1.0]])[::-1].copy()
    hull = pk.convex_hull(hull)
    triangle = np.array([[[2.3, -5.0], [2.5, 5.0], [2.3, 5.0]]])
    circles = np.array([[2.37, 1.67, 6.7]])
    rows = np.array([0], dtype=np.int64)
    for speed, expected in ((0.0, False), (25.0, False), (40.0, True)):  # a 0.3 m gap: 25 m/s closes 0.26 m in 10 ms
        state = _state([((0.0, 0.0, 0.0), (speed, 0.0, 0.0))])
        assert pk.near_contact(state, rows, np.array([math.hypot(2, 1)]), hull[None], np.array([4]), hull[None],
                               np.array([4]), triangle, circles, 0.01, NEAR_MARGIN, np.zeros(1, dtype=np.int64),
                               np.full(1, -1, dtype=np.int64)) is expected


def test_the_fine_step_ends_soon_after_the_pair_separates(monkeypatch):
    """The paper scene at an impact step of 1 ms and a tire step of 5 ms. After the impact the two
    cars slide apart slowly (about 1 m/s) while v2 spins fast: the fine step goes on only until
    their outlines are farther apart than one 5 ms step of the fastest approach the bound allows
    (about 9 cm, some 0.1 s), then the run goes on at 5 ms. The bounding circles of the cars kept
    1 ms steps until about 0.95 s."""
    from recon.simulation.engine import world as engine

    steps = []
    original = engine.World.step

    def step(self, dt):  # type: ignore[no-untyped-def]
        steps.append((self.t, dt))
        original(self, dt)

    monkeypatch.setattr(engine.World, "step", step)
    result = recon.simulate(recon.load_scene(PAPER), dt_impact=1e-3, dt=5e-3)
    impact = result.impacts[0]
    last_fine = max(t + dt for t, dt in steps if dt < 0.9e-3 * 1.5 and t >= impact.t_end)
    assert last_fine - impact.t_end < 0.15
    assert all(dt == pytest.approx(5e-3) or t + dt == pytest.approx(round((t + dt) / 0.01) * 0.01)
               for t, dt in steps if t > last_fine + 1e-9)  # coarse from then on (or landing on the grid)
