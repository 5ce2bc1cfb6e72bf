"""Generated scenes for property tests and the fuzz tool (``tools/fuzz.py``).

A scene is drawn from a :class:`Draw`, a source of numbers and choices: :class:`RandomDraw`
(deterministic from a seed, for ``tools/fuzz.py``) or an adapter over hypothesis's ``data.draw``
(for ``tests/test_fuzz_properties.py``, so that a failing scene shrinks). The result is a scene
document, the dict that ``tomllib`` reads from a scene file, so it goes through the same loader
as a hand-written scene and can be written out with :func:`recon.scene.toml_writer.dumps` and
run again with ``recon run``.

What a scene holds (see :func:`generate_scene`):

- 2-4 vehicles with varied masses, sizes, yaw inertias, stiffnesses, outlines (rectangles,
  chamfered, rounded, notched, star-shaped), headings, speeds and yaw rates, aimed at a common
  meeting point so that they collide, often all at once;
- a kind: ``"free"`` (no wheels and no obstacles: free bodies, for which momentum is
  conserved), ``"tires"`` (every vehicle on four wheels) or ``"obstacles"`` (walls, poles and
  barriers, rigid or with a stiffness, in the path of a vehicle, with or without wheels);
- either impact model and one of four impact steps (5, 2, 1 and 0.5 ms);
- sometimes a ``[placement]`` (any of the four configurations) for two of the vehicles.

Most scenes are realistic (cars of 800-2600 kg at 3-30 m/s, sometimes one parked where the
others meet). A scene is hostile with probability ``hostile``: its values are then taken now
and then from the edges (a 150 kg or 40 t vehicle, 99 m/s, 720 deg/s, a 5 mm wall, a 2 cm
pole, a stiffness of 2e4 or 2e7 N/m^2), which recon must either run correctly or refuse in one
line. With probability ``absurd`` (0 unless asked) one value is absurd (a mass of 5e-324, an
impact step of 1e-8 s): recon must refuse it in one line.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from typing import Any, Protocol, TypeVar

import shapely

__all__ = ["Draw", "RandomDraw", "KINDS", "IMPACT_DTS", "ABSURD", "generate_scene", "scene_for_seed"]

T = TypeVar("T")

KINDS = ("free", "tires", "obstacles")  #: what a generated scene holds besides its vehicles
IMPACT_MODELS = ("incremental", "rigid")
IMPACT_DTS = (0.005, 0.002, 0.001, 0.0005)  #: [s] the impact steps of a generated scene
TIRE_MODELS = ("coulomb", "linear", "fiala", "dugoff", "magic_formula")
CORNERS = ("front-right", "front-left", "rear-right", "rear-left")
CONFIGURATIONS = ("corner-to-side", "front-to-front", "front-to-rear", "side-swipe")
GAP = 0.05  #: [m] least clearance kept between bounding circles at t = 0
PARKED = 0.15  #: chance that a vehicle stands still where the others meet
EDGE = 0.15  #: in a hostile scene, the chance of each value being taken from the edges


class Draw(Protocol):
    """A source of numbers and choices; every draw of a generated scene goes through one."""

    def uniform(self, lo: float, hi: float) -> float:
        """A float in [lo, hi]."""
        ...

    def integer(self, lo: int, hi: int) -> int:
        """An int in [lo, hi] (both included)."""
        ...

    def choice(self, options: Sequence[T]) -> T:
        """One of ``options``."""
        ...

    def chance(self, p: float) -> bool:
        """True with probability about ``p``."""
        ...


class RandomDraw:
    """:class:`Draw` from :class:`random.Random`: the same seed gives the same draws on every
    platform and in every process (a string seed is hashed with SHA-512, not ``hash()``)."""

    def __init__(self, seed: int | str) -> None:
        self._random = random.Random(seed)

    def uniform(self, lo: float, hi: float) -> float:
        return self._random.uniform(lo, hi)

    def integer(self, lo: int, hi: int) -> int:
        return self._random.randint(lo, hi)

    def choice(self, options: Sequence[T]) -> T:
        return options[self._random.randrange(len(options))]

    def chance(self, p: float) -> bool:
        return self._random.random() < p


def _log_uniform(draw: Draw, lo: float, hi: float) -> float:
    return math.exp(draw.uniform(math.log(lo), math.log(hi)))


def _r(value: float, digits: int = 4) -> float:
    """Rounded for the scene file (short, readable, and read back exactly)."""
    return float(round(value, digits))


def _edge(draw: Draw, edge: float, normal: tuple[float, float], edges: Sequence[float]) -> float:
    """A realistic value from ``normal``, or with probability ``edge`` one of the ``edges``."""
    if draw.chance(edge):
        return float(draw.choice(edges))
    return draw.uniform(*normal)


# --------------------------------------------------------------------------- outlines


def _fit_box(points: list[tuple[float, float]], length: float, width: float) -> list[list[float]]:
    """Scale ``points`` (around the CG at the origin) so that their bounding box is length x width."""
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    sx, sy = length / (max(xs) - min(xs)), width / (max(ys) - min(ys))
    return [[_r(x * sx, 5), _r(y * sy, 5)] for x, y in points]


def _chamfered(draw: Draw, length: float, width: float) -> list[tuple[float, float]]:
    """An octagon: the rectangle with its four corners cut (front and rear cut differently)."""
    hl, hw = 0.5 * length, 0.5 * width
    fx, fy = draw.uniform(0.02, 0.12) * length, draw.uniform(0.05, 0.3) * width
    rx, ry = draw.uniform(0.02, 0.1) * length, draw.uniform(0.05, 0.3) * width
    return [(hl, -hw + fy), (hl, hw - fy), (hl - fx, hw), (-hl + rx, hw), (-hl, hw - ry),
            (-hl, -hw + ry), (-hl + rx, -hw), (hl - fx, -hw)]


def _rounded(draw: Draw, length: float, width: float) -> list[tuple[float, float]]:
    """The rectangle with rounded corners, ``segments`` edges on each quarter circle."""
    hl, hw = 0.5 * length, 0.5 * width
    radius = draw.uniform(0.05, 0.45) * min(length, width)
    segments = draw.integer(2, 8)
    points = []
    for cx, cy, start in ((hl - radius, hw - radius, 0.0), (-hl + radius, hw - radius, 90.0),
                          (-hl + radius, -hw + radius, 180.0), (hl - radius, -hw + radius, 270.0)):
        for s in range(segments + 1):
            a = math.radians(start + 90.0 * s / segments)
            points.append((cx + radius * math.cos(a), cy + radius * math.sin(a)))
    return points


def _notched(draw: Draw, length: float, width: float) -> list[tuple[float, float]]:
    """The rectangle with a rectangular notch in its front (a concave outline)."""
    hl, hw = 0.5 * length, 0.5 * width
    depth = draw.uniform(0.03, 0.25) * length
    lo = draw.uniform(-0.8, 0.3) * hw
    hi = lo + draw.uniform(0.15, 0.6) * width
    hi = min(hi, 0.9 * hw)
    return [(-hl, -hw), (hl, -hw), (hl, lo), (hl - depth, lo), (hl - depth, hi), (hl, hi), (hl, hw), (-hl, hw)]


def _star(draw: Draw, length: float, width: float) -> list[tuple[float, float]]:
    """A ragged outline: vertices at increasing angles around the CG, radii with noise.

    Star-shaped about the origin, hence simple and with the CG inside; hostile to the crush
    geometry (many short edges, concave notches)."""
    n = draw.integer(10, 60)
    points = []
    for k in range(n):
        a = 2.0 * math.pi * (k + draw.uniform(-0.3, 0.3)) / n
        r = draw.uniform(0.7, 1.0)
        points.append((r * 0.5 * length * math.cos(a), r * 0.5 * width * math.sin(a)))
    return points


_OUTLINES = {"chamfered": _chamfered, "rounded": _rounded, "notched": _notched, "star": _star}


def _outline(draw: Draw, length: float, width: float, edge: float) -> list[list[float]] | None:
    """None (the default rectangle) or an outline whose bounding box is length x width."""
    shape = draw.choice(("rectangle", "rectangle", "chamfered", "chamfered", "rounded", "notched"))
    if draw.chance(edge):
        shape = "star"
    if shape == "rectangle":
        return None
    points = _fit_box(_OUTLINES[shape](draw, length, width), length, width)
    polygon = shapely.Polygon(points)
    if not (polygon.is_valid and polygon.contains(shapely.Point(0.0, 0.0))):
        return None  # rounding made it degenerate: the rectangle instead
    return points


def _radius(vehicle: dict) -> float:
    """[m] the bounding radius about the CG."""
    if "outline" in vehicle:
        return max(math.hypot(x, y) for x, y in vehicle["outline"])
    return 0.5 * math.hypot(vehicle["length"], vehicle["width"])


# --------------------------------------------------------------------------- vehicles


def _body(draw: Draw, vid: str, edge: float) -> dict:
    """Mass, size, inertia, stiffness and outline of one vehicle."""
    mass = _edge(draw, edge, (800.0, 2600.0), (150.0, 400.0, 8000.0, 40000.0))
    big = mass > 5000.0
    length = _edge(draw, edge, (8.0, 16.0) if big else (3.4, 5.4), (1.0, 2.0, 9.0, 16.0))
    width = _edge(draw, edge, (2.3, 2.55) if big else (1.5, 2.0), (0.6, 1.0, 2.6))
    factor = _edge(draw, edge, (0.8, 1.3), (0.2, 4.0))
    yaw_inertia = factor * mass * (length ** 2 + width ** 2) / 12.0
    stiffness = _log_uniform(draw, 1e5, 2e6) if not draw.chance(edge) else draw.choice((2e4, 5e4, 2e7))
    vehicle: dict[str, Any] = {"id": vid, "mass": _r(mass, 3), "yaw_inertia": _r(yaw_inertia, 3),
                               "length": _r(length), "width": _r(width), "stiffness": _r(stiffness, 1)}
    outline = _outline(draw, vehicle["length"], vehicle["width"], edge)
    if outline is not None:
        vehicle["outline"] = outline
    return vehicle


def _chassis(draw: Draw, vehicle: dict, edge: float) -> dict:
    """The four-wheel model's keys: wheelbase, tires, wheel states, steering, damage."""
    length, width = vehicle["length"], vehicle["width"]
    wheelbase = _r(length * _edge(draw, edge, (0.55, 0.66), (0.2, 0.95)))
    out: dict[str, Any] = {"wheelbase": wheelbase,
                           "cg_to_front_axle": _r(wheelbase * draw.uniform(0.35, 0.55))}
    if draw.chance(0.3):
        out["track_front"] = _r(width * draw.uniform(0.75, 0.9))
        out["track_rear"] = _r(width * draw.uniform(0.75, 0.9))
    out["tire_model"] = draw.choice(TIRE_MODELS)
    wheels = draw.choice(("unlocked", "unlocked", "locked", "fraction", "table"))
    if wheels == "fraction":
        out["wheels"] = _r(draw.uniform(0.0, 1.0), 3)
    elif wheels == "table":
        out["wheels"] = {"all": "unlocked", draw.choice(("front_left", "front_right", "rear_left", "rear_right")):
                         draw.choice(("locked", _r(draw.uniform(0.2, 1.0), 3)))}
    else:
        out["wheels"] = wheels
    if draw.chance(0.3):
        out["steer_deg"] = _r(draw.uniform(-15.0, 15.0), 2)
    if draw.chance(0.3):
        out["cg_height"] = _r(draw.uniform(0.4, 0.7), 3)
        out["roll_share_front"] = _r(draw.uniform(0.4, 0.7), 3)
    if draw.chance(0.2):
        out["inputs"] = [[0.0, 0.0, 0.0], [_r(draw.uniform(0.1, 1.0), 3), _r(draw.uniform(-20.0, 20.0), 2),
                                           _r(draw.uniform(0.0, 1.0), 3)]]
    if draw.chance(0.35):
        damage: dict[str, Any] = {}
        if draw.chance(0.5):
            damage["wheel_damage"] = "auto"
        if draw.chance(0.4):
            damage["drag"] = _r(draw.uniform(0.05, 0.5), 3)
        if draw.chance(0.3):
            damage["wheels"] = draw.choice(("locked", _r(draw.uniform(0.0, 1.0), 3)))
        if damage:
            out["after_impact"] = damage
    return out


def _speed(draw: Draw, edge: float) -> float:
    return _edge(draw, edge, (3.0, 30.0), (0.3, 45.0, 70.0, 99.0))


def _yaw_rate(draw: Draw, edge: float) -> float:
    if draw.chance(edge):
        return draw.choice((-720.0, 360.0, 720.0))
    return draw.uniform(-45.0, 45.0) if draw.chance(0.35) else 0.0


def _aim(draw: Draw, vehicle: dict, bearing: float, distance: float, speed: float, edge: float) -> None:
    """Put ``vehicle`` at ``distance`` from the meeting point, at ``bearing`` [rad], heading for it."""
    heading = math.degrees(bearing) + 180.0 + draw.uniform(-20.0, 20.0)
    vehicle["position"] = [_r(distance * math.cos(bearing)), _r(distance * math.sin(bearing))]
    vehicle["heading_deg"] = _r((heading + 180.0) % 360.0 - 180.0, 3)
    if draw.chance(0.25):  # sliding: the velocity off the heading
        course = math.radians(heading + draw.uniform(-35.0, 35.0))
        vehicle["velocity"] = [_r(speed * math.cos(course)), _r(speed * math.sin(course))]
    else:
        vehicle["speed"] = _r(speed)
    rate = _yaw_rate(draw, edge)
    if rate:
        vehicle["yaw_rate_deg_s"] = _r(rate, 3)


def _clear(position: Sequence[float], radius: float, others: Sequence[tuple[Sequence[float], float]]) -> bool:
    return all(math.dist(position, p) >= radius + r + GAP for p, r in others)


def _free_poses(draw: Draw, vehicles: list[dict], free: list[int], duration: float, edge: float,
                taken: list[tuple[Sequence[float], float]]) -> None:
    """Poses of the vehicles ``free`` (indices): around the meeting point, aimed at it, clear of
    each other and of ``taken`` circles (centre, radius)."""
    together = draw.chance(0.5)  # all arrive at about the same time: a pile-up
    t_meet = draw.uniform(0.05, 0.5) * duration
    base = draw.uniform(0.0, 2.0 * math.pi)
    for n, k in enumerate(free):
        v = vehicles[k]
        bearing = base + 2.0 * math.pi * n / max(len(free), 1) + draw.uniform(-0.5, 0.5)
        radius = _radius(v)
        if draw.chance(PARKED):  # standing at the meeting point: the others run into it
            distance = radius + GAP + draw.uniform(0.0, 2.0)
            _aim(draw, v, bearing, distance, 0.0, 0.0)
            for key in ("velocity", "yaw_rate_deg_s"):
                v.pop(key, None)
            v["speed"] = 0.0
        else:
            speed = _speed(draw, edge)
            t_hit = t_meet if together else draw.uniform(0.0, 0.6) * duration
            distance = max(speed * t_hit + radius, radius + GAP)
            _aim(draw, v, bearing, distance, speed, edge)
        while not _clear(v["position"], radius, taken):
            distance += 0.5
            v["position"] = [_r(distance * math.cos(bearing)), _r(distance * math.sin(bearing))]
        taken.append((v["position"], radius))


def _placement(draw: Draw, striking: dict, struck: dict, edge: float) -> dict:
    """A ``[placement]`` table in any configuration; the striking vehicle's pose is left out."""
    configuration = draw.choice(CONFIGURATIONS)
    table: dict[str, Any] = {"striking": striking["id"], "struck": struck["id"], "configuration": configuration}
    wide = 0.6 if draw.chance(edge) else 0.45  # beyond the side sometimes: a refusal
    if configuration == "corner-to-side":
        side = draw.choice(("right", "left", "front", "rear"))
        along = struck["length"] if side in ("right", "left") else struck["width"]
        angle = {"right": draw.uniform(30.0, 150.0), "left": -draw.uniform(30.0, 150.0),
                 "front": 180.0 + draw.uniform(-60.0, 60.0), "rear": draw.uniform(-60.0, 60.0)}[side]
        table.update(corner=draw.choice(CORNERS), side=side, offset=_r(draw.uniform(-wide, wide) * along),
                     angle_deg=_r((angle + 180.0) % 360.0 - 180.0, 3))
        if table["corner"].startswith("rear"):
            striking["speed"] = -abs(striking["speed"])  # reversing into it
    elif configuration == "front-to-front":
        table.update(offset=_r(draw.uniform(-0.4, 0.4) * struck["width"]),
                     angle_deg=_r(180.0 + draw.uniform(-60.0, 60.0), 3))
    elif configuration == "front-to-rear":
        table.update(offset=_r(draw.uniform(-0.4, 0.4) * struck["width"]), angle_deg=_r(draw.uniform(-40.0, 40.0), 3))
        struck["speed"] = _r(abs(striking["speed"]) * draw.uniform(0.0, 0.7))
    else:
        table.update(side=draw.choice(("right", "left")), offset=_r(draw.uniform(-0.3, 0.3) * struck["length"]),
                     angle_deg=_r(draw.choice((0.0, 180.0)) + draw.uniform(-15.0, 15.0), 3))
    return table


# --------------------------------------------------------------------------- obstacles


def _obstacle(draw: Draw, oid: str, centre: tuple[float, float], across: float, edge: float) -> dict:
    """A wall, pole or barrier at ``centre``, its long side along the direction ``across`` [rad]."""
    kind = draw.choice(("wall", "pole", "barrier"))
    cx, cy = centre
    ux, uy = math.cos(across), math.sin(across)
    out: dict[str, Any] = {"id": oid, "kind": kind}
    if kind == "pole":
        out["center"] = [_r(cx), _r(cy)]
        out["radius"] = _r(_edge(draw, edge, (0.1, 0.4), (0.02, 0.05)))
    elif kind == "wall":
        half = draw.uniform(2.0, 8.0)
        points = [[_r(cx - half * ux), _r(cy - half * uy)], [_r(cx + half * ux), _r(cy + half * uy)]]
        if draw.chance(0.3):  # bent: a third point set back
            bend = draw.uniform(1.0, 4.0)
            points.append([_r(cx + half * ux - bend * uy), _r(cy + half * uy + bend * ux)])
        out["polyline"] = points
        out["thickness"] = _r(_edge(draw, edge, (0.1, 0.6), (0.005, 0.02)))
    else:
        half, depth = draw.uniform(0.5, 2.0), draw.uniform(0.3, 1.0)
        vx, vy = -uy * depth, ux * depth
        out["polygon"] = [[_r(cx - half * ux), _r(cy - half * uy)], [_r(cx + half * ux), _r(cy + half * uy)],
                          [_r(cx + half * ux + vx), _r(cy + half * uy + vy)], [_r(cx - half * ux + vx), _r(cy - half * uy + vy)]]
    if draw.chance(0.5):
        out["stiffness"] = _r(_log_uniform(draw, 1e5, 3e6), 1)
    return out


def _obstacle_clear(obstacle: dict, taken: Sequence[tuple[Sequence[float], float]]) -> bool:
    if "center" in obstacle:
        shape = shapely.Point(obstacle["center"]).buffer(obstacle["radius"])
    elif "polyline" in obstacle:
        shape = shapely.LineString(obstacle["polyline"]).buffer(0.5 * obstacle["thickness"])
    else:
        shape = shapely.Polygon(obstacle["polygon"])
    return all(shapely.distance(shape, shapely.Point(p)) >= r + GAP for p, r in taken)


def _obstacles(draw: Draw, vehicles: list[dict], duration: float, edge: float,
               taken: Sequence[tuple[Sequence[float], float]]) -> list[dict]:
    """One or two obstacles, each in the path of a vehicle with a known pose."""
    movers = [v for v in vehicles if "position" in v]
    out = []
    for n in range(draw.integer(1, 2)):
        v = draw.choice(movers)
        if "velocity" in v:
            vx, vy = v["velocity"]
        else:
            h = math.radians(v["heading_deg"])
            vx, vy = v["speed"] * math.cos(h), v["speed"] * math.sin(h)
        speed = math.hypot(vx, vy)
        course = math.atan2(vy, vx) if speed > 0.0 else math.radians(v["heading_deg"])
        reach = _radius(v) + 0.5 + max(speed, 1.0) * draw.uniform(0.05, 0.5) * duration
        across = course + math.pi / 2.0 + draw.uniform(-0.6, 0.6)
        for _ in range(40):
            centre = (v["position"][0] + reach * math.cos(course), v["position"][1] + reach * math.sin(course))
            obstacle = _obstacle(draw, f"obs{n}", centre, across, edge)
            if _obstacle_clear(obstacle, taken):
                out.append(obstacle)
                break
            reach += 1.0
    return out


# --------------------------------------------------------------------------- scenes


def generate_scene(draw: Draw, *, name: str = "fuzz", kind: str | None = None,
                   duration: tuple[float, float] = (1.0, 3.0), hostile: float = 0.25,
                   absurd: float = 0.0) -> dict:
    """One generated scene document (the dict a scene file reads as).

    Parameters
    ----------
    draw : Draw
        Where every number and choice comes from; the same draws give the same scene.
    name : str
        ``[scene] name``.
    kind : {"free", "tires", "obstacles"}, optional
        Drawn when not given. ``"free"`` scenes have no wheels and no obstacles (free bodies).
    duration : (float, float)
        [s] range of ``[simulation] duration``.
    hostile : float
        Chance that the scene is hostile: each of its values is then taken from the edges
        (with chance :data:`EDGE`) instead of the realistic range.
    absurd : float
        Chance that one value is set far outside any sensible range (see :data:`ABSURD`): a
        scene that recon must refuse in one line, not crash, hang or answer NaN on.

    Returns
    -------
    dict
        With ``[scene] description`` naming the kind, e.g. ``"generated: tires, 3 vehicles"``,
        followed by ``", hostile"`` and ``", absurd: FIELD = VALUE"`` when they apply.
    """
    if kind is None:
        kind = draw.choice(KINDS)
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    rough = draw.chance(hostile)
    edge = EDGE if rough else 0.0
    t_end = _r(draw.uniform(*duration), 3)
    model = draw.choice(IMPACT_MODELS)
    impact: dict[str, Any] = {"model": model, "dt": draw.choice(IMPACT_DTS),
                              "mu": _r(_edge(draw, edge, (0.0, 0.8), (0.0, 1.5)), 4)}
    if model == "rigid" and draw.chance(0.4):
        impact["restitution"] = _r(draw.uniform(0.0, 0.6), 3)
    if draw.chance(0.1):
        impact["interface_points"] = draw.choice((2, 8, 32))
    simulation: dict[str, Any] = {"duration": t_end}
    if draw.chance(0.4):
        simulation["output_interval"] = draw.choice((0.005, 0.02, 0.05))
    if draw.chance(0.2):
        simulation["stop_at_rest"] = False
    if draw.chance(0.15):
        simulation["dt"] = draw.choice((0.002, 0.01))
    road: dict[str, Any] = {"mu": _r(draw.uniform(0.3, 1.0), 3)}

    count = draw.integer(2, 4)
    numbers = list(range(1, count + 1))
    ids = [f"v{numbers.pop(draw.integer(0, len(numbers) - 1))}" for _ in range(count)]  # ids not in list order
    vehicles = [_body(draw, vid, edge) for vid in ids]
    wheels = kind == "tires" or (kind == "obstacles" and draw.chance(0.5))
    if wheels:
        for v in vehicles:
            v.update(_chassis(draw, v, edge))

    description = f"generated: {kind}, {count} vehicles" + (", hostile" if rough else "")
    doc: dict[str, Any] = {"scene": {"name": name, "description": description},
                           "impact": impact, "simulation": simulation, "road": road}
    taken: list[tuple[Sequence[float], float]] = []
    free = list(range(count))
    if draw.chance(0.3):  # [placement]: vehicles[1] strikes vehicles[0]
        struck, striking = vehicles[0], vehicles[1]
        _free_poses(draw, vehicles, [0], t_end, edge, taken)
        struck.pop("velocity", None)
        struck["speed"] = _r(_speed(draw, edge) * draw.uniform(0.0, 1.0))
        striking["speed"] = _r(_speed(draw, edge))
        doc["placement"] = _placement(draw, striking, struck, edge)
        taken[0] = (struck["position"], _radius(struck) + 2.0 * _radius(striking))
        free = list(range(2, count))
    _free_poses(draw, vehicles, free, t_end, edge, taken)
    if wheels and draw.chance(0.3):
        x, y = draw.uniform(-5.0, 5.0), draw.uniform(-5.0, 5.0)
        size = draw.uniform(3.0, 12.0)
        road["zones"] = [{"polygon": [[_r(x), _r(y)], [_r(x + size), _r(y)], [_r(x + size), _r(y + size)],
                                      [_r(x), _r(y + size)]], "mu": _r(draw.uniform(0.1, 0.4), 3), "name": "ice"}]
    doc["vehicles"] = vehicles
    if kind == "obstacles":
        doc["obstacles"] = _obstacles(draw, vehicles, t_end, edge, taken)
    if draw.chance(absurd):
        _make_absurd(draw, doc)
    if draw.chance(ENGAGED):  # drawn last: the rest of the scene is what it was without it
        pair = [vehicles[1]["id"], vehicles[0]["id"]]  # the placement's pair, when there is one
        engaged: dict[str, Any] = {"vehicles": pair}
        if draw.chance(0.3):
            engaged["release_force"] = _r(_log_uniform(draw, 1e3, 1e6), 4)
        doc["engaged"] = [engaged]
        head, absurd_part, tail = doc["scene"]["description"].partition(", absurd: ")  # the absurd value stays last
        doc["scene"]["description"] = f"{head}, engaged {pair[0]}-{pair[1]}{absurd_part}{tail}"
    return doc


#: the chance that a generated scene engages two of its vehicles ([[engaged]], issue 22)
ENGAGED = 0.2


#: (field, value) of the absurd values: each was seen accepted by recon 0.1 (issue 11)
ABSURD: tuple[tuple[str, float], ...] = (
    ("mass", 5e-324), ("mass", 1e-300), ("yaw_inertia", 1e-300), ("stiffness", 1e-300),
    ("heading_deg", 1e300), ("impact.mu", 1e300), ("impact.dt", 1e-8), ("simulation.dt", 1e-8),
    ("placement.angle_deg", 1e300),
)


def _make_absurd(draw: Draw, doc: dict) -> None:
    """Set one field of ``doc`` to an absurd value, and say so in its description."""
    options = [(f, v) for f, v in ABSURD if not f.startswith("placement.") or "placement" in doc]
    name, value = draw.choice(options)
    vehicles = doc["vehicles"]
    if "." in name:
        table, key = name.split(".")
        doc[table][key] = value
        where = name
    else:
        candidates = [v for v in vehicles if name != "heading_deg" or "heading_deg" in v]
        vehicle = draw.choice(candidates)
        vehicle[name] = value
        where = f"vehicles.{vehicle['id']}.{name}"
    doc["scene"]["description"] += f", absurd: {where} = {value!r}"


def scene_for_seed(seed: int | str, index: int, **options: Any) -> dict:
    """Scene ``index`` of the run with ``seed``: the same whatever the number of scenes run,
    named ``fuzz_<seed>_<index>``; ``options`` as for :func:`generate_scene`."""
    return generate_scene(RandomDraw(f"{seed}:{index}"), name=f"fuzz_{seed}_{index:04d}", **options)
