"""The coupling of a towed vehicle, as numbers (no pymunk): its articulation, and the impulses that
keep the pin together and the articulation at its stop when an impact changes a body's velocity.

pymunk's PivotJoint and RotaryLimitJoint hold a combination together inside pymunk's step. An
impact impulse, though, is applied after that step (:mod:`recon.simulation.engine.world`), and
pymunk would answer it only in the next step, after it has moved the struck body on alone for a
step: the two halves of the pin drift apart by the velocity change times the step, and the joint's
correction then acts at two points a few millimetres apart, which is a small torque out of
nothing. So right after an impact step the coupling answers at once (:func:`pin_impulse`,
:func:`stop_impulse`): an impulse at one point on both bodies, equal and opposite, that brings the
two halves of the pin to one velocity, and a pure couple that stops the articulation from opening
past its stop. Both conserve the combination's linear and angular momentum exactly (an equal and
opposite pair at one point, a couple). The pin keeps what pymunk's joint asks of the next step:
the velocity that closes what gap there is (:data:`recon.simulation.engine.hitches.ERROR_BIAS`).

Conventions: angles in radians, CCW; the articulation is the towing vehicle's heading minus the
towed one's (:func:`articulation`).
"""

from __future__ import annotations

import math

__all__ = ["articulation", "pin_impulse", "stop_impulse", "Body"]

#: a body's state for these functions: (mass, yaw inertia, x, y, vx, vy, yaw rate)
Body = tuple[float, float, float, float, float, float, float]


def articulation(tower_angle: float, towed_angle: float) -> float:
    """[rad] the towing vehicle's heading minus the towed one's, wrapped to (-pi, pi]: positive when
    the tower has turned left of the vehicle it tows."""
    a = math.fmod(tower_angle - towed_angle, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    elif a > math.pi:
        a -= 2.0 * math.pi
    return a


def _point_velocity(body: Body, px: float, py: float) -> tuple[float, float]:
    _, _, x, y, vx, vy, w = body
    return vx - w * (py - y), vy + w * (px - x)


def pin_impulse(tower: Body, towed: Body, at: tuple[float, float], kingpin: tuple[float, float],
                point: tuple[float, float], dt: float = math.inf) -> tuple[float, float]:
    """[N s] the impulse ``J`` on the towed body (``-J`` on the tower), both at the global ``point``,
    that gives the towed body's ``kingpin`` the velocity relative to the tower's coupling point ``at``
    (both global, m) that closes the gap between them in a step ``dt`` [s]: ``-(kingpin - at) / dt``,
    what pymunk's PivotJoint with ``error_bias = 0`` asks (the default, no gap: one velocity).

    With ``u`` the velocity of the kingpin relative to ``at``, ``J`` solves ``K J = target - u``, where ``K``
    maps an impulse pair at ``point`` to the change of ``u``: for each body the change of velocity
    at its own pin point, ``J / m + (r_point x J) / I * perp(r_pin)`` (r from the body's CG, perp a
    quarter turn CCW), the tower's with the sign of ``-J``.
    """
    ma, ia, xa, ya = tower[:4]
    mb, ib, xb, yb = towed[:4]
    ua = _point_velocity(tower, *at)
    ub = _point_velocity(towed, *kingpin)
    ux = ub[0] - ua[0] + (kingpin[0] - at[0]) / dt  # minus the target: what is left to take away
    uy = ub[1] - ua[1] + (kingpin[1] - at[1]) / dt
    # r from each CG to the point of the impulse (c) and to its pin (p)
    cax, cay = point[0] - xa, point[1] - ya
    cbx, cby = point[0] - xb, point[1] - yb
    pax, pay = at[0] - xa, at[1] - ya
    pbx, pby = kingpin[0] - xb, kingpin[1] - yb
    inv = 1.0 / ma + 1.0 / mb
    # column for a unit impulse along x, then along y: the rotation it gives times perp(r_pin)
    k11 = inv + (-cby / ib) * (-pby) + (-cay / ia) * (-pay)
    k21 = (-cby / ib) * pbx + (-cay / ia) * pax
    k12 = (cbx / ib) * (-pby) + (cax / ia) * (-pay)
    k22 = inv + (cbx / ib) * pbx + (cax / ia) * pax
    det = k11 * k22 - k12 * k21
    jx = (-ux * k22 + uy * k12) / det
    jy = (-uy * k11 + ux * k21) / det
    return jx, jy


def stop_impulse(tower: Body, towed: Body, angle: float, limit: float) -> float:
    """[N m s] the angular impulse ``T`` on the towed body (``-T`` on the tower) that stops the
    articulation ``angle`` [rad] from opening past its stop ``+-limit`` [rad]: at or past the stop and
    still opening, the articulation rate (``w_tower - w_towed``) goes to zero; otherwise 0."""
    rate = tower[6] - towed[6]
    if (angle >= limit and rate > 0.0) or (angle <= -limit and rate < 0.0):
        return rate / (1.0 / tower[1] + 1.0 / towed[1])
    return 0.0
