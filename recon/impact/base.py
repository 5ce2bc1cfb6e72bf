"""The impact-model seam: what the engine hands a model each step and what it gets back.

An impact model is any object with a ``name`` and two methods (see :class:`ImpactModel`);
it never sees pymunk. The engine calls ``start`` when two outlines first overlap, then
``step`` once per impact time step until the step reports ``finished``; it applies the
returned impulse (``+impulse`` on ``b``, ``-impulse`` on ``a``, both at ``point``) and installs
the returned outlines.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["Participant", "ImpactStep", "ImpactModel"]


@dataclass(frozen=True)
class Participant:
    """One body in an impact, as it is at the end of the engine's position update."""

    id: str
    mass: float  #: [kg]; inf for a fixed obstacle
    yaw_inertia: float  #: [kg m^2]; inf for a fixed obstacle
    stiffness: float  #: [N/m^2] k of Eq. (6); inf for a rigid body
    position: np.ndarray  #: [m] CG, global frame
    angle: float  #: [rad] heading, CCW from +x
    velocity: np.ndarray  #: [m/s] CG velocity, global frame
    yaw_rate: float  #: [rad/s] CCW positive
    outline: np.ndarray  #: [m] current (deformed) outline, body axes, CCW, unclosed

    @property
    def pose(self) -> tuple[np.ndarray, float]:
        """``(position, angle)``."""
        return self.position, self.angle


@dataclass(frozen=True)
class ImpactStep:
    """What one step of an impact model returns."""

    contact: bool  #: the outlines overlapped in this step
    finished: bool  #: the impact is over (Eq. 10 for the incremental model)
    impulse: np.ndarray  #: [N s] on ``b`` (``a`` gets minus), global frame
    point: np.ndarray | None = None  #: [m] impact point, global frame
    plane_angle: float | None = None  #: [rad] impact plane alpha_c, CCW from +x
    normal_force: float = 0.0  #: [N] F_n in force this step
    crushed_area_a: float = 0.0  #: [m^2] new crush of ``a`` this step
    crushed_area_b: float = 0.0  #: [m^2] new crush of ``b`` this step
    outline_a: np.ndarray | None = None  #: new outline of ``a`` (body axes), None = unchanged
    outline_b: np.ndarray | None = None  #: new outline of ``b`` (body axes), None = unchanged
    approach_speed: float = float("nan")  #: [m/s] normal closing speed at the impact point before the step
    interfaces: tuple = ()  #: [m] the folded interface line of each overlap polygon this step, global frame
    compressing: bool = True  #: the full crush force acted (the bodies still approach); False once they do not
    rewind: float = 0.0  #: [s] the impulse acts this long before the step's end (the engine moves the bodies back, applies it, and forward again)


@runtime_checkable
class ImpactModel(Protocol):
    """The seam. ``start`` returns the model's own per-impact state; ``step`` advances it."""

    name: str

    def start(self, a: Participant, b: Participant) -> Any:
        """Begin an impact between ``a`` and ``b``; return per-impact state."""
        ...

    def step(self, state: Any, a: Participant, b: Participant, dt: float) -> ImpactStep:
        """One impact time step of length ``dt`` [s]."""
        ...
