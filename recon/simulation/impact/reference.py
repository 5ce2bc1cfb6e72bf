"""A reference integrator for one impact, with no pymunk: the pure functions alone.

It runs the same symplectic Euler as the engine (positions with the current velocities, then
the impact model's impulse on the velocities), so that the pymunk glue can be checked against
it and its cost measured (``tools/bench_impact.py``).
"""

from __future__ import annotations

import numpy as np

from recon.impact import ImpactModel, Participant

__all__ = ["solve_impact"]


def _cross(r: np.ndarray, j: np.ndarray) -> float:
    return float(r[0] * j[1] - r[1] * j[0])


def _moved(p: Participant, tau: float) -> Participant:
    """``p`` carried ``tau`` [s] along at its velocity and yaw rate."""
    return Participant(p.id, p.mass, p.yaw_inertia, p.stiffness, p.position + p.velocity * tau,
                       p.angle + p.yaw_rate * tau, p.velocity, p.yaw_rate, p.outline)


def _pushed(p: Participant, impulse: np.ndarray, point: np.ndarray, outline: np.ndarray | None) -> Participant:
    """``p`` after an impulse at a point (global frame), with its new outline if it has one."""
    return Participant(p.id, p.mass, p.yaw_inertia, p.stiffness, p.position, p.angle, p.velocity + impulse / p.mass,
                       p.yaw_rate + _cross(point - p.position, impulse) / p.yaw_inertia,
                       p.outline if outline is None else outline)


def _with_outline(p: Participant, outline: np.ndarray | None) -> Participant:
    if outline is None:
        return p
    return Participant(p.id, p.mass, p.yaw_inertia, p.stiffness, p.position, p.angle, p.velocity, p.yaw_rate, outline)


def solve_impact(model: ImpactModel, a: Participant, b: Participant, dt: float,
                 max_duration: float = 0.5) -> tuple[Participant, Participant, int]:
    """Advance two free bodies through one impact; return their states at its end and the step count.

    The bodies move at constant velocity until their outlines overlap; the impact then runs
    until the model reports it finished (or ``max_duration`` passes).
    """
    state = model.start(a, b)
    steps = 0
    started = False
    t = 0.0
    while t < max_duration + 10.0:
        a, b = _moved(a, dt), _moved(b, dt)
        t += dt
        step = model.step(state, a, b, dt)
        if not step.contact and not started:
            continue
        started = True
        if step.contact:
            steps += 1
            j = np.asarray(step.impulse, dtype=float)
            if float(j @ j) > 0.0:
                p = np.asarray(step.point, dtype=float)
                tau = step.rewind
                if tau != 0.0:  # back to the instant the impulse acts
                    a, b = _moved(a, -tau), _moved(b, -tau)
                b = _pushed(b, j, p, step.outline_b)
                a = _pushed(a, -j, p, step.outline_a)
                if tau != 0.0:  # and forward again with the new velocities
                    a, b = _moved(a, tau), _moved(b, tau)
            else:
                a, b = _with_outline(a, step.outline_a), _with_outline(b, step.outline_b)
        if step.finished or steps * dt >= max_duration - 1e-12:
            break
    return a, b, steps
