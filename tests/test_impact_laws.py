"""Conservation laws, symmetry and convergence of the impact models on whole runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from scenes import head_on, paper_dict, paper_scene, variant


def _state_arrays(result: recon.Result, scene: recon.Scene):
    """Per vehicle: mass, inertia, and trajectory array (t, x, y, heading_deg, vx, vy, yaw_deg_s)."""
    out = []
    for v in scene.vehicles:
        out.append((v.mass, v.yaw_inertia, np.array(result.vehicles[v.id].trajectory)))
    return out


def _momenta(result: recon.Result, scene: recon.Scene):
    """Linear momentum (n, 2), angular momentum about the origin (n,), kinetic energy (n,)."""
    p = 0.0
    l = 0.0
    ke = 0.0
    for m, j, tr in _state_arrays(result, scene):
        x, y, vx, vy, w = tr[:, 1], tr[:, 2], tr[:, 4], tr[:, 5], np.radians(tr[:, 6])
        p = p + m * np.column_stack((vx, vy))
        l = l + m * (x * vy - y * vx) + j * w
        ke = ke + 0.5 * m * (vx**2 + vy**2) + 0.5 * j * w**2
    return p, l, ke


@pytest.mark.parametrize("model", ["incremental", "rigid"])
def test_momentum_conserved_and_energy_never_increases(model):
    scene = paper_scene(model=model, dt=0.002)
    result = recon.simulate(scene, stop_after_impact=True)
    assert result.impacts, "the paper scene must produce an impact"
    p, l, ke = _momenta(result, scene)
    p_scale = np.abs(p[0]).max()
    assert np.abs(p - p[0]).max() <= 1e-9 * p_scale
    # angular momentum about a fixed point; scale by the largest term so rounding is relative
    l_scale = max(abs(l[0]), p_scale * 5.0)
    assert np.abs(l - l[0]).max() <= 1e-9 * l_scale
    assert np.all(np.diff(ke) <= 1e-9 * ke[0]), "kinetic energy rose in some step"
    assert ke[-1] < ke[0]
    impact = result.impacts[0]
    assert impact.energy_dissipated == pytest.approx(ke[0] - ke[-1], rel=1e-9)


def test_crushed_areas_in_inverse_ratio_of_stiffness():
    """Eq. (9): with k1 = 3 k2 vehicle 1 (the stiffer) crushes a third of vehicle 2's area."""
    data = paper_dict(tires=False)
    scene = variant(data, vehicles={"v1": {"stiffness": 3 * 350e3}}, dt=0.002)
    impact = recon.simulate(scene).impacts[0]
    ratio = impact.crushed_area["v1"] / impact.crushed_area["v2"]
    assert ratio == pytest.approx(1.0 / 3.0, rel=0.05)


def test_equal_stiffness_equal_crush():
    impact = recon.simulate(paper_scene(dt=0.002)).impacts[0]
    assert impact.crushed_area["v1"] == pytest.approx(impact.crushed_area["v2"], rel=0.01)


def test_collinear_head_on_matches_closed_form():
    """Full-width collinear impact of linear-plastic bodies (no rotation, no sliding).

    With total crush depth x, F = K w x and m* x'' = -K w x, m* = m1 m2 / (m1 + m2): the
    approach stops at x_max = v sqrt(m* / (K w)) after t = (pi / 2) sqrt(m* / (K w)), when the
    impact ends with a common velocity and all the relative kinetic energy dissipated.
    """
    m1, m2, v1, v2, k1, k2, w = 1000.0, 1500.0, 12.0, 8.0, 350e3, 700e3, 1.5
    scene = head_on(mass_a=m1, mass_b=m2, speed_a=v1, speed_b=v2, k_a=k1, k_b=k2, width_a=w, dt=2e-4)
    result = recon.simulate(scene, stop_after_impact=True)  # (the bodies then drift together at the fine step)
    impact = result.impacts[0]
    m_red = m1 * m2 / (m1 + m2)
    big_k = k1 * k2 / (k1 + k2)
    omega = math.sqrt(big_k * w / m_red)
    v_rel = v1 + v2
    x_max = v_rel / omega
    total_crush = impact.crushed_area["a"] + impact.crushed_area["b"]
    assert total_crush / w == pytest.approx(x_max, rel=0.02)
    assert impact.t_end - impact.t_start == pytest.approx(math.pi / 2 / omega, rel=0.02)
    assert impact.energy_dissipated == pytest.approx(0.5 * m_red * v_rel**2, rel=0.02)
    common = (m1 * v1 - m2 * v2) / (m1 + m2)
    assert impact.post["a"]["vx"] == pytest.approx(common, abs=0.02 * v_rel)
    assert impact.post["b"]["vx"] == pytest.approx(common, abs=0.02 * v_rel)
    # the crush divides as k2 : k1 (Eq. 9)
    assert impact.crushed_area["a"] / impact.crushed_area["b"] == pytest.approx(k2 / k1, rel=0.02)
    assert abs(impact.post["a"]["yaw_rate_deg_s"]) < 1e-6


def _mirror(data: dict) -> dict:
    """The scene mirrored in the y axis (x -> -x): headings h -> 180 - h, yaw rates negated."""
    import copy

    data = copy.deepcopy(data)
    for v in data["vehicles"]:
        if "position" in v:
            v["position"] = [-v["position"][0], v["position"][1]]
        if "heading_deg" in v:
            v["heading_deg"] = 180.0 - v["heading_deg"]
    p = data.get("placement")
    if p:  # the mirror of a right-side, right-corner impact is a left-side, left-corner one
        p["corner"] = p["corner"].replace("right", "LEFT").replace("left", "right").replace("LEFT", "left")
        p["side"] = {"right": "left", "left": "right"}.get(p["side"], p["side"])
        p["angle_deg"] = -p["angle_deg"]
    return data


@pytest.mark.parametrize("model", ["incremental", "rigid"])
def test_mirrored_scene_gives_mirrored_result(model):
    data = paper_dict(tires=False)
    data["impact"].update(model=model, dt=0.002)
    a = recon.simulate(variant(data))
    b = recon.simulate(variant(_mirror(data)))
    ia, ib = a.impacts[0], b.impacts[0]
    for vid in ("v1", "v2"):
        pa, pb = ia.post[vid], ib.post[vid]
        assert pb["vx"] == pytest.approx(-pa["vx"], rel=1e-3, abs=1e-3)
        assert pb["vy"] == pytest.approx(pa["vy"], rel=1e-3, abs=1e-3)
        assert pb["yaw_rate_deg_s"] == pytest.approx(-pa["yaw_rate_deg_s"], rel=1e-3, abs=1e-3)
        assert ib.crushed_area[vid] == pytest.approx(ia.crushed_area[vid], rel=1e-3, abs=1e-9)
    assert ib.steps == ia.steps


def test_listing_order_does_not_change_the_result():
    data = paper_dict(tires=False)
    data["impact"]["dt"] = 0.002
    a = recon.simulate(variant(data)).to_dict()
    data["vehicles"].reverse()
    b = recon.simulate(variant(data)).to_dict()
    a["scene"] = b["scene"] = None
    assert a == b


def test_swapping_the_roles_of_the_vehicles_gives_the_same_physics():
    """Renaming the vehicles so that the model's 'first' body changes leaves the physics alone."""
    data = paper_dict(tires=False)
    data["impact"]["dt"] = 0.002
    a = recon.simulate(variant(data)).impacts[0]
    renamed = {"v1": "z1", "v2": "a2"}  # sorted order of the ids flips
    for v in data["vehicles"]:
        v["id"] = renamed[v["id"]]
    data["placement"]["striking"], data["placement"]["struck"] = "z1", "a2"
    b = recon.simulate(variant(data)).impacts[0]
    for old, new in renamed.items():
        for key in ("vx", "vy", "yaw_rate_deg_s"):
            assert b.post[new][key] == pytest.approx(a.post[old][key], rel=2e-3, abs=2e-3)
        assert b.crushed_area[new] == pytest.approx(a.crushed_area[old], rel=2e-3)


def test_post_impact_velocities_converge_with_time_step():
    """dt = 2, 1, 0.5 ms: successive changes shrink and the last one is small."""
    posts = []
    for dt in (0.002, 0.001, 0.0005):
        impact = recon.simulate(paper_scene(dt=dt)).impacts[0]
        posts.append(np.array([impact.post[v][k] for v in ("v1", "v2") for k in ("vx", "vy", "yaw_rate_deg_s")]))
    d1 = np.abs(posts[1] - posts[0])
    d2 = np.abs(posts[2] - posts[1])
    scale = np.abs(posts[2]) + 1.0
    assert np.all(d2 <= d1 + 1e-3 * scale), (d1, d2)
    assert np.all(d2 <= 0.02 * scale), d2


def test_same_scene_same_numbers():
    a = recon.simulate(paper_scene(dt=0.002)).to_json()
    b = recon.simulate(paper_scene(dt=0.002)).to_json()
    assert a == b


def test_max_duration_guard_is_reported():
    impact = recon.simulate(paper_scene(dt=0.002, max_duration=0.02)).impacts[0]
    assert impact.ended_by == "max_duration"
    assert impact.t_end - impact.t_start == pytest.approx(0.02, abs=0.002 + 1e-9)


def test_pymunk_engine_matches_the_pure_reference_integrator():
    """The glue adds no physics: pymunk's bookkeeping equals the pure-function integrator."""
    from recon.impact import IncrementalImpact, Participant
    from recon.simulation.impact.reference import solve_impact

    scene = paper_scene(dt=0.002)
    impact = recon.simulate(scene).impacts[0]
    a, b = (Participant(v.id, v.mass, v.yaw_inertia, v.stiffness, np.array(v.position), v.heading,
                        np.array(v.velocity), v.yaw_rate, np.array(v.outline))
            for v in sorted(scene.vehicles, key=lambda v: v.id))
    a2, b2, steps = solve_impact(IncrementalImpact(mu=0.5), a, b, 0.002)
    assert steps == impact.steps
    for p, vid in ((a2, "v1"), (b2, "v2")):
        assert p.velocity[0] == pytest.approx(impact.post[vid]["vx"], rel=1e-9, abs=1e-9)
        assert p.velocity[1] == pytest.approx(impact.post[vid]["vy"], rel=1e-9, abs=1e-9)
        assert math.degrees(p.yaw_rate) == pytest.approx(impact.post[vid]["yaw_rate_deg_s"], rel=1e-9, abs=1e-9)


def test_vehicles_that_start_apart_travel_until_they_touch():
    gap, va, vb = 1.0, 10.0, 6.0
    result = recon.simulate(head_on(gap=gap, speed_a=va, speed_b=vb, dt=1e-3), stop_after_impact=True)
    impact = result.impacts[0]
    # contact at t = gap / closing speed, to within one step
    assert impact.t_start == pytest.approx(gap / (va + vb), abs=1e-3 + 1e-12)
    row = result.vehicles["a"].trajectory[1]
    assert row[4] == pytest.approx(va)  # constant velocity on the approach


def test_rigid_impact_point_and_plane_can_be_set_in_the_scene():
    """A frictionless impulse through v2's CG along its side normal leaves v2 without spin.

    The rigid impulse acts at the instant of first contact (t = 0 here), when v2's CG is at the origin.
    The scene's point and plane are that first impulse's: the contact that goes on after it (here
    v1's corner, still closing 5 ms later, in the same record) acts where the bodies touch.
    """
    data = paper_dict(tires=False)
    data["impact"].update(model="rigid", mu=0.0, impact_point=[0.0, 0.0], impact_plane_deg=90.0)
    result = recon.simulate(variant(data))
    impact = result.impacts[0]
    assert impact.impact_point_path[0][1:] == pytest.approx([0.0, 0.0], abs=1e-12)
    # the trajectory's row at the impact's first end: right after the first impulse
    row = next(r for r in result.vehicles["v2"].trajectory if abs(r[0] - impact.t_separation) < 1e-12)
    assert row[6] == pytest.approx(0.0, abs=1e-9)
    assert impact.impulse[1] == pytest.approx(0.0, abs=1e-9)  # every impulse normal to v2's side, along x


def test_rigid_impulse_acts_at_first_contact_whatever_the_time_step():
    """The classical impulse is instantaneous: the engine's step must not change it."""
    posts, points = [], []
    for dt in (0.005, 0.001):
        impact = recon.simulate(paper_scene(model="rigid", dt=dt), stop_after_impact=True).impacts[0]
        posts.append([impact.post[v][k] for v in ("v1", "v2") for k in ("vx", "vy", "yaw_rate_deg_s")])
        points.append(impact.impact_point_path[0][1:])
    assert np.allclose(posts[0], posts[1], rtol=1e-3, atol=1e-3)
    assert points[0] == pytest.approx([0.75, 1.0], abs=1e-4)  # v1's corner on v2's side, a = 1 m
