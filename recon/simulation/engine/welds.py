"""The engine's welds between engaged vehicles (``[[engaged]]``): the pymunk glue of
:mod:`recon.simulation.weld`, hooked thinly into :class:`recon.simulation.engine.world.World`.

Life of a weld:

* **pending** until the pair's first impact ends its compression (:meth:`Welds.forms`: the first
  step that adds no crushed area, Eq. 10, or the rigid model's impulse);
* **formed** (:meth:`Welds.form`): the bodies get their common rigid motion at their relative
  pose then (the pivot is that step's impact point, fixed in both bodies); the pair's shapes get
  one pymunk collision group, so that pymunk no longer reports their hulls touching, and the
  near-contact test skips the pair. From then on the pair is neither an active impact, nor a
  separated, resting or latched one: it is welded, and its contact is never resolved again;
* **held** each step (:meth:`Welds.hold`, after pymunk's step; :meth:`Welds.share` again after
  other contacts' impulses on either body): the bodies are put back at their welded poses and
  given the common motion of their momenta, so that each vehicle's tire forces (each on its
  own wheels) and any impact with a third body act on the welded pair as a whole;
* **broken** when the force the weld would have to carry in a step exceeds ``release_force``
  (that step's weld impulse is not applied: the bodies keep their own motion). The pair is then
  an ordinary pair again (a touch is a resting contact or, closing fast, a new impact), and the
  weld never forms again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pymunk

from recon.simulation.weld import WeldFrame, weld_frame, weld_step

__all__ = ["Weld", "Welds"]

#: pymunk collision groups of welded pairs start here (shapes of one non-zero group never collide)
_GROUP_BASE = 1


@dataclass
class Weld:
    """One engaged pair in the engine."""

    pair: tuple[int, int]  #: world indices, in id order
    ids: tuple[str, str]  #: as the scene wrote the pair
    release_force: float | None  #: [N] None: never breaks
    group: int  #: its pymunk collision group while welded
    frame: WeldFrame | None = None
    t_formed: float = math.nan  #: [s]
    t_broken: float = math.nan  #: [s]
    pivot: tuple[float, float] | None = None  #: [m] global, when it formed
    #: [m] the pivot in each body's axes ({id: [x, y]}), fixed while welded
    pivot_body: dict = field(default_factory=dict)
    relative_heading_deg: float = math.nan  #: second body's heading minus the first's, while welded
    peak_force: float = 0.0  #: [N] the largest force it carried (from the step after it formed)
    broken_force: float = math.nan  #: [N] the force that broke it
    impact_t_start: float = math.nan  #: [s] start of the impact at whose compression's end it formed

    @property
    def holding(self) -> bool:
        """Formed and not broken."""
        return self.frame is not None and math.isnan(self.t_broken)

    @property
    def pending(self) -> bool:
        """Not formed yet (a weld forms once)."""
        return math.isnan(self.t_formed)

    def record(self) -> dict:
        """result.json's entry: ``{vehicles, release_force, formed, t_formed, broken, t_broken, ...}``."""
        formed = not self.pending
        return {"vehicles": list(self.ids), "release_force": self.release_force, "formed": formed,
                "t_formed": self.t_formed if formed else None,
                "broken": not math.isnan(self.t_broken),
                "t_broken": None if math.isnan(self.t_broken) else self.t_broken,
                "broken_force": None if math.isnan(self.broken_force) else self.broken_force,
                "peak_force": self.peak_force if formed else None,
                "pivot": None if self.pivot is None else list(self.pivot),
                "pivot_body": self.pivot_body,
                "relative_heading_deg": None if math.isnan(self.relative_heading_deg) else self.relative_heading_deg,
                "impact_t_start": None if math.isnan(self.impact_t_start) else self.impact_t_start}


class Welds:
    """Every engaged pair of a world (empty when the scene has no ``[[engaged]]``)."""

    def __init__(self, world: Any, engagements: tuple = ()) -> None:
        self.world = world
        index = {s.id: k for k, s in enumerate(world.entities)}
        self.welds: dict[tuple[int, int], Weld] = {}
        for n, e in enumerate(engagements):
            i, j = sorted((index[e.vehicles[0]], index[e.vehicles[1]]))
            self.welds[(i, j)] = Weld(pair=(i, j), ids=tuple(e.vehicles), release_force=e.release_force,
                                      group=_GROUP_BASE + n)
        self.holding: list[Weld] = []  #: the welds in force, in pair order

    def __bool__(self) -> bool:
        return bool(self.holding)

    def welded(self, pair: tuple[int, int]) -> bool:
        """Whether this pair is welded now (its contact is not resolved)."""
        weld = self.welds.get(pair)
        return weld is not None and weld.holding

    def members(self) -> set[int]:
        """The world indices of the bodies welded now."""
        return {k for w in self.holding for k in w.pair}

    def partner(self, index: int) -> int | None:
        """The body welded to this one now, or None."""
        for w in self.holding:
            if index in w.pair:
                return w.pair[1] if w.pair[0] == index else w.pair[0]
        return None

    # -- forming -----------------------------------------------------------------------------
    def forms(self, pair: tuple[int, int], result: Any) -> bool:
        """Whether this step of the pair's impact ends its compression and a pending weld forms:
        the step adds no crushed area (Eq. 10: no overlap, or an unloading step without crush) or
        the model finished the impact in it (the rigid impulse)."""
        weld = self.welds.get(pair)
        if weld is None or not weld.pending:
            return False
        return bool(result.finished) or (result.contact and result.crushed_area_a + result.crushed_area_b <= 0.0)

    def form(self, pair: tuple[int, int], point: tuple[float, float] | None, dt: float,
             t_start: float) -> tuple[np.ndarray, float, tuple[float, float]]:
        """Weld the pair now, at its relative pose: the common motion of its momenta.

        ``point`` is the pivot (the impact point of the step that ended the compression; the
        middle of the CGs if it has none). Returns the weld's impulse on the pair's second body
        [N s] (the first gets minus), the kinetic energy it took [J] and the pivot.
        """
        world = self.world
        weld = self.welds[pair]
        bodies = [world.bodies[k] for k in pair]
        masses, inertias, positions, headings, velocities, yaw_rates = _states(bodies)
        weld.frame = weld_frame(masses, inertias, positions, headings)
        before = _energy(masses, inertias, velocities, yaw_rates)
        placed, turned, moving, spin, impulses = weld_step(weld.frame, masses, inertias, positions, headings,
                                                           velocities, yaw_rates)
        _write(bodies, None, None, moving, spin)  # the poses are those the frame was made of
        after = _energy(masses, inertias, moving, spin)
        pivot = tuple(float(c) for c in (point if point is not None else positions.mean(axis=0)))
        weld.pivot = pivot  # type: ignore[assignment]
        weld.t_formed = world.t
        weld.impact_t_start = t_start
        weld.relative_heading_deg = math.degrees(float(headings[1] - headings[0]))
        for k, body in zip(pair, bodies):
            local = body.world_to_local(pivot)
            weld.pivot_body[world.entities[k].id] = [float(local.x), float(local.y)]
            world.shapes[k].filter = pymunk.ShapeFilter(group=weld.group)
        self.holding = sorted((w for w in self.welds.values() if w.holding), key=lambda w: w.pair)
        world.set_partners(self.partners())
        self._wake(weld)
        return impulses[1], max(0.0, before - after), pivot  # type: ignore[return-value]

    def partners(self) -> dict[int, int]:
        """``{index: partner index}`` of the bodies welded now."""
        out = {}
        for w in self.holding:
            out[w.pair[0]], out[w.pair[1]] = w.pair[1], w.pair[0]
        return out

    # -- holding -----------------------------------------------------------------------------
    def hold(self, dt: float, only: set[int] | None = None) -> None:
        """Every weld in force (or those with a body in ``only``): the bodies at their welded poses,
        with the common motion of their momenta; a weld whose force would exceed its
        ``release_force`` breaks instead."""
        broke = False
        for weld in list(self.holding):
            if only is not None and not (set(weld.pair) & only):
                continue
            bodies = [self.world.bodies[k] for k in weld.pair]
            masses, inertias, positions, headings, velocities, yaw_rates = _states(bodies)
            placed, turned, moving, spin, impulses = weld_step(weld.frame, masses, inertias, positions, headings,
                                                               velocities, yaw_rates)
            force = math.hypot(*impulses[1]) / dt
            if weld.release_force is not None and force > weld.release_force:
                self._break(weld, force)
                broke = True
                continue
            weld.peak_force = max(weld.peak_force, force)
            _write(bodies, placed, turned, moving, spin)
            self._wake(weld)
        if broke:
            self.holding = [w for w in self.holding if w.holding]
            self.world.set_partners(self.partners())

    def _break(self, weld: Weld, force: float) -> None:
        weld.t_broken = self.world.t
        weld.broken_force = force
        for k in weld.pair:
            self.world.shapes[k].filter = pymunk.ShapeFilter()

    def _wake(self, weld: Weld) -> None:
        """A welded pair rests together: a member at rest is woken when the pair moves."""
        world = self.world
        if any(world.at_rest[k] for k in weld.pair) and not all(
                world.bodies[k].velocity.length_squared == 0.0 and world.bodies[k].angular_velocity == 0.0
                for k in weld.pair):
            for k in weld.pair:
                if world.at_rest[k]:
                    world.wake(k)

    def records(self) -> list[dict]:
        """result.json's ``engaged``: one entry per ``[[engaged]]`` pair, in the scene's order."""
        return [w.record() for w in sorted(self.welds.values(), key=lambda w: w.group)]


def _states(bodies: list) -> tuple[np.ndarray, ...]:
    masses = np.array([b.mass for b in bodies])
    inertias = np.array([b.moment for b in bodies])
    positions = np.array([tuple(b.position) for b in bodies])
    headings = np.array([b.angle for b in bodies])
    velocities = np.array([tuple(b.velocity) for b in bodies])
    yaw_rates = np.array([b.angular_velocity for b in bodies])
    return masses, inertias, positions, headings, velocities, yaw_rates


def _write(bodies: list, positions: np.ndarray | None, headings: np.ndarray | None, velocities: np.ndarray,
           yaw_rates: np.ndarray) -> None:
    for n, body in enumerate(bodies):
        if positions is not None:
            body.position = tuple(positions[n].tolist())
            body.angle = float(headings[n])  # type: ignore[index]
        body.velocity = tuple(velocities[n].tolist())
        body.angular_velocity = float(yaw_rates[n])


def _energy(masses: np.ndarray, inertias: np.ndarray, velocities: np.ndarray, yaw_rates: np.ndarray) -> float:
    return float(0.5 * (masses * (velocities ** 2).sum(axis=1)).sum() + 0.5 * (inertias * yaw_rates ** 2).sum())
