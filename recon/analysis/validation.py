"""``recon validate``: run scenes whose evidence is measured data and score every piece of it
(the command, :mod:`recon.cli.validate`, writes the files below).

Each scene runs forward (the impact phase alone when its evidence needs no run-out: no
``rest`` or ``passed``), and each ``[[evidence]]`` entry becomes one row of ``validation.csv``
(a crush profile two: its area and its depths):

``scene, vehicle, role, quantity, measured, predicted, error, relative_error_pct, within_tolerance``

* ``role``: ``striking`` for the ``[placement]`` striking vehicle, ``struck`` for the other of its
  pair, ``other`` otherwise (and for every vehicle of a scene without ``[placement]``).
* ``error`` is predicted minus measured, except for ``post_velocity`` (the distance between the
  two vectors; ``measured`` and ``predicted`` are then the speeds), ``pdof_deg`` (the difference
  wrapped to (-180, 180]) and ``crush_profile`` (the signed root-mean-square difference of the
  depths; ``measured`` and ``predicted`` are the mean depths). For ``rest`` the error is the
  distance between the rest positions, ``measured`` and ``predicted`` how far each lies from the
  vehicle's start; for ``passed`` the error is the distance of the path to the point;
  ``combined_rest`` is scored as ``rest`` along the path of the vehicles' common CG (its
  ``vehicle`` is their ids joined by "+", its role ``other``).
* ``relative_error_pct`` is ``100 error / |measured|``; empty for angles (``pdof_deg``,
  ``rest_heading_deg``) and where the measured value is zero. For ``rest`` it is the distance over
  the vehicle's path length (Day's range error, SAE 2004-01-1207).
* ``within_tolerance``: the residual within the evidence's tolerance (or two std).
* an event data recorder (``edr``) gives a row per residual entry, quantities ``edr.speed``,
  ``edr.service_brake``, ``edr.steering``, ``edr.pulse``, ``edr.delta_v_max`` and
  ``edr.delta_v_max_time`` (:func:`_recorder_rows`).

``summary.json`` has, per quantity and role, n, the mean and SD of the relative error and the
mean absolute relative error; per scene the impulse error against the geometric mean of the two
measured momenta changes ``sqrt(m1 dV1 m2 dV2)`` (any momentum-conserving model gives both
vehicles one impulse ``P = m1 dV1 = m2 dV2``, so that is the fair measure of the impulse), its mean
and mean absolute; the per-vehicle delta-V mean absolute error beside the data's floor (the least
mean absolute error of any momentum-conserving model: ``(1 - min/max) / 2`` of the two measured
momenta, per scene); and the yaw-rate sign agreement where the measured ``|w| >= 0.3 rad/s``.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from recon.errors import ReconError, SceneError
from recon.units import wrap_heading_deg

__all__ = ["COLUMNS", "Row", "scene_paths", "validate_scene", "summarize", "csv_text", "markdown", "PUBLISHED",
           "YAW_SIGN_THRESHOLD"]

COLUMNS = ("scene", "vehicle", "role", "quantity", "measured", "predicted", "error", "relative_error_pct",
           "within_tolerance")
#: [rad/s] the yaw-rate sign is scored where the measured |w| is at least this
YAW_SIGN_THRESHOLD = 0.3
#: quantities whose error is an angle (no relative error)
ANGLES = ("pdof_deg", "rest_heading_deg")

#: Published accuracy on RICSAC: (model, delta-V error mean and SD, source)
PUBLISHED = (
    ("SIMON (HVE)", "+7.5 % (SD 18) / -1.6 % (SD 18)", "Day, SAE 2004-01-1207"),
    ("EDSMAC4 (HVE)", "+21.8 % (SD 24.2) / +10.8 % (SD 8.7)", "Day, SAE 2004-01-1207"),
    ("Brach planar impact model, e = 0", "-5 % (SD 14)", "Neades 2011, section 5.3.3"),
    ("CRASH damage-only", "+2 % (SD 45)", "Neades 2011, section 5.3.3"),
)


@dataclass
class Row:
    """One row of validation.csv."""

    scene: str
    vehicle: str
    role: str
    quantity: str
    measured: float
    predicted: float
    error: float
    relative_error_pct: float | None
    within_tolerance: bool

    def cells(self) -> list:
        """The CSV cells, in :data:`COLUMNS` order."""
        rel = "" if self.relative_error_pct is None or not math.isfinite(self.relative_error_pct) \
            else repr(round(self.relative_error_pct, 6))
        return [self.scene, self.vehicle, self.role, self.quantity, _cell(self.measured), _cell(self.predicted),
                _cell(self.error), rel, "true" if self.within_tolerance else "false"]


def _cell(x: float) -> str:
    return repr(round(float(x), 9)) if math.isfinite(x) else ""


@dataclass
class SceneScore:
    """What a scene adds to the summary beyond its rows."""

    name: str
    rows: list
    masses: dict  #: {id: kg}
    pair: tuple | None  #: (striking, struck) of the placement
    impulse: float | None  #: [N s] of the pair's first impact
    placement: dict = field(default_factory=dict)  #: {configuration, angle_deg}


def scene_paths(paths: list[str]) -> list[Path]:
    """The scene files named: files as given, folders by their ``*.toml`` (sorted); ReconError if none."""
    out: list[Path] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            found = sorted(path.glob("*.toml"))
            if not found:
                raise ReconError(f"{p}: no scene files (*.toml) in this folder")
            out.extend(found)
        elif path.is_file():
            out.append(path)
        else:
            raise ReconError(f"{p}: not found")
    return out


def _role(scene, vehicle: str) -> str:  # type: ignore[no-untyped-def]
    placement = scene.placement
    if placement is None:
        return "other"
    if vehicle == placement.striking:
        return "striking"
    if vehicle == placement.struck:
        return "struck"
    return "other"


def _common_track(result: dict, vehicles: tuple[str, ...]) -> np.ndarray:
    """[m] The path of some vehicles' common (mass-weighted) CG, one point per trajectory row (the
    vehicles share their rows' times)."""
    masses = np.array([float(result["vehicles"][vid]["inputs"]["values"]["mass"]) for vid in vehicles])
    tracks = np.array([np.asarray(result["vehicles"][vid]["trajectory"], dtype=float)[:, 1:3] for vid in vehicles])
    return (masses[:, None, None] * tracks).sum(axis=0) / masses.sum()


def _relative(error: float, measured: float) -> float | None:
    return 100.0 * error / abs(measured) if measured != 0.0 and math.isfinite(measured) else None


def validate_scene(path: str, overrides: dict | None = None) -> SceneScore:
    """Run one scene (with ``--set`` overrides) and score its evidence."""
    from recon.analysis.residuals import residuals, simulated, vehicle_impact
    from recon.geometry.crush_profile import profile_area
    from recon.plumbing.terminal import held_warnings
    from recon.result.run import simulate
    from recon.scene.document import read_document
    from recon.scene.evidence import read_evidence
    from recon.scene.overrides import apply_overrides
    from recon.scene.toml_loader import scene_from_dict

    data, _ = read_document(path)
    if overrides:
        data = apply_overrides(data, overrides, str(path))
    with held_warnings():
        scene = scene_from_dict(data, str(path))
    evidence = read_evidence(data, str(path), [v.id for v in scene.vehicles], {v.id: v.outline for v in scene.vehicles})
    if not evidence:
        raise SceneError(str(path), "evidence", "missing: a scene to validate needs [[evidence]] (measured data)")
    # rest and passed need the run-out, a recorder the motion before first contact (the pre-impact phase)
    run_out = any(e.kind in ("rest", "passed", "combined_rest", "edr") for e in evidence)
    result = simulate(scene, stop_after_impact=not run_out).to_dict()
    scored = residuals(result, evidence)
    rows: list[Row] = []
    name = scene.name
    for e in evidence:
        role = _role(scene, e.vehicle)
        mine = [r for r in scored if r["label"].startswith(e.label())]
        met = all(r["met"] for r in mine)
        if e.kind == "combined_rest":  # as rest, along the path of the vehicles' common CG
            track = _common_track(result, e.vehicles)
            path_length = float(np.sqrt((np.diff(track, axis=0) ** 2).sum(axis=1)).sum())
            distance = mine[0]["residual"]
            start, end = track[0], track[-1]
            rows.append(Row(name, e.vehicle, "other", e.kind, math.hypot(e.value[0] - start[0], e.value[1] - start[1]),
                            math.hypot(end[0] - start[0], end[1] - start[1]), distance,
                            100.0 * distance / path_length if path_length > 0 else None, mine[0]["met"]))
            continue
        impact = vehicle_impact(result, e.vehicle)
        if e.kind in ("rest", "passed"):
            v = result["vehicles"][e.vehicle]
            track = np.asarray(v["trajectory"], dtype=float)[:, 1:3]
            path_length = float(np.sqrt((np.diff(track, axis=0) ** 2).sum(axis=1)).sum())
            distance = mine[0]["residual"]
            start, end = track[0], track[-1]
            measured = math.hypot(e.value[0] - start[0], e.value[1] - start[1])  # how far it went, as measured
            predicted = math.hypot(end[0] - start[0], end[1] - start[1]) if e.kind == "rest" else distance
            rows.append(Row(name, e.vehicle, role, e.kind, measured, predicted, distance,
                            100.0 * distance / path_length if path_length > 0 else None, mine[0]["met"]))
            if e.kind == "rest" and e.heading_deg is not None:
                d = mine[1]["residual"]
                rows.append(Row(name, e.vehicle, role, "rest_heading_deg", wrap_heading_deg(e.heading_deg),
                                wrap_heading_deg(e.heading_deg + d), d, None, mine[1]["met"]))
            continue
        if e.kind == "edr":
            rows.extend(_recorder_rows(name, e, role, result))
            continue
        if impact is None:
            rows.append(Row(name, e.vehicle, role, e.kind, math.nan, math.nan, math.nan, None, False))
            continue
        if e.kind in ("delta_v", "crushed_area"):
            measured = e.value[0]
            predicted = impact[e.kind][e.vehicle]
            error = predicted - measured
            rows.append(Row(name, e.vehicle, role, e.kind, measured, predicted, error, _relative(error, measured), met))
        elif e.kind == "impact_point":
            rows.append(Row(name, e.vehicle, role, e.kind, 0.0, mine[0]["residual"], mine[0]["residual"], None, met))
        elif e.kind == "post_velocity":
            vx, vy = simulated(result, e)
            measured, predicted = math.hypot(*e.value), math.hypot(vx, vy)
            error = math.hypot(vx - e.value[0], vy - e.value[1])
            rows.append(Row(name, e.vehicle, role, e.kind, measured, predicted, error, _relative(error, measured), met))
        elif e.kind == "post_yaw_rate_deg_s":
            predicted = simulated(result, e)
            error = predicted - e.value[0]
            rows.append(Row(name, e.vehicle, role, e.kind, e.value[0], predicted, error,
                            _relative(error, e.value[0]), met))
        elif e.kind == "pdof_deg":
            predicted = simulated(result, e)
            rows.append(Row(name, e.vehicle, role, e.kind, e.value[0], predicted, mine[0]["residual"], None, met))
        elif e.kind == "crush_profile":
            depths = simulated(result, e)
            measured_area = profile_area(e.profile.width, e.profile.depths)
            predicted_area = impact["crushed_area"][e.vehicle]
            error = predicted_area - measured_area
            rows.append(Row(name, e.vehicle, role, "crushed_area", measured_area, predicted_area, error,
                            _relative(error, measured_area), _within_factor(predicted_area, measured_area)))
            m, p = float(np.mean(e.profile.depths)), float(np.mean(depths))
            rows.append(Row(name, e.vehicle, role, "crush_profile", m, p, mine[0]["residual"],
                            _relative(mine[0]["residual"], m), met))
    pair = None
    impulse = None
    if scene.placement is not None:
        pair = (scene.placement.striking, scene.placement.struck)
        first = next((i for i in result["impacts"] if set(i["pair"]) == set(pair)), None)
        if first is not None:
            impulse = math.hypot(*first["impulse"])
    return SceneScore(name=name, rows=rows, masses={v.id: v.mass for v in scene.vehicles}, pair=pair,
                      impulse=impulse,
                      placement={} if scene.placement is None else
                      {"configuration": scene.placement.configuration, "angle_deg": scene.placement.angle_deg})


def _recorder_rows(scene: str, e, role: str, result: dict) -> list[Row]:  # type: ignore[no-untyped-def]
    """An event data recorder's rows, one per residual entry but the offset (a nuisance): quantity
    ``edr.speed`` (measured and predicted the mean speeds over the samples, the error their signed
    root-mean-square difference), ``edr.service_brake`` (the number of samples on, recorded and
    run; the error the brake's timing residual in s), ``edr.steering`` (mean angles, signed RMS),
    ``edr.pulse`` (mean longitudinal delta-V, signed RMS of the vector difference),
    ``edr.delta_v_max`` (the maxima) and ``edr.delta_v_max_time`` (s)."""
    from recon.analysis.residuals import recorder_comparison

    c = recorder_comparison(result, e)
    p, q = c["precrash"] or {}, c["pulse"] or {}

    def mean(values) -> float:  # type: ignore[no-untyped-def]
        return float(np.mean(values)) if values is not None and len(values) else math.nan

    sides = {"speed": (mean(p.get("recorded_speed")), mean(p.get("simulated_speed"))),
             "service_brake": (float(sum(p.get("recorded_brake") or [])), float(sum(p.get("simulated_brake") or []))),
             "steering": (mean(p.get("recorded_steering")), mean(p.get("simulated_steering"))),
             "pulse": (mean(q.get("recorded_longitudinal")), mean(q.get("simulated_longitudinal"))),
             "delta_v_max": (q.get("max_recorded", math.nan), q.get("max_simulated", math.nan)),
             "delta_v_max_time": (q.get("max_time_recorded", math.nan), q.get("max_time_simulated", math.nan))}
    rows = []
    for r in c["entries"]:
        name = r["label"].split(".edr.", 1)[1]
        if name == "precrash_offset":
            continue
        measured, predicted = sides[name]
        relative = None if name in ("service_brake", "delta_v_max_time") else _relative(r["residual"], measured)
        rows.append(Row(scene, e.vehicle, role, f"edr.{name}", measured, predicted, r["residual"], relative, r["met"]))
    return rows


#: a crushed area "within" when predicted / measured lies in [1 / CRUSH_FACTOR, CRUSH_FACTOR]
CRUSH_FACTOR = 1.5


def _within_factor(predicted: float, measured: float) -> bool:
    if measured <= 0.0 or predicted <= 0.0:
        return predicted == measured
    return 1.0 / CRUSH_FACTOR <= predicted / measured <= CRUSH_FACTOR


def _stats(values: list[float]) -> dict:
    a = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if not len(a):
        return {"n": 0}
    return {"n": int(len(a)), "mean_pct": float(a.mean()), "sd_pct": float(a.std(ddof=1)) if len(a) > 1 else 0.0,
            "mean_abs_pct": float(np.abs(a).mean())}


def _angle_stats(values: list[float]) -> dict:
    a = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    if not len(a):
        return {"n": 0}
    return {"n": int(len(a)), "mean_deg": float(a.mean()), "sd_deg": float(a.std(ddof=1)) if len(a) > 1 else 0.0,
            "mean_abs_deg": float(np.abs(a).mean()), "max_abs_deg": float(np.abs(a).max())}


def summarize(scores: list[SceneScore]) -> dict:
    """``summary.json`` (see the module docstring)."""
    rows = [r for s in scores for r in s.rows]
    quantities: dict = {}
    for q in dict.fromkeys(r.quantity for r in rows):
        per: dict = {}
        for role in ("striking", "struck", "other", "all"):
            chosen = [r for r in rows if r.quantity == q and (role == "all" or r.role == role)]
            if not chosen:
                continue
            if q in ANGLES:
                per[role] = _angle_stats([r.error for r in chosen])
            else:
                per[role] = _stats([r.relative_error_pct for r in chosen])
            per[role]["within_tolerance"] = sum(r.within_tolerance for r in chosen)
        quantities[q] = per
    impulse: dict = {}
    floors, dv_errors = [], []
    for s in scores:
        if s.pair is None:
            continue
        dv = {r.vehicle: r for r in s.rows if r.quantity == "delta_v"}
        if not all(v in dv for v in s.pair):
            continue
        x = [s.masses[v] * dv[v].measured for v in s.pair]
        measured = math.sqrt(x[0] * x[1])
        entry = {"measured": measured, "momentum_ratio": x[0] / x[1]}
        if s.impulse is not None:
            entry.update(predicted=s.impulse, error_pct=100.0 * (s.impulse - measured) / measured)
        impulse[s.name] = entry
        floors.append(50.0 * (1.0 - min(x) / max(x)))
        dv_errors.extend(abs(dv[v].relative_error_pct) for v in s.pair if dv[v].relative_error_pct is not None)
    errors = [e["error_pct"] for e in impulse.values() if "error_pct" in e]
    yaw = [r for r in rows if r.quantity == "post_yaw_rate_deg_s" and abs(math.radians(r.measured)) >= YAW_SIGN_THRESHOLD]
    crushed = [r for r in rows if r.quantity == "crushed_area"]
    return {
        "schema": "recon.validation/1",
        "scenes": [s.name for s in scores],
        "placements": {s.name: s.placement for s in scores},
        "quantities": quantities,
        "impulse": {"per_scene": impulse, "n": len(errors),
                    "mean_error_pct": float(np.mean(errors)) if errors else None,
                    "mean_abs_error_pct": float(np.mean(np.abs(errors))) if errors else None},
        "delta_v": {"n": len(dv_errors), "mean_abs_error_pct": float(np.mean(dv_errors)) if dv_errors else None,
                    "momentum_floor_pct": float(np.mean(floors)) if floors else None},
        "yaw_rate_sign": {"threshold_rad_s": YAW_SIGN_THRESHOLD, "n": len(yaw),
                          "agree": sum(1 for r in yaw if math.copysign(1.0, r.predicted) == math.copysign(1.0, r.measured)
                                       and r.predicted != 0.0),
                          "disagree": [f"{r.scene}.{r.vehicle}" for r in yaw
                                       if not (math.copysign(1.0, r.predicted) == math.copysign(1.0, r.measured)
                                               and r.predicted != 0.0)]},
        "crushed_area": {"factor": CRUSH_FACTOR, "n": len(crushed), "within": sum(r.within_tolerance for r in crushed),
                         "ratios": {f"{r.scene}.{r.vehicle}": (r.predicted / r.measured if r.measured > 0 else None)
                                    for r in crushed}},
    }


def csv_text(rows: list[Row]) -> str:
    """``validation.csv``."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(COLUMNS)
    for r in rows:
        writer.writerow(r.cells())
    return buf.getvalue()


def _fmt(x: float | None, spec: str = "+.1f") -> str:
    return "-" if x is None or not math.isfinite(x) else format(x, spec)


def markdown(summary: dict, settings: list[str]) -> str:
    """``validation.md``: the summary's tables, with the published figures beside ours."""
    lines = ["# Validation", "", f"Scenes: {', '.join(summary['scenes'])}.",
             f"Settings applied to every scene: {', '.join(settings) if settings else 'none (the files as written)'}.",
             "", "## Delta-V error beside the published models", "",
             "| model | delta-V error, mean (SD) | source |", "|---|---|---|"]
    dv = summary["quantities"].get("delta_v", {})

    def mean_sd(role: str) -> str:
        s = dv.get(role, {})
        return f"{_fmt(s.get('mean_pct'))} % (SD {_fmt(s.get('sd_pct'), '.1f')})" if s.get("n") else "-"

    lines.append(f"| recon, these settings | {mean_sd('striking')} striking / {mean_sd('struck')} struck; "
                 f"{mean_sd('all')} all | this run |")
    for model, figure, source in PUBLISHED:
        lines.append(f"| {model} | {figure} | {source} |")
    d = summary["delta_v"]
    imp = summary["impulse"]
    lines += ["", f"Per-vehicle delta-V mean absolute error: {_fmt(d['mean_abs_error_pct'], '.1f')} % over "
                  f"{d['n']} vehicles; the data's floor for any momentum-conserving model: "
                  f"{_fmt(d['momentum_floor_pct'], '.1f')} %.",
              f"Impulse against sqrt(m1 dV1 m2 dV2): mean error {_fmt(imp['mean_error_pct'])} %, mean absolute "
              f"{_fmt(imp['mean_abs_error_pct'], '.1f')} % over {imp['n']} scenes.",
              f"Yaw-rate sign where the measured |w| >= {summary['yaw_rate_sign']['threshold_rad_s']} rad/s: "
              f"{summary['yaw_rate_sign']['agree']} of {summary['yaw_rate_sign']['n']} right.",
              f"Residual crushed area within a factor {summary['crushed_area']['factor']} of the measured: "
              f"{summary['crushed_area']['within']} of {summary['crushed_area']['n']} vehicles.",
              "", "## Impulse per scene", "", "| scene | measured [N s] | recon [N s] | error | m1 dV1 / m2 dV2 |",
              "|---|---|---|---|---|"]
    for name, e in imp["per_scene"].items():
        lines.append(f"| {name} | {e['measured']:.0f} | {_fmt(e.get('predicted'), '.0f')} | "
                     f"{_fmt(e.get('error_pct'))} % | {e['momentum_ratio']:.2f} |")
    lines += ["", "## Every quantity", "", "| quantity | role | n | mean | SD | mean absolute | within tolerance |",
              "|---|---|---|---|---|---|---|"]
    for q, per in summary["quantities"].items():
        for role, s in per.items():
            if not s.get("n"):
                continue
            if q in ANGLES:
                lines.append(f"| {q} | {role} | {s['n']} | {_fmt(s['mean_deg'])} deg | {_fmt(s['sd_deg'], '.1f')} deg | "
                             f"{_fmt(s['mean_abs_deg'], '.1f')} deg | {s['within_tolerance']} |")
            else:
                lines.append(f"| {q} | {role} | {s['n']} | {_fmt(s['mean_pct'])} % | {_fmt(s['sd_pct'], '.1f')} % | "
                             f"{_fmt(s['mean_abs_pct'], '.1f')} % | {s['within_tolerance']} |")
    lines += ["", "Relative errors are (recon - measured) / measured; angles are differences in degrees. "
                  "validation.csv has every row, validation.png plots recon against the measurement.", ""]
    return "\n".join(lines)
