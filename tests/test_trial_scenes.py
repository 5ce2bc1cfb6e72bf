"""A trial's scene from the fast path is the scene a fresh read gives (issue 25).

A fit's or Monte Carlo's trials set the unknowns on the problem's document sharing every part
they do not reach (``apply_overrides(..., share=True)``), and ``scene_from_dict`` with a
``SceneCache`` reads again only the parts that changed. These tests compare that with the
slow path -- a deep copy of the document, validated from scratch -- for sampled unknowns of
every kind on every bundled scene (dataclass equality of the whole Scene, its warnings and
document included), for values that break a rule (the same one-line error both ways, and the
cache still right after it), and count the reads of the static parts (vehicle files, meshes).
"""

from __future__ import annotations

import copy
import random
from pathlib import Path

import pytest

from recon.errors import SceneError
from recon.scene import toml_loader
from recon.scene.document import read_document
from recon.scene.overrides import apply_overrides
from recon.scene.toml_loader import SceneCache, scene_from_dict

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = sorted((ROOT / "scenes").glob("*.toml"))


def _document(path: Path) -> dict:
    data, _ = read_document(path)
    return {k: v for k, v in data.items() if k not in ("evidence", "unknowns")}


def _numbers(data: dict) -> dict[str, float]:
    """Dotted names of numbers a study might vary in this document, with their values."""
    out: dict[str, float] = {}

    def number(value: object) -> bool:
        return type(value) in (int, float)

    for table in ("impact", "road", "placement", "simulation"):
        for key, value in (data.get(table) or {}).items():
            if number(value) and key not in ("duration", "dt", "output_interval", "max_duration"):
                out[f"{table}.{key}"] = value
    for k, zone in enumerate((data.get("road") or {}).get("zones", [])):
        out[f"road.zones[{k}].mu"] = zone["mu"]
    for v in data.get("vehicles", []):
        vid = v["id"]
        for key in ("speed", "mass", "stiffness", "yaw_inertia", "heading_deg", "steer_deg", "rolling_resistance"):
            if number(v.get(key)):
                out[f"vehicles.{vid}.{key}"] = v[key]
        if isinstance(v.get("position"), list):
            out[f"vehicles.{vid}.position[0]"] = v["position"][0]
        for sub in ("pre_impact", "after_impact"):
            for key, value in (v.get(sub) or {}).items():
                if number(value):
                    out[f"vehicles.{vid}.{sub}.{key}"] = value
    for o in data.get("obstacles", []):
        if number(o.get("stiffness")):
            out[f"obstacles.{o['id']}.stiffness"] = o["stiffness"]
    return out


def _outcome(doc: dict, path: str, cache: SceneCache | None):  # type: ignore[no-untyped-def]
    try:
        return scene_from_dict(doc, path, cache=cache)
    except SceneError as exc:
        return f"SceneError: {exc}"


def _both(data: dict, values: dict, path: str, cache: SceneCache):  # type: ignore[no-untyped-def]
    fast = _outcome(apply_overrides(data, values, path, share=True), path, cache)
    slow = _outcome(apply_overrides(data, values, path), path, None)
    return fast, slow


def _varied(value: float, rng: random.Random) -> float:
    return value * rng.uniform(0.9, 1.1) if value else rng.uniform(-0.5, 0.5)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_sampled_unknowns_give_the_scene_a_fresh_read_gives(path: Path) -> None:
    data = _document(path)
    before = copy.deepcopy(data)
    names = _numbers(data)
    assert len(names) >= 4, names  # every bundled scene has a few numbers to vary
    rng = random.Random(path.stem)
    cache = SceneCache()
    studies = [[name] for name in names] + [list(names)] + [rng.sample(list(names), 2) for _ in range(4)]
    compared = errors = 0
    for chosen in studies:
        for _ in range(3):  # several trials of one study share the cache, as a worker's do
            values = {name: _varied(names[name], rng) for name in chosen}
            fast, slow = _both(data, values, str(path), cache)
            assert fast == slow, (chosen, values)
            compared += 1
            errors += isinstance(fast, str)
    assert data == before  # the problem's document is never changed
    assert compared - errors > len(studies)  # most trials made a scene


#: (scene, dotted name, a bad value): the one-line message must be the fresh read's
BAD = [
    ("intersection_case.toml", "vehicles.sedan.mass", -1450.0),
    ("intersection_case.toml", "vehicles.suv.speed", 150.0),
    ("intersection_case.toml", "vehicles.sedan.speed", "fast"),
    ("intersection_case.toml", "road.mu", -0.2),
    ("intersection_case.toml", "road.zones[0].mu", -0.1),
    ("intersection_case.toml", "placement.offset", 9.0),
    ("intersection_case.toml", "placement.angle_deg", -130.0),
    ("intersection_case.toml", "vehicles.sedan.pre_impact.reaction_time", 5.0),
    ("intersection_case.toml", "vehicles.sedan.pre_impact.braking", 1.5),
    ("intersection_case.toml", "impact.mu", True),
    ("paper_table1_vehicle_files.toml", "vehicles.v1.mass", 0.0),
    ("paper_table1_vehicle_files.toml", "vehicles.v2.heading_deg", "north"),
    ("mesh_sedan_into_car.toml", "vehicles.sedan.mesh_units", "km"),
    ("pole.toml", "vehicles[0].position[0]", 1e9),
    ("rear_end_chain.toml", "vehicles[1].position[0]", 3.0),
]


@pytest.mark.parametrize("scene, name, bad", BAD, ids=[f"{s.split('.')[0]}:{n}" for s, n, _ in BAD])
def test_a_bad_value_gives_the_same_one_line_error_both_ways(scene: str, name: str, bad: object) -> None:
    path = ROOT / "scenes" / scene
    data = _document(path)
    cache = SceneCache()
    good = scene_from_dict(apply_overrides(data, {}, str(path), share=True), str(path), cache=cache)
    assert good == scene_from_dict(apply_overrides(data, {}, str(path)), str(path))  # and the cache is warm
    fast, slow = _both(data, {name: bad}, str(path), cache)
    assert isinstance(slow, str), f"{name} = {bad!r} should be refused"
    assert fast == slow
    assert "\n" not in fast
    # and the cache is not spoilt: a good trial after the bad one is the fresh read's scene
    names = _numbers(data)
    rng = random.Random(1)
    values = {n: _varied(names[n], rng) for n in list(names)[:2]}
    fast, slow = _both(data, values, str(path), cache)
    assert fast == slow


def test_static_parts_are_read_once_per_cache(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Vehicle files and meshes: read in the first trial only, while the unknowns change the
    very vehicles that use them."""
    reads: list[str] = []
    real_file, real_mesh = toml_loader.read_regular_file, toml_loader.read_mesh_file
    monkeypatch.setattr(toml_loader, "read_regular_file", lambda p, n: reads.append(str(p)) or real_file(p, n))
    monkeypatch.setattr(toml_loader, "read_mesh_file", lambda p: reads.append(str(p)) or real_mesh(p))
    for scene, names in (("paper_table1_vehicle_files.toml", ("vehicles.v1.speed", "vehicles.v2.speed")),
                         ("mesh_sedan_into_car.toml", ("vehicles.sedan.speed", "vehicles.sedan.mass"))):
        path = ROOT / "scenes" / scene
        data = _document(path)
        cache = SceneCache()
        reads.clear()
        for k in range(5):
            values = {name: 9.0 + k if name.endswith("speed") else 1500.0 + k for name in names}
            fast, slow = _both(data, values, str(path), cache)
            assert fast == slow and not isinstance(fast, str)
        fresh = len(reads) // 5  # the slow path reads every file in every trial
        assert fresh >= 1
        assert len(reads) == 5 * fresh + fresh, reads  # the fast path: once


def test_the_problem_s_trials_take_the_fast_path_with_the_same_scenes(tmp_path: Path) -> None:
    from recon.analysis.reconstruct import Problem, trial_parts
    from recon.scene.toml_writer import dumps

    data, _ = read_document(ROOT / "scenes" / "intersection_case.toml")
    data["unknowns"] = {"vehicles.sedan.speed": [10.0, 13.0], "placement.angle_deg": [-89.0, -80.0],
                        "vehicles.sedan.pre_impact.braking": [0.5, 1.0]}
    problem_path = tmp_path / "case.toml"
    problem_path.write_text(dumps(data))
    problem = Problem.from_file(problem_path)
    rng = random.Random(5)
    for _ in range(4):
        values = {"vehicles.sedan.speed": rng.uniform(10, 13), "placement.angle_deg": rng.uniform(-89, -80),
                  "vehicles.sedan.pre_impact.braking": rng.uniform(0.5, 1.0)}
        assert problem.scene(values) == scene_from_dict(problem.document(values), problem.path)
    document, cache = trial_parts(problem)
    assert document == problem.data and isinstance(cache, SceneCache)
    # a copy of the problem (as a worker unpickles one with every task) shares the process's parts
    import pickle

    again = pickle.loads(pickle.dumps(problem))
    assert trial_parts(again)[1] is cache
    with pytest.raises(SceneError) as slow:
        scene_from_dict(problem.document({"vehicles.sedan.pre_impact.braking": 2.0}), problem.path)
    with pytest.raises(SceneError) as fast:
        again.scene({"vehicles.sedan.pre_impact.braking": 2.0})
    assert str(fast.value) == str(slow.value)
