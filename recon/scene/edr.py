"""An event data recorder's download as evidence: its two CSV tables read and checked.

A recorder (the airbag control module's EDR, 49 CFR Part 563) is downloaded with a tool such as
Bosch's CDR, whose report prints its tables; recon reads them as two CSV files beside the scene,
units in the column names as recon's own CSV files write them, ``#`` lines as comments:

pre-crash (``precrash``)
    ``time_s`` (<= 0, relative to the recorder's time zero; Part 563 Table I: -5.0 to 0 s at
    2 Hz, and from the 2024 amendment -20 to 0 s at 10 Hz, 89 FR 102810), one speed column
    ``speed_kmh`` | ``speed_mph`` | ``speed_m_s`` ("speed, vehicle indicated", 0 to 200 km/h),
    and optionally ``accelerator_pct`` (0 to 100), ``service_brake`` and ``abs_active`` (``on`` /
    ``off`` or ``1`` / ``0``) and ``steering_deg``: the steering-wheel angle, -250 deg clockwise
    to 250 deg counter-clockwise (Part 563 Table III), so **counter-clockwise, a turn to the left,
    is positive**, the sense of recon's ``steer_deg``;
crash pulse (``pulse``)
    ``time_ms`` (>= 0, 0 to 300 ms), ``delta_v_longitudinal_kmh`` (or ``_mph``, ``_m_s``) and
    optionally ``delta_v_lateral_kmh`` (or ``_mph``, ``_m_s``), each -100 to 100 km/h (Table
    III). The CDR prints them in the vehicle axes of SAE J670: x forward, **y to the right**.
    recon's body y points to the left: the lateral delta-V is turned into recon's axes here, once,
    where it is read (:attr:`CrashPulse.lateral` is positive to the left); nothing downstream
    knows J670.

Every fault is one line naming the file and, where there is one, the row (1-based among the
data rows, with the file's line) and the column: a file that is missing or empty, a column that
is unknown or in an unknown unit, a cell that is not a number or not on/off, times that do not
increase, a sample outside Part 563's ranges.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
from dataclasses import dataclass
from pathlib import Path

from recon.errors import SceneError
from recon.scene.files import FileProblem, read_regular_file

__all__ = ["PreCrash", "CrashPulse", "Recorder", "read_precrash", "read_pulse", "SPEED_UNITS", "RANGES",
           "MAX_RECORDER_FILE_BYTES", "DEFAULT_PRECRASH_INTERVAL"]

#: the largest recorder file read [bytes] (a table of a few hundred rows is a few kB)
MAX_RECORDER_FILE_BYTES = 1 << 20
#: [m/s] per unit of a column's suffix
SPEED_UNITS = {"kmh": 1.0 / 3.6, "mph": 0.44704, "m_s": 1.0}
#: how each suffix is shown
UNIT_TEXT = {"kmh": "km/h", "mph": "mph", "m_s": "m/s"}
#: [s] Part 563's pre-crash sample interval (2 Hz), used when a file has a single row
DEFAULT_PRECRASH_INTERVAL = 0.5
#: Part 563's ranges (Table III minimum ranges; the pre-crash window of Table I as amended in 2024),
#: SI: (lo, hi, how the message says it)
RANGES = {
    "time_s": (-20.0, 0.0, "-20 .. 0 s"),
    "time_ms": (0.0, 0.3, "0 .. 300 ms"),
    "speed": (0.0, 200.0 / 3.6, "0 .. 200 km/h"),
    "accelerator_pct": (0.0, 100.0, "0 .. 100 %"),
    "steering_deg": (-250.0, 250.0, "-250 (clockwise) .. 250 deg (counter-clockwise)"),
    "delta_v": (-100.0 / 3.6, 100.0 / 3.6, "-100 .. 100 km/h"),
}
PRECRASH_COLUMNS = ("time_s", "speed_kmh", "speed_mph", "speed_m_s", "accelerator_pct", "service_brake",
                    "abs_active", "steering_deg")
PULSE_COLUMNS = ("time_ms",) + tuple(f"delta_v_{axis}_{u}" for axis in ("longitudinal", "lateral") for u in SPEED_UNITS)
_ON = {"on": True, "1": True, "off": False, "0": False}


@dataclass(frozen=True)
class PreCrash:
    """The pre-crash table, SI (times in s relative to the recorder's time zero, speeds in m/s)."""

    path: str  #: as the scene writes it
    file: str  #: as read (the scene's folder joined), for messages
    sha256: str
    time: tuple[float, ...]  #: [s] <= 0, increasing
    speed: tuple[float, ...]  #: [m/s] "speed, vehicle indicated"
    speed_unit: str  #: the file's unit, "km/h" | "mph" | "m/s" (how to show it)
    accelerator_pct: tuple[float, ...] | None = None
    service_brake: tuple[bool, ...] | None = None
    abs_active: tuple[bool, ...] | None = None
    steering_deg: tuple[float, ...] | None = None  #: steering wheel, counter-clockwise (left) positive

    @property
    def interval(self) -> float:
        """[s] the sample interval: the smallest step between rows (Part 563's 0.5 s for one row)."""
        if len(self.time) < 2:
            return DEFAULT_PRECRASH_INTERVAL
        return min(b - a for a, b in zip(self.time, self.time[1:]))


@dataclass(frozen=True)
class CrashPulse:
    """The crash-pulse table, SI, in recon's body axes (x forward, y **left**)."""

    path: str
    file: str
    sha256: str
    time: tuple[float, ...]  #: [s] >= 0 from the recorder's time zero, increasing
    longitudinal: tuple[float, ...]  #: [m/s] x forward
    lateral: tuple[float, ...] | None  #: [m/s] recon's y, to the left (the file's J670 y to the right, negated)
    unit: str  #: the longitudinal column's unit in the file ("km/h" | "mph" | "m/s")

    @property
    def interval(self) -> float:
        """[s] the sample interval (Part 563: 10 ms)."""
        if len(self.time) < 2:
            return 0.01
        return min(b - a for a, b in zip(self.time, self.time[1:]))


@dataclass(frozen=True)
class Recorder:
    """An ``edr = { ... }`` evidence entry: the files read and the settings of the comparison."""

    precrash: PreCrash | None
    pulse: CrashPulse | None
    module: tuple[float, float]  #: [m] body axes (x forward, y left)
    speed_std: float  #: [m/s]
    delta_v_std_pct: float  #: [%] of the recorded maximum delta-V
    time_offset: float  #: [s] the recorder's time zero minus first contact
    precrash_offset_max: float  #: [s] the asynchronous offset lies in [-this, 0]
    steering_ratio: float  #: steering-wheel angle / front-wheel steer angle
    module_given: bool = False  #: False: the default, the CG

    def files(self) -> dict[str, str]:
        """``{path as written: sha256}`` of the files read (the scene's ``inputs``)."""
        return {f.path: f.sha256 for f in (self.precrash, self.pulse) if f is not None}


def _read_text(written: str, scene_path: str) -> tuple[str, str, str]:
    """``(file as read, text, sha256)``; SceneError naming the file if it cannot be used."""
    file = str(Path(scene_path).parent / written)
    try:
        raw = read_regular_file(file, MAX_RECORDER_FILE_BYTES)
    except FileProblem as err:
        reason = err.reason
        if reason == "not found":
            reason = f"not found (relative paths start at the scene file's folder, {scene_path})"
        raise SceneError(file, "file", reason) from None
    try:
        text = raw.decode("utf-8-sig")  # a CSV export may begin with a byte-order mark
    except UnicodeDecodeError:
        raise SceneError(file, "file", "is not UTF-8 text (a CSV file is expected)") from None
    return file, text, hashlib.sha256(raw).hexdigest()


def _table(file: str, text: str) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and the data rows ``(line number, cells)`` of a CSV text with ``#`` comments."""
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise SceneError(file, "file", "is empty: no header row and no data (only comments or blank lines)")
    parsed = list(csv.reader(io.StringIO("\n".join(line for _, line in lines))))
    header = [c.strip() for c in parsed[0]]
    rows = [(n, [c.strip() for c in cells]) for (n, _), cells in zip(lines[1:], parsed[1:])]
    if not rows:
        raise SceneError(file, "file", f"has a header ({', '.join(header)}) but no data rows")
    for n, (line, cells) in enumerate(rows, start=1):
        if len(cells) != len(header):
            raise SceneError(file, f"row {n} (line {line})",
                             f"has {len(cells)} cells, the header {len(header)} ({', '.join(header)})")
    return header, rows


def _columns(file: str, header: list[str], known: tuple[str, ...]) -> dict[str, int]:
    """``{column: index}``; an unknown column (or an unknown unit of a known quantity) is an error."""
    from recon.scene.reader import did_you_mean

    out: dict[str, int] = {}
    for k, name in enumerate(header):
        if name in out:
            raise SceneError(file, f"column {name!r}", "is given twice")
        if name not in known:
            for base in ("speed", "delta_v_longitudinal", "delta_v_lateral"):
                if name.startswith(base + "_"):
                    raise SceneError(file, f"column {name!r}", "unknown unit; give " + " | ".join(
                        f"{base}_{u}" for u in SPEED_UNITS) + " (km/h, mph or m/s)")
            raise SceneError(file, f"column {name!r}", "unknown column" + did_you_mean(name, list(known))
                             + f"; the columns read are {', '.join(known)}")
        out[name] = k
    return out


def _number(file: str, n: int, line: int, column: str, cell: str) -> float:
    try:
        value = float(cell)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or not cell:
        raise SceneError(file, f"row {n} (line {line}), {column}", f"must be a number, got {cell!r}")
    return value


def _switch(file: str, n: int, line: int, column: str, cell: str) -> bool:
    state = _ON.get(cell.lower())
    if state is None:
        raise SceneError(file, f"row {n} (line {line}), {column}", f"must be on or off (or 1 or 0), got {cell!r}")
    return state


def _in_range(file: str, n: int, line: int, column: str, value: float, quantity: str, shown: str) -> None:
    lo, hi, text = RANGES[quantity]
    if not lo - 1e-9 * max(1.0, abs(lo)) <= value <= hi + 1e-9 * max(1.0, abs(hi)):
        raise SceneError(file, f"row {n} (line {line}), {column}",
                         f"{shown} is outside Part 563's range {text}")


def _increasing(file: str, rows: list[tuple[int, list[str]]], times: list[float], column: str) -> None:
    for n in range(1, len(times)):
        if not times[n] > times[n - 1]:
            raise SceneError(file, f"row {n + 1} (line {rows[n][0]}), {column}",
                             f"times must increase: {times[n]:g} after {times[n - 1]:g} (is the file sorted?)")


def _speed_column(file: str, cols: dict[str, int], base: str, required: bool) -> tuple[str, str] | None:
    """``(column, unit suffix)`` of the one column of a speed quantity, or None."""
    given = [f"{base}_{u}" for u in SPEED_UNITS if f"{base}_{u}" in cols]
    if len(given) > 1:
        raise SceneError(file, f"column {given[1]!r}", f"give one {base} column, got {', '.join(given)}")
    if not given:
        if required:
            raise SceneError(file, "header", f"missing the {base} column: " + " | ".join(
                f"{base}_{u}" for u in SPEED_UNITS))
        return None
    return given[0], given[0][len(base) + 1:]


def read_precrash(written: str, scene_path: str) -> PreCrash:
    """The pre-crash CSV named ``written`` (relative to the scene file ``scene_path``)."""
    file, text, sha = _read_text(written, scene_path)
    header, rows = _table(file, text)
    cols = _columns(file, header, PRECRASH_COLUMNS)
    if "time_s" not in cols:
        raise SceneError(file, "header", "missing the time_s column (seconds, <= 0)")
    speed_col, suffix = _speed_column(file, cols, "speed", True)  # type: ignore[misc]
    times, speeds = [], []
    optional: dict[str, list] = {k: [] for k in ("accelerator_pct", "service_brake", "abs_active", "steering_deg")
                                 if k in cols}
    for n, (line, cells) in enumerate(rows, start=1):
        t = _number(file, n, line, "time_s", cells[cols["time_s"]])
        _in_range(file, n, line, "time_s", t, "time_s", f"{t:g} s")
        raw = _number(file, n, line, speed_col, cells[cols[speed_col]])
        v = raw * SPEED_UNITS[suffix]
        _in_range(file, n, line, speed_col, v, "speed", f"{raw:g} {UNIT_TEXT[suffix]}")
        times.append(t)
        speeds.append(v)
        for key in optional:
            cell = cells[cols[key]]
            if key in ("service_brake", "abs_active"):
                optional[key].append(_switch(file, n, line, key, cell))
            else:
                value = _number(file, n, line, key, cell)
                _in_range(file, n, line, key, value, key, f"{value:g}{' %' if key == 'accelerator_pct' else ' deg'}")
                optional[key].append(value)
    _increasing(file, rows, times, "time_s")
    return PreCrash(path=written, file=file, sha256=sha, time=tuple(times), speed=tuple(speeds),
                    speed_unit=UNIT_TEXT[suffix], **{k: tuple(v) for k, v in optional.items()})


def read_pulse(written: str, scene_path: str) -> CrashPulse:
    """The crash-pulse CSV named ``written``: its lateral delta-V turned from J670 (y right) into
    recon's body axes (y left), here and only here."""
    file, text, sha = _read_text(written, scene_path)
    header, rows = _table(file, text)
    cols = _columns(file, header, PULSE_COLUMNS)
    if "time_ms" not in cols:
        raise SceneError(file, "header", "missing the time_ms column (milliseconds, >= 0)")
    long_col, long_suffix = _speed_column(file, cols, "delta_v_longitudinal", True)  # type: ignore[misc]
    lateral = _speed_column(file, cols, "delta_v_lateral", False)
    times, along, across = [], [], []
    for n, (line, cells) in enumerate(rows, start=1):
        ms = _number(file, n, line, "time_ms", cells[cols["time_ms"]])
        _in_range(file, n, line, "time_ms", ms / 1e3, "time_ms", f"{ms:g} ms")
        times.append(ms / 1e3)
        raw = _number(file, n, line, long_col, cells[cols[long_col]])
        _in_range(file, n, line, long_col, raw * SPEED_UNITS[long_suffix], "delta_v",
                  f"{raw:g} {UNIT_TEXT[long_suffix]}")
        along.append(raw * SPEED_UNITS[long_suffix])
        if lateral is not None:
            col, suffix = lateral
            raw = _number(file, n, line, col, cells[cols[col]])
            _in_range(file, n, line, col, raw * SPEED_UNITS[suffix], "delta_v", f"{raw:g} {UNIT_TEXT[suffix]}")
            across.append(0.0 - raw * SPEED_UNITS[suffix])  # SAE J670's y points right, recon's left
    _increasing(file, rows, times, "time_ms")
    return CrashPulse(path=written, file=file, sha256=sha, time=tuple(times), longitudinal=tuple(along),
                      lateral=tuple(across) if lateral is not None else None, unit=UNIT_TEXT[long_suffix])
