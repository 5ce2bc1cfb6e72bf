"""The in-memory scene: plain frozen dataclasses, SI units on every field.

A :class:`Scene` is what :func:`recon.load_scene` returns and what :func:`recon.simulate`
runs. It is fully resolved: ``[placement]`` has already been turned into positions and
headings, defaults are filled in, and every vehicle carries its outline in body axes.
Conventions are those of :mod:`recon.units`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

__all__ = [
    "WHEELS",
    "Axle",
    "Hitch",
    "axle_wheel_names",
    "AfterImpact",
    "PreImpact",
    "RestitutionLaw",
    "Obstacle",
    "Chassis",
    "FrictionZone",
    "FaceStiffness",
    "Stiffness",
    "FACES",
    "Road",
    "VehicleSpec",
    "ImpactSettings",
    "Placement",
    "Engagement",
    "SimulationSettings",
    "Scene",
    "rectangle_outline",
    "combinations",
    "IMPACT_DEFAULTS",
]

Point = tuple[float, float]


def rectangle_outline(length: float, width: float) -> tuple[Point, ...]:
    """Counter-clockwise rectangle centred on the CG, body axes (x forward, y left) [m]."""
    hx, hy = 0.5 * length, 0.5 * width
    return ((hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy))


#: Wheel names, in the order used everywhere (front left, front right, rear left, rear right).
WHEELS = ("front_left", "front_right", "rear_left", "rear_right")

#: A wheel state: "unlocked" (free rolling), "locked" (full sliding) or a braking fraction 0..1
#: of the available longitudinal force mu * Fz.
WheelState = str | float


def axle_wheel_names(n: int) -> tuple[str, ...]:
    """The wheels of ``n`` axles given as ``axles = [...]``, in order: ``axle1_left``, ``axle1_right``,
    ``axle2_left``, ... (axle 1 is the first listed, the frontmost)."""
    return tuple(f"axle{k}_{side}" for k in range(1, n + 1) for side in ("left", "right"))


@dataclass(frozen=True)
class Axle:
    """One axle of ``axles = [...]``: two wheels at ``(x, +-track/2)`` in body axes."""

    x: float  #: [m] ahead of the CG (negative: behind)
    track: float  #: [m] between the left and right wheels (dual tires: between the pairs' centres)
    steered: bool = False  #: its wheels turn by the steer angle
    dual: bool = False  #: twin tires each side: two tires at the pair's centre, each with half the load


@dataclass(frozen=True)
class Hitch:
    """A towed vehicle's coupling (``[vehicles.hitch]``): its ``kingpin`` joined to the towing
    vehicle's point ``at`` by a pin (a pymunk PivotJoint), the articulation held within
    ``+- articulation_limit_deg`` by a stop. The articulation is the towing vehicle's heading minus
    the towed one's (positive: the tower has turned left of the towed vehicle)."""

    to: str  #: the towing vehicle's id
    at: Point  #: [m] the coupling point on the towing vehicle, its body axes
    kingpin: Point  #: [m] the same point on the towed vehicle, its body axes
    articulation_limit_deg: float = 90.0  #: [deg] the stop
    articulation_deg: float = 0.0  #: [deg] at t = 0
    release_force: float | None = None  #: [N] the coupling breaks above it; None: never


@dataclass(frozen=True)
class Chassis:
    """The four-wheel vehicle model that moves a vehicle outside impacts (paper, refs. 8-9).

    Wheels sit at (+-track/2) on the front axle (``cg_to_front_axle`` ahead of the CG) and on
    the rear axle (``wheelbase - cg_to_front_axle`` behind it). Wheel loads are static (from the
    CG position), plus quasi-static load transfer when ``cg_height`` is given (see
    :func:`recon.simulation.vehicle.model.wheel_loads`).
    """

    wheelbase: float  #: [m]
    track_front: float  #: [m]
    track_rear: float  #: [m]
    cg_to_front_axle: float  #: [m] default half the wheelbase
    wheels: tuple[WheelState, ...] = ("unlocked",) * 4  #: in wheel_names order
    rolling_resistance: float = 0.01  #: [-] of the wheel load, on free-rolling and braked wheels
    steer_deg: float = 0.0  #: [deg] front wheels, CCW (to the left) positive
    tire_model: str = "linear"  #: a registered tire model name
    tire_params: tuple[tuple[str, float], ...] = ()  #: the model's parameters, as given
    inputs: tuple[tuple[float, float, float], ...] = ()  #: [t s, steer_deg, brake 0..1] rows
    cg_height: float | None = None  #: [m] CG above the road; None: static wheel loads (no load transfer)
    roll_share_front: float = 0.5  #: [-] the front axle's share of the lateral load transfer
    #: ``axles = [...]``: the axles front to back, instead of the two-axle keys (which then hold the first
    #: axle's x as cg_to_front_axle, the first to last axle as wheelbase and their tracks); empty: two axles
    axles: tuple[Axle, ...] = ()

    @property
    def cg_to_rear_axle(self) -> float:
        """[m]"""
        return self.wheelbase - self.cg_to_front_axle

    @property
    def wheel_names(self) -> tuple[str, ...]:
        """The wheels' names in order: :data:`WHEELS` for two axles, :func:`axle_wheel_names` with ``axles``."""
        return axle_wheel_names(len(self.axles)) if self.axles else WHEELS

    def axle_list(self) -> tuple[Axle, ...]:
        """Every axle, front to back: ``axles``, or the two of the two-axle keys (the front one steered)."""
        if self.axles:
            return self.axles
        return (Axle(self.cg_to_front_axle, self.track_front, steered=True),
                Axle(-self.cg_to_rear_axle, self.track_rear))

    def wheel_positions(self) -> tuple[Point, ...]:
        """[m] body-axes positions of the wheels, in :attr:`wheel_names` order (left then right per axle)."""
        if self.axles:
            return tuple(p for a in self.axles for p in ((a.x, 0.5 * a.track), (a.x, -0.5 * a.track)))
        a, b = self.cg_to_front_axle, self.cg_to_rear_axle
        tf, tr = 0.5 * self.track_front, 0.5 * self.track_rear
        return ((a, tf), (a, -tf), (-b, tr), (-b, -tr))


@dataclass(frozen=True)
class AfterImpact:
    """Damage and driver reaction applied when the vehicle's first impact ends (``[vehicles.after_impact]``).

    ``None`` fields leave the scene's value in force.
    """

    wheels: tuple[WheelState | None, ...] = (None,) * 4  #: in the chassis' wheel_names order
    rolling_resistance: float = 0.0  #: [-] added to every wheel's (damage drag on the tires)
    steer_deg: float | None = None  #: [deg] front wheels knocked over by the crush (overrides steering)
    drag: float = 0.0  #: [g] body-on-tire and underbody drag: a deceleration drag * g against the CG velocity
    wheel_damage: str = "off"  #: "auto": lock wheels that the crush reaches (see jam_distance)
    jam_distance: float = 0.1  #: [m] the auto rule's reach from a wheel's position
    inputs: tuple[tuple[float, float, float], ...] = ()  #: [t from the impact's end, steer_deg, brake]


#: the faces of a vehicle, each with its own stiffness (see :class:`Stiffness`)
FACES = ("front", "rear", "left", "right")


@dataclass(frozen=True)
class FaceStiffness:
    """CRASH3 coefficients of one face (Campbell, SAE 740565): force per unit damage width
    ``F / w = A + B C`` at crush depth C.

    ``A = 0`` is the paper's linear-plastic spring with ``k = B`` (Eq. 6). How A and B act in
    the incremental impact model is derived in :mod:`recon.simulation.impact.crash3`.
    """

    A: float  #: [N/m] force per metre of damage width at the first millimetre of crush
    B: float  #: [N/m^2] force per metre of width per metre of crush: an area stiffness, k of Eq. (6)


@dataclass(frozen=True)
class Stiffness:
    """A vehicle's crush stiffness by face (``stiffness = { A = ..., B = ... }`` or per face).

    A plain number ``stiffness = k`` stays a float on :class:`VehicleSpec` (the paper's model);
    a table becomes this, with every face filled in (``side`` gives both ``left`` and ``right``).
    """

    front: FaceStiffness
    rear: FaceStiffness
    left: FaceStiffness
    right: FaceStiffness

    def face(self, name: str) -> FaceStiffness:
        """The coefficients of ``front``, ``rear``, ``left`` or ``right``."""
        return getattr(self, name)

    @classmethod
    def uniform(cls, a: float, b: float) -> Stiffness:
        """The same A and B on every face."""
        f = FaceStiffness(float(a), float(b))
        return cls(f, f, f, f)

    @property
    def representative(self) -> float:
        """[N/m^2] one area stiffness for code that takes a single k: the stiffest face's B."""
        return max(self.face(n).B for n in FACES)


@dataclass(frozen=True)
class PreImpact:
    """The vehicle's motion before first contact (``[vehicles.pre_impact]``), computed backwards.

    t = 0 is first contact and the vehicle's ``position``, ``heading_deg`` and velocity are its
    state then. The phase starts at the reaction point, ``duration`` before the contact (or
    ``distance`` before it along the CG path), where the driver perceives the danger and begins
    to react; the response (braking, steering) begins ``reaction_time`` later, and the brake
    force rises linearly over ``brake_lag``. ``inputs`` give the driver's inputs instead, rows
    ``[t <= 0, steer_deg, brake]``. See :mod:`recon.simulation.pre_impact`.
    """

    duration: float | None = None  #: [s] reaction point before first contact; or distance
    distance: float | None = None  #: [m] reaction point before first contact, along the CG path
    reaction_time: float = 0.0  #: [s] reaction point to response
    brake_lag: float = 0.0  #: [s] the brake force's linear rise after the response
    braking: float | None = None  #: [-] braking fraction of the response (of mu Fz per wheel)
    deceleration_g: float | None = None  #: [g] or the response's braking as a deceleration on [road] mu
    steer_deg: float | None = None  #: [deg] the response's front steer (None: the vehicle's steer_deg)
    inputs: tuple[tuple[float, float, float], ...] = ()  #: [t s (<= 0), steer_deg, brake] rows


@dataclass(frozen=True)
class Obstacle:
    """A fixed obstacle (``[[obstacles]]``): it never moves; rigid unless it has a stiffness."""

    id: str
    kind: str  #: "wall" | "pole" | "barrier"
    outline: tuple[Point, ...]  #: [m] plan-view polygon, global frame, counter-clockwise
    stiffness: float = math.inf  #: [N/m^2] k of Eq. (6); inf = rigid: all crush goes to the vehicle


@dataclass(frozen=True)
class FrictionZone:
    """A polygon of road with its own tire-road friction (gravel, grass, ice)."""

    polygon: tuple[Point, ...]  #: [m] global frame
    mu: float  #: [-]
    name: str = ""


@dataclass(frozen=True)
class Road:
    """The ``[road]`` table."""

    mu: float = 0.8  #: [-] tire-road friction outside every zone
    gravity: float = 9.81  #: [m/s^2]
    zones: tuple[FrictionZone, ...] = ()  #: the first zone containing a wheel decides its mu


@dataclass(frozen=True)
class VehicleSpec:
    """One vehicle as the scene gives it, resolved."""

    id: str  #: unique name, used as the key in results (``v1``)
    mass: float  #: [kg]
    yaw_inertia: float  #: [kg m^2] about the vertical axis through the CG
    length: float  #: [m] overall length
    width: float  #: [m] overall width
    #: [N/m^2] k of the linear-plastic spring, force per crushed area, Eq. (6); or CRASH3 A and B by face
    stiffness: float | Stiffness
    position: Point  #: [m] CG in the global frame at t = 0
    heading_deg: float  #: [deg] CCW from +x at t = 0
    velocity: Point  #: [m/s] CG velocity in the global frame at t = 0
    yaw_rate_deg_s: float = 0.0  #: [deg/s] CCW positive
    outline: tuple[Point, ...] = ()  #: [m] plan-view outline, body axes, CCW; rectangle if empty
    chassis: Chassis | None = None  #: wheels and tires; None = no tire forces (the body coasts)
    after_impact: AfterImpact | None = None  #: damage applied when the first impact ends
    #: the motion before first contact (t = 0): the run then starts earlier (recon.simulation.pre_impact)
    pre_impact: PreImpact | None = None
    hitch: Hitch | None = None  #: towed by another vehicle (its pose and velocity at t = 0 follow from it)
    #: keys recon estimated because the scene left them out (``("yaw_inertia",)``); results record it
    estimated: tuple[str, ...] = ()
    #: where each key the scene wrote came from: ``(("mass", "scene"), ("length", "vehicles/v1.toml"), ...)``
    #: (a vehicle file as the scene's ``use`` names it); keys not listed were estimated or defaulted.
    #: Provenance, not physics: two vehicles equal but for it compare equal
    sources: tuple[tuple[str, str], ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if not self.outline:
            object.__setattr__(self, "outline", rectangle_outline(self.length, self.width))

    @property
    def heading(self) -> float:
        """[rad] heading at t = 0, CCW from +x."""
        return math.radians(self.heading_deg)

    @property
    def yaw_rate(self) -> float:
        """[rad/s] yaw rate at t = 0, CCW positive."""
        return math.radians(self.yaw_rate_deg_s)

    @property
    def speed(self) -> float:
        """[m/s] magnitude of the initial CG velocity."""
        return math.hypot(*self.velocity)


def combinations(vehicles: tuple[VehicleSpec, ...] | list[VehicleSpec]) -> dict[str, str]:
    """``{vehicle id: id of the vehicle that leads its combination}`` for every vehicle in one (a
    vehicle that tows or is towed); vehicles alone are left out."""
    by_id = {v.id: v for v in vehicles}
    out = {}
    for v in vehicles:
        if v.hitch is None:
            continue
        root = v
        while root.hitch is not None:
            root = by_id[root.hitch.to]
        out[v.id] = out[root.id] = root.id
    return out


#: Defaults of the ``[impact]`` table, documented in the README.
IMPACT_DEFAULTS = {
    "model": "incremental",
    "mu": 0.5,  # friction between the bodies (the paper's Table 1 value)
    "dt": 1e-3,  # [s] impact time step
    "restitution": 0.0,  # normal impulse of the rebound / of the compression (both models)
    "max_duration": 0.5,  # [s] guard on one impact's length
    "interface_points": 16,  # transverse lines of the folded interface (section 2.3)
}


@dataclass(frozen=True)
class RestitutionLaw:
    """``[impact] restitution = { closing_speed = [...], e = [...] }``: the restitution against the
    closing speed (the normal approach speed at the impact point at first contact), linear between
    the rows and constant beyond the first and the last (:func:`recon.simulation.impact.restitution.restitution_at`)."""

    closing_speed: tuple[float, ...]  #: [m/s] strictly increasing, >= 0
    e: tuple[float, ...]  #: [-] in [0, 1], one per closing speed


@dataclass(frozen=True)
class ImpactSettings:
    """The ``[impact]`` table."""

    model: str = IMPACT_DEFAULTS["model"]  #: "incremental" | "rigid" | a registered name
    mu: float = IMPACT_DEFAULTS["mu"]  #: [-] Coulomb friction between the bodies, Eq. (5)
    dt: float = IMPACT_DEFAULTS["dt"]  #: [s] impact time step (the paper's Delta t)
    #: [-] rigid: Newton's e; incremental: the unloading law; or e against the closing speed
    restitution: float | RestitutionLaw = IMPACT_DEFAULTS["restitution"]
    max_duration: float = IMPACT_DEFAULTS["max_duration"]  #: [s] an impact longer than this is cut and reported
    interface_points: int = IMPACT_DEFAULTS["interface_points"]  #: transverse lines of the interface
    impact_point: Point | None = None  #: [m] rigid model: global point of the impulse (default: first contact)
    impact_plane_deg: float | None = None  #: [deg] rigid model: impact plane (tangent) angle, CCW from +x


@dataclass(frozen=True)
class Placement:
    """The ``[placement]`` table as written (kept for provenance; positions are already resolved)."""

    striking: str
    corner: str  #: corner of the striking vehicle; "" for configurations that do not use one
    struck: str
    side: str  #: side of the struck vehicle (front-to-front: "front", front-to-rear: "rear")
    offset: float  #: [m] forward of the struck CG (side impacts) or left of it (front/rear)
    angle_deg: float  #: [deg] heading of striking minus heading of struck, CCW
    configuration: str = "corner-to-side"  #: "corner-to-side" | "front-to-front" | "front-to-rear" | "side-swipe"


@dataclass(frozen=True)
class Engagement:
    """An ``[[engaged]]`` pair: the two vehicles are welded at the end of their first impact's
    compression and move as one body from then on (:mod:`recon.simulation.weld`)."""

    vehicles: tuple[str, str]  #: the pair's ids, as written
    release_force: float | None = None  #: [N] the weld breaks above this force; None: never


@dataclass(frozen=True)
class SimulationSettings:
    """The ``[simulation]`` table."""

    duration: float = 10.0  #: [s] longest simulated time
    dt: float = 0.005  #: [s] time step outside impacts (tire phase)
    output_interval: float = 0.01  #: [s] trajectory sample spacing
    stop_at_rest: bool = True  #: end the run once every vehicle is at rest
    rest_speed: float = 0.02  #: [m/s] a vehicle slower than this ...
    rest_yaw_rate_deg_s: float = 0.5  #: [deg/s] ... and turning slower than this is at rest


@dataclass(frozen=True)
class Scene:
    """A complete, resolved scene."""

    name: str
    vehicles: tuple[VehicleSpec, ...]
    impact: ImpactSettings = field(default_factory=ImpactSettings)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    road: Road = field(default_factory=Road)
    obstacles: tuple[Obstacle, ...] = ()
    evidence: tuple = ()  #: recon.scene.evidence.Evidence entries (used by recon fit / montecarlo)
    unknowns: tuple = ()  #: recon.scene.evidence.Unknown entries
    description: str = ""
    placement: Placement | None = None
    path: str = "<scene>"  #: the file it came from, as the user named it
    sha256: str = ""  #: of the file's bytes ("" for scenes built in code)
    #: the other files the scene read (vehicle files, mesh footprints): ((path as written, sha256), ...)
    inputs: tuple[tuple[str, str], ...] = ()
    #: implausible inputs, one line each (``vehicles[0].speed: 50 read as 50 m/s ...``); never fatal
    warnings: tuple[str, ...] = ()
    #: the parsed scene document it was read from (None for scenes built in code); results record it,
    #: so that a report can run the scene again (``recon report``'s convergence note)
    document: dict | None = field(default=None, compare=False, repr=False)
    #: the ``[[engaged]]`` pairs (Engagement): vehicles that stay together after their first impact
    engaged: tuple = ()

    def vehicle(self, vehicle_id: str) -> VehicleSpec:
        """The vehicle with this id (KeyError if none)."""
        for v in self.vehicles:
            if v.id == vehicle_id:
                return v
        raise KeyError(vehicle_id)

    def with_impact(self, **changes: object) -> Scene:
        """A copy with some ``[impact]`` settings changed."""
        return replace(self, impact=replace(self.impact, **changes))
