"""The evidence residuals: what one run's result says against each piece of ``[[evidence]]``.

What a fit minimises and a Monte Carlo sample is held to (:mod:`recon.analysis.reconstruct`), what
``recon validate`` scores against the measured (:mod:`recon.analysis.validation`), and what the
report shows (:mod:`recon.presentation.report.evidence`), all from ``result.json`` data alone.
"""

from __future__ import annotations

import math

import numpy as np

from recon.analysis.distributions import wrap_deg
from recon.scene.evidence import Evidence

__all__ = ["residuals", "simulated", "vehicle_impact", "combined_cg"]


def vehicle_impact(result: dict, vehicle: str) -> dict | None:
    """The first impact of ``vehicle`` in a result (``result.json`` data), or None."""
    for impact in result["impacts"]:
        if vehicle in impact["pair"]:
            return impact
    return None


def residuals(result: dict, evidence: tuple[Evidence, ...]) -> list[dict]:
    """Each piece of evidence against a run: ``{label, residual, unit, scaled, met, flag}``.

    ``residual`` is the simulated minus the measured value (a distance for positions, always
    >= 0); ``scaled`` divides by the tolerance or std; a missing impact gives an infinite residual.
    ``flag`` is empty, or says why the residual cannot be taken at face value: rest evidence
    against a vehicle still moving when the run stopped (its end position is not a rest
    position) is flagged and never ``met``; the residual and the objective stay the distance.
    """
    out = []
    for e in evidence:
        items = []
        flag = ""
        if e.kind == "combined_rest":
            (x, y), moving = combined_cg(result, e.vehicles)
            if moving:
                flag = "; ".join(f"{vid} {text}" for vid, text in moving)
            items.append(("", math.hypot(x - e.value[0], y - e.value[1]), "m", e.scale))
            _scored(out, e, items, flag)
            continue
        v = result["vehicles"][e.vehicle]
        if e.kind == "rest":
            f = v["final"]
            if not f.get("at_rest", True):
                flag = (f"still moving at {math.hypot(f['vx'], f['vy']):.2f} m/s when the run stopped "
                        f"at t = {f['t']:g} s")
            items.append(("", math.hypot(f["x"] - e.value[0], f["y"] - e.value[1]), "m", e.scale))
            if e.heading_deg is not None:
                d = (f["heading_deg"] - e.heading_deg + 180.0) % 360.0 - 180.0
                items.append(("_heading", d, "deg", e.heading_scale))
        elif e.kind == "passed":
            tr = np.asarray(v["trajectory"], dtype=float)
            items.append(("", _path_distance(tr[:, 1:3], e.value), "m", e.scale))
        else:
            impact = vehicle_impact(result, e.vehicle)
            if impact is None:
                items.append(("", math.inf, "", e.scale))
            elif e.kind == "impact_point":
                t, x, y = impact["impact_point_path"][0] if impact["impact_point_path"] else (0, math.inf, math.inf)
                items.append(("", math.hypot(x - e.value[0], y - e.value[1]), "m", e.scale))
            elif e.kind == "delta_v":
                items.append(("", impact["delta_v"][e.vehicle] - e.value[0], "m/s", e.scale))
            elif e.kind == "crushed_area":
                items.append(("", impact["crushed_area"][e.vehicle] - e.value[0], "m^2", e.scale))
            else:
                got = simulated(result, e)
                if e.kind == "post_velocity":
                    r = math.hypot(got[0] - e.value[0], got[1] - e.value[1])
                elif e.kind == "pdof_deg":
                    r = wrap_deg(got - e.value[0])
                elif e.kind == "crush_profile":
                    d = np.asarray(got, dtype=float) - np.asarray(e.profile.depths, dtype=float)
                    r = math.copysign(math.sqrt(float(np.mean(d * d))), float(np.mean(d)))
                else:
                    r = got - e.value[0]
                items.append(("", r, _UNITS[e.kind], e.scale))
        _scored(out, e, items, flag)
    return out


def _scored(out: list, e: Evidence, items: list, flag: str) -> None:
    """Append each ``(suffix, residual, unit, scale)`` of one evidence as a residual row."""
    for suffix, r, unit, scale in items:
        met = abs(r) <= (scale if e.bounded else 2.0 * scale) and not flag
        out.append({"label": e.label() + suffix, "residual": r, "unit": unit, "scaled": r / scale, "met": met,
                    "flag": flag})


def combined_cg(result: dict, vehicles: tuple[str, ...], row: int = -1) -> tuple[tuple[float, float], list]:
    """The common (mass-weighted) CG of some vehicles at a trajectory row (the end by default), from
    ``result.json`` data, and ``[(id, "still moving at ... when the run stopped ...")]`` for those
    of them not at rest at the end (the common CG's end is then no rest position)."""
    total = sx = sy = 0.0
    moving = []
    for vid in vehicles:
        v = result["vehicles"][vid]
        mass = float(v["inputs"]["values"]["mass"])
        _, x, y = v["trajectory"][row][:3]
        total, sx, sy = total + mass, sx + mass * x, sy + mass * y
        f = v["final"]
        if not f.get("at_rest", True):
            moving.append((vid, f"still moving at {math.hypot(f['vx'], f['vy']):.2f} m/s when the run stopped "
                                f"at t = {f['t']:g} s"))
    return (sx / total, sy / total), moving


#: the unit of each impact evidence's residual
_UNITS = {"post_velocity": "m/s", "post_yaw_rate_deg_s": "deg/s", "pdof_deg": "deg", "crush_profile": "m"}


def simulated(result: dict, e: Evidence):  # type: ignore[no-untyped-def]
    """The run's counterpart of an impact evidence of the new kinds, from ``result.json`` data.

    ``post_velocity``: ``(vx, vy)`` at the end of the vehicle's first impact;
    ``post_yaw_rate_deg_s``: its yaw rate then; ``pdof_deg``: that impact's PDOF on it (nan if
    none); ``crush_profile``: the residual depths at the profile's stations, measured square to
    the original face between the vehicle's first outline and its final one (so later impacts
    on the same face add to them). Raises KeyError when the vehicle had no impact.
    """
    from recon.geometry.crush_profile import depths_along

    impact = vehicle_impact(result, e.vehicle)
    if impact is None:
        raise KeyError(e.vehicle)
    if e.kind == "post_velocity":
        post = impact["post"][e.vehicle]
        return (post["vx"], post["vy"])
    if e.kind == "post_yaw_rate_deg_s":
        return impact["post"][e.vehicle]["yaw_rate_deg_s"]
    if e.kind == "pdof_deg":
        value = impact.get("pdof_deg", {}).get(e.vehicle)
        return math.nan if value is None else value
    if e.kind == "crush_profile":
        v = result["vehicles"][e.vehicle]
        original = np.asarray(v["outline_history"][0][1] if v.get("outline_history") else v["outline_final"])
        depths = depths_along(original, np.asarray(v["outline_final"], dtype=float), e.profile.face,
                              e.profile.stations())
        return tuple(float(d) for d in np.nan_to_num(depths, nan=0.0))
    raise ValueError(f"not an impact evidence of the new kinds: {e.kind}")


def _path_distance(path: np.ndarray, point: tuple) -> float:
    """Least distance from a point to a polyline."""
    p = np.asarray(point, dtype=float)
    a, b = path[:-1], path[1:]
    ab = b - a
    denom = np.where((ab * ab).sum(axis=1) > 0, (ab * ab).sum(axis=1), 1.0)
    t = np.clip(((p - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
    d = np.sqrt((((a + t[:, None] * ab) - p) ** 2).sum(axis=1))
    return float(min(d.min(), np.sqrt(((path - p) ** 2).sum(axis=1)).min()))
