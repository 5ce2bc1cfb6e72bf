"""What ``recon fit`` and ``recon montecarlo`` write about their scene: ``best_fit.toml`` is the scene
file as written with only the fitted values changed, and ``--impact-model`` reaches every trial
and is recorded."""

from __future__ import annotations

import argparse
import csv
import difflib
import json
import tomllib
from pathlib import Path

import pytest

from recon.cli import _parser, main
from recon.scene.quantity import parse_quantity
from recon.scene.toml_edit import in_unit_of, with_values

ROOT = Path(__file__).resolve().parents[1]
CROSSING = ROOT / "scenes" / "fit_crossing.toml"
QUICK = ["--generations", "1", "--population", "2", "--polish", "2", "--workers", "1", "--no-progress"]

#: the crossing case written as a case file is: a citation, assumptions in comments, a speed with a
#: unit, odd spacing and indentation, an inline table, a position given with a unit
CASE = '''\
# Case 2024-117, Main St / 5th Ave.  Source: police report p. 4, measured by J. Doe.
# Assumption: both drivers locked their wheels right after the impact (skid marks, photo 12).

[scene]
name    =   "case_2024_117"     # as filed
description = "crossing collision, speeds unknown"

[impact]
model = "incremental"
mu = 0.5
dt = 0.005

[simulation]
duration = 8.0

[road]
mu = 0.8   # dry asphalt, skid test

[[vehicles]]
    id = "a"
    mass = 1500                 # kerb weight + driver
    yaw_inertia = 2500
    length = 4.5
    width = 1.8
    stiffness = "350 kN/m^2"
    position = [ "-10.0 m",  0.0 ]
    heading_deg = 0.0
    speed = "50 km/h"           # the driver said "about 50"
    wheelbase = 2.7
    after_impact = { wheels = "locked" }

[[vehicles]]
id = "b"
mass = 1300
yaw_inertia = 2000
length = 4.2
width = 1.75
stiffness = 350e3
position = [1.0, -9.0]
heading_deg = 90.0
speed = 14.0        # m/s: a guess
wheelbase = 2.55

[vehicles.after_impact]
wheels = "locked"

[unknowns]
"vehicles.a.speed" = ["30 km/h", "85 km/h"]
"vehicles.b.speed" = [6.0, 20.0]

[[evidence]]
vehicle = "a"
rest = [10.24, 5.41]   # tape measure from the kerb line
tolerance = 1.0

[[evidence]]
vehicle = "b"
rest = [5.01, 0.66]
tolerance = 1.0
'''


@pytest.fixture(scope="module")
def case_fit(tmp_path_factory) -> dict:
    base = tmp_path_factory.mktemp("case")
    scene = base / "case.toml"
    scene.write_text(CASE)
    out = base / "fit"
    assert main(["fit", str(scene), "--out", str(out), *QUICK]) == 0
    return {"scene": scene, "out": out, "fit": json.loads((out / "fit.json").read_text()),
            "text": (out / "best_fit.toml").read_text()}


def _body(text: str) -> list[str]:
    """best_fit.toml without its header comment (the lines before the first blank line)."""
    lines = text.splitlines()
    assert lines[0].startswith("# Best fit of "), lines[0]
    return lines[lines.index("") + 1:]


@pytest.mark.slow  # a fit through the command (the module fixture: about 4 s of CPU)
def test_best_fit_differs_from_the_scene_only_in_the_fitted_values(case_fit):
    source = CASE.splitlines()
    body = _body(case_fit["text"])
    changed = [(a, b) for a, b in zip(source, body) if a != b]
    assert len(body) == len(source)  # no line added, none dropped: comments, evidence, unknowns kept
    assert [a.split("=")[0] for a, _ in changed] == ["    speed ", "speed "]  # the two fitted values only
    a_line, b_line = (b for _, b in changed)
    assert a_line.endswith('           # the driver said "about 50"')  # the comment stays on its line, in place
    assert b_line.endswith("        # m/s: a guess")
    assert a_line.split('"')[1].endswith(" km/h")  # the unit the user wrote is kept
    # and nothing else differs, character for character
    diff = [d for d in difflib.ndiff(source, body) if d[:1] in "+-"]
    assert len(diff) == 4, diff


@pytest.mark.slow  # the fit fixture's (about 4 s of CPU)
def test_best_fit_loads_and_gives_the_fitted_values_exactly(case_fit, tmp_path):
    data = tomllib.loads(case_fit["text"])
    best = case_fit["fit"]["best"]
    a = next(v for v in data["vehicles"] if v["id"] == "a")
    b = next(v for v in data["vehicles"] if v["id"] == "b")
    assert parse_quantity(a["speed"], "m/s") == best["vehicles.a.speed"]  # to the last bit
    assert b["speed"] == best["vehicles.b.speed"]
    assert data["road"]["mu"] == 0.8 and a["stiffness"] == "350 kN/m^2"  # the rest as written
    # the file reproduces the fit: the same run, bit for bit
    assert main(["run", str(case_fit["out"] / "best_fit.toml"), "--out", str(tmp_path), "--no-pictures"]) == 0
    rerun = json.loads((tmp_path / "result.json").read_text())
    shown = json.loads((case_fit["out"] / "result.json").read_text())
    for vid in ("a", "b"):
        assert rerun["vehicles"][vid]["final"] == shown["vehicles"][vid]["final"]


@pytest.mark.parametrize("written, si, unit", [("50 km/h", 16.035512345678901, "m/s"), ("36 km/h", 15.0, "m/s"),
                                               ("30 mph", 13.4112, "m/s"), ("-10 ft", -2.9137, "m"),
                                               ("350 kN/m^2", 412345.678, "N/m^2")])
def test_a_value_in_a_unit_reads_back_exactly(written, si, unit):
    text = in_unit_of(written, si, unit)
    assert text is not None and text.endswith(" " + written.split(" ", 1)[1])
    assert parse_quantity(text, unit) == si
    assert in_unit_of("36 km/h", 15.0, "m/s") == "54 km/h"  # the fewest digits that are exact


def test_a_value_with_no_exact_decimal_in_its_unit_falls_back_to_si_and_says_so(monkeypatch):
    import recon.scene.toml_edit as edit

    monkeypatch.setattr(edit, "in_unit_of", lambda *a: None)
    text = with_values('[[vehicles]]\nid = "a"\nspeed = "50 km/h"   # said\n', {"vehicles.a.speed": 12.5}, "x.toml")
    assert text.splitlines()[2] == 'speed = 12.5   # m/s (was written in km/h); said'


def test_a_missing_key_and_table_are_added_and_a_bad_name_is_the_overrides_error():
    from recon.errors import SceneError

    text = with_values('# top\n[[vehicles]]\nid = "a"   # car\n', {"vehicles.a.after_impact.drag": 0.25,
                                                                  "road.mu": 0.7}, "x.toml")
    data = tomllib.loads(text)
    assert data["vehicles"][0]["after_impact"]["drag"] == 0.25 and data["road"]["mu"] == 0.7
    assert text.startswith('# top\n[[vehicles]]\nid = "a"   # car\n')
    with pytest.raises(SceneError, match="no vehicle with id 'c'"):
        with_values('[[vehicles]]\nid = "a"\n', {"vehicles.c.speed": 1.0}, "x.toml")


# ---- --impact-model --------------------------------------------------------------------------


def _option(parser: argparse.ArgumentParser, command: str, flag: str) -> argparse.Action:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return next(a for a in sub.choices[command]._actions if flag in a.option_strings)


def test_fit_and_montecarlo_take_impact_model_as_run_does():
    parser = _parser()
    run = _option(parser, "run", "--impact-model")
    for command in ("fit", "montecarlo"):
        opt = _option(parser, command, "--impact-model")
        assert (opt.help, opt.metavar, opt.choices, opt.default) == (run.help, run.metavar, run.choices, run.default)


@pytest.mark.parametrize("command", [["fit", *QUICK], ["montecarlo", "--samples", "2", "--workers", "1",
                                                       "--no-progress"]])
def test_an_unknown_impact_model_is_one_line_before_any_work(command, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([command[0], str(CROSSING), "--out", str(out), *command[1:], "--impact-model", "rigdi"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["--impact-model: unknown impact model 'rigdi' (did you mean 'rigid'?); known: incremental, rigid"]
    assert not out.exists()


def _trial(values: dict, model: str) -> dict:
    from recon.analysis.reconstruct import Problem
    from recon.result.run import simulate

    problem = Problem.from_file(CROSSING)
    return simulate(problem.scene(values), impact_model=model).to_dict()


def test_fit_passes_the_impact_model_to_every_trial_and_records_it(tmp_path):
    out = tmp_path / "fit"
    assert main(["fit", str(CROSSING), "--out", str(out), *QUICK, "--impact-model", "rigid"]) == 0
    fit = json.loads((out / "fit.json").read_text())
    assert fit["impact_model"] == "rigid"
    assert json.loads((out / "result.json").read_text())["settings"]["impact_model"] == "rigid"
    assert tomllib.loads((out / "best_fit.toml").read_text())["impact"]["model"] == "rigid"  # reproduces the fit
    # a trial of the search (the first generation's best), not only the best fit's run, was rigid
    from recon.analysis.reconstruct import Problem, evaluate

    first = fit["history"][0]
    rigid = evaluate(Problem.from_file(CROSSING, impact_model="rigid"), first["values"]).objective
    incremental = evaluate(Problem.from_file(CROSSING), first["values"]).objective
    assert first["objective"] == rigid != incremental


@pytest.mark.slow  # a Monte Carlo through the command (about 3.5 s of CPU)
def test_montecarlo_passes_the_impact_model_to_every_sample_and_records_it(tmp_path):
    out = tmp_path / "mc"
    assert main(["montecarlo", str(CROSSING), "--samples", "3", "--out", str(out), "--workers", "1", "--no-progress",
                 "--impact-model", "rigid"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["impact_model"] == "rigid"
    assert json.loads((out / "result.json").read_text())["settings"]["impact_model"] == "rigid"
    with (out / "samples.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if not r["error"] and r["a.delta_v"] not in ("", "nan")]
    assert rows
    for row in rows:
        values = {"vehicles.a.speed": float(row["vehicles.a.speed"]), "vehicles.b.speed": float(row["vehicles.b.speed"])}
        rigid = _trial(values, "rigid")["impacts"][0]["delta_v"]["a"]
        incremental = _trial(values, "incremental")["impacts"][0]["delta_v"]["a"]
        assert float(row["a.delta_v"]) == rigid != incremental


@pytest.mark.slow  # the fit fixture's (about 4 s of CPU)
def test_without_the_flag_the_scene_model_is_recorded(case_fit):
    assert case_fit["fit"]["impact_model"] == "incremental"
    assert tomllib.loads(case_fit["text"])["impact"]["model"] == "incremental"
