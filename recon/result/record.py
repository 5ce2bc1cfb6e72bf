"""What a run produces, and how it is written: ``result.json`` (schema ``recon.result/1``).

Units as in :mod:`recon.units`: SI, angles in degrees under ``*_deg`` names, yaw rates in
degrees per second (CCW positive). ``trajectory`` rows are
``[t, x, y, heading_deg, vx, vy, yaw_rate_deg_s]``.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Result", "VehicleResult", "ImpactResult", "SCHEMA", "TRAJECTORY_COLUMNS", "HITCH_COLUMNS", "load_result",
           "plain_json", "trajectories_csv", "has_recorder_evidence"]

SCHEMA = "recon.result/1"
TRAJECTORY_COLUMNS = ("t", "x", "y", "heading_deg", "vx", "vy", "yaw_rate_deg_s")
#: a coupling's samples: the articulation (towing heading minus towed, deg) and the force of the
#: towing vehicle on the towed one at the pin, in the towing vehicle's axes (x forward) [N]
HITCH_COLUMNS = ("t", "articulation_deg", "force_x", "force_y")


@dataclass
class VehicleResult:
    """One vehicle's run."""

    id: str
    initial: dict  #: {x, y, heading_deg, vx, vy, yaw_rate_deg_s}
    final: dict  #: {t, x, y, heading_deg, vx, vy, yaw_rate_deg_s}
    outline_final: list  #: [[x, y], ...] body axes, deformed
    trajectory: list  #: rows of TRAJECTORY_COLUMNS
    wheel_states: list = field(default_factory=list)  #: [{t, source, wheels, auto, ...}] in force from t
    outline_history: list = field(default_factory=list)  #: [[t, outline (body axes)], ...] from the start
    pre_impact: dict | None = None  #: the solved pre-impact phase (recon.simulation.pre_impact.pre_impact_record)
    inputs: dict | None = None  #: the scene's values and their sources (recon.scene.provenance.vehicle_inputs)
    recorder: dict | None = None  #: what its event data recorder would have sensed (recon.result.edr.recorder_record)
    #: [{x, track, steered, dual}] body axes, front to back: a vehicle with axles = [...] or in a combination
    axles: list | None = None

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        out = {"initial": self.initial, "final": self.final, "outline_final": self.outline_final,
               "outline_history": self.outline_history,
               "trajectory_columns": list(TRAJECTORY_COLUMNS), "trajectory": self.trajectory}
        if self.wheel_states:
            out["wheel_states"] = self.wheel_states
        if self.pre_impact is not None:
            out["pre_impact"] = self.pre_impact
        if self.inputs is not None:
            out["inputs"] = self.inputs
        if self.recorder is not None:
            out["recorder"] = self.recorder
        if self.axles is not None:
            out["axles"] = self.axles
        return out


@dataclass
class ImpactResult:
    """One impact between a pair of vehicles."""

    pair: list  #: [ID, ID], ordered by id; ``impulse`` acts on the second
    model: str
    t_start: float  #: [s] start of the first step with overlap
    t_end: float  #: [s]
    steps: int  #: impact time steps with contact
    ended_by: str  #: "separation" | "resting" | "max_duration" | "duration" | "engaged"
    pre: dict  #: {ID: {vx, vy, yaw_rate_deg_s}}
    post: dict  #: {ID: {vx, vy, yaw_rate_deg_s}}
    delta_v: dict  #: {ID: [m/s] magnitude of the CG velocity change}
    crushed_area: dict  #: {ID: [m^2]} residual: after the structures spring back (what an investigator measures)
    energy_dissipated: float  #: [J] what the pair's own impulses dissipated (>= 0): sum of J . (g_before + g_after) / 2 at the impact point
    impulse: list  #: [Px, Py] [N s] on the second vehicle of ``pair``
    impact_point_path: list  #: [[t, x, y], ...]
    impact_plane_path: list = field(default_factory=list)  #: [[t, alpha_c_deg], ...]
    normal_force_max: float = 0.0  #: [N]
    t_separation: float = float("nan")  #: [s] first separation; later touches within 50 ms continue the impact
    frames: list = field(default_factory=list)  #: up to 12 steps: {t, point, plane_deg, poses, outlines (global), interfaces}
    # the report's numbers (recon.result.impact_report): per vehicle {ID: value}, obstacles left out
    delta_v_vector: dict = field(default_factory=dict)  #: {ID: [longitudinal, lateral] m/s}, axes at first contact
    pdof_deg: dict = field(default_factory=dict)  #: {ID: deg} SAE J224, 0 = from straight ahead, clockwise
    clock: dict = field(default_factory=dict)  #: {ID: 1..12} the PDOF's clock direction
    ees: dict = field(default_factory=dict)  #: {ID: m/s} energy equivalent speed of its own crush energy
    peak_acceleration_g: dict = field(default_factory=dict)  #: {ID: g} largest step's CG acceleration (None: instantaneous)
    mean_acceleration_g: dict = field(default_factory=dict)  #: {ID: g} delta_v over the impact's duration
    pulse: dict = field(default_factory=dict)  #: {ID: [[t, longitudinal_g, lateral_g], ...]} in its own axes
    #: [m/s] normal approach speed at the impact point just before the first impulse (recon.result.impact_report.normal_speeds)
    closing_speed: float | None = None
    #: [m/s] normal separation speed at the impact point just after the impulse that ended the impact (>= 0)
    separation_speed: float | None = None
    effective_restitution: float | None = None  #: separation_speed / closing_speed
    #: {ID: [m^2]} the dynamic (largest) crushed area; ``crushed_area`` is the residual one, after the spring-back
    crushed_area_max: dict = field(default_factory=dict)
    #: an [[engaged]] pair's impact at whose compression's end the pair was welded (result.json ``engaged``)
    engaged: bool = False

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return dict(self.__dict__)


@dataclass
class Result:
    """The outcome of :func:`recon.simulate`."""

    scene: dict  #: {name, description, path, sha256, inputs, document}
    settings: dict  #: {impact_model, dt_impact, ...}
    vehicles: dict  #: {ID: VehicleResult}
    impacts: list  #: [ImpactResult] in time order
    warnings: list = field(default_factory=list)
    obstacles: dict = field(default_factory=dict)  #: {ID: {kind, stiffness, outline, outline_final}} global frame
    road: dict = field(default_factory=dict)  #: {mu, gravity, zones: [{polygon, mu, name}]}
    #: per coupling of a combination (recon.simulation.engine.hitches): {towing, towed, at, kingpin,
    #: articulation_limit_deg, release_force, columns, samples, peaks, broke, t_break}
    hitches: list = field(default_factory=list)
    #: per [[engaged]] pair, its weld: {vehicles, release_force, formed, t_formed, broken, t_broken, ...}
    engaged: list = field(default_factory=list)

    def to_dict(self) -> dict:
        """The whole result as plain JSON-ready data."""
        first = self.impacts[0] if self.impacts else None
        return {
            "schema": SCHEMA,
            "scene": self.scene,
            "settings": self.settings,
            "first_contact": None if first is None else {"t": first.t_start, "pair": list(first.pair)},
            "vehicles": {k: v.to_dict() for k, v in self.vehicles.items()},
            "obstacles": self.obstacles,
            "road": self.road,
            "impacts": [i.to_dict() for i in self.impacts],
            "hitches": list(self.hitches),
            "engaged": list(self.engaged),
            "warnings": list(self.warnings),
        }

    def to_json(self) -> str:
        """``result.json`` text (finite numbers only)."""
        return json.dumps(plain_json(self.to_dict()), indent=1, allow_nan=False)

    def save(self, directory: str | os.PathLike, *, pictures: bool = True, every: float = 0.5,
             units: str = "si", painter: Any = None) -> Path:
        """Write ``result.json``, ``trajectories.csv``, ``timeline.csv`` and (unless
        ``pictures=False``) ``trajectories.png``, ``impact.png`` and ``timeline.png`` into
        ``directory`` (and ``edr.png`` when the scene's evidence has an event data recorder);
        return the result.json path.

        ``units`` (a key of :data:`recon.units.OUTPUT_UNITS`) is the speed unit of
        ``trajectories.csv``, ``timeline.csv`` and of every picture; result.json is SI whatever it is.
        ``painter`` (from :func:`recon.presentation.pictures.painter.start_painter`) draws the pictures in its own
        process; if it fails they are drawn here.

        Every file is written to a temporary name first and renamed only when all are ready, so
        a failure leaves no half-written output.
        """
        from recon.plumbing.output_files import StagedFiles

        out = Path(directory)
        data = plain_json(self.to_dict())
        try:
            with StagedFiles(out) as files:
                files.text("result.json", json.dumps(data, indent=1, allow_nan=False))
                files.text("trajectories.csv", trajectories_csv(data, units))
                from recon.result.timeline import timeline_csv

                files.text("timeline.csv", timeline_csv(data, units))
                if pictures:
                    from recon.render import ImpactRenderer, TimelineRenderer, TrajectoryRenderer

                    jobs = [(renderer, files.path(name))  # (the painter draws the first apart: the dearest one)
                            for name, renderer in (("impact.png", ImpactRenderer(units=units)),
                                                   ("trajectories.png", TrajectoryRenderer(units=units)),
                                                   ("timeline.png", TimelineRenderer(units=units)))
                            if name != "impact.png" or data["impacts"]]
                    if has_recorder_evidence(data):
                        from recon.render import EdrRenderer

                        jobs.append((EdrRenderer(units=units), files.path("edr.png")))
                    drawn = painter is not None and painter.render(data, [(r, every, tmp) for r, tmp in jobs])
                    if not drawn:
                        for renderer, tmp in jobs:
                            renderer.render(data, tmp, every=every)
            if pictures and not data["impacts"]:
                (out / "impact.png").unlink(missing_ok=True)  # an earlier run's picture would mislead
            if pictures and not has_recorder_evidence(data):
                (out / "edr.png").unlink(missing_ok=True)
        finally:
            if painter is not None:
                painter.close()
        return out / "result.json"

    # convenience -------------------------------------------------------------------------
    def impact(self, index: int = 0) -> ImpactResult:
        """The ``index``-th impact (IndexError if there are fewer)."""
        return self.impacts[index]


def has_recorder_evidence(data: dict) -> bool:
    """Whether the scene a result was computed from has an event data recorder among its
    ``[[evidence]]`` (its ``scene.document``): ``Result.save`` then draws ``edr.png``."""
    evidence = ((data.get("scene") or {}).get("document") or {}).get("evidence") or []
    return any(isinstance(e, dict) and "edr" in e for e in evidence)


def plain_json(obj: Any, path: str = "") -> Any:
    """``obj`` as plain JSON data: dicts with string keys, lists, strings, booleans, None and
    finite numbers. A non-finite float becomes None (JSON has no NaN or infinity: a rigid
    obstacle's infinite stiffness is written as null), a tuple a list, a numpy scalar a number.

    Anything else (a dataclass, a set, a numpy array) is a bug in what recon put there: a
    TypeError that names where it sits (``vehicles.v1.inputs.values.stiffness: Stiffness is not
    plain JSON data``), raised before any file is written, so that every command fails the same
    way in the tests (which write every bundled scene's result) instead of half-way for a user.

    >>> plain_json({"k": (1.0, float("inf"))})
    {'k': [1.0, None]}
    """
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if not isinstance(k, str):
                raise TypeError(f"{_where(path, repr(k))}: a key of type {type(k).__name__} is not plain JSON data")
            out[k] = plain_json(v, _where(path, k))
        return out
    if isinstance(obj, (list, tuple)):
        return [plain_json(v, f"{path}[{i}]") for i, v in enumerate(obj)]
    import numpy as np

    if isinstance(obj, np.generic) and isinstance(obj.item(), (bool, int, float)):
        return plain_json(obj.item(), path)
    raise TypeError(f"{path or 'the data'}: {type(obj).__name__} is not plain JSON data")


def _where(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


#: the older name of :func:`plain_json`
_finite = plain_json


def load_result(path: str | os.PathLike) -> dict:
    """A saved ``result.json`` as a dict; ReconError naming the file if it is not one."""
    from recon.errors import ReconError

    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ReconError(f"{path}: not found") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ReconError(f"{path}: not a readable result.json ({type(exc).__name__}: {str(exc).splitlines()[0]})") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        raise ReconError(f"{path}: schema: expected {SCHEMA!r}, got {data.get('schema') if isinstance(data, dict) else type(data).__name__!r}")
    return data


def trajectories_csv(data: dict, units: str = "si") -> str:
    """``trajectories.csv``: one row per sample per vehicle (vehicle, then the trajectory columns).

    With ``units`` other than ``"si"`` (:data:`recon.units.OUTPUT_UNITS`) the velocities are in
    that system's speed unit and their columns say so (``vx_kmh``); SI columns keep their names.
    ``heading_deg`` is wrapped to (-180, 180] (:func:`recon.units.wrap_heading_deg`; result.json's
    trajectory keeps it continuous).
    """
    import csv
    import io

    from recon.units import OUTPUT_UNITS, wrap_heading_deg

    _, per, suffix = OUTPUT_UNITS[units]["speed"]
    speed = {TRAJECTORY_COLUMNS.index("vx"), TRAJECTORY_COLUMNS.index("vy")}
    heading = TRAJECTORY_COLUMNS.index("heading_deg")
    columns = [c + suffix if k in speed else c for k, c in enumerate(TRAJECTORY_COLUMNS)]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["vehicle", *columns])
    for vid in sorted(data["vehicles"]):
        for row in data["vehicles"][vid]["trajectory"]:
            writer.writerow([vid] + [repr(float(v) / per if k in speed else
                                          wrap_heading_deg(v) if k == heading else float(v)) for k, v in enumerate(row)])
    return buf.getvalue()
