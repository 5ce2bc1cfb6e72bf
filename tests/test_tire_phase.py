"""The compiled tire phase computes what the Python seam computes, to the last bit.

The Python seam -- a tire model from another package, in its vehicle's ``velocity_func`` through
:func:`recon.simulation.vehicle.model.wheel_forces` -- is how recon stepped every vehicle before the phase was
compiled. A built-in model wrapped in a plain object goes that way, so comparing the two runs of a
scene compares the kernels with the reference arithmetic on everything a run exercises.
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from pathlib import Path

import numpy as np
import pymunk
import pytest

import recon
from recon.scene.model import FrictionZone as Zone, Road
from recon.simulation import loop
from recon.simulation.engine.tires import TireDrive, TirePhase, compiled_tire
from recon.simulation.road import RoadFriction
from recon.simulation.vehicle import kernels as vk
from recon.simulation.vehicle.model import WheelSet, wheel_forces
from recon.tires import TIRE_MODELS, get_tire_model
from tests.scenes import car_scene, combination_scene

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = sorted((ROOT / "scenes").glob("*.toml"))
MODELS = ("coulomb", "linear", "fiala", "dugoff", "magic_formula")


class Seam:
    """A tire model from 'another package': the same forces, through the Python seam."""

    def __init__(self, model) -> None:  # type: ignore[no-untyped-def]
        self.model = model
        self.name = model.name
        self.calls = 0

    def force(self, slip_angle, slip_ratio, normal_load, mu):  # type: ignore[no-untyped-def]
        self.calls += 1
        return self.model.force(slip_angle, slip_ratio, normal_load, mu)


def _seam_run(monkeypatch, scene, **kw):  # type: ignore[no-untyped-def]
    """``simulate`` with every vehicle's tire model wrapped, so every drive is a velocity_func."""
    made = []
    original = loop.tire_models_of

    def wrapped(scene, override):  # type: ignore[no-untyped-def]
        out = {vid: Seam(model) for vid, model in original(scene, override).items()}
        made.extend(out.values())
        return out

    with monkeypatch.context() as m:
        m.setattr(loop, "tire_models_of", wrapped)
        result = recon.simulate(scene, **kw)
    return result, made


def _max_relative_difference(a, b) -> float:  # type: ignore[no-untyped-def]
    worst = 0.0
    assert a.vehicles.keys() == b.vehicles.keys()
    for vid in a.vehicles:
        ta, tb = np.asarray(a.vehicles[vid].trajectory), np.asarray(b.vehicles[vid].trajectory)
        assert ta.shape == tb.shape, f"{vid}: {ta.shape} samples against {tb.shape}"
        worst = max(worst, float(np.max(np.abs(ta - tb) / np.maximum(np.abs(tb), 1.0))))
    return worst


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_every_bundled_scene_runs_the_same_compiled_and_through_the_python_seam(monkeypatch, path):
    scene = recon.load_scene(path)
    compiled = recon.simulate(scene)
    seam, models = _seam_run(monkeypatch, scene)
    if any(v.chassis is not None for v in scene.vehicles):
        assert models and sum(m.calls for m in models) > 0  # the seam really ran
    assert _max_relative_difference(compiled, seam) <= 1e-9
    posts = [[p[k] for p in i.post.values() for k in ("vx", "vy", "yaw_rate_deg_s")] for i in compiled.impacts]
    expected = [[p[k] for p in i.post.values() for k in ("vx", "vy", "yaw_rate_deg_s")] for i in seam.impacts]
    assert len(posts) == len(expected)
    for got, want in zip(posts, expected):
        assert got == pytest.approx(want, rel=1e-9, abs=1e-12)


def _everything_scene(model: str):  # type: ignore[no-untyped-def]
    """A car over a friction zone, with load transfer, a braked wheel, a locked one, driver
    inputs that steer and brake, and absolute stiffnesses: every branch of the wheel forces."""
    params = {"linear": {"cornering_stiffness": 60000.0}, "fiala": {"longitudinal_stiffness": 90000.0},
              "dugoff": {"cornering_coefficient": 12.0}, "magic_formula": {"B": 8.0, "C": 1.7, "E": 0.9}}
    return car_scene(speed=18.0, duration=6.0, tire_model=model, tire_params=params.get(model, {}),
                     wheels={"front_right": 0.3, "rear_right": "locked"} if model != "coulomb" else "unlocked",
                     cg_height=0.55, roll_share_front=0.6, cg_to_front_axle=1.2, yaw_rate_deg_s=20.0,
                     inputs=[[0.0, 0.0, 0.0], [0.6, 6.0, 0.0], [1.5, -4.0, 0.4], [3.0, 0.0, 0.9]],
                     zones=[{"polygon": [[10.0, -8.0], [40.0, -8.0], [45.0, 20.0], [8.0, 12.0]], "mu": 0.35,
                             "name": "gravel"}])


@pytest.mark.parametrize("model", MODELS)
def test_every_built_in_model_with_zones_load_transfer_and_brakes_runs_the_same_both_ways(monkeypatch, model):
    scene = _everything_scene(model)
    compiled = recon.simulate(scene)
    seam, models = _seam_run(monkeypatch, scene)
    assert sum(m.calls for m in models) > 100
    assert _max_relative_difference(compiled, seam) <= 1e-9
    # and the run really exercised the zone and the inputs: it went somewhere else than straight on
    end = compiled.vehicles["car"].final
    assert abs(end["y"]) > 0.5


def _everything_combination(model: str):  # type: ignore[no-untyped-def]
    """A tractor and its semitrailer on many axles (dual tires, a three-axle group, the kingpin load
    on the tractor), both with the general load transfer, over a friction zone, with braked and
    locked wheels, driver inputs that steer and brake, and absolute stiffnesses."""
    params = {"linear": {"cornering_stiffness": 4e5}, "fiala": {"longitudinal_stiffness": 9e5},
              "dugoff": {"cornering_coefficient": 12.0}, "magic_formula": {"B": 8.0, "C": 1.7, "E": 0.9}}
    braked = {"axle1_left": 0.3, "axle2_right": "locked"} if model != "coulomb" else "unlocked"
    return combination_scene(
        tractor={"speed": 16.0, "tire_model": model, "tire_params": params.get(model, {}), "wheels": braked,
                 "cg_height": 1.1, "yaw_rate_deg_s": 5.0,
                 "inputs": [[0.0, 0.0, 0.0], [0.6, 5.0, 0.0], [1.5, -3.0, 0.3], [3.0, 0.0, 0.7]]},
        trailer={"tire_model": model, "tire_params": params.get(model, {}), "cg_height": 1.8,
                 "wheels": {"axle3": 0.4} if model != "coulomb" else "unlocked"},
        simulation={"duration": 5.0},
        road={"zones": [{"polygon": [[10.0, -8.0], [40.0, -8.0], [45.0, 20.0], [8.0, 12.0]], "mu": 0.35,
                         "name": "gravel"}]})


@pytest.mark.parametrize("model", MODELS)
def test_a_combination_on_many_axles_runs_the_same_both_ways(monkeypatch, model):
    """Many axles, dual tires, the kingpin's load and the general load transfer: the compiled
    phase gives the Python reference's numbers to the last bit here too."""
    scene = _everything_combination(model)
    compiled = recon.simulate(scene)
    seam, models = _seam_run(monkeypatch, scene)
    assert sum(m.calls for m in models) > 100
    assert _max_relative_difference(compiled, seam) == 0.0  # to the last bit
    for a, b in zip(compiled.hitches, seam.hitches):  # the couplings' forces too
        assert a["samples"] == b["samples"]
    assert abs(compiled.hitches[0]["samples"][-1][1]) > 0.5  # it turned: the articulation opened


def test_a_foreign_tire_model_still_drives_its_vehicle_through_the_seam():
    """A model that gives no force at all, on a car sliding 30 deg off its heading: only the rolling
    resistance (the vehicle model's, not the tire model's) acts, along the body's x axis, so the
    sideways velocity and the heading stay; a built-in model takes the sideways velocity away."""

    class Frictionless:
        name = "frictionless"

        def force(self, slip_angle, slip_ratio, normal_load, mu):  # type: ignore[no-untyped-def]
            return recon.tires.TireForce(0.0, 0.0)

    v = (10.0 * math.cos(math.radians(30.0)), 10.0 * math.sin(math.radians(30.0)))
    scene = car_scene(velocity=v, duration=3.0, simulation={"stop_at_rest": False})
    free = recon.simulate(scene, tire_model=Frictionless()).vehicles["car"].final
    gripped = recon.simulate(scene, tire_model="linear").vehicles["car"].final
    assert abs(free["heading_deg"]) < 1e-9 and abs(free["yaw_rate_deg_s"]) < 1e-9
    assert free["vy"] == pytest.approx(v[1], rel=1e-12)
    assert free["vx"] == pytest.approx(v[0] - 0.01 * 9.81 * 3.0, rel=1e-9)
    assert abs(gripped["vy"]) < 0.01  # the cornering forces took the sideways velocity


def test_built_in_models_are_compiled_and_anything_else_is_not():
    for name in MODELS:
        assert compiled_tire(get_tire_model(name)) is not None
    assert compiled_tire(Seam(get_tire_model("linear"))) is None

    class Softer(type(get_tire_model("linear"))):  # a subclass may compute other forces
        def force(self, *a):  # type: ignore[no-untyped-def]
            return super().force(*a)

    assert compiled_tire(Softer()) is None
    assert set(MODELS) <= set(TIRE_MODELS.names())


def test_python_hypot_to_the_last_bit():
    rng = np.random.default_rng(5)
    for scale in (1e-300, 1e-6, 1.0, 40.0, 1e8, 1e300):
        x, y = rng.normal(size=2000) * scale, rng.normal(size=2000) * scale * rng.choice([1.0, 1e-5], size=2000)
        for a, b in zip(x, y):
            assert vk.py_hypot(a, b) == math.hypot(a, b)
    for a, b in ((0.0, 0.0), (-0.0, 3.0), (5e-324, 5e-324), (math.inf, 1.0), (1.0, -math.inf)):
        assert vk.py_hypot(a, b) == math.hypot(a, b)
    assert math.isnan(vk.py_hypot(math.nan, 1.0))


@pytest.mark.parametrize("name", MODELS)
def test_the_compiled_tire_models_give_the_python_models_forces(name):
    rng = random.Random(11)
    model = get_tire_model(name)
    code, params = compiled_tire(model)
    p = np.zeros(4)
    p[:len(params)] = params
    for _ in range(3000):
        alpha = rng.uniform(-1.7, 1.7)
        kappa = rng.choice([0.0, -1.0, 1.0, rng.uniform(-1.2, 1.2)])
        load, mu = rng.choice([0.0, rng.uniform(0.0, 8000.0)]), rng.uniform(0.0, 1.5)
        expected = model.force(alpha, kappa, load, mu)
        got = vk.builtin_tire_force(code, p, alpha, kappa, load, mu)
        assert got == (expected.longitudinal, expected.lateral)


def _random_wheels(rng: random.Random, model: str) -> WheelSet:
    chassis: dict = {"tire_model": model, "steer_deg": rng.uniform(-10, 10),
                     "wheels": {w: rng.choice(["unlocked", "locked", 0.2, 0.7, 1.0])
                                for w in ("front_left", "front_right", "rear_left", "rear_right")}}
    if rng.random() < 0.5:
        chassis["cg_height"] = 0.5
    if rng.random() < 0.5:
        chassis["inputs"] = [[0.0, 0.0, 0.0], [1.0, 5.0, 0.5], [2.0, -3.0, 0.1]]
    scene = car_scene(**chassis)
    spec = scene.vehicle("car")
    wheels = WheelSet.build(spec.chassis, spec.mass, spec.yaw_inertia, 9.81, get_tire_model(model))
    return replace(wheels, drag=rng.choice([0.0, 0.5]), input_steers=rng.random() < 0.8)


@pytest.mark.parametrize("model", MODELS)
def test_one_step_of_the_phase_sets_the_force_and_torque_the_seam_applies(model):
    """Random states, wheels and roads: the batch write of the phase and pymunk's own sums of the
    seam's ``apply_force_at_local_point`` calls agree bit for bit, and so do the velocities after
    the step and the next step's load transfer."""
    rng = random.Random(3)
    road = Road(mu=0.8, zones=(Zone(polygon=((-5.0, -5.0), (5.0, -4.0), (3.0, 6.0), (-4.0, 2.0)), mu=0.3),))
    friction = RoadFriction(road)
    for _ in range(150):
        wheels = _random_wheels(rng, model)
        state = (rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-4, 4), rng.uniform(-25, 25),
                 rng.uniform(-25, 25), rng.choice([0.0, rng.uniform(-3, 3)]))
        if rng.random() < 0.1:
            state = (*state[:3], rng.uniform(-0.01, 0.01), 0.0, 0.0)  # nearly still: the no-reversal limit
        accel = (rng.uniform(-8, 8), rng.uniform(-8, 8))
        t, dt = rng.uniform(0.0, 2.5), rng.choice([0.001, 0.005, 0.02])
        ends = []
        for compiled in (True, False):
            space = pymunk.Space()
            clock = pymunk_clock = recon.simulation.engine.tires.Clock()
            pymunk_clock.t = t
            phase = TirePhase(space, friction, clock) if compiled else None
            body = pymunk.Body(1500.0, 2500.0)
            body.position, body.angle = state[:2], state[2]
            body.velocity, body.angular_velocity = state[3:5], state[5]
            drive = TireDrive(wheels, clock, friction, phase)
            drive.attach(body)
            space.add(body)
            if phase is not None:
                phase.bind()
            drive.accel = accel
            if phase is not None:
                phase.apply(dt)
            space.step(dt)
            ends.append((tuple(body.position), body.angle, tuple(body.velocity), body.angular_velocity, drive.accel))
        assert ends[0] == ends[1]


def test_the_forces_match_the_reference_wheel_forces_function():
    """:func:`recon.simulation.vehicle.kernels.vehicle_wheel_forces` against :func:`recon.simulation.vehicle.model.wheel_forces`."""
    rng = random.Random(8)
    road = Road(mu=0.9, zones=(Zone(polygon=((0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)), mu=0.2),))
    friction = RoadFriction(road)
    phase = TirePhase(pymunk.Space(), friction, recon.simulation.engine.tires.Clock())
    for _ in range(300):
        model = rng.choice(MODELS)
        wheels = _random_wheels(rng, model)
        drive = TireDrive(wheels, phase.clock, friction, phase)
        drive.attach(pymunk.Body(1500.0, 2500.0))
        slot = drive.slot
        angle, x, y = rng.uniform(-4, 4), rng.uniform(-3, 9), rng.uniform(-3, 9)
        vx, vy, w = rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-2, 2)
        t, dt, ax, ay = rng.uniform(-0.5, 3.0), 0.005, rng.uniform(-9, 9), rng.uniform(-9, 9)
        out = np.zeros((4, 2))
        vk.vehicle_wheel_forces(phase.vehicles[slot], phase.wheels[slot], phase.inputs, phase.zones, phase.zone_xy,
                                phase.road_mu, angle, x, y, vx, vy, w, t, dt, ax, ay, out)
        expected = wheel_forces(wheels, angle, (vx, vy), w, (x, y), t, dt, friction, (ax, ay))
        assert [tuple(row) for row in out.tolist()] == expected
