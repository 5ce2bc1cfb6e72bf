"""What was found at the scene (``[[evidence]]``) and what is not known (``[unknowns]``).

Evidence entries, one kind each (the key that names it):

``rest = [x, y]`` [m]
    where the vehicle came to rest, optionally with ``rest_heading_deg``;
``passed = [x, y]`` [m]
    a point the vehicle's CG passed through (a tire mark): the distance of the CG path to it;
``impact_point = [x, y]`` [m]
    where the vehicle's first impact began (its first impact point);
``delta_v`` [m/s], ``crushed_area`` [m^2]
    of the vehicle's first impact.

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

__all__ = ["Evidence", "Unknown", "read_evidence", "read_unknowns", "EVIDENCE_KINDS", "SIGMA_MET"]

EVIDENCE_KINDS = ("rest", "passed", "impact_point", "delta_v", "crushed_area")
_EVIDENCE_KEYS = ("vehicle", "rest_heading_deg", "tolerance", "std", "heading_tolerance_deg", "heading_std_deg",
                  "note") + EVIDENCE_KINDS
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

    def label(self) -> str:
        """A short name for tables: ``v1.rest``."""
        return f"{self.vehicle}.{self.kind}"

    def met_within(self) -> float:
        """The residual below which this evidence is met (tolerance, or SIGMA_MET std)."""
        return self.scale if self.bounded else SIGMA_MET * self.scale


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


def _point(path: str, field_name: str, value: object) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise SceneError(path, field_name, f"must be an array [x, y] of two numbers, got {value!r}")
    return (_number(path, f"{field_name}[0]", value[0]), _number(path, f"{field_name}[1]", value[1]))


def read_evidence(data: dict, path: str, vehicle_ids: list[str]) -> tuple[Evidence, ...]:
    """The ``[[evidence]]`` entries, checked (known vehicle, one kind, a positive scale)."""
    import difflib

    raw = data.get("evidence", [])
    if not isinstance(raw, list):
        raise SceneError(path, "evidence", "must be an array of tables [[evidence]]")
    out = []
    for i, item in enumerate(raw):
        name = f"evidence[{i}]"
        if not isinstance(item, dict):
            raise SceneError(path, name, "must be a table")
        for key in item:
            if key not in _EVIDENCE_KEYS:
                close = difflib.get_close_matches(key, _EVIDENCE_KEYS, n=1)
                raise SceneError(path, f"{name}.{key}", "unknown key" + (f" (did you mean {close[0]!r}?)" if close else ""))
        vehicle = item.get("vehicle")
        if vehicle not in vehicle_ids:
            close = difflib.get_close_matches(str(vehicle), vehicle_ids, n=1)
            raise SceneError(path, f"{name}.vehicle", f"unknown vehicle {vehicle!r}"
                             + (f" (did you mean {close[0]!r}?)" if close else f"; known: {', '.join(vehicle_ids)}"))
        kinds = [k for k in EVIDENCE_KINDS if k in item]
        if len(kinds) != 1:
            raise SceneError(path, name, f"give exactly one of {', '.join(EVIDENCE_KINDS)}"
                             + (f" (got {', '.join(kinds)})" if kinds else ""))
        kind = kinds[0]
        if kind in ("rest", "passed", "impact_point"):
            value = _point(path, f"{name}.{kind}", item[kind])
        else:
            value = (_number(path, f"{name}.{kind}", item[kind]),)
        if ("tolerance" in item) == ("std" in item):
            raise SceneError(path, name, "give tolerance or std (not both, not neither)")
        key = "tolerance" if "tolerance" in item else "std"
        scale = _number(path, f"{name}.{key}", item[key])
        if scale <= 0.0:
            raise SceneError(path, f"{name}.{key}", f"must be > 0, got {item[key]!r}")
        heading = heading_scale = None
        if "rest_heading_deg" in item:
            if kind != "rest":
                raise SceneError(path, f"{name}.rest_heading_deg", "only with rest")
            heading = _number(path, f"{name}.rest_heading_deg", item["rest_heading_deg"])
            hkey = "heading_tolerance_deg" if "heading_tolerance_deg" in item else "heading_std_deg"
            if hkey not in item:
                raise SceneError(path, name, "rest_heading_deg needs heading_tolerance_deg or heading_std_deg")
            heading_scale = _number(path, f"{name}.{hkey}", item[hkey])
            if heading_scale <= 0.0:
                raise SceneError(path, f"{name}.{hkey}", f"must be > 0, got {item[hkey]!r}")
        out.append(Evidence(vehicle=vehicle, kind=kind, value=value, scale=scale, bounded=key == "tolerance",
                            heading_deg=heading, heading_scale=math.nan if heading_scale is None else heading_scale,
                            note=str(item.get("note", ""))))
    return tuple(out)


def read_unknowns(data: dict, path: str) -> tuple[Unknown, ...]:
    """The ``[unknowns]`` table: dotted names with priors (the names are checked by the caller)."""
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
        p = tuple(_number(path, f, v) for v in params)
        if prior == "uniform" and not p[0] <= p[1]:
            raise SceneError(path, f, f"bounds must be [lo, hi] with lo <= hi, got {list(p)}")
        if prior == "normal" and not p[1] >= 0.0:
            raise SceneError(path, f, f"std must be >= 0, got {p[1]}")
        if prior == "triangular" and not p[0] <= p[1] <= p[2]:
            raise SceneError(path, f, f"must be [lo, mode, hi] in order, got {list(p)}")
        out.append(Unknown(name=name, prior=prior, parameters=p))
    return tuple(out)
