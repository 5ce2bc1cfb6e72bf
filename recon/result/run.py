"""``simulate(scene) -> Result``: the simulation's loop run, and what a case quotes derived from its
records (each impact's report numbers, the residual crush after the spring-back, the run's
warnings, where each vehicle input came from).

The result layer imports the simulation (:mod:`recon.simulation.loop`), never the reverse.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
import shapely

from recon.result.edr import recorder_record
from recon.result.impact_report import Body, impact_report
from recon.result.record import HITCH_COLUMNS, ImpactResult, Result, VehicleResult
from recon.result.residual_crush import rebounds
from recon.result.run_warnings import run_warnings
from recon.scene.model import Scene
from recon.scene.provenance import vehicle_inputs
from recon.simulation.engine import PYMUNK_VERSION
from recon.simulation.engine.world import ActiveImpact, World, frame_dict
from recon.simulation.loop import Run, integrate, vehicle_index
from recon.simulation.pre_impact import pre_impact_record
from recon.version import __version__

__all__ = ["simulate"]


def simulate(
    scene: Scene,
    *,
    impact_model: str | Any | None = None,
    dt_impact: float | None = None,
    duration: float | None = None,
    tire_model: str | Any | None = None,
    dt: float | None = None,
    stop_after_impact: bool = False,
) -> Result:
    """Run a scene: approach, impacts and the motion after them, in one loop.

    Parameters
    ----------
    scene : Scene
        From :func:`recon.load_scene` or built in code.
    impact_model : str or ImpactModel, optional
        A registered name (``"incremental"``, ``"rigid"``) or a model object; default: the
        scene's ``[impact] model``.
    dt_impact : float, optional
        [s] impact time step; default: the scene's ``[impact] dt``. It is also the step while
        two vehicles are about to touch.
    duration : float, optional
        [s] longest simulated time; default: the scene's ``[simulation] duration``.
    tire_model : str or TireModel, optional
        Replaces every vehicle's ``tire_model`` (a registered name, built with the vehicle's
        ``tire_params``, or a model object).
    dt : float, optional
        [s] time step outside impacts; default: the scene's ``[simulation] dt``.
    stop_after_impact : bool
        Stop once every impact that started has ended (the impact phase alone).
    """
    run = integrate(scene, impact_model=impact_model, dt_impact=dt_impact, duration=duration, tire_model=tire_model,
                    dt=dt, stop_after_impact=stop_after_impact)
    return result_of(run)


def result_of(run: Run) -> Result:
    """The :class:`Result` of a run's records: its trajectories and impacts as the loop recorded
    them, with the numbers derived from them (see the module doc)."""
    scene, world, plan, rows = run.scene, run.world, run.plan, run.rows
    history = {k: list(h) for k, h in run.history.items()}  # (the records stay as the loop left them)
    outlines = list(world.outlines)
    settings = scene.impact
    model, tires, steps = run.model, run.tires, run.steps
    dt_i, dt_free, t_max, interval, stop_after_impact = (run.dt_impact, run.dt, run.duration, run.interval,
                                                         run.stop_after_impact)
    regained, sprung = rebounds(world.finished, {world.entities[k].id: history[k] for k in world.vehicle_indices})
    for k in world.vehicle_indices:  # the residual outline (the crush after the spring-back) at the run's end
        if world.entities[k].id in sprung:
            outlines[k] = sprung[world.entities[k].id]
            history[k].append((world.t, outlines[k]))
    vehicles = {}
    for k in world.vehicle_indices:
        spec = world.entities[k]
        first, last = rows[k][0], rows[k][-1]
        vehicles[spec.id] = VehicleResult(
            id=spec.id,
            initial=dict(zip(("x", "y", "heading_deg", "vx", "vy", "yaw_rate_deg_s"), first[1:])),
            final={**dict(zip(("t", "x", "y", "heading_deg", "vx", "vy", "yaw_rate_deg_s"), last)),
                   "at_rest": world.at_rest[k]},
            outline_final=outlines[k].tolist(),
            trajectory=rows[k],
            wheel_states=world.wheel_history[k],
            outline_history=[[t, o.tolist()] for t, o in history[k]],
            pre_impact=pre_impact_record(plan.vehicles[spec.id]) if plan and spec.id in plan.vehicles else None,
            inputs=vehicle_inputs(scene.vehicle(spec.id),
                                  placed=scene.placement is not None and scene.placement.striking == spec.id),
            recorder=recorder_record(spec, world.start_wheels.get(k), rows[k], world.finished),
            axles=_axles(spec, world),
        )
    impacts = [_impact_result(i, world, scene.road.gravity, regained.get(id(i), {}))
               for i in sorted(world.finished, key=lambda i: (i.t_start, i.pair))]
    warnings = run_warnings(scene, impacts, vehicles, {world.entities[k].id: world.original_outlines[k]
                                                       for k in world.vehicle_indices},
                            duration=t_max, end_is_rest=not stop_after_impact,
                            obstacles={world.entities[k].id: world.outlines[k] for k in range(len(world.entities))
                                       if world.obstacle[k]}, engaged=world.welds.records())
    obstacles = {world.entities[k].id: {"kind": world.entities[k].kind,
                                        "stiffness": world.entities[k].stiffness,
                                        "outline": world.original_outlines[k].tolist(),
                                        "outline_final": world.outlines[k].tolist()}
                 for k in range(len(world.entities)) if world.obstacle[k]}
    return Result(
        scene={"name": scene.name, "description": scene.description, "path": scene.path, "sha256": scene.sha256,
               "inputs": dict(scene.inputs), "document": scene.document},
        obstacles=obstacles,
        road={"mu": scene.road.mu, "gravity": scene.road.gravity,
              "zones": [{"polygon": [list(p) for p in z.polygon], "mu": z.mu, "name": z.name}
                        for z in scene.road.zones]},
        settings={
            "impact_model": model.name,
            "dt_impact": dt_i,
            "dt": dt_free,
            "output_interval": interval,
            "tire_models": {vid: t.name for vid, t in tires.items()},
            "road_mu": scene.road.mu,
            "gravity": scene.road.gravity,
            "mu": settings.mu,
            "restitution": settings.restitution if isinstance(settings.restitution, (int, float)) else
            {"closing_speed": list(settings.restitution.closing_speed), "e": list(settings.restitution.e)},
            "interface_points": settings.interface_points,
            "max_duration": settings.max_duration,
            "duration": t_max,
            "t_start": plan.t_start if plan is not None else 0.0,
            "steps": steps,
            "versions": {"recon": __version__, "pymunk": PYMUNK_VERSION, "shapely": shapely.__version__,
                         "numpy": np.__version__, "numba": numba.__version__},
        },
        vehicles=vehicles,
        impacts=impacts,
        warnings=warnings,
        hitches=[_hitch_result(c) for c in world.couplings.couplings],
        engaged=world.welds.records(),
    )


def _axles(spec: Any, world: World) -> list | None:
    """``[{x, track, steered, dual}]`` of a vehicle with ``axles = [...]`` or in a combination (what
    the pictures draw of it), None for others."""
    chassis = spec.chassis
    if chassis is None or not (chassis.axles or spec.id in world.combination):
        return None
    return [{"x": a.x, "track": a.track, "steered": a.steered, "dual": a.dual} for a in chassis.axle_list()]


def _hitch_result(c: Any) -> dict:
    """One coupling's record (:data:`recon.result.record.HITCH_COLUMNS`): what result.json's
    ``hitches`` holds."""
    h = c.hitch
    return {"towing": c.tower_id, "towed": c.towed_id, "at": list(h.at), "kingpin": list(h.kingpin),
            "articulation_limit_deg": h.articulation_limit_deg, "release_force": h.release_force,
            "columns": list(HITCH_COLUMNS), "samples": c.samples,
            "peak_articulation_deg": c.peak_articulation[0], "t_peak_articulation": c.peak_articulation[1],
            "peak_force": c.peak_force[0], "t_peak_force": c.peak_force[1],
            "broke": c.broken, "t_break": c.t_break if c.broken else None}


def _impact_result(i: ActiveImpact, world: World, gravity: float, regained: dict) -> ImpactResult:
    delta_v = {vid: math.hypot(i.post[vid]["vx"] - i.pre[vid]["vx"], i.post[vid]["vy"] - i.pre[vid]["vy"])
               for vid in i.pair}
    residual = {vid: max(0.0, area - regained.get(vid, 0.0)) for vid, area in i.crushed_area.items()}
    bodies = []
    for role, vid in zip(("a", "b"), i.pair):
        k = vehicle_index(world, vid)
        spec = world.entities[k]
        pre, post = i.pre[vid], i.post[vid]
        bodies.append(Body(id=vid, mass=math.inf if world.obstacle[k] else spec.mass,
                           stiffness=_area_stiffness(i.state, role, spec.stiffness),
                           pre_pose=i.pre_pose[vid],
                           pre=(pre["vx"], pre["vy"], math.radians(pre["yaw_rate_deg_s"])),
                           post=(post["vx"], post["vy"], math.radians(post["yaw_rate_deg_s"])),
                           delta_v=delta_v[vid], vehicle=not world.obstacle[k]))
    report = impact_report(bodies[0], bodies[1], i.step_log, i.t_start, i.t_end, gravity, i.t_separation)
    return ImpactResult(
        pair=list(i.pair), model=i.model, t_start=i.t_start, t_end=i.t_end, steps=i.steps,
        ended_by=i.ended_by, pre=i.pre, post=i.post, delta_v=delta_v, crushed_area=residual,
        crushed_area_max=dict(i.crushed_area),
        energy_dissipated=i.dissipated, impulse=[float(v) for v in i.impulse],
        impact_point_path=i.impact_point_path.items(), impact_plane_path=i.impact_plane_path.items(),
        normal_force_max=i.normal_force_max, t_separation=i.t_separation,
        frames=_frames(i.frames.items()), engaged=i.engaged, **report,
    )


def _area_stiffness(state: object, role: str, stiffness: object) -> float:
    """The single area stiffness k of a body for the report (its EES split): the plain k, or the B of
    the face a CRASH3 table crushed (its stiffest face's B if none was)."""
    faces = getattr(state, "faces", None)
    if faces and role in faces:
        return float(faces[role].B)
    return float(stiffness.representative) if hasattr(stiffness, "representative") else float(stiffness)


#: an impact keeps at most this many frames (evenly spaced steps, first and last included)
MAX_FRAMES = 12


def _frames(frames: list) -> list:
    """A few evenly spaced impact steps as JSON-ready pictures: outlines in the global frame."""
    if not frames:
        return []
    picks = sorted(set(np.linspace(0, len(frames) - 1, min(MAX_FRAMES, len(frames))).round().astype(int).tolist()))
    out = []
    for k in picks:
        f = frame_dict(frames[k])
        outlines = {}
        for vid, outline in f["outlines"].items():
            x, y, heading = f["poses"][vid]
            h = math.radians(heading)
            c, s = math.cos(h), math.sin(h)
            outlines[vid] = [[x + c * px - s * py, y + s * px + c * py] for px, py in outline.tolist()]
        out.append({"t": f["t"], "point": f["point"], "plane_deg": f["plane_deg"], "poses": f["poses"],
                    "outlines": outlines, "interfaces": [np.asarray(i).tolist() for i in f["interfaces"]]})
    return out
