"""What several verbs of the ``recon`` command write: files whole or not at all, CSV and JSON text,
a value's unit."""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["write_all", "csv_text", "json_text", "unit_of"]


def write_all(out: Path, files: dict[str, str | bytes]) -> None:
    """Write every file through a temporary name, then rename them all: whole or nothing."""
    from recon.plumbing.output_files import StagedFiles

    with StagedFiles(out) as staged:
        for name, content in files.items():
            staged.bytes(name, content.encode("utf-8") if isinstance(content, str) else content)


def csv_text(columns: list[str], rows: list[dict]) -> str:
    """A CSV table: floats by ``repr`` (they round-trip exactly), None as empty."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow(["" if row.get(c) is None else (repr(row[c]) if isinstance(row[c], float) else row[c]) for c in columns])
    return buf.getvalue()


def unit_of(name: str) -> str:
    """`` m/s`` after the value of a dotted name (SI; "" for a number without a unit)."""
    from recon.scene.overrides import parameter_unit

    unit = parameter_unit(name)
    return f" {unit}" if unit else ""


def json_text(data: object) -> str:
    """JSON of ``data`` as plain data, inf and nan written as null (:func:`recon.result.record.plain_json`)."""
    from recon.result.record import plain_json

    return json.dumps(plain_json(data), indent=1, allow_nan=False)


def problem_of(args, needs_evidence: str | None = None):  # type: ignore[no-untyped-def]
    """The scene of ``args.scene`` read as a reconstruction problem (with ``args.impact_model``),
    its warnings printed once, each one line; ``needs_evidence`` (the study's name, "a fit"):
    a scene without ``[[evidence]]`` is then one line naming it."""
    from recon.analysis.reconstruct import Problem
    from recon.errors import ReconError
    from recon.plumbing.terminal import held_warnings, warning_line

    with held_warnings():  # a scene at fault is one line
        problem = Problem.from_file(args.scene, impact_model=args.impact_model)
    if needs_evidence and not problem.evidence:
        raise ReconError(f"{args.scene}: evidence: {needs_evidence} needs at least one [[evidence]] entry")
    for warning in problem.warnings:
        warning_line(warning)
    return problem
