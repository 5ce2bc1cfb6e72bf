"""The laws every run must obey, checked on a result; and one scene run into an outcome.

:func:`check_result` returns the :class:`Violation` s of one run (an empty list when it obeys
every law); :func:`run_document` loads a scene document through the scene loader, simulates it
and sorts what happened into one :class:`Outcome`. Both are used by
``tests/test_fuzz_properties.py`` and ``tools/fuzz.py``.

The classes of a violation (``Violation.law``):

``momentum``, ``angular_momentum``
    Free bodies (no wheels, no obstacles): the total linear momentum, and the angular momentum
    about the origin, at a trajectory sample differ from their initial values by more than
    1e-9 of the scene's momentum scale (the sum of the magnitudes).
``energy_gain``
    Free bodies: the total kinetic energy at a sample exceeds the initial one by more than
    1e-9 of it (every impact model may only dissipate).
``negative_energy``
    An impact record's ``energy_dissipated`` is below zero (by more than 1e-9 of the pair's
    kinetic energy before it, plus 1e-6 J of rounding).
``double_record``
    A pair has two records, the second starting less than 50 ms (the rejoin window) after the
    first ended by separation: one collision recorded twice (README: a touch within 50 ms of
    separating continues the same impact). After ``resting`` or ``max_duration`` a new record
    may follow at once.
``overlap``
    At the end, two bodies overlap by more than 1e-3 m^2 though both are at rest or their
    contact is not an impact still going on at the end (obstacles are always at rest).
``invalid_outline``
    A final outline, placed at its final pose, is not a valid simple polygon.
``tunnel``
    A vehicle passed through an obstacle: a point of the vehicle that survived every crush runs
    inside an obstacle's final outline, along the trajectory, for more than 1 cm (or half the
    obstacle's thickness as built, for a thin wall). Why that point: each step of an impact cuts
    the overlap off both bodies, so material that is still there at the end was never inside an
    obstacle's remaining material at the end of a step; found inside it, it went through unseen.
    The point is the CG while the vehicle's final outline holds it. A crush can reach past the
    CG, and that is the linear-plastic model's own consequence, not a missed contact: a contact
    w wide stops a closing speed v after a crush of about v sqrt(m / (K w)) (Eq. 6), which is 2-3 m
    for a rigid pole of 0.12-0.33 m at 21-27 m/s (the pole ends behind the car's CG), and a soft
    wall may be crushed through. The CG is then no point of the vehicle: the run must say so
    (:func:`recon.result.run_warnings.crushed_past_cg`; a run that does not is a violation), and the
    law follows the point of the final outline farthest from its edges instead. A vehicle
    crushed to less than the smallest overlap recon sees as contact
    (``MIN_OVERLAP_AREA``, 1e-7 m^2) has nothing left to pass through anything.
``nan``
    A NaN anywhere in the result (an infinity anywhere but a rigid obstacle's ``stiffness``),
    or a separated impact without its ``t_separation``.
``outline_vertices``
    A stored outline (final, in ``outline_history`` or in a frame) has more vertices than the
    README's cap of 64 (or than the scene's own outline, if that has more).
``oversize``
    ``result.json`` is larger than :func:`size_bound`.
"""

from __future__ import annotations

import math
import os
import tempfile
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import shapely
from shapely.ops import polylabel

from recon.result.run_warnings import PAST_CG
from recon.simulation.impact.contact import MIN_OVERLAP_AREA

__all__ = ["LAWS", "Violation", "Outcome", "check_result", "size_bound", "run_document", "is_free"]

LAWS = ("momentum", "angular_momentum", "energy_gain", "negative_energy", "double_record", "overlap",
        "invalid_outline", "tunnel", "nan", "outline_vertices", "oversize")

MOMENTUM_TOLERANCE = 1e-9  #: relative to the sum of the momentum magnitudes
ENERGY_TOLERANCE = 1e-9  #: relative to the kinetic energy
OVERLAP_LIMIT = 1e-3  #: [m^2] overlap left at the end between bodies at rest or separated
TUNNEL_LIMIT = 0.01  #: [m] of a CG path inside an obstacle (half its thickness if that is less)
MAX_PER_LAW = 3  #: violations kept per law (and a count of the rest)
REJOIN_WINDOW = 0.05  #: [s] as recon.simulation.engine.world.REJOIN_WINDOW (README: "within 50 ms")

#: result.json as written (``indent=1``), measured on generated runs with a margin, see size_bound
ROW_BYTES = 300  #: one trajectory row of seven numbers (about 160 bytes)
VERTEX_BYTES = 80  #: one [x, y] vertex of a stored outline (about 50-60 bytes)
STEP_BYTES = 150  #: one step's impact point and impact plane (about 120 bytes)
FRAME_EXTRA_BYTES = 3_000  #: a frame's poses, point and interface besides its two outlines
VEHICLE_EXTRA_BYTES = 10_000  #: initial, final and wheel states of one vehicle
BASE_BYTES = 20_000  #: scene, settings, road, warnings
#: a vehicle's recorder (``vehicles.ID.recorder``, recon.result.edr): its pre-crash readings, a row of
#: four numbers per trajectory row at most (about 50 bytes), and its crash-pulse grid of five (about 80)
PRECRASH_ROW_BYTES = 100
PULSE_GRID_BYTES = 120 * 460  #: (0.05 + 0.4) s / 1 ms + 1 = 451 rows

#: README: "Every cut outline keeps at most 64 vertices (MAX_OUTLINE_VERTICES)"; an impact keeps
#: a point and a plane per step up to 1024 steps and at most 12 frames
OUTLINE_VERTICES = 64
PATH_STEPS = 1024
FRAMES = 12


@dataclass(frozen=True)
class Violation:
    """One broken law: its class (one of :data:`LAWS`) and what was seen."""

    law: str
    detail: str


@dataclass
class Outcome:
    """What one scene did.

    ``status`` is ``"ok"`` (ran, obeys every law), ``"violation"`` (ran, see ``violations``),
    ``"refused"`` (a SceneError, or a SimulationError before the first step: ``detail`` is the
    one line) or ``"crash"`` (any other exception, or a SimulationError during the run:
    ``detail`` is the type, message and innermost frame).
    """

    status: str
    detail: str = ""
    violations: list[Violation] = field(default_factory=list)
    size: int = 0  #: [bytes] of result.json
    impacts: int = 0
    steps: int = 0


def is_free(scene: Any) -> bool:
    """Free bodies: no vehicle has wheels and there are no obstacles."""
    return not scene.obstacles and all(v.chassis is None for v in scene.vehicles)


def _outline_cap(data: dict) -> int:
    """The most vertices a stored outline may have: 64, or more if the scene gave more."""
    given = [len(v["outline_history"][0][1]) for v in data["vehicles"].values() if v.get("outline_history")]
    given += [len(o["outline"]) for o in data.get("obstacles", {}).values()]
    return max([OUTLINE_VERTICES, *given])


def size_bound(data: dict) -> int:
    """[bytes] the largest ``result.json`` a run may write: what the README's limits allow.

    Proportional to the simulated time x vehicles / output interval. Each vehicle writes a
    row per output sample (t_end / output_interval + 1, plus two per impact: its start and its
    first end), and at most one outline per row (``outline_history``), of at most
    :func:`_outline_cap` vertices (64, the cut outlines' cap). Each impact record keeps at most
    1024 steps of its point and plane and 12 frames of two outlines. On top come fixed
    allowances per vehicle (initial, final and wheel states, its final outline, its recorder's
    crash-pulse grid) and per obstacle (two outlines). The bytes per row, vertex and step are measured on generated runs
    (about 160, 50-60 and 120) with a margin. Nothing in it grows with the number of impact
    steps or crush cuts, or with an outline's growth past the cap: recon 0.1 kept a whole
    outline at every cut, of up to 700 vertices, and wrote 3-400 MB where this allows 1-3 MB.
    """
    settings = data["settings"]
    outline = _outline_cap(data) * VERTEX_BYTES
    vehicles = len(data["vehicles"])
    impacts = len(data["impacts"])
    t_end = max((v["final"]["t"] for v in data["vehicles"].values()), default=0.0)
    t_start = min((v["trajectory"][0][0] for v in data["vehicles"].values() if v["trajectory"]), default=0.0)
    rows = (t_end - min(t_start, 0.0)) / settings["output_interval"] + 1.0 + 2.0 * impacts  # a pre-impact phase starts before 0
    per_vehicle = rows * (ROW_BYTES + outline + PRECRASH_ROW_BYTES) + 2 * outline + VEHICLE_EXTRA_BYTES + \
        PULSE_GRID_BYTES
    per_impact = PATH_STEPS * STEP_BYTES + FRAMES * (2 * outline + FRAME_EXTRA_BYTES)
    per_obstacle = 2 * outline
    return int(BASE_BYTES + vehicles * per_vehicle + impacts * per_impact
               + len(data.get("obstacles", {})) * per_obstacle)


# --------------------------------------------------------------------------- the laws


def _floats(obj: Any, path: str = "") -> Iterator[tuple[str, float]]:
    if isinstance(obj, float):
        yield path, obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from _floats(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            yield from _floats(v, f"{path}[{i}]")
    elif hasattr(obj, "dtype") and hasattr(obj, "tolist"):  # a numpy scalar or array left in
        yield from _floats(obj.tolist(), path)


def _non_finite(data: dict) -> list[Violation]:
    bad = []
    for path, value in _floats(data):
        if math.isnan(value):
            if path.startswith("impacts[") and path.endswith(".t_separation"):
                continue  # NaN is the documented "never separated"; checked below
            bad.append(Violation("nan", f"{path} = nan"))
        elif math.isinf(value) and not (path.startswith("obstacles.") and path.endswith(".stiffness")):
            bad.append(Violation("nan", f"{path} = {value}"))
    for n, impact in enumerate(data["impacts"]):
        if impact["ended_by"] == "separation" and not math.isfinite(impact.get("t_separation", math.nan)):
            bad.append(Violation("nan", f"impacts[{n}] ended by separation, t_separation = {impact.get('t_separation')}"))
    return bad


def _momentum(scene: Any, data: dict) -> list[Violation]:
    """Linear and angular momentum (about the origin) at every sample, free bodies only."""
    specs = {v.id: v for v in scene.vehicles}
    rows = {vid: v["trajectory"] for vid, v in data["vehicles"].items()}
    n = min(len(r) for r in rows.values())
    if any(len(r) != n for r in rows.values()):
        return [Violation("momentum", "the vehicles' trajectories have different sample counts")]

    def totals(k: int) -> tuple[float, float, float, float, float, float]:
        px = py = lz = scale_p = scale_l = ke = 0.0
        for vid, r in rows.items():
            m, inertia = specs[vid].mass, specs[vid].yaw_inertia
            _, x, y, _, vx, vy, w_deg = r[k]
            w = math.radians(w_deg)
            px += m * vx
            py += m * vy
            lz += m * (x * vy - y * vx) + inertia * w
            scale_p += m * math.hypot(vx, vy)
            scale_l += m * math.hypot(x, y) * math.hypot(vx, vy) + inertia * abs(w)
            ke += 0.5 * m * (vx * vx + vy * vy) + 0.5 * inertia * w * w
        return px, py, lz, max(scale_p, 1e-300), max(scale_l, 1e-300), ke

    px0, py0, lz0, sp, sl, ke0 = totals(0)
    worst_p = worst_l = worst_e = (0.0, 0.0)
    for k in range(1, n):
        px, py, lz, _, _, ke = totals(k)
        t = rows[next(iter(rows))][k][0]
        worst_p = max(worst_p, (math.hypot(px - px0, py - py0) / sp, t))
        worst_l = max(worst_l, (abs(lz - lz0) / sl, t))
        worst_e = max(worst_e, ((ke - ke0) / max(ke0, 1e-300), t))
    out = []
    if worst_p[0] > MOMENTUM_TOLERANCE:
        out.append(Violation("momentum", f"linear momentum off by {worst_p[0]:.3g} (relative) at t = {worst_p[1]:.4f} s"))
    if worst_l[0] > MOMENTUM_TOLERANCE:
        out.append(Violation("angular_momentum", f"angular momentum off by {worst_l[0]:.3g} (relative) at t = {worst_l[1]:.4f} s"))
    if worst_e[0] > ENERGY_TOLERANCE:
        out.append(Violation("energy_gain", f"kinetic energy up by {worst_e[0]:.3g} (relative) at t = {worst_e[1]:.4f} s"))
    return out


def _energy(scene: Any, data: dict) -> list[Violation]:
    masses = {v.id: (v.mass, v.yaw_inertia) for v in scene.vehicles}
    out = []
    for n, impact in enumerate(data["impacts"]):
        ke = 0.0
        for vid, pre in impact["pre"].items():
            if vid in masses:
                m, inertia = masses[vid]
                ke += 0.5 * m * (pre["vx"] ** 2 + pre["vy"] ** 2) + 0.5 * inertia * math.radians(pre["yaw_rate_deg_s"]) ** 2
        if impact["energy_dissipated"] < -(ENERGY_TOLERANCE * ke + 1e-6):
            out.append(Violation("negative_energy", f"impacts[{n}] {'-'.join(impact['pair'])} at t = {impact['t_start']:.4f} s: "
                                                    f"energy_dissipated = {impact['energy_dissipated']:.6g} J"))
    return out


def _double_records(data: dict) -> list[Violation]:
    last: dict[tuple, dict] = {}
    out = []
    for impact in sorted(data["impacts"], key=lambda i: i["t_start"]):
        pair = tuple(impact["pair"])
        before = last.get(pair)
        if (before is not None and before["ended_by"] == "separation"
                and impact["t_start"] - before["t_end"] < REJOIN_WINDOW - 1e-9):
            out.append(Violation("double_record", f"{'-'.join(pair)}: {before['t_start']:.4f}-{before['t_end']:.4f} s "
                                                  f"and again {impact['t_start']:.4f}-{impact['t_end']:.4f} s"))
        last[pair] = impact
    return out


def _outline_sizes(data: dict) -> list[Violation]:
    """No stored outline (final, history, frames) above the cap, 64 or what the scene gave."""
    cap = _outline_cap(data)
    out = []
    for vid, v in data["vehicles"].items():
        for name, outline in [("outline_final", v["outline_final"]),
                              *((f"outline_history at t = {t:.4f} s", o) for t, o in v.get("outline_history", []))]:
            if len(outline) > cap:
                out.append(Violation("outline_vertices", f"{vid}.{name}: {len(outline)} vertices, cap {cap}"))
                break
    for oid, o in data.get("obstacles", {}).items():
        if len(o.get("outline_final", ())) > cap:
            out.append(Violation("outline_vertices", f"{oid}.outline_final: {len(o['outline_final'])} vertices, cap {cap}"))
    for n, impact in enumerate(data["impacts"]):
        sizes = [len(ring) for frame in impact.get("frames", []) for ring in frame.get("outlines", {}).values()]
        if sizes and max(sizes) > cap:
            out.append(Violation("outline_vertices", f"impacts[{n}].frames: an outline of {max(sizes)} vertices, cap {cap}"))
    return out


def _world(outline: list, x: float, y: float, heading_deg: float) -> shapely.Polygon:
    h = math.radians(heading_deg)
    c, s = math.cos(h), math.sin(h)
    return shapely.Polygon([(x + c * px - s * py, y + s * px + c * py) for px, py in outline])


def _geometry(data: dict) -> list[Violation]:
    """Final outlines valid; no overlap left between bodies at rest or separated; no tunnelling."""
    bodies: dict[str, tuple[shapely.Polygon, bool]] = {}
    out = []
    for vid, v in data["vehicles"].items():
        f = v["final"]
        polygon = _world(v["outline_final"], f["x"], f["y"], f["heading_deg"])
        if not polygon.is_valid:
            out.append(Violation("invalid_outline", f"{vid}: {shapely.is_valid_reason(polygon)}"))
            polygon = polygon.buffer(0)
        bodies[vid] = (polygon, bool(f.get("at_rest")))
    for oid, o in data.get("obstacles", {}).items():
        polygon = shapely.Polygon(o.get("outline_final", o["outline"]))
        if not polygon.is_valid:
            out.append(Violation("invalid_outline", f"{oid}: {shapely.is_valid_reason(polygon)}"))
            polygon = polygon.buffer(0)
        bodies[oid] = (polygon, True)
    still: set[tuple[str, ...]] = set()  # pairs whose impact was still going on at the end
    t_end = max(v["final"]["t"] for v in data["vehicles"].values())
    for impact in data["impacts"]:
        if impact["ended_by"] == "duration" or impact["t_end"] >= t_end - 1e-9:
            still.add(tuple(sorted(impact["pair"])))
    obstacles = set(data.get("obstacles", {}))
    # an engaged pair still welded at the end keeps the relative pose it was welded at (the rigid
    # model's impulse leaves the penetration of its step): one body, not two that overlap
    welded = {tuple(sorted(e["vehicles"])) for e in data.get("engaged", []) if e.get("formed") and not e.get("broken")}
    names = sorted(bodies)
    for n, a in enumerate(names):
        for b in names[n + 1:]:
            (pa, rest_a), (pb, rest_b) = bodies[a], bodies[b]
            if a in obstacles and b in obstacles:
                continue  # two obstacles may overlap: neither moves
            if (a, b) in welded:
                continue
            if not pa.intersects(pb):
                continue
            area = pa.intersection(pb).area
            if area > OVERLAP_LIMIT and ((rest_a and rest_b) or (a, b) not in still):
                state = "both at rest" if rest_a and rest_b else "no impact going on at the end"
                out.append(Violation("overlap", f"{a} and {b} overlap by {area:.4g} m^2 at t = {t_end:.4f} s ({state})"))
    out += _tunnels(data, {oid: bodies[oid][0] for oid in data.get("obstacles", {})})
    return out


def _tunnels(data: dict, obstacles: dict[str, shapely.Polygon]) -> list[Violation]:
    """No vehicle passed through an obstacle (see the module doc, ``tunnel``)."""
    warned = {w.split(": ", 1)[0] for w in data.get("warnings", []) if f": {PAST_CG}" in w}
    out = []
    for vid, v in data["vehicles"].items():
        point, name = _surviving_point(v["outline_final"])
        if name != "CG" and vid not in warned:
            out.append(Violation("tunnel", f"{vid}'s crush reached past its CG and the run does not warn of it"))
        if point is None or len(v["trajectory"]) < 2:
            continue  # nothing of the vehicle is left that could pass through anything
        qx, qy = point
        path = shapely.LineString([(r[1] + math.cos(math.radians(r[3])) * qx - math.sin(math.radians(r[3])) * qy,
                                    r[2] + math.sin(math.radians(r[3])) * qx + math.cos(math.radians(r[3])) * qy)
                                   for r in v["trajectory"]])
        for oid, polygon in obstacles.items():
            thickness = _thickness(shapely.Polygon(data["obstacles"][oid]["outline"]))  # as built: a crushed soft pole is no thin wall
            inside = path.intersection(polygon).length if path.intersects(polygon) else 0.0
            if inside > min(TUNNEL_LIMIT, 0.5 * thickness):
                out.append(Violation("tunnel", f"{vid}'s {name} path runs {inside:.3g} m inside obstacle {oid} "
                                               f"(about {thickness:.3g} m thick)"))
    return out


def _surviving_point(outline: list) -> tuple[tuple[float, float] | None, str]:
    """A point of a vehicle that survived every crush, in its body axes, and what it is.

    The CG ``(0, 0)`` while the final outline holds it (``"CG"``); else the point of the final
    outline farthest from its edges (``"surviving material's centre"``); None when nothing is
    left of the outline: less than the smallest overlap recon sees as contact
    (:data:`recon.simulation.impact.contact.MIN_OVERLAP_AREA`), which can touch nothing.
    """
    polygon = shapely.Polygon(outline) if len(outline) >= 3 else shapely.Polygon()
    if not polygon.is_valid:
        polygon = polygon.buffer(0)
    if polygon.area < MIN_OVERLAP_AREA:
        return None, "nothing"
    if polygon.contains(shapely.Point(0.0, 0.0)):
        return (0.0, 0.0), "CG"
    if polygon.geom_type != "Polygon":
        polygon = max(polygon.geoms, key=lambda g: g.area)
    centre = polylabel(polygon, tolerance=1e-4)
    return (centre.x, centre.y), "surviving material's centre"


def _thickness(polygon: shapely.Polygon) -> float:
    """[m] about the width of a band (2 area / perimeter: a wall's thickness, a pole's radius)."""
    return 2.0 * polygon.area / polygon.length if polygon.length > 0.0 else 0.0


def check_result(scene: Any, data: dict, size: int) -> list[Violation]:
    """Every broken law of one run.

    Parameters
    ----------
    scene : Scene
        The scene that was run (masses and inertias, whether the bodies are free).
    data : dict
        ``Result.to_dict()``: the result before non-finite numbers are written as null.
    size : int
        [bytes] of the ``result.json`` text.
    """
    out = _non_finite(data)
    if any(v.law == "nan" for v in out):
        return _first(out, MAX_PER_LAW)  # the other laws cannot be judged on NaN
    if is_free(scene):
        out += _momentum(scene, data)
    out += _energy(scene, data)
    out += _double_records(data)
    out += _geometry(data)
    out += _outline_sizes(data)
    bound = size_bound(data)
    if size > bound:
        out.append(Violation("oversize", f"result.json is {size / 1e6:.2f} MB, bound {bound / 1e6:.2f} MB"))
    return _first(out, MAX_PER_LAW)


def _first(violations: list[Violation], keep: int) -> list[Violation]:
    """The first ``keep`` violations of each law, and a count of the rest."""
    out: list[Violation] = []
    for law in dict.fromkeys(v.law for v in violations):
        same = [v for v in violations if v.law == law]
        out += same[:keep]
        if len(same) > keep:
            out.append(Violation(law, f"... and {len(same) - keep} more"))
    return out


# --------------------------------------------------------------------------- running a scene


def _during_run(exc: BaseException) -> bool:
    """Whether ``exc`` was raised inside an engine step (not while the run was being set up)."""
    for frame, _ in traceback.walk_tb(exc.__traceback__):
        code = frame.f_code
        if code.co_name == "step" and code.co_filename.endswith(os.path.join("engine", "world.py")):
            return True
    return False


def _crash(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno} in {frames[-1].name}" if frames else ""
    message = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {message[:300]}{where}"


def run_document(document: dict, directory: str | os.PathLike | None = None) -> Outcome:
    """Write ``document`` as ``scene.toml``, load it as ``recon run`` does, simulate and judge it.

    The scene is read back from the file (through :func:`recon.load_scene`), so the outcome is
    that of ``recon run scene.toml`` (without the pictures). ``directory`` defaults to a
    temporary one, removed afterwards.
    """
    from recon.errors import SceneError, SimulationError
    from recon.result.run import simulate
    from recon.scene import load_scene
    from recon.scene.toml_writer import dumps

    with tempfile.TemporaryDirectory(prefix="recon-fuzz-") as tmp:
        path = Path(directory if directory is not None else tmp) / "scene.toml"
        path.write_text(dumps(document), encoding="utf-8")
        try:
            scene = load_scene(path)
        except SceneError as err:
            return Outcome("refused", str(err).replace(str(path), "scene.toml"))
        except Exception as exc:  # noqa: BLE001 - every other exception is the finding
            return Outcome("crash", "while loading: " + _crash(exc))
        try:
            result = simulate(scene)
            data = result.to_dict()
            size = len(result.to_json().encode("utf-8"))
        except SceneError as err:
            return Outcome("refused", str(err).replace(str(path), "scene.toml"))
        except SimulationError as exc:
            if _during_run(exc):
                return Outcome("crash", _crash(exc))
            return Outcome("refused", str(exc).splitlines()[0])
        except MemoryError:
            raise
        except Exception as exc:  # noqa: BLE001
            return Outcome("crash", _crash(exc))
    violations = check_result(scene, data, size)
    return Outcome("violation" if violations else "ok", "", violations, size, len(data["impacts"]),
                   int(data["settings"].get("steps", 0)))
