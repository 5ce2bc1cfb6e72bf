"""The numbers an expert report quotes about one impact, from its record of steps (no pymunk).

Per vehicle (``{ID: value}``; obstacles are left out):

``delta_v_vector``
    [m/s] ``[longitudinal, lateral]``: the change of the CG velocity over the impact in the
    vehicle's axes at first contact (x forward, y to the left).
``pdof_deg``, ``clock``
    SAE J224's principal direction of force of the impact's impulse on the vehicle, in its axes
    at first contact, and its clock direction (:mod:`recon.result.crash_metrics`).
``ees``
    [m/s] the energy equivalent speed ``sqrt(2 E / m)`` (Burg and Zeidler's EES), with E the
    energy the vehicle's own crush absorbed: each step's **normal** impulse work (the kinetic
    energy it took from the pair, ``J_n (g_n + g_n') / 2`` at the impact point) split between the
    two bodies by that step's crushed areas. In a collinear impact of two linear-plastic bodies
    the paper's Eq. (9) divides every step's crush k2 : k1, and the work of the common force on
    each spring is in the same ratio, so E1 : E2 = k2 : k1. The friction impulse's work (sliding
    of the bodies on each other) is in ``energy_dissipated`` but in no vehicle's EES. A step
    without crush (the rigid model's impulse, which crushes nothing) is split as two
    linear-plastic bodies in series would share it, k2 : k1 (all to the vehicle against a rigid
    obstacle), so the rigid model reports the EES its stiffnesses imply.
``peak_acceleration_g``, ``mean_acceleration_g``, ``pulse``
    [g] the largest CG acceleration of one impact step (the impulse over mass and step), the
    mean ``delta_v / (t_end - t_start)``, and the crash pulse: up to :data:`PULSE_SAMPLES`
    samples ``[t, longitudinal_g, lateral_g]`` of the CG acceleration in the vehicle's own axes
    at that time (as an accelerometer fixed in it would read), each the mean over its stretch of
    the impact (their sum times the stretch is the impulse over mass). An instantaneous impulse
    (the rigid model) has no pulse: these are null. The weld's impulse that ends an engaged pair's
    impact (``StepRecord.weld``) is taken at an instant: it is in the pulse, not in the peak.

Per impact: ``closing_speed`` [m/s], the normal approach speed at the impact point just before
its first impulse (first contact), ``separation_speed`` [m/s], the normal separation speed at the
impact point just after the impulse that ended it (the rigid model's one impulse; the end of the
incremental model's unloading), never negative, and ``effective_restitution``, their ratio
(Newton's definition): the rigid model's is its e exactly, a plastic impact's 0
(:func:`normal_speeds`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from recon.result.crash_metrics import clock_direction, energy_equivalent_speed, pdof_deg, to_vehicle_axes
from recon.simulation.records import Pose, StepRecord

__all__ = ["Body", "impact_report", "normal_speeds", "PULSE_SAMPLES", "crush_energy_share"]

#: the most samples of a crash pulse
PULSE_SAMPLES = 40


@dataclass(frozen=True)
class Body:
    """One body of the pair, as the report needs it."""

    id: str
    mass: float  #: [kg]; inf for an obstacle
    stiffness: float  #: [N/m^2]; inf for a rigid body
    pre_pose: Pose  #: at first contact
    pre: tuple[float, float, float]  #: (vx, vy, yaw_rate [rad/s]) before the impact
    post: tuple[float, float, float]  #: ... after it
    delta_v: float  #: [m/s] of the impact record
    vehicle: bool = True  #: False for an obstacle


def crush_energy_share(crushed_a: float, crushed_b: float, k_a: float, k_b: float) -> float:
    """The first body's share of a step's normal work: its share of the step's crush, or, for a
    step without crush, ``k_b / (k_a + k_b)`` (linear-plastic bodies in series; 1 against a
    rigid body, 1/2 between two rigid ones).

    >>> crush_energy_share(0.03, 0.01, 1.0, 3.0), crush_energy_share(0.0, 0.0, 1.0, 3.0)
    (0.75, 0.75)
    """
    total = crushed_a + crushed_b
    if total > 0.0:
        return crushed_a / total
    if math.isinf(k_a) and math.isinf(k_b):
        return 0.5
    if math.isinf(k_b):
        return 1.0
    if math.isinf(k_a):
        return 0.0
    return k_b / (k_a + k_b)


def impact_report(a: Body, b: Body, steps: Sequence[StepRecord], t_start: float, t_end: float,
                  gravity: float, t_separation: float = math.nan) -> dict:
    """The report's numbers of one impact (see the module doc), JSON-ready (None where undefined)."""
    bodies = (a, b)
    total = (sum(s.impulse[0] for s in steps), sum(s.impulse[1] for s in steps))
    instantaneous = any(s.instantaneous for s in steps)
    energy = [0.0, 0.0]
    for s in steps:
        share = crush_energy_share(s.crushed[0], s.crushed[1], a.stiffness, b.stiffness)
        energy[0] += share * s.normal_work
        energy[1] += (1.0 - share) * s.normal_work
    out: dict = {key: {} for key in ("delta_v_vector", "pdof_deg", "clock", "ees", "peak_acceleration_g",
                                     "mean_acceleration_g", "pulse")}
    for k, body in enumerate(bodies):
        if not body.vehicle:
            continue
        sign = 1.0 if k == 1 else -1.0  # the impulse acts on the second body, minus on the first
        heading = body.pre_pose[2]
        dvx, dvy = body.post[0] - body.pre[0], body.post[1] - body.pre[1]
        out["delta_v_vector"][body.id] = list(to_vehicle_axes(dvx, dvy, heading))
        pdof = pdof_deg(sign * total[0], sign * total[1], heading)
        out["pdof_deg"][body.id] = None if math.isnan(pdof) else pdof
        out["clock"][body.id] = None if math.isnan(pdof) else clock_direction(pdof)
        out["ees"][body.id] = energy_equivalent_speed(energy[k], body.mass)
        if instantaneous or not steps or not t_end > t_start:
            out["peak_acceleration_g"][body.id] = out["mean_acceleration_g"][body.id] = out["pulse"][body.id] = None
            continue
        out["peak_acceleration_g"][body.id] = max((math.hypot(*s.impulse) / (body.mass * s.dt) for s in steps
                                                   if not s.weld), default=0.0) / gravity
        out["mean_acceleration_g"][body.id] = body.delta_v / (t_end - t_start) / gravity
        out["pulse"][body.id] = _pulse(steps, k, sign, body.mass, t_start, t_end, gravity)
    out.update(normal_speeds(steps, t_separation))
    return out


def _pulse(steps: Sequence[StepRecord], k: int, sign: float, mass: float, t_start: float, t_end: float,
           gravity: float) -> list[list[float]]:
    """``[[t, longitudinal_g, lateral_g]]``: the mean acceleration over each of up to PULSE_SAMPLES
    equal stretches of the impact (each step in the stretch holding its midpoint), in the body's axes."""
    n = min(PULSE_SAMPLES, len(steps))
    width = (t_end - t_start) / n
    sums = [[0.0, 0.0] for _ in range(n)]
    for s in steps:
        mid = s.t - 0.5 * s.dt
        m = min(max(int((mid - t_start) / width), 0), n - 1)
        lx, ly = to_vehicle_axes(sign * s.impulse[0], sign * s.impulse[1], s.poses[k][2])
        sums[m][0] += lx
        sums[m][1] += ly
    scale = 1.0 / (mass * width * gravity)
    return [[t_start + (m + 0.5) * width, sx * scale, sy * scale] for m, (sx, sy) in enumerate(sums)]


def normal_speeds(steps: Sequence[StepRecord], t_separation: float = math.nan) -> dict:
    """``closing_speed``, ``separation_speed`` and ``effective_restitution`` of an impact: what it
    did at its impact point.

    ``closing_speed`` is the normal approach speed at the first step's point, along its normal,
    just before its impulse: for the rigid model the instant of its impulse, for the incremental
    model first contact. ``separation_speed`` is the normal separation speed just after the
    impulse of the last step up to the impact's first separation (``t_separation``: the rigid
    model's impulse, which is its first step; the incremental model's last step with contact, the
    end of its unloading, Eq. 10), at that step's own point and along its own normal. Steps after
    the first separation (the rigid model's lasting contact, a second blow, a touch that rejoins
    the record) are not this impact's point any more: the resultant of a lasting contact's
    impulse pairs has no contact point of its own.

    Both are the speeds at the instant the impulse acted, from the velocities the engine applied
    it with, so the rigid model gives exactly ``separation = e closing`` (Newton's hypothesis, at
    any friction) and a plastic incremental impact 0. A separation speed is never negative: a
    record that ends still approaching at its point (a push that ends ``resting``, a cut by
    ``max_duration``) has no separation, 0. ``effective_restitution`` is their ratio (None
    without a closing speed).
    """
    located = [s for s in steps if s.point is not None and s.normal_speed_before is not None]
    if not located:
        return {"closing_speed": None, "separation_speed": None, "effective_restitution": None}
    first = located[0]
    before_separation = [s for s in located if not s.t > t_separation + 1e-12] if math.isfinite(t_separation) else []
    last = before_separation[-1] if before_separation else located[-1]
    closing = float(first.normal_speed_before)  # type: ignore[arg-type]
    separation = max(0.0, -float(last.normal_speed_after))  # type: ignore[arg-type]
    return {"closing_speed": closing, "separation_speed": separation,
            "effective_restitution": separation / closing if closing > 1e-9 else None}
