"""pymunk glue for the tire phase: the wheel forces of every vehicle, before pymunk integrates.

A vehicle has four wheels on two axles, or two per axle of ``axles = [...]``
(:class:`recon.simulation.vehicle.model.WheelSet`); both ways handle any number.

Two ways, the same forces to the last bit:

* :class:`TirePhase` -- the compiled way, for the built-in tire models: once per step, one
  ``pymunk.batch`` read of every body, one call of :func:`recon.simulation.vehicle.kernels.tire_phase` for
  every wheel of every vehicle, one batch write of each body's force and torque; pymunk's own
  velocity update (in C) then integrates them. About 1 us per vehicle per step.
* :class:`TireDrive` as a body's ``velocity_func`` -- the Python seam, for a tire model from
  another package (any object with ``name`` and ``force``): pymunk calls it after it has advanced
  the positions; it asks :func:`recon.simulation.vehicle.model.wheel_forces` for the wheel forces (which call
  the model's ``force`` once per rolling wheel), applies each at its wheel
  (``apply_force_at_local_point``: body-axes force and point) and lets pymunk integrate. About
  20-40 us per vehicle per step.

While an impact model owns the body, or the vehicle is at rest, no tire force acts; while the
tires are off (``enabled = False``) the body goes back to pymunk's own velocity update in C.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from recon.simulation.vehicle.model import WheelSet, body_drag, wheel_forces

__all__ = ["TireDrive", "TirePhase", "Clock", "compiled_tire", "pack_zones", "pack_wheels"]


class Clock:
    """The simulation time, shared by the drives of one world (for the driver inputs)."""

    def __init__(self) -> None:
        self.t = 0.0


def compiled_tire(model: object) -> tuple[float, tuple[float, ...]] | None:
    """``(code, parameters)`` of a built-in tire model for the compiled phase, or None for any
    other object (a subclass too: it may compute other forces), which goes through the Python seam."""
    from recon.simulation.tires import models as m
    from recon.simulation.vehicle import kernels as vk

    kind = type(model)
    if kind is m.CoulombTire:
        return vk.TIRE_COULOMB, ()
    if kind in (m.LinearTire, m.FialaTire, m.DugoffTire):
        code = {m.LinearTire: vk.TIRE_LINEAR, m.FialaTire: vk.TIRE_FIALA, m.DugoffTire: vk.TIRE_DUGOFF}[kind]
        return code, (model.cornering_coefficient, model.longitudinal_coefficient, model.cornering_stiffness,
                      model.longitudinal_stiffness)
    if kind is m.MagicFormulaTire:
        return vk.TIRE_MAGIC_FORMULA, (model.B, model.C, model.E)
    return None


def pack_zones(friction) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """The road's friction zones for the kernels: ``(zones, zone_xy)``, columns ``Z_*`` of
    :mod:`recon.simulation.vehicle.kernels` and every zone's vertices one after the other."""
    from recon.simulation.vehicle import kernels as vk

    rings = [np.asarray(polygon.exterior.coords, dtype=float)[:-1] for polygon, _ in friction.zones]
    zones = np.zeros((len(rings), vk.Z_COLUMNS))
    zone_xy = np.ascontiguousarray(np.vstack(rings) if rings else np.zeros((0, 2)))
    start = 0
    for z, ((polygon, mu), ring) in enumerate(zip(friction.zones, rings)):
        x0, y0, x1, y1 = polygon.bounds
        zones[z] = (start, len(ring), mu, x0, y0, x1, y1)
        start += len(ring)
    return zones, zone_xy


def pack_wheels(w: WheelSet, row: np.ndarray, wheels: np.ndarray) -> None:
    """One vehicle's wheel set into its kernel rows: ``row`` (columns ``V_*``, the mode, body row
    and input rows left as they are) and ``wheels`` (at least the vehicle's wheel count, ``W_*``; the rest zeroed). Its tire model must be built in."""
    from recon.simulation.vehicle import kernels as vk

    code, params = compiled_tire(w.tire)  # type: ignore[misc]
    row[vk.V_STEER] = w.steer
    row[vk.V_ROLLING] = w.rolling_resistance
    row[vk.V_DRAG] = w.drag
    row[vk.V_MASS] = w.mass
    row[vk.V_CG_HEIGHT] = w.cg_height
    row[vk.V_WHEELBASE] = w.wheelbase
    row[vk.V_TRACK_FRONT], row[vk.V_TRACK_REAR] = w.tracks
    row[vk.V_ROLL_FRONT] = w.roll_share_front
    row[vk.V_INPUT_STEERS] = 1.0 if w.input_steers else 0.0
    row[vk.V_TIRE] = code
    row[vk.V_P0:vk.V_P3 + 1] = 0.0
    row[vk.V_P0:vk.V_P0 + len(params)] = params
    row[vk.V_WHEELS] = len(w.positions)
    row[vk.V_GENERAL] = 1.0 if w.general else 0.0
    wheels[...] = 0.0
    for i in range(len(w.positions)):
        wheel = wheels[i]
        wheel[vk.W_X], wheel[vk.W_Y] = w.positions[i]
        wheel[vk.W_LOAD] = w.loads[i]
        wheel[vk.W_LOCKED] = 1.0 if w.locked[i] else 0.0
        wheel[vk.W_BRAKE] = w.brake[i]
        wheel[vk.W_STEERED] = 1.0 if w.steered[i] else 0.0
        wheel[vk.W_MASS_LONG] = w.mass_long[i]
        wheel[vk.W_MASS_LAT] = w.mass_lat[i]
        wheel[vk.W_DUAL] = 1.0 if w.dual[i] else 0.0
        if w.general:
            wheel[vk.W_KX], wheel[vk.W_KY] = w.kx[i], w.ky[i]


class TireDrive:
    """One vehicle's wheels and the state of its tires.

    Without a ``phase`` it is the vehicle's ``velocity_func`` (the Python seam; a class, not a
    closure; it holds its body once attached). With one, the compiled phase computes the forces
    and this object only keeps the wheels and switches in the phase's arrays.
    """

    def __init__(self, wheels: WheelSet, clock: Clock, mu_at, phase: TirePhase | None = None) -> None:  # type: ignore[no-untyped-def]
        self._wheels = wheels
        self.clock = clock
        self.mu_at = mu_at
        self._enabled = True
        self._at_rest = False
        self.body: pymunk.Body | None = None
        #: [m/s^2] CG acceleration (body axes) from the last step's road forces: the load transfer
        self._accel: tuple[float, float] = (0.0, 0.0)
        self.error: BaseException | None = None
        self.phase = phase
        self.slot = -1  #: this vehicle's row in the phase's arrays
        #: [N] global: the force the Python seam applied in the last step (a coupling's bookkeeping)
        self.applied: tuple[float, float] = (0.0, 0.0)

    def attach(self, body: pymunk.Body) -> None:
        """Drive ``body``: install this drive as its ``velocity_func`` (Python seam), or join the phase."""
        self.body = body
        if self.phase is not None:
            self.slot = self.phase.add(self, body)
            body.velocity_func = pymunk.Body.update_velocity
        else:
            body.velocity_func = self if self._enabled else pymunk.Body.update_velocity

    @property
    def wheels(self) -> WheelSet:
        return self._wheels

    @wheels.setter
    def wheels(self, value: WheelSet) -> None:
        self._wheels = value
        if self.phase is not None and self.slot >= 0:
            self.phase.repack(self.slot)

    @property
    def accel(self) -> tuple[float, float]:
        """[m/s^2] the CG acceleration the next step's load transfer uses."""
        if self.phase is not None and self.slot >= 0:
            ax, ay = self.phase.accel[self.slot]
            return float(ax), float(ay)
        return self._accel

    @accel.setter
    def accel(self, value: tuple[float, float]) -> None:
        if self.phase is not None and self.slot >= 0:
            self.phase.accel[self.slot] = value
        else:
            self._accel = (float(value[0]), float(value[1]))

    @property
    def at_rest(self) -> bool:
        return self._at_rest

    @at_rest.setter
    def at_rest(self, value: bool) -> None:
        self._at_rest = bool(value)
        if self.phase is not None and self.slot >= 0:
            self.phase.set_mode(self.slot, self._enabled, self._at_rest)

    @property
    def enabled(self) -> bool:
        """False while an impact model owns the body: no tire forces, pymunk's C velocity update."""
        return self._enabled

    @enabled.setter
    def enabled(self, value: bool) -> None:
        value = bool(value)
        if value != self._enabled and self.body is not None and self.phase is None:
            self.body.velocity_func = self if value else pymunk.Body.update_velocity
        if value != self._enabled:
            self.accel = (0.0, 0.0)  # an impact came between: no stale load transfer
        self._enabled = value
        if self.phase is not None and self.slot >= 0:
            self.phase.set_mode(self.slot, self._enabled, self._at_rest)

    def __call__(self, body: pymunk.Body, gravity: pymunk.Vec2d, damping: float, dt: float) -> None:
        """pymunk's velocity update with the wheel forces (the Python seam)."""
        self.applied = (0.0, 0.0)
        if self._at_rest:
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
            self._accel = (0.0, 0.0)
            return
        if self._enabled:
            try:
                wheels = self._wheels
                forces = wheel_forces(wheels, body.angle, tuple(body.velocity), body.angular_velocity,
                                      tuple(body.position), self.clock.t, dt, self.mu_at, self._accel)
                for force, point in zip(forces, wheels.positions):
                    body.apply_force_at_local_point(force, point)
                if wheels.drag > 0.0:
                    drag = body_drag(wheels, tuple(body.velocity), body.mass, dt)
                    body.apply_force_at_world_point(drag, body.position)
                if wheels.cg_height > 0.0:
                    fx = sum(f[0] for f in forces)
                    fy = sum(f[1] for f in forces)
                    if wheels.drag > 0.0:  # the drag is global: into body axes
                        c, s = math.cos(body.angle), math.sin(body.angle)
                        fx, fy = fx + c * drag[0] + s * drag[1], fy - s * drag[0] + c * drag[1]
                    self._accel = (fx / body.mass, fy / body.mass)
                self.applied = (body.force.x, body.force.y)
            except Exception as exc:  # pymunk swallows callback exceptions: keep it for after step()
                self.error = exc
        pymunk.Body.update_velocity(body, gravity, damping, dt)


class TirePhase:
    """The compiled tire phase of one space: the drives of the vehicles with built-in tire models.

    Parameters
    ----------
    space : pymunk.Space
    friction : recon.simulation.road.RoadFriction
        The road's mu and its zones (packed once for the kernel).
    clock : Clock
    """

    def __init__(self, space: pymunk.Space, friction, clock: Clock) -> None:  # type: ignore[no-untyped-def]
        from recon.simulation.vehicle import kernels as vk

        self._vk = vk
        self.space = space
        self.clock = clock
        self.road_mu = float(friction.mu)
        self.zones, self.zone_xy = pack_zones(friction)
        self.drives: list[TireDrive] = []
        self.bodies: list[pymunk.Body] = []
        self.vehicles = np.zeros((0, vk.V_COLUMNS))
        self.wheels = np.zeros((0, 4, vk.W_COLUMNS))  #: widened to the most wheels of any vehicle
        self.inputs = np.zeros((0, 3))
        self.accel = np.zeros((0, 2))
        self._on: set[int] = set()  #: slots whose tires act this step
        self._resting: set[int] = set()  #: slots come to rest since the last step (their load transfer goes)
        self._bound = False

    def add(self, drive: TireDrive, body: pymunk.Body) -> int:
        """Take over ``drive`` (its body must be added to the space before :meth:`bind`)."""
        vk = self._vk
        code = compiled_tire(drive.wheels.tire)
        if code is None:
            raise TypeError(f"tire model {drive.wheels.tire!r} is not a built-in one: use the Python seam")
        self.drives.append(drive)
        self.bodies.append(body)
        self.vehicles = np.vstack((self.vehicles, np.zeros((1, vk.V_COLUMNS))))
        width = max(self.wheels.shape[1], len(drive.wheels.positions))  # four, or two per axle of axles = [...]
        if width > self.wheels.shape[1]:
            wider = np.zeros((self.wheels.shape[0], width, vk.W_COLUMNS))
            wider[:, :self.wheels.shape[1]] = self.wheels
            self.wheels = wider
        self.wheels = np.concatenate((self.wheels, np.zeros((1, width, vk.W_COLUMNS))))
        self.accel = np.vstack((self.accel, np.zeros((1, 2))))
        slot = len(self.drives) - 1
        self._pack(slot)
        self.set_mode(slot, drive.enabled, drive.at_rest)
        self._pack_inputs()
        return slot

    def _pack(self, slot: int) -> None:
        pack_wheels(self.drives[slot].wheels, self.vehicles[slot], self.wheels[slot])

    def _pack_inputs(self) -> None:
        vk = self._vk
        rows = []
        for slot, drive in enumerate(self.drives):
            w = drive.wheels
            self.vehicles[slot, vk.V_INPUT_START] = len(rows)
            self.vehicles[slot, vk.V_INPUT_COUNT] = len(w.input_t)
            rows.extend(zip(w.input_t, w.input_steer, w.input_brake))
        self.inputs = np.array(rows, dtype=float).reshape(-1, 3)

    def repack(self, slot: int) -> None:
        """A drive's wheels were replaced (damage after an impact): its rows again."""
        self._pack(slot)
        self._pack_inputs()

    def set_mode(self, slot: int, enabled: bool, at_rest: bool) -> None:
        """A drive switched: forces (enabled, not at rest), none with the load transfer kept (an
        impact owns the body) or none without it (at rest, the Python seam's order of checks)."""
        vk = self._vk
        mode = vk.MODE_OFF if not enabled else (vk.MODE_REST if at_rest else vk.MODE_ON)
        self.vehicles[slot, vk.V_MODE] = mode
        if mode == vk.MODE_ON:
            self._on.add(slot)
        else:
            self._on.discard(slot)
        if mode == vk.MODE_REST:
            self._resting.add(slot)
        else:
            self._resting.discard(slot)

    def bind(self, row_of: dict | None = None) -> None:
        """Map every drive's body to its row of ``pymunk.batch`` (once every body is in the space);
        ``row_of`` maps body ids to rows if the caller has read them already."""
        from recon.simulation.engine.batch import ForceWriter, StateReader, body_rows

        vk = self._vk
        if row_of is None:
            row_of = body_rows(self.space)
        for slot, body in enumerate(self.bodies):
            self.vehicles[slot, vk.V_ROW] = row_of[body.id]
        self._reader = StateReader(self.space, len(row_of))
        self._writer = ForceWriter(self.space, len(row_of))
        self.out = self._writer.out
        self._bound = True

    def apply(self, dt: float, state: np.ndarray | None = None) -> int:
        """Set every driven body's force and torque for the step of ``dt`` [s] about to run, from
        ``state`` (every body as :class:`recon.simulation.engine.batch.StateReader` reads it; read here if not
        given); returns how many vehicles' tires acted (none: nothing is written)."""
        for slot in self._resting:  # as the seam's drive does in the step: no load transfer at rest
            self.accel[slot] = 0.0
        self._resting.clear()
        if not self._on:
            return 0
        if state is None:
            state = self._reader.read()
        acting = self._vk.tire_phase(state, self.vehicles, self.wheels, self.inputs, self.zones, self.zone_xy,
                                     self.road_mu, self.clock.t, dt, self.accel, self.out)
        if acting:
            self._writer.write()
        return acting
