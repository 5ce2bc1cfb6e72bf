"""The simulated recorder: what a vehicle's event data recorder would have stored of a run.

An airbag control module's EDR (49 CFR Part 563) keeps two kinds of data (its files are read by
:mod:`recon.scene.edr`):

* **pre-crash**: the "speed, vehicle indicated", the service brake switch and the steering-wheel
  angle, sampled every 0.5 s (10 Hz from the 2024 amendment) before the crash. The speed comes
  from the wheel-speed sensors (or the transmission output): "event data recorders accurately
  measure and record the vehicle wheel (or transmission output) speed" (Bortles, Biever, Carter and
  Smith, 2016, reviewing 187 sources), so it reads low when the wheels slip or the car yaws (Reust
  and Morgan, *Collision* 1(1) 9-15, 2006: under braking and in yaw). The model's module reads
  the mean of :data:`WHEELS_READ`, all four wheels (the anti-lock system's wheel speeds, from which
  the module's speed is taken; a module fed by the driven axle alone would read that axle's two):
  each wheel reads its rolling speed, and **zero when locked** (:func:`recon.simulation.vehicle.
  model.wheel_speeds`), so a car sliding on locked wheels records a falling or zero speed while
  its CG still moves. A vehicle without wheels reads its CG's speed along its heading.
* **the crash pulse**: the longitudinal (and lateral) delta-V since the recorder's time zero,
  every 10 ms to 250 ms: the module's accelerometers integrated. The module sits at a point
  ``r`` of the body (its ``module`` position); its accelerometers, fixed in the body, read the
  acceleration of that point in body axes, ``R^T a_P = R^T a_CG + alpha z x r - omega^2 r``, so the
  recorded delta-V is::

      dV(t) = C(t) + (omega(t) - omega(t0)) (-r_y, r_x) - r (W(t) - W(t0))

  with ``C`` the integral of the CG's acceleration in the body axes of each instant (the CG's
  accelerometer), ``W`` the integral of omega^2 and ``t0`` the recorder's time zero. This is
  not the change of the body-axes velocity components (they also turn with the body: ``d(R^T v)/dt
  = R^T a - omega z x R^T v``), nor the report's ``delta_v_vector`` (the CG's velocity change in
  the axes at first contact); in a spinning impact the three differ.

A run records, per vehicle, what the measurement needs and no more (``vehicles.ID.recorder`` in
result.json, :func:`recorder_record`): the module's pre-crash readings at each trajectory sample up
to the first impact's separation (the wheels' state changes only then: ``after_impact``), and on a
1 ms grid from 0.05 s before the vehicle's first contact to 0.4 s after it the CG accelerometer's
``C``, omega and ``W``, integrated from every impact step (the engine's :class:`~recon.simulation.
records.StepRecord`, with the velocities just after each impulse) and, between them, the trajectory
samples (the road forces, which are smooth). Everything else here reads that record, from
``result.json`` data alone.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["WHEELS_READ", "PULSE_BEFORE", "PULSE_AFTER", "PULSE_STEP", "END_OF_EVENT_WINDOW", "END_OF_EVENT_DELTA_V",
           "recorder_record", "precrash_at", "module_delta_v", "end_of_event", "PRECRASH_COLUMNS", "PULSE_COLUMNS"]

#: the wheels whose mean speed a car's module records (all four, WHEELS order); a vehicle on
#: ``axles = [...]`` reads all of its wheels the same way (``axleN_left``, ``axleN_right``)
WHEELS_READ = ("front_left", "front_right", "rear_left", "rear_right")
#: [s] the crash-pulse record runs from this long before the vehicle's first contact (a recorder's
#: time zero up to 0.05 s early) ...
PULSE_BEFORE = 0.05
#: [s] ... to this long after it (a time zero up to 0.1 s late, and 300 ms of pulse)
PULSE_AFTER = 0.4
#: [s] its grid
PULSE_STEP = 0.001
#: the record's numbers are rounded to this many decimals (m/s, rad/s, rad^2/s: far below any recorder's resolution)
DECIMALS = 9
#: Part 563's end of event: the cumulative delta-V within 20 ms becomes 0.8 km/h or less (§ 563.5)
END_OF_EVENT_WINDOW = 0.02
END_OF_EVENT_DELTA_V = 0.8 / 3.6
PRECRASH_COLUMNS = ("t", "speed", "brake", "steer_deg")
PULSE_COLUMNS = ("t", "dv_x", "dv_y", "yaw_rate", "yaw_rate_sq")


def recorder_record(spec, wheels, rows: Sequence[Sequence[float]], impacts: Sequence) -> dict:  # type: ignore[no-untyped-def]
    """``vehicles.ID.recorder``: what the vehicle's module would have sensed (see the module doc).

    ``spec`` is the vehicle as the run started it, ``wheels`` its
    :class:`~recon.simulation.vehicle.model.WheelSet` then (None without wheels), ``rows`` its
    trajectory rows ``[t, x, y, heading_deg, vx, vy, yaw_rate_deg_s]``, ``impacts`` the finished
    impact records it took part in (``pair``, ``t_start``, ``t_separation``, ``step_log``).
    """
    from recon.simulation.vehicle.model import braking_in_force, driver_inputs, wheel_speeds

    mine = sorted((i for i in impacts if spec.id in i.pair), key=lambda i: i.t_start)
    first = mine[0] if mine else None
    t_until = math.inf
    if first is not None:
        t_until = first.t_separation if math.isfinite(first.t_separation) else first.t_end
    kept = np.asarray([r for r in rows if r[0] <= t_until + 1e-12], dtype=float).reshape(-1, 7)
    t, angle, vx, vy, w = kept[:, 0], np.radians(kept[:, 3]), kept[:, 4], kept[:, 5], np.radians(kept[:, 6])
    if wheels is None:
        speed, brake, steer = np.abs(np.cos(angle) * vx + np.sin(angle) * vy), np.zeros_like(t), np.zeros_like(t)
    else:
        speed = wheel_speeds(wheels, angle, vx, vy, w, t).mean(axis=1)  # every wheel: WHEELS_READ on a car
        brake = braking_in_force(wheels, t)
        steer = np.degrees(driver_inputs(wheels, t)[0])
    precrash = np.column_stack((t, speed, brake, steer)).round(DECIMALS).tolist()
    out = {"wheels_read": list(wheels.names) if wheels is not None else [],  # WHEELS_READ on a car
           "first_contact": None if first is None else first.t_start,
           "precrash_columns": list(PRECRASH_COLUMNS), "precrash": precrash,
           "pulse_columns": list(PULSE_COLUMNS), "pulse": []}
    if first is not None:
        out["pulse"] = _pulse_record(spec.id, rows, mine, first.t_start)
    return out


def _pulse_record(vid: str, rows: Sequence[Sequence[float]], impacts: Sequence, t_c: float) -> list:
    """The CG accelerometer's ``C``, omega and ``W`` on the grid around first contact ``t_c``."""
    lo, hi = t_c - PULSE_BEFORE, t_c + PULSE_AFTER
    samples: dict[float, tuple] = {}
    for impact in impacts:
        role = impact.pair.index(vid)
        for s in impact.step_log:
            if s.velocities is not None and lo - 0.05 <= s.t <= hi + 0.05:
                vx, vy, w = s.velocities[role]
                samples[round(s.t, 12)] = (s.t, s.poses[role][2], vx, vy, w, 1.0)
    times = [r[0] for r in rows]
    a = max(0, int(np.searchsorted(times, lo)) - 1)
    b = min(len(rows), int(np.searchsorted(times, hi, side="right")) + 1)
    for r in rows[a:b]:  # a trajectory sample is the state after its whole step: it wins over a step's record
        key = round(r[0], 12)
        impulse = samples[key][5] if key in samples else 0.0
        samples[key] = (r[0], math.radians(r[3]), r[4], r[5], math.radians(r[6]), impulse)
    s = np.array([samples[k] for k in sorted(samples)], dtype=float)
    if len(s) < 2:
        return []
    t, heading, v, w = s[:, 0], s[:, 1], s[:, 2:4], s[:, 4]
    # an impact step's impulse acts at the end of its step, in the pose the step moved the body to
    # (pymunk moves the bodies, then the impact model pushes): its change is turned by the heading
    # then; the road's forces, smooth between trajectory samples, by the heading midway
    mid = np.where(s[1:, 5] > 0.0, heading[1:], 0.5 * (heading[1:] + heading[:-1]))
    dv = np.diff(v, axis=0)
    c, sn = np.cos(mid), np.sin(mid)
    cx = np.concatenate(([0.0], np.cumsum(c * dv[:, 0] + sn * dv[:, 1])))  # R(mid)^T dv, summed
    cy = np.concatenate(([0.0], np.cumsum(-sn * dv[:, 0] + c * dv[:, 1])))
    ww = np.concatenate(([0.0], np.cumsum(0.5 * (w[1:] ** 2 + w[:-1] ** 2) * np.diff(t))))
    n_lo = max(-round(PULSE_BEFORE / PULSE_STEP), math.ceil((t[0] - t_c) / PULSE_STEP - 1e-9))
    n_hi = min(round(PULSE_AFTER / PULSE_STEP), math.floor((t[-1] - t_c) / PULSE_STEP + 1e-9))
    grid = t_c + np.arange(n_lo, n_hi + 1) * PULSE_STEP
    at_contact = [float(np.interp(t_c, t, q)) for q in (cx, cy, ww)]
    columns = (np.interp(grid, t, cx) - at_contact[0], np.interp(grid, t, cy) - at_contact[1],
               np.interp(grid, t, w), np.interp(grid, t, ww) - at_contact[2])
    return np.column_stack((grid, *columns)).round(DECIMALS).tolist()


def precrash_at(record: dict, times: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(speed [m/s], brake fraction, front steer [deg])`` the module read at run times ``times``,
    linear between the record's samples. Before the run's start a vehicle moves at constant
    velocity (recon's approach), so the first sample holds; after the record's end (the first
    impact's separation) the last one does."""
    rows = np.asarray(record["precrash"], dtype=float).reshape(-1, len(PRECRASH_COLUMNS))
    t = np.asarray(times, dtype=float)
    if not len(rows):
        nan = np.full(len(t), math.nan)
        return nan, nan, nan
    return tuple(np.interp(t, rows[:, 0], rows[:, k]) for k in (1, 2, 3))  # type: ignore[return-value]


def module_delta_v(record: dict, module: Sequence[float], t0: float, times: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The delta-V [m/s] the module at ``module`` (body axes, x forward, y left) integrates from run
    time ``t0`` (the recorder's time zero) to ``t0 + times``: ``(longitudinal, lateral)`` in
    recon's body axes (lateral positive to the left). Past the record's end (the run stopped, at
    rest) nothing more changes."""
    rows = np.asarray(record["pulse"], dtype=float).reshape(-1, len(PULSE_COLUMNS))
    t = t0 + np.asarray(times, dtype=float)
    if not len(rows):
        nan = np.full(len(t), math.nan)
        return nan, nan
    grid = rows[:, 0]

    def at(column: int, when):  # type: ignore[no-untyped-def]
        return np.interp(when, grid, rows[:, column])

    rx, ry = float(module[0]), float(module[1])
    dw = at(3, t) - at(3, t0)
    dww = at(4, t) - at(4, t0)
    dvx = at(1, t) - at(1, t0) - dw * ry - rx * dww
    dvy = at(2, t) - at(2, t0) + dw * rx - ry * dww
    return dvx, dvy


def end_of_event(record: dict, module: Sequence[float], t0: float) -> float | None:
    """[s] after ``t0``: Part 563's end of event of the module's pulse (§ 563.5: the moment the
    cumulative delta-V within 20 ms becomes 0.8 km/h or less), once the pulse has begun (its
    delta-V past 0.8 km/h); None if it does not end within the record."""
    rows = np.asarray(record["pulse"], dtype=float).reshape(-1, len(PULSE_COLUMNS))
    if not len(rows):
        return None
    taus = rows[:, 0] - t0
    taus = taus[taus >= 0.0]
    dvx, dvy = module_delta_v(record, module, t0, taus)
    size = np.hypot(dvx, dvy)
    began = np.nonzero(size > END_OF_EVENT_DELTA_V)[0]
    if not len(began):
        return None
    bx, by = module_delta_v(record, module, t0, np.maximum(taus - END_OF_EVENT_WINDOW, 0.0))
    change = np.hypot(dvx - bx, dvy - by)
    for k in range(int(began[0]), len(taus)):
        if taus[k] >= END_OF_EVENT_WINDOW and change[k] <= END_OF_EVENT_DELTA_V:
            return float(taus[k])
    return None
