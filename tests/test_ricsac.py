"""The RICSAC suite (scenes/ricsac): recon measured against staged collisions, in CI.

``scenes/ricsac/expected.json`` records the suite's scores with the files as written; a change that
makes recon worse on these real crashes by more than the recorded slack fails here. The record is
updated on purpose (``python tools/bench_validation.py --record``), never by the tests.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from recon.cli import main
from scenes import ROOT

SUITE = ROOT / "scenes" / "ricsac"
EXPECTED = json.loads((SUITE / "expected.json").read_text(encoding="utf-8"))
DATA = SUITE / "data"  #: the tables the scenes are written from (in the project: every clone has them)
GENERATOR = ROOT / "tools" / "make_ricsac_scenes.py"


def _files() -> list[Path]:
    return sorted(SUITE.glob("ricsac*.toml"))


def test_every_file_has_the_same_impact_table():
    """One global [impact] setting for the whole suite: nothing is tuned per test."""
    tables = {f.name: tomllib.loads(f.read_text(encoding="utf-8"))["impact"] for f in _files()}
    assert len(tables) >= 10
    first = next(iter(tables.values()))
    assert all(t == first for t in tables.values()), tables
    assert EXPECTED["impact"] == first  # the record was made with this setting


def test_the_files_are_those_the_generator_writes_from_the_data(tmp_path):
    subprocess.run([sys.executable, str(GENERATOR), "--out", str(tmp_path)], check=True, capture_output=True)
    with (DATA / "tests.csv").open(newline="", encoding="utf-8") as fh:
        tests = [row["test"] for row in csv.DictReader(fh)]
    assert sorted(p.name for p in tmp_path.glob("*.toml")) == sorted(f"ricsac{int(t):02d}.toml" for t in tests)
    for made in tmp_path.glob("*.toml"):
        assert made.read_text(encoding="utf-8") == (SUITE / made.name).read_text(encoding="utf-8"), made.name


def _tables_with(tmp_path: Path, test: str, vehicle: str, **changes: str) -> Path:
    """A copy of the tables holding only ``test``, one value of one vehicle's row changed."""
    data = tmp_path / "data"
    data.mkdir()
    for name in ("tests.csv", "vehicles.csv", "separation.csv"):
        with (DATA / name).open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            rows = [r for r in reader if r["test"] == test]
            fields = reader.fieldnames
        for r in rows:
            if name == "vehicles.csv" and r["vehicle"] == vehicle:
                r.update(changes)
        with (data / name).open("w", newline="", encoding="utf-8") as fh:
            writer = csv.DictWriter(fh, fieldnames=fields)
            writer.writeheader()
            writer.writerows(rows)
    return data


def test_a_corner_past_the_end_of_the_struck_side_is_put_at_that_end_and_the_header_says_so(tmp_path):
    """Test 9 with the struck car's side damage narrowed to 0.4 m and centred 2.2 m forward of its
    CG (2.0 .. 2.4 m: on its side, 2.51 m long forward of the CG): the placement rule puts the
    striking corner 0.73 m further forward, past the front end of that side, which [placement]
    refuses. The generator writes a scene recon loads, the corner at that end, and says so."""
    from recon.scene import load_scene

    data = _tables_with(tmp_path, "9", "2", damage_offset_D_cm="220", damage_width_L_cm="40")
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, str(GENERATOR), str(data), "--out", str(out)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    written = out / "ricsac09.toml"
    text = written.read_text(encoding="utf-8")
    doc = tomllib.loads(text)
    v2 = next(v for v in doc["vehicles"] if v["id"] == "v2")
    assert doc["placement"]["offset"] == v2["cg_to_front"]  # the front end of the struck side
    header = " ".join(line[2:] for line in text.splitlines() if line.startswith("# "))
    assert "Clamped: the rule gives offset = 2.93 m, past the front end of vehicle 2's side" in header, header
    assert "clamped" in done.stdout
    scene = load_scene(written)  # recon takes it
    assert {v.id for v in scene.vehicles} == {"v1", "v2"}


def test_the_clamp_keeps_an_offset_on_the_side_and_puts_one_past_either_end_at_that_end():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_ricsac_scenes", GENERATOR)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    assert tool.side_offset(1.0, 2.5, 5.0) == (1.0, "")
    assert tool.side_offset(2.5, 2.5, 5.0) == (2.5, "")  # the end itself is on the side
    inside_front, note = tool.side_offset(2.6, 2.5, 5.0)
    assert inside_front == 2.5 and "past the front end" in note
    inside_rear, note = tool.side_offset(-2.6, 2.5, 5.0)
    assert inside_rear == -2.5 and "past the rear end" in note


def test_a_row_inside_the_struck_side_is_not_clamped(tmp_path):
    data = _tables_with(tmp_path, "9", "2")
    out = tmp_path / "out"
    subprocess.run([sys.executable, str(GENERATOR), str(data), "--out", str(out)], check=True, capture_output=True)
    text = (out / "ricsac09.toml").read_text(encoding="utf-8")
    assert "Clamped" not in text
    assert text == (SUITE / "ricsac09.toml").read_text(encoding="utf-8")


def test_a_row_that_gives_a_scene_recon_refuses_writes_no_file_and_says_why_in_one_line(tmp_path):
    data = _tables_with(tmp_path, "9", "1", mass_kg="-1500")
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, str(GENERATOR), str(data), "--out", str(out)], capture_output=True,
                          text=True)
    assert done.returncode == 2
    assert not list(out.glob("*.toml")) and not list(out.glob("*")), list(out.iterdir())
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "test 9" in lines[0] and "mass" in lines[0], done.stderr


def _value(summary: dict, dotted: str) -> float:
    node = summary
    for part in dotted.split("/"):
        node = node[part]
    return float(node)


@pytest.fixture(scope="module")
def summary(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("validate")
    assert main(["validate", str(SUITE), "--out", str(out)]) == 0
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


def _regressions(summary: dict) -> list[str]:
    """Every recorded score that this summary makes worse by more than its slack."""
    failures = []
    for name, spec in EXPECTED["metrics"].items():
        now, then, slack = _value(summary, spec["path"]), spec["value"], spec["slack"]
        worse = {"higher": now > then + slack, "lower": now < then - slack,
                 "farther_from_zero": abs(now) > abs(then) + slack}[spec["worse"]]
        if worse:
            failures.append(f"{name}: {now:.4g} now, {then:.4g} recorded ({spec['worse']} is worse, slack {slack})")
    for scene, then in EXPECTED["impulse_abs_error_pct"].items():
        now = abs(summary["impulse"]["per_scene"][scene]["error_pct"])
        if now > then + EXPECTED["impulse_slack_pct"]:
            failures.append(f"{scene}: impulse error {now:.2f} % now, {then:.2f} % recorded")
    return failures


@pytest.mark.snapshot
def test_recon_is_not_worse_on_real_crashes_than_recorded(summary):
    failures = _regressions(summary)
    assert not failures, "\n".join(failures)


@pytest.mark.snapshot
def test_the_comparison_fails_on_a_worse_model(tmp_path):
    """The guard trips on a model that is worse on these crashes: the plastic impact (restitution 0)."""
    assert main(["validate", str(SUITE), "--out", str(tmp_path), "--set", "impact.restitution=0"]) == 0
    worse = json.loads((tmp_path / "summary.json").read_text(encoding="utf-8"))
    failures = _regressions(worse)
    assert any(f.startswith("impulse_mean_abs_error_pct") for f in failures), failures
