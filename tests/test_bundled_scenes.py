"""Every scene shipped under scenes/ (every folder, scenes/ricsac included) goes through the
commands a user runs on it -- ``recon check``, ``recon run``, ``recon render`` and ``recon
report`` -- and its result.json is plain JSON, so that none of them rots unseen (issue 21: a
CRASH3 stiffness in the inputs record crashed ``recon run`` on every RICSAC file while the tests
only globbed ``scenes/*.toml``).

The runs are the scenes as written (their own ``duration``), through the command, in process.
Drawing and the report cost more than the run: a few scenes are drawn and reported in the fast
tier, all of them under the ``slow`` marker (CI runs it).
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest

from recon.cli import main

ROOT = Path(__file__).resolve().parents[1]
ALL_TOML = sorted((ROOT / "scenes").rglob("*.toml"))


def _kind(path: Path) -> str:
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    if "vehicles" in data:
        return "scene"
    if "vehicle" in data:
        return "vehicle file"
    return "unknown"


SCENES = [p for p in ALL_TOML if _kind(p) == "scene"]
IDS = [str(p.relative_to(ROOT / "scenes").with_suffix("")) for p in SCENES]
#: drawn and reported in the fast tier: the paper's scene, a RICSAC (CRASH3) one, an obstacle, a pre-impact phase
FAST_PICTURES = {"paper_table1", "ricsac/ricsac07", "wall_glance", "intersection_case", "truck_trailer_car"}
#: scenes of a loss of control without a collision (a jackknife): they must run to rest without an impact
NO_IMPACT = {"jackknife"}


def _strict_loads(text: str) -> object:
    """``json.loads`` that refuses NaN and infinities (which Python's json would accept)."""
    def refuse(name: str) -> None:
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def test_every_toml_under_scenes_is_a_scene_or_a_vehicle_file():
    """Nothing under scenes/ is silently left out of the tests below."""
    assert {p: _kind(p) for p in ALL_TOML if _kind(p) == "unknown"} == {}
    assert len(SCENES) >= 20
    names = set(IDS)
    assert {"paper_table1", "paper_table1_damage", "rear_end_chain", "pole", "wall_glance",
            "spinning_secondary", "ricsac/ricsac01", "ricsac/ricsac12"} <= names


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict:
    """``{scene: folder}`` of the runs made so far in this process (each scene runs once)."""
    return {"root": tmp_path_factory.mktemp("bundled")}


def _run(runs: dict, path: Path, name: str) -> Path:
    if name not in runs:
        out = runs["root"] / name.replace("/", "_")
        assert main(["run", str(path), "--out", str(out), "--no-pictures"]) == 0
        runs[name] = out
    return runs[name]


@pytest.mark.parametrize("path", SCENES, ids=IDS)
def test_scene_checks_runs_and_writes_plain_json(path, runs, capsys):
    name = IDS[SCENES.index(path)]
    assert main(["check", str(path)]) == 0
    _strict_loads(capsys.readouterr().out)  # the resolved scene is JSON too
    out = _run(runs, path, name)
    printed = capsys.readouterr()
    assert "Traceback" not in printed.err
    text = (out / "result.json").read_text(encoding="utf-8")
    data = _strict_loads(text)
    assert data["schema"] == "recon.result/1"
    assert bool(data["impacts"]) != (name in NO_IMPACT), f"{name}: {len(data['impacts'])} impacts"
    if name in NO_IMPACT:
        assert all(v["final"]["at_rest"] for v in data["vehicles"].values())
    for vid, vehicle in data["vehicles"].items():
        assert len(vehicle["trajectory"]) > 2, vid
        assert vehicle["inputs"]["values"]["mass"] > 0
    assert (out / "trajectories.csv").is_file() and (out / "timeline.csv").is_file()
    for impact in data["impacts"]:  # what the impact did at its point: never a negative separation
        assert impact["separation_speed"] is None or impact["separation_speed"] >= 0.0
        e = impact["effective_restitution"]
        assert e is None or 0.0 <= e <= 1.0


def _pictures_param(path: Path, name: str):  # type: ignore[no-untyped-def]
    marks = () if name in FAST_PICTURES else (pytest.mark.slow,)
    return pytest.param(path, name, id=name, marks=marks)


@pytest.mark.parametrize("path, name", [_pictures_param(p, n) for p, n in zip(SCENES, IDS)])
def test_scene_renders_and_reports(path, name, runs, capsys):
    out = _run(runs, path, name)
    assert main(["render", str(out / "result.json")]) == 0
    assert (out / "trajectories.png").stat().st_size > 10_000
    assert main(["report", str(out)]) == 0
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "Traceback" not in capsys.readouterr().err
    assert all(vid in html for vid in _strict_loads((out / "result.json").read_text())["vehicles"])


def test_pictures_of_a_run(tmp_path):
    """recon run with its pictures (the painter's path), on a CRASH3 scene."""
    path = ROOT / "scenes" / "ricsac" / "ricsac07.toml"
    assert main(["run", str(path), "--out", str(tmp_path)]) == 0
    for name in ("trajectories.png", "impact.png", "timeline.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name


def _with_unknowns(tmp_path: Path) -> Path:
    """RICSAC test 7 with its striking speed unknown (the file gives 13 m/s)."""
    text = (ROOT / "scenes" / "ricsac" / "ricsac07.toml").read_text(encoding="utf-8")
    scene = tmp_path / "ricsac07_unknown.toml"
    scene.write_text(text + '\n[unknowns]\n"vehicles.v1.speed" = [11.0, 15.0]\n', encoding="utf-8")
    return scene


@pytest.mark.slow  # a fit through the command, reported (about 4 s of CPU)
def test_a_fit_of_a_ricsac_scene_writes_its_files(tmp_path, capsys):
    scene = _with_unknowns(tmp_path)
    out = tmp_path / "fit"
    assert main(["fit", str(scene), "--out", str(out), "--generations", "1", "--population", "2",
                 "--polish", "2", "--workers", "1", "--no-progress"]) == 0
    for name in ("best_fit.toml", "fit.json", "history.csv", "residuals.csv", "result.json"):
        assert (out / name).is_file(), name
    fit = _strict_loads((out / "fit.json").read_text())
    assert 11.0 <= fit["best"]["vehicles.v1.speed"] <= 15.0
    inputs = _strict_loads((out / "result.json").read_text())["vehicles"]["v1"]["inputs"]["values"]
    assert inputs["stiffness"] == {"A": 62400.0, "B": 230000.0}
    assert main(["report", str(out)]) == 0


@pytest.mark.slow  # a Monte Carlo through the command (about 5 s of CPU)
def test_a_montecarlo_of_a_ricsac_scene_writes_its_files(tmp_path):
    scene = _with_unknowns(tmp_path)
    out = tmp_path / "mc"
    assert main(["montecarlo", str(scene), "--samples", "4", "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 0
    for name in ("samples.csv", "summary.json", "result.json", "histograms.png"):
        assert (out / name).is_file(), name
    summary = _strict_loads((out / "summary.json").read_text())
    assert summary["samples"] == 4 and summary["finished"] == 4 and not summary["failed"]
    assert _strict_loads((out / "result.json").read_text())["vehicles"]["v2"]["inputs"]["values"]["stiffness"] == \
        {"A": 24600.0, "B": 460000.0}
    assert main(["report", str(out)]) == 0
