"""pymunk glue for the tire phase: a body's ``velocity_func`` that applies the wheel forces.

pymunk calls ``velocity_func(body, gravity, damping, dt)`` after it has advanced the positions;
the drive asks :func:`recon.vehicle.wheel_forces` for the four wheel forces, applies each at its
wheel (``apply_force_at_local_point``: body-axes force and point) and lets pymunk integrate.
While an impact model owns the body, or the vehicle is at rest, no tire force acts; while the
tires are off (``enabled = False``) the body goes back to pymunk's own velocity update in C,
so that an impact step pays no Python callback.
"""

from __future__ import annotations

import math

import pymunk

from recon.vehicle import WheelSet, body_drag, wheel_forces

__all__ = ["TireDrive", "Clock"]


class Clock:
    """The simulation time, shared by the drives of one world (for the driver inputs)."""

    def __init__(self) -> None:
        self.t = 0.0


class TireDrive:
    """The ``velocity_func`` of one vehicle (a class, not a closure; it holds its body once attached)."""

    def __init__(self, wheels: WheelSet, clock: Clock, mu_at) -> None:  # type: ignore[no-untyped-def]
        self.wheels = wheels
        self.clock = clock
        self.mu_at = mu_at
        self._enabled = True
        self.body: pymunk.Body | None = None
        #: [m/s^2] CG acceleration (body axes) from the last step's road forces: the load transfer
        self.accel: tuple[float, float] = (0.0, 0.0)
        self.at_rest = False
        self.error: BaseException | None = None

    def attach(self, body: pymunk.Body) -> None:
        """Drive ``body``: install this drive as its ``velocity_func``."""
        self.body = body
        body.velocity_func = self if self._enabled else pymunk.Body.update_velocity

    @property
    def enabled(self) -> bool:
        """False while an impact model owns the body: no tire forces, pymunk's C velocity update."""
        return self._enabled

    @enabled.setter
    def enabled(self, value: bool) -> None:
        value = bool(value)
        if value != self._enabled and self.body is not None:
            self.body.velocity_func = self if value else pymunk.Body.update_velocity
        if value != self._enabled:
            self.accel = (0.0, 0.0)  # an impact came between: no stale load transfer
        self._enabled = value

    def __call__(self, body: pymunk.Body, gravity: pymunk.Vec2d, damping: float, dt: float) -> None:
        """pymunk's velocity update with the wheel forces."""
        if self.at_rest:
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
            self.accel = (0.0, 0.0)
            return
        if self._enabled:
            try:
                wheels = self.wheels
                forces = wheel_forces(wheels, body.angle, tuple(body.velocity), body.angular_velocity,
                                      tuple(body.position), self.clock.t, dt, self.mu_at, self.accel)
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
                    self.accel = (fx / body.mass, fy / body.mass)
            except Exception as exc:  # pymunk swallows callback exceptions: keep it for after step()
                self.error = exc
        pymunk.Body.update_velocity(body, gravity, damping, dt)
