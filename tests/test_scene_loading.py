"""Loading valid scenes: the paper's case, defaults, outlines and ``[placement]`` geometry."""

from __future__ import annotations

import copy
import hashlib
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import Point as ShapelyPoint, Polygon

from recon.scene import (
    ImpactSettings,
    Placement,
    Scene,
    SimulationSettings,
    VehicleSpec,
    load_scene,
    rectangle_outline,
    scene_from_dict,
)
from recon.scene import placement as geo

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenes" / "paper_table1.toml"

#: Geometric tolerance [m]: a few ulps of the 1e0..1e1 m coordinates after one rotation.
TOL = 1e-9


def _car(vehicle_id: str, **changes: object) -> dict[str, object]:
    """A plain 4.0 m x 1.8 m car as a scene-file table."""
    car: dict[str, object] = {
        "id": vehicle_id,
        "mass": 1200,
        "yaw_inertia": 1800,
        "length": 4.0,
        "width": 1.8,
        "stiffness": 350e3,
        "position": [0.0, 0.0],
        "heading_deg": 0.0,
        "speed": 10.0,
    }
    car.update(changes)
    return car


def _world(vehicle: VehicleSpec) -> Polygon:
    """The vehicle's outline in the global frame."""
    return Polygon(geo.to_world(vehicle.outline, vehicle.position, vehicle.heading_deg))


def _placed_scene(corner: str, side: str, offset: float, angle_deg: float, **struck: object) -> Scene:
    """Car ``s`` (striking, 4.6 x 1.9 m) placed against car ``t`` (struck, 4.0 x 1.8 m)."""
    striking = _car("s", length=4.6, width=1.9)
    del striking["position"], striking["heading_deg"]
    data = {
        "scene": {"name": "placed"},
        "vehicles": [_car("t", **struck), striking],
        "placement": {
            "striking": "s",
            "corner": corner,
            "struck": "t",
            "side": side,
            "offset": offset,
            "angle_deg": angle_deg,
        },
    }
    return scene_from_dict(data)


def _assert_contact(scene: Scene) -> None:
    """Striking corner on the struck side point, touching with zero overlap."""
    p = scene.placement
    assert p is not None
    s, t = scene.vehicle(p.striking), scene.vehicle(p.struck)
    corner = geo.to_world([geo.corner_point(s.outline, p.corner)], s.position, s.heading_deg)[0]
    side = geo.to_world([geo.side_point(t.outline, p.side, p.offset)], t.position, t.heading_deg)[0]
    assert corner == pytest.approx(side, abs=TOL)
    a, b = _world(s), _world(t)
    assert a.intersection(b).area <= 1e-9
    assert a.distance(b) <= TOL
    assert b.distance(ShapelyPoint(corner)) <= TOL


# --------------------------------------------------------------------------- the paper's case


@pytest.fixture(scope="module")
def paper() -> Scene:
    return load_scene(PAPER)


def test_paper_values_from_table1(paper: Scene) -> None:
    v1, v2 = paper.vehicle("v1"), paper.vehicle("v2")
    assert (v1.mass, v1.yaw_inertia, v1.length, v1.width) == (1949, 4704, 5.3, 2.0)
    assert (v2.mass, v2.yaw_inertia, v2.length, v2.width) == (1189, 2263, 3.9, 1.5)
    assert v1.stiffness == v2.stiffness == 350e3
    assert v1.speed == pytest.approx(9.6) and v2.speed == pytest.approx(9.6)
    assert paper.impact.model == "incremental"
    assert (paper.impact.mu, paper.impact.dt, paper.impact.restitution) == (0.5, 0.005, 0.0)
    assert paper.placement == Placement("v1", "front-right", "v2", "right", 1.0, 120.0)


def test_paper_v2_keeps_its_pose_and_v1_heads_210(paper: Scene) -> None:
    v1, v2 = paper.vehicle("v1"), paper.vehicle("v2")
    assert v2.position == (0.0, 0.0)
    assert v2.heading_deg == 90.0
    assert v1.heading_deg == pytest.approx(210.0, abs=1e-12)


def test_paper_v1_corner_on_v2_right_side_1m_forward(paper: Scene) -> None:
    v1 = paper.vehicle("v1")
    corner = geo.to_world([(5.3 / 2, -2.0 / 2)], v1.position, v1.heading_deg)[0]
    # v2 heads +y, so its right side is x = +W/2 and 1 m forward of its CG is y = +1.
    assert corner == pytest.approx((0.75, 1.0), abs=TOL)
    _assert_contact(paper)


def test_paper_zero_overlap(paper: Scene) -> None:
    assert _world(paper.vehicle("v1")).intersection(_world(paper.vehicle("v2"))).area == pytest.approx(0.0, abs=1e-12)


def test_speed_is_along_heading(paper: Scene) -> None:
    for v in paper.vehicles:
        heading = math.radians(v.heading_deg)
        assert v.velocity == pytest.approx((9.6 * math.cos(heading), 9.6 * math.sin(heading)), abs=1e-12)
    assert paper.vehicle("v2").velocity == (0.0, 9.6)


def test_path_and_sha256(paper: Scene) -> None:
    assert paper.path == str(PAPER)
    assert paper.sha256 == hashlib.sha256(PAPER.read_bytes()).hexdigest()


def test_path_is_kept_as_given(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    assert load_scene("scenes/paper_table1.toml").path == "scenes/paper_table1.toml"


def test_loading_is_deterministic(paper: Scene) -> None:
    again = load_scene(PAPER)
    assert again == paper
    assert repr(again) == repr(paper)


def test_scene_from_dict_matches_load_and_leaves_input_alone(paper: Scene) -> None:
    data = tomllib.loads(PAPER.read_text(encoding="utf-8"))
    before = copy.deepcopy(data)
    scene = scene_from_dict(data, str(PAPER))
    assert data == before
    assert scene.sha256 == ""
    assert scene.vehicles == paper.vehicles and scene.placement == paper.placement


# --------------------------------------------------------------------------- defaults, outlines


def test_defaults_filled() -> None:
    scene = scene_from_dict({"scene": {"name": "minimal"}, "vehicles": [_car("a")]})
    assert scene.impact == ImpactSettings()
    assert scene.simulation == SimulationSettings(duration=10.0)
    assert scene.description == "" and scene.placement is None
    assert scene.path == "<scene>" and scene.sha256 == ""
    (a,) = scene.vehicles
    assert a.yaw_rate_deg_s == 0.0
    assert a.outline == rectangle_outline(4.0, 1.8)
    assert a.velocity == (10.0, 0.0)
    assert all(isinstance(x, float) for x in (a.mass, a.yaw_inertia, a.length, a.width, a.stiffness))


def test_velocity_given_directly() -> None:
    car = _car("a", heading_deg=45.0, velocity=[3.0, -4.0])
    del car["speed"]
    (a,) = scene_from_dict({"scene": {"name": "v"}, "vehicles": [car]}).vehicles
    assert a.velocity == (3.0, -4.0) and a.heading_deg == 45.0


def test_impact_optional_keys() -> None:
    impact = {"model": "rigid", "impact_point": [1, 2], "impact_plane_deg": 30, "interface_points": 2}
    scene = scene_from_dict({"scene": {"name": "i"}, "impact": impact, "vehicles": [_car("a")]})
    assert scene.impact.impact_point == (1.0, 2.0)
    assert scene.impact.impact_plane_deg == 30.0
    assert scene.impact.interface_points == 2


def test_clockwise_outline_is_reversed() -> None:
    cw = [[2.0, -0.9], [-2.0, -0.9], [-2.0, 0.9], [1.5, 0.9], [2.0, 0.4]]
    (a,) = scene_from_dict({"scene": {"name": "cw"}, "vehicles": [_car("a", outline=cw)]}).vehicles
    assert a.outline == tuple(tuple(p) for p in reversed(cw))
    assert geo.signed_area(a.outline) > 0.0
    assert all(isinstance(c, float) for p in a.outline for c in p)


def test_ccw_outline_is_kept_and_closing_point_dropped() -> None:
    ccw = [[2.0, -0.9], [2.0, 0.9], [-2.0, 0.9], [-2.0, -0.9], [2.0, -0.9]]
    (a,) = scene_from_dict({"scene": {"name": "ccw"}, "vehicles": [_car("a", outline=ccw)]}).vehicles
    assert a.outline == ((2.0, -0.9), (2.0, 0.9), (-2.0, 0.9), (-2.0, -0.9))


def test_touching_vehicles_are_allowed() -> None:
    vehicles = [_car("a"), _car("b", position=[4.0, 0.0])]
    scene = scene_from_dict({"scene": {"name": "touch"}, "vehicles": vehicles})
    assert len(scene.vehicles) == 2


# --------------------------------------------------------------------------- placement


def _valid_angle(corner: str, side: str) -> float:
    """The middle of the range of angles that keeps a rectangle's corner cone outside the side.

    From the corner, a rectangle extends through a 90 deg cone starting at ``c0`` (body frame);
    the struck side's outer half-plane spans the 180 deg starting at ``s0`` (struck frame).
    The cone fits for angles in ``[s0 - c0, s0 - c0 + 90]``.
    """
    c0 = {"front-right": 90.0, "front-left": 180.0, "rear-right": 0.0, "rear-left": 270.0}[corner]
    s0 = {"right": 180.0, "left": 0.0, "front": 270.0, "rear": 90.0}[side]
    return (s0 - c0 + 45.0) % 360.0


@pytest.mark.parametrize("side", geo.SIDES)
@pytest.mark.parametrize("corner", list(geo.CORNERS))
def test_every_corner_and_side_places_with_contact(corner: str, side: str) -> None:
    angle = _valid_angle(corner, side)
    scene = _placed_scene(corner, side, 0.3, angle, position=[5.0, -2.0], heading_deg=30.0)
    t, s = scene.vehicle("t"), scene.vehicle("s")
    assert t.position == (5.0, -2.0) and t.heading_deg == 30.0
    assert s.heading_deg == pytest.approx((30.0 + angle) % 360.0)
    assert s.speed == pytest.approx(10.0)
    _assert_contact(scene)


@pytest.mark.parametrize(
    ("side", "expected"),
    [("right", (0.3, -0.9)), ("left", (0.3, 0.9)), ("front", (2.0, 0.3)), ("rear", (-2.0, 0.3))],
)
def test_rectangle_side_points(side: str, expected: tuple[float, float]) -> None:
    assert geo.side_point(rectangle_outline(4.0, 1.8), side, 0.3) == expected


@pytest.mark.parametrize(
    ("corner", "expected"),
    [("front-right", (2.3, -0.95)), ("front-left", (2.3, 0.95)), ("rear-right", (-2.3, -0.95)), ("rear-left", (-2.3, 0.95))],
)
def test_rectangle_corners(corner: str, expected: tuple[float, float]) -> None:
    assert geo.corner_point(rectangle_outline(4.6, 1.9), corner) == expected


CHAMFERED = ((2.0, -0.4), (2.0, 0.4), (1.8, 0.9), (-2.0, 0.9), (-2.0, -0.9), (1.8, -0.9))
"""A 4.0 m x 1.8 m car with chamfered front corners, CCW, body axes [m]."""


def test_custom_outline_corner_and_side() -> None:
    # The front-right corner is the vertex nearest the bounding-box corner (2, -0.9).
    assert geo.corner_point(CHAMFERED, "front-right") == (1.8, -0.9)
    assert geo.corner_point(CHAMFERED, "rear-left") == (-2.0, 0.9)
    assert geo.side_point(CHAMFERED, "front", 0.2) == (2.0, 0.2)
    assert geo.side_point(CHAMFERED, "front", 0.7) == pytest.approx((1.88, 0.7))
    assert geo.side_point(CHAMFERED, "right", 1.9) == pytest.approx((1.9, -0.65))
    assert geo.side_point(CHAMFERED, "rear", -0.3) == (-2.0, -0.3)


def test_custom_outline_placement_touches() -> None:
    # The chamfer's outward normal points 21.8 deg left of forward; at 145 deg the striking
    # body stays on the outer side of the chamfer line (valid range about 112 .. 180 deg).
    outline = [list(p) for p in CHAMFERED]
    striking = _car("s", outline=outline)
    del striking["position"], striking["heading_deg"]
    data = {
        "scene": {"name": "custom"},
        "vehicles": [_car("t", outline=outline, heading_deg=90.0), striking],
        "placement": {"striking": "s", "corner": "front-left", "struck": "t", "side": "front",
                      "offset": 0.7, "angle_deg": 145.0},
    }
    scene = scene_from_dict(data)
    assert geo.corner_point(scene.vehicle("s").outline, "front-left") == (1.8, 0.9)
    _assert_contact(scene)


ROUNDED = tuple((round(2.25 * math.copysign(abs(math.cos(t)) ** 0.3, math.cos(t)), 12),
                 round(0.9 * math.copysign(abs(math.sin(t)) ** 0.3, math.sin(t)), 12))
                for t in [2 * math.pi * k / 48 for k in range(48)])
"""A 4.5 m x 1.8 m superellipse: a car footprint with rounded corners (48 vertices, CCW)."""


@pytest.mark.parametrize("angle_deg", [95.0, 120.0, 150.0, 170.0, 178.0])
def test_a_rounded_corner_touches_with_the_point_that_faces_the_side(angle_deg: float) -> None:
    outline = [list(p) for p in ROUNDED]
    striking = _car("s", outline=outline)
    del striking["position"], striking["heading_deg"]
    data = {
        "scene": {"name": "rounded"},
        "vehicles": [_car("t", heading_deg=90.0), striking],
        "placement": {"striking": "s", "corner": "front-right", "struck": "t", "side": "right",
                      "offset": 0.5, "angle_deg": angle_deg},
    }
    scene = scene_from_dict(data)  # the vertex nearest the bounding-box corner would overlap at 170 and 178
    s, t = scene.vehicle("s"), scene.vehicle("t")
    a, b = _world(s), _world(t)
    assert a.intersection(b).area <= 1e-9 and a.distance(b) <= TOL
    approach = geo.rotate(geo.INWARD["right"], t.heading_deg)
    point = geo.to_world([geo.contact_corner(s.outline, "front-right", s.heading_deg, approach)], s.position,
                         s.heading_deg)[0]
    side = geo.to_world([geo.side_point(t.outline, "right", 0.5)], t.position, t.heading_deg)[0]
    assert point == pytest.approx(side, abs=TOL)
    # no vertex of the striking car's front-right quarter reaches farther into the struck side
    reach = [x * approach[0] + y * approach[1] for x, y in geo.to_world(s.outline, s.position, s.heading_deg)]
    assert max(reach) <= point[0] * approach[0] + point[1] * approach[1] + 1e-9


@pytest.mark.parametrize("striking, offset, angle_deg", [
    # a rectangle drawn with mid-edge vertices: its corner is still the corner
    ([[2.25, -0.9], [2.25, 0.0], [2.25, 0.9], [0.0, 0.9], [-2.25, 0.9], [-2.25, -0.9], [0.0, -0.9]], -0.733, 165.0),
    # a chamfered car into a chamfered front: the side is slanted at the offset
    ([[2.3, -0.6], [2.3, 0.6], [2.0, 0.9], [-2.3, 0.9], [-2.3, -0.9], [2.0, -0.9]], -0.79, 201.97),
])
def test_corner_placement_onto_a_chamfered_front_touches(striking, offset, angle_deg) -> None:
    chamfered = [[2.3, -0.6], [2.3, 0.6], [2.0, 0.9], [-2.3, 0.9], [-2.3, -0.9], [2.0, -0.9]]
    s = _car("s", outline=striking, length=4.5 if len(striking) == 7 else 4.6)
    del s["position"], s["heading_deg"]
    data = {"scene": {"name": "chamfered"}, "vehicles": [_car("t", outline=chamfered, length=4.6, heading_deg=90.0), s],
            "placement": {"striking": "s", "corner": "front-right", "struck": "t", "side": "front",
                          "offset": offset, "angle_deg": angle_deg}}
    scene = scene_from_dict(data)
    a, b = _world(scene.vehicle("s")), _world(scene.vehicle("t"))
    assert a.intersection(b).area <= 1e-9 and a.distance(b) <= TOL


@settings(max_examples=60, deadline=None)
@given(
    corner=st.sampled_from(sorted(geo.CORNERS)),
    side=st.sampled_from(geo.SIDES),
    offset_fraction=st.floats(-0.8, 0.8),
    spread=st.floats(-40.0, 40.0),
    struck_heading=st.floats(-720.0, 720.0),
)
def test_placement_property(corner: str, side: str, offset_fraction: float, spread: float,
                            struck_heading: float) -> None:
    half = 2.0 if side in ("right", "left") else 0.9
    scene = _placed_scene(corner, side, offset_fraction * half, _valid_angle(corner, side) + spread,
                          position=[-3.0, 7.0], heading_deg=struck_heading)
    _assert_contact(scene)
