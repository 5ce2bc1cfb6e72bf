"""Scene files: TOML text -> validated, fully resolved :class:`~recon.scene.model.Scene`.

The keys, types, units, defaults and bounds of every table are declared once in
:mod:`recon.scene.fields` and read by :mod:`recon.scene.reader`; this module adds the rules
between keys (``speed`` or ``velocity``, ``mesh`` or ``outline``, ``[placement]``, overlaps),
the vehicle files of ``use = "..."``, and builds the :class:`Scene`.

Loading only parses data (``tomllib``); it never executes anything from the file. Every problem
is a :class:`~recon.errors.SceneError` whose one-line message names the file, the field and the
reason, e.g. ``scenes/x.toml: vehicles[1].mass: must be > 0, got -1200``.

Field names in messages are dotted paths with 0-based array indices: ``scene.name``,
``impact.dt``, ``vehicles[0].mass``, ``vehicles[0].outline[2][1]``, ``placement.angle_deg``.
A problem with a whole table names the table (``vehicles[1]``, ``vehicles``), and a TOML syntax
error names ``toml``; an unreadable file names ``file``.

Input files are read only if they are regular files and no larger than their cap
(:data:`recon.scene.document.MAX_SCENE_BYTES`, :data:`MAX_VEHICLE_FILE_BYTES`; meshes: :mod:`recon.scene.mesh`).
"""

from __future__ import annotations

import hashlib
import math
import os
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
from recon.scene import fields as F
from recon.scene import placement as geo
from recon.scene.document import parse_toml, read_document
from recon.scene.evidence import read_evidence, read_unknowns
from recon.scene.files import FileProblem, read_regular_file
from recon.scene.mesh import MeshError, mesh_footprint, read_mesh_file
from recon.scene.model import (
    AfterImpact,
    Axle,
    Chassis,
    Engagement,
    Hitch,
    FrictionZone,
    ImpactSettings,
    Obstacle,
    Placement,
    PreImpact,
    Road,
    Scene,
    SimulationSettings,
    VehicleSpec,
    combinations,
    rectangle_outline,
)
from recon.scene.plausibility import estimate_yaw_inertia, vehicle_warnings
from recon.scene.reader import Doc, Origin, did_you_mean, finish_table, limit, read_table, resolve_wheels, show, type_name

__all__ = ["load_scene", "scene_from_dict", "SceneCache"]

Point = tuple[float, float]

#: Intersection area above which two vehicles overlap [m^2]; touching (zero area) is allowed.
OVERLAP_TOLERANCE = geo.TOUCH_AREA
#: a pole's circle as a regular polygon of this many sides
POLE_SEGMENTS = 48
#: default track as a fraction of the vehicle's width, when a chassis gives none
TRACK_FRACTION = 0.85
#: ``length`` and ``width``, when given with ``mesh`` or ``outline``, must match its size within this fraction
SIZE_TOLERANCE = 0.05
MESH_SIZE_TOLERANCE = SIZE_TOLERANCE
#: vehicle files larger than this are refused [bytes]
MAX_VEHICLE_FILE_BYTES = 1024 * 1024


# --------------------------------------------------------------------------- the parts read before


class SceneCache:
    """What :func:`scene_from_dict` read and checked in documents before, for the next one.

    A fit or Monte Carlo study validates one document per trial, each the problem's document
    with the unknowns set (:func:`recon.scene.overrides.apply_overrides` with ``share=True``:
    the parts no unknown reaches are the very objects of the problem's document). With a cache,
    ``scene_from_dict`` reads again only the parts that are other objects than last time (the
    tables an unknown changed, with every check a hand-written scene gets, and the same
    messages), runs again only the checks between tables whose inputs changed (overlaps,
    placement, obstacles, the contact configuration), and reads each vehicle file and mesh once
    (again if the file changes on disk). The scene is the one a fresh read gives
    (``tests/test_trial_scenes.py``).

    A part is recognised by identity: a document given with a cache must not be changed in
    place afterwards.
    """

    def __init__(self) -> None:
        self._parts: dict[object, tuple[tuple, object, object]] = {}
        self._values: dict[str, tuple[object, object]] = {}
        self._files: dict[tuple, object] = {}

    def part(self, key: object, sources: tuple, build, inputs: object = None):  # type: ignore[no-untyped-def]
        """``build()``, or what it gave last time for ``key`` if every one of ``sources`` (parts
        of the document) is the object it was then and ``inputs`` equal the inputs then."""
        hit = self._parts.get(key)
        if hit is not None and len(hit[0]) == len(sources) and all(a is b for a, b in zip(hit[0], sources)) \
                and hit[2] == inputs:
            return hit[1]
        value = build()
        self._parts[key] = (sources, value, inputs)
        return value

    def value(self, key: str, inputs: object, compute):  # type: ignore[no-untyped-def]
        """``compute()`` (a function of ``inputs`` alone), or what it gave last time for ``key`` if
        ``inputs`` equal the inputs then; a check that raises is run again (nothing is kept)."""
        known = self._values.get(key)
        if known is not None and known[0] == inputs:
            return known[1]
        out = compute()
        self._values[key] = (inputs, out)
        return out

    def file(self, kind: str, path: Path, params: tuple, read):  # type: ignore[no-untyped-def]
        """``read()`` of a file, once while the file stays as it was (its stat) for these ``params``."""
        try:
            info = os.stat(path)
            stamp: tuple | None = (info.st_ino, info.st_size, info.st_mtime_ns)
        except OSError:
            stamp = None  # the read says why
        key = (kind, str(path), params, stamp)
        if stamp is not None and key in self._files:
            return self._files[key]
        value = read()
        if stamp is not None:
            self._files[key] = value
        return value


class _NoCache(SceneCache):
    """Every part read and every check run (a plain :func:`scene_from_dict`)."""

    def part(self, key, sources, build, inputs=None):  # type: ignore[no-untyped-def]
        return build()

    def value(self, key, inputs, compute):  # type: ignore[no-untyped-def]
        return compute()

    def file(self, kind, path, params, read):  # type: ignore[no-untyped-def]
        return read()


_NO_CACHE = _NoCache()


# --------------------------------------------------------------------------- tables


def _sub(doc: Doc, key: str) -> Doc:
    """A top-level table (empty if absent), ``must be a table [key]`` otherwise."""
    value = doc.data.get(key, {})
    if not isinstance(value, dict):
        raise doc.error(key, f"must be a table [{key}], got {type_name(value)}")
    return doc.sub(key, value)


def _read_impact(doc: Doc) -> ImpactSettings:
    """The ``[impact]`` table."""
    values = read_table(_sub(doc, "impact"), F.IMPACT)
    return ImpactSettings(**values)


def _read_simulation(doc: Doc) -> SimulationSettings:
    """The ``[simulation]`` table."""
    return SimulationSettings(**read_table(_sub(doc, "simulation"), F.SIMULATION))


def _array(doc: Doc, key: str, what: str) -> list:
    """An array of tables (``[]`` if absent), each entry checked to be a table by the caller."""
    raw = doc.data.get(key, [])
    if not isinstance(raw, list):
        raise doc.error(key, f"must be an array of tables [[{what}]], got {type_name(raw)}")
    return raw


def _entry(doc: Doc, key: str, index: int, item: object) -> Doc:
    name = f"{doc.field(key)}[{index}]"
    if not isinstance(item, dict):
        raise SceneError(doc.file(key), name, f"must be a table, got {type_name(item)}")
    return Doc(doc.file(key), name, item)


def _read_road(doc: Doc) -> Road:
    """The ``[road]`` table: default friction, gravity, friction zones."""
    t = _sub(doc, "road")
    values = read_table(t, F.ROAD, skip=("zones",))
    zones = []
    for i, z in enumerate(_array(t, "zones", "road.zones")):
        zt = _entry(t, "zones", i, z)
        zone = read_table(zt, F.ZONES)
        polygon = Polygon(zone["polygon"])
        if not polygon.is_valid or polygon.area <= 0.0:
            raise zt.error("polygon", f"must be a simple polygon with an area ({explain_validity(polygon)})")
        zones.append(FrictionZone(polygon=tuple(zone["polygon"]), mu=zone["mu"], name=zone["name"]))
    return Road(mu=values["mu"], gravity=values["gravity"], zones=tuple(zones))


def _read_obstacles(doc: Doc) -> tuple[Obstacle, ...]:
    """``[[obstacles]]``: walls, poles and barriers that never move.

    Geometry: ``polygon`` (global), or ``center`` and ``radius`` (a pole), or ``polyline`` and
    ``thickness`` (a wall or kerb line, the band of that width centred on the line).
    ``stiffness`` absent means rigid.
    """
    out = []
    for i, item in enumerate(_array(doc, "obstacles", "obstacles")):
        t = _entry(doc, "obstacles", i, item)
        v = read_table(t, F.OBSTACLES)
        given = [k for k in ("polygon", "center", "polyline") if t.has(k)]
        if len(given) != 1:
            raise t.error(None, "give exactly one geometry: polygon, center and radius, or polyline and thickness"
                          + (f" (got {', '.join(given)})" if given else ""))
        if given[0] == "polygon":
            polygon = Polygon(v["polygon"])
        elif given[0] == "center":
            if v["radius"] is None:
                raise t.error("radius", "missing required key")
            (cx, cy), radius = v["center"], v["radius"]
            angles = [2.0 * math.pi * k / POLE_SEGMENTS for k in range(POLE_SEGMENTS)]
            polygon = Polygon([(cx + radius * math.cos(a), cy + radius * math.sin(a)) for a in angles])
        else:
            if v["thickness"] is None:
                raise t.error("thickness", "missing required key")
            polygon = LineString(v["polyline"]).buffer(0.5 * v["thickness"], cap_style="flat", join_style="mitre")
            if polygon.geom_type != "Polygon":
                raise t.error("polyline", "must not cross itself")
        if not polygon.is_valid or polygon.area <= OVERLAP_TOLERANCE:
            raise t.error(given[0], f"must be a simple polygon with an area ({explain_validity(polygon)})")
        ring = list(orient(Polygon(polygon.exterior), 1.0).exterior.coords)[:-1]
        stiffness = math.inf if v["stiffness"] is None else v["stiffness"]
        out.append(Obstacle(id=v["id"], kind=v["kind"], outline=tuple((float(x), float(y)) for x, y in ring),
                            stiffness=stiffness))
    return tuple(out)


def _read_engaged(doc: Doc, vehicles: Sequence[VehicleSpec], obstacles: Sequence[Obstacle]) -> tuple[Engagement, ...]:
    """``[[engaged]]``: pairs of known vehicles (not obstacles), each vehicle in at most one pair.

    One pair per vehicle is the rule: a weld joins exactly two bodies, and a vehicle welded to two
    others (a chain of three) is not modelled.
    """
    ids = [v.id for v in vehicles]
    obstacle_ids = {o.id for o in obstacles}
    seen: dict[str, int] = {}
    out = []
    for i, item in enumerate(_array(doc, "engaged", "engaged")):
        t = _entry(doc, "engaged", i, item)
        v = read_table(t, F.ENGAGED)
        pair = v["vehicles"]
        for n, vid in enumerate(pair):
            where = f"{t.field('vehicles')}[{n}]"
            if vid in obstacle_ids:
                raise SceneError(t.file("vehicles"), where, f"{vid!r} is an obstacle; only vehicles can be engaged")
            if vid not in ids:
                close = did_you_mean(vid, ids)
                hint = close if close.startswith(" (") else f"; known: {', '.join(ids)}"
                raise SceneError(t.file("vehicles"), where, f"unknown vehicle {vid!r}{hint}")
            if vid in seen:
                raise SceneError(t.file("vehicles"), where, f"{vid!r} is already engaged in engaged[{seen[vid]}]; a "
                                                            f"vehicle may be in one engaged pair only")
            seen[vid] = i
        out.append(Engagement(vehicles=(pair[0], pair[1]), release_force=v["release_force"]))
    return tuple(out)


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


# --------------------------------------------------------------------------- vehicles


@dataclass(frozen=True)
class _Draft:
    """A vehicle as read, before ``[placement]`` fills in its pose and its speed becomes a velocity."""

    table: Doc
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
    pre_impact: PreImpact | None = None
    hitch: Hitch | None = None
    inputs: dict = dataclass_field(default_factory=dict)  #: files read for it: {path as written: sha256}
    estimated: tuple[str, ...] = ()  #: keys whose values recon estimated
    given: frozenset = frozenset()  #: the keys written for it (scene or vehicle file)
    sources: tuple[tuple[str, str], ...] = ()  #: (key, "scene" or the vehicle file as written) of each key written

    @property
    def body_outline(self) -> tuple[Point, ...]:
        """The outline the vehicle will have (the rectangle when none is given)."""
        return self.outline or rectangle_outline(self.length, self.width)


def _check_polygon(t: Doc, points: list[Point]) -> None:
    """A simple polygon with nonzero area and the CG (0, 0) strictly inside."""
    ring = LinearRing(points)
    polygon = Polygon(ring)
    if not ring.is_simple or not polygon.is_valid:
        raise t.error("outline", f"must be a simple polygon, its edges cross or touch ({explain_validity(polygon)})")
    if polygon.area <= OVERLAP_TOLERANCE:
        raise t.error("outline", "must enclose a nonzero area")
    if not polygon.contains(ShapelyPoint(0.0, 0.0)):
        raise t.error("outline", "must contain the CG (0, 0) strictly inside (body axes: x forward, y left)")


def _outline(t: Doc, points: list[Point] | None) -> tuple[Point, ...]:
    """The optional ``outline``: a simple CCW polygon around the CG (a CW one is reversed)."""
    if points is None:
        return ()
    points = list(points)
    if len(points) > 1 and points[0] == points[-1]:
        points.pop()  # an explicitly closed ring
    if len(points) < 3:
        raise t.error("outline", f"must have at least 3 distinct points, got {len(points)}")
    _check_polygon(t, points)
    if geo.signed_area(points) < 0.0:
        points.reverse()
    return tuple(points)


def _mesh(t: Doc, v: Mapping[str, Any], cache: SceneCache = _NO_CACHE) -> tuple[tuple[Point, ...], dict[str, str]]:
    """The outline from ``mesh`` (the footprint of a mesh file, see :mod:`recon.scene.mesh`) and
    ``{mesh as recorded: sha256 of the file}``; ``((), {})`` without.

    The mesh path is relative to the file that names it (the scene, or a vehicle file), and is
    recorded relative to the scene's folder.
    """
    if v["mesh"] is None:
        return (), {}
    if v["outline"] is not None:
        raise t.error(None, "give mesh or outline, not both")
    written = v["mesh"]
    base = Path(t.file("mesh")).parent
    path = base / written  # a scene built in code ("<scene>") resolves from the cwd
    recorded = os.path.normpath(os.path.relpath(base, Path(t.path).parent) + "/" + written) \
        if t.file("mesh") != t.path else written
    units = v["mesh_units"]

    def footprint() -> tuple[tuple[Point, ...], str]:
        try:
            data = read_mesh_file(path)  # read once: the digest is of the bytes the footprint comes from
            outline = mesh_footprint(path, units=units, up_axis=v["mesh_up_axis"],
                                     forward_axis=v["mesh_forward_axis"], cg=v["mesh_cg"], data=data)
        except MeshError as err:
            raise t.error(err.field, err.reason) from None
        return outline, hashlib.sha256(data).hexdigest()

    cg = None if v["mesh_cg"] is None else tuple(v["mesh_cg"])
    outline, digest = cache.file("mesh", path, (units, v["mesh_up_axis"], v["mesh_forward_axis"], cg), footprint)
    xmin, ymin, xmax, ymax = geo.bounding_box(outline)
    if not max(xmax - xmin, ymax - ymin) <= F.MAX_LENGTH:
        raise t.error("mesh", f"its footprint is {xmax - xmin:g} x {ymax - ymin:g} m, more than "
                      f"{limit(F.MAX_LENGTH)} m: check mesh_units (now {units!r})")
    return outline, {recorded: digest}


def _size(t: Doc, v: dict[str, Any], key: str, shape: tuple[Point, ...], source: str,
          warnings: list[str]) -> float:
    """``length`` or ``width``: required without a shape; with one, its size unless given.

    With a mesh, a given size must agree with the footprint within :data:`SIZE_TOLERANCE` (an
    error: a wrong ``mesh_units`` or axis shows this way). With an explicit outline the outline
    is the shape; a given size is kept for what it sets (the default tracks, the wheelbase bound)
    and a difference beyond the tolerance is a warning.
    """
    given = v[key]
    if not shape:
        if given is None:
            raise t.error(key, "missing required key")
        return given
    xmin, ymin, xmax, ymax = geo.bounding_box(shape)
    size = xmax - xmin if key == "length" else ymax - ymin
    if given is None:
        return size
    if not abs(given - size) <= SIZE_TOLERANCE * size:
        text = (f"must agree with the {source}'s {key} ({size:.3f} m) within {SIZE_TOLERANCE:.0%}, "
                f"got {show(t.data[key])}; or leave it out")
        if source != "outline":
            raise t.error(key, text)
        warnings.append(f"{t.field(key)}: {show(t.data[key])} disagrees with the outline's {key} ({size:.3f} m); "
                        f"the outline is the shape, {key} sets only the default tracks and the wheelbase bound "
                        f"(leave it out to use the outline's)")
    return given


def _read_tire(t: Doc, name: str, params: dict | None) -> tuple[str, tuple]:
    """``tire_model`` (a registered name) and ``tire_params`` (checked by building the model)."""
    from recon.tires import TIRE_MODELS, TireParameterError, get_tire_model

    if name not in TIRE_MODELS:
        raise t.error("tire_model", f"unknown tire model {name!r}" + did_you_mean(name, TIRE_MODELS.names()))
    params = params or {}
    try:
        get_tire_model(name, dict(params))
    except TireParameterError as exc:
        raise t.error("tire_params", str(exc)) from None
    return name, tuple(sorted((k, float(p)) for k, p in params.items()))


def _read_after_impact(t: Doc, raw: dict | None, names: tuple[str, ...]) -> AfterImpact | None:
    """The optional ``[vehicles.after_impact]`` table (needs the four-wheel model); ``names`` are the
    chassis' wheels (:attr:`recon.scene.model.Chassis.wheel_names`)."""
    if raw is None:
        return None
    a = t.sub("after_impact", raw)
    v = read_table(a, F.AFTER_IMPACT)
    named = {k: state for k, state in v.items() if state is not None and
             (k in F.WHEEL_NAMES or F.AFTER_IMPACT.pattern_field(k) is not None)}
    wheels = resolve_wheels(a, "wheels", named, names, v["wheels"])
    return AfterImpact(
        wheels=wheels,
        rolling_resistance=v["rolling_resistance"],
        steer_deg=v["steer_deg"],
        drag=v["drag"],
        wheel_damage=v["wheel_damage"],
        jam_distance=v["jam_distance"],
        inputs=v["inputs"] or (),
    )


def _read_pre_impact(t: Doc, raw: dict | None) -> PreImpact | None:
    """The optional ``[vehicles.pre_impact]`` table (needs the four-wheel model).

    Rules between its keys: ``duration`` or ``distance`` (one of them); ``braking`` or
    ``deceleration_g`` (at most one); ``inputs`` instead of the parametric response
    (``reaction_time``, ``brake_lag``, ``braking``, ``deceleration_g``, ``steer_deg``); the
    response within the phase (``reaction_time`` < ``duration``, input rows after its start).
    """
    if raw is None:
        return None
    a = t.sub("pre_impact", raw)
    v = read_table(a, F.PRE_IMPACT)
    if (v["duration"] is None) == (v["distance"] is None):
        raise a.error(None, "give duration [s] or distance [m] (how long, or how far, before first contact the "
                            "reaction point lies)" + (", not both" if v["duration"] is not None else ""))
    if v["braking"] is not None and v["deceleration_g"] is not None:
        raise a.error("deceleration_g", "give braking or deceleration_g, not both")
    if v["inputs"] is not None:
        for key in ("reaction_time", "brake_lag", "braking", "deceleration_g", "steer_deg"):
            if a.has(key):
                raise a.error(key, "not with inputs: the rows are the driver's whole response (leave it out, or "
                                   "leave out inputs)")
        if v["duration"] is not None and v["inputs"][0][0] < -v["duration"] - 1e-9:
            raise a.error("inputs", f"its first row (t = {show(v['inputs'][0][0])} s) is before the phase starts "
                                    f"(t = -{show(v['duration'])} s, duration)")
    if v["duration"] is not None and not v["reaction_time"] < v["duration"]:
        raise a.error("reaction_time", f"must be < duration ({limit(v['duration'])} s): the response comes after "
                                       f"the reaction point, before first contact, got {show(raw['reaction_time'])}")
    return PreImpact(duration=v["duration"], distance=v["distance"], reaction_time=v["reaction_time"],
                     brake_lag=v["brake_lag"], braking=v["braking"], deceleration_g=v["deceleration_g"],
                     steer_deg=v["steer_deg"], inputs=v["inputs"] or ())


#: the two-axle keys, which axles = [...] replaces
_TWO_AXLE_KEYS = ("wheelbase", "track_front", "track_rear", "cg_to_front_axle", "roll_share_front")


def _read_axles(t: Doc, raw: list | None, towed: bool) -> tuple[Axle, ...]:
    """``axles = [...]``: front to back (x decreasing), two or more (one for a towed vehicle, whose
    kingpin is its other support), no steered dual axle."""
    if raw is None:
        return ()
    if not raw or len(raw) > F.MAX_AXLES:
        raise t.error("axles", f"must list 1 .. {F.MAX_AXLES} axles, got {len(raw)}")
    if len(raw) < 2 and not towed:
        raise t.error("axles", "a vehicle needs at least two axles to stand (one is enough for a towed vehicle: "
                               "its kingpin carries the rest)")
    out = []
    for i, item in enumerate(raw):
        a = t.sub("axles", item, i)
        v = read_table(a, F.AXLES)
        if v["dual"] and v["steered"]:
            raise a.error("steered", "a dual axle (twin tires) does not steer: give steered or dual, not both")
        if out and not v["x"] < out[-1].x:
            raise a.error("x", f"axles go front to back: x must be less than the axle before ({show(out[-1].x)} m), "
                               f"got {show(v['x'])}")
        out.append(Axle(x=v["x"], track=v["track"], steered=v["steered"], dual=v["dual"]))
    return tuple(out)


def _wheel_tuple(t: Doc, value: object, names: tuple[str, ...]) -> tuple:
    """``wheels`` resolved per wheel: one state for all, or the table as written."""
    if isinstance(value, dict):
        return resolve_wheels(t.sub("wheels", value), "wheels", value, names, "unlocked")
    return (value,) * len(names)


def _chassis(t: Doc, v: dict[str, Any]) -> Chassis | None:
    """The vehicle model's keys; None when the vehicle gives neither ``wheelbase`` nor ``axles``."""
    axles = _read_axles(t, v["axles"], towed=v["hitch"] is not None)
    if v["wheelbase"] is None and not axles:
        return None
    tire_model, tire_params = _read_tire(t, v["tire_model"], v["tire_params"])
    if axles:
        two_axle = dict(wheelbase=axles[0].x - axles[-1].x, track_front=axles[0].track, track_rear=axles[-1].track,
                        cg_to_front_axle=axles[0].x)
    else:
        two_axle = dict(wheelbase=v["wheelbase"], track_front=v["track_front"], track_rear=v["track_rear"],
                        cg_to_front_axle=v["cg_to_front_axle"])
    names = Chassis(**two_axle, axles=axles).wheel_names
    return Chassis(
        **two_axle,
        wheels=_wheel_tuple(t, v["wheels"], names),
        rolling_resistance=v["rolling_resistance"],
        steer_deg=v["steer_deg"],
        tire_model=tire_model,
        tire_params=tire_params,
        inputs=v["inputs"] or (),
        cg_height=v["cg_height"],
        roll_share_front=v["roll_share_front"],
        axles=axles,
    )


def _read_hitch(t: Doc, raw: dict | None) -> Hitch | None:
    """The optional ``[vehicles.hitch]``: a towed vehicle gives no pose or velocity of its own."""
    if raw is None:
        return None
    h = t.sub("hitch", raw)
    v = read_table(h, F.HITCH)
    for key in TOWED_STATE_KEYS:
        if t.has(key):
            raise t.error(key, f"not for a towed vehicle: it follows from the hitch to {v['to']!r} (the towing "
                               "vehicle's pose and velocity, and hitch.articulation_deg); remove it")
    if t.has("pre_impact"):
        raise t.error("pre_impact", "not for a vehicle in a combination yet: the pre-impact phase shoots one "
                                    "vehicle alone (give the combination's state at first contact)")
    if abs(v["articulation_deg"]) > v["articulation_limit_deg"]:
        raise h.error("articulation_deg", f"must lie within the articulation stop (+-{limit(v['articulation_limit_deg'])}"
                                          f" deg, articulation_limit_deg), got {show(raw['articulation_deg'])}")
    return Hitch(to=v["to"], at=v["at"], kingpin=v["kingpin"], articulation_limit_deg=v["articulation_limit_deg"],
                 articulation_deg=v["articulation_deg"], release_force=v["release_force"])


def _inside(outline: tuple[Point, ...], point: Point) -> bool:
    """Whether a body-axes point lies in an outline or on its edge."""
    return Polygon(outline).buffer(1e-9).covers(ShapelyPoint(*point))


def _check_axles(t: Doc, chassis: Chassis | None, outline: tuple[Point, ...]) -> None:
    """Every wheel of ``axles`` inside the outline (or on its edge)."""
    if chassis is None or not chassis.axles:
        return
    for i, axle in enumerate(chassis.axles):
        for side in (0.5, -0.5):
            if not _inside(outline, (axle.x, side * axle.track)):
                raise t.sub("axles", t.data["axles"][i], i).error(
                    "x", f"the axle's wheels (x = {show(axle.x)} m, y = +-{show(0.5 * axle.track)} m) lie outside "
                         f"the vehicle's outline (body axes)")


def _vehicle_file(doc: Doc, t: Doc, written: object, cache: SceneCache = _NO_CACHE,
                  ) -> tuple[dict, Origin, dict[str, str]]:
    """The ``[vehicle]`` table of a vehicle file (``use = "..."``), its origin and ``{use: sha256}``."""
    if not isinstance(written, str) or not written.strip():
        raise t.error("use", f"must be a vehicle file name (a string), got {type_name(written)} {show(written)}")
    path = Path(doc.path).parent / written
    return cache.file("vehicle", path, (written,), lambda: _read_vehicle_file(t, path, written))


def _read_vehicle_file(t: Doc, path: Path, written: str) -> tuple[dict, Origin, dict[str, str]]:
    name = str(path)
    try:
        raw = read_regular_file(path, MAX_VEHICLE_FILE_BYTES)
    except FileProblem as err:
        reason = err.reason
        if reason == "not found":
            reason = f"file not found: {name!r} (relative paths start at the scene file's folder)"
        else:
            reason = f"{name!r} {reason}"
        raise t.error("use", reason) from None
    data = parse_toml(name, raw)
    for key in data:
        if key != "vehicle":
            raise SceneError(name, key, "unknown key" + did_you_mean(key, ["vehicle"])
                             + "; a vehicle file holds one [vehicle] table")
    table = data.get("vehicle")
    if not isinstance(table, dict):
        reason = "missing: a vehicle file holds one [vehicle] table" if table is None \
            else f"must be a table [vehicle], got {type_name(table)}"
        raise SceneError(name, "vehicle", reason)
    Doc(name, "vehicle", table).check_keys(F.VEHICLE_FILE_KEYS)
    return table, Origin(name, "vehicle"), {written: hashlib.sha256(raw).hexdigest()}


def _read_vehicle(doc: Doc, index: int, raw: object, warnings: list[str], cache: SceneCache = _NO_CACHE) -> _Draft:
    """One ``[[vehicles]]`` entry (with the keys of its vehicle file, if it uses one)."""
    t = _entry(doc, "vehicles", index, raw)
    t.check_keys(F.VEHICLES.keys, F.VEHICLES)
    inputs: dict[str, str] = {}
    sources = {k: "scene" for k in t.data}
    if t.has("use"):
        table, origin, inputs = _vehicle_file(doc, t, t.data["use"], cache)
        inputs = dict(inputs)
        merged = dict(table)
        merged.update(t.data)
        sources = {**{k: str(t.data["use"]) for k in table}, **sources}
        t = Doc(t.path, t.name, merged, {k: origin for k in table if k not in t.data})
    if t.has("axles"):
        for key in _TWO_AXLE_KEYS:
            if t.has(key):
                raise t.error(key, "not with axles: give the two-axle keys (wheelbase, track_front, track_rear, "
                                   "cg_to_front_axle, roll_share_front) or axles = [...], not both")
    v = read_table(t, F.VEHICLES, warnings, skip=("use",))
    hitch = _read_hitch(t, v["hitch"])
    if hitch is None and t.has("speed") == t.has("velocity"):
        reason = "give speed or velocity, not both" if t.has("speed") else "give speed or velocity"
        raise t.error(None, reason)
    velocity = v["velocity"]
    if velocity is not None and not math.hypot(*velocity) <= 100.0:
        raise t.error("velocity", f"speed must be <= 100 m/s, got {math.hypot(*velocity):g}")
    shape, mesh_inputs = _mesh(t, v, cache)
    inputs.update(mesh_inputs)
    explicit = _outline(t, v["outline"])
    source = "mesh footprint" if shape else "outline"
    shape = shape or explicit
    if shape and v["cg_to_front"] is not None:
        raise t.error("cg_to_front", f"only with the rectangle of length and width (the {source} places the CG)")
    v["length"] = _size(t, v, "length", shape, source, warnings)
    v["width"] = _size(t, v, "width", shape, source, warnings)
    v = finish_table(t, F.VEHICLES, v, t.data)
    outline = shape
    if v["cg_to_front"] is not None:
        front, half = v["cg_to_front"], 0.5 * v["width"]
        outline = ((front, -half), (front, half), (front - v["length"], half), (front - v["length"], -half))
    chassis = _chassis(t, v)
    _check_axles(t, chassis, outline or rectangle_outline(v["length"], v["width"]))
    if hitch is not None and not _inside(outline or rectangle_outline(v["length"], v["width"]), hitch.kingpin):
        raise t.sub("hitch", t.data["hitch"]).error("kingpin", f"must lie inside the vehicle's outline (body axes), "
                                                               f"got {show(list(hitch.kingpin))}")
    estimated: tuple[str, ...] = ()
    yaw_inertia = v["yaw_inertia"]
    if yaw_inertia is None:
        yaw_inertia = estimate_yaw_inertia(v["mass"], outline or rectangle_outline(v["length"], v["width"]))
        estimated = ("yaw_inertia",)
    return _Draft(
        table=t,
        id=v["id"],
        mass=v["mass"],
        yaw_inertia=yaw_inertia,
        length=v["length"],
        width=v["width"],
        stiffness=v["stiffness"],
        position=v["position"],
        heading_deg=v["heading_deg"],
        speed=v["speed"],
        velocity=velocity,
        yaw_rate_deg_s=v["yaw_rate_deg_s"],
        outline=outline,
        chassis=chassis,
        after_impact=_read_after_impact(t, v["after_impact"], chassis.wheel_names if chassis else F.WHEEL_NAMES),
        pre_impact=_read_pre_impact(t, v["pre_impact"]),
        hitch=hitch,
        inputs=inputs,
        estimated=estimated,
        given=frozenset(t.data),
        sources=tuple(sorted(sources.items())),
    )


def _read_vehicles(doc: Doc, warnings: list[str], cache: SceneCache = _NO_CACHE) -> list[_Draft]:
    """All ``[[vehicles]]``: at least one, ids unique."""
    raw = doc.data.get("vehicles")
    if raw is None:
        raise doc.error("vehicles", "missing: give at least one [[vehicles]] table")
    if not isinstance(raw, list):
        raise doc.error("vehicles", f"must be an array of tables [[vehicles]], got {type_name(raw)}")
    if not raw:
        raise doc.error("vehicles", "must list at least one vehicle")

    def read(i: int, v: object) -> tuple[_Draft, list[str]]:
        own: list[str] = []  # the warnings of this vehicle's values, in order
        return _read_vehicle(doc, i, v, own, cache), own

    drafts = []
    for i, v in enumerate(raw):
        draft, own = cache.part(("vehicles", i), (v,), lambda: read(i, v), doc.path)
        warnings.extend(own)
        drafts.append(draft)
    seen: dict[str, int] = {}
    for i, draft in enumerate(drafts):
        if draft.id in seen:
            raise SceneError(doc.path, f"vehicles[{i}].id", f"duplicate id {draft.id!r} (also vehicles[{seen[draft.id]}])")
        seen[draft.id] = i
    return drafts


# --------------------------------------------------------------------------- placement


def _read_placement(doc: Doc, drafts: Sequence[_Draft]) -> Placement | None:
    """The optional ``[placement]`` table, checked against the vehicle ids."""
    if "placement" not in doc.data:
        return None
    t = _sub(doc, "placement")
    v = read_table(t, F.PLACEMENT)
    ids = [d.id for d in drafts]
    for key in ("striking", "struck"):
        if v[key] not in ids:
            raise t.error(key, f"unknown vehicle {v[key]!r}" + did_you_mean(v[key], ids))
    striking, struck, configuration = v["striking"], v["struck"], v["configuration"]
    if striking == struck:
        raise t.error("struck", f"must differ from placement.striking (both {striking!r})")
    if configuration != "corner-to-side":
        return _read_sliding_placement(t, v, configuration)
    for key in ("corner", "side", "angle_deg"):
        if v[key] is None:
            raise t.error(key, "missing required key")
    return Placement(striking=striking, corner=v["corner"], struck=struck, side=v["side"], offset=v["offset"],
                     angle_deg=v["angle_deg"])


def _read_sliding_placement(t: Doc, v: dict[str, Any], configuration: str) -> Placement:
    """``front-to-front``, ``front-to-rear`` or ``side-swipe``: no corner; side and angle per configuration."""
    if v["corner"] is not None:
        raise t.error("corner", f"not used by configuration {configuration!r}")
    if configuration == "side-swipe":
        side = v["side"]
        if side is None:
            raise t.error("side", "missing required key")
        if side not in geo.SWIPE_SIDES:
            raise t.error("side", f"unknown value {side!r}" + did_you_mean(side, geo.SWIPE_SIDES))
    else:
        side = geo.END_TO_END[configuration].side
        if v["side"] is not None:
            raise t.error("side", f"not used by configuration {configuration!r} (the struck side is its {side})")
    angle = v["angle_deg"] if v["angle_deg"] is not None else geo.DEFAULT_ANGLES[configuration]
    end = geo.END_TO_END.get(configuration)  # front-to-front, front-to-rear: their rule on the angle
    if end is not None and not end.allows(angle):
        raise t.error("angle_deg", f"{configuration} needs {end.requirement}, got {show(angle)}")
    return Placement(striking=v["striking"], corner="", struck=v["struck"], side=side, offset=v["offset"],
                     angle_deg=angle, configuration=configuration)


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


def _place(doc: Doc, placement: Placement | None, drafts: Sequence[_Draft]) -> dict[str, tuple[Point, float]]:
    """The pose ``[placement]`` computes for the striking vehicle (empty without placement)."""
    if placement is None:
        return {}
    by_id = {d.id: d for d in drafts}
    striking = by_id[placement.striking]
    if striking.hitch is not None:
        root = _root(by_id, striking)
        raise SceneError(doc.path, "placement.striking", f"{striking.id!r} is towed: a combination is placed by the "
                                                         f"vehicle that leads it, make {root.id!r} the striking vehicle")
    struck = by_id[placement.struck]
    if struck.hitch is not None and _root(by_id, struck).id == striking.id:
        raise SceneError(doc.path, "placement.struck", f"{struck.id!r} is towed by {striking.id!r}: a combination "
                                                       "does not strike itself")
    position, heading = _chain_pose(by_id, struck, {})[:2]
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
            f"({limit(lo)} .. {limit(hi)} m), got {show(placement.offset)}",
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


def _placing(path: str, placement: Placement | None, drafts: Sequence[_Draft]) -> tuple | None:
    """What :func:`_place` reads (its answer or its error is a function of these alone)."""
    if placement is None:
        return None
    by_id = {d.id: d for d in drafts}
    striking, struck = by_id[placement.striking], by_id[placement.struck]
    return (path, placement, striking.body_outline, struck.body_outline, struck.position, struck.heading_deg,
            struck.table.has("position"), struck.table.has("heading_deg"))


def _velocity(draft: _Draft, heading_deg: float) -> Point:
    """Initial CG velocity: given, or ``speed`` along the heading."""
    if draft.velocity is not None:
        return draft.velocity
    assert draft.speed is not None
    ux, uy = geo.rotate((1.0, 0.0), heading_deg)
    return (draft.speed * ux, draft.speed * uy)


def _build(draft: _Draft, placed: dict[str, tuple[Point, float]], by_id: dict[str, _Draft] | None = None) -> VehicleSpec:
    """The resolved :class:`VehicleSpec` of a draft (a towed one's state from its chain, ``by_id``)."""
    if draft.hitch is not None:
        assert by_id is not None
        position, heading, velocity, yaw_rate = _chain_pose(by_id, draft, placed)
    else:
        position, heading = _pose(draft, placed)
        velocity, yaw_rate = _velocity(draft, heading), draft.yaw_rate_deg_s
    return VehicleSpec(
        id=draft.id,
        mass=draft.mass,
        yaw_inertia=draft.yaw_inertia,
        length=draft.length,
        width=draft.width,
        stiffness=draft.stiffness,
        position=position,
        heading_deg=heading,
        velocity=velocity,
        yaw_rate_deg_s=yaw_rate,
        outline=draft.outline,
        chassis=draft.chassis,
        after_impact=draft.after_impact,
        pre_impact=draft.pre_impact,
        hitch=draft.hitch,
        estimated=draft.estimated,
        sources=draft.sources,
    )


def _root(by_id: dict[str, _Draft], draft: _Draft) -> _Draft:
    """The vehicle that leads a towed vehicle's combination (its hitches are checked: no cycle)."""
    while draft.hitch is not None:
        draft = by_id[draft.hitch.to]
    return draft


def _chain_pose(by_id: dict[str, _Draft], draft: _Draft,
                placed: dict[str, tuple[Point, float]]) -> tuple[Point, float, Point, float]:
    """``(position, heading_deg, velocity, yaw_rate_deg_s)`` at t = 0 of any vehicle: its own, or for a
    towed one its towing vehicle's carried through the hitch: the kingpin on the coupling point, the
    heading ``articulation_deg`` to the right of the tower's, and the combination moving as one rigid
    body (the tower's yaw rate, and the velocity of the tower's motion at the towed CG)."""
    if draft.hitch is None:
        position, heading = _pose(draft, placed)
        return position, heading, _velocity(draft, heading), draft.yaw_rate_deg_s
    h = draft.hitch
    (px, py), tower_heading, (vx, vy), yaw_rate = _chain_pose(by_id, by_id[h.to], placed)
    heading = tower_heading - h.articulation_deg
    ax, ay = geo.rotate(h.at, tower_heading)
    kx, ky = geo.rotate(h.kingpin, heading)
    rx, ry = ax - kx, ay - ky  # the towed CG from the tower's
    w = math.radians(yaw_rate)
    return (px + rx, py + ry), heading, (vx - w * ry, vy + w * rx), yaw_rate


#: a towed vehicle's keys that follow from its hitch (its tower's pose and motion at t = 0)
TOWED_STATE_KEYS = ("position", "heading_deg", "speed", "velocity", "yaw_rate_deg_s")


def _check_towed_unknowns(path: str, unknowns: Sequence, by_id: dict[str, _Draft]) -> None:
    """An ``[unknowns]`` name of a towed vehicle's pose or motion is refused before any trial runs:
    the combination is moved by the vehicle that leads it."""
    for u in unknowns:
        parts = u.name.split(".")
        if len(parts) >= 3 and parts[0] == "vehicles" and parts[1] in by_id and parts[2] in TOWED_STATE_KEYS:
            draft = by_id[parts[1]]
            if draft.hitch is not None:
                lead = _root(by_id, draft).id
                raise SceneError(path, f"unknowns.{u.name}", f"{parts[1]!r} is towed: its {parts[2]} follows from "
                                                             f"the hitch; make it vehicles.{lead}.{'.'.join(parts[2:])}"
                                                             " (the combination's leading vehicle)")


def _check_hitches(doc: Doc, drafts: Sequence[_Draft]) -> None:
    """Each hitch names another vehicle of the scene, and no chain of hitches closes on itself."""
    by_id = {d.id: (i, d) for i, d in enumerate(drafts)}
    for i, d in enumerate(drafts):
        if d.hitch is None:
            continue
        where = f"vehicles[{i}].hitch.to"
        if d.hitch.to not in by_id:
            raise SceneError(doc.path, where, f"unknown vehicle {d.hitch.to!r}" + did_you_mean(d.hitch.to, list(by_id)))
        if d.hitch.to == d.id:
            raise SceneError(doc.path, where, f"a vehicle cannot tow itself ({d.id!r})")
        seen = [d.id]
        tower = by_id[d.hitch.to][1]
        while tower.hitch is not None:
            seen.append(tower.id)
            if tower.hitch.to in seen:
                chain = " -> ".join(repr(x) for x in seen + [tower.hitch.to])
                raise SceneError(doc.path, where, f"the hitches form a cycle ({chain}): a combination is led by one "
                                                  "vehicle that is not towed")
            tower = by_id[tower.hitch.to][1]


def _check_supports(path: str, vehicles: Sequence[VehicleSpec], gravity: float) -> None:
    """Every vehicle of many axles or of a combination stands on its supports (no negative load)."""
    from recon.scene.statics import SupportError, combination_loads

    try:
        combination_loads(vehicles, gravity)
    except SupportError as err:
        i = next(k for k, v in enumerate(vehicles) if v.id == err.vehicle)
        key = "axles" if vehicles[i].chassis is not None and vehicles[i].chassis.axles else "hitch.kingpin"
        raise SceneError(path, f"vehicles[{i}].{key}", err.reason) from None


def _check_overlaps(path: str, vehicles: Sequence[VehicleSpec], placement: Placement | None) -> None:
    """No two vehicles may overlap at t = 0 (touching is fine), but those of one combination (a
    semitrailer's front lies over its tractor: they meet only at the coupling and the stop)."""
    worlds = [geo.to_world(v.outline, v.position, v.heading_deg) for v in vehicles]
    group = combinations(vehicles)
    for i, a in enumerate(vehicles):
        for j in range(i + 1, len(vehicles)):
            b = vehicles[j]
            if a.id in group and group.get(b.id) == group[a.id]:
                continue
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


#: [m] a vehicle with a pre-impact phase must be this close to another body at t = 0 (first contact)
CONTACT_GAP = 1e-3


def _contact_gaps(vehicles: Sequence[VehicleSpec], obstacles: Sequence[Obstacle]) -> dict[str, list]:
    """``{id: [(distance [m], other id), ...] nearest first}`` of each vehicle with ``pre_impact``
    to every other vehicle and obstacle at t = 0."""
    from shapely import distance as shapely_distance

    if not any(v.pre_impact is not None for v in vehicles):
        return {}
    worlds = {v.id: Polygon(geo.to_world(v.outline, v.position, v.heading_deg)) for v in vehicles}
    worlds.update({o.id: Polygon(o.outline) for o in obstacles})
    return {v.id: sorted((float(shapely_distance(worlds[v.id], g)), other) for other, g in worlds.items()
                         if other != v.id)
            for v in vehicles if v.pre_impact is not None}


def _check_contact_configuration(path: str, vehicles: Sequence[VehicleSpec], obstacles: Sequence[Obstacle],
                                 gaps: dict[str, list] | None = None) -> None:
    """A vehicle with ``pre_impact`` touches another vehicle or an obstacle at t = 0 (first contact).

    The pre-impact motion is computed backwards from the contact, so the scene must give the
    contact: ``[placement]``, or positions at which the outlines touch (within :data:`CONTACT_GAP`).
    Its contact pose and speed are matched; the sideslip and yaw rate at contact follow from the
    driving before it, so the scene's velocity must lie along the heading and its yaw rate be 0.
    """
    nearest = _contact_gaps(vehicles, obstacles) if gaps is None else gaps
    group = combinations(vehicles)
    for i, v in enumerate(vehicles):
        if v.pre_impact is None:
            continue
        if v.id in group:
            raise SceneError(path, f"vehicles[{i}].pre_impact", "not for a vehicle in a combination yet: the "
                             "pre-impact phase shoots one vehicle alone (give the combination's state at first "
                             "contact)")
        gaps_of = nearest[v.id]
        if not gaps_of or gaps_of[0][0] > CONTACT_GAP:
            closest = f"; it is {gaps_of[0][0]:.3g} m from the nearest, {gaps_of[0][1]!r}" if gaps_of else ""
            raise SceneError(path, f"vehicles[{i}].pre_impact",
                             "needs a contact configuration: the vehicle must touch another vehicle or an obstacle "
                             "at t = 0 (first contact), set by [placement] or by positions" + closest)
        heading = math.radians(v.heading_deg)
        lateral = -math.sin(heading) * v.velocity[0] + math.cos(heading) * v.velocity[1]
        if abs(lateral) > 1e-6 * max(v.speed, 1.0):
            raise SceneError(path, f"vehicles[{i}].velocity",
                             f"with pre_impact the velocity at first contact must be along the heading (give speed): "
                             f"its sideslip and the yaw rate then follow from the motion before it, got "
                             f"{lateral:.3g} m/s across the heading")
        if v.yaw_rate_deg_s != 0.0:
            raise SceneError(path, f"vehicles[{i}].yaw_rate_deg_s",
                             "not with pre_impact: the yaw rate at first contact follows from the driver's steering "
                             f"before it, got {v.yaw_rate_deg_s:g}")
        if abs(v.speed) < _PRE_IMPACT_MIN_SPEED and _responds(v.pre_impact):
            raise SceneError(path, f"vehicles[{i}].pre_impact",
                             f"the vehicle is at rest at first contact ({v.speed:.3g} m/s): braking before it is "
                             "undetermined (it may have stood for any time); give its speed at first contact, or no "
                             "braking")


#: [m/s] below this speed at first contact a braking pre-impact phase cannot be computed backwards
_PRE_IMPACT_MIN_SPEED = 0.05


def _responds(pre: PreImpact) -> bool:
    """Whether a pre-impact phase brakes (its response or its inputs)."""
    return bool(pre.braking or pre.deceleration_g or any(row[2] > 0.0 for row in pre.inputs))


# --------------------------------------------------------------------------- public


def scene_from_dict(data: dict[str, Any], path: str = "<scene>", *, cache: SceneCache | None = None) -> Scene:
    """Validate a parsed scene document and resolve it into a :class:`Scene`.

    Parameters
    ----------
    data : dict
        The document as :func:`tomllib.loads` returns it (not modified).
    path : str, optional
        Name used in error messages and stored as ``Scene.path``; relative file names in the
        scene (``use``, ``mesh``) start at its folder.
    cache : SceneCache, optional
        The parts of the documents read before with it (:class:`SceneCache`): only what
        changed is read and checked again; the scene is the same.

    Returns
    -------
    Scene
        Defaults filled in, ``[placement]`` resolved into the striking vehicle's pose, speeds
        turned into velocities, outlines counter-clockwise, numbers with units converted to SI.
        ``sha256`` is ``""``; ``inputs`` has the sha256 of every vehicle and mesh file read;
        ``warnings`` the implausible inputs.

    Raises
    ------
    SceneError
        On the first problem found, naming the field.

    Examples
    --------
    >>> car = {"mass": 1200, "yaw_inertia": 1800, "length": 4.0, "width": 1.8,
    ...        "stiffness": 350e3, "heading_deg": 0, "speed": "36 km/h"}
    >>> scene = scene_from_dict({"scene": {"name": "demo"}, "vehicles": [
    ...     dict(car, id="a", position=[0, 0]), dict(car, id="b", position=[10, 0])]})
    >>> scene.vehicle("a").velocity
    (10.0, 0.0)
    """
    path = str(path)
    if not isinstance(data, dict):
        raise SceneError(path, "scene", f"the document must be a table, got {type_name(data)}")
    doc = Doc(path, "", data)
    doc.check_keys(tuple(t.path for t in F.TOP))
    if "scene" not in data:
        raise doc.error("scene", "missing: give a [scene] table with a name")
    parts = _NO_CACHE if cache is None else cache
    warnings: list[str] = []
    head = parts.part("scene", (data["scene"],), lambda: read_table(_sub(doc, "scene"), F.SCENE), path)
    impact = parts.part("impact", (data.get("impact"),), lambda: _read_impact(doc), path)
    simulation = parts.part("simulation", (data.get("simulation"),), lambda: _read_simulation(doc), path)
    road = parts.part("road", (data.get("road"),), lambda: _read_road(doc), path)
    drafts = _read_vehicles(doc, warnings, parts)
    _check_hitches(doc, drafts)
    placement = parts.part("placement", (data.get("placement"),), lambda: _read_placement(doc, drafts),
                           (path, tuple(d.id for d in drafts)))
    placed = parts.value("placed", _placing(path, placement, drafts), lambda: _place(doc, placement, drafts))
    by_id = {d.id: d for d in drafts}
    vehicles = tuple(_build(d, placed, by_id) for d in drafts)
    _check_supports(path, vehicles, road.gravity)
    poses = tuple((v.id, v.outline, v.position, v.heading_deg, v.hitch) for v in vehicles)
    parts.value("overlaps", (path, poses, placement), lambda: _check_overlaps(path, vehicles, placement))
    obstacles = parts.part("obstacles", (data.get("obstacles"),), lambda: _read_obstacles(doc), path)
    parts.value("obstacles", (path, poses, obstacles), lambda: _check_obstacles(path, vehicles, obstacles))
    phases = tuple(v.pre_impact is not None for v in vehicles)
    gaps = parts.value("gaps", (poses, phases, obstacles), lambda: _contact_gaps(vehicles, obstacles))
    _check_contact_configuration(path, vehicles, obstacles, gaps)
    engaged = parts.part("engaged", (data.get("engaged"),), lambda: _read_engaged(doc, vehicles, obstacles),
                         (path, tuple(v.id for v in vehicles), tuple(o.id for o in obstacles)))
    evidence = read_evidence(data, path, [v.id for v in vehicles], {v.id: v.outline for v in vehicles})
    unknowns = read_unknowns(data, path)
    _check_towed_unknowns(path, unknowns, by_id)
    for i, (draft, vehicle) in enumerate(zip(drafts, vehicles)):
        warnings.extend(vehicle_warnings(vehicle, f"vehicles[{i}]", draft.given, warnings))
    inputs: dict[str, str] = {}
    for d in drafts:
        inputs.update(d.inputs)
    for e in evidence:  # an event data recorder's files are inputs too
        if e.recorder is not None:
            inputs.update(e.recorder.files())
    return Scene(
        name=head["name"],
        vehicles=vehicles,
        impact=impact,
        simulation=simulation,
        road=road,
        obstacles=obstacles,
        evidence=evidence,
        unknowns=unknowns,
        description=head["description"],
        placement=placement,
        path=path,
        inputs=tuple(sorted(inputs.items())),
        warnings=tuple(warnings),
        document=data,
        engaged=engaged,
    )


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

