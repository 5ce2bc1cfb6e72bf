"""The time-distance table of a run (``DIR/timeline.csv``), from the result's data alone.

One row per vehicle and trajectory sample: ``t``, ``distance`` (the CG path from the start of
the run), ``distance_to_contact`` (the CG path still to go to the vehicle's position at its first
contact; negative after it, empty for a vehicle that never touches anything), ``speed`` and
``event``. The events, each on one row (an interpolated one where no sample falls on it):

* ``start`` -- the start of the run;
* ``reaction`` -- the reaction point of the vehicle's pre-impact phase (its driver perceives
  and begins to react);
* ``braking`` -- the brakes begin to act (the response, or the first braking input);
* ``first_contact`` -- the start of the vehicle's first impact;
* ``separation`` -- that impact's first separation;
* ``engaged`` -- instead of ``separation``: the end of that impact's compression, where an
  ``[[engaged]]`` pair was welded (they do not separate);
* ``rest`` -- the vehicle came to rest (only if it is at rest at the end).

Two events at one sample give two rows. Distances are sums of the chords between samples (the
trajectory's output interval, 0.01 s by default).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

__all__ = ["EVENTS", "TIMELINE_COLUMNS", "TimelineRow", "vehicle_events", "timeline_rows", "timeline_csv"]

EVENTS = ("start", "reaction", "braking", "first_contact", "separation", "engaged", "rest")
TIMELINE_COLUMNS = ("vehicle", "t", "distance", "distance_to_contact", "speed", "event")


@dataclass(frozen=True)
class TimelineRow:
    """One row of the time-distance table (SI)."""

    vehicle: str
    t: float  #: [s] (0 = first contact when the scene sets it)
    distance: float  #: [m] CG path from the start of the run
    distance_to_contact: float | None  #: [m] CG path still to go to the first-contact position
    speed: float  #: [m/s]
    event: str = ""  #: one of EVENTS, or ""


def first_impact(result: dict, vehicle: str) -> dict | None:
    """The vehicle's first impact record, or None."""
    return next((i for i in result.get("impacts", []) if vehicle in i["pair"]), None)


def vehicle_events(result: dict, vehicle: str) -> list[tuple[float, str]]:
    """``[(t, event)]`` of one vehicle, in time order (see the module doc)."""
    v = result["vehicles"][vehicle]
    rows = v["trajectory"]
    out = [(float(rows[0][0]), "start")]
    pre = v.get("pre_impact")
    if pre:
        out.append((float(pre["t_reaction"]), "reaction"))
        if pre.get("t_braking") is not None:
            out.append((float(pre["t_braking"]), "braking"))
    impact = first_impact(result, vehicle)
    if impact is not None:
        out.append((float(impact["t_start"]), "first_contact"))
        t_sep = impact.get("t_separation")
        if t_sep is not None and math.isfinite(t_sep):
            out.append((float(t_sep), "engaged" if impact.get("engaged") else "separation"))
    if v["final"].get("at_rest"):
        moving = [r[0] for r in rows if r[4] != 0.0 or r[5] != 0.0 or r[6] != 0.0]
        after = [r[0] for r in rows if not moving or r[0] > moving[-1]]
        if after:
            out.append((float(after[0]), "rest"))
    order = {e: k for k, e in enumerate(EVENTS)}
    return sorted(out, key=lambda e: (e[0], order[e[1]]))


def timeline_rows(result: dict) -> list[TimelineRow]:
    """Every vehicle's time-distance rows (vehicles in id order, then time)."""
    out: list[TimelineRow] = []
    for vid in sorted(result["vehicles"]):
        rows = result["vehicles"][vid]["trajectory"]
        times = [float(r[0]) for r in rows]
        speeds = [math.hypot(r[4], r[5]) for r in rows]
        path = [0.0]
        for a, b in zip(rows, rows[1:]):
            path.append(path[-1] + math.hypot(b[1] - a[1], b[2] - a[2]))
        impact = first_impact(result, vid)
        s_contact = None if impact is None else _interpolate(times, path, float(impact["t_start"]))
        samples = [[t, s, speed, ""] for t, s, speed in zip(times, path, speeds)]
        for t_event, name in vehicle_events(result, vid):
            k = next((k for k, row in enumerate(samples) if abs(row[0] - t_event) <= 1e-9), None)
            if k is not None and not samples[k][3]:
                samples[k][3] = name
                continue
            if k is not None:  # a second event on this sample: a row of its own after it
                while k + 1 < len(samples) and abs(samples[k + 1][0] - t_event) <= 1e-9:
                    k += 1
                samples.insert(k + 1, [samples[k][0], samples[k][1], samples[k][2], name])
                continue
            row = [t_event, _interpolate(times, path, t_event), _interpolate(times, speeds, t_event), name]
            k = next((k for k, r in enumerate(samples) if r[0] > t_event), len(samples))
            samples.insert(k, row)
        for t, s, speed, name in samples:
            out.append(TimelineRow(vid, t, s, None if s_contact is None else s_contact - s, speed, name))
    return out


def _interpolate(xs: list[float], ys: list[float], x: float) -> float:
    """Linear interpolation in a sorted table (held beyond its ends)."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    import bisect

    k = bisect.bisect_right(xs, x) - 1
    f = (x - xs[k]) / (xs[k + 1] - xs[k]) if xs[k + 1] > xs[k] else 0.0
    return ys[k] + f * (ys[k + 1] - ys[k])


def timeline_csv(result: dict, units: str = "si") -> str:
    """``timeline.csv``: :data:`TIMELINE_COLUMNS`; with ``units`` other than ``"si"``
    (:data:`recon.units.OUTPUT_UNITS`) the speed is in that unit and its column says so
    (``speed_kmh``). Distances are in m."""
    from recon.units import OUTPUT_UNITS

    _, per, suffix = OUTPUT_UNITS[units]["speed"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([c + suffix if c == "speed" else c for c in TIMELINE_COLUMNS])
    for r in timeline_rows(result):
        writer.writerow([r.vehicle, repr(r.t), repr(r.distance),
                         "" if r.distance_to_contact is None else repr(r.distance_to_contact),
                         repr(r.speed / per), r.event])
    return buf.getvalue()
