"""The pre-impact phase on the compiled tire phase solves what the pure path solves (issue 25).

The shooting's lone runs of a vehicle with a built-in tire model go through one compiled call
(:func:`recon.simulation.vehicle.kernels.lone_run`: the compiled tire phase's forces and pymunk's
body update repeated); any other model through a pymunk body and the Python seam
(:func:`recon.simulation.vehicle.model.wheel_forces`). A built-in model wrapped in a plain
object goes the second way, so solving the same phase both ways compares the kernel with pymunk
and the reference arithmetic: the start states agree within 1e-9 m (to the last bit, in fact).
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import recon
from recon.scene import scene_from_dict
from recon.simulation import pre_impact as P
from recon.simulation.engine.solo import LoneVehicle
from recon.simulation.loop import tire_models_of
from recon.simulation.vehicle.model import WheelSet

ROOT = Path(__file__).resolve().parents[1]
MODELS = ("coulomb", "linear", "fiala", "dugoff", "magic_formula")
#: every bundled scene with a pre-impact phase
BUNDLED = [p for p in sorted((ROOT / "scenes").glob("*.toml"))
           if any(v.pre_impact is not None for v in recon.load_scene(p).vehicles)]


class Seam:
    """A built-in model as a model from another package: the same forces, through the Python seam."""

    def __init__(self, model) -> None:  # type: ignore[no-untyped-def]
        self.model, self.name, self.calls = model, model.name, 0

    def force(self, slip_angle, slip_ratio, normal_load, mu):  # type: ignore[no-untyped-def]
        self.calls += 1
        return self.model.force(slip_angle, slip_ratio, normal_load, mu)


def _plans(scene, model: str | None):  # type: ignore[no-untyped-def]
    """The scene's pre-impact plan with the built-in models, and with them through the seam."""
    tires = tire_models_of(scene, model)
    seam = {vid: Seam(m) for vid, m in tires.items()}
    kw = {"dt": scene.simulation.dt, "interval": scene.simulation.output_interval}
    compiled = P.plan_pre_impact(scene, tires, **kw)
    pure = P.plan_pre_impact(scene, seam, **kw)
    assert sum(m.calls for m in seam.values()) > 1000  # the pure path really ran
    return compiled, pure


def _assert_same(compiled, pure) -> None:  # type: ignore[no-untyped-def]
    assert compiled is not None and pure is not None
    assert compiled.times == pure.times and compiled.t_start == pure.t_start
    for vid, start in compiled.starts.items():
        other = pure.starts[vid]
        assert math.hypot(start[0] - other[0], start[1] - other[1]) <= 1e-9, vid
        assert np.max(np.abs(np.subtract(start, other))) <= 1e-9, vid
    for vid, plan in compiled.vehicles.items():
        other = pure.vehicles[vid]
        assert math.hypot(plan.reached[0] - other.reached[0], plan.reached[1] - other.reached[1]) <= 1e-9
        assert plan.path_length == pytest.approx(other.path_length, abs=1e-9)
        assert (plan.reaction_distance is None) == (other.reaction_distance is None)
        if plan.reaction_distance is not None:
            assert plan.reaction_distance == pytest.approx(other.reaction_distance, abs=1e-9)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_every_bundled_pre_impact_phase_is_solved_alike_compiled_and_pure(path, model):
    scene = recon.load_scene(path)
    compiled, pure = _plans(scene, model)
    _assert_same(compiled, pure)


def test_there_is_a_bundled_scene_with_a_pre_impact_phase():
    assert BUNDLED  # else the test above would check nothing


CAR = {"mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3, "wheelbase": 2.7}


def _case(pre: dict, **car: object) -> dict:
    a = dict(CAR, id="a", speed=12.0, pre_impact=pre, **car)
    b = dict(CAR, id="b", position=[0.0, 0.0], heading_deg=90.0, speed=0.0)
    zones = [{"polygon": [[-30.0, -6.0], [-8.0, -6.0], [-8.0, 6.0], [-30.0, 6.0]], "mu": 0.4, "name": "wet"}]
    return {"scene": {"name": "pre"}, "road": {"mu": 0.8, "zones": zones}, "simulation": {"duration": 0.3},
            "vehicles": [a, b],
            "placement": {"striking": "a", "corner": "front-left", "struck": "b", "side": "left", "offset": 0.9,
                          "angle_deg": -90.0}}


#: responses that reach every branch: brake lag, steering (a yaw rate at the start), driver
#: inputs, a distance (the duration solved for), load transfer, drag, a locked wheel
RESPONSES = {
    "lag_and_steer": ({"duration": 2.0, "reaction_time": 0.8, "brake_lag": 0.3, "braking": 0.7, "steer_deg": 3.0},
                      {"cg_height": 0.55}),
    "inputs": ({"duration": 2.0, "inputs": [[-1.5, 0.0, 0.0], [-1.0, 2.0, 0.6], [-0.4, -1.0, 0.9]]},
               {"cg_height": 0.5, "roll_share_front": 0.6}),
    "distance": ({"distance": 30.0, "reaction_time": 1.0, "deceleration_g": 0.6}, {}),
    "steered_start": ({"duration": 1.5, "reaction_time": 0.5, "braking": 0.5}, {"steer_deg": 2.0}),
}


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("name", sorted(RESPONSES))
def test_every_response_over_a_friction_zone_is_solved_alike_compiled_and_pure(name, model):
    pre, car = RESPONSES[name]
    scene = scene_from_dict(copy.deepcopy(_case(pre, **car)))
    compiled, pure = _plans(scene, model)
    _assert_same(compiled, pure)


@pytest.mark.parametrize("model", MODELS)
def test_one_lone_run_is_the_pymunk_run_to_the_last_bit(model):
    """A lone run with brakes, steering, load transfer, drag and a zone: every state after every
    step, and the path, are pymunk's with the Python seam's forces, bit for bit."""
    scene = scene_from_dict(copy.deepcopy(_case(RESPONSES["lag_and_steer"][0], cg_height=0.55)))
    v = scene.vehicle("a")
    tire = tire_models_of(scene, model)["a"]
    rows = ((-2.0, 0.0, 0.0), (-1.0, 4.0, 0.0), (-0.5, -3.0, 0.8), (0.0, 0.0, 0.8))
    wheels = WheelSet.build(replace(v.chassis, inputs=rows, wheels=(0.0, 0.2, "locked", 0.0)), v.mass,
                            v.yaw_inertia, scene.road.gravity, tire)
    wheels = replace(wheels, drag=0.3)  # [m/s^2] a body drag, as after an impact
    times, _ = P.schedule(-2.0, [r[0] for r in rows], 0.005, 0.01)
    start = (-35.0, 1.0, 0.05, 20.0, 0.5, 0.1)
    fast = LoneVehicle(v.mass, v.yaw_inertia, wheels, scene.road)
    slow = LoneVehicle(v.mass, v.yaw_inertia, wheels, scene.road, compiled=False)
    assert fast.compiled and not slow.compiled
    a, b = fast.run(start, times, rows=True), slow.run(start, times, rows=True)
    assert a[0] == b[0] and a[1] == b[1] and a[2] == b[2]
    assert a[0][0] > start[0] + 10.0  # it went somewhere


def test_a_foreign_tire_model_shoots_through_pymunk():
    scene = recon.load_scene(BUNDLED[0])
    v = next(v for v in scene.vehicles if v.pre_impact is not None)
    wheels = WheelSet.build(v.chassis, v.mass, v.yaw_inertia, scene.road.gravity,
                            Seam(tire_models_of(scene, None)[v.id]))
    assert not LoneVehicle(v.mass, v.yaw_inertia, wheels, scene.road).compiled
