"""Scene files: TOML text -> validated, fully resolved :class:`~recon.scene.model.Scene`.

Loading only parses data (``tomllib``); it never executes anything from the file. Every problem
is a :class:`~recon.errors.SceneError` whose one-line message names the file, the field and the
reason, e.g. ``scenes/x.toml: vehicles[1].mass: must be > 0, got -1200``.

Field names in messages are dotted paths with 0-based array indices: ``scene.name``,
``impact.dt``, ``vehicles[0].mass``, ``vehicles[0].outline[2][1]``, ``placement.angle_deg``.
A problem with a whole table names the table (``vehicles[1]``, ``vehicles``), and a TOML syntax
error names ``toml``; an unreadable file names ``file``.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from dataclasses import field as dataclass_field
from os import PathLike
from pathlib import Path
from typing import Any

from shapely import LinearRing, LineString, Point as ShapelyPoint, Polygon
from shapely.geometry.polygon import orient
from shapely.validation import explain_validity

from recon.errors import SceneError
from recon.scene import placement as geo
from recon.scene.evidence import read_evidence, read_unknowns
from recon.scene.mesh import MeshError, mesh_footprint, read_mesh_file
from recon.scene.model import (
    IMPACT_DEFAULTS,
    WHEELS,
    AfterImpact,
    Chassis,
    FrictionZone,
    Obstacle,
    ImpactSettings,
    Placement,
    Road,
    Scene,
    SimulationSettings,
    VehicleSpec,
    rectangle_outline,
)

__all__ = ["load_scene", "scene_from_dict"]

Point = tuple[float, float]

#: Intersection area above which two vehicles overlap [m^2]; touching (zero area) is allowed.
OVERLAP_TOLERANCE = geo.TOUCH_AREA

# Absurd-value guards. A value beyond these is almost certainly a unit or typing mistake.
MAX_SPEED = 100.0  #: [m/s] initial CG speed
MAX_MASS = 1e6  #: [kg]
MAX_YAW_INERTIA = 1e9  #: [kg m^2]
MAX_STIFFNESS = 1e10  #: [N/m^2]
MAX_LENGTH = 50.0  #: [m] length, width and every outline coordinate
MAX_CG_HEIGHT = 5.0  #: [m] CG height above the road
MAX_COORDINATE = 1e5  #: [m] each component of a global position
MAX_YAW_RATE = 3600.0  #: [deg/s]
MAX_DT = 0.05  #: [s] impact time step
MIN_OUTPUT_INTERVAL = 1e-3  #: [s] trajectory samples no closer than this (each one shortens a step)
MAX_DURATION = 3600.0  #: [s] simulated time and impact guard
MAX_INTERFACE_POINTS = 200
MAX_OUTLINE_POINTS = 1000

_TOP_KEYS = ("scene", "impact", "simulation", "road", "vehicles", "placement", "obstacles", "evidence", "unknowns")
_OBSTACLE_KEYS = ("id", "kind", "polygon", "center", "radius", "polyline", "thickness", "stiffness")
_OBSTACLE_KINDS = ("wall", "pole", "barrier")
POLE_SEGMENTS = 48  #: a pole's circle as a regular polygon of this many sides
_SCENE_KEYS = ("name", "description")
_IMPACT_KEYS = (
    "model",
    "mu",
    "dt",
    "restitution",
    "max_duration",
    "interface_points",
    "impact_point",
    "impact_plane_deg",
)
_SIMULATION_KEYS = ("duration", "dt", "output_interval", "stop_at_rest", "rest_speed", "rest_yaw_rate_deg_s")
_ROAD_KEYS = ("mu", "gravity", "zones")
_ZONE_KEYS = ("polygon", "mu", "name")
_CHASSIS_KEYS = (
    "wheelbase",
    "track_front",
    "track_rear",
    "cg_to_front_axle",
    "wheels",
    "rolling_resistance",
    "steer_deg",
    "tire_model",
    "tire_params",
    "inputs",
    "after_impact",
    "cg_height",
    "roll_share_front",
)
_AFTER_IMPACT_KEYS = ("wheels", "rolling_resistance", "steer_deg", "drag", "wheel_damage", "jam_distance",
                      "inputs") + WHEELS
_WHEEL_KEYS = ("all",) + WHEELS
#: default track as a fraction of the vehicle's width, when a chassis gives none
TRACK_FRACTION = 0.85
#: ``mesh`` (a file) gives the outline; the other keys say how to read it (``recon.scene.mesh``)
_MESH_KEYS = ("mesh", "mesh_units", "mesh_up_axis", "mesh_forward_axis", "mesh_cg")
#: ``length`` and ``width``, when given with ``mesh``, must match its footprint within this fraction
MESH_SIZE_TOLERANCE = 0.05
_VEHICLE_KEYS = (
    "id",
    "mass",
    "yaw_inertia",
    "length",
    "width",
    "stiffness",
    "position",
    "heading_deg",
    "speed",
    "velocity",
    "yaw_rate_deg_s",
    "outline",
) + _CHASSIS_KEYS + _MESH_KEYS
_PLACEMENT_KEYS = ("striking", "corner", "struck", "side", "offset", "angle_deg", "configuration")

_TOML_TYPES: dict[type, str] = {
    bool: "boolean",
    int: "integer",
    float: "float",
    str: "string",
    list: "array",
    dict: "table",
}

_REQUIRED: Any = object()


# --------------------------------------------------------------------------- formatting


def _key_text(key: str) -> str:
    """A key as it would be written in TOML: bare if possible, else quoted (one line)."""
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def _type_name(value: object) -> str:
    """The TOML name of a value's type (``string``, ``array``, ...)."""
    for kind, name in _TOML_TYPES.items():
        if type(value) is kind:
            return name
    return type(value).__name__


def _show(value: object) -> str:
    """A short one-line rendering of a value for a message."""
    text = ("true" if value else "false") if isinstance(value, bool) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _limit(value: float) -> str:
    """A limit written compactly: ``100``, ``0.05``, ``1e6``."""
    text = f"{value:.6g}"
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m.group(1) == "-" else "") + m.group(2), text)


def _did_you_mean(word: str, choices: Sequence[str]) -> str:
    """`` (did you mean 'x'?)`` or a list of the valid choices."""
    close = difflib.get_close_matches(word, list(choices), n=1)
    if close:
        return f" (did you mean {close[0]!r}?)"
    return "; expected one of: " + ", ".join(repr(c) for c in choices)


# --------------------------------------------------------------------------- table reader


@dataclass(frozen=True)
class _Table:
    """One TOML table being read, with the path used in messages.

    Parameters
    ----------
    path : str
        The scene file, as the user named it.
    name : str
        Dotted field prefix of this table (``""`` for the document, ``vehicles[1]``).
    data : Mapping
        The table's contents.
    """

    path: str
    name: str
    data: Mapping[str, Any]

    def field(self, key: str) -> str:
        """The dotted field name of a key of this table."""
        text = _key_text(key)
        return f"{self.name}.{text}" if self.name else text

    def error(self, key: str | None, reason: str) -> SceneError:
        """A SceneError about a key of this table (or the table itself when ``key`` is None)."""
        return SceneError(self.path, self.field(key) if key is not None else self.name, reason)

    def check_keys(self, allowed: Sequence[str]) -> None:
        """Reject any key not in ``allowed``, suggesting the closest one."""
        for key in self.data:
            if key not in allowed:
                raise self.error(key, "unknown key" + _did_you_mean(key, allowed))

    def has(self, key: str) -> bool:
        """Whether the key is present."""
        return key in self.data

    def _missing(self, key: str, default: Any) -> bool:
        """True if the key is absent and has a default; a SceneError if absent and required."""
        if key in self.data:
            return False
        if default is _REQUIRED:
            raise self.error(key, "missing required key")
        return True

    def table(self, key: str, allowed: Sequence[str]) -> _Table:
        """A sub-table (empty if absent) with its keys checked."""
        value = {} if self._missing(key, {}) else self.data[key]
        if not isinstance(value, dict):
            raise self.error(key, f"must be a table [{key}], got {_type_name(value)}")
        sub = _Table(self.path, self.field(key), value)
        sub.check_keys(allowed)
        return sub

    def string(self, key: str, default: Any = _REQUIRED, *, nonempty: bool = True) -> Any:
        """A string value."""
        if self._missing(key, default):
            return default
        value = self.data[key]
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {_type_name(value)} {_show(value)}")
        if nonempty and not value.strip():
            raise self.error(key, "must be a non-empty string")
        return value

    def choice(self, key: str, choices: Sequence[str]) -> str:
        """A string that must be one of ``choices``."""
        value = self.string(key)
        if value not in choices:
            raise self.error(key, f"unknown value {value!r}" + _did_you_mean(value, choices))
        return value

    def number(
        self,
        key: str,
        default: Any = _REQUIRED,
        *,
        gt: float | None = None,
        ge: float | None = None,
        le: float | None = None,
        abs_le: float | None = None,
    ) -> Any:
        """A finite int or float within the given bounds, returned as float."""
        if self._missing(key, default):
            return default
        value = self.data[key]
        return _check_number(self.path, self.field(key), value, gt=gt, ge=ge, le=le, abs_le=abs_le)

    def integer(self, key: str, default: Any = _REQUIRED, *, ge: int, le: int) -> Any:
        """An integer within ``[ge, le]``."""
        if self._missing(key, default):
            return default
        value = self.data[key]
        if type(value) is not int:
            raise self.error(key, f"must be an integer, got {_type_name(value)} {_show(value)}")
        if not ge <= value <= le:
            raise self.error(key, f"must be between {ge} and {le}, got {value}")
        return value

    def point(self, key: str, default: Any = _REQUIRED, *, abs_le: float | None = None) -> Any:
        """An ``[x, y]`` pair of finite numbers."""
        if self._missing(key, default):
            return default
        value = self.data[key]
        return _check_point(self.path, self.field(key), value, abs_le=abs_le)


def _check_number(
    path: str,
    field: str,
    value: object,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    abs_le: float | None = None,
) -> float:
    """Validate one number: int or float (not bool), finite, within bounds."""
    if type(value) not in (int, float):
        raise SceneError(path, field, f"must be a number, got {_type_name(value)} {_show(value)}")
    try:
        number = float(value)  # type: ignore[arg-type]
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise SceneError(path, field, f"must be a finite number, got {_show(value)}")
    reason = _bound_violation(number, gt=gt, ge=ge, le=le, abs_le=abs_le)
    if reason:
        raise SceneError(path, field, f"{reason}, got {_show(value)}")
    return number


def _bound_violation(
    number: float,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    abs_le: float | None = None,
) -> str:
    """The first bound ``number`` breaks, as ``must be > 0``; ``""`` if none."""
    if gt is not None and not number > gt:
        return f"must be > {_limit(gt)}"
    if ge is not None and not number >= ge:
        return f"must be >= {_limit(ge)}"
    if le is not None and not number <= le:
        return f"must be <= {_limit(le)}"
    if abs_le is not None and not abs(number) <= abs_le:
        return f"must be between {_limit(-abs_le)} and {_limit(abs_le)}"
    return ""


def _check_point(path: str, field: str, value: object, *, abs_le: float | None = None) -> Point:
    """Validate an ``[x, y]`` array of two finite numbers."""
    if not isinstance(value, list) or len(value) != 2:
        got = f"array of {len(value)}" if isinstance(value, list) else f"{_type_name(value)} {_show(value)}"
        raise SceneError(path, field, f"must be an array [x, y] of two numbers, got {got}")
    x, y = (_check_number(path, f"{field}[{i}]", c, abs_le=abs_le) for i, c in enumerate(value))
    return (x, y)


# --------------------------------------------------------------------------- tables


def _read_impact(doc: _Table) -> ImpactSettings:
    """The ``[impact]`` table, defaults from :data:`IMPACT_DEFAULTS`."""
    t = doc.table("impact", _IMPACT_KEYS)
    d = IMPACT_DEFAULTS
    return ImpactSettings(
        model=t.string("model", d["model"]),
        mu=t.number("mu", float(d["mu"]), ge=0.0),
        dt=t.number("dt", float(d["dt"]), gt=0.0, le=MAX_DT),
        restitution=t.number("restitution", float(d["restitution"]), ge=0.0, le=1.0),
        max_duration=t.number("max_duration", float(d["max_duration"]), gt=0.0, le=MAX_DURATION),
        interface_points=t.integer("interface_points", d["interface_points"], ge=2, le=MAX_INTERFACE_POINTS),
        impact_point=t.point("impact_point", None, abs_le=MAX_COORDINATE),
        impact_plane_deg=t.number("impact_plane_deg", None),
    )


def _read_simulation(doc: _Table) -> SimulationSettings:
    """The ``[simulation]`` table."""
    t = doc.table("simulation", _SIMULATION_KEYS)
    d = SimulationSettings()
    stop = d.stop_at_rest
    if t.has("stop_at_rest"):
        stop = t.data["stop_at_rest"]
        if not isinstance(stop, bool):
            raise t.error("stop_at_rest", f"must be true or false, got {_type_name(stop)} {_show(stop)}")
    return SimulationSettings(
        duration=t.number("duration", d.duration, gt=0.0, le=MAX_DURATION),
        dt=t.number("dt", d.dt, gt=0.0, le=MAX_DT),
        output_interval=t.number("output_interval", d.output_interval, ge=MIN_OUTPUT_INTERVAL, le=MAX_DURATION),
        stop_at_rest=stop,
        rest_speed=t.number("rest_speed", d.rest_speed, gt=0.0, le=1.0),
        rest_yaw_rate_deg_s=t.number("rest_yaw_rate_deg_s", d.rest_yaw_rate_deg_s, gt=0.0, le=10.0),
    )


def _read_road(doc: _Table) -> Road:
    """The ``[road]`` table: default friction, gravity, friction zones."""
    t = doc.table("road", _ROAD_KEYS)
    d = Road()
    zones = []
    raw = t.data.get("zones", [])
    if not isinstance(raw, list):
        raise t.error("zones", f"must be an array of tables [[road.zones]], got {_type_name(raw)}")
    for i, z in enumerate(raw):
        name = f"{t.field('zones')}[{i}]"
        if not isinstance(z, dict):
            raise SceneError(doc.path, name, f"must be a table, got {_type_name(z)}")
        zt = _Table(doc.path, name, z)
        zt.check_keys(_ZONE_KEYS)
        if not zt.has("polygon"):
            raise zt.error("polygon", "missing required key")
        points = _points(zt, "polygon", 3)
        polygon = Polygon(points)
        if not polygon.is_valid or polygon.area <= 0.0:
            raise zt.error("polygon", f"must be a simple polygon with an area ({explain_validity(polygon)})")
        zones.append(FrictionZone(polygon=tuple(points), mu=zt.number("mu", ge=0.0, le=2.0),
                                  name=zt.string("name", "", nonempty=False)))
    return Road(
        mu=t.number("mu", d.mu, ge=0.0, le=2.0),
        gravity=t.number("gravity", d.gravity, gt=0.0, le=100.0),
        zones=tuple(zones),
    )


def _read_obstacles(doc: _Table) -> tuple[Obstacle, ...]:
    """``[[obstacles]]``: walls, poles and barriers that never move.

    Geometry: ``polygon`` (global), or ``center`` and ``radius`` (a pole), or ``polyline`` and
    ``thickness`` (a wall or kerb line, the band of that width centred on the line).
    ``stiffness`` absent means rigid.
    """
    raw = doc.data.get("obstacles", [])
    if not isinstance(raw, list):
        raise doc.error("obstacles", f"must be an array of tables [[obstacles]], got {_type_name(raw)}")
    out = []
    for i, item in enumerate(raw):
        name = f"obstacles[{i}]"
        if not isinstance(item, dict):
            raise SceneError(doc.path, name, f"must be a table, got {_type_name(item)}")
        t = _Table(doc.path, name, item)
        t.check_keys(_OBSTACLE_KEYS)
        obstacle_id = t.string("id")
        kind = t.choice("kind", _OBSTACLE_KINDS)
        given = [k for k in ("polygon", "center", "polyline") if t.has(k)]
        if len(given) != 1:
            raise t.error(None, "give exactly one geometry: polygon, center and radius, or polyline and thickness"
                          + (f" (got {', '.join(given)})" if given else ""))
        if given[0] == "polygon":
            points = _points(t, "polygon", 3)
            polygon = Polygon(points)
        elif given[0] == "center":
            cx, cy = t.point("center", abs_le=MAX_COORDINATE)
            radius = t.number("radius", gt=0.0, le=MAX_LENGTH)
            angles = [2.0 * math.pi * k / POLE_SEGMENTS for k in range(POLE_SEGMENTS)]
            polygon = Polygon([(cx + radius * math.cos(a), cy + radius * math.sin(a)) for a in angles])
        else:
            points = _points(t, "polyline", 2)
            thickness = t.number("thickness", gt=0.0, le=MAX_LENGTH)
            polygon = LineString(points).buffer(0.5 * thickness, cap_style="flat", join_style="mitre")
            if polygon.geom_type != "Polygon":
                raise t.error("polyline", "must not cross itself")
        for key in ("radius",) if given[0] != "center" else ():
            if t.has(key):
                raise t.error(key, "only with center (a pole)")
        if given[0] != "polyline" and t.has("thickness"):
            raise t.error("thickness", "only with polyline (a wall or kerb line)")
        if not polygon.is_valid or polygon.area <= OVERLAP_TOLERANCE:
            raise t.error(given[0], f"must be a simple polygon with an area ({explain_validity(polygon)})")
        ring = list(orient(Polygon(polygon.exterior), 1.0).exterior.coords)[:-1]
        out.append(Obstacle(id=obstacle_id, kind=kind, outline=tuple((float(x), float(y)) for x, y in ring),
                            stiffness=t.number("stiffness", math.inf, gt=0.0, le=MAX_STIFFNESS)))
    return tuple(out)


def _points(t: _Table, key: str, minimum: int) -> list[Point]:
    """``t[key]``: an array of at least ``minimum`` global [x, y] points."""
    raw = t.data[key]
    if not isinstance(raw, list) or len(raw) < minimum:
        raise t.error(key, f"must be an array of at least {minimum} [x, y] points")
    return [_check_point(t.path, f"{t.field(key)}[{j}]", p, abs_le=MAX_COORDINATE) for j, p in enumerate(raw)]


def _check_obstacles(path: str, vehicles: Sequence[VehicleSpec], obstacles: Sequence[Obstacle]) -> None:
    """Obstacle ids unique among all ids; no vehicle inside an obstacle at t = 0."""
    ids = {v.id: "vehicles" for v in vehicles}
    for i, o in enumerate(obstacles):
        if o.id in ids:
            raise SceneError(path, f"obstacles[{i}].id", f"duplicate id {o.id!r} (also in {ids[o.id]})")
        ids[o.id] = "obstacles"
        for v in vehicles:
            area = geo.overlap_area(geo.to_world(v.outline, v.position, v.heading_deg), o.outline)
            if area > OVERLAP_TOLERANCE:
                raise SceneError(path, f"obstacles[{i}]", f"{v.id!r} overlaps obstacle {o.id!r} at t = 0 by {area:.3g} m^2")


def _wheel_state(t: _Table, key: str, value: object, field: str) -> str | float:
    """One wheel state: "unlocked", "locked" or a braking fraction 0..1."""
    if isinstance(value, str):
        if value not in ("unlocked", "locked"):
            raise SceneError(t.path, field, f"unknown wheel state {value!r}"
                             + _did_you_mean(value, ("unlocked", "locked")) + " or a braking fraction 0..1")
        return value
    return _check_number(t.path, field, value, ge=0.0, le=1.0)


def _read_wheels(t: _Table) -> tuple:
    """``wheels``: one state for all four, or a table ``{all, front_left, ...}``."""
    if not t.has("wheels"):
        return ("unlocked",) * 4
    raw, field = t.data["wheels"], t.field("wheels")
    if not isinstance(raw, dict):
        return (_wheel_state(t, "wheels", raw, field),) * 4
    wt = _Table(t.path, field, raw)
    wt.check_keys(_WHEEL_KEYS)
    default = _wheel_state(wt, "all", raw["all"], wt.field("all")) if "all" in raw else "unlocked"
    return tuple(_wheel_state(wt, w, raw[w], wt.field(w)) if w in raw else default for w in WHEELS)


def _read_inputs(t: _Table) -> tuple:
    """``inputs``: rows ``[t, steer_deg, brake]``, times strictly increasing."""
    if not t.has("inputs"):
        return ()
    raw, field = t.data["inputs"], t.field("inputs")
    if not isinstance(raw, list) or not raw:
        raise t.error("inputs", "must be a non-empty array of [t, steer_deg, brake] rows")
    rows = []
    for i, row in enumerate(raw):
        name = f"{field}[{i}]"
        if not isinstance(row, list) or len(row) != 3:
            raise SceneError(t.path, name, "must be a row [t, steer_deg, brake] of three numbers")
        time = _check_number(t.path, f"{name}[0]", row[0], ge=0.0, le=MAX_DURATION)
        steer = _check_number(t.path, f"{name}[1]", row[1], abs_le=90.0)
        brake = _check_number(t.path, f"{name}[2]", row[2], ge=0.0, le=1.0)
        if rows and not time > rows[-1][0]:
            raise SceneError(t.path, f"{name}[0]", f"times must increase, got {_show(row[0])} after {_show(rows[-1][0])}")
        rows.append((time, steer, brake))
    return tuple(rows)


def _read_tire(t: _Table) -> tuple[str, tuple]:
    """``tire_model`` (a registered name) and ``tire_params`` (checked by building the model)."""
    from recon.tires import TIRE_MODELS, TireParameterError, get_tire_model

    name = t.string("tire_model", "linear")
    if name not in TIRE_MODELS.names():
        raise t.error("tire_model", f"unknown tire model {name!r}" + _did_you_mean(name, TIRE_MODELS.names()))
    params = t.data.get("tire_params", {})
    if not isinstance(params, dict):
        raise t.error("tire_params", f"must be a table of numbers, got {_type_name(params)}")
    try:
        get_tire_model(name, dict(params))
    except TireParameterError as exc:
        raise t.error("tire_params", str(exc)) from None
    return name, tuple(sorted((k, float(v)) for k, v in params.items()))


def _read_after_impact(t: _Table) -> AfterImpact | None:
    """The optional ``[vehicles.after_impact]`` table (needs the four-wheel model)."""
    if not t.has("after_impact"):
        return None
    a = t.table("after_impact", _AFTER_IMPACT_KEYS)
    if a.has("wheels"):
        raw = a.data["wheels"]
        if isinstance(raw, dict):
            raise a.error("wheels", "give one state for all four here; name single wheels as front_left = ... etc.")
        base = _wheel_state(a, "wheels", raw, a.field("wheels"))
        wheels = [base] * 4
    else:
        wheels = [None] * 4
    for k, w in enumerate(WHEELS):
        if a.has(w):
            wheels[k] = _wheel_state(a, w, a.data[w], a.field(w))
    damage = a.string("wheel_damage", "off")
    if damage not in ("off", "auto"):
        raise a.error("wheel_damage", f"unknown value {damage!r}" + _did_you_mean(damage, ("off", "auto")))
    return AfterImpact(
        wheels=tuple(wheels),
        rolling_resistance=a.number("rolling_resistance", 0.0, ge=0.0, le=1.0),
        steer_deg=a.number("steer_deg", None, abs_le=90.0),
        drag=a.number("drag", 0.0, ge=0.0, le=2.0),
        wheel_damage=damage,
        jam_distance=a.number("jam_distance", 0.1, gt=0.0, le=2.0),
        inputs=_read_inputs(a),
    )


def _read_chassis(t: _Table, length: float, width: float) -> Chassis | None:
    """The four-wheel model's keys; None when the vehicle gives no ``wheelbase``."""
    if not t.has("wheelbase"):
        for key in _CHASSIS_KEYS:
            if t.has(key):
                raise t.error("wheelbase", f"missing: {key} needs the four-wheel model, give wheelbase [m]")
        return None
    wheelbase = t.number("wheelbase", gt=0.0, le=length)
    track_front = t.number("track_front", TRACK_FRACTION * width, gt=0.0, le=width)
    track_rear = t.number("track_rear", TRACK_FRACTION * width, gt=0.0, le=width)
    cg_front = t.number("cg_to_front_axle", 0.5 * wheelbase, gt=0.0)
    if not cg_front < wheelbase:
        raise t.error("cg_to_front_axle", f"must be < wheelbase ({_limit(wheelbase)} m), got {_show(cg_front)}")
    tire_model, tire_params = _read_tire(t)
    cg_height = t.number("cg_height", None, gt=0.0, le=MAX_CG_HEIGHT)
    if cg_height is None and t.has("roll_share_front"):
        raise t.error("roll_share_front", "only with cg_height [m] (the lateral load transfer needs the CG height)")
    return Chassis(
        wheelbase=wheelbase,
        track_front=track_front,
        track_rear=track_rear,
        cg_to_front_axle=cg_front,
        wheels=_read_wheels(t),
        rolling_resistance=t.number("rolling_resistance", 0.01, ge=0.0, le=1.0),
        steer_deg=t.number("steer_deg", 0.0, abs_le=90.0),
        tire_model=tire_model,
        tire_params=tire_params,
        inputs=_read_inputs(t),
        cg_height=cg_height,
        roll_share_front=t.number("roll_share_front", 0.5, ge=0.0, le=1.0),
    )


@dataclass(frozen=True)
class _Draft:
    """A vehicle as read, before ``[placement]`` fills in its pose and its speed becomes a velocity."""

    table: _Table
    id: str
    mass: float
    yaw_inertia: float
    length: float
    width: float
    stiffness: float
    position: Point | None
    heading_deg: float | None
    speed: float | None
    velocity: Point | None
    yaw_rate_deg_s: float
    outline: tuple[Point, ...]
    chassis: Chassis | None = None
    after_impact: AfterImpact | None = None
    inputs: dict = dataclass_field(default_factory=dict)  #: files read for it: {path as written: sha256}

    @property
    def body_outline(self) -> tuple[Point, ...]:
        """The outline the vehicle will have (the rectangle when none is given)."""
        return self.outline or rectangle_outline(self.length, self.width)


def _read_outline(t: _Table) -> tuple[Point, ...]:
    """The optional ``outline``: a simple CCW polygon around the CG (a CW one is reversed)."""
    if not t.has("outline"):
        return ()
    field, raw = t.field("outline"), t.data["outline"]
    if not isinstance(raw, list):
        raise t.error("outline", f"must be an array of [x, y] points, got {_type_name(raw)}")
    if len(raw) > MAX_OUTLINE_POINTS:
        raise t.error("outline", f"must have at most {MAX_OUTLINE_POINTS} points, got {len(raw)}")
    points = [_check_point(t.path, f"{field}[{i}]", p, abs_le=MAX_LENGTH) for i, p in enumerate(raw)]
    if len(points) > 1 and points[0] == points[-1]:
        points.pop()  # an explicitly closed ring
    if len(points) < 3:
        raise t.error("outline", f"must have at least 3 distinct points, got {len(points)}")
    _check_polygon(t, points)
    if geo.signed_area(points) < 0.0:
        points.reverse()
    return tuple(points)


def _check_polygon(t: _Table, points: list[Point]) -> None:
    """A simple polygon with nonzero area and the CG (0, 0) strictly inside."""
    ring = LinearRing(points)
    polygon = Polygon(ring)
    if not ring.is_simple or not polygon.is_valid:
        raise t.error("outline", f"must be a simple polygon, its edges cross or touch ({explain_validity(polygon)})")
    if polygon.area <= OVERLAP_TOLERANCE:
        raise t.error("outline", "must enclose a nonzero area")
    if not polygon.contains(ShapelyPoint(0.0, 0.0)):
        raise t.error("outline", "must contain the CG (0, 0) strictly inside (body axes: x forward, y left)")


def _read_mesh(t: _Table) -> tuple[tuple[Point, ...], dict[str, str]]:
    """The outline from ``mesh`` (the footprint of a mesh file, see :mod:`recon.scene.mesh`) and
    ``{mesh as written: sha256 of the file}``; ``((), {})`` without."""
    if not t.has("mesh"):
        for key in _MESH_KEYS:
            if t.has(key):
                raise t.error(key, 'only with mesh = "FILE" (a 3-D mesh of the vehicle)')
        return (), {}
    if t.has("outline"):
        raise t.error(None, "give mesh or outline, not both")
    # relative to the scene file's folder; a scene built in code ("<scene>") resolves from the cwd
    path = Path(t.path).parent / t.string("mesh")
    units = t.string("mesh_units", "m")
    try:
        data = read_mesh_file(path)  # read once: the digest is of the bytes the footprint comes from
        outline = mesh_footprint(
            path,
            units=units,
            up_axis=t.string("mesh_up_axis", "+z"),
            forward_axis=t.string("mesh_forward_axis", "+x"),
            cg=t.point("mesh_cg", None, abs_le=MAX_LENGTH),
            data=data,
        )
    except MeshError as err:
        raise t.error(err.field, err.reason) from None
    xmin, ymin, xmax, ymax = geo.bounding_box(outline)
    if not max(xmax - xmin, ymax - ymin) <= MAX_LENGTH:
        raise t.error("mesh", f"its footprint is {xmax - xmin:g} x {ymax - ymin:g} m, more than "
                      f"{_limit(MAX_LENGTH)} m: check mesh_units (now {units!r})")
    return outline, {t.string("mesh"): hashlib.sha256(data).hexdigest()}


def _read_size(t: _Table, key: str, mesh_outline: tuple[Point, ...]) -> float:
    """``length`` or ``width``: required without a mesh; with one, from its footprint (or checked against it)."""
    if not mesh_outline:
        return t.number(key, gt=0.0, le=MAX_LENGTH)
    xmin, ymin, xmax, ymax = geo.bounding_box(mesh_outline)
    size = xmax - xmin if key == "length" else ymax - ymin
    given = t.number(key, None, gt=0.0, le=MAX_LENGTH)
    if given is None:
        return size
    if not abs(given - size) <= MESH_SIZE_TOLERANCE * size:
        raise t.error(key, f"must agree with the mesh footprint's {key} ({size:.3f} m) within "
                      f"{MESH_SIZE_TOLERANCE:.0%}, got {_show(given)}; or leave it out")
    return given


def _read_vehicle(doc: _Table, index: int, raw: object) -> _Draft:
    """One ``[[vehicles]]`` entry."""
    name = f"vehicles[{index}]"
    if not isinstance(raw, dict):
        raise SceneError(doc.path, name, f"must be a table, got {_type_name(raw)}")
    t = _Table(doc.path, name, raw)
    t.check_keys(_VEHICLE_KEYS)
    vehicle_id = t.string("id")
    if t.has("speed") == t.has("velocity"):
        reason = "give speed or velocity, not both" if t.has("speed") else "give speed or velocity"
        raise t.error(None, reason)
    velocity = t.point("velocity", None, abs_le=MAX_SPEED)
    if velocity is not None and not math.hypot(*velocity) <= MAX_SPEED:
        raise t.error("velocity", f"speed must be <= {_limit(MAX_SPEED)} m/s, got {math.hypot(*velocity):g}")
    mesh_outline, inputs = _read_mesh(t)
    length = _read_size(t, "length", mesh_outline)
    width = _read_size(t, "width", mesh_outline)
    return _Draft(
        table=t,
        id=vehicle_id,
        mass=t.number("mass", gt=0.0, le=MAX_MASS),
        yaw_inertia=t.number("yaw_inertia", gt=0.0, le=MAX_YAW_INERTIA),
        length=length,
        width=width,
        stiffness=t.number("stiffness", gt=0.0, le=MAX_STIFFNESS),
        position=t.point("position", None, abs_le=MAX_COORDINATE),
        heading_deg=t.number("heading_deg", None),
        speed=t.number("speed", None, abs_le=MAX_SPEED),
        velocity=velocity,
        yaw_rate_deg_s=t.number("yaw_rate_deg_s", 0.0, abs_le=MAX_YAW_RATE),
        outline=mesh_outline or _read_outline(t),
        chassis=_read_chassis(t, length, width),
        after_impact=_read_after_impact(t),
        inputs=inputs,
    )


def _read_vehicles(doc: _Table) -> list[_Draft]:
    """All ``[[vehicles]]``: at least one, ids unique."""
    raw = doc.data.get("vehicles")
    if raw is None:
        raise doc.error("vehicles", "missing: give at least one [[vehicles]] table")
    if not isinstance(raw, list):
        raise doc.error("vehicles", f"must be an array of tables [[vehicles]], got {_type_name(raw)}")
    if not raw:
        raise doc.error("vehicles", "must list at least one vehicle")
    drafts = [_read_vehicle(doc, i, v) for i, v in enumerate(raw)]
    seen: dict[str, int] = {}
    for i, draft in enumerate(drafts):
        if draft.id in seen:
            raise draft.table.error("id", f"duplicate id {draft.id!r} (also vehicles[{seen[draft.id]}])")
        seen[draft.id] = i
    return drafts


def _read_placement(doc: _Table, drafts: Sequence[_Draft]) -> Placement | None:
    """The optional ``[placement]`` table, checked against the vehicle ids."""
    if "placement" not in doc.data:
        return None
    t = doc.table("placement", _PLACEMENT_KEYS)
    ids = [d.id for d in drafts]
    striking, struck = t.string("striking"), t.string("struck")
    for key, value in (("striking", striking), ("struck", struck)):
        if value not in ids:
            raise t.error(key, f"unknown vehicle {value!r}" + _did_you_mean(value, ids))
    if striking == struck:
        raise t.error("struck", f"must differ from placement.striking (both {striking!r})")
    configuration = t.choice("configuration", geo.CONFIGURATIONS) if t.has("configuration") else "corner-to-side"
    if configuration != "corner-to-side":
        return _read_sliding_placement(t, configuration, striking, struck)
    return Placement(
        striking=striking,
        corner=t.choice("corner", tuple(geo.CORNERS)),
        struck=struck,
        side=t.choice("side", geo.SIDES),
        offset=t.number("offset", 0.0, abs_le=MAX_LENGTH),
        angle_deg=t.number("angle_deg"),
    )


def _read_sliding_placement(t: _Table, configuration: str, striking: str, struck: str) -> Placement:
    """``front-to-front``, ``front-to-rear`` or ``side-swipe``: no corner; side and angle per configuration."""
    if t.has("corner"):
        raise t.error("corner", f"not used by configuration {configuration!r}")
    if configuration == "side-swipe":
        side = t.choice("side", geo.SWIPE_SIDES)
    else:
        side = "front" if configuration == "front-to-front" else "rear"
        if t.has("side"):
            raise t.error("side", f"not used by configuration {configuration!r} (the struck side is its {side})")
    offset = t.number("offset", 0.0, abs_le=MAX_LENGTH)
    angle = t.number("angle_deg", geo.DEFAULT_ANGLES[configuration])
    wrapped = abs((angle + 180.0) % 360.0 - 180.0)  # |angle| folded into 0 .. 180
    if configuration == "front-to-front" and not wrapped > 90.0:
        raise t.error("angle_deg", f"front-to-front needs the fronts facing each other, 90 < |angle_deg| <= 180 "
                                   f"(180 is head-on), got {_show(angle)}")
    if configuration == "front-to-rear" and not wrapped < 90.0:
        raise t.error("angle_deg", f"front-to-rear needs both vehicles heading the same way, |angle_deg| < 90 "
                                   f"(0 is straight behind), got {_show(angle)}")
    return Placement(striking=striking, corner="", struck=struck, side=side, offset=offset, angle_deg=angle,
                     configuration=configuration)


# --------------------------------------------------------------------------- resolution


def _pose(draft: _Draft, placed: dict[str, tuple[Point, float]]) -> tuple[Point, float]:
    """Position and heading of a vehicle: given in the file, or computed by ``[placement]``."""
    t = draft.table
    if draft.id in placed:
        for key in ("position", "heading_deg"):
            if t.has(key):
                raise t.error(key, "computed by [placement]; remove it")
        return placed[draft.id]
    for key in ("position", "heading_deg"):
        if not t.has(key):
            raise t.error(key, "missing required key")
    assert draft.position is not None and draft.heading_deg is not None
    return draft.position, draft.heading_deg


def _place(doc: _Table, placement: Placement | None, drafts: Sequence[_Draft]) -> dict[str, tuple[Point, float]]:
    """The pose ``[placement]`` computes for the striking vehicle (empty without placement)."""
    if placement is None:
        return {}
    by_id = {d.id: d for d in drafts}
    struck = by_id[placement.struck]
    position, heading = _pose(struck, {})
    if placement.configuration != "corner-to-side":
        try:
            pose = geo.place_sliding(by_id[placement.striking].body_outline, struck.body_outline, position, heading,
                                     side=placement.side, offset=placement.offset, angle_deg=placement.angle_deg)
        except ValueError as err:
            raise SceneError(doc.path, "placement.offset", f"{err}; reduce |offset|") from None
        return {placement.striking: pose}
    lo, hi = geo.side_range(struck.body_outline, placement.side)
    if not lo <= placement.offset <= hi:
        raise SceneError(
            doc.path,
            "placement.offset",
            f"must lie within the {placement.side} side of {struck.id!r} "
            f"({_limit(lo)} .. {_limit(hi)} m), got {_show(placement.offset)}",
        )
    pose = geo.place_striking(
        by_id[placement.striking].body_outline,
        struck.body_outline,
        position,
        heading,
        corner=placement.corner,
        side=placement.side,
        offset=placement.offset,
        angle_deg=placement.angle_deg,
    )
    return {placement.striking: pose}


def _velocity(draft: _Draft, heading_deg: float) -> Point:
    """Initial CG velocity: given, or ``speed`` along the heading."""
    if draft.velocity is not None:
        return draft.velocity
    assert draft.speed is not None
    ux, uy = geo.rotate((1.0, 0.0), heading_deg)
    return (draft.speed * ux, draft.speed * uy)


def _build(draft: _Draft, placed: dict[str, tuple[Point, float]]) -> VehicleSpec:
    """The resolved :class:`VehicleSpec` of a draft."""
    position, heading = _pose(draft, placed)
    return VehicleSpec(
        id=draft.id,
        mass=draft.mass,
        yaw_inertia=draft.yaw_inertia,
        length=draft.length,
        width=draft.width,
        stiffness=draft.stiffness,
        position=position,
        heading_deg=heading,
        velocity=_velocity(draft, heading),
        yaw_rate_deg_s=draft.yaw_rate_deg_s,
        outline=draft.outline,
        chassis=draft.chassis,
        after_impact=draft.after_impact,
    )


def _check_overlaps(path: str, vehicles: Sequence[VehicleSpec], placement: Placement | None) -> None:
    """No two vehicles may overlap at t = 0 (touching is fine)."""
    worlds = [geo.to_world(v.outline, v.position, v.heading_deg) for v in vehicles]
    for i, a in enumerate(vehicles):
        for j in range(i + 1, len(vehicles)):
            b = vehicles[j]
            area = geo.overlap_area(worlds[i], worlds[j])
            if area <= OVERLAP_TOLERANCE:
                continue
            if placement is not None and {a.id, b.id} == {placement.striking, placement.struck}:
                raise SceneError(
                    path,
                    "placement.angle_deg",
                    f"the striking vehicle overlaps {placement.struck!r} at first contact "
                    f"({area:.3g} m^2); choose another angle or corner",
                )
            raise SceneError(path, "vehicles", f"{a.id!r} and {b.id!r} overlap at t = 0 by {area:.3g} m^2")


# --------------------------------------------------------------------------- public


def scene_from_dict(data: dict[str, Any], path: str = "<scene>") -> Scene:
    """Validate a parsed scene document and resolve it into a :class:`Scene`.

    Parameters
    ----------
    data : dict
        The document as :func:`tomllib.loads` returns it (not modified).
    path : str, optional
        Name used in error messages and stored as ``Scene.path``.

    Returns
    -------
    Scene
        Defaults filled in, ``[placement]`` resolved into the striking vehicle's pose, speeds
        turned into velocities, outlines counter-clockwise. ``sha256`` is ``""``; ``inputs`` has
        the sha256 of every mesh file read.

    Raises
    ------
    SceneError
        On the first problem found, naming the field.

    Examples
    --------
    >>> car = {"mass": 1200, "yaw_inertia": 1800, "length": 4.0, "width": 1.8,
    ...        "stiffness": 350e3, "heading_deg": 0, "speed": 10}
    >>> scene = scene_from_dict({"scene": {"name": "demo"}, "vehicles": [
    ...     dict(car, id="a", position=[0, 0]), dict(car, id="b", position=[10, 0])]})
    >>> scene.vehicle("a").velocity
    (10.0, 0.0)
    """
    path = str(path)
    if not isinstance(data, dict):
        raise SceneError(path, "scene", f"the document must be a table, got {_type_name(data)}")
    doc = _Table(path, "", data)
    doc.check_keys(_TOP_KEYS)
    if "scene" not in data:
        raise doc.error("scene", "missing: give a [scene] table with a name")
    head = doc.table("scene", _SCENE_KEYS)
    name = head.string("name")
    description = head.string("description", "", nonempty=False)
    impact = _read_impact(doc)
    simulation = _read_simulation(doc)
    road = _read_road(doc)
    drafts = _read_vehicles(doc)
    placement = _read_placement(doc, drafts)
    placed = _place(doc, placement, drafts)
    vehicles = tuple(_build(d, placed) for d in drafts)
    _check_overlaps(path, vehicles, placement)
    obstacles = _read_obstacles(doc)
    _check_obstacles(path, vehicles, obstacles)
    evidence = read_evidence(data, path, [v.id for v in vehicles])
    unknowns = read_unknowns(data, path)
    return Scene(
        name=name,
        vehicles=vehicles,
        impact=impact,
        simulation=simulation,
        road=road,
        obstacles=obstacles,
        evidence=evidence,
        unknowns=unknowns,
        description=description,
        placement=placement,
        path=path,
        inputs=tuple(sorted({name: digest for d in drafts for name, digest in d.inputs.items()}.items())),
    )


def _syntax_error(path: str, text: str, err: tomllib.TOMLDecodeError) -> SceneError:
    """A TOML decode error as ``syntax error: line L column C: message``."""
    message = str(err).splitlines()[0] if str(err) else "invalid TOML"
    found = re.search(r"\s*\(at line (\d+), column (\d+)\)$", message)
    if found:
        line, column = found.group(1), found.group(2)
        message = message[: found.start()]
    else:
        message = re.sub(r"\s*\(at end of document\)$", "", message)
        lines = text.split("\n")
        line, column = str(len(lines)), str(len(lines[-1]) + 1)
    return SceneError(path, "toml", f"syntax error: line {line} column {column}: {message}")


def _read_bytes(path: str | PathLike[str]) -> bytes:
    """The file's bytes, or a SceneError naming ``file``."""
    name = str(path)
    try:
        with open(path, "rb") as handle:
            return handle.read()
    except FileNotFoundError:
        raise SceneError(name, "file", "not found") from None
    except IsADirectoryError:
        raise SceneError(name, "file", "is a directory, not a scene file") from None
    except PermissionError:
        raise SceneError(name, "file", "permission denied") from None
    except OSError as err:
        raise SceneError(name, "file", f"cannot be read ({err.strerror or type(err).__name__})") from None


def load_scene(path: str | PathLike[str]) -> Scene:
    """Read, validate and resolve a TOML scene file.

    Parameters
    ----------
    path : str or path-like
        The scene file. ``Scene.path`` is ``str(path)``, as given.

    Returns
    -------
    Scene
        See :func:`scene_from_dict`; ``sha256`` is the hex digest of the file's bytes.

    Raises
    ------
    SceneError
        The file cannot be read (field ``file``), is not valid TOML (field ``toml``) or does not
        describe a valid scene (the offending field).
    """
    data, sha256 = read_document(path)
    return replace(scene_from_dict(data, str(path)), sha256=sha256)


def read_document(path: str | PathLike[str]) -> tuple[dict, str]:
    """A scene file parsed but not validated: ``(document, sha256 of its bytes)``.

    SceneError for an unreadable file (field ``file``) or bad TOML (field ``toml``).
    """
    name = str(path)
    raw = _read_bytes(path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise SceneError(name, "file", f"not valid UTF-8 (byte {err.start})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise _syntax_error(name, text, err) from None
    return data, hashlib.sha256(raw).hexdigest()
