"""What was found at the scene (``[[evidence]]``) and what is not known (``[unknowns]``).

Evidence entries, one kind each (the key that names it):

``rest = [x, y]`` [m]
    where the vehicle came to rest, optionally with ``rest_heading_deg``;
``passed = [x, y]`` [m]
    a point the vehicle's CG passed through (a tire mark): the distance of the CG path to it;
``impact_point = [x, y]`` [m]
    where the vehicle's first impact began (its first impact point);
``delta_v`` [m/s], ``crushed_area`` [m^2]
    of the vehicle's first impact (``crushed_area`` is the residual area, what an investigator
    measures);
``post_velocity = [vx, vy]`` [m/s]
    the separation velocity, global frame: the vehicle's velocity when its first impact ends
    (the residual is the distance between the two vectors);
``post_yaw_rate_deg_s`` [deg/s]
    the yaw rate when its first impact ends, counter-clockwise positive;
``pdof_deg`` [deg]
    the principal direction of force of its first impact, SAE J224 (in the vehicle's axes, 0 =
    from straight ahead, clockwise positive; :func:`recon.result.crash_metrics.pdof_deg`); the
    residual is wrapped to (-180, 180];
``crush_profile = { face, width, offset, depths }`` [m]
    CRASH3's damage width L, offset D and depths C1..Cn, equally spaced across the width:
    front and rear from the left (``offset`` from the centreline to the damage's centre, positive
    to the right), a side from the rear (``offset`` from the CG, positive forward), the
    convention of the DaCoTA investigation manual (C1 left on a front or rear, at the rear on a
    side). They are compared with the simulated residual depths at the same stations, measured
    square to the original face (:mod:`recon.geometry.crush_profile`); the residual is the root mean
    square of the differences, with the sign of their mean (positive: crushed deeper);
``combined_rest = [x, y]`` [m], with ``vehicles = ["a", "b"]`` instead of ``vehicle``
    where the common CG of those vehicles came to rest (mass-weighted: an engaged pair that slid
    to rest as one, ``[[engaged]]``): the distance of the run's common CG at the end to it. Like
    ``rest``, it is never met while one of them is still moving when the run stops.
``edr = { precrash = "...", pulse = "..." }``
    an event data recorder's download (49 CFR Part 563): the pre-crash table (speed, brake,
    steering) and the crash pulse (delta-V), read from CSV files beside the scene
    (:mod:`recon.scene.edr`) and compared with what the run's recorder would have stored
    (:mod:`recon.result.edr`). It takes no ``tolerance`` or ``std``: its own ``speed_std`` and
    ``delta_v_std_pct`` (Part 563's accuracy by default) set them; its residuals are
    ``ID.edr.speed``, ``ID.edr.service_brake``, ``ID.edr.steering``, ``ID.edr.pulse``,
    ``ID.edr.delta_v_max`` and ``ID.edr.delta_v_max_time`` (:mod:`recon.analysis.residuals`).

Each has a ``tolerance`` (a bound: the evidence is met when the residual is within it) or a
``std`` (a standard deviation: met within two of them); headings take
``heading_tolerance_deg`` or ``heading_std_deg``. The fit minimises the sum of squared
residuals scaled by those (tolerance or std).

Unknowns: ``"dotted.name" = [lo, hi]`` (uniform), ``{uniform = [lo, hi]}``,
``{normal = [mean, std]}`` or ``{triangular = [lo, mode, hi]}``. The dotted names are those of
``recon sweep --set`` (:mod:`recon.scene.overrides`), e.g. ``"vehicles.v1.speed"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from recon.errors import SceneError
from recon.scene.fields import EVIDENCE_KINDS

__all__ = ["Evidence", "Unknown", "read_evidence", "read_unknowns", "EVIDENCE_KINDS", "SIGMA_MET"]

#: evidence given with a standard deviation is met within this many of them
SIGMA_MET = 2.0


@dataclass(frozen=True)
class Evidence:
    """One piece of evidence about one vehicle."""

    vehicle: str
    kind: str  #: one of EVIDENCE_KINDS
    value: tuple  #: (x, y) for positions, (v,) for scalars
    scale: float  #: tolerance or std, same unit as the value
    bounded: bool  #: True: ``scale`` is a tolerance; False: a standard deviation
    heading_deg: float | None = None  #: rest heading, with rest
    heading_scale: float = math.nan  #: [deg]
    note: str = ""
    profile: object = None  #: the CrushProfile of crush_profile evidence (value is then empty)
    recorder: object = None  #: the Recorder of edr evidence (recon.scene.edr; value is then empty)
    #: combined_rest: the vehicles of the common CG (``vehicle`` is then their ids joined by "+")
    vehicles: tuple[str, ...] = ()

    def vehicle_ids(self) -> tuple[str, ...]:
        """The vehicles this evidence is about: ``(vehicle,)``, or those of a combined_rest."""
        return self.vehicles if self.vehicles else (self.vehicle,)

    def label(self) -> str:
        """A short name for tables: ``v1.rest``."""
        return f"{self.vehicle}.{self.kind}"

    def met_within(self) -> float:
        """The residual below which this evidence is met (tolerance, or SIGMA_MET std)."""
        return self.scale if self.bounded else SIGMA_MET * self.scale

    def record(self) -> dict:
        """The entry as plain data for ``fit.json`` and ``summary.json`` (``evidence_entries``):
        ``{label, vehicle, kind, value, unit, tolerance | std, met_within, note}``, with
        ``rest_heading_deg`` and ``heading_met_within_deg`` for a rest heading, ``profile``
        ``{face, width, offset, depths}`` for a crush profile, ``recorder`` ``{precrash, pulse,
        module, speed_std, delta_v_std_pct, time_offset, precrash_offset_max, steering_ratio}``
        (and no tolerance, std or met_within: each of its residual entries has its own) for an
        event data recorder."""
        scale = "tolerance" if self.bounded else "std"
        out = {"label": self.label(), "vehicle": self.vehicle, "kind": self.kind, "value": list(self.value),
               "unit": _KIND_UNITS[self.kind], scale: self.scale, "met_within": self.met_within(), "note": self.note}
        if self.heading_deg is not None:
            out["rest_heading_deg"] = self.heading_deg
            out["heading_met_within_deg"] = self.heading_scale if self.bounded else SIGMA_MET * self.heading_scale
        if self.vehicles:
            out["vehicles"] = list(self.vehicles)
        if self.profile is not None:
            p = self.profile
            out["profile"] = {"face": p.face, "width": p.width, "offset": p.offset, "depths": list(p.depths)}
        if self.recorder is not None:  # its accuracy is its own (speed_std, delta_v_std_pct), per residual entry
            r = self.recorder
            for key in ("std", "tolerance", "met_within"):
                out.pop(key, None)
            out["recorder"] = {"precrash": r.precrash.path if r.precrash else None,
                               "pulse": r.pulse.path if r.pulse else None, "module": list(r.module),
                               "speed_std": r.speed_std, "delta_v_std_pct": r.delta_v_std_pct,
                               "time_offset": r.time_offset, "precrash_offset_max": r.precrash_offset_max,
                               "steering_ratio": r.steering_ratio}
        return out


@dataclass(frozen=True)
class Unknown:
    """A free scene value with its prior."""

    name: str  #: dotted name
    prior: str  #: "uniform" | "normal" | "triangular"
    parameters: tuple  #: (lo, hi) | (mean, std) | (lo, mode, hi)

    @property
    def bounds(self) -> tuple[float, float]:
        """Search bounds: the support, or mean +- 4 std for a normal prior."""
        p = self.parameters
        if self.prior == "normal":
            return (p[0] - 4.0 * p[1], p[0] + 4.0 * p[1])
        if self.prior == "triangular":
            return (p[0], p[2])
        return (p[0], p[1])

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws from the prior."""
        p = self.parameters
        if self.prior == "normal":
            return rng.normal(p[0], p[1], n)
        if self.prior == "triangular":
            if p[0] == p[2]:
                return np.full(n, float(p[0]))
            return rng.triangular(p[0], p[1], p[2], n)
        if p[0] == p[1]:
            return np.full(n, float(p[0]))
        return rng.uniform(p[0], p[1], n)


def _number(path: str, field_name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SceneError(path, field_name, f"must be a finite number, got {value!r}")
    return float(value)


#: the unit of each kind of evidence (its tolerance or std has the same)
_KIND_UNITS = {"rest": "m", "passed": "m", "impact_point": "m", "delta_v": "m/s", "crushed_area": "m^2",
               "post_velocity": "m/s", "post_yaw_rate_deg_s": "deg/s", "pdof_deg": "deg", "crush_profile": "m",
               "combined_rest": "m", "edr": ""}


def read_evidence(data: dict, path: str, vehicle_ids: list[str],
                  outlines: dict | None = None) -> tuple[Evidence, ...]:
    """The ``[[evidence]]`` entries, checked (known vehicle, one kind, a positive scale, bounds).

    ``outlines`` (``{id: body-axes outline}``) lets a crush profile be checked against the
    vehicle it is measured on: its width and its stations must lie on the face.
    """
    from recon.scene import fields as F
    from recon.scene.reader import Doc, did_you_mean, read_number, read_table, type_name

    raw = data.get("evidence", [])
    if not isinstance(raw, list):
        raise SceneError(path, "evidence", "must be an array of tables [[evidence]]")
    out = []
    for i, item in enumerate(raw):
        name = f"evidence[{i}]"
        if not isinstance(item, dict):
            raise SceneError(path, name, f"must be a table, got {type_name(item)}")
        t = Doc(path, name, item)
        v = read_table(t, F.EVIDENCE, skip=("tolerance", "std"))
        group: tuple[str, ...] = ()
        if v["vehicles"] is not None:  # combined_rest (read_table checked that the two come together)
            if v["vehicle"] is not None:
                raise t.error("vehicle", "give vehicle or vehicles, not both (vehicles: the vehicles of a combined_rest)")
            group = v["vehicles"]
            for n, vid in enumerate(group):
                _known(t, "vehicles", vid, vehicle_ids, did_you_mean, n)
            vehicle = "+".join(group)
        else:
            if v["vehicle"] is None:
                raise t.error("vehicle", "missing required key")
            vehicle = v["vehicle"]
            _known(t, "vehicle", vehicle, vehicle_ids, did_you_mean)
        kinds = [k for k in EVIDENCE_KINDS if k in item]
        if len(kinds) != 1:
            raise t.error(None, f"give exactly one of {', '.join(EVIDENCE_KINDS)}"
                          + (f" (got {', '.join(kinds)})" if kinds else ""))
        kind = kinds[0]
        profile = None
        if kind == "edr":
            if "tolerance" in item or "std" in item:
                raise t.error("tolerance" if "tolerance" in item else "std",
                              "not with edr: give its speed_std and delta_v_std_pct in the edr table (Part 563's "
                              "accuracy by default)")
            recorder = _read_recorder(t, item["edr"], path)
            out.append(Evidence(vehicle=vehicle, kind=kind, value=(), scale=1.0, bounded=False, note=v["note"],
                                recorder=recorder))
            continue
        if kind == "crush_profile":
            profile = _read_profile(t, item["crush_profile"], (outlines or {}).get(vehicle))
            value: tuple = ()
        else:
            value = tuple(v[kind]) if isinstance(v[kind], tuple) else (v[kind],)
        if ("tolerance" in item) == ("std" in item):
            raise t.error(None, "give tolerance or std (not both, not neither)")
        key = "tolerance" if "tolerance" in item else "std"
        scale = read_number(t, key, item[key], F.EVIDENCE.field(key), unit=_KIND_UNITS[kind])
        heading, heading_scale = v["rest_heading_deg"], math.nan
        if heading is not None:
            hkey = "heading_tolerance_deg" if v["heading_tolerance_deg"] is not None else "heading_std_deg"
            if v[hkey] is None:
                raise t.error(None, "rest_heading_deg needs heading_tolerance_deg or heading_std_deg")
            heading_scale = v[hkey]
        out.append(Evidence(vehicle=vehicle, kind=kind, value=value, scale=scale, bounded=key == "tolerance",
                            heading_deg=heading, heading_scale=heading_scale, note=v["note"], profile=profile,
                            vehicles=group))
    return tuple(out)


def _known(t, key: str, vehicle: str, vehicle_ids: list[str], did_you_mean,  # type: ignore[no-untyped-def]
           index: int | None = None) -> None:
    """A SceneError unless ``vehicle`` (``key``, or its ``[index]``) is one of the scene's vehicles."""
    if vehicle not in vehicle_ids:
        close = did_you_mean(vehicle, vehicle_ids)
        hint = close if close.startswith(" (") else f"; known: {', '.join(vehicle_ids)}"
        where = t.field(key) + ("" if index is None else f"[{index}]")
        raise SceneError(t.file(key), where, f"unknown vehicle {vehicle!r}{hint}")


def _read_profile(t, raw: dict, outline):  # type: ignore[no-untyped-def]
    """A ``crush_profile`` table, checked against the vehicle's outline when it is known."""
    from recon.geometry.crush_profile import CrushProfile, face_extent
    from recon.scene import fields as F
    from recon.scene.reader import read_table

    sub = t.sub("crush_profile", raw)
    v = read_table(sub, F.CRUSH_PROFILE)
    profile = CrushProfile(face=v["face"], width=v["width"], offset=v["offset"], depths=tuple(v["depths"]))
    if outline is not None:
        lo, hi = face_extent(outline, profile.face)
        if profile.width > hi - lo + 1e-9:
            raise sub.error("width", f"{profile.width:g} m is wider than the vehicle's {profile.face} "
                                     f"({hi - lo:.3g} m)")
        a, b = profile.span()
        if a < lo - 1e-3 or b > hi + 1e-3:
            where = "right of the centreline" if profile.face in ("front", "rear") else "forward of the CG"
            raise sub.error("offset", f"the damage ({a:.3g} .. {b:.3g} m {where}) runs past the vehicle's "
                                      f"{profile.face} ({lo:.3g} .. {hi:.3g} m)")
    return profile


def _read_recorder(t, raw: object, scene_path: str):  # type: ignore[no-untyped-def]
    """An ``edr`` table: its files read (relative to the scene file) and its settings."""
    from recon.scene import fields as F
    from recon.scene.edr import Recorder, read_precrash, read_pulse
    from recon.scene.reader import read_table, type_name

    if not isinstance(raw, dict):
        raise t.error("edr", f"must be a table {{ precrash = \"...\", pulse = \"...\" }}, got {type_name(raw)}")
    sub = t.sub("edr", raw)
    v = read_table(sub, F.EDR)
    if v["precrash"] is None and v["pulse"] is None:
        raise sub.error(None, "give precrash or pulse (or both): the recorder's CSV files")
    precrash = read_precrash(v["precrash"], scene_path) if v["precrash"] is not None else None
    pulse = read_pulse(v["pulse"], scene_path) if v["pulse"] is not None else None
    offset_max = v["precrash_offset_max"]
    if offset_max is None:
        offset_max = precrash.interval if precrash is not None else 0.0
    module = v["module"]
    return Recorder(precrash=precrash, pulse=pulse, module=tuple(module) if module is not None else (0.0, 0.0),
                    speed_std=v["speed_std"], delta_v_std_pct=v["delta_v_std_pct"], time_offset=v["time_offset"],
                    precrash_offset_max=offset_max, steering_ratio=v["steering_ratio"],
                    module_given=module is not None)


def read_unknowns(data: dict, path: str) -> tuple[Unknown, ...]:
    """The ``[unknowns]`` table: dotted names with priors, checked against the scene.

    Each name must resolve in the document as a ``--set`` name does (a known key, an existing
    vehicle id), and name a number; the prior's numbers are read like that key's value (a string
    with a unit is converted, the key's bounds hold for the bounds and the mode, or the mean).
    """
    from recon.scene import fields as F
    from recon.scene.reader import Doc, read_number

    raw = data.get("unknowns", {})
    if not isinstance(raw, dict):
        raise SceneError(path, "unknowns", "must be a table of \"dotted.name\" = prior")
    out = []
    for name, spec in raw.items():
        f = f"unknowns.{name}"
        if isinstance(spec, list):
            prior, params = "uniform", spec
        elif isinstance(spec, dict) and len(spec) == 1:
            prior, params = next(iter(spec.items()))
        else:
            raise SceneError(path, f, "must be [lo, hi] or one of {uniform = [lo, hi]}, {normal = [mean, std]}, "
                                      "{triangular = [lo, mode, hi]}")
        sizes = {"uniform": 2, "normal": 2, "triangular": 3}
        if prior not in sizes:
            raise SceneError(path, f, f"unknown prior {prior!r}; use uniform, normal or triangular")
        if not isinstance(params, list) or len(params) != sizes[prior]:
            raise SceneError(path, f, f"a {prior} prior takes {sizes[prior]} numbers")
        target = _target(data, name, path, f)
        doc = Doc(path, "", {})
        free = F.Field(name, F.NUMBER, "", unit=target.unit if target else "")
        bounded = target if target is not None else free
        spread = F.Field(name, F.NUMBER, "", unit=bounded.unit, ge=0.0)
        p = []
        for j, value in enumerate(params):
            as_std = prior == "normal" and j == 1
            p.append(read_number(doc, name, value, spread if as_std else bounded, f"{f}[{j}]"))
        if prior == "uniform" and not p[0] <= p[1]:
            raise SceneError(path, f, f"bounds must be [lo, hi] with lo <= hi, got {p}")
        if prior == "triangular" and not p[0] <= p[1] <= p[2]:
            raise SceneError(path, f, f"must be [lo, mode, hi] in order, got {p}")
        out.append(Unknown(name=name, prior=prior, parameters=tuple(p)))
    return tuple(out)


def _target(data: dict, name: str, path: str, label: str):  # type: ignore[no-untyped-def]
    """The declared field an unknown's dotted name sets (None: a free key such as a tire parameter)."""
    from recon.scene import fields as F
    from recon.scene.overrides import resolve

    try:
        target = resolve(data, name, path)
    except SceneError as err:
        raise SceneError(path, label, err.reason) from None
    if target is not None and target.kind not in (F.NUMBER, F.POINT, F.STIFFNESS, F.RESTITUTION):
        raise SceneError(path, label, f"names {target.key!r}, which is not a number; an unknown must be a number")
    return target
