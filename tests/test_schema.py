"""``recon schema`` (issue 12): a JSON Schema (draft 2020-12) derived from the declared format.

Every bundled scene and vehicle file validates against it; every bad scene whose fault is one
key's type, choice or bound fails it (rules between keys are the loader's alone).
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import jsonschema
import pytest

from recon.cli import main
from recon.errors import SceneError
from recon.scene import fields as F
from recon.scene import load_scene
from recon.scene.json_schema import scene_schema, vehicle_schema

ROOT = Path(__file__).resolve().parents[1]
BAD = ROOT / "tests" / "data" / "bad_scenes"
SCENES = sorted((ROOT / "scenes").glob("*.toml")) + sorted((ROOT / "tests" / "data" / "differential").glob("*.toml"))
VEHICLE_FILES = sorted((ROOT / "scenes" / "vehicles").glob("*.toml"))
#: reasons of faults one key makes alone: the schema must catch these
ONE_KEY = ("must be a number", "must be an integer", "must be a string", "must be a non-empty string",
           "must be true or false", "must be an array", "must be a table", "must be a finite number",
           "unknown value", "unknown key", "missing required key", "must be >", "must be <", "must be between",
           "must have at most", "must be a row")
#: bounds that name another key (wheelbase <= length, reaction_time < duration) are the loader's, and so
#: are the bounds of an inputs row's columns (the schema checks rows of three numbers)
BETWEEN_KEYS = ("length (", "width (", "wheelbase (", "duration (", "pre-impact times are")


def _json(value: object) -> object:
    """A TOML document as JSON sees it: no nan or inf (a converter must write them as text)."""
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


_VALIDATORS: dict[str, jsonschema.Draft202012Validator] = {}


def _validator(schema: dict) -> jsonschema.Draft202012Validator:
    """A validator of ``schema``, which is first checked against the 2020-12 meta-schema (once
    per distinct schema: the check costs a third of a second, the validation a millisecond)."""
    key = json.dumps(schema, sort_keys=True)
    if key not in _VALIDATORS:
        jsonschema.Draft202012Validator.check_schema(schema)
        _VALIDATORS[key] = jsonschema.Draft202012Validator(schema)
    return _VALIDATORS[key]


def test_the_schema_is_valid_draft_2020_12(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == scene_schema()
    assert printed["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    _validator(printed)
    assert main(["schema", "--vehicle"]) == 0
    _validator(json.loads(capsys.readouterr().out))


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_every_bundled_scene_validates(path: Path) -> None:
    errors = [e.message for e in _validator(scene_schema()).iter_errors(_json(tomllib.loads(path.read_text())))]
    assert errors == []


@pytest.mark.parametrize("path", VEHICLE_FILES, ids=lambda p: p.stem)
def test_every_vehicle_file_validates(path: Path) -> None:
    errors = [e.message for e in _validator(vehicle_schema()).iter_errors(_json(tomllib.loads(path.read_text())))]
    assert errors == []


def _one_key_faults() -> list[Path]:
    out = []
    for path in sorted(BAD.glob("*.toml")):
        try:
            load_scene(path)
        except SceneError as err:
            if err.field in ("toml", "file"):
                continue
            if err.reason.startswith(ONE_KEY) and not any(b in err.reason for b in BETWEEN_KEYS) \
                    and not _between_keys(err):
                out.append(path)
    return out


def _between_keys(err: SceneError) -> bool:
    """A fault the schema cannot see alone: a key required only with another (corner-to-side's
    angle_deg), an unknown's bound (the named key's), or a TOML float such as 16.0, which JSON
    counts as an integer."""
    key = err.field.rsplit(".", 1)[-1]
    if err.field.startswith("unknowns.") and err.reason.startswith(("must be >", "must be <", "must be between")):
        return True  # an unknown's bounds are those of the key it names
    if err.reason == "missing required key":
        return not any(f.key == key and f.required for t in F.TABLES.values() for f in t.fields)
    return err.reason.startswith("must be an integer, got float") and err.reason.endswith(".0")


ONE_KEY_FAULTS = _one_key_faults()


def test_enough_bad_scenes_are_one_key_faults() -> None:
    assert len(ONE_KEY_FAULTS) >= 40


@pytest.mark.parametrize("path", ONE_KEY_FAULTS, ids=lambda p: p.stem)
def test_a_bad_scene_of_type_choice_or_bound_fails_the_schema(path: Path) -> None:
    document = _json(tomllib.loads(path.read_text(encoding="utf-8")))
    assert not _validator(scene_schema()).is_valid(document)


def test_units_pass_the_schema_and_words_do_not() -> None:
    doc = tomllib.loads((ROOT / "scenes" / "paper_table1.toml").read_text(encoding="utf-8"))
    validator = _validator(scene_schema())
    doc["vehicles"][0]["speed"] = "36 km/h"
    doc["vehicles"][0]["stiffness"] = "350 kN/m^2"
    assert validator.is_valid(doc)
    doc["vehicles"][0]["speed"] = "fast"
    assert not validator.is_valid(doc)


def test_the_readme_table_is_the_generated_one() -> None:
    from recon.scene.format_table import BEGIN, END, readme_block

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    written = text[text.index(BEGIN):text.index(END) + len(END)]
    assert written == readme_block(), "README's scene table differs: python -m recon.scene.format_table README.md"


def test_the_readme_table_follows_the_declaration(monkeypatch: pytest.MonkeyPatch) -> None:
    from dataclasses import replace

    from recon.scene.format_table import markdown_table

    before = markdown_table()
    changed = replace(F.IMPACT, fields=F.IMPACT.fields + (F.Field("new_key", F.NUMBER, "a new key", unit="s",
                                                                    default=1.0, gt=0.0, le=2.0),))
    monkeypatch.setattr(F, "IMPACT", changed)
    after = markdown_table()
    assert after != before
    assert "|  | `new_key` | s | 1 | (0, 2] | a new key |" in after.splitlines()
