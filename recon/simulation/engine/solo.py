"""One vehicle alone on the road, stepped exactly as :class:`recon.simulation.engine.world.World` steps it.

The pre-impact phase (:mod:`recon.simulation.pre_impact`) is solved by shooting: runs of the vehicle alone,
from a candidate start state through its driver inputs to first contact. For the full run to
reach the same contact state, a lone run must integrate the body with the same operations as
the world does: the same wheel forces, the same pymunk body update, the clock set to the step's
start time, and the same sequence of step times (pymunk integrates each body on its own, so the
other bodies of the world change nothing while nothing touches).

Two ways, the same numbers to the last bit (``tests/test_pre_impact_compiled.py``):

* a built-in tire model: one compiled call per run
  (:func:`recon.simulation.vehicle.kernels.lone_run`): the forces of the compiled tire phase,
  which the world uses too, and pymunk's body update for a lone body (``cpBodyUpdatePosition``,
  ``cpBodyUpdateVelocity``: two lines of arithmetic, repeated in the kernel). About 0.3 us a
  step against some 40 us through pymunk and the Python seam: the shooting's nine runs of a
  2 s phase take about a millisecond.
* any other tire model (or ``compiled=False``): a pymunk body in a space of its own, with the
  :class:`~recon.simulation.engine.tires.TireDrive` as its ``velocity_func`` (the Python seam).
  The run of the scene itself always goes through pymunk (:class:`World`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pymunk

from recon.errors import SimulationError
from recon.scene.model import Road
from recon.simulation.engine.tires import Clock, TireDrive, compiled_tire, pack_wheels, pack_zones
from recon.simulation.road import RoadFriction
from recon.simulation.vehicle.model import WheelSet

__all__ = ["LoneVehicle", "State"]

#: ``(x [m], y [m], heading [rad], vx [m/s], vy [m/s], yaw_rate [rad/s])``, global frame
State = tuple[float, float, float, float, float, float]


class LoneVehicle:
    """A vehicle with its wheels and tires, alone on a road (no contacts).

    Parameters
    ----------
    mass, yaw_inertia : float
        [kg], [kg m^2]
    wheels : WheelSet
        The wheels, tire model and driver inputs (times as in the run: t = 0 is first contact).
    road : Road
    compiled : bool
        Step a built-in tire model in one compiled call (the default); False: through pymunk
        and the Python seam whatever the model.
    """

    def __init__(self, mass: float, yaw_inertia: float, wheels: WheelSet, road: Road, *,
                 compiled: bool = True) -> None:
        self.mass, self.yaw_inertia = float(mass), float(yaw_inertia)
        self.clock = Clock()
        self.wheels = wheels
        self.friction = RoadFriction(road)
        self.compiled = compiled and compiled_tire(wheels.tire) is not None
        self.body: pymunk.Body | None = None
        if self.compiled:
            from recon.simulation.vehicle import kernels as vk

            self._kernel = vk.lone_run
            self._vehicle = np.zeros(vk.V_COLUMNS)
            self._wheels = np.zeros((len(wheels.positions), vk.W_COLUMNS))
            pack_wheels(wheels, self._vehicle, self._wheels)
            self._vehicle[vk.V_MODE] = vk.MODE_ON
            self._vehicle[vk.V_INPUT_START] = 0
            self._vehicle[vk.V_INPUT_COUNT] = len(wheels.input_t)
            self._inputs = np.array(list(zip(wheels.input_t, wheels.input_steer, wheels.input_brake)),
                                    dtype=float).reshape(-1, 3)
            self._zones, self._zone_xy = pack_zones(self.friction)
            self._road_mu = float(self.friction.mu)
            self._times: tuple | None = None
        else:
            self.space = pymunk.Space()
            self.space.gravity = (0.0, 0.0)
            self.space.damping = 1.0
            self.body = pymunk.Body(mass, yaw_inertia)
            self.space.add(self.body)

    def run(self, state: State, times: Sequence[float], *, rows: bool = False,
            ) -> tuple[State, float, list[tuple[float, State]]]:
        """Step from ``state`` at ``times[0]`` through ``times`` [s].

        Returns the state at ``times[-1]``, the CG path length [m] (the sum of the steps'
        chords) and, with ``rows``, ``[(t, state)]`` after every step.
        """
        if self.compiled:
            return self._run_compiled(state, times, rows)
        return self._run_pymunk(state, times, rows)

    def _run_compiled(self, state: State, times: Sequence[float], rows: bool,
                      ) -> tuple[State, float, list[tuple[float, State]]]:
        if self._times is None or self._times[0] is not times:  # the shooting runs the same times again and again
            array = np.array(times, dtype=float)
            self._times = (times, array, np.empty((len(array), 6)))
        _, array, states = self._times
        states[0] = state
        path = self._kernel(self._vehicle, self._wheels, self._inputs, self._zones, self._zone_xy, self._road_mu,
                            self.mass, self.yaw_inertia, array, states)
        final = states[-1].tolist()
        out: list[tuple[float, State]] = []
        if rows:
            out = [(float(t), tuple(s)) for t, s in zip(array[1:].tolist(), states[1:].tolist())]  # type: ignore[misc]
        return tuple(final), path, out  # type: ignore[return-value]

    def _run_pymunk(self, state: State, times: Sequence[float], rows: bool,
                    ) -> tuple[State, float, list[tuple[float, State]]]:
        drive = TireDrive(self.wheels, self.clock, self.friction)  # fresh: no load transfer carried over
        body = self.body
        drive.attach(body)
        x, y, heading, vx, vy, yaw_rate = state
        body.position = (x, y)
        body.angle = heading
        body.velocity = (vx, vy)
        body.angular_velocity = yaw_rate
        path = 0.0
        out: list[tuple[float, State]] = []
        t = times[0]
        px, py = x, y
        for t_next in times[1:]:
            self.clock.t = t
            self.space.step(t_next - t)
            if drive.error is not None:
                raise SimulationError(f"tire force callback failed: {drive.error}")
            t = t_next
            qx, qy = body.position
            path += math.hypot(qx - px, qy - py)
            px, py = qx, qy
            if rows:
                out.append((t, self.state()))
        return self.state(), path, out

    def state(self) -> State:
        """The pymunk body's state now."""
        b = self.body
        assert b is not None
        return (b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity)
