"""Engaged vehicles (``[[engaged]]``, issue 22): a weld that makes two bodies move as one, solved
exactly in the engine's step. Pure functions: arrays in, arrays out (no pymunk).

A weld is a pivot at the impact point plus a fixed relative angle (pymunk's PivotJoint with a
GearJoint): together they remove every relative degree of freedom, so the welded bodies are one
rigid body. Rather than let an iterative joint solver with a position bias chase that state
(pymunk's ``error_bias`` drift, and a reaction one step late to impulses applied after its
step), the weld is solved in closed form each step, as the perfectly plastic impulse that gives
the bodies the common rigid motion of their momenta:

* the common CG ``R = sum m_i r_i / M`` and velocity ``V = sum m_i v_i / M`` (linear momentum);
* the angular momentum about R, ``L_R = sum [m_i (r_i - R) x (v_i - V) + I_i w_i]``, and the
  combined yaw inertia ``I_R = sum [I_i + m_i |d_i|^2]`` (Steiner), with ``d_i`` each CG's fixed
  offset from R in the weld's frame: the common yaw rate is ``w = L_R / I_R``;
* each body then moves with the rigid motion: ``v_i = V + w x (r_i - R)``, ``w_i = w``.

Linear momentum is kept exactly, and so is the angular momentum about any point (it is
``R x P + L_R``, and neither changes). The impulse on body i is ``m_i (v_i' - v_i)``; the two
bodies' impulses are equal and opposite, and their size over the step is the force the weld
carries (what ``release_force`` is compared with).

The engine advances each body's position with its own velocity (pymunk's step), which for a
turning pair moves each CG along a chord, not the arc: :func:`weld_step` first puts the bodies
back at their welded poses about the common CG (which the step moved exactly by ``V dt``) at the
first body's new heading, and then gives them the common motion of the momenta they had. The
pose correction is no impulse: with R fixed and the offsets rigid it changes neither momentum.

The weld forms at the end of the pair's first impact's compression: the first step that adds no
crushed area (the paper's Eq. 10, the end of the crush growth), or the rigid model's impulse.
No crush is added by it; its impulse takes up what relative motion was left (and any rebound an
unloading or a restitution would give: an engaged pair does not rebound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["WeldFrame", "weld_frame", "common_motion", "weld_step", "common_cg"]


@dataclass(frozen=True)
class WeldFrame:
    """The fixed geometry of a weld: where each body sits in the welded body."""

    offsets: np.ndarray  #: (n, 2) [m] each CG from the common CG, in the frame of body 0's heading
    headings: np.ndarray  #: (n,) [rad] each body's heading minus body 0's
    inertia: float  #: [kg m^2] the welded body's yaw inertia about the common CG (Steiner)
    mass: float  #: [kg] total


def common_cg(masses: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """[m] The mass-weighted mean of the CGs: the common CG."""
    m = np.asarray(masses, dtype=float)
    return (m[:, None] * np.asarray(positions, dtype=float)).sum(axis=0) / m.sum()


def _rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def weld_frame(masses: np.ndarray, inertias: np.ndarray, positions: np.ndarray, headings: np.ndarray) -> WeldFrame:
    """The weld of bodies at these poses: their offsets from the common CG in the frame of the
    first body's heading, their relative headings, and the combined inertia about the common CG."""
    m = np.asarray(masses, dtype=float)
    r = np.asarray(positions, dtype=float)
    h = np.asarray(headings, dtype=float)
    centre = common_cg(m, r)
    offsets = (r - centre) @ _rotation(float(h[0]))  # rows: R(-theta) (r - R)
    inertia = float(np.asarray(inertias, dtype=float).sum() + (m * (offsets ** 2).sum(axis=1)).sum())
    return WeldFrame(offsets=offsets, headings=h - h[0], inertia=inertia, mass=float(m.sum()))


def common_motion(masses: np.ndarray, inertias: np.ndarray, positions: np.ndarray, velocities: np.ndarray,
                  yaw_rates: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """``(R, V, L_R)``: the common CG [m], its velocity [m/s] (total momentum over total mass) and
    the angular momentum about it [kg m^2/s] of bodies at these states."""
    m = np.asarray(masses, dtype=float)
    r = np.asarray(positions, dtype=float)
    v = np.asarray(velocities, dtype=float)
    centre = common_cg(m, r)
    velocity = (m[:, None] * v).sum(axis=0) / m.sum()
    d, u = r - centre, v - velocity
    spin = float((m * (d[:, 0] * u[:, 1] - d[:, 1] * u[:, 0])).sum() + (np.asarray(inertias) * yaw_rates).sum())
    return centre, velocity, spin


def weld_step(frame: WeldFrame, masses: np.ndarray, inertias: np.ndarray, positions: np.ndarray,
              headings: np.ndarray, velocities: np.ndarray, yaw_rates: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The welded bodies' poses and velocities from their states after a step of free motion.

    Returns ``(positions, headings, velocities, yaw_rates, impulses)``: the bodies at their welded
    poses about the common CG (at body 0's heading), moving with the common rigid motion of their
    momenta (see the module doc), and the weld's linear impulse on each body ``m_i (v_i' - v_i)``
    [N s] (they sum to zero). The common CG, the linear momentum and the angular momentum about
    any point are those of the input.
    """
    m = np.asarray(masses, dtype=float)
    centre, velocity, spin = common_motion(m, inertias, positions, velocities, yaw_rates)
    theta = float(headings[0])
    placed = centre + frame.offsets @ _rotation(theta).T
    yaw_rate = spin / frame.inertia
    d = placed - centre
    moving = velocity + yaw_rate * np.column_stack((-d[:, 1], d[:, 0]))
    impulses = m[:, None] * (moving - np.asarray(velocities, dtype=float))
    return placed, theta + frame.headings, moving, np.full(len(m), yaw_rate), impulses
