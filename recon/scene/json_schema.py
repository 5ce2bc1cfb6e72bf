"""The JSON Schema (draft 2020-12) of scene files and vehicle files, derived from :mod:`recon.scene.fields`.

TOML editors that read JSON Schema (taplo, and Even Better TOML in VS Code, which uses it)
complete keys, show each key's doc and check types, choices and bounds as a file is typed.
``recon schema`` prints it; see the README for pointing an editor at it.

The schema checks what one key can say alone: its type, choices, fixed bounds (in SI, for plain
numbers), required keys and unknown keys. A number may also be a string with a unit
(``"50 km/h"``): the schema checks its form, the loader its dimension and bounds. Rules between
keys (``wheelbase <= length``, ``speed`` or ``velocity``, ``[placement]`` geometry) are the
loader's alone. JSON has no ``nan`` or ``inf``; a TOML ``nan`` fails the schema's number type.
"""

from __future__ import annotations

from typing import Any

from recon.scene import fields as F
from recon.scene.fields import Derived, Field, Table
from recon.scene.quantity import QUANTITY_PATTERN

__all__ = ["scene_schema", "vehicle_schema", "SCHEMA_DRAFT"]

SCHEMA_DRAFT = "https://json-schema.org/draft/2020-12/schema"

_QUANTITY = {"$ref": "#/$defs/quantity"}


def _bounds(f: Field) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for op, key in (("ge", "minimum"), ("gt", "exclusiveMinimum"), ("le", "maximum"), ("lt", "exclusiveMaximum")):
        bound = getattr(f, op)
        if bound is not None and not isinstance(bound, str):  # bounds naming another key: the loader's
            out[key] = bound
    if f.abs_le is not None:
        out["minimum"], out["maximum"] = -f.abs_le, f.abs_le
    return out


def _number(f: Field) -> dict[str, Any]:
    return {"anyOf": [{"type": "number", **_bounds(f)}, _QUANTITY]}


def _point(f: Field) -> dict[str, Any]:
    return {"type": "array", "minItems": 2, "maxItems": 2, "items": _number(f)}


def _wheel_state() -> dict[str, Any]:
    return {"anyOf": [{"enum": list(F.WHEEL_STATES)}, {"type": "number", "minimum": 0.0, "maximum": 1.0}, _QUANTITY]}


def _description(f: Field) -> str:
    parts = [f.doc] if f.doc else []
    unit = F.UNIT_TEXT.get(f.unit, f.unit)
    if f.kind in (F.NUMBER, F.POINT, F.POINTS, F.OUTLINE, F.NUMBERS, F.STIFFNESS) and unit != "-":
        parts.append(f"[{unit}]")
    if f.required:
        parts.append("required")
    elif f.default_text or isinstance(f.default, Derived):
        parts.append(f"default: {f.default_text or f.default.text}")
    elif f.default is not None:
        parts.append(f"default: {f.default!r}" if not isinstance(f.default, bool) else
                     f"default: {str(f.default).lower()}")
    if f.requires:
        parts.append(f"only with {' or '.join((f.requires,) + f.requires_alternatives)}")
    return "; ".join(p for p in parts if p)


def _value(f: Field) -> dict[str, Any]:
    kind = f.kind
    if kind == F.NUMBER:
        out = _number(f)
    elif kind == F.INTEGER:
        out = {"type": "integer", **_bounds(f)}
    elif kind == F.STRING:
        out = {"type": "string", **({"pattern": r"\S"} if f.nonempty else {})}
    elif kind == F.CHOICE:
        out = {"enum": list(f.choices)}
    elif kind == F.BOOL:
        out = {"type": "boolean"}
    elif kind == F.POINT:
        out = _point(f)
    elif kind in (F.POINTS, F.OUTLINE):
        out = {"type": "array", "items": _point(f), "minItems": f.min_items}
        if f.max_items:
            out["maxItems"] = f.max_items
    elif kind == F.ROWS:
        # [t, steer_deg, brake]: each column's bounds are the loader's (prefixItems would need a 2020-12 reader)
        row = {"type": "array", "items": {"anyOf": [{"type": "number"}, _QUANTITY]}, "minItems": 3, "maxItems": 3}
        out = {"type": "array", "items": row, "minItems": max(1, f.min_items), "maxItems": f.max_items}
    elif kind == F.WHEEL_STATE:
        out = _wheel_state()
    elif kind == F.WHEELS:
        out = {"anyOf": [_wheel_state(), _table(F.WHEEL_TABLE)]}
    elif kind == F.STIFFNESS:
        crash3 = _table(F.TABLES[f.table])
        crash3["required"] = ["A", "B"]
        face = {"anyOf": [_number(f), crash3]}
        faces = {"type": "object", "description": "per face: front, rear and side (or left and right)",
                 "properties": {k: face for k in F.STIFFNESS_FACES}, "additionalProperties": False,
                 "required": ["front", "rear"]}
        out = {"anyOf": [_number(f), crash3, faces]}
    elif kind == F.RESTITUTION:
        law = _table(F.TABLES[f.table])
        law["required"] = ["closing_speed", "e"]
        out = {"anyOf": [_number(f), law]}
    elif kind == F.NUMBERS:
        out = {"type": "array", "items": _number(f), "minItems": f.min_items}
        if f.max_items:
            out["maxItems"] = f.max_items
    elif kind == F.IDS:
        out = {"type": "array", "items": {"type": "string", "pattern": r"\S"}, "minItems": f.min_items,
               "uniqueItems": True}
        if f.max_items:
            out["maxItems"] = f.max_items
    elif kind == F.FREE_TABLE:
        out = {"type": "object", "additionalProperties": {"anyOf": [{"type": "number"}, _QUANTITY]}}
    elif kind == F.TABLE:
        out = _table(F.TABLES[f.table])
    elif kind == F.ARRAY:
        out = {"type": "array", "items": _table(F.TABLES[f.table])}
    else:  # pragma: no cover - a declaration error
        raise AssertionError(kind)
    out = {"description": _description(f), **out}
    if not f.required and f.default is not None and not isinstance(f.default, Derived) \
            and kind in (F.NUMBER, F.INTEGER, F.STRING, F.CHOICE, F.BOOL):
        out["default"] = f.default
    return out


def _table(table: Table, *, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    fields = [f for f in table.fields if f.key not in skip and not f.pattern]
    out: dict[str, Any] = {
        "type": "object",
        "description": table.doc,
        "properties": {f.key: _value(f) for f in fields},
        "additionalProperties": False,
    }
    if table.patterns:  # a family of keys (axle2_left): by its expression
        out["patternProperties"] = {f"^{f.pattern}$": _value(f) for f in table.patterns}
    required = [f.key for f in fields if f.required]
    if "use" in out["properties"] and len(required) > 1:
        # a vehicle file (use = "...") may give every key but the id
        out["required"] = ["id"]
        out["anyOf"] = [{"required": ["use"]}, {"required": [k for k in required if k != "id"]}]
    elif required:
        out["required"] = required
    return out


def _unknowns() -> dict[str, Any]:
    bound = {"anyOf": [{"type": "number"}, _QUANTITY]}

    def prior(n: int) -> dict[str, Any]:
        return {"type": "array", "items": bound, "minItems": n, "maxItems": n}

    named = {"type": "object", "minProperties": 1, "maxProperties": 1, "additionalProperties": False,
             "properties": {"uniform": prior(2), "normal": prior(2), "triangular": prior(3)}}
    return {"type": "object", "description": F.UNKNOWNS.doc, "additionalProperties": {"anyOf": [prior(2), named]}}


def _defs() -> dict[str, Any]:
    return {"quantity": {"type": "string", "pattern": QUANTITY_PATTERN,
                         "description": 'a number and a unit, e.g. "50 km/h", "3300 lb", "350 kN/m^2"'}}


def scene_schema() -> dict[str, Any]:
    """The JSON Schema of a scene file."""
    properties: dict[str, Any] = {}
    for table in F.TOP:
        if table.path == "unknowns":
            properties["unknowns"] = _unknowns()
        elif table.array:
            schema: dict[str, Any] = {"type": "array", "description": table.doc, "items": _table(table)}
            if table.required:
                schema["minItems"] = 1
            properties[table.path] = schema
        else:
            properties[table.path] = _table(table)
    return {
        "$schema": SCHEMA_DRAFT,
        "title": "recon scene file",
        "description": "A road-traffic collision scene for recon (README: Scene files).",
        "type": "object",
        "properties": properties,
        "required": [t.path for t in F.TOP if t.required],
        "additionalProperties": False,
        "$defs": _defs(),
    }


def vehicle_schema() -> dict[str, Any]:
    """The JSON Schema of a vehicle file (``use = "vehicles/x.toml"``): one ``[vehicle]`` table."""
    vehicle = _table(F.VEHICLES, skip=("use",))
    vehicle.pop("required", None)  # the scene may give any key, and its keys win
    vehicle["description"] = "a vehicle used by scenes (use = \"FILE\"); every key as in [[vehicles]]"
    return {
        "$schema": SCHEMA_DRAFT,
        "title": "recon vehicle file",
        "type": "object",
        "properties": {"vehicle": vehicle},
        "required": ["vehicle"],
        "additionalProperties": False,
        "$defs": _defs(),
    }
