"""Changing a parsed scene document by dotted names: ``--set placement.angle_deg=130``.

A sweep (``recon sweep``) and a fit both vary a few values of a hand-written scene. They do it on
the parsed TOML document (:func:`~recon.scene.document.read_document`), before
:func:`~recon.scene.toml_loader.scene_from_dict`, so every
varied value is validated exactly like a value written in the file.

Dotted names
------------
A name walks the document from its top-level table down to one key::

    placement.angle_deg            impact.mu          impact.dt        road.mu
    simulation.duration            vehicles.v1.speed  vehicles.v2.after_impact.drag
    vehicles.v1.position[0]        vehicles[1].mass   road.zones[0].mu
    obstacles.wall.stiffness       vehicles.v1.tire_params.cornering_stiffness

- An array of tables that carries ids (``vehicles``, ``obstacles``) is entered by an id
  (``vehicles.v1``) or by a 0-based index (``vehicles[1]``, the form of the loader's messages).
  Other arrays of tables (``road.zones``) and plain arrays (``position``) take an index.
- Each key must exist in the scene format (the declaration of :mod:`recon.scene.fields`), so
  a typo is caught here with a did-you-mean, before any run. A key that the schema knows but the
  file leaves out is created, and so is a missing optional table (``[road]``,
  ``[vehicles.after_impact]``); whether the result makes sense is then the loader's call.
  ``tire_params`` takes any key (the tire model checks its parameters).

Every failure to resolve a name is a :class:`~recon.errors.SceneError` with the field
``--set NAME``, e.g. ``scenes/x.toml: --set vehicles.v3.speed: no vehicle with id 'v3' (did you
mean 'v1'?)``.

Values
------
:func:`parse_set` reads the command-line form ``NAME=VALUES``: a single value, a comma list
``a,b,c`` or an inclusive range ``start:stop:step``. Each value is read as a TOML value
(``130``, ``0.5``, ``1e-3``, ``true``, ``"text"``, ``[1.0, 2.0]``); a word that is not TOML is
taken as a string (``impact.model=rigid``).
"""

from __future__ import annotations

import copy
import difflib
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from typing import Any

from recon.errors import ReconError, SceneError
from recon.scene import fields as F
from recon.scene.reader import show, type_name

__all__ = ["apply_overrides", "parse_set", "parameter_unit", "resolve", "MAX_VALUES", "RANGE_TOLERANCE"]

#: A ``start:stop:step`` range includes ``stop`` when the grid lands on it within this [unit of the value].
RANGE_TOLERANCE = 1e-9
#: Most values one ``--set`` may expand to (a guard against a mistyped step).
MAX_VALUES = 100_000


# --------------------------------------------------------------------------- schema


@dataclass(frozen=True)
class _Array:
    """An array of tables; ``by_id``: its entries may be named by their ``id``."""

    item: Any
    by_id: bool = False


@dataclass(frozen=True)
class _Wheels:
    """A key that is a value or a table (``wheels = "locked"`` or ``wheels = {front_left = ...}``)."""

    field: F.Field
    table: dict


#: any key is accepted (e.g. ``tire_params``: the tire model checks them)
_FREE = "free"


class _Patterned(dict):
    """A table's names with families of keys (``axle2_left``): a key of a pattern field is in it too."""

    def __init__(self, table: F.Table, items: dict) -> None:
        super().__init__(items)
        self.table = table

    def __contains__(self, key: object) -> bool:
        return super().__contains__(key) or (isinstance(key, str) and self.table.pattern_field(key) is not None)

    def __getitem__(self, key: str) -> Any:
        if super().__contains__(key):
            return super().__getitem__(key)
        found = self.table.pattern_field(key)
        if found is None:
            raise KeyError(key)
        return found


def _schema_of(table: F.Table) -> dict[str, Any]:
    """A table's names for ``--set``, from its declaration: a Field for each value key."""
    out: dict[str, Any] = {}
    for f in table.fields:
        if f.pattern:
            continue
        if f.kind == F.TABLE:
            out[f.key] = _schema_of(F.TABLES[f.table])
        elif f.kind == F.ARRAY:
            out[f.key] = _Array(_schema_of(F.TABLES[f.table]))
        elif f.kind == F.FREE_TABLE:
            out[f.key] = _FREE
        elif f.kind == F.WHEELS:
            out[f.key] = _Wheels(f, _schema_of(F.WHEEL_TABLE))
        else:
            out[f.key] = f
    return _Patterned(table, out) if table.patterns else out


#: the names ``--set`` may change (evidence and unknowns are not scene values)
_SCHEMA: dict[str, Any] = {
    t.path: (_Array(_schema_of(t), by_id="id" in t.keys) if t.array else _schema_of(t))
    for t in F.TOP if t.path not in ("evidence", "unknowns")
}


def _unit_label(f: F.Field) -> str:
    if f.kind == F.INTEGER:
        return ""
    return F.UNIT_TEXT.get(f.unit, f.unit)


#: The unit of a key, by its last name (for axis labels); "" if it has none or is unknown.
_UNITS: dict[str, str] = {}
for _table in F.TABLES.values():
    for _field in _table.fields:
        if _field.kind in (F.NUMBER, F.POINT, F.INTEGER, F.STIFFNESS, F.RESTITUTION):
            _UNITS.setdefault(_field.key, _unit_label(_field))


def parameter_unit(name: str) -> str:
    """The unit of a dotted name's value, for labels: ``"deg"`` for ``placement.angle_deg``."""
    last = re.sub(r"(\[\d+\])+$", "", name.rsplit(".", 1)[-1])
    return _UNITS.get(last, "")


def resolve(data: Mapping[str, Any], name: str, path: str) -> F.Field | None:
    """The declared field a dotted name sets in this document (None for a free key such as a tire
    parameter); a SceneError ``--set NAME: reason`` when the name does not resolve."""
    return _set(copy.deepcopy(dict(data)), name, 0.0, str(path))


# --------------------------------------------------------------------------- names

_SEGMENT = re.compile(r"^(?P<key>[^\[\]]*)(?P<index>(\[\d+\])*)$")


def _segments(path: str, name: str) -> list[tuple[str, list[int]]]:
    """``vehicles[1].position[0]`` -> ``[("vehicles", [1]), ("position", [0])]``."""
    field = "--set " + name
    if not name or name.strip() != name:
        raise SceneError(path, field, "the name must be a dotted key such as placement.angle_deg")
    out = []
    for part in name.split("."):
        match = _SEGMENT.match(part)
        if not match or not match.group("key"):
            raise SceneError(path, field, f"bad name part {part!r}: expected key or key[N] between the dots")
        out.append((match.group("key"), [int(i) for i in re.findall(r"\d+", match.group("index"))]))
    return out


def _did_you_mean(word: str, choices: Sequence[str]) -> str:
    """`` (did you mean 'x'?)`` (case-insensitive first), or the list of the valid choices."""
    close = [c for c in choices if c.lower() == word.lower()] or difflib.get_close_matches(word, list(choices), n=1)
    if close:
        return f" (did you mean {close[0]!r}?)"
    return "; known: " + ", ".join(repr(c) for c in choices) if choices else ""


def _a(value: object) -> str:
    """``a string``, ``an integer``: the TOML type of a value with its article."""
    name = type_name(value)
    return ("an " if name[0] in "aeiou" else "a ") + name


def _where(trail: Sequence[str]) -> str:
    return ".".join(trail) if trail else "the document"


def apply_overrides(data: Mapping[str, Any], overrides: Mapping[str, object], path: str, *,
                    share: bool = False) -> dict:
    """A deep copy of a parsed scene document with values set by dotted name.

    Parameters
    ----------
    data : Mapping
        The document as :func:`tomllib.loads` returns it; not modified.
    overrides : Mapping[str, object]
        ``{dotted name: value}``, applied in order (see the module docstring for the names).
        Values are plain TOML-like data (int, float, bool, str, list, dict).
    path : str
        The scene file, for messages.
    share : bool
        Copy only the tables and arrays on the way to each name set (copy on write): every part
        the names do not reach is the very object of ``data``, shared. A fit's or Monte Carlo's
        trials use this, so that :func:`~recon.scene.toml_loader.scene_from_dict` with a
        :class:`~recon.scene.toml_loader.SceneCache` reads again only the parts that changed
        (``data`` must then not be changed in place while such copies live).

    Returns
    -------
    dict
        The modified copy; pass it to :func:`~recon.scene.toml_loader.scene_from_dict`, which
        validates every value.

    Raises
    ------
    SceneError
        ``FILE: --set NAME: reason`` when a name does not exist in the scene schema, names a
        vehicle (or obstacle) id the scene does not have, indexes past an array's end or walks
        into a value that is not a table.

    Examples
    --------
    >>> doc = {"scene": {"name": "x"}, "vehicles": [{"id": "a", "speed": 10.0}]}
    >>> apply_overrides(doc, {"vehicles.a.speed": 12.5, "impact.dt": 0.002}, "x.toml")["vehicles"][0]
    {'id': 'a', 'speed': 12.5}
    """
    out = dict(data) if share else copy.deepcopy(dict(data))
    for name, value in overrides.items():
        _set(out, name, copy.deepcopy(value), str(path), cow=share)
    return out


def _set(doc: dict, name: str, value: object, path: str, styled: Any = None, cow: bool = False) -> F.Field | None:
    """Set one dotted name in ``doc`` (in place), checking each step against :data:`_SCHEMA`.

    ``doc`` may be any nest of dicts and lists, a tomlkit document too. ``styled(old, value,
    field)``, when given, makes the value written from the one there before (None if absent) and
    the declared field (None for a free key): :mod:`recon.scene.toml_edit` keeps a unit string's
    unit with it. With ``cow`` every table and array on the way is replaced by a shallow copy
    before it is changed (``doc`` itself must be a copy already). Returns the declared field
    that was set (None for a free key or a whole table).
    """
    def written(old: object, field: Any) -> object:
        return value if styled is None else styled(old, value, field if isinstance(field, F.Field) else None)

    field = "--set " + name
    segments = _segments(path, name)
    node: dict = doc
    schema: Any = _SCHEMA
    trail: list[str] = []
    i = 0
    while True:
        key, indices = segments[i]
        final = i == len(segments) - 1
        if schema is _FREE:
            sub = None
        else:
            if key not in schema:
                table = f"[{_where(trail)}]" if trail else "the top level"
                raise SceneError(path, field, f"unknown key {key!r} in {table}" + _did_you_mean(key, list(schema)))
            sub = schema[key]
        trail.append(key)
        if final and not indices:
            node[key] = written(node.get(key), sub)
            if isinstance(sub, _Wheels):
                return sub.field
            return sub if isinstance(sub, F.Field) else None
        if isinstance(sub, _Array):  # an array of tables: by index or by id
            items = node.get(key)
            if not isinstance(items, list):
                what = "absent" if items is None else _a(items)
                raise SceneError(path, field, f"{_where(trail)} is {what}, not an array of tables")
            if indices:
                if len(indices) > 1:
                    raise SceneError(path, field, f"{_where(trail)}[{indices[0]}] is a table, not an array")
                entry = _index(items, indices[0], path, field, _where(trail))
                trail[-1] += f"[{indices[0]}]"
                i += 1
            elif not sub.by_id:
                raise SceneError(path, field, f"{_where(trail)} is an array: give an index, {key}[0]")
            else:
                entry, used = _by_id(items, segments, i + 1, path, field, key)
                trail.append(".".join(s for s, _ in segments[i + 1:i + 1 + used]))
                i += 1 + used
            if i >= len(segments):
                raise SceneError(path, field, f"give a key of {_where(trail)}, e.g. {name}.KEY")
            if not isinstance(entry, dict):
                raise SceneError(path, field, f"{_where(trail)} is {_a(entry)}, not a table")
            if cow:  # the array and the entry, copied (the other entries shared)
                at = next(n for n, item in enumerate(items) if item is entry)
                node[key] = items = list(items)
                items[at] = entry = dict(entry)
            node, schema = entry, sub.item
            continue
        child = node.get(key)
        if indices:  # an element of a plain array, e.g. position[0]
            for depth, k in enumerate(indices):
                if not isinstance(child, list):
                    what = "absent" if child is None else _a(child)
                    raise SceneError(path, field, f"{_where(trail)} is {what}, not an array to index")
                _index(child, k, path, field, _where(trail))
                trail[-1] += f"[{k}]"
                if cow:
                    copied = list(child)
                    if depth == 0:
                        node[key] = copied
                    else:
                        outer[indices[depth - 1]] = copied
                    child = copied
                if depth == len(indices) - 1:
                    if not final:
                        raise SceneError(path, field, f"{_where(trail)} is an array element, not a table")
                    child[k] = written(child[k], sub)
                    return sub if isinstance(sub, F.Field) else None
                outer, child = child, child[k]
        if sub is None or isinstance(sub, F.Field):
            raise SceneError(path, field, f"{_where(trail)} is a value, not a table")
        if child is None:
            node[key] = {}  # a table the schema knows and the file leaves out
            child = node[key]  # (a tomlkit document holds its own table for the dict)
        elif not isinstance(child, dict):
            raise SceneError(path, field, f"{_where(trail)} is {_a(child)} "
                                          f"({show(child)}), not a table; set {_where(trail)} itself")
        elif cow:
            node[key] = child = dict(child)
        node = child
        schema = sub.table if isinstance(sub, _Wheels) else sub
        i += 1


def _index(items: list, k: int, path: str, field: str, where: str) -> Any:
    if not 0 <= k < len(items):
        raise SceneError(path, field, f"index {k} out of range: {where} has {len(items)} entries")
    return items[k]


def _by_id(items: list, segments: list, start: int, path: str, field: str, key: str) -> tuple[Any, int]:
    """The entry whose ``id`` is the longest run of name parts from ``start`` with a key after it.

    Returns the entry and how many name parts its id took (ids may contain dots).
    """
    singular = {"vehicles": "vehicle", "obstacles": "obstacle"}.get(key, "entry")
    words = [s for s, _ in segments]
    if len(segments) - start < 2:
        raise SceneError(path, field, f"give the {singular}'s id and a key, e.g. {key}.ID.KEY")
    for stop in range(len(segments) - 1, start, -1):
        if any(segments[j][1] for j in range(start, stop)):
            continue  # an id part carries no index
        candidate = ".".join(words[start:stop])
        for item in items:
            if isinstance(item, dict) and item.get("id") == candidate:
                return item, stop - start
    known = [item.get("id") for item in items if isinstance(item, dict) and isinstance(item.get("id"), str)]
    word = words[start]
    close = [c for c in known if c.lower() == word.lower()] or difflib.get_close_matches(word, known, n=1, cutoff=0.5)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    listed = ", ".join(repr(k) for k in sorted(known)) or "none"
    raise SceneError(path, field, f"no {singular} with id {word!r}{hint}; the scene's {key}: {listed}")


# --------------------------------------------------------------------------- --set text

_USAGE = "expected NAME=VALUE, NAME=A,B,C or NAME=START:STOP:STEP"


def parse_set(text: str) -> tuple[str, list]:
    """Read one ``--set`` argument: ``NAME=VALUE``, ``NAME=A,B,C`` or ``NAME=START:STOP:STEP``.

    A range includes ``stop`` when it lands on the grid within :data:`RANGE_TOLERANCE`; its
    values are ``start + i * step`` computed in decimal, so ``0.1:0.3:0.1`` gives exactly
    ``[0.1, 0.2, 0.3]``, and all-integer bounds give integers (``interface_points=8:32:8``).

    Returns
    -------
    (name, values)
        The dotted name (not checked against a scene: see :func:`apply_overrides`) and the
        list of values, at least one.

    Raises
    ------
    ReconError
        A one-line message naming the ``--set`` text.

    Examples
    --------
    >>> parse_set("placement.angle_deg=120:170:10")
    ('placement.angle_deg', [120, 130, 140, 150, 160, 170])
    >>> parse_set("impact.mu=0.3,0.5")
    ('impact.mu', [0.3, 0.5])
    """
    shown = repr(text) if isinstance(text, str) else repr(str(text))

    def fail(reason: str) -> ReconError:
        return ReconError(f"--set {shown}: {reason}")

    if not isinstance(text, str) or "=" not in text:
        raise fail(_USAGE)
    name, spec = (s.strip() for s in text.split("=", 1))
    if not name or not re.fullmatch(r"[^\s=]+", name):
        raise fail(_USAGE + " (the name is missing)")
    if not spec:
        raise fail(_USAGE + " (the value is missing)")
    parts = _split(spec, ",")
    if parts is None:
        raise fail("unbalanced brackets or quotes in the value")
    if len(parts) == 1:
        bounds = _split(spec, ":")
        if bounds is not None and len(bounds) > 1:
            if len(bounds) != 3:
                raise fail(f"a range is START:STOP:STEP (three numbers), got {len(bounds)} parts")
            return name, _range(bounds, fail)
    if any(not p.strip() for p in parts):
        raise fail("empty value in the comma list")
    return name, [_value(p.strip()) for p in parts]


def _split(text: str, sep: str) -> list[str] | None:
    """Split at ``sep`` outside brackets and quotes; None if they do not balance."""
    out, depth, quote, current = [], 0, "", []
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
            if depth < 0:
                return None
        elif ch == sep and depth == 0:
            out.append("".join(current))
            current = []
            continue
        current.append(ch)
    if depth or quote:
        return None
    out.append("".join(current))
    return out


def _value(text: str) -> object:
    """A TOML value (``130``, ``0.5``, ``true``, ``"a b"``, ``[1, 2]``), else the text itself."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _range(bounds: list[str], fail: Any) -> list:
    texts = [b.strip() for b in bounds]
    numbers = []
    for label, t in zip(("start", "stop", "step"), texts):
        value = _value(t)
        if type(value) not in (int, float) or not math.isfinite(value):
            raise fail(f"{label} of START:STOP:STEP must be a number, got {t!r}")
        try:
            numbers.append(Decimal(t.replace("_", "")))
        except InvalidOperation:  # TOML forms Decimal does not read (0x10, ...): go through the value
            numbers.append(Decimal(repr(value)))
    start, stop, step = numbers
    integers = all(type(_value(t)) is int for t in texts)
    if step == 0:
        raise fail("step must not be 0")
    if start != stop and (stop - start) * step < 0:
        raise fail(f"step {texts[2]} goes away from stop {texts[1]}")
    count = int((stop - start) / step) + 1  # floor of a non-negative ratio, +1 for start
    if float(abs(start + count * step - stop)) <= RANGE_TOLERANCE:
        count += 1  # stop is on the grid, just past the floor by rounding
    if count > MAX_VALUES:
        raise fail(f"the range has {count} values, more than {MAX_VALUES}")
    values = [start + i * step for i in range(count)]
    if float(abs(values[-1] - stop)) <= RANGE_TOLERANCE:
        values[-1] = stop
    return [int(v) for v in values] if integers else [float(v) for v in values]
