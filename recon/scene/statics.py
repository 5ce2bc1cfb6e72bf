"""Static axle loads of a vehicle on two or more supports, and of a combination (no pymunk).

A vehicle on two axles is statically determinate: the lever rule. On three or more supports
(a tandem or tridem, a tractor with a semitrailer's kingpin on it) it is not: the loads depend
on the suspensions' stiffnesses. recon takes every support of a body -- each axle, and for a
towed vehicle its kingpin -- as a spring of one and the same stiffness under a rigid body. The
body then settles with deflections linear in x, and so are the support loads: ``F_i = a + b x_i``.
That is the textbook resolution of the statically indeterminate rigid beam on equal springs; the
two equilibrium conditions fix a and b:

    sum F_i = W        (vertical forces)
    sum F_i x_i = M    (moments about the CG; M = sum W_j x_j of the applied loads)

so, with ``S1 = sum x_i``, ``S2 = sum x_i^2`` and ``D = n S2 - S1^2``::

    a = (W S2 - M S1) / D,    b = (n M - S1 W) / D.

For two supports this is the lever rule. Real tandem suspensions share the load between their
axles by design (walking beams, load-sharing leaf springs), close to what equal springs give for
closely spaced axles.

A combination is solved from its last trailer forwards. A towed vehicle whose axles all lie
behind its CG (a semitrailer, a centre-axle trailer) rests on its kingpin as well: its supports
are its axles and its kingpin, and its kingpin load then acts downwards on the vehicle that
tows it, at that vehicle's ``at`` point. A towed vehicle with axles ahead of and behind its CG (a
full trailer on a drawbar) stands on its own axles, and its drawbar carries no weight. Every
body's loads are its own weight at its CG plus the kingpin loads of the vehicles it tows.

The pitch (longitudinal load transfer) of a CG acceleration is spread over the same supports by
the same rule with W = 0 and ``M = -m a_x h`` (:func:`pitch_shares`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from recon.scene.model import VehicleSpec

__all__ = ["support_loads", "pitch_shares", "AxleLoads", "SupportError", "combination_loads", "kingpin_supports"]


def support_loads(xs: Sequence[float], weight: float, moment: float) -> tuple[float, ...]:
    """[N] the loads of supports at ``xs`` [m] (body axes, x forward) under a rigid body carrying
    ``weight`` [N] in all with ``moment`` [N m] about the CG (``sum W_j x_j``), each support a
    spring of the same stiffness: ``F_i = a + b x_i`` (module docstring).

    >>> [round(f, 6) for f in support_loads((1.2, -1.5), 15000.0, 0.0)]  # the lever rule: W b / L, W a / L
    [8333.333333, 6666.666667]
    >>> [round(f, 6) for f in support_loads((2.0, 0.0, -2.0), 30000.0, 0.0)]  # equally spaced, CG at the middle
    [10000.0, 10000.0, 10000.0]
    """
    n = len(xs)
    if n < 2:
        raise ValueError("a body needs at least two supports")
    s1 = sum(xs)
    s2 = sum(x * x for x in xs)
    d = n * s2 - s1 * s1
    if not d > 0.0:
        raise ValueError("the supports must not all be at one x")
    a = (weight * s2 - moment * s1) / d
    b = (n * moment - s1 * weight) / d
    return tuple(a + b * x for x in xs)


def pitch_shares(xs: Sequence[float]) -> tuple[float, ...]:
    """[1/m] each support's load per unit pitch moment: the load change of support i is
    ``M * share_i`` for a moment ``M`` [N m] about the CG (nose down positive, ``-m a_x h``), no net
    force: ``support_loads(xs, 0, 1)``. For two axles a front and b rear of the CG (L = a + b) this
    is ``+1/L`` and ``-1/L``: the two-axle transfer ``m a_x h / L``.
    """
    return support_loads(xs, 0.0, 1.0)


class SupportError(ValueError):
    """A vehicle that cannot stand on its supports: ``vehicle`` its id, ``reason`` why."""

    def __init__(self, vehicle: str, reason: str) -> None:
        super().__init__(f"{vehicle!r}: {reason}")
        self.vehicle = vehicle
        self.reason = reason


@dataclass(frozen=True)
class AxleLoads:
    """The static loads of one vehicle's axles, and what its supports do under pitch and roll."""

    axles: tuple[float, ...]  #: [N] per axle, front to back (each wheel carries half)
    kingpin: float = 0.0  #: [N] what its kingpin puts on the vehicle that tows it
    pitch: tuple[float, ...] = ()  #: [1/m] per axle, its load change per unit pitch moment (:func:`pitch_shares`)
    roll: tuple[float, ...] = ()  #: [-] per axle, its share of the roll moment (its share of the axles' load)


def kingpin_supports(vehicle: VehicleSpec) -> bool:
    """Whether a towed vehicle rests on its kingpin: all its axles at or behind its CG (module docstring)."""
    return vehicle.hitch is not None and vehicle.chassis is not None and \
        all(a.x <= 0.0 for a in vehicle.chassis.axle_list())


def combination_loads(vehicles: Sequence[VehicleSpec], gravity: float) -> dict[str, AxleLoads]:
    """:class:`AxleLoads` of every vehicle with a chassis that gives ``axles``, tows or is towed (a
    lone two-axle vehicle keeps the lever rule of :func:`recon.simulation.vehicle.model.static_wheel_loads`),
    from the last trailer forwards (module docstring). ValueError names a vehicle whose support would pull (a
    negative load: its CG outside its supports) or that cannot stand: :class:`SupportError`."""
    by_id = {v.id: v for v in vehicles}
    towed: dict[str, list[VehicleSpec]] = {}
    for v in vehicles:
        if v.hitch is not None:
            towed.setdefault(v.hitch.to, []).append(v)
    out: dict[str, AxleLoads] = {}

    def solve(v: VehicleSpec) -> AxleLoads:
        if v.id in out:
            return out[v.id]
        weight, moment = v.mass * gravity, 0.0
        for child in towed.get(v.id, ()):
            load = solve(child).kingpin
            weight += load
            moment += load * child.hitch.at[0]  # type: ignore[union-attr]
        if v.chassis is None:
            out[v.id] = AxleLoads(())
            return out[v.id]
        xs = [a.x for a in v.chassis.axle_list()]
        on_kingpin = kingpin_supports(v)
        supports = xs + [v.hitch.kingpin[0]] if on_kingpin else xs  # type: ignore[union-attr]
        try:
            loads = support_loads(supports, weight, moment)
            pitch = pitch_shares(supports)
        except ValueError as exc:
            raise SupportError(v.id, str(exc)) from None
        names = [f"axle {k + 1}" for k in range(len(xs))] + (["the kingpin"] if on_kingpin else [])
        for name, load in zip(names, loads):
            if load < 0.0:
                raise SupportError(v.id, f"{name} would carry {load:.0f} N, a pull: the CG lies outside the "
                                         "vehicle's supports")
        axles = tuple(loads[:len(xs)])
        total = sum(axles)
        if v.chassis.axles:
            roll = tuple(f / total if total > 0.0 else 1.0 / len(xs) for f in axles)
        else:  # the two-axle keys keep their roll_share_front
            roll = (v.chassis.roll_share_front, 1.0 - v.chassis.roll_share_front)
        out[v.id] = AxleLoads(axles=axles, kingpin=loads[-1] if on_kingpin else 0.0, pitch=tuple(pitch[:len(xs)]),
                              roll=roll)
        return out[v.id]

    for v in vehicles:
        if v.hitch is not None or v.id in towed or (v.chassis is not None and v.chassis.axles):
            solve(v)
    return {vid: loads for vid, loads in out.items() if by_id[vid].chassis is not None}
