"""The declared scene format reads every scene exactly as the hand-written loader did.

``tests/data/differential/loader_before.json`` is a JSON dump of ``dataclasses.asdict`` of the
Scene that the loader of commit 4fdc333 (before the format was declared once, issue 12) made of
every bundled scene and of the scenes in ``tests/data/differential`` (``every_key.toml`` uses every
key that loader knew). The dump was made with that code before it was replaced; floats are
stored by their exact repr, so the comparison is bit for bit.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict
from pathlib import Path

import pytest

from recon.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
DUMP = json.loads((ROOT / "tests" / "data" / "differential" / "loader_before.json").read_text(encoding="utf-8"))
#: keys the new format adds, and the value each takes in scenes that do not use the new features
NEW_KEYS = {"warnings": [], "estimated": [], "pre_impact": None, "profile": None, "axles": [], "hitch": None,
            "engaged": [], "vehicles": [],  # (vehicles: an evidence's; the scene's were there before)
            "recorder": None}  # an evidence's event data recorder (issue 24)
#: scenes that now warn (issue 11): the warnings expected
WARNED = {
    "tests/data/differential/momentum_rest_latch_during_impact.toml": [
        "vehicles[1].length: 4.5543 disagrees with the outline's length (4.033 m); the outline is the shape, "
        "length sets only the default tracks and the wheelbase bound (leave it out to use the outline's)",
        "vehicles[1].width: 1.5995 disagrees with the outline's width (1.453 m); the outline is the shape, "
        "width sets only the default tracks and the wheelbase bound (leave it out to use the outline's)",
    ],
}


def _differences(before: object, now: object, where: str = "") -> list[str]:
    """Every place where two JSON trees differ (NaN equals NaN; int and float differ)."""
    if isinstance(before, dict) and isinstance(now, dict):
        out = []
        for key in sorted(set(before) | set(now)):
            if key not in before:
                if key not in NEW_KEYS or now[key] != NEW_KEYS[key]:
                    out.append(f"{where}.{key}: new key with {now[key]!r}")
            elif key not in now:
                out.append(f"{where}.{key}: missing")
            else:
                out.extend(_differences(before[key], now[key], f"{where}.{key}"))
        return out
    if isinstance(before, list) and isinstance(now, list):
        if len(before) != len(now):
            return [f"{where}: {len(before)} entries before, {len(now)} now"]
        return [d for i, (a, b) in enumerate(zip(before, now)) for d in _differences(a, b, f"{where}[{i}]")]
    if isinstance(before, float) and isinstance(now, float) and math.isnan(before) and math.isnan(now):
        return []
    if type(before) is not type(now) or before != now:
        return [f"{where}: {before!r} before, {now!r} now"]
    return []


#: bundled scenes that use keys the old loader did not have (tested against the old ones elsewhere)
NEWER = {"scenes/paper_table1_vehicle_files.toml", "scenes/intersection_case.toml", "scenes/truck_trailer_car.toml",
         "scenes/jackknife.toml", "scenes/engaged_intersection.toml", "scenes/edr_case.toml"}


def test_the_dump_covers_every_bundled_scene() -> None:
    bundled = {p.relative_to(ROOT).as_posix() for p in (ROOT / "scenes").glob("*.toml")} - NEWER
    assert bundled <= set(DUMP["scenes"]), bundled - set(DUMP["scenes"])
    assert len(DUMP["scenes"]) >= 17


def _resolved(scene) -> dict:  # type: ignore[no-untyped-def]
    """asdict of a scene without its provenance (the document read, where each vehicle key came
    from): the record of the input, not what the loader made of it."""
    now = json.loads(json.dumps(asdict(scene)))
    now.pop("document")
    for vehicle in now["vehicles"]:
        vehicle.pop("sources")
    return now


@pytest.mark.parametrize("name", sorted(DUMP["scenes"]))
def test_same_scene_as_the_old_loader(name: str) -> None:
    scene = load_scene(ROOT / name)
    assert list(scene.warnings) == WARNED.get(name, [])
    now = _resolved(scene)
    now.pop("path")
    now["warnings"] = []
    assert _differences(DUMP["scenes"][name], now) == []


def test_the_comparison_can_fail() -> None:
    name = "scenes/paper_table1.toml"
    now = _resolved(load_scene(ROOT / name))
    now["vehicles"][0]["mass"] += 1e-9
    now["warnings"] = ["x"]
    now.pop("path")
    assert len(_differences(DUMP["scenes"][name], now)) == 2
