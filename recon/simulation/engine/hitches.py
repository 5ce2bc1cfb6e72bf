"""pymunk glue for the couplings of combinations (a tractor and its semitrailer, a car and its
trailer, chains of them): the joints, their answer to impacts, their forces and their release.

Each coupling (``hitch = {...}`` of a towed vehicle) is two pymunk constraints between the towing
body and the towed one: a ``PivotJoint`` that pins the towed vehicle's kingpin to the tower's
coupling point, and a ``RotaryLimitJoint`` that is the articulation stop (``+-articulation_limit_deg``).
pymunk solves them inside its step, with the tire forces. Their ``error_bias`` is 0: all of a
joint's drift is corrected in the next step (pymunk's default corrects about 10 % per 1/60 s; at the
1 ms impact step that leaves the pin a few millimetres open for a while, and at every step the
joint's two halves then take its impulse at two different points: a torque out of nothing). The
bodies of one combination never collide with each other (one pymunk ShapeFilter group): a
semitrailer's front lies over its tractor, and they meet only at the pin and the stop.

An impact's impulses are applied after pymunk's step, so a coupling answers them at once, in the
same step (:func:`recon.simulation.vehicle.coupling.pin_impulse` and ``stop_impulse``): see that
module for why, and for the momentum they keep. And while an impact of one of a combination's
bodies lasts (the impact model owns the bodies, the paper's assumption), its couplings leave
pymunk's space and that answer holds them alone, step by step: an impulse at one point on both
bodies conserves their angular momentum exactly, where pymunk's joint takes its impulse at its two
anchors, which every step's rotation leaves a fraction of a micrometre apart (a spin of 0.8 rad/s
through a 0.1 s impact then changes the angular momentum by some 1e-8 of itself). Between impacts
pymunk's joints hold them, with the tire forces.

The coupling force is measured from what each body's momentum did in the step: for a towed body,
``J = m dv - F dt`` (``F`` the road's forces on it that step) plus the impulses it passed on to the
vehicles it tows, and the impulses of the answer to an impact; ``J / dt`` is the force of the
tower on the towed vehicle at the pin, and ``-J / dt`` that of the towed vehicle on the tower
(equal and opposite by construction of the joint: a test checks the two bodies' momenta). It is
reported in the towing vehicle's axes (x forward: a positive x pulls the towed vehicle forward).

``release_force``: the pin's ``max_force``, so it never pulls harder; in the first step whose
force reaches it the coupling breaks (both joints leave the space) and the time is recorded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pymunk

from recon.scene.model import Hitch
from recon.simulation.vehicle.coupling import articulation, pin_impulse, stop_impulse

__all__ = ["Coupling", "Couplings", "ERROR_BIAS", "STOP_MAX_BIAS", "CORRECTION_ITERATIONS"]

#: pymunk's error_bias of the joints: the fraction of a joint's drift left after one second (0: none)
ERROR_BIAS = 0.0
#: [rad/s] the stop's max_bias: the most articulation rate its correction of an overshoot may give.
#: The stop acts only once the articulation is past it, so it overshoots by up to the articulation
#: rate times a step; corrected in one step, 0.3 deg at 5 ms would throw the trailer back at 1 rad/s
#: (a bounce of tens of degrees that no structural stop gives). At this rate an overshoot of 0.5 deg
#: is taken back in about 0.4 s, and the stop still lets the articulation open no further.
STOP_MAX_BIAS = 0.02
#: rounds of the pin and the stop answering an impact (each round exact for itself)
CORRECTION_ITERATIONS = 8


@dataclass
class Coupling:
    """One coupling while the run lasts, and what it recorded."""

    tower: int  #: the towing body's index in the world
    towed: int  #: the towed body's index
    hitch: Hitch
    pivot: pymunk.PivotJoint
    stop: pymunk.RotaryLimitJoint | None
    tower_id: str = ""
    towed_id: str = ""
    broken: bool = False
    t_break: float = math.nan
    in_space: bool = True  #: its joints are in pymunk's space (False while an impact holds it: ``manual``)
    #: [N s] global: the impulse of the tower on the towed body in the current step
    impulse: tuple[float, float] = (0.0, 0.0)
    force: tuple[float, float] = (0.0, 0.0)  #: [N] the last step's force, the tower's axes
    #: per output sample: [t, articulation_deg, force_x, force_y]
    samples: list = field(default_factory=list)
    peak_articulation: tuple[float, float] = (0.0, 0.0)  #: (|deg|, t) the largest articulation
    peak_force: tuple[float, float] = (0.0, 0.0)  #: (N, t) the largest force

    @property
    def joints(self) -> tuple:
        return (self.pivot,) + ((self.stop,) if self.stop is not None else ())


class Couplings:
    """Every coupling of a world: built from the specs' hitches, stepped by :class:`World`.

    Parameters
    ----------
    space : pymunk.Space
    bodies : list of pymunk.Body
        By world index (obstacles' entries are the static body).
    specs : list
        The world's entities by index (VehicleSpec, Obstacle).
    """

    def __init__(self, space: pymunk.Space, bodies: list, specs: list) -> None:
        self.space = space
        self.bodies = bodies
        index = {s.id: k for k, s in enumerate(specs)}
        self.couplings: list[Coupling] = []
        for k, spec in enumerate(specs):
            hitch = getattr(spec, "hitch", None)
            if hitch is None:
                continue
            a, b = bodies[index[hitch.to]], bodies[k]
            pivot = pymunk.PivotJoint(a, b, tuple(hitch.at), tuple(hitch.kingpin))
            limit = math.radians(hitch.articulation_limit_deg)
            stop = pymunk.RotaryLimitJoint(a, b, -limit, limit) if hitch.articulation_limit_deg < 180.0 else None
            for joint in (pivot, stop):
                if joint is None:
                    continue
                joint.error_bias = ERROR_BIAS
                joint.collide_bodies = False
            if stop is not None:
                stop.max_bias = STOP_MAX_BIAS
            if hitch.release_force is not None:
                pivot.max_force = hitch.release_force
            self.couplings.append(Coupling(tower=index[hitch.to], towed=k, hitch=hitch, pivot=pivot, stop=stop,
                                           tower_id=hitch.to, towed_id=spec.id))
        for c in self.couplings:
            space.add(*c.joints)
        # leaves first: a towed body passes on to its tower what its own towed vehicles pulled
        self._order = sorted(self.couplings, key=lambda c: -self._depth(c, index, specs))
        self._towing = {c.towed: [d for d in self.couplings if d.tower == c.towed] for c in self.couplings}
        #: body index -> every body index of its combination
        self._combination: dict[int, set[int]] = {}
        for c in self.couplings:
            group = self._combination.get(c.tower, {c.tower}) | self._combination.get(c.towed, {c.towed})
            for k in group:
                self._combination[k] = group
        self._before: dict[int, tuple[float, float, float, float]] = {}

    @staticmethod
    def _depth(c: Coupling, index: dict, specs: list) -> int:
        depth, spec = 0, specs[c.towed]
        while getattr(spec, "hitch", None) is not None:
            depth += 1
            spec = specs[index[spec.hitch.to]]
        return depth

    def members(self) -> set[int]:
        """Every body index in a combination."""
        return {k for c in self.couplings for k in (c.tower, c.towed)}

    # -- one step ------------------------------------------------------------------------------
    def hold(self, impacted: set[int]) -> None:
        """Before a step: the couplings of combinations a body of which is in an impact (``impacted``,
        body indices) leave pymunk's space, the others are in it (module docstring)."""
        for c in self.couplings:
            if c.broken:
                continue
            manual = bool(impacted & self._combination[c.tower])
            if manual and c.in_space:
                self.space.remove(*c.joints)
            elif not manual and not c.in_space:
                self.space.add(*c.joints)
            c.in_space = not manual

    def manual(self) -> set[int]:
        """The bodies whose couplings are out of pymunk's space this step."""
        return {k for c in self.couplings if not c.broken and not c.in_space for k in (c.tower, c.towed)}

    def before_step(self) -> None:
        """Keep each combination body's velocity and the force on it for the step about to run (the
        compiled tire phase's is on the body already; a Python-seam drive's comes in the step)."""
        self._before = {}
        for c in self.couplings:
            if c.broken:
                continue
            for k in (c.tower, c.towed):
                body = self.bodies[k]
                self._before[k] = (body.velocity.x, body.velocity.y, body.force.x, body.force.y)

    def after_step(self, dt: float, seam_force) -> None:  # type: ignore[no-untyped-def]
        """The coupling impulses of pymunk's step, from the bodies' momenta (module docstring);
        ``seam_force(k)``: the force a Python-seam drive applied to body k in the step (0, 0 if none)."""
        for c in self._order:
            if c.broken:
                c.impulse = (0.0, 0.0)
                continue
            body = self.bodies[c.towed]
            vx, vy, fx, fy = self._before[c.towed]
            sx, sy = seam_force(c.towed)
            jx = body.mass * (body.velocity.x - vx) - (fx + sx) * dt
            jy = body.mass * (body.velocity.y - vy) - (fy + sy) * dt
            for d in self._towing[c.towed]:  # what it passed on to the vehicles it tows
                jx += d.impulse[0]
                jy += d.impulse[1]
            c.impulse = (jx, jy)

    def answer_impacts(self, struck: set[int], dt: float) -> None:
        """The couplings of the bodies an impact changed in this step answer at once (module
        docstring): rounds of the pin's and the stop's impulses; each is added to its coupling's."""
        chosen = [c for c in self.couplings if not c.broken and (c.tower in struck or c.towed in struck)]
        if not chosen:
            return
        # an impact on one body of a chain moves every coupling of that chain
        combination = {k for c in chosen for k in (c.tower, c.towed)}
        grown = True
        while grown:
            grown = False
            for c in self.couplings:
                if not c.broken and c not in chosen and (c.tower in combination or c.towed in combination):
                    chosen.append(c)
                    combination.update((c.tower, c.towed))
                    grown = True
        for _ in range(CORRECTION_ITERATIONS):
            for c in chosen:
                a, b = self.bodies[c.tower], self.bodies[c.towed]
                at = tuple(a.local_to_world(c.hitch.at))
                kingpin = tuple(b.local_to_world(c.hitch.kingpin))
                point = (0.5 * (at[0] + kingpin[0]), 0.5 * (at[1] + kingpin[1]))
                jx, jy = pin_impulse(_state(a), _state(b), at, kingpin, point, dt)
                if c.hitch.release_force is not None:  # the pin pulls no harder than its release
                    room = c.hitch.release_force * dt
                    total = math.hypot(jx + c.impulse[0], jy + c.impulse[1])
                    if total > room:
                        tx, ty = (jx + c.impulse[0]) * room / total, (jy + c.impulse[1]) * room / total
                        jx, jy = tx - c.impulse[0], ty - c.impulse[1]
                b.apply_impulse_at_world_point((jx, jy), point)
                a.apply_impulse_at_world_point((-jx, -jy), point)
                c.impulse = (c.impulse[0] + jx, c.impulse[1] + jy)
                if c.stop is not None:
                    limit = math.radians(c.hitch.articulation_limit_deg)
                    torque = stop_impulse(_state(a), _state(b), articulation(a.angle, b.angle), limit)
                    if torque:
                        b.angular_velocity += torque / b.moment
                        a.angular_velocity -= torque / a.moment

    def finish_step(self, t: float, dt: float) -> None:
        """The step's forces (the tower's axes), the peaks, and the couplings that break."""
        for c in self.couplings:
            if c.broken:
                c.force = (0.0, 0.0)
                continue
            a, b = self.bodies[c.tower], self.bodies[c.towed]
            jx, jy = c.impulse
            cos, sin = math.cos(a.angle), math.sin(a.angle)
            c.force = ((cos * jx + sin * jy) / dt, (-sin * jx + cos * jy) / dt)
            size = math.hypot(*c.force)
            if size > c.peak_force[0]:
                c.peak_force = (size, t)
            angle = abs(math.degrees(articulation(a.angle, b.angle)))
            if angle > c.peak_articulation[0]:
                c.peak_articulation = (angle, t)
            release = c.hitch.release_force
            if release is not None and size >= release * (1.0 - 1e-9):
                c.broken = True
                c.t_break = t
                if c.in_space:
                    self.space.remove(*c.joints)

    def sample(self, t: float) -> None:
        """An output sample of every coupling: ``[t, articulation_deg, force_x, force_y]``."""
        for c in self.couplings:
            a, b = self.bodies[c.tower], self.bodies[c.towed]
            c.samples.append([t, math.degrees(articulation(a.angle, b.angle)), c.force[0], c.force[1]])


def _state(body: pymunk.Body) -> tuple[float, float, float, float, float, float, float]:
    x, y = body.position
    vx, vy = body.velocity
    return (body.mass, body.moment, x, y, vx, vy, body.angular_velocity)
