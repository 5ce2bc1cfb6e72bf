"""Section 1 of a report: the case -- the scene, its files and their sha256, the program's
versions, the settings and every vehicle's inputs with their units and sources."""

from __future__ import annotations

import math

import numpy as np

from recon.presentation.report.folder import CaseFolder
from recon.presentation.report.html import Units, esc, heading_quantity, note, quantity, table

__all__ = ["case_section"]

#: what each source tag says (a vehicle file's name is shown as it is)
SOURCE_TEXT = {
    "default": "the format's default (README, scene table)",
    "estimated": "estimated by recon: the yaw inertia of a uniform plate of the vehicle's mass and outline",
    "placement": "computed by [placement] so that the bodies touch at first contact",
    "derived": "follows from other inputs",
    "command line": "set on the command line, overriding the scene",
}


def _tag(source: str) -> str:
    if source == "scene":
        return ""
    cls = source if source in SOURCE_TEXT else "file"
    title = SOURCE_TEXT.get(source, f"from the vehicle file {source}")
    return f'<span class="tag {esc(cls)}" title="{esc(title)}">{esc(source)}</span>'


def _plain(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_plain(v)}" for k, v in value.items())
    return str(value)


def _subtable(values: dict, units: dict[str, str]) -> str:
    """``duration 2 s, reaction_time 1.5 s`` of an after_impact or pre_impact table."""
    parts = []
    for key, value in values.items():
        if key == "inputs":
            parts.append(f"inputs: {len(value)} rows")
            continue
        unit = units.get(key, "")
        parts.append(f"{esc(key)} {esc(_plain(value))}{('&nbsp;' + esc(unit)) if unit else ''}")
    return ", ".join(parts) or "as the scene's"


def _stiffness(value: object) -> str:
    """The crush stiffness as ``result.json`` records it (:func:`recon.scene.provenance.stiffness_record`):
    the paper's k, CRASH3's A and B, or either per face."""
    if isinstance(value, (int, float)):
        return quantity(value / 1e3, ".0f", "kN/m²", si=value)
    if not isinstance(value, dict):
        return esc(str(value))
    if set(value) == {"A", "B"}:
        return (f"A {quantity(value['A'] / 1e3, '.1f', 'kN/m', si=value['A'])}, "
                f"B {quantity(value['B'] / 1e3, '.0f', 'kN/m²', si=value['B'])}")
    return "; ".join(f"{esc(face)}: {_stiffness(v)}" for face, v in value.items())


def _axles(axles: list) -> str:
    """``+1.10 m, 2.05 m, steered; -2.60 m, 1.85 m, dual`` (one line per axle)."""
    parts = []
    for a in axles:
        kind = ", steered" if a.get("steered") else (", dual" if a.get("dual") else "")
        parts.append(f"{quantity(a['x'], '+.2f', 'm')}, {quantity(a['track'], '.2f', 'm')}{esc(kind)}")
    return "<br>".join(parts)


def _hitch(h: dict) -> str:
    """``tractor: pin at (-2.10, 0.00) m on it, kingpin (5.21, 0.00) m; stop +-85 deg``."""
    def point(p: list) -> str:
        return f"({quantity(p[0], '.2f', 'm', shown=False)}, {quantity(p[1], '.2f', 'm', shown=False)})&nbsp;m"

    text = (f"{esc(h['to'])}: its coupling point {point(h['at'])}, this vehicle's kingpin {point(h['kingpin'])}; "
            f"stop ±{quantity(h['articulation_limit_deg'], 'g', 'deg')}")
    if h.get("articulation_deg"):
        text += f"; articulation at t = 0 {quantity(h['articulation_deg'], '.1f', 'deg')}"
    if h.get("release_force") is not None:
        text += f"; releases above {quantity(h['release_force'] / 1e3, '.1f', 'kN', si=h['release_force'])}"
    return text


_PRE_UNITS = {"duration": "s", "distance": "m", "reaction_time": "s", "brake_lag": "s", "deceleration_g": "g",
              "steer_deg": "deg"}
_AFTER_UNITS = {"steer_deg": "deg", "drag": "g", "jam_distance": "m"}

#: rows of the inputs table: (key, label, formatter(value, units) -> html)
_ROWS = (
    ("mass", "mass", lambda v, u: quantity(v, ".0f", "kg")),
    ("yaw_inertia", "yaw inertia", lambda v, u: quantity(v, ".0f", "kg m²")),
    ("length", "length", lambda v, u: quantity(v, ".2f", "m")),
    ("width", "width", lambda v, u: quantity(v, ".2f", "m")),
    ("outline", "outline", lambda v, u: "rectangle" if v == 4 else f"{int(v)} points"),
    ("stiffness", "crush stiffness", lambda v, u: _stiffness(v)),
    ("position", "CG position at t = 0", lambda v, u: f"({quantity(v[0], '.2f', 'm', shown=False)}, {quantity(v[1], '.2f', 'm', shown=False)})&nbsp;m"),
    ("heading_deg", "heading at t = 0", lambda v, u: heading_quantity(v, q="heading")),
    ("speed", "speed at t = 0", lambda v, u: u.speed(v)),
    ("velocity", "velocity at t = 0", lambda v, u: u.velocity(v[0], v[1])),
    ("yaw_rate_deg_s", "yaw rate at t = 0", lambda v, u: quantity(v, ".1f", "deg/s")),
    ("wheelbase", "wheelbase", lambda v, u: quantity(v, ".2f", "m")),
    ("track_front", "front track", lambda v, u: quantity(v, ".2f", "m")),
    ("track_rear", "rear track", lambda v, u: quantity(v, ".2f", "m")),
    ("cg_to_front_axle", "CG behind the front axle", lambda v, u: quantity(v, ".2f", "m")),
    ("axles", "axles (x ahead of the CG, track)", lambda v, u: _axles(v)),
    ("hitch", "towed by", lambda v, u: _hitch(v)),
    ("cg_height", "CG height", lambda v, u: quantity(v, ".2f", "m")),
    ("roll_share_front", "front share of roll transfer", lambda v, u: quantity(v, ".2f", "")),
    ("wheels", "wheels", lambda v, u: esc(_plain(v))),
    ("rolling_resistance", "rolling resistance", lambda v, u: quantity(v, ".3f", "")),
    ("steer_deg", "front steer", lambda v, u: quantity(v, ".1f", "deg")),
    ("tire_model", "tire model", lambda v, u: esc(v)),
    ("tire_params", "tire parameters", lambda v, u: esc(_plain(v))),
    ("inputs", "driver inputs", lambda v, u: f"{int(v)} rows"),
    ("pre_impact", "before first contact", lambda v, u: _subtable(v, _PRE_UNITS)),
    ("after_impact", "after the impact", lambda v, u: _subtable(v, _AFTER_UNITS)),
)


def inputs_table(result: dict, units: Units) -> str:
    """Every vehicle's inputs, one column per vehicle, each value tagged with its source."""
    vids = sorted(result["vehicles"])
    records = {vid: result["vehicles"][vid].get("inputs") for vid in vids}
    if not all(records.values()):
        return note("The inputs are not recorded in this result.json (written by an older recon): see the scene "
                    "file named above.")
    rows = []
    for key, label, fmt in _ROWS:
        if not any(key in r["values"] for r in records.values()):  # type: ignore[union-attr]
            continue
        cells = [f'{esc(label)}<span class="key">{esc(key)}</span>']
        for vid in vids:
            rec = records[vid]
            if key in rec["values"]:  # type: ignore[index]
                cells.append(fmt(rec["values"][key], units) + _tag(rec["sources"].get(key, "scene")))  # type: ignore[index]
            else:
                cells.append('<span class="note">–</span>')
        rows.append(cells)
    used = sorted({s for r in records.values() for s in r["sources"].values()} - {"scene"})  # type: ignore[union-attr]
    legend = "; ".join(f"{_tag(s)} {esc(SOURCE_TEXT.get(s, 'from this vehicle file'))}" for s in used)
    pre = any("pre_impact" in r["values"] for r in records.values())  # type: ignore[union-attr]
    when = (" t = 0 is first contact: a vehicle with a phase before it starts earlier, from the state the run "
            "computes backwards (section 4).") if pre else ""
    return (table(["input", *[esc(v) for v in vids]], rows, cls="inputs") +
            note(f"Values without a tag are written in the scene file.{when}" + (f" {legend}." if legend else "")))


def _doc_value(document: dict | None, table_name: str, key: str) -> object:
    if not isinstance(document, dict):
        return None
    t = document.get(table_name)
    return t.get(key) if isinstance(t, dict) else None


def _setting_source(document: dict | None, table_name: str, key: str, value: object, unit: str = "") -> str:
    """``scene``, ``default`` or ``command line`` (the run's value is not the scene's)."""
    if document is None:
        return "scene"
    written = _doc_value(document, table_name, key)
    if isinstance(written, dict) and isinstance(value, dict):
        return "scene"  # (a table as written, its speeds perhaps with units: as read)
    if written is None:
        from recon.scene import fields as F

        default = F.table(table_name).field(key).default
        return "default" if default == value or (isinstance(value, float) and isinstance(default, (int, float))
                                                 and math.isclose(value, default)) else "command line"
    if isinstance(written, str) and unit:
        from recon.scene.quantity import QuantityError, parse_quantity

        try:
            written = parse_quantity(written, unit)
        except QuantityError:
            return "scene"
    if isinstance(written, (int, float)) and isinstance(value, (int, float)):
        return "scene" if math.isclose(float(written), float(value), rel_tol=1e-12) else "command line"
    return "scene" if written == value else "command line"


def _restitution_cell(value: object, units: Units) -> str:
    """A number, or a speed-dependent law as its rows (closing speed in the report's unit: e)."""
    if isinstance(value, dict):
        rows = ", ".join(f"{units.speed(v)}: {quantity(e, 'g', '')}" for v, e in zip(value["closing_speed"], value["e"]))
        return f"against the closing speed ({rows})"
    return quantity(value, "g", "")  # type: ignore[arg-type]


def settings_table(result: dict, units: Units) -> str:
    """The run's settings, tagged default / command line."""
    s = result["settings"]
    doc = result["scene"].get("document")
    ms = lambda v: quantity(v * 1e3, "g", "ms", si=v)  # noqa: E731
    rows = [
        ("impact model", esc(s.get("impact_model", "")), _setting_source(doc, "impact", "model", s.get("impact_model"))),
        ("impact time step", ms(s["dt_impact"]), _setting_source(doc, "impact", "dt", s["dt_impact"], "s")),
        ("friction between the bodies μ", quantity(s.get("mu"), "g", ""), _setting_source(doc, "impact", "mu", s.get("mu"))),
        ("restitution e (0: plastic)", _restitution_cell(s.get("restitution"), units),
         _setting_source(doc, "impact", "restitution", s.get("restitution"))),
        ("interface lines", quantity(s.get("interface_points"), "d", ""),
         _setting_source(doc, "impact", "interface_points", s.get("interface_points"))),
        ("longest impact", quantity(s.get("max_duration"), "g", "s"),
         _setting_source(doc, "impact", "max_duration", s.get("max_duration"), "s")),
        ("time step outside impacts", ms(s["dt"]), _setting_source(doc, "simulation", "dt", s["dt"], "s")),
        ("output interval", ms(s["output_interval"]),
         _setting_source(doc, "simulation", "output_interval", s["output_interval"], "s")),
        ("longest simulated time", quantity(s["duration"], "g", "s"),
         _setting_source(doc, "simulation", "duration", s["duration"], "s")),
        ("tire-road friction μ", quantity(s.get("road_mu"), "g", ""), _setting_source(doc, "road", "mu", s.get("road_mu"))),
        ("gravity", quantity(s.get("gravity"), "g", "m/s²"), _setting_source(doc, "road", "gravity", s.get("gravity"))),
        ("tire models", esc(", ".join(f"{k}: {v}" for k, v in sorted(s.get("tire_models", {}).items())) or "none"),
         "scene"),
        ("run starts at", quantity(s.get("t_start", 0.0), ".3f", "s"), "scene"),
        ("steps", quantity(s.get("steps"), "d", ""), "scene"),
    ]
    return table(["setting", "value"], [[esc(label), value + _tag(src)] for label, value, src in rows],
                 cls="settings")


def _files(result: dict, folder: CaseFolder) -> str:
    scene = result["scene"]
    rows = [["scene file", f'<span class="mono">{esc(scene.get("path", ""))}</span>',
             f'<span class="mono">{esc(scene.get("sha256") or "– (built in code, or set by the fit)")}</span>']]
    best_fit = folder.path / "best_fit.toml"
    if not scene.get("sha256") and folder.kind == "fit" and best_fit.is_file():
        import hashlib

        rows = [["the best fit's scene", f'<span class="mono">{esc(best_fit)}</span>',
                 f'<span class="mono">{hashlib.sha256(best_fit.read_bytes()).hexdigest()}</span>']]
    elif not scene.get("sha256") and folder.kind == "montecarlo":
        rows = [["the sample's scene", '<span class="note">the scene with evidence below, with the values of the '
                 "sample shown (not written to a file)</span>", "–"]]
    for path, sha in sorted(scene.get("inputs", {}).items()):
        rows.append(["read by the scene", f'<span class="mono">{esc(path)}</span>', f'<span class="mono">{esc(sha)}</span>'])
    source = (folder.fit or folder.summary or {}).get("scene")
    if source and source.get("sha256") and source.get("sha256") != scene.get("sha256"):
        rows.append(["scene with the evidence", f'<span class="mono">{esc(source.get("path", ""))}</span>',
                     f'<span class="mono">{esc(source["sha256"])}</span>'])
        for path, sha in sorted(source.get("inputs", {}).items()):
            rows.append(["read by it", f'<span class="mono">{esc(path)}</span>', f'<span class="mono">{esc(sha)}</span>'])
    rows.append(["this report's data", f'<span class="mono">{esc(folder.path / "result.json")}</span>',
                 f'<span class="mono">{esc(folder.result_sha256)}</span>'])
    return table(["file", "path", "sha256"], rows, cls="files")


def _versions(result: dict) -> str:
    import matplotlib

    from recon.version import __version__

    versions = dict(result["settings"].get("versions", {}))
    cells = ", ".join(f"{esc(k)} {esc(v)}" for k, v in versions.items())
    return note(f"Computed with {cells}. This report: recon {esc(__version__)}, matplotlib "
                f"{esc(matplotlib.__version__)} (pictures drawn from result.json alone).", "lead")


def _what(folder: CaseFolder, units: Units) -> str:
    if folder.kind == "fit":
        fit = folder.fit or {}
        best = ", ".join(f'<span class="mono">{esc(k)}</span> = {units.parameter(k, v, q="best", name=k)}'
                         for k, v in fit["best"].items())
        return (f"This folder is a <b>fit</b> (<span class=\"mono\">recon fit</span>, seed {esc(fit.get('seed'))}): the "
                f"run shown is the best fit, {best}. Its evidence and residuals are in section 4.")
    if folder.kind == "montecarlo":
        s = folder.summary or {}
        shown = s.get("shown") or {}
        values = ", ".join(f'<span class="mono">{esc(k)}</span> = {units.parameter(k, v)}'
                           for k, v in (shown.get("values") or {}).items())
        which = (f"sample {esc(shown['sample'])}" + (f" ({values})" if values else "") + f", {units.text(shown.get('why', ''))}"
                 if shown.get("sample") is not None else units.text(shown.get("why", "the scene as written")))
        return (f"This folder is a <b>Monte Carlo</b> study (<span class=\"mono\">recon montecarlo</span>, "
                f"{esc(s.get('finished'))} of {esc(s.get('samples'))} samples, seed {esc(s.get('seed'))}): the run "
                f"shown in sections 2, 3 and 5 is {which}. The distributions are in section 4.")
    return "This folder is a single run (<span class=\"mono\">recon run</span>)."


def case_section(folder: CaseFolder, units: Units) -> str:
    """The body of section 1."""
    result = folder.result
    parts = [
        f"<p>{_what(folder, units)}</p>",
        _versions(result),
        "<h3>Files</h3>", _files(result, folder),
        "<h3>Settings</h3>", settings_table(result, units),
        "<h3>Vehicles</h3>", inputs_table(result, units),
    ]
    obstacles = result.get("obstacles") or {}
    if obstacles:
        rows = []
        for oid, o in sorted(obstacles.items()):
            pts = np.asarray(o["outline"], dtype=float)
            span = pts.max(axis=0) - pts.min(axis=0)
            centre = pts.mean(axis=0)
            k = o.get("stiffness")
            rows.append([esc(oid), esc(o.get("kind", "")),
                         f"({quantity(float(centre[0]), '.2f', 'm', shown=False)}, {quantity(float(centre[1]), '.2f', 'm', shown=False)})&nbsp;m",
                         f"{quantity(float(span[0]), '.2f', 'm', shown=False)} × {quantity(float(span[1]), '.2f', 'm')}",
                         "rigid" if k is None else quantity(k / 1e3, ".0f", "kN/m²", si=k)])
        parts += ["<h3>Obstacles</h3>", table(["id", "kind", "centre", "extent (x × y)", "stiffness"], rows)]
    zones = (result.get("road") or {}).get("zones") or []
    if zones:
        rows = [[esc(z.get("name") or f"zone {i + 1}"), quantity(z["mu"], "g", ""), f"{len(z['polygon'])} corners"]
                for i, z in enumerate(zones)]
        parts += ["<h3>Friction zones</h3>", table(["zone", "μ", "polygon"], rows)]
    return "".join(parts)
