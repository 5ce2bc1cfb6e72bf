"""Many axles (``axles = [...]``): static loads against the closed form of equal suspension
stiffness, the wheels' names and states, dual tires, and the two-axle form unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from recon.errors import SceneError
from recon.scene import scene_from_dict
from recon.scene.statics import combination_loads, pitch_shares, support_loads
from recon.simulation.vehicle.model import WheelSet, wheel_forces, wheel_loads
from recon.tires import get_tire_model
from tests.scenes import combination_scene

G = 9.81


def _truck(**keys: object) -> dict:
    """A three-axle rigid truck (steer axle, drive tandem) as a scene's vehicle table."""
    out = {"id": "truck", "mass": 18000.0, "yaw_inertia": 90000.0, "length": 9.0, "width": 2.5, "stiffness": 1e6,
           "position": [0.0, 0.0], "heading_deg": 0.0, "speed": 15.0,
           "axles": [{"x": 1.0, "track": 2.05, "steered": True}, {"x": -1.0, "track": 1.85, "dual": True},
                     {"x": -3.0, "track": 1.85, "dual": True}]}
    out.update(keys)
    return out


def _scene(*vehicles: dict, **tables: object):  # type: ignore[no-untyped-def]
    return scene_from_dict({"scene": {"name": "axles"}, "vehicles": list(vehicles), **tables})


def test_three_axle_static_loads_are_the_closed_form_of_equal_springs():
    """Axles at +1, -1 and -3 m, 90 kN: with S1 = -3, S2 = 11, D = 3 S2 - S1^2 = 24 the loads are
    F = W (S2 - S1 x) / D = 52.5, 30 and 7.5 kN (vertical forces and moments balance: 90 kN, 0 N m)."""
    loads = support_loads((1.0, -1.0, -3.0), 90e3, 0.0)
    assert loads == pytest.approx((52.5e3, 30e3, 7.5e3), rel=1e-12)
    # the same as springs of one stiffness k under a rigid body: deflections z0 + theta x, solved as such
    k, xs = 7.3e5, np.array([1.0, -1.0, -3.0])
    a = np.array([[k * len(xs), k * xs.sum()], [k * xs.sum(), k * (xs * xs).sum()]])
    z0, theta = np.linalg.solve(a, [90e3, 0.0])
    assert loads == pytest.approx(tuple(k * (z0 + theta * xs)), rel=1e-12)


def test_two_supports_give_the_lever_rule_and_a_pitch_moment_the_two_axle_transfer():
    a, b = 1.2, 1.5
    front, rear = support_loads((a, -b), 15e3, 0.0)
    assert front == pytest.approx(15e3 * b / (a + b), rel=1e-14) and rear == pytest.approx(15e3 * a / (a + b), rel=1e-14)
    assert pitch_shares((a, -b)) == pytest.approx((1.0 / (a + b), -1.0 / (a + b)), rel=1e-14)


def test_the_simulated_truck_stands_on_those_loads():
    scene = _scene(_truck())
    spec = scene.vehicle("truck")
    wheels = WheelSet.build(spec.chassis, spec.mass, spec.yaw_inertia, G, get_tire_model("linear"))
    # axles at +1, -1, -3: S1 = -3, S2 = 11, D = 24, W = 18000 g
    w = 18000.0 * G
    expected = [w * (11.0 - (-3.0) * x) / 24.0 for x in (1.0, -1.0, -3.0)]
    assert [wheels.loads[2 * k] + wheels.loads[2 * k + 1] for k in range(3)] == pytest.approx(expected, rel=1e-12)
    assert wheels.names == ("axle1_left", "axle1_right", "axle2_left", "axle2_right", "axle3_left", "axle3_right")
    assert wheels.steered == (True, True, False, False, False, False)
    assert wheels.dual == (False, False, True, True, True, True)


def test_a_locked_three_axle_truck_slides_mu_g_and_its_load_transfer_keeps_the_total():
    """All wheels locked: the whole weight slides at mu, v^2 / (2 mu g) (the loads add up to m g
    however they are shared); with cg_height the pitch moves load forward and the total stays (as
    long as no wheel lifts: this truck's rear axle carries only 1/12 of the weight)."""
    scene = _scene(_truck(wheels="locked"), road={"mu": 0.7})
    final = recon.simulate(scene).vehicles["truck"].final
    assert final["x"] == pytest.approx(15.0 ** 2 / (2 * 0.7 * G), rel=0.01)
    spec = _scene(_truck(cg_height=0.8)).vehicle("truck")
    wheels = WheelSet.build(spec.chassis, spec.mass, spec.yaw_inertia, G, get_tire_model("linear"))
    braking = wheel_loads(wheels, -0.3 * G, 0.0)
    assert sum(braking) == pytest.approx(sum(wheels.loads), rel=1e-12)
    assert braking[0] > wheels.loads[0] and braking[4] < wheels.loads[4]  # the front gains, the rear loses
    # the pitch moment -m a_x h is carried: sum of load changes times x equals it
    xs = [1.0, 1.0, -1.0, -1.0, -3.0, -3.0]
    moment = sum((b - s) * x for b, s, x in zip(braking, wheels.loads, xs))
    assert moment == pytest.approx(18000.0 * 0.3 * G * 0.8, rel=1e-12)
    turning = wheel_loads(wheels, 0.0, 3.0)  # a left turn loads the right wheels
    assert sum(turning) == pytest.approx(sum(wheels.loads), rel=1e-12)
    roll = sum((t - s) * (0.5 * w if k % 2 else -0.5 * w)
               for k, (t, s, w) in enumerate(zip(turning, wheels.loads, [2.05, 2.05, 1.85, 1.85, 1.85, 1.85])))
    assert roll == pytest.approx(18000.0 * 3.0 * 0.8, rel=1e-12)


def test_two_axles_given_as_axles_run_as_the_wheelbase_form():
    """The same car in both forms (the axles' roll shares are their static load shares, so the
    two-axle form gets roll_share_front = b / L): the same run, up to the last bits of rounding."""
    base = {"id": "car", "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3,
            "position": [0.0, 0.0], "heading_deg": 0.0, "speed": 20.0, "steer_deg": 4.0, "cg_height": 0.55,
            "wheels": {"all": 0.3}, "tire_model": "fiala"}
    two = _scene({**base, "wheelbase": 2.7, "cg_to_front_axle": 1.2, "track_front": 1.5, "track_rear": 1.5,
                  "roll_share_front": 1.5 / 2.7})
    many = _scene({**base, "axles": [{"x": 1.2, "track": 1.5, "steered": True}, {"x": -1.5, "track": 1.5}]})
    a = np.array(recon.simulate(two).vehicles["car"].trajectory)
    b = np.array(recon.simulate(many).vehicles["car"].trajectory)
    assert a.shape == b.shape and abs(a[-1, 3]) > 30.0  # it turned
    assert np.max(np.abs(a - b) / np.maximum(np.abs(a), 1.0)) < 1e-12


def test_a_dual_wheel_is_two_tires_with_half_the_load_each():
    """Per-load cornering (16 /rad of load): twin tires give what one tire with the pair's load
    gives, to the bit; an absolute cornering stiffness: twice, in the linear range."""
    def lateral(params: dict, dual: bool) -> float:
        axles = [{"x": 1.0, "track": 2.0, "steered": True}, {"x": -2.0, "track": 1.8, "dual": dual}]
        spec = _scene(_truck(axles=axles, tire_params=params)).vehicle("truck")
        wheels = WheelSet.build(spec.chassis, spec.mass, spec.yaw_inertia, G, get_tire_model("linear", params))
        forces = wheel_forces(wheels, 0.0, (15.0, 0.3), 0.0, (0.0, 0.0), 0.0, 0.005, lambda x, y: 0.8)
        return forces[2][1]

    assert lateral({}, True) == lateral({}, False)
    stiff = {"cornering_stiffness": 3e5}
    assert lateral(stiff, True) == pytest.approx(2.0 * lateral(stiff, False), rel=1e-12)
    assert lateral(stiff, False) < 0.0


def test_wheels_of_axles_take_states_by_axle_and_by_wheel():
    truck = _truck(wheels={"all": 0.2, "axle2": "locked", "axle3_right": 0.5},
                   after_impact={"axle1_left": "locked", "wheels": 0.1})
    spec = _scene(truck).vehicle("truck")
    assert spec.chassis.wheels == (0.2, 0.2, "locked", "locked", 0.2, 0.5)
    assert spec.after_impact.wheels == ("locked", 0.1, 0.1, 0.1, 0.1, 0.1)


def test_wheel_states_of_axles_are_set_by_name_too():
    from recon.scene.overrides import apply_overrides

    data = {"scene": {"name": "axles"}, "vehicles": [_truck(wheels={"all": "unlocked"})]}
    changed = apply_overrides(data, {"vehicles.truck.wheels.axle3": "locked", "vehicles.truck.axles[0].x": 1.1}, "x")
    spec = scene_from_dict(changed).vehicle("truck")
    assert spec.chassis.wheels[4:] == ("locked", "locked") and spec.chassis.axles[0].x == 1.1


def test_the_json_schema_knows_the_axle_keys():
    from recon.scene.json_schema import scene_schema

    wheels = scene_schema()["properties"]["vehicles"]["items"]["properties"]["wheels"]["anyOf"][1]
    assert any("axle" in p for p in wheels["patternProperties"])
    axles = scene_schema()["properties"]["vehicles"]["items"]["properties"]["axles"]
    assert set(axles["items"]["properties"]) == {"x", "track", "steered", "dual"}


@pytest.mark.parametrize("change, field, words", [
    ({"wheelbase": 5.0}, "vehicles[0].wheelbase", "not with axles"),
    ({"axles": [{"x": 1.0, "track": 2.0, "steered": True, "dual": True}, {"x": -2.0, "track": 2.0}]},
     "vehicles[0].axles[0].steered", "dual axle"),
    ({"axles": [{"x": 1.0, "track": 2.0}, {"x": -6.0, "track": 2.0}]}, "vehicles[0].axles[1].x", "outside"),
    ({"axles": [{"x": 1.0, "track": 3.0}, {"x": -2.0, "track": 2.0}]}, "vehicles[0].axles[0].x", "outside"),
    ({"axles": [{"x": -2.0, "track": 2.0}, {"x": 1.0, "track": 2.0}]}, "vehicles[0].axles[1].x", "front to back"),
    ({"axles": [{"x": 1.0, "track": 2.0}]}, "vehicles[0].axles", "at least two axles"),
    ({"axles": [{"x": 4.0, "track": 2.0}, {"x": 3.0, "track": 2.0}]}, "vehicles[0].axles", "outside the vehicle's supports"),
    ({"wheels": {"front_left": "locked"}}, "vehicles[0].wheels.front_left", "axle1_left"),
    ({"wheels": {"axle4": "locked"}}, "vehicles[0].wheels.axle4", "3 axles"),
    ({"track_front": 2.0}, "vehicles[0].track_front", "not with axles"),
])
def test_bad_axles_get_one_line(change: dict, field: str, words: str):
    with pytest.raises(SceneError) as err:
        _scene({**_truck(), **change})
    assert err.value.field == field, str(err.value)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_axle_keys_are_refused_on_the_two_axle_model():
    car = {"id": "car", "mass": 1500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3, "position": [0, 0],
           "heading_deg": 0, "speed": 10.0, "wheelbase": 2.7, "wheels": {"axle1": "locked"}}
    with pytest.raises(SceneError, match="front_left, front_right"):
        _scene(car)


def test_a_semitrailer_puts_its_kingpin_load_on_its_tractor():
    """One trailer axle: the lever rule between kingpin and axle gives the kingpin load
    W_t (x_cg - x_axle) / (x_k - x_axle); the tractor carries it at its fifth wheel by the lever
    rule between its axles. The combination's axles carry its whole weight."""
    scene = combination_scene(trailer={"axles": [{"x": -2.51, "track": 2.04, "dual": True}]})
    loads = combination_loads(scene.vehicles, G)
    w_t = 32500.0 * G
    kingpin = w_t * (0.0 + 2.51) / (5.21 + 2.51)
    assert loads["trailer"].kingpin == pytest.approx(kingpin, rel=1e-12)
    assert loads["trailer"].axles[0] == pytest.approx(w_t - kingpin, rel=1e-12)
    w_a, at, a, b = 7500.0 * G, -2.1, 1.1, 2.6
    steer = (w_a * b + kingpin * (at + b)) / (a + b)
    assert loads["tractor"].axles == pytest.approx((steer, w_a + kingpin - steer), rel=1e-12)
    assert sum(loads["tractor"].axles) + sum(loads["trailer"].axles) == pytest.approx((7500 + 32500) * G, rel=1e-12)


def test_the_bundled_combination_is_within_the_eu_limits_it_cites():
    """scenes/truck_trailer_car.toml: 40 t on five axles, the drive axle at most 11.5 t, the tridem
    at most 24 t, the steer axle at most 10 t (Directive 96/53/EC, Annex I)."""
    from pathlib import Path

    scene = recon.load_scene(Path(__file__).resolve().parents[1] / "scenes" / "truck_trailer_car.toml")
    loads = combination_loads(scene.vehicles, scene.road.gravity)
    g = scene.road.gravity
    tractor, trailer = (next(v for v in scene.vehicles if v.hitch is None and v.chassis and v.chassis.axles),
                        next(v for v in scene.vehicles if v.hitch is not None))
    assert tractor.mass + trailer.mass == pytest.approx(40000.0, rel=1e-9)
    assert len(tractor.chassis.axles) + len(trailer.chassis.axles) == 5
    steer, drive = (f / g for f in loads[tractor.id].axles)
    assert steer <= 10000.0 and drive <= 11500.0
    assert sum(loads[trailer.id].axles) / g <= 24000.0
    assert trailer.length - (trailer.length / 2 - trailer.hitch.kingpin[0]) <= 12.0 + 1e-9  # kingpin to rear
    assert math.hypot(trailer.length / 2 - trailer.hitch.kingpin[0], trailer.width / 2) <= 2.04  # kingpin to front
