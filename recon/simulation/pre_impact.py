"""The motion before first contact, computed backwards from it (``[vehicles.pre_impact]``).

A case is built from the impact: the scene gives where the vehicles met (``[placement]``, or
positions that touch) and each vehicle's speed **at first contact**; t = 0 is first contact.
A vehicle's ``pre_impact`` says what its driver did before it, and recon finds the state at the
start of that phase from which the vehicle, driven by those inputs through the same four-wheel
and tire model the run uses, arrives at the contact pose with the contact velocity.

Timing of one vehicle's phase (times in s, t = 0 at first contact)::

    t_reaction = -duration          the reaction point: the driver perceives and begins to react
    t_response = t_reaction + reaction_time     braking and steer_deg begin
    the brake force rises linearly to its full value by t_response + brake_lag
    0                               first contact

or, with ``distance``, the reaction point lies that far before first contact along the CG path
(the duration is solved for). ``inputs`` rows ``[t <= 0, steer_deg, brake]`` replace the
response. Before its reaction point, and for a vehicle without ``pre_impact`` (or without
wheels), a vehicle moves at constant velocity (and yaw rate), its tires not acting, as in the
approach of a scene without a pre-impact phase. The run starts at the earliest reaction point.
After first contact the driver's last inputs hold unless the vehicle's own ``inputs`` (times
from first contact) or ``after_impact`` say otherwise.

What is matched is the contact **pose** (position and heading) and the **speed** (its
magnitude; negative for a vehicle reversing). The sideslip and the yaw rate at contact are not free: a vehicle on its tires forgets
its initial lateral motion within a fraction of a second, and they follow from the steering (zero
when driving straight on). So the phase starts without sideslip, at the kinematic yaw rate of the
steer then in force (``speed tan(steer) / wheelbase``), and the run enters the impact with the
sideslip and yaw rate the model reaches (``pre_impact.reached`` in result.json).

The solve is shooting (:func:`solve_start`): lone runs of the vehicle
(:class:`recon.simulation.engine.solo.LoneVehicle`) from a candidate start state over the same step times
as the full run (:func:`schedule`, so the full run reaches the same state to rounding), Newton's
method with a finite-difference Jacobian and Broyden updates on the four start values
``(x, y, heading, speed)``, from a point-mass guess (:func:`braked_start_guess`). For straight
braking the closed form is the check: from speed v at the reaction point, reaction time t_r and
braking at a for t_b, the contact speed is ``v - a t_b`` and the path ``v t_r + v t_b - a t_b^2 / 2``
(the model's symplectic Euler steps add ``a dt t_b / 2`` to the path: 3 cm at 0.8 g, 1.5 s, 5 ms).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from recon.errors import SceneError
from recon.scene.model import Chassis, PreImpact, Scene, VehicleSpec

__all__ = [
    "VehiclePlan",
    "Plan",
    "braking_fraction",
    "response_rows",
    "merged_rows",
    "response_times",
    "schedule",
    "solve_start",
    "constant_velocity_start",
    "braked_start_guess",
    "plan_pre_impact",
    "ShootingError",
    "pre_impact_record",
    "lone_vehicle",
]

State = tuple[float, float, float, float, float, float]

#: [m], [m/s] the shooting stops once the lone run reaches the contact state this closely
#: (angles in rad and yaw rates in rad/s at the same numbers)
TOLERANCE_POSITION = 1e-9
TOLERANCE_VELOCITY = 1e-9
#: a solve that ends farther than this from the contact state is refused [m, m/s]
ACCEPT = 1e-6
#: [m] the ``distance`` of a phase is met within this
TOLERANCE_DISTANCE = 1e-6
#: finite-difference step of the Jacobian [m, rad, m/s, rad/s]
FD_STEP = 1e-6
MAX_ITERATIONS = 40


class ShootingError(ValueError):
    """No start state found that reaches the contact state."""


@dataclass(frozen=True)
class VehiclePlan:
    """One vehicle's pre-impact phase, solved."""

    id: str
    t_reaction: float  #: [s] the reaction point (start of the phase)
    t_response: float | None  #: [s] braking and steering begin (None: no response)
    t_braking: float | None  #: [s] the brakes begin to act (None: no braking)
    rows: tuple  #: driver input rows [t, steer_deg, brake] in run time (the pre-impact ones and the vehicle's own)
    start: State  #: at t_reaction
    contact: State  #: at 0 (the scene's)
    reached: State  #: what the lone run from ``start`` reaches at 0
    path_length: float  #: [m] CG path from the reaction point to first contact
    reaction_distance: float | None  #: [m] CG path from the reaction point to the response
    braking_fraction: float | None  #: [-] of the response (deceleration_g turned into a fraction)
    iterations: int = 0  #: lone runs the shooting used


@dataclass(frozen=True)
class Plan:
    """The pre-impact phase of a scene: when the run starts, how it is stepped, where each vehicle starts."""

    t_start: float  #: [s] the earliest reaction point
    times: tuple[float, ...]  #: the step times from t_start to 0
    samples: frozenset  #: the times among ``times`` at which the trajectory is sampled
    starts: Mapping[str, State]  #: every vehicle's state at t_start
    tires_from: Mapping[str, float]  #: [s] from when each vehicle's tires act (0 for those without a phase)
    vehicles: Mapping[str, VehiclePlan] = field(default_factory=dict)  #: the vehicles with a phase

    def scene_vehicles(self, scene: Scene) -> tuple[VehicleSpec, ...]:
        """The scene's vehicles as the run starts them: state at t_start, driver rows in run time."""
        out = []
        for v in scene.vehicles:
            x, y, heading, vx, vy, w = self.starts[v.id]
            changes: dict = {"position": (x, y), "heading_deg": math.degrees(heading), "velocity": (vx, vy),
                             "yaw_rate_deg_s": math.degrees(w)}
            if v.id in self.vehicles and v.chassis is not None:
                changes["chassis"] = replace(v.chassis, inputs=self.vehicles[v.id].rows)
            out.append(replace(v, **changes))
        return tuple(out)


# --------------------------------------------------------------------------- the driver


def braking_fraction(pre: PreImpact, chassis: Chassis, road_mu: float) -> float | None:
    """The response's braking fraction: ``braking``, or ``deceleration_g`` on the road's mu.

    A braking fraction b gives a rolling wheel ``b mu Fz`` of brake force plus the rolling
    resistance ``c_rr Fz`` (:mod:`recon.simulation.vehicle.model`), so a deceleration D (in g) is
    ``b = (D - c_rr) / mu`` with the road's mu (``[road] mu``; on a friction zone of another mu
    the same braking gives mu_zone / mu of the brake force). ValueError when D needs more than
    the tires can give (b > 1).

    >>> from recon.scene.model import Chassis
    >>> c = Chassis(wheelbase=2.7, track_front=1.5, track_rear=1.5, cg_to_front_axle=1.35, rolling_resistance=0.0)
    >>> braking_fraction(PreImpact(duration=2.0, deceleration_g=0.4), c, 0.8)
    0.5
    """
    if pre.braking is not None:
        return pre.braking
    if pre.deceleration_g is None:
        return None
    fraction = max(pre.deceleration_g - chassis.rolling_resistance, 0.0) / road_mu if road_mu > 0.0 else math.inf
    if fraction > 1.0 + 1e-12:
        raise ValueError(f"{pre.deceleration_g:g} g is more than the tires give on the road's mu {road_mu:g} "
                         f"(at most {road_mu:g} g, braking = 1)")
    return min(fraction, 1.0)


def response_rows(pre: PreImpact, t_reaction: float, base_steer_deg: float,
                  fraction: float | None) -> tuple[tuple[float, float, float], ...]:
    """Driver rows ``[t, steer_deg, brake]`` (run time) of a parametric response.

    Before the response: ``base_steer_deg`` (the vehicle's own) and no brake; at
    ``t_reaction + reaction_time`` the steer becomes ``pre.steer_deg`` (if given) and the brake
    rises linearly to ``fraction`` over ``brake_lag`` (at once without lag). ``inputs`` rows
    are used as they are.

    >>> response_rows(PreImpact(duration=2.5, reaction_time=1.0, braking=1.0), -2.5, 0.0, 1.0)
    ((-2.5, 0.0, 0.0), (-1.5, 0.0, 0.0), (-1.5, 0.0, 1.0))
    """
    if pre.inputs:
        return tuple(tuple(float(c) for c in row) for row in pre.inputs)  # type: ignore[misc]
    t_response = t_reaction + pre.reaction_time
    steer = base_steer_deg if pre.steer_deg is None else pre.steer_deg
    brake = fraction or 0.0
    rows = [(t_reaction, base_steer_deg, 0.0)]
    if t_response > t_reaction:
        rows.append((t_response, base_steer_deg, 0.0))
    if steer != base_steer_deg or brake > 0.0:
        if pre.brake_lag > 0.0 and brake > 0.0:
            if steer != base_steer_deg:
                rows.append((t_response, steer, 0.0))
            rows.append((t_response + pre.brake_lag, steer, brake))
        else:
            rows.append((t_response, steer, brake))
    return tuple(rows)


def merged_rows(pre_rows: Sequence[Sequence[float]], own: Sequence[Sequence[float]]) -> tuple:
    """The pre-impact rows, then the vehicle's own ``inputs`` (times from first contact), which
    take over at t = 0 (their first row holds from 0 to its time, as inputs hold past their ends).

    >>> merged_rows([(-1.0, 0.0, 1.0)], [(0.5, 2.0, 0.0)])
    ((-1.0, 0.0, 1.0), (0.0, 2.0, 0.0), (0.5, 2.0, 0.0))
    """
    rows = [tuple(float(c) for c in r) for r in pre_rows]
    if own:
        first = own[0]
        rows.append((0.0, float(first[1]), float(first[2])))
        rows.extend(tuple(float(c) for c in r) for r in own)
    return tuple(rows)


def response_times(pre: PreImpact, t_reaction: float, rows: Sequence[Sequence[float]],
                   ) -> tuple[float | None, float | None]:
    """``(t_response, t_braking)``: when the driver's response begins and when the brakes begin to
    act (None if never before first contact).

    Parametric: both at ``t_reaction + reaction_time`` (braking only if the response brakes).
    With ``inputs``: the response is the first change from the first row, the braking the last
    row time before the brake first rises above zero (the time of the first row if it brakes).
    """
    if not pre.inputs:
        t_response = t_reaction + pre.reaction_time
        brakes = bool(pre.braking or pre.deceleration_g)
        responds = brakes or pre.steer_deg is not None
        return (t_response if responds else None), (t_response if brakes else None)
    first = rows[0]
    t_response = t_braking = None
    if first[2] > 0.0:
        t_braking = max(first[0], t_reaction)
    for k, row in enumerate(rows):
        if row[0] > 0.0:
            break
        if t_response is None and (row[1] != first[1] or row[2] != first[2]):
            t_response = max(rows[k - 1][0], t_reaction)
        if t_braking is None and row[2] > 0.0:
            t_braking = max(rows[k - 1][0], t_reaction)
    if t_braking is not None and t_response is None:
        t_response = t_braking
    return t_response, t_braking


# --------------------------------------------------------------------------- stepping


def schedule(t_start: float, breakpoints: Sequence[float], dt: float, interval: float,
             ) -> tuple[tuple[float, ...], frozenset]:
    """Step times from ``t_start`` to 0 and the times among them to sample.

    The steps land on every breakpoint in ``[t_start, 0]`` (reaction points, input rows) and on
    every multiple of the output ``interval``; between two of these they are equal and no longer
    than ``dt``. The samples are those landing points. The full run and the lone runs of the
    shooting use the same times, so they integrate alike.

    >>> schedule(-0.02, [], 0.005, 0.01)[0]
    (-0.02, -0.015, -0.01, -0.005, 0.0)
    """
    points: list[float] = []
    ordered: list[float] = []  #: the same points, sorted: a point within 1e-9 of t is a neighbour of t there

    def add(t: float) -> None:
        k = bisect.bisect_left(ordered, t)
        if (k > 0 and not abs(t - ordered[k - 1]) > 1e-9) or (k < len(ordered) and not abs(t - ordered[k]) > 1e-9):
            return
        points.append(t)
        ordered.insert(k, t)

    for t in (t_start, 0.0, *(b for b in breakpoints if t_start - 1e-12 <= b <= 1e-12)):
        add(min(max(float(t), t_start), 0.0))
    k0 = math.ceil(t_start / interval - 1e-9)
    for k in range(k0, 1):
        add(k * interval)
    points.sort()
    times = [points[0]]
    for b in points[1:]:
        a = times[-1]
        n = max(1, math.ceil((b - a) / dt - 1e-9))
        times.extend(a + (b - a) * i / n for i in range(1, n))
        times.append(b)
    return tuple(times), frozenset(points)


def constant_velocity_start(state: State, t: float) -> State:
    """The state ``t`` [s] earlier of a body moving at constant velocity and yaw rate."""
    x, y, heading, vx, vy, w = state
    return (x - vx * t, y - vy * t, heading - w * t, vx, vy, w)


def braked_start_guess(contact: State, times: Sequence[float], deceleration: Callable[[float], float]) -> State:
    """A first guess of the start state: the contact state run backwards as a point mass along its
    velocity, gaining ``deceleration(t)`` [m/s^2] of speed per second back in time (yaw rate kept).

    The shooting corrects it; a guess that brakes to a stop before contact would leave it
    nothing to correct (a vehicle at rest forgets its speed).

    >>> braked_start_guess((0.0, 0.0, 0.0, 10.0, 0.0, 0.0), (-1.0, -0.5, 0.0), lambda t: 2.0)[3]
    12.0
    """
    x, y, heading, vx, vy, w = contact
    speed = math.hypot(vx, vy)
    ux, uy = (vx / speed, vy / speed) if speed > 0.0 else (math.cos(heading), math.sin(heading))
    path = 0.0
    for a, b in zip(times[-2::-1], times[:0:-1]):  # backwards: the step from a to b
        gained = speed + deceleration(a) * (b - a)
        path += 0.5 * (speed + gained) * (b - a)
        speed = gained
    span = times[-1] - times[0]
    return (x - ux * path, y - uy * path, heading - w * span, ux * speed, uy * speed, w)


# --------------------------------------------------------------------------- shooting


def solve_start(forward: Callable[[np.ndarray], np.ndarray], target: Sequence[float], guess: Sequence[float],
                scale: Sequence[float]) -> tuple[np.ndarray, np.ndarray, int]:
    """The unknowns ``u`` with ``forward(u) = target``, by Newton's method.

    ``scale`` gives each target's tolerance: the solve stops once every ``|forward(u) - target|``
    is within it. The Jacobian is taken by forward differences at the guess and updated by
    Broyden's rule after each step; a step that does not reduce the residual is halved (up to
    8 times), and a stalled solve takes a fresh Jacobian. Returns ``(u, forward(u), runs)``;
    ShootingError if the residual does not fall below :data:`ACCEPT`.

    >>> u, f, runs = solve_start(lambda u: u ** 3, [8.0, 27.0], [1.0, 1.0], [1e-12, 1e-12])
    >>> [round(float(c), 9) for c in u]
    [2.0, 3.0]
    """
    target = np.asarray(target, dtype=float)
    tol = np.asarray(scale, dtype=float)
    n = len(target)
    u = np.asarray(guess, dtype=float)
    f = forward(u)
    runs = 1
    r = f - target

    def size(res: np.ndarray) -> float:
        return float(np.max(np.abs(res) / tol)) if np.all(np.isfinite(res)) else math.inf

    def jacobian(u: np.ndarray, f: np.ndarray) -> np.ndarray:
        nonlocal runs
        jac = np.empty((n, n))
        for k in range(n):
            e = np.zeros(n)
            e[k] = FD_STEP
            jac[:, k] = (forward(u + e) - f) / FD_STEP
            runs += 1
        return jac

    jac = jacobian(u, f)
    fresh = True
    for _ in range(MAX_ITERATIONS):
        if size(r) <= 1.0:
            break
        try:
            step = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            step = np.linalg.lstsq(jac, -r, rcond=None)[0]
        factor = 1.0
        for _ in range(9):
            u_new = u + factor * step
            f_new = forward(u_new)
            runs += 1
            r_new = f_new - target
            if size(r_new) < size(r):
                break
            factor *= 0.5
        else:
            if fresh:
                break  # no descent even with a fresh Jacobian
            jac = jacobian(u, f)
            fresh = True
            continue
        du = u_new - u
        jac = jac + np.outer((r_new - r) - jac @ du, du) / float(du @ du)
        fresh = False
        u, f, r = u_new, f_new, r_new
    miss = np.abs(r)
    if not (np.all(np.isfinite(miss)) and float(np.max(miss)) <= ACCEPT):
        raise ShootingError(f"no start state reaches the contact pose and speed (closest: {float(np.max(miss)):.3g} "
                            f"off)")
    return u, f, runs


# --------------------------------------------------------------------------- the plan


def plan_pre_impact(scene: Scene, tire_models: Mapping[str, object], *, dt: float, interval: float) -> Plan | None:
    """Solve every vehicle's pre-impact phase; None if no vehicle has one.

    ``tire_models`` are the tire model objects of the run, by vehicle id; ``dt`` [s] the time
    step of the tire phase; ``interval`` [s] the output interval. SceneError naming the
    vehicle's ``pre_impact`` when a phase cannot be solved.
    """
    indexed = [(i, v) for i, v in enumerate(scene.vehicles) if v.pre_impact is not None and v.chassis is not None]
    if not indexed:
        return None
    durations: dict[str, float] = {}
    for i, v in indexed:
        durations[v.id] = _duration(scene, i, v, tire_models[v.id], dt, interval)
    t_start = -max(durations.values())
    breakpoints = []
    rows_by_id = {}
    for i, v in indexed:
        t_reaction = -durations[v.id]
        rows = _rows(scene, i, v, t_reaction)
        rows_by_id[v.id] = rows
        breakpoints.append(t_reaction)
        breakpoints.extend(r[0] for r in rows if r[0] <= 0.0)
    times, samples = schedule(t_start, breakpoints, dt, interval)
    plans = {}
    starts: dict[str, State] = {}
    for i, v in indexed:
        t_reaction = -durations[v.id]
        own = tuple(t for t in times if t >= t_reaction - 1e-12)
        plans[v.id] = _solve(scene, i, v, tire_models[v.id], rows_by_id[v.id], own)
        starts[v.id] = constant_velocity_start(plans[v.id].start, t_reaction - t_start)
    for v in scene.vehicles:
        if v.id not in starts:
            starts[v.id] = constant_velocity_start(_contact_state(v), -t_start)
    tires_from = {v.id: (-durations[v.id] if v.id in durations else 0.0) for v in scene.vehicles}
    return Plan(t_start=t_start, times=times, samples=samples, starts=starts, tires_from=tires_from, vehicles=plans)


def _contact_state(v: VehicleSpec) -> State:
    return (v.position[0], v.position[1], v.heading, v.velocity[0], v.velocity[1], v.yaw_rate)


def _field(i: int, key: str = "") -> str:
    return f"vehicles[{i}].pre_impact" + (f".{key}" if key else "")


def _rows(scene: Scene, i: int, v: VehicleSpec, t_reaction: float) -> tuple:
    pre, chassis = v.pre_impact, v.chassis
    assert pre is not None and chassis is not None
    try:
        fraction = braking_fraction(pre, chassis, scene.road.mu)
    except ValueError as exc:
        raise SceneError(scene.path, _field(i, "deceleration_g"), str(exc)) from None
    return merged_rows(response_rows(pre, t_reaction, chassis.steer_deg, fraction), chassis.inputs)


def lone_vehicle(scene: Scene, v: VehicleSpec, tire: object, rows: tuple):  # type: ignore[no-untyped-def]
    """A :class:`~recon.simulation.engine.solo.LoneVehicle` of ``v`` on the scene's road, driven by ``rows``."""
    from recon.simulation.engine.solo import LoneVehicle
    from recon.simulation.vehicle.model import WheelSet

    assert v.chassis is not None
    wheels = WheelSet.build(replace(v.chassis, inputs=rows), v.mass, v.yaw_inertia, scene.road.gravity, tire)
    return LoneVehicle(v.mass, v.yaw_inertia, wheels, scene.road)


def _solve(scene: Scene, i: int, v: VehicleSpec, tire: object, rows: tuple, times: Sequence[float]) -> VehiclePlan:
    """Shoot one vehicle's start state over the step ``times`` (from its reaction point to 0)."""
    pre = v.pre_impact
    assert pre is not None and v.chassis is not None
    lone = lone_vehicle(scene, v, tire, rows)
    t_reaction = times[0]
    contact = _contact_state(v)

    wheels = lone.wheels
    mu, g = scene.road.mu, scene.road.gravity
    wheelbase = v.chassis.wheelbase
    steer_at_start = wheels.driver(t_reaction)[0]

    def start_of(u: np.ndarray) -> State:
        """The start state of the unknowns ``(x, y, heading, speed along it)``: no sideslip, and the
        kinematic yaw rate of the steer in force then (zero when driving straight on)."""
        x, y, heading, speed = (float(c) for c in u)
        return (x, y, heading, speed * math.cos(heading), speed * math.sin(heading),
                speed * math.tan(steer_at_start) / wheelbase)

    def signed_speed(heading: float, vx: float, vy: float) -> float:
        """[m/s] the speed, negative when the vehicle moves backwards (reversing)."""
        return math.copysign(math.hypot(vx, vy), vx * math.cos(heading) + vy * math.sin(heading))

    def forward(u: np.ndarray) -> np.ndarray:
        x, y, heading, vx, vy, _ = lone.run(start_of(u), times)[0]
        return np.array([x, y, heading, signed_speed(heading, vx, vy)])

    by_brake: dict[float, float] = {}  #: the driver's brake holds for long stretches: each value once

    def deceleration(t: float) -> float:  # [m/s^2] of the point-mass guess: every wheel's brake on the road's mu
        brake = wheels.driver(t)[1]
        known = by_brake.get(brake)
        if known is None:
            per_wheel = [mu if locked else max(b, brake) * mu + wheels.rolling_resistance
                         for locked, b in zip(wheels.locked, wheels.brake)]
            known = by_brake[brake] = g * sum(min(d, mu) for d in per_wheel) / len(per_wheel)
        return known

    x, y, heading, vx, vy, _ = contact
    target = (x, y, heading, signed_speed(heading, vx, vy))
    gx, gy, gh, gvx, gvy, _ = braked_start_guess(contact, times, deceleration)
    guess = (gx, gy, gh, gvx * math.cos(gh) + gvy * math.sin(gh))
    try:
        unknowns, _, runs = solve_start(forward, target, guess, (TOLERANCE_POSITION,) * 3 + (TOLERANCE_VELOCITY,))
    except ShootingError as exc:
        raise SceneError(scene.path, _field(i), f"the motion before first contact cannot be computed backwards: "
                                                f"{exc}; check the braking, steering and duration") from None
    start_state = start_of(unknowns)
    t_response, t_braking = response_times(pre, t_reaction, rows)
    reached, path, samples = lone.run(start_state, times, rows=True)
    reaction_distance = None
    if t_response is not None:
        reaction_distance = _path_until(start_state, samples, t_response)
    try:
        fraction = braking_fraction(pre, v.chassis, scene.road.mu)
    except ValueError:
        fraction = None
    return VehiclePlan(id=v.id, t_reaction=t_reaction, t_response=t_response, t_braking=t_braking, rows=rows,
                       start=start_state, contact=contact, reached=tuple(float(c) for c in reached),  # type: ignore[arg-type]
                       path_length=path, reaction_distance=reaction_distance, braking_fraction=fraction,
                       iterations=runs)


def _path_until(start: State, samples: Sequence[tuple[float, State]], t: float) -> float:
    """[m] CG path from ``start`` to time ``t`` along the sampled steps (``t`` is a step time)."""
    path, (px, py) = 0.0, start[:2]
    for ts, s in samples:
        if ts > t + 1e-12:
            break
        path += math.hypot(s[0] - px, s[1] - py)
        px, py = s[0], s[1]
    return path


def _duration(scene: Scene, i: int, v: VehicleSpec, tire: object, dt: float, interval: float) -> float:
    """[s] the phase's duration: given, or solved from ``distance`` (secant on the path length)."""
    pre = v.pre_impact
    assert pre is not None
    if pre.duration is not None:
        return pre.duration
    assert pre.distance is not None
    target = pre.distance
    speed = max(v.speed, 0.5)

    def path_of(d: float) -> float:
        rows = _rows(scene, i, v, -d)
        times, _ = schedule(-d, [-d, *(r[0] for r in rows)], dt, interval)
        return _solve(scene, i, v, tire, rows, times).path_length

    d0 = target / speed
    p0 = path_of(d0)
    d1 = d0 * target / p0 if p0 > 0.0 else 2.0 * d0
    p1 = path_of(d1)
    for _ in range(30):
        if abs(p1 - target) <= TOLERANCE_DISTANCE:
            break
        if p1 == p0:
            break
        d0, p0, d1 = d1, p1, d1 + (target - p1) * (d1 - d0) / (p1 - p0)
        if not d1 > 0.0:
            d1 = 0.5 * d0
        p1 = path_of(d1)
    if not abs(p1 - target) <= 1e3 * TOLERANCE_DISTANCE:
        raise SceneError(scene.path, _field(i, "distance"), f"no pre-impact duration gives a path of {target:g} m "
                                                            f"before first contact (closest {p1:.4g} m)")
    if not pre.reaction_time < d1:
        raise SceneError(scene.path, _field(i, "reaction_time"),
                         f"must be < the phase's duration ({d1:.3g} s for distance = {target:g} m), "
                         f"got {pre.reaction_time:g}")
    return d1


def _state_dict(s: State) -> dict:
    x, y, heading, vx, vy, w = s
    return {"x": x, "y": y, "heading_deg": math.degrees(heading), "vx": vx, "vy": vy,
            "yaw_rate_deg_s": math.degrees(w), "speed": math.hypot(vx, vy)}


def pre_impact_record(p: VehiclePlan) -> dict:
    """``vehicles.ID.pre_impact`` of result.json: the solved phase (SI; times with t = 0 at first contact).

    ``start`` is the state at the reaction point, ``contact`` the scene's state at first
    contact and ``reached`` what the lone run from ``start`` reaches (their difference is the
    shooting's residual); ``distance`` and ``reaction_distance`` are CG path lengths [m] from the
    reaction point to first contact and to the response.
    """
    return {
        "t_reaction": p.t_reaction,
        "t_response": p.t_response,
        "t_braking": p.t_braking,
        "duration": -p.t_reaction,
        "distance": p.path_length,
        "reaction_distance": p.reaction_distance,
        "braking_fraction": p.braking_fraction,
        "start": _state_dict(p.start),
        "contact": _state_dict(p.contact),
        "reached": _state_dict(p.reached),
        "inputs": [list(r) for r in p.rows],
    }
