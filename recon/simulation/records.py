"""What the engine records of each impact step it applies (no pymunk): the record a result's
impact numbers are derived from (:mod:`recon.result.impact_report`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["StepRecord", "Pose", "step_record"]

Pose = tuple[float, float, float]  #: (x [m], y [m], heading [rad])


@dataclass(frozen=True)
class StepRecord:
    """One impact step as the engine applied it."""

    t: float  #: [s] the end of the step
    dt: float  #: [s]
    impulse: tuple[float, float]  #: [N s] on the pair's second body (the first gets minus), global
    point: tuple[float, float] | None  #: [m] impact point, global
    normal: tuple[float, float] | None  #: unit normal from the first body into the second, global
    normal_work: float  #: [J] kinetic energy the normal impulse took from the pair
    crushed: tuple[float, float]  #: [m^2] new crush of the first and second body
    poses: tuple[Pose, Pose]  #: of the first and second body after the step
    instantaneous: bool = False  #: an impulse applied at an instant (the rigid model's rewind)
    #: [m/s] the first body's velocity relative to the second at ``point`` along ``normal``
    #: (positive: approaching) just before and just after the step's impulse, at the instant it acted
    normal_speed_before: float | None = None
    normal_speed_after: float | None = None
    #: (vx [m/s], vy [m/s], yaw rate [rad/s]) of the first and second body just after the step's
    #: impulse (zeros for an obstacle): what a recorder's accelerometer integrates (recon.result.edr)
    velocities: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    #: the weld's impulse of an engaged pair ([[engaged]]): what relative motion the compression left,
    #: taken up at an instant (in the impulse, the ΔV and the pulse; not in the peak acceleration)
    weld: bool = False


def step_record(t: float, dt: float, impulse: tuple[float, float], point: tuple[float, float] | None,
                normal: tuple[float, float] | None, normal_work: float, crushed: tuple[float, float],
                poses: tuple[Pose, Pose], instantaneous: bool, normal_speed_before: float | None,
                normal_speed_after: float | None,
                velocities: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None,
                weld: bool = False) -> StepRecord:
    """``StepRecord(...)`` with every field given, without the frozen dataclass's
    ``object.__setattr__`` per field (the same object; the engine makes one every impact step)."""
    made = object.__new__(StepRecord)
    made.__dict__.update(t=t, dt=dt, impulse=impulse, point=point, normal=normal, normal_work=normal_work,
                         crushed=crushed, poses=poses, instantaneous=instantaneous,
                         normal_speed_before=normal_speed_before, normal_speed_after=normal_speed_after, weld=weld,
                         velocities=velocities)
    return made
