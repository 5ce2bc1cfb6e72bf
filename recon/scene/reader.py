"""Reading one scene table by its declaration (:mod:`recon.scene.fields`): keys, types, units,
bounds, defaults, and the one-line messages.

:func:`read_table` checks every key of a table against its :class:`~recon.scene.fields.Table`
(an unknown key gets a did-you-mean), reads every declared field of a simple kind (numbers,
integers, strings, choices, booleans, points, polygons, rows, wheel states, free tables of
numbers), fills in the defaults (computed ones last) and checks the bounds that name another key.
It returns ``{key: value}`` in SI (the field's unit); absent optional keys are ``None``. Sub-tables
(:data:`~recon.scene.fields.TABLE`, :data:`~recon.scene.fields.ARRAY`) are returned as written,
for the caller to read with their own declaration.

Messages are ``FILE: FIELD: reason``. Field names are dotted paths with 0-based indices
(``vehicles[1].mass``, ``vehicles[0].outline[2][1]``); a key taken from a vehicle file
(``use = ...``) is named in that file (``vehicles/rabbit.toml: vehicle.mass: ...``).

Warnings (one line each, ``FIELD: text``) go to the list passed in: a bare number that is
implausible in SI but plausible in a usual unit of the field (:attr:`~recon.scene.fields.Field.typical`).
"""

from __future__ import annotations

import difflib
import functools
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from recon.errors import SceneError
from recon.scene import fields as F
from recon.scene.fields import Derived, Field, Table

__all__ = ["Doc", "read_table", "resolve_wheels", "read_number", "read_point", "key_text", "type_name", "show", "limit",
           "did_you_mean", "Origin"]

_TOML_TYPES: dict[type, str] = {bool: "boolean", int: "integer", float: "float", str: "string", list: "array",
                                dict: "table"}


# --------------------------------------------------------------------------- formatting


def key_text(key: str) -> str:
    """A key as it would be written in TOML: bare if possible, else quoted (one line)."""
    if type(key) is str and len(key) <= 64:
        return _key_text(key)  # (the schema's keys, over and over)
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


@functools.lru_cache(maxsize=2048)
def _key_text(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def type_name(value: object) -> str:
    """The TOML name of a value's type (``string``, ``array``, ...)."""
    for kind, name in _TOML_TYPES.items():
        if type(value) is kind:
            return name
    return type(value).__name__


def show(value: object) -> str:
    """A short one-line rendering of a value for a message."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    else:
        try:
            text = repr(value)
        except RecursionError:  # a deeply nested array
            text = f"<{type_name(value)} nested too deeply>"
    text = " ".join(text.split())
    return text if len(text) <= 60 else text[:57] + "..."


def limit(value: float) -> str:
    """A limit written compactly: ``100``, ``0.05``, ``1e6``."""
    text = f"{value:.6g}"
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m.group(1) == "-" else "") + m.group(2), text)


def did_you_mean(word: str, choices: Sequence[str]) -> str:
    """`` (did you mean 'x'?)`` or a list of the valid choices."""
    close = difflib.get_close_matches(word, list(choices), n=1)
    if close:
        return f" (did you mean {close[0]!r}?)"
    return "; expected one of: " + ", ".join(repr(c) for c in choices)


def _unit_text(unit: str) -> str:
    return F.UNIT_TEXT.get(unit, unit)


def _with_unit(value: float, unit: str) -> str:
    text = _unit_text(unit)
    return limit(value) + ("" if text == "-" else f" {text}")


def _with_unit_hint(key: str, hint: str, value: object, table: Table | None) -> str:
    """`` (did you mean 'speed'? it is in m/s; for km/h write speed = "50 km/h")`` for a key such as
    ``speed_kmh``: a declared key with a unit, and a suffix."""
    match = re.fullmatch(r" \(did you mean '(.+)'\?\)", hint)
    if table is None or not match or match.group(1) not in table.keys or not key.startswith(match.group(1) + "_"):
        return hint
    f = table.field(match.group(1))
    if f.kind != F.NUMBER or not f.unit:
        return hint
    example = f"{show(value)} {f.field_units[0]}" if f.field_units and type(value) in (int, float) else ""
    write = f'; for {f.field_units[0]} write {f.key} = "{example}"' if example else ""
    return f" (did you mean {f.key!r}? it is in {_unit_text(f.unit)}{write})"


# --------------------------------------------------------------------------- documents


@dataclass(frozen=True)
class Origin:
    """Where a key was written: the file and the dotted table name there."""

    path: str
    name: str


@dataclass(frozen=True)
class Doc:
    """One TOML table being read, with the names used in messages.

    Parameters
    ----------
    path : str
        The scene file, as the user named it.
    name : str
        Dotted field prefix of this table (``""`` for the document, ``vehicles[1]``).
    data : Mapping
        The table's contents.
    origins : Mapping
        Keys written in another file (a vehicle file): ``{key: Origin}``.
    """

    path: str
    name: str
    data: Mapping[str, Any]
    origins: Mapping[str, Origin] = field(default_factory=dict)

    def field(self, key: str) -> str:
        """The dotted field name of a key of this table."""
        prefix = self.origins[key].name if key in self.origins else self.name
        text = key_text(key)
        return f"{prefix}.{text}" if prefix else text

    def file(self, key: str | None) -> str:
        """The file a key was written in."""
        return self.origins[key].path if key in self.origins else self.path

    def error(self, key: str | None, reason: str) -> SceneError:
        """A SceneError about a key of this table (or the table itself when ``key`` is None)."""
        return SceneError(self.file(key), self.field(key) if key is not None else self.name, reason)

    def has(self, key: str) -> bool:
        """Whether the key is present."""
        return key in self.data

    def check_keys(self, allowed: Sequence[str], table: Table | None = None) -> None:
        """Reject any key not in ``allowed`` (nor of one of ``table``'s patterns), suggesting the closest
        one (and its unit, from ``table``)."""
        for key in self.data:
            if key not in allowed and (table is None or table.pattern_field(key) is None):
                hint = did_you_mean(key, allowed)
                raise self.error(key, "unknown key" + _with_unit_hint(key, hint, self.data[key], table))

    def sub(self, key: str, value: Mapping[str, Any], index: int | None = None) -> Doc:
        """The sub-table at ``key`` (``[index]`` of an array), named in the file that wrote it."""
        name = self.field(key) + (f"[{index}]" if index is not None else "")
        return Doc(self.file(key), name, value)


# --------------------------------------------------------------------------- values


def read_number(doc: Doc, key: str, value: object, f: Field, name: str | None = None,
                unit: str | None = None) -> float:
    """One number of field ``f``: int, float or a string with a unit; finite; static bounds.

    ``name`` is the field name in messages (default: the key's); ``unit`` overrides ``f.unit``.
    """
    unit = f.unit if unit is None else unit
    if type(value) is str:
        from recon.scene.quantity import QuantityError, parse_quantity

        try:
            number = parse_quantity(value, unit)
        except QuantityError as err:
            reason = str(err)
            if reason.startswith("must be"):
                reason = (f"must be a number ({_unit_text(unit)}), or a string of a number and a unit such as "
                          f'"{_example(f, unit)}", got string {show(value)}')
            raise SceneError(doc.file(key), name or doc.field(key), reason) from None
    elif type(value) in (int, float):
        try:
            number = float(value)  # type: ignore[arg-type]
        except OverflowError:
            number = math.inf
    else:
        raise SceneError(doc.file(key), name or doc.field(key),
                         f"must be a number, got {type_name(value)} {show(value)}")

    def shown() -> str:  # (only for a message: most numbers are fine)
        if type(value) is str:
            return f'"{" ".join(value.split())}" ({_with_unit(number, unit)})'
        return show(value)

    if not math.isfinite(number):
        raise SceneError(doc.file(key), name or doc.field(key), f"must be a finite number, got {shown()}")
    reason = bound_violation(number, f)
    if reason:
        hint = _unit_hint(value, number, f, key, unit) if type(value) is not str else ""
        raise SceneError(doc.file(key), name or doc.field(key), f"{reason}, got {shown()}{hint}")
    return number


#: an example of a quantity string for each unit, in messages
_EXAMPLES = {"m/s": "50 km/h", "kg": "3300 lb", "m": "16.2 ft", "N/m^2": "350 kN/m^2", "deg": "1.5 rad",
             "deg/s": "1.2 rad/s", "s": "5 ms", "kg*m^2": "2500 kg*m^2", "m/s^2": "32.2 ft/s^2",
             "standard_gravity": "2 m/s^2", "m^2": "1.5 ft^2"}


def _example(f: Field, unit: str) -> str:
    return _EXAMPLES.get(unit, f"1 {unit}" if unit else "50 %")


def bound_violation(number: float, f: Field, values: Mapping[str, Any] | None = None) -> str:
    """The first bound ``number`` breaks, as ``must be > 0``; ``""`` if none.

    Bounds naming another key are checked only when ``values`` gives that key.
    """
    for op, bound in (("gt", f.gt), ("ge", f.ge), ("lt", f.lt), ("le", f.le)):
        if bound is None:
            continue
        if isinstance(bound, str):
            if values is None or values.get(bound) is None:
                continue
            limit_value = float(values[bound])
        else:
            limit_value = float(bound)
        if op == "gt":
            broken = not number > limit_value
        elif op == "ge":
            broken = not number >= limit_value
        elif op == "lt":
            broken = not number < limit_value
        else:
            broken = not number <= limit_value
        if broken:
            sign = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}[op]
            text = f"{bound} ({_with_unit(limit_value, f.unit)})" if isinstance(bound, str) else limit(limit_value)
            return f"must be {sign} {text}"
    if f.abs_le is not None and not abs(number) <= f.abs_le:
        return f"must be between {limit(-f.abs_le)} and {limit(f.abs_le)}"
    return ""


def _unit_hint(value: object, number: float, f: Field, key: str, unit: str) -> str:
    """``; if it is in mm, write cg_height = "550 mm"`` when another usual unit fits the bounds."""
    for other in f.field_units:
        try:
            from recon.scene.quantity import convert

            converted = convert(number, other, unit)
        except Exception:  # noqa: BLE001 - a unit of another kind: no hint
            continue
        if math.isfinite(converted) and not bound_violation(converted, f):
            return f'; if it is in {other}, write {key} = "{show(value)} {other}"'
    return ""


def typical_warning(doc: Doc, key: str, value: object, number: float, f: Field) -> str:
    """A warning for a bare number outside the field's typical SI range that fits it in a usual unit."""
    if f.typical is None or type(value) is str:
        return ""
    lo, hi = f.typical
    if lo <= abs(number) <= hi:
        return ""
    from recon.scene.quantity import convert

    for other in f.field_units:
        converted = abs(convert(number, other, f.unit))
        if lo <= converted <= hi:
            shown = show(value)
            read = _with_unit(number, f.unit)
            again = _with_unit(convert(number, f.unit, other), other)
            also = f" ({again})" if f.unit in ("m/s",) else ""
            return (f"{doc.field(key)}: {shown} read as {read}{also}; if it is in {other}, "
                    f'write {key} = "{shown} {other}"')
    return ""


def read_point(doc: Doc, key: str, value: object, f: Field, name: str | None = None) -> tuple[float, float]:
    """An ``[x, y]`` array of two numbers of field ``f``."""
    where = name or doc.field(key)
    if not isinstance(value, list) or len(value) != 2:
        got = f"array of {len(value)}" if isinstance(value, list) else f"{type_name(value)} {show(value)}"
        raise SceneError(doc.file(key), where, f"must be an array [x, y] of two numbers, got {got}")
    x, y = (read_number(doc, key, c, f, f"{where}[{i}]") for i, c in enumerate(value))
    return (x, y)


def read_points(doc: Doc, key: str, value: object, f: Field) -> list[tuple[float, float]]:
    """``[[x, y], ...]`` with ``f.min_items`` .. ``f.max_items`` points."""
    where = doc.field(key)
    what = "polygon" if f.min_items >= 3 else "line"
    if not isinstance(value, list):
        raise SceneError(doc.file(key), where, f"must be an array of [x, y] points, got {type_name(value)}")
    if f.max_items and len(value) > f.max_items:
        raise SceneError(doc.file(key), where, f"must have at most {f.max_items} points, got {len(value)} "
                                               f"(simplify the {what})")
    if len(value) < f.min_items:
        raise SceneError(doc.file(key), where, f"must be an array of at least {f.min_items} [x, y] points")
    return [read_point(doc, key, p, f, f"{where}[{j}]") for j, p in enumerate(value)]


def read_rows(doc: Doc, key: str, value: object, f: Field) -> tuple[tuple[float, float, float], ...]:
    """``inputs``: rows ``[t, steer_deg, brake]``, times strictly increasing.

    The times lie in ``[f.ge, f.le]`` when the field gives them (pre-impact inputs: t <= 0, seconds
    before first contact), else in ``[0, MAX_DURATION]``.
    """
    where = doc.field(key)
    path = doc.file(key)
    if not isinstance(value, list) or not value:
        raise SceneError(path, where, "must be a non-empty array of [t, steer_deg, brake] rows")
    if f.max_items and len(value) > f.max_items:
        raise SceneError(path, where, f"must have at most {f.max_items} rows, got {len(value)}")
    t_lo = 0.0 if f.ge is None else float(f.ge)
    t_hi = F.MAX_DURATION if f.le is None else float(f.le)
    columns = (Field("t", F.NUMBER, "", unit="s", ge=t_lo, le=t_hi),
               Field("steer_deg", F.NUMBER, "", unit="deg", abs_le=90.0),
               Field("brake", F.NUMBER, "", ge=0.0, le=1.0))
    rows: list[tuple[float, float, float]] = []
    for i, row in enumerate(value):
        name = f"{where}[{i}]"
        if not isinstance(row, list) or len(row) != 3:
            raise SceneError(path, name, "must be a row [t, steer_deg, brake] of three numbers")
        try:
            time, steer, brake = (read_number(doc, key, row[j], columns[j], f"{name}[{j}]") for j in range(3))
        except SceneError as err:
            if t_hi == 0.0 and err.field == f"{name}[0]" and "must be <= 0" in err.reason:
                raise SceneError(path, err.field, err.reason + " (pre-impact times are seconds before first "
                                 "contact, t = 0)") from None
            raise
        if rows and not time > rows[-1][0]:
            raise SceneError(path, f"{name}[0]", f"times must increase, got {show(row[0])} after {show(rows[-1][0])}")
        rows.append((time, steer, brake))
    return tuple(rows)


def read_wheel_state(doc: Doc, key: str, value: object, name: str | None = None) -> str | float:
    """One wheel state: "unlocked", "locked" or a braking fraction 0..1."""
    where = name or doc.field(key)
    if isinstance(value, str):
        if value not in F.WHEEL_STATES:
            from recon.scene.quantity import looks_like_quantity

            if not looks_like_quantity(value):
                raise SceneError(doc.file(key), where, f"unknown wheel state {value!r}"
                                 + did_you_mean(value, F.WHEEL_STATES) + " or a braking fraction 0..1")
        else:
            return value
    return read_number(doc, key, value, _BRAKE, where)


_BRAKE = Field("brake", F.NUMBER, "", ge=0.0, le=1.0)


def read_wheels(doc: Doc, key: str, value: object) -> object:
    """``wheels``: one state for all wheels, or a table ``{all, front_left, ..., axleN, axleN_left, ...}``
    read into ``{key: state}`` (``all`` always there), which the loader resolves per wheel once it
    knows the vehicle's axles (:func:`resolve_wheels`)."""
    if not isinstance(value, dict):
        return read_wheel_state(doc, key, value)
    wt = doc.sub(key, value)
    wt.check_keys(F.WHEEL_TABLE.keys, F.WHEEL_TABLE)
    out = {"all": read_wheel_state(wt, "all", value["all"]) if "all" in value else "unlocked"}
    out.update({k: read_wheel_state(wt, k, v) for k, v in value.items() if k != "all"})
    return out


def resolve_wheels(doc: Doc, key: str, given: Mapping[str, Any], names: Sequence[str], default: object) -> tuple:
    """Per-wheel states, in the order of ``names``, from ``{key: state}`` as written (``all``, the
    two-axle names or the axle keys): a wheel's own key first, then its axle's (``axle2``), then
    ``all`` (or ``default`` without it). A key that names no wheel of this vehicle is an error."""
    import re

    axles = len(names) // 2
    two_axle = tuple(names) == F.WHEEL_NAMES
    for k in given:
        if k == "all":
            continue
        if k in F.WHEEL_NAMES and not two_axle:
            raise doc.error(k, f"names a wheel of the two-axle model (wheelbase); this vehicle gives axles: name "
                               f"its wheels axle1_left .. axle{axles}_right, or axle1 .. axle{axles}")
        match = re.fullmatch(F.AXLE_PATTERN, k) or re.fullmatch(F.AXLE_WHEEL_PATTERN, k)
        if match and two_axle:
            raise doc.error(k, "names a wheel of axles = [...]; this vehicle has the two-axle model: name its "
                               "wheels front_left, front_right, rear_left, rear_right")
        if match and not 1 <= int(match.group(1)) <= axles:
            raise doc.error(k, f"the vehicle has {axles} axles (axle1 .. axle{axles})")
    fallback = given.get("all", default)
    out = []
    for name in names:
        axle = name.rsplit("_", 1)[0]
        state = given.get(name, given.get(axle, fallback)) if not two_axle else given.get(name, fallback)
        out.append(state)
    return tuple(out)


def read_free_table(doc: Doc, key: str, value: object) -> dict:
    """A table of numbers whose keys the caller checks (``tire_params``)."""
    if not isinstance(value, dict):
        raise doc.error(key, f"must be a table of numbers, got {type_name(value)}")
    sub = doc.sub(key, value)
    free = Field(key, F.NUMBER, "", abs_le=1e12)
    return {k: read_number(sub, k, v, free) for k, v in value.items()}


def read_numbers(doc: Doc, key: str, value: object, f: Field) -> tuple[float, ...]:
    """``[a, b, ...]``: ``f.min_items`` .. ``f.max_items`` numbers of field ``f``."""
    where = doc.field(key)
    if not isinstance(value, list):
        raise SceneError(doc.file(key), where, f"must be an array of numbers, got {type_name(value)} {show(value)}")
    if len(value) < f.min_items:
        raise SceneError(doc.file(key), where, f"must have at least {f.min_items} numbers, got {len(value)}")
    if f.max_items and len(value) > f.max_items:
        raise SceneError(doc.file(key), where, f"must have at most {f.max_items} numbers, got {len(value)}")
    return tuple(read_number(doc, key, v, f, f"{where}[{i}]") for i, v in enumerate(value))


def read_ids(doc: Doc, key: str, value: object, f: Field) -> tuple[str, ...]:
    """``["a", "b", ...]``: ``f.min_items`` .. ``f.max_items`` distinct non-empty strings (ids)."""
    where = doc.field(key)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise SceneError(doc.file(key), where, f"must be an array of ids (strings), got {type_name(value)} {show(value)}")
    count = f"{f.min_items}" if f.min_items == f.max_items else f"{f.min_items} .. {f.max_items}"
    if len(value) < f.min_items or (f.max_items and len(value) > f.max_items):
        raise SceneError(doc.file(key), where, f"must name {count} vehicles, got {len(value)}")
    for i, v in enumerate(value):
        if not v.strip():
            raise SceneError(doc.file(key), f"{where}[{i}]", "must be a non-empty string")
        if v in value[:i]:
            raise SceneError(doc.file(key), f"{where}[{i}]", f"{v!r} is named twice")
    return tuple(value)


def read_stiffness(doc: Doc, key: str, value: object, f: Field, warnings: list[str] | None = None) -> Any:
    """``stiffness``: a number k [N/m^2] (a float), or CRASH3 ``{A, B}``, or either per face (a Stiffness).

    A per-face table names every face: ``front``, ``rear`` and ``side`` (or ``left`` and ``right``
    in place of ``side``); each is a number k or ``{A, B}``.
    """
    from recon.scene.model import FaceStiffness, Stiffness

    if not isinstance(value, dict):
        return _warned_number(doc, key, value, f, warnings)
    sub = doc.sub(key, value)

    def face(t: Doc, k: str | None, raw: object) -> FaceStiffness:
        if not isinstance(raw, dict):
            return FaceStiffness(0.0, read_number(t, k, raw, f))  # type: ignore[arg-type]
        ft = t.sub(k, raw) if k is not None else t
        ft.check_keys(F.CRASH3.keys, F.CRASH3)
        if ("A" in raw) != ("B" in raw):
            given, missing = ("A", "B") if "A" in raw else ("B", "A")
            raise ft.error(None, f"{given} without {missing}: CRASH3 needs both A [N/m] and B [N/m^2]"
                           " (or give one number, the area stiffness k)")
        if not raw:
            raise ft.error(None, "an empty table: give A [N/m] and B [N/m^2], or one number k")
        v = read_table(ft, F.CRASH3)
        return FaceStiffness(float(v["A"]), float(v["B"]))

    if set(value) & {"A", "B"}:
        return Stiffness.uniform(*_ab(face(sub, None, value)))
    for k in value:
        if k not in F.STIFFNESS_FACES:
            close = difflib.get_close_matches(k, list(F.STIFFNESS_FACES) + ["A", "B"], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise sub.error(k, f"unknown face{hint}; a stiffness table is {{ A, B }} or per face "
                               f"{{ {', '.join(F.STIFFNESS_FACES)} }}")
    if "side" in value and ("left" in value or "right" in value):
        raise sub.error("side", "give side, or left and right, not both")
    sides = ("side",) if "side" in value or not ("left" in value or "right" in value) else ("left", "right")
    for k in ("front", "rear") + sides:
        if k not in value:
            faces = "front, rear and " + (" and ".join(sides) if sides != ("side",) else "side (or left and right)")
            raise sub.error(None, f"missing face {k!r}: a per-face stiffness gives {faces}")
    by_face = {k: face(sub, k, value[k]) for k in value}
    left = by_face.get("left", by_face.get("side"))
    right = by_face.get("right", by_face.get("side"))
    return Stiffness(front=by_face["front"], rear=by_face["rear"], left=left, right=right)  # type: ignore[arg-type]


def read_restitution(doc: Doc, key: str, value: object, f: Field) -> Any:
    """``restitution``: a number in [0, 1], or ``{ closing_speed = [...], e = [...] }`` of one length,
    the speeds strictly increasing (a :class:`~recon.scene.model.RestitutionLaw`)."""
    from recon.scene.model import RestitutionLaw

    if not isinstance(value, dict):
        return read_number(doc, key, value, f)
    sub = doc.sub(key, value)
    sub.check_keys(F.RESTITUTION_LAW.keys, F.RESTITUTION_LAW)
    for k in F.RESTITUTION_LAW.keys:
        if k not in value:
            raise sub.error(None, f"missing {k!r}: a speed-dependent restitution gives closing_speed = [...] and "
                                  "e = [...], one e per speed (or give one number)")
    v = read_table(sub, F.RESTITUTION_LAW)
    speeds, es = tuple(float(x) for x in v["closing_speed"]), tuple(float(x) for x in v["e"])
    if len(speeds) != len(es):
        raise sub.error("e", f"must have one value per closing speed: {len(speeds)} speeds, {len(es)} values")
    for i in range(1, len(speeds)):
        if not speeds[i] > speeds[i - 1]:
            raise sub.error("closing_speed", f"must increase: {show(speeds[i - 1])} m/s then {show(speeds[i])} m/s")
    return RestitutionLaw(speeds, es)


def _ab(face: Any) -> tuple[float, float]:
    return face.A, face.B


# --------------------------------------------------------------------------- tables


def _warned_number(doc: Doc, key: str, value: object, f: Field, warnings: list[str] | None) -> float:
    """:func:`read_number`, and its :func:`typical_warning` (if any) added to ``warnings``."""
    number = read_number(doc, key, value, f)
    if warnings is not None:
        text = typical_warning(doc, key, value, number, f)
        if text:
            warnings.append(text)
    return number


def _read_value(doc: Doc, f: Field, value: object, warnings: list[str] | None, key: str | None = None) -> Any:
    key = key or f.key
    kind = f.kind
    if kind == F.NUMBER:
        return _warned_number(doc, key, value, f, warnings)
    if kind == F.INTEGER:
        if type(value) is not int:
            raise doc.error(key, f"must be an integer, got {type_name(value)} {show(value)}")
        lo, hi = f.ge, f.le
        if not lo <= value <= hi:  # type: ignore[operator]
            raise doc.error(key, f"must be between {lo} and {hi}, got {value}")
        return value
    if kind in (F.STRING, F.CHOICE):
        if not isinstance(value, str):
            raise doc.error(key, f"must be a string, got {type_name(value)} {show(value)}")
        if f.nonempty and not value.strip():
            raise doc.error(key, "must be a non-empty string")
        if kind == F.CHOICE and value not in f.choices:
            raise doc.error(key, f"unknown value {value!r}" + did_you_mean(value, f.choices))
        return value
    if kind == F.BOOL:
        if not isinstance(value, bool):
            raise doc.error(key, f"must be true or false, got {type_name(value)} {show(value)}")
        return value
    if kind == F.POINT:
        return read_point(doc, key, value, f)
    if kind in (F.POINTS, F.OUTLINE):
        return read_points(doc, key, value, f)
    if kind == F.ROWS:
        return read_rows(doc, key, value, f)
    if kind == F.WHEELS:
        return read_wheels(doc, key, value)
    if kind == F.WHEEL_STATE:
        if isinstance(value, dict):
            raise doc.error(key, "give one state for all four here; name single wheels as front_left = ... etc.")
        return read_wheel_state(doc, key, value)
    if kind == F.FREE_TABLE:
        return read_free_table(doc, key, value)
    if kind == F.STIFFNESS:
        return read_stiffness(doc, key, value, f, warnings)
    if kind == F.NUMBERS:
        return read_numbers(doc, key, value, f)
    if kind == F.IDS:
        return read_ids(doc, key, value, f)
    if kind == F.RESTITUTION:
        return read_restitution(doc, key, value, f)
    if kind == F.TABLE:
        if not isinstance(value, dict):
            raise doc.error(key, f"must be a table [{key}], got {type_name(value)}")
        return value
    if kind == F.ARRAY:
        if not isinstance(value, list) or not all(isinstance(item, dict) for item in value):
            what = type_name(value) if not isinstance(value, list) else "an array with a value that is not a table"
            raise doc.error(key, f"must be an array of tables [[{doc.field(key)}]], got {what}")
        return value
    raise AssertionError(f"unknown kind {kind!r}")  # pragma: no cover - a declaration error


def read_table(doc: Doc, table: Table, warnings: list[str] | None = None, *,
               skip: Sequence[str] = ()) -> dict[str, Any]:
    """Every declared key of ``table`` from ``doc``: checked, defaults filled in, in SI.

    ``skip`` lists keys the caller reads itself (their raw value, or None, is returned).
    Required keys that are absent raise ``missing required key``; keys given without the key
    they need (``requires``) raise its message.
    """
    doc.check_keys(table.keys, table)
    values: dict[str, Any] = {}
    derived: list[Field] = []
    for key, value in doc.data.items():  # the keys of a pattern (axle2_left): each read by its field
        f = table.pattern_field(key) if key not in table.keys else None
        if f is not None:
            values[key] = _read_value(doc, f, value, warnings, key) if key not in skip else value
    for f in table.fields:
        if f.pattern:
            continue
        if f.key not in doc.data:
            if f.required and f.key not in skip:
                raise doc.error(f.key, "missing required key")
            if isinstance(f.default, Derived):
                derived.append(f)
                values[f.key] = None
            else:
                values[f.key] = None if f.required else f.default
            continue
        if f.requires and f.requires not in doc.data and not any(k in doc.data for k in f.requires_alternatives):
            text = f.requires_text or f"only with {f.requires}"
            if text.startswith("missing:"):
                raise doc.error(f.requires, text.format(key=f.key))
            raise doc.error(f.key, text.format(key=f.key))
        values[f.key] = doc.data[f.key] if f.key in skip else _read_value(doc, f, doc.data[f.key], warnings)
    return values


def finish_table(doc: Doc, table: Table, values: dict[str, Any], present: Mapping[str, Any]) -> dict[str, Any]:
    """Computed defaults and the bounds that name another key, once ``values`` is complete.

    ``present`` is the table as written (a key in it was given, not defaulted).
    """
    for f in table.fields:
        if isinstance(f.default, Derived) and f.key not in present:
            if any(values.get(k) is None for k in f.default.needs):
                continue
            values[f.key] = f.default.compute(values)
    for f in table.fields:
        if f.key in present and f.kind == F.NUMBER and values.get(f.key) is not None:
            if any(isinstance(b, str) for b in (f.gt, f.ge, f.lt, f.le)):
                reason = bound_violation(values[f.key], f, values)
                if reason:
                    raise doc.error(f.key, f"{reason}, got {show(present[f.key])}")
    return values
