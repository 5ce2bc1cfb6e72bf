"""CRASH3 stiffness and restitution in the incremental model: closed forms, laws and limits.

The closed forms come from the derivations in :mod:`recon.simulation.impact.crash3` (the force law and the
residual crush of a barrier test) and :mod:`recon.simulation.impact.restitution` (Poisson's unloading).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from recon.geometry.crush_profile import depths_along
from recon.scene import scene_from_dict
from recon.scene.model import FaceStiffness
from recon.simulation.impact import crash3, crush
from scenes import head_on, paper_dict, paper_scene


def _ke(impact: recon.result.record.ImpactResult, masses: dict, inertias: dict, which: str) -> float:
    state = getattr(impact, which)
    return sum(0.5 * masses[v] * (s["vx"] ** 2 + s["vy"] ** 2) + 0.5 * inertias[v] * math.radians(s["yaw_rate_deg_s"]) ** 2
               for v, s in state.items())


# ------------------------------------------------------------------------ the pure functions


def test_interface_force_is_common_and_reduces_to_eq_6_without_a():
    f1, f2 = FaceStiffness(0.0, 350e3), FaceStiffness(0.0, 700e3)
    assert crash3.interface_force(0.3, 1.2, f1, f2) == pytest.approx(350e3 * 700e3 / 1050e3 * 0.3, rel=1e-12)
    s1, s2 = crash3.crush_shares(0.3, 1.2, f1, f2)
    assert s1 / s2 == pytest.approx(2.0, rel=1e-12)  # Eq. (9): k2 : k1
    g1, g2 = FaceStiffness(62400.0, 230000.0), FaceStiffness(24600.0, 460000.0)
    for area in (0.0, 0.01, 0.2, 0.8):
        force = crash3.interface_force(area, 1.1, g1, g2)
        s1, s2 = crash3.crush_shares(area, 1.1, g1, g2)
        assert s1 + s2 == pytest.approx(area, abs=1e-15)
        for f, s in ((g1, s1), (g2, s2)):  # each structure that crushes carries F = A w + B S
            if s > 0.0:
                assert force == pytest.approx(f.A * 1.1 + f.B * s, rel=1e-12)
            else:
                assert force <= f.A * 1.1 + 1e-9


def test_the_weaker_structure_crushes_alone_below_the_other_threshold():
    weak, strong = FaceStiffness(20e3, 300e3), FaceStiffness(80e3, 300e3)
    s1, s2 = crash3.crush_shares(0.05, 1.0, weak, strong)  # (80e3 - 20e3) / 300e3 = 0.2 m^2 to go alone
    assert (s1, s2) == (pytest.approx(0.05), 0.0)
    assert crash3.interface_force(0.0, 1.0, weak, strong) == pytest.approx(20e3)  # from the first millimetre


def test_residual_depth_reproduces_crash3_energy_and_its_threshold():
    a, b = 62400.0, 230000.0
    for d in (0.15, 0.3, 0.6):
        c = crash3.residual_depth(d, a, b)
        work = a * d + b * d * d / 2.0  # per metre of width, loading from the first millimetre
        assert work == pytest.approx(a * c + b * c * c / 2.0 + crash3.threshold_energy(a, b), rel=1e-12)
        assert 0.0 < c < d
    threshold = a / b * (math.sqrt(2.0) - 1.0)
    assert crash3.residual_depth(threshold * 0.999, a, b) == 0.0
    assert crash3.residual_depth(threshold * 1.01, a, b) > 0.0
    assert crash3.residual_depth(0.4, 0.0, b) == 0.4  # the paper's spring: no rebound


def test_face_of_a_point_is_the_nearest_side_of_the_box():
    box = np.array([[2.5, -0.9], [2.5, 0.9], [-2.0, 0.9], [-2.0, -0.9]])
    assert [crash3.face_of(np.array(p), box) for p in ((2.3, 0.0), (-1.9, 0.5), (0.0, 0.8), (1.0, -0.85))] == \
        ["front", "rear", "left", "right"]


# ------------------------------------------------------------------------ restitution


@pytest.mark.parametrize("e", [0.1, 0.3, 0.6])
def test_collinear_separation_speed_is_e_times_the_closing_speed(e):
    """Poisson's unloading in a collinear central impact: the unloading's normal impulse is e times the
    compression's, so the separation speed is e times the closing speed (Newton's e), and the relative
    kinetic energy falls by exactly the factor 1 - e^2."""
    m1, m2, v1, v2 = 1000.0, 1500.0, 12.0, 8.0
    scene = head_on(mass_a=m1, mass_b=m2, speed_a=v1, speed_b=v2, k_a=350e3, k_b=700e3, dt=2e-4, restitution=e)
    impact = recon.simulate(scene, stop_after_impact=True).impacts[0]
    closing = v1 + v2
    separation = impact.post["b"]["vx"] - impact.post["a"]["vx"]
    assert separation == pytest.approx(e * closing, rel=0.01)
    m_red = m1 * m2 / (m1 + m2)
    assert impact.energy_dissipated == pytest.approx((1.0 - e * e) * 0.5 * m_red * closing ** 2, rel=0.01)
    assert impact.post["a"]["vy"] == pytest.approx(0.0, abs=1e-9)  # collinear stays collinear


def test_restitution_with_crash3_stiffness_gives_the_same_closed_form():
    data = {"scene": {"name": "x"}, "impact": {"dt": 2e-4, "restitution": 0.2},
            "vehicles": [{**v, "stiffness": {"A": 5e4, "B": 3e5}} for v in _head_on_vehicles()]}
    impact = recon.simulate(scene_from_dict(data), stop_after_impact=True).impacts[0]
    assert impact.post["b"]["vx"] - impact.post["a"]["vx"] == pytest.approx(0.2 * 20.0, rel=0.01)


def _head_on_vehicles() -> list[dict]:
    return [{"id": "a", "mass": 1000.0, "yaw_inertia": 1500.0, "length": 4.0, "width": 1.5,
             "position": [-2.0, 0.0], "heading_deg": 0.0, "speed": 10.0},
            {"id": "b", "mass": 1000.0, "yaw_inertia": 1500.0, "length": 4.0, "width": 1.9,
             "position": [2.0, 0.0], "heading_deg": 180.0, "speed": 10.0}]


@pytest.mark.parametrize("e", [0.2, 0.5, 1.0])
@pytest.mark.parametrize("crash3_table", [False, True])
def test_restitution_never_creates_energy_in_an_oblique_impact(e, crash3_table):
    """The paper's oblique scene with friction and rotation: the pair never leaves with more kinetic
    energy than it had, however large e (the unloading gives back at most e^2 of the compression's work)."""
    data = paper_dict(tires=False)
    data["impact"].update(dt=0.002, restitution=e)
    if crash3_table:
        for v in data["vehicles"]:
            v["stiffness"] = {"A": 4e4, "B": 350e3}
    scene = scene_from_dict(data)
    result = recon.simulate(scene, stop_after_impact=True)
    impact = result.impacts[0]
    masses = {v.id: v.mass for v in scene.vehicles}
    inertias = {v.id: v.yaw_inertia for v in scene.vehicles}
    pre, post = _ke(impact, masses, inertias, "pre"), _ke(impact, masses, inertias, "post")
    assert post < pre
    plastic = recon.simulate(scene.with_impact(restitution=0.0), stop_after_impact=True).impacts[0]
    assert math.hypot(*impact.impulse) > math.hypot(*plastic.impulse)  # the rebound adds impulse


def test_restitution_zero_and_a_number_take_the_papers_path(monkeypatch):
    """restitution = 0 and a plain k never touch the CRASH3 or unloading code: the paper's method runs
    as before (its numbers are checked bit for bit against the paper's findings elsewhere)."""
    from recon.simulation.impact import incremental, restitution

    def forbidden(*args, **kwargs):
        raise AssertionError("the paper's path called the extension")

    for name in ("interface_force", "crush_shares", "face_of"):
        monkeypatch.setattr(crash3, name, forbidden)
    for name in ("unloading_impulse", "normal_work"):
        monkeypatch.setattr(restitution, name, forbidden)
    result = recon.simulate(paper_scene(dt=0.002), stop_after_impact=True)
    impact = result.impacts[0]
    assert impact.crushed_area == impact.crushed_area_max  # no spring-back
    assert incremental.IncrementalImpact.from_settings(paper_scene().impact).restitution == 0.0


@pytest.mark.snapshot
def test_paper_scene_numbers_are_those_of_commit_50360c9():
    """Bit for bit: scenes/paper_table1.toml (a plain k, restitution 0) against the float-hex numbers
    recorded from the code before CRASH3 and restitution were added (commit 50360c9, the impact
    phase alone). Regenerate on purpose only when the paper's method itself is meant to change."""
    from scenes import PAPER

    impact = recon.simulate(recon.load_scene(str(PAPER)), stop_after_impact=True).impacts[0]
    recorded = {
        "v1": {"vx": "-0x1.46be8b358bbcdp+2", "vy": "-0x1.432ea6914eca2p+1", "yaw_rate_deg_s": "-0x1.ff9e726052442p+5"},
        "v2": {"vx": "-0x1.48412e6d41bfap+2", "vy": "0x1.7707819c6fb6ep+2", "yaw_rate_deg_s": "-0x1.16ee95598eb15p+7"},
    }
    assert impact.steps == 25
    assert {v: {k: float(x).hex() for k, x in d.items()} for v, d in impact.post.items()} == recorded
    assert {v: float(x).hex() for v, x in impact.crushed_area.items()} == \
        {"v1": "0x1.6030a4400ff00p-2", "v2": "0x1.5cfdfc50d8950p-2"}
    assert [float(x).hex() for x in impact.impulse] == ["-0x1.869ead24ae899p+12", "-0x1.150751b032d29p+12"]


# ------------------------------------------------------------------------ CRASH3 in a barrier test


def _barrier(a: float, b: float, e: float, speed: float = 13.4, mass: float = 1500.0, width: float = 1.7):
    length = 4.4
    data = {
        "scene": {"name": "barrier"},
        "impact": {"dt": 2e-4, "restitution": e, "mu": 0.0},
        "vehicles": [{"id": "car", "mass": mass, "yaw_inertia": 2500.0, "length": length, "width": width,
                      "stiffness": {"A": a, "B": b}, "position": [-length / 2, 0.0], "heading_deg": 0.0,
                      "speed": speed}],
        "obstacles": [{"id": "wall", "kind": "barrier", "polygon": [[0.0, -3.0], [1.0, -3.0], [1.0, 3.0], [0.0, 3.0]]}],
    }
    scene = scene_from_dict(data)
    result = recon.simulate(scene, stop_after_impact=True)
    car = result.vehicles["car"]
    original = np.asarray(car.outline_history[0][1])
    stations = np.linspace(-0.6 * width / 2, 0.6 * width / 2, 7)
    depth = depths_along(original, np.asarray(car.outline_final), "front", stations)
    return result.impacts[0], depth


@pytest.mark.parametrize(("a", "b"), [(62400.0, 230000.0), (30000.0, 500000.0)])
def test_barrier_residual_crush_is_crash3s_barrier_line(a, b):
    """A full-width rigid-barrier test: the residual crush is C = (v - b0) / b1 with b1 = sqrt(B w / m),
    b0 = A sqrt(w / (m B)) -- the line from which CRASH3's A and B are measured (Eq. 3 of crash3)."""
    impact, depth = _barrier(a, b, 0.0)
    expected = crash3.barrier_residual_crush(1500.0, 13.4, 1.7, a, b)
    assert np.allclose(depth, expected, rtol=0.02), (depth, expected)
    dynamic = (-a + math.sqrt(a * a + 2.0 * b * 0.5 * 1500.0 * 13.4 ** 2 / 1.7)) / b  # w (A D + B D^2/2) = m v^2/2
    assert impact.crushed_area_max["car"] == pytest.approx(1.7 * dynamic, rel=0.02)
    assert impact.crushed_area["car"] == pytest.approx(1.7 * expected, rel=0.02)


def test_barrier_rebound_of_the_restitution_when_it_is_the_larger():
    """With A = 0 the structure's only spring-back is the unloading's: the surfaces part by
    e^2 m v^2 / F_max while it pushes (a linear spring released from F_max with impulse e m v)."""
    e, b, m, v, w = 0.5, 3e5, 1500.0, 13.4, 1.7
    impact, depth = _barrier(0.0, b, e)
    dynamic = v * math.sqrt(m / (b * w))
    rebound = e * e * m * v * v / (w * b * dynamic)
    assert np.allclose(depth, dynamic - rebound, rtol=0.02), (depth, dynamic - rebound)
    assert impact.post["car"]["vx"] == pytest.approx(-e * v, rel=0.01)


# ------------------------------------------------------------------------ faces and the report


def test_the_crushed_face_sets_the_coefficients():
    """v1's front strikes v2's right side: v2's side coefficients act, not its front's or rear's."""
    base = paper_dict(tires=False)
    base["impact"]["dt"] = 0.002

    def crush_of_v2(stiffness: dict) -> float:
        data = {**base, "vehicles": [dict(v) for v in base["vehicles"]]}
        for v in data["vehicles"]:
            if v["id"] == "v2":
                v["stiffness"] = stiffness
        return recon.simulate(scene_from_dict(data), stop_after_impact=True).impacts[0].crushed_area_max["v2"]

    soft_side = crush_of_v2({"front": 2e6, "rear": 2e6, "side": 350e3})
    soft_front = crush_of_v2({"front": 350e3, "rear": 350e3, "side": 2e6})
    uniform = crush_of_v2(350e3)
    assert soft_side == pytest.approx(uniform, rel=0.02)
    assert soft_front < 0.5 * uniform
    right_only = crush_of_v2({"front": 2e6, "rear": 2e6, "left": 2e6, "right": 350e3})
    assert right_only == pytest.approx(uniform, rel=0.02)


def test_pdof_of_each_vehicle_in_the_impact_record():
    impact = recon.simulate(head_on(dt=5e-4), stop_after_impact=True).impacts[0]
    assert impact.pdof_deg == {"a": pytest.approx(0.0, abs=1e-6), "b": pytest.approx(0.0, abs=1e-6)}
    scene = paper_scene(dt=0.002)
    impact = recon.simulate(scene, stop_after_impact=True).impacts[0]
    from recon.result.crash_metrics import pdof_deg

    v2 = scene.vehicle("v2")
    assert impact.pdof_deg["v2"] == pytest.approx(pdof_deg(*impact.impulse, v2.heading), abs=1e-9)  # v2 does not turn before
    assert 0.0 < impact.pdof_deg["v2"] < 180.0  # struck in its right side


def test_the_unloading_gives_back_e_times_every_plastic_normal_impulse(monkeypatch):
    """Poisson over the whole impact: a moving impact point can start a new approach after the first
    one has stopped (RICSAC test 4 does), and its plastic impulse counts into P_c too. The spring's
    release is e times the sum of every plastic normal impulse of the impact."""
    from recon.simulation.impact import incremental

    states, plastic = [], []
    start, unload = incremental.IncrementalImpact.start, incremental.IncrementalImpact._restitution

    def recording_start(self, a, b):
        states.append(start(self, a, b))
        return states[-1]

    def recording_restitution(self, state, g_t, g_n, w_tt, w_tn, w_nn, j_t, j_n, *args):
        plastic.append(j_n)  # every step with overlap: its plastic normal impulse (crush.contact_impulse)
        return unload(self, state, g_t, g_n, w_tt, w_tn, w_nn, j_t, j_n, *args)

    monkeypatch.setattr(incremental.IncrementalImpact, "start", recording_start)
    monkeypatch.setattr(incremental.IncrementalImpact, "_restitution", recording_restitution)
    from scenes import ROOT

    scene = recon.load_scene(str(ROOT / "scenes" / "ricsac" / "ricsac04.toml")).with_impact(dt=0.0005, restitution=0.1)
    recon.simulate(scene, stop_after_impact=True)
    state = max(states, key=lambda s: s.compression_impulse)
    assert state.phase == "done"
    assert state.release == pytest.approx(0.1 * sum(plastic), rel=1e-9)


def test_the_energy_guard_stops_an_unloading_that_would_give_back_more_than_e2_of_the_work():
    """Poisson's impulse can create energy when the release point is more compliant than the
    compression was (Stronge); the unloading then gives back exactly e^2 W_c and stops."""
    from recon.simulation.impact.incremental import IncrementalImpact, IncrementalState

    model = IncrementalImpact(mu=0.0, restitution=0.5)
    state = IncrementalState(phase="unloading", compression_impulse=1000.0, compression_work=100.0,
                             peak_force=1e5)
    w_nn = 1.0 / 200.0  # a 200 kg effective mass: releasing 500 N s would give back 625 J
    g_n = 0.0
    for _ in range(200):
        j, _ = model._spring(state, 0.0, g_n, 1.0, 0.0, w_nn, 1e-3)
        g_n -= w_nn * j
        if state.phase == "done":
            break
    assert state.phase == "done"
    assert state.unloading_work == pytest.approx(0.25 * 100.0, rel=1e-6)  # e^2 W_c
    assert 0.5 * g_n * g_n / w_nn == pytest.approx(0.25 * 100.0, rel=1e-3)  # the energy given back, from the motion
