"""Scenes built in code for the physics tests (through the same loader a scene file uses)."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

from recon.scene import Scene, scene_from_dict

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenes" / "paper_table1.toml"


CHASSIS_KEYS = ("wheelbase", "track_front", "track_rear", "cg_to_front_axle", "wheels", "rolling_resistance",
                "steer_deg", "tire_model", "tire_params", "inputs", "cg_height", "roll_share_front")


def paper_dict(tires: bool = True) -> dict:
    """The bundled Table 1 scene as a plain dict, to modify; ``tires=False`` drops the wheels.

    Without wheels the vehicles are free bodies: the impact laws (momentum, energy) then hold
    through the whole run, with no tire force in the step where contact begins.
    """
    data = tomllib.loads(PAPER.read_text(encoding="utf-8"))
    if not tires:
        for v in data["vehicles"]:
            for key in CHASSIS_KEYS:
                v.pop(key, None)
    return data


def paper_scene(tires: bool = False, **impact: object) -> Scene:
    """The paper's Table 1 scene with some ``[impact]`` keys changed (free bodies by default)."""
    data = paper_dict(tires)
    data["impact"].update(impact)
    return scene_from_dict(data, str(PAPER))


def variant(data: dict, *, vehicles: dict | None = None, **impact: object) -> Scene:
    """A copy of ``data`` with per-vehicle changes ``{id: {key: value}}`` and ``[impact]`` changes."""
    data = copy.deepcopy(data)
    data.setdefault("impact", {}).update(impact)
    for v in data["vehicles"]:
        v.update((vehicles or {}).get(v["id"], {}))
    return scene_from_dict(data)


def head_on(gap: float = 0.0, speed_a: float = 10.0, speed_b: float = 10.0, width_a: float = 1.5,
            width_b: float = 1.9, mass_a: float = 1000.0, mass_b: float = 1000.0,
            k_a: float = 350e3, k_b: float = 350e3, **impact: object) -> Scene:
    """Collinear full-width head-on: A (narrower) heading +x, B heading -x, fronts ``gap`` apart."""
    length = 4.0
    data = {
        "scene": {"name": "head_on"},
        "impact": {"mu": 0.5, "dt": 5e-4, **impact},
        "vehicles": [
            {"id": "a", "mass": mass_a, "yaw_inertia": 1500.0, "length": length, "width": width_a,
             "stiffness": k_a, "position": [-length / 2 - gap / 2, 0.0], "heading_deg": 0.0, "speed": speed_a},
            {"id": "b", "mass": mass_b, "yaw_inertia": 1500.0, "length": length, "width": width_b,
             "stiffness": k_b, "position": [length / 2 + gap / 2, 0.0], "heading_deg": 180.0, "speed": speed_b},
        ],
    }
    return scene_from_dict(data)


def car_scene(*, speed: float = 20.0, heading_deg: float = 0.0, velocity=None, mu: float = 0.8,
              duration: float = 20.0, zones=(), simulation: dict | None = None, **chassis: object) -> Scene:
    """One 1500 kg car with a chassis on an open road; ``chassis`` keys override its defaults."""
    vehicle = {"id": "car", "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8,
               "stiffness": 350e3, "position": [0.0, 0.0], "heading_deg": heading_deg,
               "wheelbase": 2.7, "track_front": 1.55, "track_rear": 1.55}
    if velocity is None:
        vehicle["speed"] = speed
    else:
        vehicle["velocity"] = list(velocity)
    vehicle.update(chassis)
    data = {"scene": {"name": "car"}, "simulation": {"duration": duration, **(simulation or {})},
            "road": {"mu": mu, "zones": [dict(z) for z in zones]}, "vehicles": [vehicle]}
    return scene_from_dict(data)


def with_chassis(data: dict, only: tuple = (), **keys: object) -> dict:
    """Give every vehicle of a scene dict a chassis (wheelbase 60 % of its length), and ``keys``
    to those listed in ``only`` (all if empty)."""
    data = copy.deepcopy(data)
    for v in data["vehicles"]:
        v.setdefault("wheelbase", round(0.6 * v["length"], 3))
        if not only or v["id"] in only:
            v.update(copy.deepcopy(keys))
    return data


def head_on_dict(speed_a: float = 15.0, speed_b: float = 5.0, mu: float = 0.8, **impact: object) -> dict:
    """Equal 1500 kg cars, collinear and full width (A narrower), as a scene dict."""
    length = 4.0
    return {
        "scene": {"name": "head_on"},
        "impact": {"mu": 0.5, "dt": 1e-3, **impact},
        "simulation": {"duration": 20.0},
        "road": {"mu": mu},
        "vehicles": [
            {"id": "a", "mass": 1500.0, "yaw_inertia": 2500.0, "length": length, "width": 1.6,
             "stiffness": 350e3, "position": [-length / 2, 0.0], "heading_deg": 0.0, "speed": speed_a},
            {"id": "b", "mass": 1500.0, "yaw_inertia": 2500.0, "length": length, "width": 1.9,
             "stiffness": 350e3, "position": [length / 2, 0.0], "heading_deg": 180.0, "speed": speed_b},
        ],
    }


#: a 4x2 tractor and a tridem semitrailer at the EU limits of Directive 96/53/EC (the bundled
#: scenes/truck_trailer_car.toml cites them): the tractor's axles, its fifth wheel at ``at``, the
#: semitrailer's kingpin 1.58 m behind its front and 12.00 m ahead of its rear
TRACTOR = {"id": "tractor", "mass": 7500.0, "yaw_inertia": 20000.0, "length": 5.7, "width": 2.5, "cg_to_front": 2.4,
           "stiffness": 1.0e6, "axles": [{"x": 1.1, "track": 2.05, "steered": True},
                                         {"x": -2.6, "track": 1.85, "dual": True}]}
SEMITRAILER = {"id": "trailer", "mass": 32500.0, "yaw_inertia": 560000.0, "length": 13.58, "width": 2.55,
               "stiffness": 1.0e6,
               "axles": [{"x": -1.2, "track": 2.04, "dual": True}, {"x": -2.51, "track": 2.04, "dual": True},
                         {"x": -3.82, "track": 2.04, "dual": True}],
               "hitch": {"to": "tractor", "at": [-2.1, 0.0], "kingpin": [5.21, 0.0], "articulation_limit_deg": 85.0}}


def combination_dict(*, tractor: dict | None = None, trailer: dict | None = None, others: list | None = None,
                     tires: bool = True, **tables: object) -> dict:
    """A tractor and its semitrailer (:data:`TRACTOR`, :data:`SEMITRAILER`, keys changed by ``tractor``
    and ``trailer``; ``tires=False``: bodies without wheels), at the origin heading +x at 15 m/s,
    with more vehicles ``others`` and top-level tables (``simulation={...}``)."""
    a = {**copy.deepcopy(TRACTOR), "position": [0.0, 0.0], "heading_deg": 0.0, "speed": 15.0, **(tractor or {})}
    b = {**copy.deepcopy(SEMITRAILER), **(trailer or {})}
    if not tires:
        for v in (a, b):
            v.pop("axles", None)
    data = {"scene": {"name": "combination"}, "vehicles": [a, b] + list(others or [])}
    data.update(copy.deepcopy(tables))
    return data


def combination_scene(**kw: object) -> Scene:
    """:func:`combination_dict` loaded."""
    return scene_from_dict(combination_dict(**kw))  # type: ignore[arg-type]
