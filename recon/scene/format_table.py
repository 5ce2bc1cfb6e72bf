"""The README's table of scene keys, generated from :mod:`recon.scene.fields`.

The table sits in README.md between the lines :data:`BEGIN` and :data:`END`; a test fails when
it differs from :func:`markdown_table`. After changing the declaration, rewrite it with::

    python -m recon.scene.format_table README.md
"""

from __future__ import annotations

import sys
from pathlib import Path

from recon.scene import fields as F
from recon.scene.fields import Derived, Field, Table
from recon.scene.reader import limit

__all__ = ["markdown_table", "update_readme", "BEGIN", "END"]

BEGIN = "<!-- scene table: generated from recon/scene/fields.py by python -m recon.scene.format_table README.md -->"
END = "<!-- end of the generated scene table -->"


def _unit(f: Field) -> str:
    if f.kind in (F.NUMBER, F.POINT, F.POINTS, F.OUTLINE, F.NUMBERS):
        return F.UNIT_TEXT.get(f.unit, f.unit)
    if f.kind == F.STIFFNESS:
        return "N/m^2, or A N/m and B N/m^2"
    if f.kind == F.RESTITUTION:
        return "-, or m/s and -"
    if f.kind == F.ROWS:
        return "s, deg, -"
    if f.kind == F.WHEEL_STATE or f.kind == F.WHEELS:
        return "-"
    return ""


def _default(f: Field) -> str:
    if f.default_text:
        return f.default_text
    if f.required:
        return "required"
    if isinstance(f.default, Derived):
        return f.default.text
    if f.default is None:
        return "none"
    if isinstance(f.default, bool):
        return "true" if f.default else "false"
    if isinstance(f.default, str):
        return f'"{f.default}"'
    return limit(f.default)


def _bound(value: float | str) -> str:
    return value if isinstance(value, str) else limit(value)


def _bounds(f: Field) -> str:
    """``[1e-5, 0.05]``, ``(0, length]``, ``[-100, 100]`` (each component, for points); choices listed."""
    if f.kind == F.CHOICE:
        return ", ".join(f"`{c}`" for c in f.choices)
    if f.kind in (F.WHEEL_STATE, F.WHEELS):
        return "`unlocked`, `locked`, [0, 1]"
    if f.abs_le is not None:
        text = f"[-{limit(f.abs_le)}, {limit(f.abs_le)}]"
    elif any(b is not None for b in (f.gt, f.ge, f.lt, f.le)):
        lo = f"({_bound(f.gt)}" if f.gt is not None else (f"[{_bound(f.ge)}" if f.ge is not None else "(-inf")
        hi = f"{_bound(f.lt)})" if f.lt is not None else (f"{_bound(f.le)}]" if f.le is not None else "inf)")
        text = f"{lo}, {hi}"
    else:
        text = ""
    if f.kind in (F.POINTS, F.OUTLINE):
        return f"{f.min_items} .. {f.max_items} points, each in {text}"
    if f.kind == F.POINT and text:
        return f"each in {text}"
    if f.kind == F.ROWS:
        return f"{f.min_items} .. {f.max_items} rows" + (f", t in {text}" if text else "")
    if f.kind == F.NUMBERS:
        return f"{f.min_items} .. {f.max_items} numbers, each in {text}"
    if f.kind == F.IDS:
        count = f"{f.min_items}" if f.min_items == f.max_items else f"{f.min_items} .. {f.max_items}"
        return f"{count} distinct vehicle ids"
    if f.kind == F.STIFFNESS:
        return f"k in {text}; A in [0, 1e8], B in {text}"
    if f.kind == F.RESTITUTION:
        return f"{text}; a table: 2 .. 50 rows"
    return text


def _meaning(f: Field) -> str:
    text = f.doc
    if f.requires and f.requires != "wheelbase" or (f.requires == "wheelbase" and f.key != "wheelbase"):
        needs = " or ".join((f.requires,) + f.requires_alternatives)
        text = (text + "; " if text else "") + f"only with {needs}"
    return text.replace("|", "\\|")


def _rows(table: Table) -> list[str]:
    rows = []
    for i, f in enumerate(table.fields):
        name = f"`{table.header}`" if i == 0 else ""
        key = f"`{f.key}`"
        rows.append(f"| {name} | {key} | {_unit(f)} | {_default(f)} | {_bounds(f)} | {_meaning(f)} |")
    return rows


def markdown_table() -> str:
    """The table of every scene key: table, key, unit, default, bounds, meaning."""
    lines = ["| table | key | unit | default | bounds | meaning |", "|---|---|---|---|---|---|"]
    order = [F.SCENE, F.IMPACT, F.RESTITUTION_LAW, F.SIMULATION, F.ROAD, F.ZONES, F.VEHICLES, F.CRASH3, F.AXLES,
             F.HITCH, F.WHEEL_TABLE, F.AFTER_IMPACT, F.PRE_IMPACT, F.PLACEMENT, F.OBSTACLES, F.ENGAGED, F.EVIDENCE,
             F.CRUSH_PROFILE, F.EDR]
    for table in order:
        lines.extend(_rows(table))
    lines.append(f"| `[unknowns]` | `\"dotted.name\"` | of the key | none | the key's bounds | {F.UNKNOWNS.doc} |")
    return "\n".join(lines)


def readme_block() -> str:
    """The README's block: the markers and the table between them."""
    return f"{BEGIN}\n{markdown_table()}\n{END}"


def update_readme(path: str | Path) -> bool:
    """Rewrite the generated table in a README; True if it changed."""
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    start, end = text.index(BEGIN), text.index(END) + len(END)
    new = text[:start] + readme_block() + text[end:]
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


if __name__ == "__main__":  # pragma: no cover - the maintainer's command
    changed = update_readme(sys.argv[1] if len(sys.argv) > 1 else "README.md")
    print("README table rewritten" if changed else "README table up to date")
