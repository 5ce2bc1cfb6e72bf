"""Engaged vehicles (issue 22, ``[[engaged]]``): a weld at the end of the first impact's
compression makes the pair move as one body, each vehicle on its own wheels.

The laws, each against a closed form:

* the weld is the common rigid motion of the pair's momenta: linear momentum and the angular
  momentum about any point are kept (:func:`recon.simulation.weld.weld_step`, to rounding), and
  free bodies keep both through the whole run (1e-9) whichever impact model, with the relative
  pose fixed from the weld on;
* engaged, collinear, e = 0: the common velocity is the total momentum over the total mass; they
  do not separate; with locked wheels on a uniform road the common CG then slides v^2 / (2 mu g)
  (both within 1 %);
* the weld adds no crush (it forms at the end of the crush growth, Eq. 10): the impact's crush is
  that of the same impact without [[engaged]], and with restitution there is no rebound;
* the force the weld carries when one car brakes and the other rolls is m_b m_a g (mu - f) / M;
  a release_force below it breaks the weld (the time recorded) and the pair separates.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

import recon
from recon.errors import SceneError
from recon.scene import scene_from_dict
from recon.simulation.weld import common_motion, weld_frame, weld_step

G = 9.81
MU_ROAD = 0.7
M_A, M_B = 1500.0, 1100.0


def _car(vid: str, mass: float, inertia: float, length: float, x: float, speed: float, **more: object) -> dict:
    return {"id": vid, "mass": mass, "yaw_inertia": inertia, "length": length, "width": 1.8, "stiffness": 350e3,
            "position": [x, 0.0], "heading_deg": 0.0, "speed": speed, **more}


def rear_end(*, engaged: dict | None = None, wheels_a: object = "locked", wheels_b: object = "locked",
             tires: bool = True, **impact: object) -> dict:
    """A (1500 kg, 15 m/s) runs square into the rear of B (1100 kg, 3 m/s), touching at t = 0."""
    chassis_a = {"wheelbase": 2.7, "wheels": wheels_a} if tires else {}
    chassis_b = {"wheelbase": 2.5, "wheels": wheels_b} if tires else {}
    doc = {"scene": {"name": "rear_end"}, "impact": {"dt": 0.001, **impact},
           "simulation": {"duration": 8.0}, "road": {"mu": MU_ROAD},
           "vehicles": [_car("a", M_A, 2500.0, 4.5, 0.0, 15.0, **chassis_a),
                        _car("b", M_B, 1700.0, 4.0, 4.25, 3.0, **chassis_b)]}
    if engaged is not None:
        doc["engaged"] = [{"vehicles": ["a", "b"], **engaged}]
    return doc


def oblique(model: str = "incremental", restitution: float = 0.0, engaged: bool = True) -> dict:
    """Free bodies (no wheels): b strikes a's right side at 80 deg, a turning; both keep going."""
    doc = {"scene": {"name": "oblique"}, "impact": {"dt": 0.001, "model": model, "restitution": restitution},
           "simulation": {"duration": 1.2, "stop_at_rest": False},
           "vehicles": [{"id": "a", "mass": 1400.0, "yaw_inertia": 2300.0, "length": 4.4, "width": 1.8,
                         "stiffness": 350e3, "position": [0.0, 0.0], "heading_deg": 0.0, "speed": 3.0,
                         "yaw_rate_deg_s": 20.0},
                        {"id": "b", "mass": 1700.0, "yaw_inertia": 2900.0, "length": 4.4, "width": 1.8,
                         "stiffness": 350e3, "speed": 14.0}],
           "placement": {"striking": "b", "struck": "a", "corner": "front-left", "side": "right", "offset": 0.2,
                         "angle_deg": 80.0}}
    if engaged:
        doc["engaged"] = [{"vehicles": ["b", "a"]}]
    return doc


def _run(doc: dict) -> dict:
    return recon.simulate(scene_from_dict(copy.deepcopy(doc))).to_dict()


def _tracks(result: dict) -> tuple[np.ndarray, np.ndarray]:
    return tuple(np.asarray(result["vehicles"][v]["trajectory"], dtype=float) for v in ("a", "b"))  # type: ignore[return-value]


def _momenta(result: dict, masses: dict, inertias: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per trajectory row: total linear momentum (2), angular momentum about the origin, and their scales."""
    p = l = sp = sl = 0.0
    for vid, rows in ((v, np.asarray(result["vehicles"][v]["trajectory"], dtype=float)) for v in masses):
        m, i = masses[vid], inertias[vid]
        x, y, vx, vy, w = rows[:, 1], rows[:, 2], rows[:, 4], rows[:, 5], np.radians(rows[:, 6])
        p = p + m * np.column_stack((vx, vy))
        l = l + m * (x * vy - y * vx) + i * w
        sp = sp + m * np.hypot(vx, vy)
        sl = sl + m * np.hypot(x, y) * np.hypot(vx, vy) + i * np.abs(w)
    return p, l, sp, sl  # type: ignore[return-value]


# --------------------------------------------------------------------------- the pure weld


def _cross(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    return r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0]


def test_weld_step_is_the_common_rigid_motion_of_the_momenta():
    rng = np.random.default_rng(7)
    for _ in range(50):
        m = rng.uniform(500.0, 4000.0, 2)
        inertia = rng.uniform(300.0, 9000.0, 2)
        r = rng.uniform(-20.0, 20.0, (2, 2))
        h = rng.uniform(-3.0, 3.0, 2)
        frame = weld_frame(m, inertia, r, h)
        # a step later: the poses moved a little off the weld, the velocities anything
        r1 = r + rng.normal(0.0, 1e-3, (2, 2))
        h1 = h + 0.01 + rng.normal(0.0, 1e-4, 2)
        v = rng.uniform(-20.0, 20.0, (2, 2))
        w = rng.uniform(-3.0, 3.0, 2)
        placed, turned, moving, spin, impulses = weld_step(frame, m, inertia, r1, h1, v, w)
        p0 = (m[:, None] * v).sum(axis=0)
        for origin in (np.zeros(2), np.array([35.0, -12.0])):  # angular momentum about any point
            l0 = float((m * _cross(r1 - origin, v)).sum() + (inertia * w).sum())
            l1 = float((m * _cross(placed - origin, moving)).sum() + (inertia * spin).sum())
            assert l1 == pytest.approx(l0, rel=1e-12, abs=1e-9 * float((m * np.hypot(*v.T)).sum()) * 60.0)
        assert (m[:, None] * moving).sum(axis=0) == pytest.approx(p0, rel=1e-12, abs=1e-9)
        assert impulses.sum(axis=0) == pytest.approx([0.0, 0.0], abs=1e-9 * float(np.abs(p0).sum()))
        # one rigid body: one yaw rate, the relative velocity is the rotation of the offset
        assert spin[0] == spin[1]
        d = placed[1] - placed[0]
        assert moving[1] - moving[0] == pytest.approx(spin[0] * np.array([-d[1], d[0]]), abs=1e-9)
        # at the welded pose: the offsets and the relative heading of the weld, the common CG kept
        assert float(np.hypot(*d)) == pytest.approx(float(np.hypot(*(r[1] - r[0]))), rel=1e-12)
        assert turned[1] - turned[0] == pytest.approx(h[1] - h[0], abs=1e-12)
        centre, _, _ = common_motion(m, inertia, r1, v, w)
        assert (m[:, None] * placed).sum(axis=0) / m.sum() == pytest.approx(centre, abs=1e-9)


# --------------------------------------------------------------------------- free bodies


@pytest.mark.parametrize("model,restitution", [("incremental", 0.0), ("incremental", 0.3), ("rigid", 0.0),
                                               ("rigid", 0.3)])
def test_free_engaged_pair_keeps_momentum_through_the_weld_and_moves_as_one(model, restitution):
    doc = oblique(model, restitution)
    scene = scene_from_dict(copy.deepcopy(doc))
    result = recon.simulate(scene).to_dict()
    masses = {v.id: v.mass for v in scene.vehicles}
    inertias = {v.id: v.yaw_inertia for v in scene.vehicles}
    p, l, sp, sl = _momenta(result, masses, inertias)
    assert np.hypot(*(p - p[0]).T).max() / sp[0] < 1e-9
    assert np.abs(l - l[0]).max() / sl[0] < 1e-9
    weld = result["engaged"][0]
    impact = result["impacts"][0]
    assert weld["formed"] and not weld["broken"] and weld["vehicles"] == ["b", "a"]
    assert impact["engaged"] is True and impact["ended_by"] == "engaged" and len(result["impacts"]) == 1
    assert weld["t_formed"] == impact["t_separation"]
    a, b = _tracks(result)
    after = a[:, 0] >= weld["t_formed"] - 1e-12
    assert after.sum() > 50
    gap = np.hypot(a[after, 1] - b[after, 1], a[after, 2] - b[after, 2])
    assert np.ptp(gap) < 1e-9  # one body: the CGs keep their distance ...
    assert np.ptp(b[after, 3] - a[after, 3]) < 1e-9  # ... and their relative heading
    assert a[after, 6] == pytest.approx(b[after, 6], abs=1e-9)  # one yaw rate
    assert abs(a[-1, 6]) > 5.0  # (and the pair does turn)
    # the record's impulse is the whole momentum exchanged, the weld's share included
    post, pre = impact["post"]["b"], impact["pre"]["b"]
    assert impact["impulse"] == pytest.approx([masses["b"] * (post["vx"] - pre["vx"]),
                                               masses["b"] * (post["vy"] - pre["vy"])], rel=1e-9)


def test_without_engaged_the_same_pair_separates():
    """The control: the same impact of two free bodies, not engaged, ends by separation and the
    bodies drift apart (e = 0.3)."""
    result = _run(oblique(restitution=0.3, engaged=False))
    assert result["impacts"][0]["ended_by"] == "separation" and not result["impacts"][0]["engaged"]
    assert result["engaged"] == []
    a, b = _tracks(result)
    gap = np.hypot(a[:, 1] - b[:, 1], a[:, 2] - b[:, 2])
    assert gap[-1] > gap[len(gap) // 2] + 0.5


def test_a_welded_free_pair_keeps_momentum_through_an_impact_with_a_third_vehicle():
    doc = oblique()
    doc["simulation"]["duration"] = 1.6
    doc["vehicles"].append({"id": "c", "mass": 1200.0, "yaw_inertia": 1900.0, "length": 4.2, "width": 1.7,
                            "stiffness": 350e3, "position": [14.0, 6.0], "heading_deg": 180.0, "speed": 12.0})
    scene = scene_from_dict(doc)
    result = recon.simulate(scene).to_dict()
    assert any(set(i["pair"]) & {"a", "b"} and "c" in i["pair"] for i in result["impacts"])  # c strikes the pair
    masses = {v.id: v.mass for v in scene.vehicles}
    inertias = {v.id: v.yaw_inertia for v in scene.vehicles}
    p, l, sp, sl = _momenta(result, masses, inertias)
    assert np.hypot(*(p - p[0]).T).max() / sp[0] < 1e-9
    assert np.abs(l - l[0]).max() / sl[0] < 1e-9
    a, b = _tracks(result)
    after = a[:, 0] >= result["engaged"][0]["t_formed"] - 1e-12
    assert np.ptp(np.hypot(a[after, 1] - b[after, 1], a[after, 2] - b[after, 2])) < 1e-9  # still one body


# --------------------------------------------------------------------------- on the road


def test_engaged_collinear_common_velocity_then_a_locked_slide_of_v2_over_2_mu_g():
    result = _run(rear_end(engaged={}))
    impact, weld = result["impacts"][0], result["engaged"][0]
    assert impact["ended_by"] == "engaged" and weld["formed"] and not weld["broken"]
    common = (M_A * 15.0 + M_B * 3.0) / (M_A + M_B)  # total momentum over total mass
    for vid in ("a", "b"):
        assert impact["post"][vid]["vx"] == pytest.approx(common, rel=0.01)
        assert impact["post"][vid]["vy"] == pytest.approx(0.0, abs=1e-9)
    a, b = _tracks(result)
    after = a[:, 0] >= weld["t_formed"] - 1e-12
    gap = b[after, 1] - a[after, 1]
    assert np.ptp(gap) < 1e-9  # no separation afterwards
    assert result["vehicles"]["a"]["final"]["at_rest"] and result["vehicles"]["b"]["final"]["at_rest"]
    assert result["vehicles"]["a"]["final"]["t"] == result["vehicles"]["b"]["final"]["t"]  # at rest together
    # from the weld on, the common CG slides v^2 / (2 mu g) on its locked wheels
    k = int(np.argmax(after))
    v = (M_A * a[k, 4] + M_B * b[k, 4]) / (M_A + M_B)
    cg = (M_A * a[:, 1] + M_B * b[:, 1]) / (M_A + M_B)
    assert cg[-1] - cg[k] == pytest.approx(v * v / (2.0 * MU_ROAD * G), rel=0.01)
    assert result["warnings"] == []


def test_the_weld_adds_no_crush_and_gives_no_rebound():
    """The weld forms at the end of the crush growth (Eq. 10): the impact crushes as much as the
    same impact without [[engaged]]; with restitution the engaged pair does not rebound (e = 0.3
    would separate them at 0.3 of the closing speed)."""
    for e in (0.0, 0.3):
        loose = _run(rear_end(restitution=e))["impacts"][0]
        held = _run(rear_end(engaged={}, restitution=e))["impacts"][0]
        for vid in ("a", "b"):
            assert held["crushed_area_max"][vid] == pytest.approx(loose["crushed_area_max"][vid], rel=1e-12)
        assert held["post"]["a"]["vx"] == pytest.approx(held["post"]["b"]["vx"], abs=1e-9)
        if e == 0.0:
            assert held["steps"] == loose["steps"]
        else:
            assert loose["post"]["b"]["vx"] - loose["post"]["a"]["vx"] > 0.25 * 12.0  # the loose pair rebounds


def test_the_weld_carries_the_braking_difference_and_breaks_above_release_force():
    """A locked (a) and a rolling (b, rolling resistance f = 0.01) engaged pair: the weld drags b,
    with the force m_b m_a g (mu - f) / M; a release_force below it breaks the weld, and the
    rolling car then runs away from the one that slides."""
    f = 0.01
    load = M_B * M_A * G * (MU_ROAD - f) / (M_A + M_B)
    held = _run(rear_end(engaged={"release_force": 1.2 * load}, wheels_b="unlocked"))
    weld = held["engaged"][0]
    assert not weld["broken"] and weld["t_broken"] is None
    assert weld["peak_force"] == pytest.approx(load, rel=1e-6)
    a, b = _tracks(held)
    after = a[:, 0] >= weld["t_formed"] - 1e-12
    assert np.ptp(b[after, 1] - a[after, 1]) < 1e-9

    broken = _run(rear_end(engaged={"release_force": 0.8 * load}, wheels_b="unlocked"))
    weld = broken["engaged"][0]
    assert weld["formed"] and weld["broken"]
    assert weld["t_formed"] < weld["t_broken"] <= weld["t_formed"] + 0.0050001  # the first step after it formed
    assert weld["broken_force"] == pytest.approx(load, rel=1e-6)
    a, b = _tracks(broken)
    gap = b[:, 1] - a[:, 1]
    welded_gap = gap[np.argmax(a[:, 0] >= weld["t_formed"] - 1e-12)]
    assert gap[-1] > welded_gap + 20.0  # they separate: b rolls on, a slides to rest
    assert broken["vehicles"]["a"]["final"]["at_rest"]


def test_an_engaged_pair_that_never_touches_is_a_warning():
    doc = rear_end(engaged={})
    doc["vehicles"][1]["position"] = [4.25, 10.0]  # b in another lane: they pass each other
    result = _run(doc)
    assert result["engaged"][0]["formed"] is False and result["engaged"][0]["t_formed"] is None
    mine = [w for w in result["warnings"] if w.startswith("engaged pair")]
    assert mine == ["engaged pair a-b never collided within the duration (8 s): no weld formed, they moved as "
                    "two bodies"]


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("engaged,field,words", [
    ([{"vehicles": ["a", "x"]}], "engaged[0].vehicles[1]", "unknown vehicle 'x'"),
    ([{"vehicles": ["a", "a"]}], "engaged[0].vehicles[1]", "'a' is named twice"),
    ([{"vehicles": ["a"]}], "engaged[0].vehicles", "must name 2 vehicles, got 1"),
    ([{"vehicles": ["a", "b", "c"]}], "engaged[0].vehicles", "must name 2 vehicles, got 3"),
    ([{"vehicles": ["a", "b"]}, {"vehicles": ["c", "b"]}], "engaged[1].vehicles[1]",
     "'b' is already engaged in engaged[0]"),
    ([{"vehicles": ["a", "b"], "release_force": 0.0}], "engaged[0].release_force", "must be > 0"),
    ([{"vehicles": ["a", "b"], "release_force": -5.0}], "engaged[0].release_force", "must be > 0"),
    ([{"vehicles": ["a", "wall"]}], "engaged[0].vehicles[1]", "'wall' is an obstacle"),
    ([{"vehicles": ["a", "b"], "force": 3.0}], "engaged[0].force", "unknown key"),
    ({"vehicles": ["a", "b"]}, "engaged", "must be an array of tables [[engaged]]"),
])
def test_bad_engaged_pairs_are_one_clear_error(engaged, field, words):
    doc = rear_end()
    doc["vehicles"].append(_car("c", 1300.0, 2000.0, 4.2, 40.0, 5.0))
    doc["obstacles"] = [{"id": "wall", "kind": "wall", "polygon": [[100, -5], [101, -5], [101, 5], [100, 5]]}]
    doc["engaged"] = engaged
    with pytest.raises(SceneError) as err:
        scene_from_dict(doc, "x.toml")
    assert err.value.field == field
    assert words in err.value.reason
    assert "\n" not in str(err.value)
