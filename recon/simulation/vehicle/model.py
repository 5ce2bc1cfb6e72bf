"""The four-wheel vehicle model between impacts: wheel kinematics and tire forces (no pymunk).

Wheels are rigidly attached to the body at the positions of :class:`recon.scene.Chassis`; the
front wheels steer. For each wheel the contact-patch velocity (CG velocity plus yaw rate times
the lever arm) is expressed in the wheel's frame, giving the slip angle
``alpha = atan2(v_y, |v_x|)``. The wheel's state sets the longitudinal behaviour:

* ``"unlocked"``: free rolling (slip ratio 0), the tire model's cornering force plus a rolling
  resistance ``c_rr Fz`` against the rolling direction;
* ``"locked"``: full sliding, ``mu Fz`` against the contact-patch velocity (Coulomb), whatever
  the tire model;
* a braking fraction ``b`` in (0, 1): a braking force ``b mu Fz`` against the rolling direction
  (no more than stops the rolling in the step), the cornering force of the tire model, and the
  two kept inside the friction circle ``mu Fz`` (braking first) -- while the wheel rolls; once
  its patch slides so far across it that the brake holds it (``|v_x| <= b |v|``, see
  :func:`brake_holds`), and always at ``b >= 1``, it is ``"locked"``.

Driver ``inputs`` rows ``[t, steer_deg, brake]`` are interpolated linearly (held beyond their
ends): they set the front steer angle and a braking fraction applied to every wheel that is not
locked (the larger of it and the wheel's own fraction).

Wheel loads are static, from the CG position, unless the chassis gives ``cg_height``: then the
loads carry the quasi-static load transfer of the CG acceleration of the previous step
(:func:`wheel_loads`): braking loads the front axle, a turn the outer wheels.

A chassis with ``axles = [...]``, or one in a combination (it tows, or it is towed), has as many
wheels as its axles give, two per axle (:attr:`recon.scene.model.Chassis.wheel_names`), and its
static loads are those of :mod:`recon.scene.statics` (equal suspension stiffness: loads linear in
x; a semitrailer's kingpin load on its tractor). Its load transfer spreads the pitch moment by the
same rule and the roll moment by each axle's share (:func:`wheel_loads`). A dual wheel (twin
tires) is two tires at the pair's centre, each with half the wheel's load and the same slip: the
tire model's force at half the load, twice. Its brake and lock act on the pair's whole load.

So that explicit time stepping cannot reverse a slip (the jitter of stiff tires at low speed), no
wheel force may exceed what would bring its own share of the body's effective mass to zero
slip velocity within the step.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from recon.scene.model import WHEELS, AfterImpact, Chassis
from recon.scene.statics import AxleLoads, pitch_shares, support_loads
from recon.tires import TireModel

__all__ = ["WheelSet", "body_drag", "brake_holds", "static_wheel_loads", "wheel_loads", "wheel_forces", "wheel_speeds",
           "wheel_frame_velocity", "braking_in_force", "driver_inputs"]


def static_wheel_loads(chassis: Chassis, mass: float, gravity: float) -> tuple[float, float, float, float]:
    """[N] static loads in WHEELS order: the axle loads from the CG position, halved per side."""
    front = mass * gravity * chassis.cg_to_rear_axle / chassis.wheelbase
    rear = mass * gravity * chassis.cg_to_front_axle / chassis.wheelbase
    return (0.5 * front, 0.5 * front, 0.5 * rear, 0.5 * rear)


@dataclass(frozen=True)
class WheelSet:
    """Everything the per-step force computation needs for one vehicle, precomputed."""

    positions: tuple[tuple[float, float], ...]  #: [m] body axes, WHEELS order
    loads: tuple[float, ...]  #: [N]
    locked: tuple[bool, ...]
    brake: tuple[float, ...]  #: braking fraction of each wheel
    steered: tuple[bool, ...]
    steer: float  #: [rad] front steer without inputs
    rolling_resistance: float
    tire: TireModel
    input_t: tuple[float, ...] = ()
    input_steer: tuple[float, ...] = ()  #: [rad]
    input_brake: tuple[float, ...] = ()
    mass_long: tuple[float, ...] = ()  #: [kg] each wheel's share of the effective mass, along x
    mass_lat: tuple[float, ...] = ()  #: [kg] ... along y
    drag: float = 0.0  #: [m/s^2] body drag deceleration against the CG velocity (after_impact.drag * g)
    input_steers: bool = True  #: False once a crush has knocked the steer over (inputs brake only)
    mass: float = 0.0  #: [kg]
    cg_height: float = 0.0  #: [m]; 0: static loads, no load transfer
    wheelbase: float = 0.0  #: [m]
    tracks: tuple[float, float] = (0.0, 0.0)  #: [m] front, rear
    roll_share_front: float = 0.5  #: [-] the front axle's share of the lateral load transfer
    names: tuple[str, ...] = WHEELS  #: the wheels, in order
    dual: tuple[bool, ...] = (False,) * 4  #: twin tires (two tires, each with half the load)
    #: the general load transfer (many axles, combinations): load_i + m h (a_x kx_i + a_y ky_i);
    #: False: the two-axle formulas of :func:`wheel_loads`
    general: bool = False
    kx: tuple[float, ...] = ()  #: [1/m] per wheel, its load change per unit m h a_x
    ky: tuple[float, ...] = ()  #: [1/m] per wheel, its load change per unit m h a_y

    @classmethod
    def build(cls, chassis: Chassis, mass: float, yaw_inertia: float, gravity: float, tire: TireModel,
              axle_loads: AxleLoads | None = None) -> WheelSet:
        """Precompute from a chassis and the body's mass properties. ``axle_loads`` (from
        :func:`recon.scene.statics.combination_loads`) gives a vehicle of a combination its loads; a lone
        vehicle with ``axles`` stands on them alone; a lone two-axle vehicle keeps the lever rule."""
        positions = chassis.wheel_positions()
        states = chassis.wheels
        rows = chassis.inputs
        share = 1.0 / len(positions)  # each wheel's share of the body's effective mass: 0.25 of four
        common = dict(
            positions=positions,
            locked=tuple(s == "locked" for s in states),
            brake=tuple(0.0 if isinstance(s, str) else float(s) for s in states),
            steer=math.radians(chassis.steer_deg),
            rolling_resistance=chassis.rolling_resistance,
            tire=tire,
            input_t=tuple(r[0] for r in rows),
            input_steer=tuple(math.radians(r[1]) for r in rows),
            input_brake=tuple(r[2] for r in rows),
            mass_long=tuple(share / (1.0 / mass + py * py / yaw_inertia) for px, py in positions),
            mass_lat=tuple(share / (1.0 / mass + px * px / yaw_inertia) for px, py in positions),
            mass=mass,
            cg_height=chassis.cg_height or 0.0,
            wheelbase=chassis.wheelbase,
            tracks=(chassis.track_front, chassis.track_rear),
            roll_share_front=chassis.roll_share_front,
            names=chassis.wheel_names,
        )
        if axle_loads is None and not chassis.axles:
            return cls(loads=static_wheel_loads(chassis, mass, gravity), steered=(True, True, False, False),
                       **common)  # type: ignore[arg-type]
        axles = chassis.axle_list()
        if axle_loads is None:  # a lone vehicle on its axles
            xs = [a.x for a in axles]
            loads = support_loads(xs, mass * gravity, 0.0)
            total = sum(loads)
            axle_loads = AxleLoads(axles=loads, pitch=pitch_shares(xs), roll=tuple(f / total for f in loads))
        per_axle = [(a, load, pitch, roll) for a, load, pitch, roll in
                    zip(axles, axle_loads.axles, axle_loads.pitch, axle_loads.roll)]
        return cls(
            loads=tuple(0.5 * load for _, load, _, _ in per_axle for _side in (0, 1)),
            steered=tuple(a.steered for a, _, _, _ in per_axle for _side in (0, 1)),
            dual=tuple(a.dual for a, _, _, _ in per_axle for _side in (0, 1)),
            general=True,
            # the pitch moment -m h a_x spread by the supports' rule, half per wheel
            kx=tuple(-0.5 * pitch for _, _, pitch, _ in per_axle for _side in (0, 1)),
            # the roll moment m h a_y: each axle's share over its track, off the left wheel onto the right
            ky=tuple(sign * roll / a.track for a, _, _, roll in per_axle for sign in (-1.0, 1.0)),
            **common,  # type: ignore[arg-type]
        )

    def driver(self, t: float) -> tuple[float, float]:
        """``(steer [rad], brake fraction)`` at time ``t`` from the inputs (or the defaults)."""
        ts = self.input_t
        if not ts:
            return self.steer, 0.0
        if t <= ts[0]:
            steer, brake = self.input_steer[0], self.input_brake[0]
        elif t >= ts[-1]:
            steer, brake = self.input_steer[-1], self.input_brake[-1]
        else:
            k = bisect.bisect_right(ts, t) - 1
            f = (t - ts[k]) / (ts[k + 1] - ts[k])
            steer = self.input_steer[k] + f * (self.input_steer[k + 1] - self.input_steer[k])
            brake = self.input_brake[k] + f * (self.input_brake[k + 1] - self.input_brake[k])
        return (steer if self.input_steers else self.steer), brake

    def damaged(self, damage: AfterImpact, t_end: float, gravity: float, jammed: dict) -> WheelSet:
        """The wheels after an impact that ended at ``t_end`` [s]: ``damage`` plus the jammed wheels."""
        locked, brake = list(self.locked), list(self.brake)
        for k, state in enumerate(damage.wheels):
            if state is not None:
                locked[k] = state == "locked"
                brake[k] = 0.0 if isinstance(state, str) else float(state)
        for k, name in enumerate(self.names):
            if name in jammed:
                locked[k] = True
        changes: dict = {"locked": tuple(locked), "brake": tuple(brake),
                         "rolling_resistance": self.rolling_resistance + damage.rolling_resistance,
                         "drag": damage.drag * gravity}
        if damage.steer_deg is not None:
            changes.update(steer=math.radians(damage.steer_deg), input_steers=False)
        if damage.inputs:
            changes.update(input_t=tuple(t_end + r[0] for r in damage.inputs),
                           input_steer=tuple(math.radians(r[1]) for r in damage.inputs),
                           input_brake=tuple(r[2] for r in damage.inputs),
                           input_steers=damage.steer_deg is None)
        return replace(self, **changes)

    def states(self) -> dict:
        """``{wheel: "unlocked" | "locked" | fraction}`` as now in force."""
        return {name: ("locked" if lk else ("unlocked" if b == 0.0 else b))
                for name, lk, b in zip(self.names, self.locked, self.brake)}


def wheel_loads(wheels: WheelSet, accel_x: float, accel_y: float) -> tuple[float, ...]:
    """[N] wheel loads (in the order of ``wheels.names``) with the quasi-static load transfer of a CG acceleration.

    ``accel_x``, ``accel_y`` [m/s^2] are the CG acceleration in body axes (x forward, y left).
    With CG height h, wheelbase L, tracks t_f and t_r and the front share s of the roll moment:

    * longitudinal: the front axle gains ``-m a_x h / L`` (braking, a_x < 0, loads it), the rear
      axle loses as much, split equally between the axle's wheels;
    * lateral: on the front axle the right wheel gains ``s m a_y h / t_f`` and the left loses it
      (a_y > 0, a turn to the left, loads the right, outer, wheels); on the rear ``(1 - s)`` and t_r.

    Many axles or a combination (``wheels.general``): each wheel's load changes by
    ``m h (a_x kx_i + a_y ky_i)`` -- the pitch moment ``-m a_x h`` spread over the body's supports by the
    rule of its static loads (:func:`recon.scene.statics.pitch_shares`; a semitrailer's kingpin is one of
    them, and its share stays with the kingpin), the roll moment ``m a_y h`` by each axle's share
    (its share of the static load; ``roll_share_front`` for the two-axle keys) over its track. For two
    axles the pitch rule is the two-axle one above.

    The total stays m g. A load that would go negative is zero (the wheel lifts; the total then
    exceeds m g by that amount -- the model is not meant for rollover). Static loads when the
    chassis has no ``cg_height``.
    """
    if wheels.cg_height <= 0.0 or (accel_x == 0.0 and accel_y == 0.0):
        return wheels.loads
    mh = wheels.mass * wheels.cg_height
    if wheels.general:
        return tuple(max(load + mh * (accel_x * kx + accel_y * ky), 0.0)
                     for load, kx, ky in zip(wheels.loads, wheels.kx, wheels.ky))
    axle = -0.5 * mh * accel_x / wheels.wheelbase  # per front wheel; minus that per rear wheel
    front = wheels.roll_share_front * mh * accel_y / wheels.tracks[0]
    rear = (1.0 - wheels.roll_share_front) * mh * accel_y / wheels.tracks[1]
    fl, fr, rl, rr = wheels.loads  # WHEELS: front_left, front_right, rear_left, rear_right
    return (max(fl + axle - front, 0.0), max(fr + axle + front, 0.0),
            max(rl - axle - rear, 0.0), max(rr - axle + rear, 0.0))


def _clamp(force: float, velocity: float, mass: float, dt: float) -> float:
    """Limit a force that opposes ``velocity`` so that one step cannot reverse it."""
    limit = mass * abs(velocity) / dt
    return max(-limit, min(limit, force))


def brake_holds(brake: float, rolling_speed: float, speed: float) -> bool:
    """Whether a wheel braked at fraction ``brake`` is held still (locked) by its brake.

    A locked wheel slides at ``mu Fz`` against its contact-patch velocity (Coulomb); the road then
    pulls on its rim with the longitudinal part of that friction, ``mu Fz |v_x| / |v|``. The brake,
    whose torque can hold ``brake * mu Fz`` at the rim, keeps the wheel locked while that pull is
    no larger: ``|v_x| <= brake |v|``. So a fraction of 1 (or more) is always ``"locked"``, a braked
    wheel whose patch slides sideways (``v_x = 0``) gets the whole friction circle against its
    sliding, and a wheel rolling straight on (``|v_x| = |v|``) with ``brake < 1`` keeps rolling,
    braked by ``brake * mu Fz``. At the switch the longitudinal force is ``brake * mu Fz`` on both
    sides.

    >>> brake_holds(1.0, 5.0, 5.0), brake_holds(0.3, 0.0, 5.0), brake_holds(0.9, 5.0, 5.0)
    (True, True, False)
    """
    return brake >= 1.0 or (brake > 0.0 and abs(rolling_speed) <= brake * speed)


def wheel_frame_velocity(vbx, vby, yaw_rate, px, py, cd, sd):  # type: ignore[no-untyped-def]
    """[m/s] ``(along, across)`` the wheel of the contact patch at ``(px, py)`` (body axes): the
    CG velocity ``(vbx, vby)`` (body axes) plus ``yaw_rate`` times the lever arm, turned into the
    wheel's frame (steered by the angle of cosine ``cd`` and sine ``sd``, counter-clockwise).
    Floats or numpy arrays: the one place both the road's forces (:func:`wheel_forces`) and the
    wheel-speed sensors (:func:`wheel_speeds`) take it from."""
    ux, uy = vbx - yaw_rate * py, vby + yaw_rate * px  # contact-patch velocity, body axes
    wx, wy = cd * ux + sd * uy, -sd * ux + cd * uy  # wheel frame
    return wx, wy


def wheel_forces(
    wheels: WheelSet, angle: float, velocity: tuple[float, float], yaw_rate: float,
    position: tuple[float, float], t: float, dt: float, mu_at: Callable[[float, float], float],
    accel: tuple[float, float] = (0.0, 0.0),
) -> list[tuple[float, float]]:
    """Force of the road on each wheel, body axes, in the order of ``wheels.names`` [N].

    Parameters
    ----------
    angle, velocity, yaw_rate, position
        The body's heading [rad], CG velocity (global) [m/s], yaw rate [rad/s] and CG position [m].
    t, dt : float
        [s] the time (for the driver inputs) and the step (for the no-reversal limit).
    mu_at : callable
        ``mu_at(x, y)``: tire-road friction at a global point.
    accel : (float, float)
        [m/s^2] CG acceleration in body axes, for the load transfer (:func:`wheel_loads`).
    """
    c, s = math.cos(angle), math.sin(angle)
    vx, vy = velocity
    vbx, vby = c * vx + s * vy, -s * vx + c * vy
    steer, brake_input = wheels.driver(t)
    cos_d, sin_d = math.cos(steer), math.sin(steer)
    uniform_mu = getattr(mu_at, "uniform", None)  # no zones: one mu, no per-wheel lookup
    loads = wheel_loads(wheels, accel[0], accel[1])
    out = []
    for i, (px, py) in enumerate(wheels.positions):
        if wheels.steered[i]:
            cd, sd = cos_d, sin_d
        else:
            cd, sd = 1.0, 0.0
        wx, wy = wheel_frame_velocity(vbx, vby, yaw_rate, px, py, cd, sd)
        speed = math.hypot(wx, wy)
        if speed <= 1e-9:
            out.append((0.0, 0.0))
            continue
        load = loads[i]
        if uniform_mu is not None:
            mu = uniform_mu
        else:
            mu = mu_at(position[0] + c * px - s * py, position[1] + s * px + c * py)
        limit = mu * load
        brake = max(wheels.brake[i], brake_input)
        if wheels.locked[i] or brake_holds(brake, wx, speed):
            fx, fy = -limit * wx / speed, -limit * wy / speed
        else:
            alpha = math.atan2(wy, abs(wx))
            if wheels.dual[i]:  # twin tires: two at the pair's centre, each with half the load
                tire = wheels.tire.force(alpha, 0.0, 0.5 * load, mu)
                longitudinal, fy = 2.0 * tire.longitudinal, 2.0 * tire.lateral
            else:
                tire = wheels.tire.force(alpha, 0.0, load, mu)
                longitudinal, fy = tire.longitudinal, tire.lateral
            direction = 1.0 if wx >= 0.0 else -1.0
            fx = direction * longitudinal
            fx -= direction * (brake * limit + wheels.rolling_resistance * load)
            # the brake (and the rolling resistance) cannot do more than stop the rolling: clamp the
            # demand before it takes its share of the friction circle, or a wheel that barely rolls
            # would reserve the circle for a force the no-reversal limit then zeroes
            fx = _clamp(fx, wx, wheels.mass_long[i], dt)
            if abs(fx) > limit:
                fx = math.copysign(limit, fx)
            room = math.sqrt(max(limit * limit - fx * fx, 0.0))
            if abs(fy) > room:
                fy = math.copysign(room, fy)
        fx = _clamp(fx, wx, wheels.mass_long[i], dt)
        fy = _clamp(fy, wy, wheels.mass_lat[i], dt)
        out.append((cd * fx - sd * fy, sd * fx + cd * fy))
    return out


def driver_inputs(wheels: WheelSet, t) -> tuple:  # type: ignore[no-untyped-def]
    """``(steer [rad], brake fraction)`` at the times ``t`` (an array): :meth:`WheelSet.driver`,
    linear between the input rows and held past their ends, for many times at once."""
    t = np.asarray(t, dtype=float)
    if not wheels.input_t:
        return np.full(t.shape, wheels.steer), np.zeros(t.shape)
    steer = np.interp(t, wheels.input_t, wheels.input_steer) if wheels.input_steers else np.full(t.shape, wheels.steer)
    return steer, np.interp(t, wheels.input_t, wheels.input_brake)


def wheel_speeds(wheels: WheelSet, angle, vx, vy, yaw_rate, t) -> np.ndarray:  # type: ignore[no-untyped-def]
    """[m/s] what each wheel's speed sensor reads: an array ``(len(t), 4)``, WHEELS order, of the
    samples ``angle`` [rad], CG velocity ``vx, vy`` (global) [m/s], ``yaw_rate`` [rad/s] at times ``t``.

    A rolling wheel turns at its contact patch's velocity along the wheel (the model rolls
    without longitudinal slip, slip ratio 0), ``|v_x|`` in the wheel frame (steered at the front),
    which is the CG velocity plus the yaw rate times the lever arm, as in :func:`wheel_forces`.
    A wheel that is locked, or that its brake holds (:func:`brake_holds`, the same rule the forces
    use), does not turn: it reads zero however fast the car slides. So a car skidding on locked
    wheels reads a speed of zero while its CG still moves, and a car in yaw reads the rolling
    speeds of its wheels, less than its CG speed (the under-reading of Reust and Morgan,
    *Collision* 1(1), 2006, and Bortles et al. 2016: wheel slip and sideslip).
    """
    angle, vx, vy, yaw_rate = (np.asarray(a, dtype=float) for a in (angle, vx, vy, yaw_rate))
    c, s = np.cos(angle), np.sin(angle)
    vbx, vby = c * vx + s * vy, -s * vx + c * vy
    steer, brake_input = driver_inputs(wheels, t)
    out = np.zeros((len(np.atleast_1d(vbx)), len(wheels.positions)))
    for i, (px, py) in enumerate(wheels.positions):
        d = steer if wheels.steered[i] else np.zeros_like(steer)
        wx, wy = wheel_frame_velocity(vbx, vby, yaw_rate, px, py, np.cos(d), np.sin(d))
        speed = np.hypot(wx, wy)
        brake = np.maximum(wheels.brake[i], brake_input)
        # brake_holds(brake, wx, speed), for every sample at once
        held = wheels.locked[i] | (brake >= 1.0) | ((brake > 0.0) & (np.abs(wx) <= brake * speed))
        out[:, i] = np.where(held | (speed <= 1e-9), 0.0, np.abs(wx))
    return out


def braking_in_force(wheels: WheelSet, t) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The largest braking fraction acting on any wheel at the times ``t``: 1 for a locked wheel,
    else the larger of the wheel's own fraction and the driver's brake input (0: no brake)."""
    _, brake_input = driver_inputs(wheels, t)
    per_wheel = [np.ones_like(brake_input) if lk else np.maximum(b, brake_input)
                 for lk, b in zip(wheels.locked, wheels.brake)]
    return np.max(per_wheel, axis=0)


def body_drag(wheels: WheelSet, velocity: tuple[float, float], mass: float, dt: float) -> tuple[float, float]:
    """[N] global force at the CG of the ``drag`` stand-in: ``mass * drag`` against the CG velocity.

    A crude stand-in for body-on-tire and underbody contact after a crash, limited so that it
    cannot reverse the velocity in one step.
    """
    speed = math.hypot(*velocity)
    if wheels.drag <= 0.0 or speed <= 0.0:
        return 0.0, 0.0
    magnitude = min(mass * wheels.drag, mass * speed / dt)
    return -magnitude * velocity[0] / speed, -magnitude * velocity[1] / speed
