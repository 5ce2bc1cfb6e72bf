"""The evidence residuals: what one run's result says against each piece of ``[[evidence]]``.

What a fit minimises and a Monte Carlo sample is held to (:mod:`recon.analysis.reconstruct`), what
``recon validate`` scores against the measured (:mod:`recon.analysis.validation`), and what the
report shows (:mod:`recon.presentation.report.evidence`), all from ``result.json`` data alone.
"""

from __future__ import annotations

import math

import numpy as np

from recon.analysis.distributions import wrap_deg
from recon.scene.evidence import SIGMA_MET, Evidence

__all__ = ["residuals", "simulated", "vehicle_impact", "combined_cg", "recorder_comparison", "NUISANCE_MODES"]

#: how the asynchronous offset of a recorder's pre-crash samples is taken out: ``"minimise"``
#: (a fit: the offset that fits best) or ``"marginalise"`` (a posterior: the likelihood averaged
#: over a uniform prior on the offset)
NUISANCE_MODES = ("minimise", "marginalise")


def vehicle_impact(result: dict, vehicle: str) -> dict | None:
    """The first impact of ``vehicle`` in a result (``result.json`` data), or None."""
    for impact in result["impacts"]:
        if vehicle in impact["pair"]:
            return impact
    return None


def residuals(result: dict, evidence: tuple[Evidence, ...], nuisance: str = "minimise") -> list[dict]:
    """Each piece of evidence against a run: ``{label, residual, unit, scaled, met, flag}``
    (a recorder's entries also have a ``note``).

    ``residual`` is the simulated minus the measured value (a distance for positions, always
    >= 0); ``scaled`` divides by the tolerance or std; a missing impact gives an infinite residual.
    ``flag`` is empty, or says why the residual cannot be taken at face value: rest evidence
    against a vehicle still moving when the run stopped (its end position is not a rest
    position) is flagged and never ``met``; the residual and the objective stay the distance.

    An event data recorder (``edr``) gives several entries, :func:`recorder_comparison`'s; the
    asynchronous offset of its pre-crash samples is a nuisance taken out as ``nuisance`` says
    (:data:`NUISANCE_MODES`): in either mode the sum of the entries' squared ``scaled`` values is
    minus twice the log-likelihood of the recorder's data (to a constant), as for any evidence.
    """
    if nuisance not in NUISANCE_MODES:
        raise ValueError(f"nuisance must be one of {', '.join(NUISANCE_MODES)}, got {nuisance!r}")
    out = []
    for e in evidence:
        if e.kind == "edr":
            out.extend(recorder_comparison(result, e, nuisance)["entries"])
            continue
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


# --------------------------------------------------------------------------- event data recorders

#: [s] how many trial offsets the nuisance search tries across [-precrash_offset_max, 0] (then refines)
OFFSET_GRID = 51
#: Part 563 Table III: steering input accurate to +-5 %, resolved to 1 % (of its 250 deg range: 2.5 deg)
STEERING_PCT = 5.0
STEERING_FLOOR_DEG = 2.5
#: Part 563 Table III: time of maximum delta-V accurate to +-3 ms
MAX_TIME_STD = 0.003
#: [m/s] Part 563's delta-V resolution, 1 km/h: the floor of the delta-V std
DELTA_V_RESOLUTION = 1.0 / 3.6


def _entry(label: str, residual: float, unit: str, scale: float, met: bool, note: str = "",
           met_scaled: float = SIGMA_MET, scaled: float | None = None) -> dict:
    """A residual entry of the common fields, ``scaled = residual / scale`` with ``scale`` a
    standard deviation (``scale_kind = "std"``), with ``note`` (what the comparison found or chose)
    and ``met_scaled``: the |scaled| within which an entry of this kind is met (2: a standard
    deviation). A nuisance (the pre-crash offset) gives its own ``scaled`` (its cost: 0 when
    minimised), ``scale`` infinite and ``scale_kind = "nuisance"``: a likelihood read as
    ``residual / scale`` takes it out by minimising (a profile likelihood), one read from
    ``scaled`` in the mode the residuals were asked for."""
    kind = "std" if scaled is None else "nuisance"
    scaled = residual / scale if scaled is None else scaled
    return {"label": label, "residual": residual, "unit": unit, "scaled": scaled, "met": bool(met), "flag": "",
            "note": note, "met_scaled": met_scaled, "scale": scale, "scale_kind": kind}


def _signed_rms(d: np.ndarray, sign_of: np.ndarray | None = None) -> float:
    rms = math.sqrt(float(np.mean(d * d))) if len(d) else 0.0
    return math.copysign(rms, float(np.mean(d if sign_of is None else sign_of)) if len(d) else 1.0)


def recorder_comparison(result: dict, e: Evidence, nuisance: str = "minimise") -> dict:
    """An ``edr`` evidence against a run: the recorder's data beside what the run's recorder would
    have stored (:mod:`recon.result.edr`), and the residual entries.

    Pre-crash (if given), each sample's nominal time tau (<= 0, from the recorder's time zero)
    is run time ``t_c + time_offset + tau + delta``, with ``t_c`` the vehicle's first contact and
    ``delta`` the asynchronous offset, one for all samples, in ``[-precrash_offset_max, 0]`` (Part
    563 Table I, note 1: pre-crash and crash data are asynchronous):

    ``ID.edr.speed`` [m/s]
        the root mean square of simulated minus recorded speed, with the sign of their mean;
        scaled by ``speed_std``, met within 2 of it;
    ``ID.edr.service_brake`` [s]
        for each sample whose switch disagrees with the run's (on: the driver's brake, or a
        wheel's, applied), the time to the nearest instant of the run at which it agrees; the
        root of their sum of squares, scaled by the sample interval; met when every sample agrees;
    ``ID.edr.steering`` [deg] (with ``steering_deg``)
        as the speed, for the steering-wheel angle ``steering_ratio`` times the front wheels'
        steer (both positive to the left); scaled by 5 % of the recorded (at least 2.5 deg);
    ``ID.edr.precrash_offset`` [s]
        ``delta`` itself. ``minimise`` takes the ``delta`` whose pre-crash entries' sum of squared
        scaled residuals is least (scaled 0: a nuisance costs nothing); ``marginalise`` averages
        the likelihood ``exp(-chi2(delta) / 2)`` over the uniform prior of ``delta``: the entries
        are those of its most likely ``delta``, and this one's scaled value carries what the
        average costs beyond it, ``sqrt(-2 ln mean exp(-(chi2 - chi2_min) / 2))``.

    Crash pulse (if given), at ``t_c + time_offset`` plus the file's times, in body axes (x
    forward, y left; the file's J670 y was turned at reading):

    ``ID.edr.pulse`` [m/s]
        the root mean square of the vector difference over the samples (the longitudinal alone
        without a lateral column), signed by the mean of simulated minus recorded magnitude;
        scaled by ``delta_v_std_pct`` of the recorded maximum (at least 1 km/h);
    ``ID.edr.delta_v_max`` [m/s], ``ID.edr.delta_v_max_time`` [s]
        the largest delta-V magnitude over the file's samples (simulated at the same times) and
        when it is reached: when the magnitude first comes within 1 km/h (the resolution) of it,
        linear between the recorded samples and on the run's pulse every 1 ms; scaled by
        ``delta_v_std_pct`` of the recorded and by half the sample interval (at least Part 563's
        3 ms). A pulse the run has not finished by the file's last sample (Part
        563's end of event: 0.8 km/h or less within 20 ms) is truncated, as the recorder's
        would be, and the note says so.

    A vehicle without an impact has no first contact: every entry is infinite.
    Returns ``{entries, precrash, pulse}``: the entries, and what a picture draws (run times,
    recorded and simulated values, the offset), or None for a table the file does not give.
    """
    rec = e.recorder
    vid = e.vehicle
    record = (result["vehicles"][vid].get("recorder") or {})
    t_c = record.get("first_contact")
    prefix = f"{vid}.edr."
    out: dict = {"entries": [], "precrash": None, "pulse": None}
    if t_c is None:
        labels = []
        if rec.precrash is not None:
            labels.append("speed")
            if rec.precrash.service_brake is not None:
                labels.append("service_brake")
            if rec.precrash.steering_deg is not None:
                labels.append("steering")
            labels.append("precrash_offset")
        if rec.pulse is not None:
            labels += ["pulse", "delta_v_max", "delta_v_max_time"]
        note = "no impact of this vehicle in the run: the recorder has no crash to compare"
        out["entries"] = [_entry(prefix + k, math.inf, "", 1.0, False, note) for k in labels]
        return out
    if rec.precrash is not None:
        entries, drawn = _precrash_entries(record, rec, t_c, prefix, nuisance)
        out["entries"] += entries
        out["precrash"] = drawn
    if rec.pulse is not None:
        entries, drawn = _pulse_entries(record, rec, t_c, prefix)
        out["entries"] += entries
        out["pulse"] = drawn
    return out


def _precrash_entries(record: dict, rec, t_c: float, prefix: str, nuisance: str) -> tuple[list, dict]:  # type: ignore[no-untyped-def]
    from recon.result.edr import precrash_at

    pre = rec.precrash
    tau = np.asarray(pre.time, dtype=float)
    speed = np.asarray(pre.speed, dtype=float)
    brake = None if pre.service_brake is None else np.asarray(pre.service_brake, dtype=bool)
    steer = None if pre.steering_deg is None else np.asarray(pre.steering_deg, dtype=float)
    base = t_c + rec.time_offset + tau
    rows = np.asarray(record["precrash"], dtype=float).reshape(-1, 4)
    steer_std = max(STEERING_PCT / 100.0 * math.sqrt(float(np.mean(steer * steer))), STEERING_FLOOR_DEG) \
        if steer is not None else 1.0

    def compare(delta: float) -> dict:
        sim_speed, sim_brake, sim_steer = precrash_at(record, base + delta)
        got = {"delta": delta, "sim_speed": sim_speed, "sim_brake": sim_brake > 1e-9, "sim_steer": None,
               "speed": _signed_rms(sim_speed - speed)}
        chi2 = (got["speed"] / rec.speed_std) ** 2
        if brake is not None:
            wrong = got["sim_brake"] != brake
            timing = np.zeros(len(tau))
            on = rows[:, 2] > 1e-9
            for i in np.nonzero(wrong)[0]:
                agree = rows[on == brake[i], 0]
                t_i = base[i] + delta
                timing[i] = float(np.min(np.abs(agree - t_i))) if len(agree) else float(rows[-1, 0] - rows[0, 0])
            got["brake"] = math.sqrt(float(np.sum(timing * timing)))
            chi2 += (got["brake"] / pre.interval) ** 2
        if steer is not None:
            got["sim_steer"] = rec.steering_ratio * sim_steer
            got["steer"] = _signed_rms(got["sim_steer"] - steer)
            chi2 += (got["steer"] / steer_std) ** 2
        got["chi2"] = chi2
        return got

    span = rec.precrash_offset_max
    if span > 0.0:
        deltas = np.linspace(-span, 0.0, OFFSET_GRID)
        tried = [compare(float(d)) for d in deltas]
        k = int(np.argmin([g["chi2"] for g in tried]))
        lo, hi = float(deltas[max(k - 1, 0)]), float(deltas[min(k + 1, len(deltas) - 1)])
        for _ in range(30):  # golden-section refinement within the best grid cell's neighbours
            a, b = hi - 0.618034 * (hi - lo), lo + 0.618034 * (hi - lo)
            if compare(a)["chi2"] <= compare(b)["chi2"]:
                hi = b
            else:
                lo = a
        best = min([tried[k], compare(0.5 * (lo + hi))], key=lambda g: g["chi2"])
        chi2s = np.array([g["chi2"] for g in tried])
    else:
        best = compare(0.0)
        chi2s = np.array([best["chi2"]])
    how = f"minimised over [{-span:.3g}, 0] s" if span > 0 else "none allowed (precrash_offset_max = 0)"
    penalty = 0.0
    if nuisance == "marginalise" and span > 0.0:
        weights = np.exp(-0.5 * (chi2s - best["chi2"]))
        penalty = math.sqrt(max(0.0, -2.0 * math.log(float(np.mean(weights)))))
        how = f"marginalised over [{-span:.3g}, 0] s (uniform); most likely"
    delta = best["delta"]
    first = float(precrash_at(record, [t_c])[0][0])
    note = (f"pre-crash samples {delta:+.3f} s from their nominal times ({how}); the run's recorder reads "
            f"{first:.3f} m/s at first contact, the recorded last sample {speed[-1]:.3f} m/s")
    entries = [_entry(prefix + "speed", best["speed"], "m/s", rec.speed_std,
                      abs(best["speed"]) <= SIGMA_MET * rec.speed_std)]
    if brake is not None:
        entries.append(_entry(prefix + "service_brake", best["brake"], "s", pre.interval,
                              best["brake"] == 0.0, met_scaled=1.0))
    if steer is not None:
        entries.append(_entry(prefix + "steering", best["steer"], "deg", steer_std,
                              abs(best["steer"]) <= SIGMA_MET * steer_std))
    entries.append(_entry(prefix + "precrash_offset", delta, "s", math.inf, True, note, met_scaled=math.inf,
                          scaled=penalty))
    drawn = {"time": tau.tolist(), "run_time": (base + delta).tolist(), "offset": delta,
             "recorded_speed": speed.tolist(), "simulated_speed": best["sim_speed"].tolist(),
             "recorded_brake": None if brake is None else brake.tolist(),
             "simulated_brake": best["sim_brake"].tolist(),
             "recorded_steering": None if steer is None else steer.tolist(),
             "simulated_steering": None if best["sim_steer"] is None else best["sim_steer"].tolist(),
             "accelerator_pct": None if pre.accelerator_pct is None else list(pre.accelerator_pct),
             "abs_active": None if pre.abs_active is None else list(pre.abs_active),
             "speed_std": rec.speed_std, "steering_std": steer_std, "interval": pre.interval,
             "offset_max": span, "how": how, "speed_at_contact": first}
    return entries, drawn


def _time_of_maximum(times: np.ndarray, size: np.ndarray) -> float:
    """[s] when a delta-V magnitude first comes within the resolution (1 km/h) of its maximum,
    linear between its samples: a pulse that levels off has a plateau whose last digit, not the
    crash, would decide its argmax, and a time read off 10 ms samples would jump by 10 ms."""
    level = float(np.max(size)) - DELTA_V_RESOLUTION
    k = int(np.nonzero(size >= level - 1e-12)[0][0])
    if k == 0 or size[k] <= size[k - 1]:
        return float(times[k])
    return float(times[k - 1] + (level - size[k - 1]) / (size[k] - size[k - 1]) * (times[k] - times[k - 1]))


def _pulse_entries(record: dict, rec, t_c: float, prefix: str) -> tuple[list, dict]:  # type: ignore[no-untyped-def]
    from recon.result.edr import end_of_event, module_delta_v

    pulse = rec.pulse
    t0 = t_c + rec.time_offset
    tau = np.asarray(pulse.time, dtype=float)
    along = np.asarray(pulse.longitudinal, dtype=float)
    across = None if pulse.lateral is None else np.asarray(pulse.lateral, dtype=float)
    sim_x, sim_y = module_delta_v(record, rec.module, t0, tau)
    if across is None:
        d = sim_x - along
        size_sim, size_rec = np.abs(sim_x), np.abs(along)
        d2 = d * d
    else:
        d2 = (sim_x - along) ** 2 + (sim_y - across) ** 2
        size_sim, size_rec = np.hypot(sim_x, sim_y), np.hypot(along, across)
    rms = math.copysign(math.sqrt(float(np.mean(d2))), float(np.mean(size_sim - size_rec)))
    top = float(np.max(size_rec))
    std = max(rec.delta_v_std_pct / 100.0 * top, DELTA_V_RESOLUTION)
    time_std = max(MAX_TIME_STD, 0.5 * pulse.interval)
    end = end_of_event(record, rec.module, t0)
    last = float(tau[-1])
    if end is None or end > last + 1e-9:
        note = (f"the run's pulse has not ended by the file's last sample ({last * 1e3:.0f} ms): truncated, as the "
                "recorder's would be")
    else:
        note = f"the run's pulse ends (Part 563's end of event) {end * 1e3:.0f} ms after the recorder's time zero"
    fine = np.arange(0.0, max(last, 0.0) + 1e-9, 0.001)
    fx, fy = module_delta_v(record, rec.module, t0, fine)
    size_fine = np.abs(fx) if across is None else np.hypot(fx, fy)
    t_rec, t_sim = _time_of_maximum(tau, size_rec), _time_of_maximum(fine, size_fine)
    dmax = float(np.max(size_sim)) - top
    dt_max = t_sim - t_rec
    entries = [_entry(prefix + "pulse", rms, "m/s", std, abs(rms) <= SIGMA_MET * std, note),
               _entry(prefix + "delta_v_max", dmax, "m/s", std, abs(dmax) <= SIGMA_MET * std),
               _entry(prefix + "delta_v_max_time", dt_max, "s", time_std,
                      abs(dt_max) <= SIGMA_MET * time_std)]
    drawn = {"time": tau.tolist(), "recorded_longitudinal": along.tolist(),
             "recorded_lateral": None if across is None else across.tolist(),
             "simulated_longitudinal": sim_x.tolist(), "simulated_lateral": sim_y.tolist(),
             "fine_time": fine.tolist(), "fine_longitudinal": fx.tolist(), "fine_lateral": fy.tolist(),
             "std": std, "end_of_event": end, "truncated": end is None or end > last + 1e-9,
             "max_recorded": top, "max_simulated": float(np.max(size_sim)),
             "max_time_recorded": t_rec, "max_time_simulated": t_sim, "t0": t0}
    return entries, drawn
