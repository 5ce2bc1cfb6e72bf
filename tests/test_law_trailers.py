"""Combinations (a tractor and its semitrailer): the laws a coupled run must keep.

* free flight (no tires) through an impact with a third vehicle: the linear and angular momentum
  of the three bodies stay (1e-9 relative), both impact models; the coupling's impulses on the
  two bodies are equal and opposite, step by step;
* low-speed off-tracking on a steady circle: the trailer axle's path radius is
  sqrt(R_k^2 - L^2) (SAE J695; Sayers, TRR 1052, 1986) within 2 %;
* straight free rolling keeps the articulation at 0, and the coupling force is the closed form
  -c_rr F_kingpin;
* a jackknife (the tractor's drive axle locked in a curve, the trailer rolling) reaches the
  articulation stop and holds it within 0.5 deg;
* the state at t = 0 follows from the tractor's (placement, --set, chains); rest and release.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from recon.errors import SceneError
from recon.impact import get_impact_model
from recon.scene import scene_from_dict
from recon.scene.overrides import apply_overrides
from recon.scene.statics import combination_loads
from recon.simulation.engine.world import World
from tests.scenes import combination_dict, combination_scene

G = 9.81
CAR = {"id": "car", "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3}


def _momenta(scene, result, row: int) -> tuple[np.ndarray, float, float]:  # type: ignore[no-untyped-def]
    """(P, L about the origin, the scale of L: the sum of each body's |m r x v| + |I w|) at a row."""
    p, l, scale = np.zeros(2), 0.0, 0.0
    for v in scene.vehicles:
        _, x, y, _, vx, vy, w = result.vehicles[v.id].trajectory[row]
        p += v.mass * np.array((vx, vy))
        spin = v.mass * (x * vy - y * vx) + v.yaw_inertia * math.radians(w)
        l += spin
        scale += abs(v.mass * (x * vy - y * vx)) + abs(v.yaw_inertia * math.radians(w))
    return p, l, scale


@pytest.mark.parametrize("model", ["incremental", "rigid"])
@pytest.mark.parametrize("struck", ["trailer", "tractor"])
def test_a_free_combination_keeps_its_momentum_through_an_impact(model: str, struck: str):
    """A car strikes the side of the trailer (or of the tractor) of a combination in free flight:
    nothing but the impact and the coupling acts, so P and L of the three bodies are the same at
    the (first) impact's end as at its start.

    (After it, the combination spins on its pin, and pymunk's joint takes its impulse at its two
    anchors, which a step's rotation leaves a fraction of a micrometre apart: L then drifts by
    about 1e-10 of itself per 0.1 s at these spins. The answer to the impact acts at one point.)"""
    car = {**CAR, "position": [-9.0, -5.0] if struck == "trailer" else [3.5, -4.5], "heading_deg": 90.0,
           "speed": 12.0}
    scene = combination_scene(tires=False, others=[car], impact={"model": model},
                              simulation={"duration": 1.0, "stop_at_rest": False})
    result = recon.simulate(scene)
    first = result.impacts[0]
    assert sorted(first.pair) == sorted(["car", struck])
    h = result.hitches[0]
    assert h["peak_articulation_deg"] > 2.0 and h["peak_force"] > 1e4  # the blow moved the coupling
    times = [r[0] for r in result.vehicles["car"].trajectory]
    start = max(k for k, t in enumerate(times) if t <= first.t_start + 1e-12)  # before it
    end = min(k for k, t in enumerate(times) if t >= first.t_end - 1e-12)  # and at its end
    p0, l0, scale = _momenta(scene, result, start)
    p, l, _ = _momenta(scene, result, end)
    assert np.max(np.abs(p - p0)) <= 1e-9 * np.linalg.norm(p0)
    assert abs(l - l0) <= 1e-9 * scale, (l - l0) / scale
    # and the pin holds: the coupling point and the kingpin stay one point (0.1 mm), through the blow
    # and the spin after it (measured: 2e-6 .. 5e-5 m; a wrong pin impulse opens it by centimetres)
    hitch = scene.vehicle("trailer").hitch
    gap = np.linalg.norm(_path(result.vehicles["tractor"].trajectory, hitch.at)
                         - _path(result.vehicles["trailer"].trajectory, hitch.kingpin), axis=1)
    assert gap.max() <= 1e-4, gap.max()


def test_a_blow_that_opens_the_articulation_past_its_stop_is_held_there():
    """In free flight, articulated 14.9 deg against a 15 deg stop, a car strikes the semitrailer's
    right side behind its CG and swings it further round: while the blow lasts the stop holds the
    articulation (a plastic stop: its couple takes the opening rate to zero, no bounce), within
    0.5 deg of it, and the couple, equal and opposite on the two bodies, keeps P and L (1e-9)."""
    hitch = {**combination_dict()["vehicles"][1]["hitch"], "articulation_limit_deg": 15.0, "articulation_deg": 14.9}
    trailer = combination_scene(tires=False, trailer={"hitch": hitch}).vehicle("trailer")
    h = math.radians(trailer.heading_deg)  # the car 4 m behind the trailer's CG, 3.7 m to its right, heading at it
    at = (trailer.position[0] - 4.0 * math.cos(h) + 3.7 * math.sin(h), trailer.position[1] - 4.0 * math.sin(h) - 3.7 * math.cos(h))
    car = {**CAR, "position": list(at), "heading_deg": trailer.heading_deg + 90.0, "speed": 20.0}
    scene = combination_scene(tires=False, trailer={"hitch": hitch}, others=[car],
                              simulation={"duration": 0.3, "stop_at_rest": False, "output_interval": 0.002})
    result = recon.simulate(scene)
    first = result.impacts[0]
    samples = np.array(result.hitches[0]["samples"])
    during = samples[(samples[:, 0] >= first.t_start) & (samples[:, 0] <= first.t_end), 1]
    assert len(during) > 20 and during.max() >= 15.0 - 1e-6  # it reached the stop in the blow
    assert during.min() >= 15.0 - 0.5 and during.max() <= 15.0 + 0.5
    times = [r[0] for r in result.vehicles["car"].trajectory]
    start = max(k for k, t in enumerate(times) if t <= first.t_start + 1e-12)
    end = min(k for k, t in enumerate(times) if t >= first.t_end - 1e-12)
    p0, l0, scale = _momenta(scene, result, start)
    p, l, _ = _momenta(scene, result, end)
    assert np.max(np.abs(p - p0)) <= 1e-9 * np.linalg.norm(p0)
    assert abs(l - l0) <= 1e-9 * scale, (l - l0) / scale


def test_the_coupling_impulses_on_the_two_bodies_are_equal_and_opposite():
    """Step by step through an impact on the tractor (free flight): the trailer's momentum changes
    by the coupling's impulse alone, and the tractor's by minus it plus the impact's (minus the
    car's change)."""
    car = {**CAR, "position": [3.5, -4.5], "heading_deg": 90.0, "speed": 12.0}
    scene = combination_scene(tires=False, others=[car])
    model = get_impact_model("incremental", scene.impact)
    world = World(list(scene.vehicles), model, scene.impact.max_duration, scene.road)
    index = {s.id: k for k, s in enumerate(world.entities)}
    coupling = world.couplings.couplings[0]
    mass = {vid: world.bodies[k].mass for vid, k in index.items()}

    def momentum(vid: str) -> np.ndarray:
        return mass[vid] * np.array(tuple(world.bodies[index[vid]].velocity))

    checked = 0
    for _ in range(400):
        before = {vid: momentum(vid) for vid in index}
        world.step(scene.impact.dt)
        change = {vid: momentum(vid) - before[vid] for vid in index}
        j = np.array(coupling.impulse)
        size = max(np.linalg.norm(j), 1.0)
        assert np.max(np.abs(change["trailer"] - j)) <= 1e-9 * max(size, 30000.0 * 15.0 * 1e-6)
        assert np.max(np.abs(change["tractor"] + change["car"] + j)) <= 1e-9 * max(size, 1e3)
        checked += np.linalg.norm(j) > 100.0
        if not world.active and world.finished and checked:
            break
    assert world.finished and checked > 10
    # pymunk's own measure of its pin agrees in size (steps without an impact, the pin alone, after a
    # first one at the new step: pymunk's warm start scales the last step's impulse by the steps' ratio)
    for _ in range(3):
        world.step(0.005)
    assert np.linalg.norm(coupling.impulse) == pytest.approx(coupling.pivot.impulse, rel=1e-6)


@pytest.mark.parametrize("heading", [0.0, 127.0])
def test_straight_free_rolling_keeps_the_articulation_at_zero_and_pulls_c_rr_times_the_kingpin_load(heading: float):
    """Rolling straight at c_rr = 0.01: the whole combination decelerates at c_rr g, the trailer's
    own wheels brake only its axle load, so the tractor holds it back by c_rr F_kingpin: in the
    tractor's axes (x forward) a force -c_rr F_kingpin along x and none across, whatever the heading."""
    scene = combination_scene(tractor={"heading_deg": heading}, simulation={"duration": 4.0, "output_interval": 0.1})
    result = recon.simulate(scene)
    h = result.hitches[0]
    kingpin = combination_loads(scene.vehicles, G)["trailer"].kingpin
    samples = np.array(h["samples"])
    assert np.all(np.abs(samples[:, 1]) <= 1e-9) and np.all(np.abs(samples[:, 3]) <= 1e-6 * 0.01 * kingpin)
    assert samples[1:, 2] == pytest.approx(-0.01 * kingpin, rel=1e-6)
    direction = np.array((math.cos(math.radians(heading)), math.sin(math.radians(heading))))
    speed = 15.0 - 0.01 * G * 4.0
    for vid in ("tractor", "trailer"):
        final = result.vehicles[vid].final
        assert (final["vx"], final["vy"]) == pytest.approx(tuple(speed * direction), rel=1e-9, abs=1e-9)


def _fit_circle(xy: np.ndarray) -> float:
    """Radius of the least-squares circle through points (Kasa's algebraic fit)."""
    a = np.column_stack((2.0 * xy[:, 0], 2.0 * xy[:, 1], np.ones(len(xy))))
    c, *_ = np.linalg.lstsq(a, (xy ** 2).sum(axis=1), rcond=None)
    return math.sqrt(c[2] + c[0] ** 2 + c[1] ** 2)


def _path(trajectory: list, point: tuple[float, float]) -> np.ndarray:
    t = np.asarray(trajectory)
    h = np.radians(t[:, 3])
    return np.column_stack((t[:, 1] + np.cos(h) * point[0] - np.sin(h) * point[1],
                            t[:, 2] + np.sin(h) * point[0] + np.cos(h) * point[1]))


def test_low_speed_off_tracking_on_a_steady_circle():
    """At 3 m/s with the steer held at 20 deg the kingpin runs a circle of radius R_k; the trailer's
    axle, L behind the kingpin, rolls without side slip, so its path's centre lies on the axle line
    and its radius is sqrt(R_k^2 - L^2) (the steady-state off-tracking of SAE J695 and of the
    Western Highway Institute formula; Sayers, TRR 1052, 1986)."""
    axle = -2.51
    scene = combination_scene(tractor={"speed": 3.0, "steer_deg": 20.0, "rolling_resistance": 0.0},
                              trailer={"rolling_resistance": 0.0, "axles": [{"x": axle, "track": 2.04, "dual": True}]},
                              simulation={"duration": 40.0, "output_interval": 0.05})
    result = recon.simulate(scene)
    tractor, trailer = result.vehicles["tractor"].trajectory, result.vehicles["trailer"].trajectory
    steady = slice(len(tractor) // 2, None)  # the second half: over a lap after the start
    r_k = _fit_circle(_path(tractor, scene.vehicle("trailer").hitch.at)[steady])
    r_axle = _fit_circle(_path(trailer, (axle, 0.0))[steady])
    length = scene.vehicle("trailer").hitch.kingpin[0] - axle
    assert r_k > length * 1.2 and abs(result.hitches[0]["samples"][-1][1]) > 30.0  # a tight turn
    assert r_axle == pytest.approx(math.sqrt(r_k ** 2 - length ** 2), rel=0.02)


@pytest.mark.parametrize("model", ["linear", "fiala"])
def test_a_jackknife_reaches_the_stop_and_holds_it(model: str):
    """The tractor's drive axle locked in a slight curve at 20 m/s on a wet road, the tridem
    rolling: the tractor's rear loses its side grip and the trailer pushes it round until the
    articulation stop holds them; from then on the articulation stays within 0.5 deg of it."""
    limit = 60.0
    scene = combination_scene(tractor={"speed": 20.0, "steer_deg": 3.0, "wheels": {"axle2": "locked"},
                                       "tire_model": model},
                              trailer={"tire_model": model,
                                       "hitch": {**combination_dict()["vehicles"][1]["hitch"],
                                                 "articulation_limit_deg": limit}},
                              road={"mu": 0.5}, simulation={"duration": 20.0, "output_interval": 0.02})
    result = recon.simulate(scene)
    samples = np.array(result.hitches[0]["samples"])
    at_stop = np.nonzero(np.abs(samples[:, 1]) >= limit - 0.5)[0]
    assert len(at_stop) and samples[at_stop[0], 0] < 3.0
    after = np.abs(samples[at_stop[0]:, 1])
    assert after.min() >= limit - 0.5 and after.max() <= limit + 0.5
    assert result.vehicles["tractor"].final["at_rest"]


def test_a_combination_comes_to_rest_as_one():
    scene = combination_scene(tractor={"wheels": "locked"}, road={"mu": 0.7})
    result = recon.simulate(scene)
    a, b = result.vehicles["tractor"].final, result.vehicles["trailer"].final
    assert a["at_rest"] and b["at_rest"] and a["t"] == b["t"] < 10.0
    # locked tractor wheels carry the kingpin load too; the trailer rolls: the combination slides
    # to rest at mu times the tractor's share of the weight
    loads = combination_loads(scene.vehicles, G)
    share = sum(loads["tractor"].axles) / (40000.0 * G)
    decel = 0.7 * G * share + 0.01 * G * (1.0 - share)
    assert a["x"] == pytest.approx(15.0 ** 2 / (2.0 * decel), rel=0.01)


def test_a_combination_in_a_turn_is_latched_at_rest_in_one_step():
    """Braking to rest in a tight turn with a coarse rest threshold (1 m/s): the trailer's CG, on the
    inner path, is slow enough a while before the tractor's. A combination is latched as one, so no
    sample has one body standing while the other still moves (the pin would drag the latched one)."""
    scene = combination_scene(tractor={"speed": 4.0, "steer_deg": 25.0, "wheels": 0.1}, trailer={"wheels": 0.1},
                              simulation={"duration": 20.0, "rest_speed": 1.0, "rest_yaw_rate_deg_s": 10.0})
    result = recon.simulate(scene)
    still = {vid: [r[4] == 0.0 and r[5] == 0.0 and r[6] == 0.0 for r in result.vehicles[vid].trajectory]
             for vid in ("tractor", "trailer")}
    assert any(still["tractor"]) and still["tractor"] == still["trailer"]
    assert abs(result.hitches[0]["samples"][-1][1]) > 20.0  # it stopped articulated


def test_the_combination_follows_its_tractor_at_t_0():
    """Articulated 30 deg at t = 0 with a yaw rate: the kingpin sits on the fifth wheel, the trailer's
    heading is 30 deg right of the tractor's, and the two move as one rigid body."""
    scene = combination_scene(tractor={"heading_deg": 40.0, "yaw_rate_deg_s": 10.0},
                              trailer={"hitch": {**combination_dict()["vehicles"][1]["hitch"], "articulation_deg": 30.0}})
    a, b = scene.vehicle("tractor"), scene.vehicle("trailer")
    assert b.heading_deg == pytest.approx(10.0) and b.yaw_rate_deg_s == 10.0

    def world(v, p):  # type: ignore[no-untyped-def]
        h = math.radians(v.heading_deg)
        return np.array((v.position[0] + math.cos(h) * p[0] - math.sin(h) * p[1],
                         v.position[1] + math.sin(h) * p[0] + math.cos(h) * p[1]))

    pin = world(a, b.hitch.at)
    assert np.allclose(world(b, b.hitch.kingpin), pin, atol=1e-12)
    w = math.radians(10.0)
    for v in (a, b):  # the velocity of each body at the pin is the same
        r = pin - np.array(v.position)
        assert np.allclose(np.array(v.velocity) + w * np.array((-r[1], r[0])),
                           np.array(a.velocity) + w * np.array((-(pin - a.position)[1], (pin - a.position)[0])),
                           atol=1e-12)


def test_a_setting_on_the_tractor_moves_the_whole_combination():
    data = combination_dict()
    changed = scene_from_dict(apply_overrides(data, {"vehicles.tractor.speed": 20.0,
                                                     "vehicles.tractor.heading_deg": 90.0}, "x.toml"))
    b = changed.vehicle("trailer")
    assert b.velocity == pytest.approx((0.0, 20.0), abs=1e-12) and b.heading_deg == 90.0
    assert b.position == pytest.approx((0.0, -2.1 - 5.21), abs=1e-12)


def test_placement_places_the_combination_by_its_tractor():
    struck = {**CAR, "position": [20.0, 0.0], "heading_deg": 90.0, "speed": 0.0}
    data = combination_dict(others=[struck])
    for v in data["vehicles"][:1]:
        v.pop("position"), v.pop("heading_deg")
    data["placement"] = {"striking": "tractor", "corner": "front-left", "struck": "car", "side": "right",
                         "offset": 0.0, "angle_deg": 90.0}
    scene = scene_from_dict(data)
    a, b = scene.vehicle("tractor"), scene.vehicle("trailer")
    assert b.heading_deg == a.heading_deg
    h = math.radians(a.heading_deg)
    assert b.position[0] == pytest.approx(a.position[0] - math.cos(h) * (2.1 + 5.21), abs=1e-9)
    data["placement"]["striking"] = "trailer"
    with pytest.raises(SceneError, match="make 'tractor' the striking vehicle"):
        scene_from_dict(data)


def test_a_chain_of_two_trailers_rolls_straight_and_each_carries_what_it_tows():
    """A truck, a dolly-less second semitrailer on the first (a B-double): poses follow link by
    link, straight rolling keeps both articulations at 0, and the couplings pull in proportion."""
    second = {**combination_dict()["vehicles"][1], "id": "trailer2",
              "hitch": {"to": "trailer", "at": [-5.5, 0.0], "kingpin": [5.21, 0.0]}}
    scene = combination_scene(others=[second], simulation={"duration": 2.0})
    assert scene.vehicle("trailer2").position[0] == pytest.approx(-2.1 - 5.21 - 5.5 - 5.21, abs=1e-12)
    result = recon.simulate(scene)
    assert len(result.hitches) == 2
    for h in result.hitches:
        assert all(s[1] == 0.0 for s in h["samples"])
    loads = combination_loads(scene.vehicles, G)
    first, back = (h["samples"][-1][2] for h in sorted(result.hitches, key=lambda h: h["towed"]))
    # each coupling holds back c_rr times the weight that rests on it from behind (the kingpin loads)
    assert back == pytest.approx(-0.01 * loads["trailer2"].kingpin, rel=1e-6)
    assert first == pytest.approx(-0.01 * loads["trailer"].kingpin, rel=1e-6)


def test_a_coupling_with_a_release_force_breaks_in_a_hard_blow():
    car = {**CAR, "position": [-9.0, -5.0], "heading_deg": 90.0, "speed": 15.0}
    hitch = {**combination_dict()["vehicles"][1]["hitch"], "release_force": 30e3}
    scene = combination_scene(tires=False, trailer={"hitch": hitch}, others=[car],
                              simulation={"duration": 1.0, "stop_at_rest": False})
    result = recon.simulate(scene)
    h = result.hitches[0]
    impact = result.impacts[0]
    assert h["broke"] and impact.t_start <= h["t_break"] <= impact.t_end + 0.01
    assert h["peak_force"] <= 30e3 * (1.0 + 1e-9)
    after = [s for s in h["samples"] if s[0] > h["t_break"]]
    assert after and all(s[2] == 0.0 and s[3] == 0.0 for s in after)
    # free bodies after the break: the tractor keeps the velocity it had then
    rows = [r for r in result.vehicles["tractor"].trajectory if r[0] > h["t_break"] + 0.01]
    assert rows[0][4:6] == pytest.approx(rows[-1][4:6], abs=1e-9)
    unbreakable = recon.simulate(combination_scene(tires=False, others=[car],
                                                   simulation={"duration": 1.0, "stop_at_rest": False}))
    assert not unbreakable.hitches[0]["broke"] and unbreakable.hitches[0]["peak_force"] > 30e3


@pytest.mark.parametrize("change, field, words", [
    ({"hitch": {"to": "tracter", "at": [-2.1, 0.0], "kingpin": [5.21, 0.0]}}, "vehicles[1].hitch.to", "tractor"),
    ({"hitch": {"to": "trailer", "at": [-2.1, 0.0], "kingpin": [5.21, 0.0]}}, "vehicles[1].hitch.to", "itself"),
    ({"hitch": {"to": "tractor", "at": [-2.1, 0.0], "kingpin": [7.5, 0.0]}}, "vehicles[1].hitch.kingpin",
     "inside the vehicle's outline"),
    ({"hitch": {"to": "tractor", "at": [-2.1, 0.0], "kingpin": [5.21, 0.0], "articulation_deg": 90.0,
                "articulation_limit_deg": 80.0}}, "vehicles[1].hitch.articulation_deg", "stop"),
    ({"position": [0.0, 0.0]}, "vehicles[1].position", "follows from the hitch"),
    ({"speed": 3.0}, "vehicles[1].speed", "follows from the hitch"),
    ({"axles": [{"x": 5.0, "track": 2.0}]}, "vehicles[1].axles", "supports"),
    ({"axles": [{"x": -9.0, "track": 2.0}]}, "vehicles[1].axles[0].x", "outside"),
])
def test_bad_hitches_get_one_line(change: dict, field: str, words: str):
    with pytest.raises(SceneError) as err:
        combination_scene(trailer=change)
    assert err.value.field == field, str(err.value)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_an_unknown_of_a_towed_vehicles_speed_is_refused_before_a_trial_runs():
    data = combination_dict()
    data["unknowns"] = {"vehicles.trailer.speed": [10.0, 20.0]}
    with pytest.raises(SceneError) as err:
        scene_from_dict(data)
    assert err.value.field == "unknowns.vehicles.trailer.speed"
    assert "make it vehicles.tractor.speed" in str(err.value) and "\n" not in str(err.value)
    data["unknowns"] = {"vehicles.tractor.speed": [10.0, 20.0]}
    assert scene_from_dict(data).unknowns[0].name == "vehicles.tractor.speed"


def test_a_cycle_of_hitches_gets_one_line():
    data = combination_dict()
    data["vehicles"][0].update(hitch={"to": "trailer", "at": [-5.0, 0.0], "kingpin": [2.0, 0.0]})
    for key in ("position", "heading_deg", "speed"):
        data["vehicles"][0].pop(key)
    with pytest.raises(SceneError, match="cycle") as err:
        scene_from_dict(data)
    assert "\n" not in str(err.value)


def test_a_combination_has_no_pre_impact_phase_yet():
    data = combination_dict(others=[{**CAR, "position": [4.65, 0.0], "heading_deg": 0.0, "speed": 0.0}])
    data["vehicles"][0]["pre_impact"] = {"duration": 1.0}
    with pytest.raises(SceneError, match="combination") as err:
        scene_from_dict(data)
    assert err.value.field == "vehicles[0].pre_impact"


def test_recon_run_prints_each_coupling():
    """A user reads the coupling's peak articulation against its stop, its largest force and
    whether it held, one line per coupling."""
    from recon.cli.run import summary_lines

    hitch = {**combination_dict()["vehicles"][1]["hitch"], "release_force": 30e3}
    car = {**CAR, "position": [-9.0, -5.0], "heading_deg": 90.0, "speed": 15.0}
    data = recon.simulate(combination_scene(tires=False, trailer={"hitch": hitch}, others=[car],
                                            simulation={"duration": 0.5, "stop_at_rest": False})).to_dict()
    (line,) = [s for s in summary_lines(data) if s.startswith("coupling ")]
    h = data["hitches"][0]
    assert line.startswith("coupling tractor-trailer: articulation peak ")
    assert f"(stop {h['articulation_limit_deg']:.0f} deg)" in line and f"{h['peak_force'] / 1e3:.1f} kN" in line
    assert f"broke at t = {h['t_break']:.3f} s (release_force 30.0 kN)" in line
