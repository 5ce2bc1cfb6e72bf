"""The deterministic loop around the engine: a scene's run from the plan's start (or t = 0) to rest
or ``duration``, returned as its raw records (:class:`Run`).

What a case quotes is derived from these records one layer up (:func:`recon.result.run.simulate`):
the loop only integrates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from recon.errors import ReconError, SceneError, SimulationError
from recon.impact import get_impact_model
from recon.scene.model import Scene
from recon.simulation import feasibility
from recon.simulation.engine.world import World
from recon.simulation.pre_impact import Plan, plan_pre_impact
from recon.tires import get_tire_model

__all__ = ["Run", "integrate", "tire_models_of", "vehicle_index"]


@dataclass
class Run:
    """The raw records of one run: the world as the loop left it (every impact ended, the bodies
    settled) and what the loop sampled on the way."""

    scene: Scene
    world: World  #: the engine at the end: entities, outlines, finished impacts, rest, wheel histories
    model: Any  #: the impact model that ran
    tires: dict[str, Any]  #: the tire model of each vehicle with a chassis
    plan: Plan | None  #: the motion before first contact (None for the impact phase alone)
    rows: dict[int, list]  #: per vehicle index, the trajectory rows ``[t, x, y, heading_deg, vx, vy, yaw_rate_deg_s]``
    history: dict[int, list]  #: per vehicle index, ``(t, outline)`` at each sample where a cut changed it
    steps: int  #: engine steps taken
    dt_impact: float  #: [s]
    dt: float  #: [s] the step outside impacts
    duration: float  #: [s] the longest simulated time
    interval: float  #: [s] the output interval
    stop_after_impact: bool


def integrate(scene: Scene, *, impact_model: str | Any | None = None, dt_impact: float | None = None,
              duration: float | None = None, tire_model: str | Any | None = None, dt: float | None = None,
              stop_after_impact: bool = False) -> Run:
    """Integrate a scene: approach, impacts and the motion after them, in one loop; its raw records.

    The arguments are those of :func:`recon.result.run.simulate` (which derives the result from
    these records), and so are the errors: ValueError for a step that is not a positive number,
    SceneError for what the scene asks that cannot run, ReconError for a bad override,
    SimulationError for a state that is not finite.
    """
    settings = scene.impact
    dt_i = float(dt_impact if dt_impact is not None else settings.dt)
    if not (dt_i > 0.0 and math.isfinite(dt_i)):
        raise ValueError(f"dt_impact must be a positive number of seconds, got {dt_i!r}")
    dt_free = float(dt if dt is not None else scene.simulation.dt)
    if not (dt_free > 0.0 and math.isfinite(dt_free)):
        raise ValueError(f"dt must be a positive number of seconds, got {dt_free!r}")
    t_max = float(duration if duration is not None else scene.simulation.duration)
    # refuse up front what cannot run as asked: too much work, or obstacles a body could pass through
    feasibility.check(scene, dt_impact=dt_i, dt=dt_free, duration=t_max)
    model = _impact_model(scene, impact_model)
    tires = tire_models_of(scene, tire_model)
    sim = scene.simulation
    interval = sim.output_interval
    rest_w = math.radians(sim.rest_yaw_rate_deg_s)
    # the motion before first contact (t = 0), computed backwards from it; the impact phase alone needs none
    plan = None if stop_after_impact else plan_pre_impact(scene, tires, dt=dt_free, interval=interval)
    starting = plan.scene_vehicles(scene) if plan is not None else scene.vehicles
    world = World(list(starting), model, settings.max_duration, scene.road, tires, scene.obstacles,
                  t0=plan.t_start if plan is not None else 0.0, engaged=tuple(getattr(scene, "engaged", ())))

    rows: dict[int, list] = {k: [_row(world.t, world.state(k))] for k in world.vehicle_indices}
    world.couplings.sample(world.t)  # the couplings' articulation and force at the same samples
    # the outline at each trajectory sample where a cut has changed it: one entry per sample at
    # most, whatever the number of impact steps between samples
    history: dict[int, list] = {k: [(world.t, world.outlines[k])] for k in world.vehicle_indices}
    next_out = interval
    steps = 0
    world.update_rest(sim.rest_speed, rest_w)
    if plan is not None:
        steps += _run_pre_impact(world, plan, scene, rows, sim.rest_speed, rest_w)
    horizon = max(dt_free, dt_i)  #: a contact this near in time takes the fine step
    near = world.near_contact(horizon)
    while world.t < t_max - 1e-12:
        impact_mode = bool(world.active) or bool(world.resting) or near
        step = dt_i if impact_mode else dt_free
        if not impact_mode and world.t + step > next_out + 1e-12:
            step = max(next_out - world.t, 1e-9)  # land on the output grid
        step = min(step, t_max - world.t)
        events_before = world.events
        world.step(step)
        steps += 1
        near = world.after_step(sim.rest_speed, rest_w, horizon)  # rest latched; near: for the next step
        if near is None:
            _check_finite(world)  # (raises)
        event = world.events != events_before
        if world.t >= next_out - 1e-9 or event:
            for k in rows:
                rows[k].append(_row(world.t, world.state(k)))
                _sample_outline(history[k], world.t, world.outlines[k])
            world.couplings.sample(world.t)
            while next_out <= world.t + 1e-9:
                next_out += interval
        if stop_after_impact and world.finished and not world.active and not world.separated:
            break
        if sim.stop_at_rest and world.all_at_rest() and world.t > 0.0:
            break
    last = next(iter(rows.values()))[-1][0] if rows else world.t
    for k in rows:
        if rows[k][-1][0] != world.t:
            rows[k].append(_row(world.t, world.state(k)))
        _sample_outline(history[k], world.t, world.outlines[k])
    if last != world.t:
        world.couplings.sample(world.t)
    world.settle(everything=True)
    for impact in list(world.active.values()):  # still in contact at the end of the run
        world._end(tuple(sorted((vehicle_index(world, impact.pair[0]), vehicle_index(world, impact.pair[1])))),
                   impact, "duration", latch=False)

    return Run(scene=scene, world=world, model=model, tires=tires, plan=plan, rows=rows, history=history,
               steps=steps, dt_impact=dt_i, dt=dt_free, duration=t_max, interval=interval,
               stop_after_impact=stop_after_impact)


def _run_pre_impact(world: World, plan: Plan, scene: Scene, rows: dict[int, list], rest_speed: float,
                    rest_yaw_rate: float) -> int:
    """Step the world from the plan's start to first contact (t = 0) over the plan's step times.

    Each vehicle's tires act from its reaction point on (before it, and for a vehicle without a
    pre-impact phase, it moves at constant velocity), so every vehicle with a phase moves as its
    lone runs did and reaches the contact state. Nothing may touch before t = 0: SceneError.
    Returns the number of steps.
    """
    ids = {world.entities[k].id: k for k in world.vehicle_indices}
    for t_next in plan.times[1:]:
        for vid, k in ids.items():
            if world.drives[k] is not None:
                world.drives[k].enabled = world.t >= plan.tires_from[vid] - 1e-12
        world.step(t_next - world.t)
        world.t = t_next  # exactly on the plan's times, as the lone runs of the shooting
        if world.after_step(rest_speed, rest_yaw_rate) is None:  # finite, and the vehicles come to rest latched
            _check_finite(world)  # (raises)
        touched = sorted({*world.active, *world.resting, *world.separated}) or \
            [tuple(sorted(vehicle_index(world, vid) for vid in i.pair)) for i in world.finished]
        if touched:
            a, b = (world.entities[k].id for k in touched[0])
            first = next((i for i, v in enumerate(scene.vehicles) if v.id in (a, b) and v.pre_impact is not None),
                         next(i for i, v in enumerate(scene.vehicles) if v.pre_impact is not None))
            raise SceneError(scene.path, f"vehicles[{first}].pre_impact",
                             f"{a!r} and {b!r} touch at t = {world.t:.3f} s, before first contact (t = 0): their "
                             f"motion before it crosses earlier (check the speeds, steering and durations)")
        if t_next in plan.samples:
            for k in rows:
                rows[k].append(_row(world.t, world.state(k)))
    for k in ids.values():
        if world.drives[k] is not None:
            world.drives[k].enabled = True
    return len(plan.times) - 1


def _impact_model(scene: Scene, impact_model: str | Any | None) -> Any:
    if impact_model is None:
        try:
            return get_impact_model(scene.impact.model, scene.impact)
        except ValueError as exc:
            raise SceneError(scene.path, "impact.model", str(exc)) from None
    try:
        return get_impact_model(impact_model, scene.impact)
    except ValueError as exc:
        raise ReconError(f"--impact-model: {exc}") from None


def tire_models_of(scene: Scene, override: str | Any | None = None) -> dict[str, Any]:
    """One tire model object per vehicle that has a chassis."""
    out = {}
    for k, v in enumerate(scene.vehicles):
        if v.chassis is None:
            continue
        params = dict(v.chassis.tire_params)
        if override is None:
            try:
                out[v.id] = get_tire_model(v.chassis.tire_model, params)
            except ValueError as exc:
                raise SceneError(scene.path, f"vehicles[{k}].tire_model", str(exc)) from None
        elif isinstance(override, str):
            try:
                out[v.id] = get_tire_model(override, params if override == v.chassis.tire_model else {})
            except ValueError as exc:
                raise ReconError(f"--tire-model: {exc}") from None
        else:
            out[v.id] = get_tire_model(override)
    return out


def vehicle_index(world: World, vehicle_id: str) -> int:
    """The world's index of a body by its id."""
    return next(k for k, s in enumerate(world.specs) if s.id == vehicle_id)


def _check_finite(world: World) -> None:
    """SimulationError, never a NaN result: every vehicle's state is a finite number."""
    if world.finite():
        return
    for k in world.vehicle_indices:
        state = world.state(k)
        if not all(math.isfinite(v) for v in state):
            raise SimulationError(f"the state of {world.entities[k].id!r} is not finite at t = {world.t:.6g} s "
                                  f"({', '.join(f'{v:.6g}' for v in state)}): the scene's numbers are out of range")


def _sample_outline(history: list, t: float, outline: np.ndarray) -> None:
    """Add ``(t, outline)`` to a vehicle's outline history if a cut has changed it since the last entry."""
    last = history[-1][1]
    if outline is not last and (outline.shape != last.shape or not np.array_equal(outline, last)):
        history.append((t, outline))


def _row(t: float, state: tuple) -> list:
    x, y, angle, vx, vy, w = state
    return [t, x, y, math.degrees(angle), vx, vy, math.degrees(w)]
