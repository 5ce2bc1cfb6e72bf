"""Scene -> pymunk.Space, and one engine step with the impact model in charge of contacts.

pymunk owns the rigid-body bookkeeping: each vehicle is a ``pymunk.Body`` with the scene's
mass and yaw inertia (shapes carry no mass), whose single ``Poly`` is the convex hull of the
vehicle's original outline. The hull only serves as the broad phase: the outline shrinks as it
is crushed, so it always lies inside the hull. A collision handler for vehicle pairs switches
pymunk's own contact response off (``arbiter.process_collision = False``) and keeps the pairs
whose hulls touch (its begin and separate callbacks); after ``space.step`` the impact model resolves each recorded pair once, in a fixed order
(by vehicle id), and its impulses are applied to the bodies at the impact point.

Order inside one engine step (pymunk 7): positions advance with the current velocities, the
handler records touching hulls, then the impact model sees the new positions and changes the
velocities -- the symplectic Euler of the paper's Eqs. (12)-(13).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pymunk
import shapely

from recon.errors import SimulationError
from recon.geometry.outline import as_outline
from recon.impact import ImpactModel, Participant
from recon.scene.model import Obstacle, Road, VehicleSpec, combinations
from recon.scene.statics import combination_loads
from recon.simulation.engine import proximity as pk
from recon.simulation.engine.hitches import Couplings
from recon.simulation.engine.tires import Clock, TireDrive, TirePhase, compiled_tire
from recon.simulation.engine.welds import Welds
from recon.simulation.records import StepRecord, step_record
from recon.simulation.road import RoadFriction
from recon.simulation.thinning import MAX_KEPT_FRAMES, MAX_PATH_POINTS, Thinned
from recon.simulation.vehicle import kernels as vk
from recon.simulation.vehicle.damage import jammed_wheels
from recon.simulation.vehicle.model import WheelSet
from recon.tires import TireModel

__all__ = ["World", "ActiveImpact", "frame_dict", "VEHICLE", "OBSTACLE"]

VEHICLE = 1  #: pymunk collision type of vehicle shapes
OBSTACLE = 2  #: pymunk collision type of obstacle shapes (on the static body)

#: [m/s] an impact whose first step closes at least this fast suspends the tire forces of both
#: vehicles while it lasts (the paper's assumption 1: they are negligible against the impact);
#: a slower contact is a push, against which the tires are not negligible, so they keep acting
TIRES_OFF_CLOSING_SPEED = 1.0

#: [s] a pair that touches again within this time after separating continues the same impact
#: (its record and its crush state); a later touch is a new, secondary impact
REJOIN_WINDOW = 0.05

#: [m/s], [s] an impact whose compression is over, and whose bodies keep touching while closing
#: slower than RESTING_SPEED for RESTING_TIME, has become a push or a resting contact: it is
#: recorded as ended (``ended_by = "resting"``) at the start of that quiet contact, and the contact
#: goes on being resolved outside any impact record
RESTING_SPEED = 0.3
RESTING_TIME = 0.02

#: [m] :meth:`World.near_contact` counts hulls within this distance beyond their reach as near
NEAR_MARGIN = 0.01
#: [m] outlines farther apart than this go to no impact model (it would find no overlap)
OUTLINE_GAP = 1e-6
_IDENTITY = pymunk.Transform.identity()  #: pymunk takes the hull of the vertices it is given with it


@dataclass
class ActiveImpact:
    """Book-keeping of one impact while it lasts, and its record afterwards."""

    pair: tuple[str, str]
    model: str
    t_start: float
    state: Any
    pre: dict
    steps: int = 0
    t_end: float = math.nan
    t_last_contact: float = math.nan  #: [s] end of the last step with contact
    ended_by: str = ""
    post: dict = field(default_factory=dict)
    impulse: np.ndarray = field(default_factory=lambda: np.zeros(2))
    crushed_area: dict = field(default_factory=dict)
    normal_force_max: float = 0.0
    #: [t, x, y] and [t, deg] per step, thinned evenly past MAX_PATH_POINTS (first and latest kept)
    impact_point_path: Thinned = field(default_factory=lambda: Thinned(MAX_PATH_POINTS))
    impact_plane_path: Thinned = field(default_factory=lambda: Thinned(MAX_PATH_POINTS))
    kinetic_energy_pre: float = 0.0
    kinetic_energy_post: float = 0.0
    #: [J] what the pair's own impulses dissipated, sum over its steps of J . (g_before + g_after) / 2
    #: at the impact point (see World._push); other contacts' impulses are not in it
    dissipated: float = 0.0
    tires_off: bool = True  #: the impact owns the bodies: no tire forces while it lasts
    separated_once: bool = False
    t_separation: float = math.nan  #: [s] the first separation (after_impact applies then)
    #: per impact step, raw (see frame_dict), thinned evenly past MAX_KEPT_FRAMES
    frames: Thinned = field(default_factory=lambda: Thinned(MAX_KEPT_FRAMES))
    quiet_since: tuple | None = None  #: (t, velocities, energy, dissipated, len(step_log)) when compression ended with the bodies still touching
    #: {id: (x, y, heading)} of the pair when the impact began (the axes of its report numbers)
    pre_pose: dict = field(default_factory=dict)
    #: every step as applied (recon.simulation.records.StepRecord): what the report's numbers come from
    step_log: list = field(default_factory=list)
    engaged: bool = False  #: an [[engaged]] pair's impact that ended in their weld (recon.simulation.engine.welds)


class _Quiet:
    """An impact step that adds no crush: what a quiet contact after the compression is to
    :meth:`Welds.forms` (an engaged pair welds instead of ending ``resting``)."""

    finished = False
    contact = True
    crushed_area_a = crushed_area_b = 0.0


_QUIET = _Quiet()


def _ccw(corners: list) -> bool:
    (ax, ay), (bx, by), (cx, cy) = corners
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) >= 0.0


def obstacle_triangles(outline) -> tuple:  # type: ignore[no-untyped-def]
    """An obstacle's outline (global frame) as the counter-clockwise triangles of its constrained
    Delaunay triangulation: the shapes of its broad phase. Computed once per outline and process
    (a study's trials share their obstacles)."""
    return _triangles(tuple((float(x), float(y)) for x, y in outline))


@functools.lru_cache(maxsize=64)
def _triangles(outline: tuple) -> tuple:
    polygon = shapely.polygons(as_outline(outline))
    out = []
    for triangle in shapely.get_parts(shapely.constrained_delaunay_triangles(polygon)):
        corners = [tuple(c) for c in np.asarray(triangle.exterior.coords)[:3]]
        out.append(tuple(corners if _ccw(corners) else corners[::-1]))
    return tuple(out)


def _on_touch(arbiter: pymunk.Arbiter, space: pymunk.Space, data: dict) -> None:
    """pymunk callback (begin): no pymunk response while the two shapes touch (the flag holds
    until they separate); count the pair's touching shapes."""
    arbiter.process_collision = False
    try:
        s1, s2 = arbiter.shapes
        i, j = s1.recon_index, s2.recon_index
        pair = (i, j) if i < j else (j, i)
        counts = data["touching"]
        counts[pair] = counts.get(pair, 0) + 1
    except Exception as exc:  # pymunk swallows callback exceptions: keep it for after step()
        data["error"] = exc


def _on_separate(arbiter: pymunk.Arbiter, space: pymunk.Space, data: dict) -> None:
    """pymunk callback (separate, always after a begin): one shape of the pair less touching."""
    try:
        s1, s2 = arbiter.shapes
        i, j = s1.recon_index, s2.recon_index
        pair = (i, j) if i < j else (j, i)
        counts = data["touching"]
        left = counts[pair] - 1
        if left > 0:
            counts[pair] = left
        else:
            del counts[pair]
    except Exception as exc:  # pymunk swallows callback exceptions: keep it for after step()
        data["error"] = exc


def _participant(**fields: Any) -> Participant:
    """``Participant(**fields)`` without the frozen dataclass's ``object.__setattr__`` per field
    (the same object: its fields set, no checks run; some 2 us of every impact step)."""
    made = object.__new__(Participant)
    made.__dict__.update(fields)
    return made


def step_normal(result: Any) -> tuple[float, float]:
    """The unit normal of an impact step, from the first body into the second: perpendicular to
    its impact plane (``(sin alpha_c, -cos alpha_c)``), or along its impulse when a model gives no
    plane."""
    if result.plane_angle is not None:
        return math.sin(result.plane_angle), -math.cos(result.plane_angle)
    jx, jy = (float(v) for v in result.impulse)
    size = math.hypot(jx, jy)
    return (jx / size, jy / size) if size > 0.0 else (0.0, 0.0)


def frame_dict(frame: tuple) -> dict:
    """One impact step's picture from :meth:`World._frame`'s raw record: ``{t, point, plane_deg,
    interfaces, poses: {id: [x, y, heading_deg]}, outlines: {id: body-axes outline}}``."""
    t, point, plane_angle, interfaces, poses = frame
    return {"t": t, "point": None if point is None else [float(v) for v in point],
            "plane_deg": None if plane_angle is None else math.degrees(plane_angle),
            "interfaces": interfaces,
            "poses": {vid: [x, y, math.degrees(angle)] for vid, x, y, angle, _ in poses},
            "outlines": {vid: outline for vid, _, _, _, outline in poses}}


class World:
    """The vehicles as pymunk bodies, the fixed obstacles, and the impacts between them.

    Parameters
    ----------
    vehicles : sequence of VehicleSpec
        In any order; pairs are always handled in the order of their ids.
    impact_model : ImpactModel
        Resolves every pair (vehicle-vehicle or vehicle-obstacle) that comes into contact.
    max_duration : float
        [s] an impact still going after this long is ended and reported as ``max_duration``.
    road : Road, optional
    tire_models : dict, optional
        ``{vehicle id: TireModel}`` for the vehicles with a chassis.
    obstacles : sequence of Obstacle, optional
        Static: shapes on pymunk's static body (a constrained Delaunay triangulation of the
        polygon, so the broad phase follows a bent wall), infinite mass in the impact model.
    t0 : float, optional
        [s] the time the vehicles' states are at (negative when the run starts before first
        contact, see :mod:`recon.simulation.pre_impact`).
    engaged : sequence of Engagement, optional
        The ``[[engaged]]`` pairs: welded at the end of their first impact's compression
        (:mod:`recon.simulation.engine.welds`).
    """

    def __init__(self, vehicles: list[VehicleSpec], impact_model: ImpactModel, max_duration: float,
                 road: Road | None = None, tire_models: dict[str, TireModel] | None = None,
                 obstacles: list[Obstacle] | tuple = (), t0: float = 0.0, engaged: tuple = ()) -> None:
        entities: list[VehicleSpec | Obstacle] = sorted([*vehicles, *obstacles], key=lambda e: e.id)
        self.entities = entities
        self.obstacle = [isinstance(e, Obstacle) for e in entities]
        self.vehicle_indices = [k for k, e in enumerate(entities) if not self.obstacle[k]]
        self.model = impact_model
        self.max_duration = max_duration
        self.road = road if road is not None else Road()
        self.clock = Clock()
        friction = RoadFriction(self.road)
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.damping = 1.0
        #: the built-in tire models' forces, all vehicles in one compiled call per step; a model
        #: from another package is its vehicle's velocity_func instead (the Python seam)
        self.tire_phase = TirePhase(self.space, friction, self.clock)
        self.bodies: list[pymunk.Body] = []
        self.outlines: list[np.ndarray] = []
        self.drives: list[TireDrive | None] = []
        #: per vehicle slot, its wheels as the run started them (a recorder reads them: recon.result.edr)
        self.start_wheels: dict[int, WheelSet] = {}
        self.radii: list[float] = []
        self.shapes: dict[int, pymunk.Poly] = {}  #: each vehicle's hull in pymunk (the broad phase)
        triangles = []  #: the obstacles' triangles, global frame, counter-clockwise (near_contact)
        #: the static loads of the vehicles of many axles and of combinations (recon.scene.statics)
        axle_loads = combination_loads([e for e in entities if not isinstance(e, Obstacle)], self.road.gravity)
        #: every vehicle of a combination -> the id of the vehicle that leads it
        self.combination = combinations([e for e in entities if not isinstance(e, Obstacle)])
        group_of = {root: g + 1 for g, root in enumerate(sorted(set(self.combination.values())))}
        for index, spec in enumerate(entities):
            drive = None
            outline = as_outline(spec.outline)
            if isinstance(spec, Obstacle):
                body = self.space.static_body
                for corners in obstacle_triangles(spec.outline):
                    triangles.append(list(corners))
                    shape = pymunk.Poly(body, list(corners))
                    shape.collision_type = OBSTACLE
                    shape.recon_index = index
                    self.space.add(shape)
            else:
                body = pymunk.Body(spec.mass, spec.yaw_inertia)
                body.position = spec.position
                body.angle = spec.heading
                body.velocity = spec.velocity
                body.angular_velocity = spec.yaw_rate
                shape = pymunk.Poly(body, [tuple(p) for p in outline])
                shape.collision_type = VEHICLE
                shape.recon_index = index
                if spec.id in self.combination:  # the bodies of one combination never collide
                    shape.filter = pymunk.ShapeFilter(group=group_of[self.combination[spec.id]])
                self.shapes[index] = shape
                if spec.chassis is not None:
                    tire = (tire_models or {}).get(spec.id)
                    wheels = WheelSet.build(spec.chassis, spec.mass, spec.yaw_inertia, self.road.gravity, tire,
                                            axle_loads.get(spec.id))
                    self.start_wheels[index] = wheels
                    phase = self.tire_phase if compiled_tire(tire) is not None else None
                    drive = TireDrive(wheels, self.clock, friction, phase)
                    drive.attach(body)
                self.space.add(body, shape)
            self.bodies.append(body)
            self.outlines.append(outline)
            self.drives.append(drive)
            self.radii.append(float(np.sqrt((outline ** 2).sum(axis=1)).max()))
        self.at_rest = list(self.obstacle)  # obstacles are always at rest
        #: each body's mass and yaw inertia as pymunk keeps them (they never change)
        self._masses = [math.inf if self.obstacle[k] else b.mass for k, b in enumerate(self.bodies)]
        self._moments = [math.inf if self.obstacle[k] else b.moment for k, b in enumerate(self.bodies)]
        #: the couplings of the combinations: pymunk joints, their answer to impacts, their forces
        self.couplings = Couplings(self.space, self.bodies, entities)
        #: per vehicle slot, its combination's group (0: alone): near_contact skips a group's own pairs
        self._groups = np.array([group_of.get(self.combination.get(entities[k].id), 0) for k in self.vehicle_indices],
                                dtype=np.int64)
        #: every body index of each body's combination (itself alone if in none)
        self._group_members = {k: [j for j in self.vehicle_indices
                                   if self.combination.get(entities[j].id, -1) == self.combination.get(spec.id)]
                               if spec.id in self.combination else [k]
                               for k, spec in enumerate(entities)}
        self._bind_state(triangles)
        self.tire_phase.bind(self._row_of)
        self._seam_drives = [d for d in self.drives if d is not None and d.phase is None]
        self.original_outlines = [o.copy() for o in self.outlines]
        self.damaged = [False] * len(entities)
        #: per vehicle: the wheel states in force, from t = 0 and after each impact
        self.wheel_history: list[list[dict]] = [
            [self._wheel_record(k, t0, "scene", {})] if self.drives[k] is not None else []
            for k in range(len(entities))]
        #: {pair: shapes of the pair touching}: a pair is in it from the step its hulls begin to touch
        #: to the step they are found apart (pymunk's begin and separate: no callback per step while
        #: they touch, where a pre_solve callback would cost some 8 us per shape pair and step)
        self._touch: dict = {"touching": {}, "error": None}
        self.space.on_collision(VEHICLE, VEHICLE, begin=_on_touch, separate=_on_separate, data=self._touch)
        self.space.on_collision(VEHICLE, OBSTACLE, begin=_on_touch, separate=_on_separate, data=self._touch)
        self.active: dict[tuple[int, int], ActiveImpact] = {}
        self.separated: dict[tuple[int, int], ActiveImpact] = {}  #: ended, within the rejoin window
        self.resting: dict[tuple[int, int], Any] = {}  #: pairs in a push or resting contact: model state
        self.resting_record: dict[tuple[int, int], ActiveImpact] = {}  #: the impact a resting contact followed
        #: instantaneous impacts that ended in contact (final, but a blow within the rejoin window
        #: continues them)
        self.latched: dict[tuple[int, int], ActiveImpact] = {}
        self.finished: list[ActiveImpact] = []
        #: entities on which a contact acted (gave an impulse) in the last step: none of them may
        #: be put to rest after it
        self.acted: set[int] = set()
        #: impacts begun plus impacts ended for the first time: what the trajectory samples
        #: besides its output grid (a touch that rejoins its impact is no new event)
        self.events = 0
        self.t = float(t0)
        self._step = 0.0  #: [s] the step being taken
        #: the engaged pairs' welds; a welded pair is neither active, separated, resting nor latched
        self.welds = Welds(self, tuple(engaged))

    @property
    def specs(self) -> list:
        """Every entity (vehicles and obstacles), in id order; index as in ``bodies``."""
        return self.entities

    # -- state -----------------------------------------------------------------------------
    def participant(self, index: int) -> Participant:
        """A pure snapshot of one vehicle or obstacle for the impact model."""
        spec = self.entities[index]
        if self.obstacle[index]:
            return _participant(id=spec.id, mass=math.inf, yaw_inertia=math.inf, stiffness=spec.stiffness,
                                position=np.zeros(2), angle=0.0, velocity=np.zeros(2), yaw_rate=0.0,
                                outline=self.outlines[index])
        if not self._fresh:  # the state read after pymunk's step, before any impulse of this step, or now
            self._refresh()
        row = self._state[self._row_of_index[index]]
        angle, w = row[0].item(), row[5].item()
        return _participant(id=spec.id, mass=self._masses[index], yaw_inertia=self._moments[index],
                            stiffness=spec.stiffness, position=row[1:3].copy(), angle=angle, velocity=row[3:5].copy(),
                            yaw_rate=w, outline=self.outlines[index])

    def state(self, index: int) -> tuple[float, float, float, float, float, float]:
        """``(x, y, heading [rad], vx, vy, yaw_rate [rad/s])`` of one vehicle."""
        row = self._row_of_index.get(index)
        if self._fresh and row is not None:
            a, x, y, vx, vy, w = self._state[row].tolist()
            return (x, y, a, vx, vy, w)
        b = self.bodies[index]
        return (b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity)

    # -- every body's state, read at once ----------------------------------------------------
    def _bind_state(self, triangles: list) -> None:
        """Rows of ``pymunk.batch`` for the bodies, and the arrays of :meth:`near_contact`."""
        from recon.simulation.engine.batch import StateReader, body_rows

        self._row_of = body_rows(self.space)
        self._n_rows = len(self._row_of)
        self._row_of_index = {k: self._row_of[self.bodies[k].id] for k in self.vehicle_indices}
        self._rows = np.array([self._row_of_index[k] for k in self.vehicle_indices], dtype=np.int64)
        self._slot_of = {k: n for n, k in enumerate(self.vehicle_indices)}
        self._reader = StateReader(self.space, self._n_rows)
        self._state = self._reader.read()
        self._fresh = False
        self._resting = np.zeros(len(self.vehicle_indices), dtype=np.bool_)  #: at_rest, by vehicle slot
        #: by vehicle slot, the slot of the vehicle welded to it (-1: none): near_contact skips the pair
        self._partner = np.full(len(self.vehicle_indices), -1, dtype=np.int64)
        self._candidates = np.zeros(len(self.vehicle_indices), dtype=np.int64)
        self._radii = np.array([self.radii[k] for k in self.vehicle_indices], dtype=float)
        width = max([len(self.outlines[k]) for k in self.vehicle_indices] + [3])
        self._hulls = np.zeros((len(self.vehicle_indices), width, 2))
        self._hull_counts = np.zeros(len(self.vehicle_indices), dtype=np.int64)
        self._outlines = np.zeros((len(self.vehicle_indices), width, 2))
        self._outline_counts = np.zeros(len(self.vehicle_indices), dtype=np.int64)
        #: whether pymunk's shape holds this hull (at first it holds pymunk's own hull of the outline)
        self._hull_set = [False] * len(self.vehicle_indices)
        for k in self.vehicle_indices:
            self._set_hull(k, self.outlines[k], pymunk_too=False)
        self._triangles = np.array(triangles, dtype=float).reshape(-1, 3, 2)
        centres = self._triangles.mean(axis=1)
        reach = np.sqrt(((self._triangles - centres[:, None, :]) ** 2).sum(axis=2)).max(axis=1, initial=0.0)
        self._tri_circles = np.column_stack((centres, reach)).reshape(-1, 3)

    def _refresh(self) -> None:
        """Read every body's state (angle, x, y, vx, vy, w by pymunk.batch row) in one call.

        The read stays valid until a body changes: bodies change only in :meth:`step` (which reads
        again at its end) and :meth:`update_rest` (which writes what it changes into the read as
        well), so the next step's tire phase starts from it.
        """
        self._state = self._reader.read()
        self._fresh = True

    def _set_hull(self, k: int, outline: np.ndarray, pymunk_too: bool = True) -> None:
        """Vehicle ``k``'s outline as it is now and its convex hull: the hull is its pymunk shape
        (the broad phase, a hull of the crushed outline: a corner cut off no longer counts), and
        both go to :meth:`near_contact`."""
        outline = np.ascontiguousarray(outline, dtype=np.float64)
        slot = self._slot_of[k]
        if len(outline) > self._outlines.shape[1]:
            for name in ("_hulls", "_outlines"):
                old = getattr(self, name)
                wider = np.zeros((old.shape[0], len(outline), 2))
                wider[:, :old.shape[1]] = old
                setattr(self, name, wider)
        n, radius, changed = pk.pack_outline(outline, slot, self._hulls, self._hull_counts, self._outlines,
                                             self._outline_counts)
        if radius > self.radii[k]:  # thinning may move a boundary out by a fraction of a millimetre
            self.radii[k] = radius
            self._radii[slot] = radius
        if pymunk_too and n >= 3 and (changed or not self._hull_set[slot]):  # (the same hull again: it is there)
            self.shapes[k].unsafe_set_vertices(self._hulls[slot, :n].tolist(), _IDENTITY)
            self._hull_set[slot] = True

    def _set_outline(self, k: int, outline: np.ndarray) -> None:
        """Entity ``k``'s outline is cut: keep it, and a vehicle's hull with it."""
        if outline is self.outlines[k]:
            return
        self.outlines[k] = outline
        if k in self._slot_of:
            self._set_hull(k, outline)

    def kinetic_energy(self, indices: tuple[int, ...]) -> float:
        """[J] translational plus yaw kinetic energy of some vehicles (obstacles have none)."""
        return sum(0.5 * self.bodies[k].mass * self.bodies[k].velocity.length_squared
                   + 0.5 * self.bodies[k].moment * self.bodies[k].angular_velocity ** 2
                   for k in indices if not self.obstacle[k])

    def velocities(self, indices: tuple[int, ...]) -> dict:
        """``{id: {vx, vy, yaw_rate_deg_s}}`` (zeros for an obstacle)."""
        out = {}
        for k in indices:
            if self.obstacle[k]:
                out[self.entities[k].id] = {"vx": 0.0, "vy": 0.0, "yaw_rate_deg_s": 0.0}
            else:
                b = self.bodies[k]
                out[self.entities[k].id] = {"vx": b.velocity.x, "vy": b.velocity.y,
                                            "yaw_rate_deg_s": math.degrees(b.angular_velocity)}
        return out

    # -- stepping --------------------------------------------------------------------------
    def step(self, dt: float) -> None:
        """Advance by ``dt`` [s]: the tire phase sets the wheel forces, pymunk moves the bodies,
        then every contact goes through the impact model."""
        self.acted.clear()
        self._step = dt
        self.clock.t = self.t
        self.tire_phase.apply(dt, self._state if self._fresh else None)
        self._fresh = False
        couplings = self.couplings.couplings
        if couplings:
            self.couplings.hold({k for pair in self.active for k in pair})  # an impact holds its combination
            self.couplings.before_step()
        self.space.step(dt)
        if self._touch["error"] is not None:
            raise SimulationError(f"collision callback failed: {self._touch['error']}")
        for drive in self._seam_drives:
            if drive.error is not None:
                raise SimulationError(f"tire force callback failed: {drive.error}")
        self.t += dt
        touching = self._touch["touching"]
        if couplings:
            self.couplings.after_step(dt, self._seam_force)
        if self.welds:
            self.welds.hold(dt)  # welded pairs: their poses and common motion (the tire forces shared)
        if touching or self.active or self.resting:
            self._refresh()  # the participants' state, until an impulse changes a body
            for pair in sorted({*touching, *self.active, *self.resting}):
                if not self.welds.welded(pair):
                    self._resolve(pair, dt)
            if self.welds and self.acted & self.welds.members():
                self.welds.hold(dt, only=self.acted)  # other contacts' impulses on a welded body: shared
                self._fresh = False
        if couplings:
            held = self.acted | self.couplings.manual()
            if held:  # the couplings answer the impacts of this step at once (and hold those out of pymunk)
                self._fresh = False
                self.couplings.answer_impacts(held, dt)
            self.couplings.finish_step(self.t, dt)
        if self.separated or self.latched:
            self.settle()
        self._refresh()

    def _seam_force(self, k: int) -> tuple[float, float]:
        """[N] the force a Python-seam drive applied to body k in the last step."""
        drive = self.drives[k]
        return drive.applied if drive is not None and drive.phase is None else (0.0, 0.0)

    def finite(self) -> bool:
        """Whether every body's state is a finite number."""
        if not self._fresh:
            self._refresh()
        return vk.all_finite(self._state)

    def _after_impact(self, k: int) -> None:
        """Apply ``after_impact`` at the end of the vehicle's first impact; record the wheel states."""
        spec, drive = self.specs[k], self.drives[k]
        damage = spec.after_impact
        if damage is not None and not self.damaged[k]:
            self.damaged[k] = True
            jammed = {}
            if damage.wheel_damage == "auto":
                jammed = jammed_wheels(self.original_outlines[k], self.outlines[k],
                                       drive.wheels.positions, damage.jam_distance)
            drive.wheels = drive.wheels.damaged(damage, self.t, self.road.gravity, jammed)
            self.wheel_history[k].append(self._wheel_record(k, self.t, "after_impact", jammed))
        else:
            self.wheel_history[k].append(self._wheel_record(k, self.t, "unchanged", {}))

    def _wheel_record(self, k: int, t: float, source: str, jammed: dict) -> dict:
        wheels = self.drives[k].wheels
        return {"t": t, "source": source, "wheels": wheels.states(),
                "auto": {name: f"crush within {d:.3f} m of the wheel" for name, d in jammed.items()},
                "rolling_resistance": wheels.rolling_resistance, "steer_deg": math.degrees(wheels.steer),
                "drag_g": wheels.drag / self.road.gravity}

    # -- the tire phase --------------------------------------------------------------------
    def in_impact(self, index: int) -> bool:
        """Whether an impact model owns this vehicle now (an impact with the tires off)."""
        return any(index in pair and impact.tires_off for pair, impact in self.active.items())

    def in_contact(self, index: int) -> bool:
        """Whether a contact acts on this body: an impact is going on (whatever the tires do), or
        a contact of the last step (impact, resting contact or a pair that just touched) gave it
        an impulse."""
        return index in self.acted or any(index in pair for pair in self.active)

    def update_rest(self, rest_speed: float, rest_yaw_rate: float) -> None:
        """Latch vehicles that have come to rest (their velocities are zeroed and stay zero).

        No body is latched while a contact acts on it (:meth:`in_contact`): zeroing a body that a
        contact pushes would take momentum out of the pair. Nor is a body without wheels (no road
        force can have stopped it) unless it stands still already: a free body keeps its momentum.
        """
        if not self._fresh:
            self._refresh()
        n = vk.rest_candidates(self._state, self._rows, self._resting, rest_speed, rest_yaw_rate, self._candidates)
        self._latch(n)

    def after_step(self, rest_speed: float, rest_yaw_rate: float, horizon: float | None = None) -> bool | None:
        """The checks after a step, in one compiled call (:func:`recon.simulation.engine.proximity.after_step`):
        None if a body's state is not finite (nothing else done); else the vehicles that have come
        to rest are latched (:meth:`update_rest`) and the answer is whether a contact is near
        within ``horizon`` [s] (:meth:`near_contact`; False without a horizon, and while an impact
        or a resting contact goes on, when the fine step is taken anyway)."""
        if not self._fresh:
            self._refresh()
        need = horizon is not None and not (self.active or self.resting)
        finite, n, near = pk.after_step(self._state, self._rows, self._resting, rest_speed, rest_yaw_rate,
                                        self._candidates, self._radii, self._hulls, self._hull_counts, self._outlines,
                                        self._outline_counts, self._triangles, self._tri_circles,
                                        horizon if need else 0.0, NEAR_MARGIN, need, self._groups,
                                        self._partner)
        if not finite:
            return None
        if n and self._latch(n) and need:
            near = self.near_contact(horizon)  # type: ignore[arg-type]
        return near

    def _latch(self, n: int) -> bool:
        """Put to rest those of the first ``n`` rest candidates that may be (see :meth:`update_rest`);
        whether any was."""
        latched = False
        candidates = {self.vehicle_indices[slot] for slot in self._candidates[:n].tolist()}
        for k in sorted(candidates):
            if self.at_rest[k]:
                continue  # latched with its combination already
            group = self._group_members[k]
            # a combination comes to rest as one: every body slow (or at rest), none in contact
            if any(not (j in candidates or self.at_rest[j]) or self.in_contact(j) for j in group):
                continue
            partner = int(self._partner[self._slot_of[k]])
            if partner >= 0 and not self._resting[partner] and (
                    self.vehicle_indices[partner] not in candidates or self.in_contact(self.vehicle_indices[partner])):
                continue  # a welded pair comes to rest together (zeroing one alone would stop half the body)
            if all(self.drives[j] is None for j in group) and any(
                    self._state[self._row_of_index[j], 3:6].any() for j in group):
                continue
            for j in group:
                body = self.bodies[j]
                body.velocity = (0.0, 0.0)
                body.angular_velocity = 0.0
                self._state[self._row_of_index[j], 3:6] = 0.0  # the state read stays the bodies' state
                self._set_rest(j, True)
            latched = True
        return latched

    def _set_rest(self, index: int, value: bool) -> None:
        self.at_rest[index] = value
        if index in self._slot_of:
            self._resting[self._slot_of[index]] = value
        drive = self.drives[index]
        if drive is not None:
            drive.at_rest = value

    def all_at_rest(self) -> bool:
        """Every vehicle at rest, no impact going on."""
        return all(self.at_rest) and not self.active and not self.separated

    def near_contact(self, horizon: float) -> bool:
        """Whether two vehicles, or a moving vehicle and an obstacle, could touch within
        ``horizon`` [s] (or already do): the outlines' distance against how fast the bodies can
        close it (:func:`recon.simulation.engine.proximity.near_contact`; 1 cm to spare)."""
        if not self._fresh:
            self._refresh()
        return pk.near_contact(self._state, self._rows, self._radii, self._hulls, self._hull_counts, self._outlines,
                               self._outline_counts, self._triangles, self._tri_circles, horizon, NEAR_MARGIN,
                               self._groups, self._partner)

    def set_partners(self, partners: dict[int, int]) -> None:
        """The welded pairs now, ``{index: partner index}`` (near_contact and rest skip them as pairs)."""
        self._partner[:] = -1
        for k, other in partners.items():
            self._partner[self._slot_of[k]] = self._slot_of[other]

    def wake(self, index: int) -> None:
        """A body at rest moves again (its welded partner moved it)."""
        self._set_rest(index, False)

    def _apart(self, pair: tuple[int, int]) -> bool:
        """Whether the pair's outlines are clear of each other now (only their hulls touch)."""
        poses = []
        for k in pair:
            if self.obstacle[k]:
                poses.append((0.0, 0.0, 0.0))
            elif self._fresh:
                angle, x, y = self._state[self._row_of_index[k], :3].tolist()
                poses.append((x, y, angle))
            else:
                body = self.bodies[k]
                x, y = body.position
                poses.append((x, y, body.angle))
        a, b = (np.ascontiguousarray(self.outlines[k], dtype=np.float64) for k in pair)
        return pk.outlines_apart(a, poses[0], b, poses[1], OUTLINE_GAP)

    def _resolve(self, pair: tuple[int, int], dt: float) -> None:
        i, j = pair
        if pair not in self.active and pair not in self.resting and self._apart(pair):
            return  # only the hulls touch: the impact model would find no overlap (and change nothing)
        a, b = self.participant(i), self.participant(j)
        if pair in self.resting:
            if self._rest_contact(pair, a, b, dt):
                return
        impact = self.active.get(pair)
        if impact is None and pair in self.separated:
            impact = self.separated[pair]  # a touch within the rejoin window continues the impact
        reopened = None
        if impact is None and pair in self.latched:
            recent = self.latched[pair]
            if self.t - dt - recent.t_end <= REJOIN_WINDOW + 1e-12:
                impact = reopened = recent  # a blow soon after a rigid impulse: the same collision
        if impact is None:
            impact = ActiveImpact(
                pair=(a.id, b.id), model=self.model.name, t_start=self.t - dt,
                state=self.model.start(a, b), pre=self.velocities(pair),
                kinetic_energy_pre=self.kinetic_energy(pair),
                crushed_area={a.id: 0.0, b.id: 0.0},
                pre_pose={p.id: (float(p.position[0]), float(p.position[1]), float(p.angle)) for p in (a, b)},
            )
        result = self.model.step(impact.state, a, b, dt)
        if not result.contact and pair not in self.active:
            return  # only the hulls touched
        if pair not in self.active and pair not in self.separated and result.approach_speed < TIRES_OFF_CLOSING_SPEED:
            # touching slower than 1 m/s is no collision: resolve it as a resting contact, unrecorded
            self.resting[pair] = impact.state
            self._apply(pair, result)
            return
        if pair not in self.active:
            if reopened is not None:
                self.finished.remove(reopened)
                del self.latched[pair]
            elif pair not in self.separated:
                self.events += 1  # a new impact record begins (not one that rejoins)
            self.active[pair] = impact
            self.separated.pop(pair, None)
            impact.tires_off = not result.approach_speed < TIRES_OFF_CLOSING_SPEED  # nan: off
            for k in pair:
                if not self.obstacle[k]:
                    self._set_rest(k, False)
                if self.drives[k] is not None and impact.tires_off:
                    self.drives[k].enabled = False
        if result.contact:
            impact.steps += 1
            impact.t_last_contact = self.t
            impulse, work, normal_work, speeds = self._push(pair, result)
            impact.impulse = impact.impulse + impulse
            impact.dissipated += work
            impact.step_log.append(self._step_record(pair, result, dt, impulse, normal_work, speeds))
            if result.outline_a is not None:
                self._set_outline(i, result.outline_a)
            if result.outline_b is not None:
                self._set_outline(j, result.outline_b)
            impact.crushed_area[a.id] += result.crushed_area_a
            impact.crushed_area[b.id] += result.crushed_area_b
            impact.normal_force_max = max(impact.normal_force_max, result.normal_force)
            if result.point is not None:
                impact.impact_point_path.append([self.t, float(result.point[0]), float(result.point[1])])
                impact.impact_plane_path.append([self.t, math.degrees(result.plane_angle)])
            impact.frames.append(self._frame(pair, result))
        if impact.tires_off and result.contact and not result.compressing:
            # compression is over: what remains is rubbing or resting contact, against which the
            # tire forces are not negligible (the paper's assumption 1 no longer holds)
            impact.tires_off = False
            for k in pair:
                if self.drives[k] is not None and not self.in_impact(k):
                    self.drives[k].enabled = True
        if result.contact:  # steps without overlap (a push touches on and off) keep the quiet timer
            quiet = not result.compressing and result.approach_speed < RESTING_SPEED
            if quiet and impact.quiet_since is None:
                impact.quiet_since = (self.t, self.velocities(pair), self.kinetic_energy(pair), impact.dissipated,
                                      len(impact.step_log))
            elif not quiet:
                impact.quiet_since = None
        if self.welds.forms(pair, result) or (
                impact.quiet_since is not None and self.t - impact.quiet_since[0] >= RESTING_TIME - 1e-12
                and self.welds.forms(pair, _QUIET)):
            self._engage(pair, impact, result, dt)  # an engaged pair: welded at the end of the compression
        elif result.finished:
            self._end(pair, impact, "separation", latch=result.contact)
        elif impact.quiet_since is not None and self.t - impact.quiet_since[0] >= RESTING_TIME - 1e-12:
            self._end_resting(pair, impact)
        elif self.t - impact.t_start >= self.max_duration - 1e-12:
            self._end(pair, impact, "max_duration", latch=True)

    def _engage(self, pair: tuple[int, int], impact: ActiveImpact, result: Any, dt: float) -> None:
        """The end of an engaged pair's compression: weld the pair (the common motion of its
        momenta, :meth:`Welds.form`) and end the impact record with it (``ended_by = "engaged"``).

        The weld's impulse is the record's last step (no crush, and none of its work in an EES:
        it is in ``energy_dissipated``), so that the record's impulse is the whole momentum
        exchanged and ``post`` is the common motion.
        """
        i, j = pair
        last = next((s.point for s in reversed(impact.step_log) if s.point is not None), None)
        point = tuple(np.asarray(result.point, dtype=float).tolist()) if result.point is not None else last
        self._fresh = False
        impulse, work, pivot = self.welds.form(pair, point, dt, impact.t_start)
        self.acted.update(pair)
        jx, jy = (float(v) for v in impulse)
        size = math.hypot(jx, jy)
        impact.impulse = impact.impulse + np.array((jx, jy))
        impact.dissipated += work
        poses = tuple((self.bodies[k].position.x, self.bodies[k].position.y, self.bodies[k].angle) for k in pair)
        velocities = tuple((self.bodies[k].velocity.x, self.bodies[k].velocity.y, self.bodies[k].angular_velocity)
                           for k in pair)  # after the weld: what a recorder's accelerometer integrates
        impact.step_log.append(StepRecord(t=self.t, dt=dt, impulse=(jx, jy), point=pivot,
                                          normal=(jx / size, jy / size) if size > 0.0 else (0.0, 0.0),
                                          normal_work=0.0, crushed=(0.0, 0.0), poses=poses,  # type: ignore[arg-type]
                                          weld=True, velocities=velocities))  # type: ignore[arg-type]
        impact.engaged = True
        self._end(pair, impact, "engaged", latch=False)
        if not result.contact:  # Eq. (10): the impact ended with its last step that crushed
            impact.t_end = impact.t_last_contact

    def _end_resting(self, pair: tuple[int, int], impact: ActiveImpact) -> None:
        """The collision is over but the bodies stay in contact (a push, or resting against each other).

        The impact is recorded as it was when the quiet contact began; the contact goes on being
        resolved by the impact model (no interpenetration) but belongs to no impact record.
        """
        t_quiet, velocities, energy, dissipated, logged = impact.quiet_since
        self._end(pair, impact, "resting", latch=False)
        impact.t_end, impact.post, impact.kinetic_energy_post = t_quiet, velocities, energy
        impact.dissipated = dissipated
        del impact.step_log[logged:]
        self.separated.pop(pair, None)
        if impact not in self.finished:
            self.finished.append(impact)
        self.resting[pair] = impact.state
        self.resting_record[pair] = impact

    def _rest_contact(self, pair: tuple[int, int], a: Participant, b: Participant, dt: float) -> bool:
        """One step of a resting contact; False if it has turned into a new impact (closing fast)."""
        i, j = pair
        result = self.model.step(self.resting[pair], a, b, dt)
        if not result.contact:
            del self.resting[pair]
            self.resting_record.pop(pair, None)
            return True
        if not result.approach_speed < TIRES_OFF_CLOSING_SPEED:
            del self.resting[pair]  # a real blow while in contact: a new impact, from this step
            self.resting_record.pop(pair, None)
            return False
        self._apply(pair, result)
        return True

    def _push(self, pair: tuple[int, int], result: Any) -> tuple[np.ndarray, float, float, tuple | None]:
        """Apply a step's impulse: ``+J`` on the pair's second body, ``-J`` on the first, at the
        impact point (obstacles do not move); wake bodies at rest.

        Returns J, the kinetic energy it took from the pair, ``J . (g_before + g_after) / 2``
        with g the velocity of the first body relative to the second at the point: exact for an
        impulse (the kinetic energy is quadratic in the velocities), and the pair's own, whatever
        other contacts do to the same bodies in the same step; and the part of it the normal
        impulse did, ``J_n (g_n,before + g_n,after) / 2`` along the step's normal
        (:func:`step_normal`), the crush's share (recon.result.impact_report); and ``(g_n before, g_n
        after)``, the normal approach speed at the point just before and just after the impulse, at
        the instant it acts (None for a step without a point): what the impact did there.
        """
        i, j = pair
        impulse = np.asarray(result.impulse, dtype=float)
        jx, jy = impulse.tolist()
        work = normal_work = 0.0
        speeds = None
        if jx * jx + jy * jy == 0.0 and result.point is not None:
            nx, ny = step_normal(result)
            gx, gy = self._relative_velocity(pair, tuple(np.asarray(result.point, dtype=float).tolist()))
            speeds = (gx * nx + gy * ny,) * 2
        if jx * jx + jy * jy > 0.0:
            self.acted.update(pair)
            point = tuple(np.asarray(result.point, dtype=float).tolist())
            tau = result.rewind
            moving = [k for k in pair if not self.obstacle[k]]
            coupled = tau > 0.0 and any(len(self._group_members[k]) > 1 for k in moving)
            if coupled:  # the whole of a combination goes back: its coupling answers at that instant
                moving = sorted({j for k in moving for j in self._group_members[k]})
            for k in moving if tau > 0.0 else ():  # back to the instant the impulse acts
                body = self.bodies[k]
                body.position = body.position - body.velocity * tau
                body.angle = body.angle - body.angular_velocity * tau
                self._fresh = False  # (every change of a body makes the batch read stale)
            gx, gy = self._relative_velocity(pair, point)
            if not self.obstacle[j]:
                self.bodies[j].apply_impulse_at_world_point((jx, jy), point)
            if not self.obstacle[i]:
                self.bodies[i].apply_impulse_at_world_point((-jx, -jy), point)
            self._fresh = False
            hx, hy = self._relative_velocity(pair, point)
            if coupled:  # an instantaneous impulse on a combination
                self.couplings.answer_impacts(set(pair), self._step)
                self._fresh = False
            work = 0.5 * (jx * (gx + hx) + jy * (gy + hy))
            nx, ny = step_normal(result)
            normal_work = 0.5 * (jx * nx + jy * ny) * ((gx + hx) * nx + (gy + hy) * ny)
            speeds = (gx * nx + gy * ny, hx * nx + hy * ny)
            for k in moving if tau > 0.0 else ():  # and forward again with the new velocities
                body = self.bodies[k]
                body.position = body.position + body.velocity * tau
                body.angle = body.angle + body.angular_velocity * tau
            self._fresh = False
        if jx * jx + jy * jy > 0.0:
            for k in pair:
                for j in self._group_members[k] if not self.obstacle[k] else ():
                    if self.at_rest[j]:  # a combination wakes as one
                        self._set_rest(j, False)
        return impulse, work, normal_work, speeds

    def _step_record(self, pair: tuple[int, int], result: Any, dt: float, impulse: np.ndarray,
                     normal_work: float, speeds: tuple | None = None) -> StepRecord:
        """One applied impact step for the report (recon.result.impact_report)."""
        poses = tuple((0.0, 0.0, 0.0) if self.obstacle[k] else self._pose(k) for k in pair)
        point = None if result.point is None else (float(result.point[0]), float(result.point[1]))
        velocities = tuple((0.0, 0.0, 0.0) if self.obstacle[k] else self._velocity(k) for k in pair)
        jx, jy = impulse.tolist()
        return step_record(t=self.t, dt=dt, impulse=(jx, jy), point=point,
                           normal=step_normal(result), normal_work=normal_work,
                           crushed=(float(result.crushed_area_a), float(result.crushed_area_b)),
                           poses=poses, instantaneous=result.rewind > 0.0,  # type: ignore[arg-type]
                           normal_speed_before=None if speeds is None else float(speeds[0]),
                           normal_speed_after=None if speeds is None else float(speeds[1]),
                           velocities=velocities)  # type: ignore[arg-type]

    def _relative_velocity(self, pair: tuple[int, int], point: tuple[float, float]) -> tuple[float, float]:
        """[m/s] velocity of ``pair``'s first body relative to its second at a global point.

        From one batch read of the bodies: ``v + w x r`` with ``r`` from the CG to the point,
        as pymunk's ``velocity_at_world_point`` computes it (``cpBodyGetVelocityAtWorldPoint``:
        ``v + perp(r) w``, the same operations; tests/test_engine_glue.py checks the bits).
        """
        if not self._fresh:
            self._refresh()
        px, py = point
        out = []
        for k in pair:
            if self.obstacle[k]:
                out.append((0.0, 0.0))
                continue
            _, x, y, vx, vy, w = self._state[self._row_of_index[k]].tolist()
            rx, ry = px - x, py - y
            out.append((vx + (-ry) * w, vy + rx * w))
        (ax, ay), (bx, by) = out
        return ax - bx, ay - by

    def _apply(self, pair: tuple[int, int], result: Any) -> None:
        """A resting-contact step: its impulse on the bodies and its cut on the outlines.

        Crush during a resting contact that follows an impact is added to that impact's record,
        so that the recorded crushed areas always add up to what the outlines lost.
        """
        i, j = pair
        record = self.resting_record.get(pair)
        if record is not None and result.contact:
            ids = (self.entities[i].id, self.entities[j].id)
            record.crushed_area[ids[0]] += result.crushed_area_a
            record.crushed_area[ids[1]] += result.crushed_area_b
        self._push(pair, result)
        for k, outline in ((i, result.outline_a), (j, result.outline_b)):
            if outline is not None:
                self._set_outline(k, outline)

    def _frame(self, pair: tuple[int, int], result: Any) -> tuple:
        """What a picture of this impact step needs, kept raw (see :func:`frame_dict`): a few
        hundred steps are kept (evenly spaced), only a few are ever drawn."""
        poses = []
        for k in pair:
            if self.obstacle[k]:
                poses.append((self.entities[k].id, 0.0, 0.0, 0.0, self.outlines[k]))
            else:
                x, y, angle = self._pose(k)
                poses.append((self.entities[k].id, x, y, angle, self.outlines[k]))
        return self.t, result.point, result.plane_angle, result.interfaces, poses

    def _velocity(self, k: int) -> tuple[float, float, float]:
        """``(vx, vy, yaw_rate)`` of vehicle ``k`` now, from the batch read (pymunk's own doubles)."""
        if not self._fresh:
            self._refresh()
        _, _, _, vx, vy, w = self._state[self._row_of_index[k]].tolist()
        return vx, vy, w

    def _pose(self, k: int) -> tuple[float, float, float]:
        """``(x, y, angle)`` of vehicle ``k`` now (one read of every body while none changes)."""
        if not self._fresh:
            self._refresh()
        angle, x, y = self._state[self._row_of_index[k], :3].tolist()
        return x, y, angle

    def _end(self, pair: tuple[int, int], impact: ActiveImpact, ended_by: str, latch: bool) -> None:
        """The pair separated (or the guard fired): free the bodies, apply damage on the first end.

        A separated impact waits ``REJOIN_WINDOW`` before it is final: a touch of the same pair
        within that time is the same collision going on (vehicles that rub or bounce once more).
        An instantaneous (rigid) impulse that leaves the bodies in contact is final at once, but
        a new blow of the pair (closing at least TIRES_OFF_CLOSING_SPEED) within the window
        reopens and continues its record (see ``latched``).
        """
        # Eq. (10) is detected at the first step that adds no crush; the impact itself ended with the
        # last step that did (its t_end), so that t_end - t_start = steps * dt for one contact phase
        impact.t_end = impact.t_last_contact if not latch and ended_by == "separation" else self.t
        impact.ended_by = ended_by
        impact.post = self.velocities(pair)
        impact.kinetic_energy_post = self.kinetic_energy(pair)
        del self.active[pair]
        first_end = not impact.separated_once
        impact.separated_once = True
        if first_end:
            impact.t_separation = self.t  # when the separation was found: after_impact applies now
            self.events += 1
        for k in pair:
            if self.drives[k] is not None and not self.in_impact(k):
                if first_end:
                    self._after_impact(k)
                self.drives[k].enabled = True
        if ended_by == "separation" and not latch:
            self.separated[pair] = impact
        elif ended_by != "resting":
            self.finished.append(impact)
        if latch:  # still in contact (a rigid impulse, or the guard): go on as a resting contact
            self.resting[pair] = impact.state
            self.resting_record[pair] = impact
            if ended_by == "separation":
                self.latched[pair] = impact

    def settle(self, everything: bool = False) -> None:
        """Make final the separated impacts whose rejoin window has passed (all of them if asked)."""
        for pair, impact in list(self.separated.items()):
            if everything or self.t - impact.t_end > REJOIN_WINDOW + 1e-12:
                del self.separated[pair]
                self.finished.append(impact)
        for pair, impact in list(self.latched.items()):
            if everything or self.t - impact.t_end > REJOIN_WINDOW + 1e-12:
                del self.latched[pair]
