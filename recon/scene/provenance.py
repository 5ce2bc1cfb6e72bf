"""Where each input of a vehicle came from: the record ``result.json`` keeps of a run's inputs.

A report lists every vehicle's inputs with their units and, for each, its source: written in
the scene file (``"scene"``), in a vehicle file (the file as ``use`` names it), computed by
``[placement]`` (the striking vehicle's ``position`` and ``heading_deg``), ``"estimated"`` by
recon (``yaw_inertia`` without a value) or the format's ``"default"``. Units are those of the
scene table (:mod:`recon.scene.fields`): SI, angles in degrees under ``*_deg``.
"""

from __future__ import annotations

import math
from dataclasses import asdict

from recon.scene.model import FACES, Stiffness, VehicleSpec

__all__ = ["vehicle_inputs", "stiffness_record", "SOURCES"]

#: the kinds of source besides a file name
SOURCES = ("scene", "placement", "estimated", "default", "derived")

_WHEEL_NAMES = ("front_left", "front_right", "rear_left", "rear_right")


def _wheels(states: tuple, names: tuple = _WHEEL_NAMES) -> object:
    """One state for all wheels, or ``{wheel: state}`` when they differ."""
    return states[0] if len(set(states)) == 1 else dict(zip(names, states))


def _table(obj: object) -> dict:
    """A sub-table (after_impact, pre_impact) as plain data, the keys left at their default dropped."""
    data = asdict(obj)  # type: ignore[call-overload]
    default = asdict(type(obj)())
    out = {}
    for key, value in data.items():
        if value != default[key]:
            if key == "wheels" and isinstance(value, (list, tuple)):
                value = _wheels(tuple(value))
            out[key] = [list(r) for r in value] if key == "inputs" else value
    return out


def stiffness_record(stiffness: float | Stiffness) -> float | dict:
    """A vehicle's stiffness as plain data, in the scene table's form: the paper's k [N/m^2] as a
    number, CRASH3's ``{"A": N/m, "B": N/m^2}`` when every face has the same, or per face
    ``{"front": {"A", "B"}, "rear": ..., "left": ..., "right": ...}`` (a face given as a plain k
    is ``A = 0, B = k``, which is what it means: :mod:`recon.simulation.impact.crash3`).

    >>> stiffness_record(350e3)
    350000.0
    >>> stiffness_record(Stiffness.uniform(62400.0, 230000.0))
    {'A': 62400.0, 'B': 230000.0}
    """
    if not isinstance(stiffness, Stiffness):
        return float(stiffness)
    faces = {name: {"A": float(stiffness.face(name).A), "B": float(stiffness.face(name).B)} for name in FACES}
    first = faces[FACES[0]]
    return dict(first) if all(f == first for f in faces.values()) else faces


def vehicle_inputs(spec: VehicleSpec, *, placed: bool = False) -> dict:
    """``{"values": {key: value}, "sources": {key: source}}`` of a resolved vehicle.

    ``values`` holds the scene keys that apply to the vehicle (the chassis keys only with a
    ``wheelbase`` or ``axles``; ``axles`` in place of the two-axle keys; a towed vehicle's ``hitch``, its
    pose and velocity then ``"derived"``) in the units of the scene table; ``outline`` is the number of its points (``"derived"`` from a
    ``mesh`` or ``cg_to_front``; the ``"default"`` is the rectangle) and ``inputs`` the number of rows. ``placed``: the vehicle is ``[placement]``'s striking one.
    ``speed`` and ``velocity`` are both given, the one not written as ``"derived"``.
    """
    given = dict(spec.sources)
    values: dict = {
        "mass": spec.mass, "yaw_inertia": spec.yaw_inertia, "length": spec.length, "width": spec.width,
        "stiffness": stiffness_record(spec.stiffness), "position": list(spec.position), "heading_deg": spec.heading_deg,
        "speed": math.hypot(*spec.velocity), "velocity": list(spec.velocity),
        "yaw_rate_deg_s": spec.yaw_rate_deg_s, "outline": len(spec.outline),
    }
    c = spec.chassis
    if c is not None:
        if c.axles:
            values["axles"] = [asdict(a) for a in c.axles]
        else:
            values.update({"wheelbase": c.wheelbase, "track_front": c.track_front, "track_rear": c.track_rear,
                           "cg_to_front_axle": c.cg_to_front_axle})
        values.update({"wheels": _wheels(tuple(c.wheels), c.wheel_names),
                       "rolling_resistance": c.rolling_resistance, "steer_deg": c.steer_deg,
                       "tire_model": c.tire_model})
        if c.tire_params:
            values["tire_params"] = dict(c.tire_params)
        if c.inputs:
            values["inputs"] = len(c.inputs)
        if c.cg_height is not None:
            values["cg_height"] = c.cg_height
            values["roll_share_front"] = c.roll_share_front
    if spec.after_impact is not None:
        values["after_impact"] = _table(spec.after_impact)
    if spec.pre_impact is not None:
        values["pre_impact"] = _table(spec.pre_impact)
    if spec.hitch is not None:
        h = asdict(spec.hitch)
        values["hitch"] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in h.items()}
    sources = {}
    for key in values:
        if key in given:
            sources[key] = given[key]
        elif spec.hitch is not None and key in ("position", "heading_deg", "speed", "velocity", "yaw_rate_deg_s"):
            sources[key] = "derived"  # from the towing vehicle's, through the hitch
        elif key in spec.estimated:
            sources[key] = "estimated"
        elif placed and key in ("position", "heading_deg"):
            sources[key] = "placement"
        elif key == "outline" and ("mesh" in given or "cg_to_front" in given):
            sources[key] = "derived"
        elif key in ("speed", "velocity"):
            other = "velocity" if key == "speed" else "speed"
            sources[key] = "derived" if other in given else "default"
        else:
            sources[key] = "default"
    return {"values": values, "sources": sources}
