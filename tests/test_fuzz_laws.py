"""The fuzz machinery itself (issue 11): the scene generator covers what it promises and is
deterministic, each law check catches a result doctored to break it (and passes a clean one),
runs are sorted into the right outcome, and tools/fuzz.py counts and keeps what it sees."""

from __future__ import annotations

import copy
import json
import math
import os
import subprocess
import sys
import tomllib
from collections import Counter
from pathlib import Path

import pytest
import shapely

from recon.errors import SceneError, SimulationError
from recon.scene import scene_from_dict
from recon.scene.toml_writer import dumps
from recon.testing.fuzz import ABSURD, IMPACT_DTS, KINDS, generate_scene, scene_for_seed, RandomDraw
from recon.testing.laws import (LAWS, OUTLINE_VERTICES, PRECRASH_ROW_BYTES, ROW_BYTES, VERTEX_BYTES, check_result,
                                run_document, size_bound)

ROOT = Path(__file__).resolve().parents[1]


# --------------------------------------------------------------------------- the generator


@pytest.fixture(scope="module")
def generated() -> list[dict]:
    return [scene_for_seed("cover", i) for i in range(300)]


def test_the_same_seed_gives_the_same_scene_in_another_process():
    code = ("import json; from recon.testing.fuzz import scene_for_seed; "
            "print(json.dumps([scene_for_seed(7, i) for i in range(5)]))")
    env = dict(os.environ, PYTHONHASHSEED="12345")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120, check=True)
    assert json.loads(out.stdout) == [scene_for_seed(7, i) for i in range(5)]
    assert scene_for_seed(7, 0) != scene_for_seed(7, 1) and scene_for_seed(7, 0) != scene_for_seed(8, 0)


def test_generated_scenes_cover_the_brief(generated):
    kinds = Counter(d["scene"]["description"].split(", ")[0].split(": ")[1] for d in generated)
    assert set(kinds) == set(KINDS) and min(kinds.values()) > 60
    assert {len(d["vehicles"]) for d in generated} == {2, 3, 4}
    assert {d["impact"]["model"] for d in generated} == {"incremental", "rigid"}
    assert {d["impact"]["dt"] for d in generated} == set(IMPACT_DTS)
    assert {d["placement"]["configuration"] for d in generated if "placement" in d} == {
        "corner-to-side", "front-to-front", "front-to-rear", "side-swipe"}
    obstacles = [o for d in generated for o in d.get("obstacles", [])]
    assert {o["kind"] for o in obstacles} == {"wall", "pole", "barrier"}
    assert 0.3 < sum("stiffness" in o for o in obstacles) / len(obstacles) < 0.7  # rigid and soft
    vehicles = [v for d in generated for v in d["vehicles"]]
    with_wheels = [d for d in generated if any("wheelbase" in v for v in d["vehicles"])]
    assert {d["scene"]["description"].split(", ")[0] for d in with_wheels} == {"generated: tires", "generated: obstacles"}
    assert not any("wheelbase" in v for d in generated if "free" in d["scene"]["description"] for v in d["vehicles"])
    assert any(v.get("speed") == 0.0 for v in vehicles) and any("yaw_rate_deg_s" in v for v in vehicles)
    assert any("velocity" in v for v in vehicles) and any("outline" in v for v in vehicles)
    hostile = sum(", hostile" in d["scene"]["description"] for d in generated) / len(generated)
    assert 0.15 < hostile < 0.35
    engaged = [d for d in generated if "engaged" in d]  # issue 22: pairs welded after their first impact
    assert 0.1 < len(engaged) / len(generated) < 0.3 and any("release_force" in d["engaged"][0] for d in engaged)
    masses = sorted(v["mass"] for v in vehicles)
    assert masses[len(masses) // 2] == pytest.approx(1700.0, rel=0.2)  # realistic mostly
    assert masses[0] <= 400.0 and masses[-1] >= 8000.0  # hostile at the edges


def test_generated_scenes_load_write_back_exactly_and_are_seldom_refused(generated):
    refused = 0
    for doc in generated:
        assert tomllib.loads(dumps(doc)) == doc
        for v in doc["vehicles"]:
            if "outline" in v:  # the bounding box of an outline is length x width
                xs, ys = [p[0] for p in v["outline"]], [p[1] for p in v["outline"]]
                assert max(xs) - min(xs) == pytest.approx(v["length"], abs=2e-5)
                assert max(ys) - min(ys) == pytest.approx(v["width"], abs=2e-5)
        try:
            scene_from_dict(doc)
        except SceneError:
            refused += 1
    assert refused / len(generated) < 0.15


def test_absurd_values_are_put_in_and_named():
    docs = [generate_scene(RandomDraw(i), absurd=1.0) for i in range(60)]
    for doc in docs:
        field, value = doc["scene"]["description"].split(", absurd: ")[1].split(" = ")
        *path, key = field.split(".")
        table = next(v for v in doc["vehicles"] if v["id"] == path[1]) if path[0] == "vehicles" else doc[path[0]]
        assert table[key] == float(value)
    assert len({d["scene"]["description"].split(", absurd: ")[1].split(" = ")[0].split(".")[-1] for d in docs}) >= 6
    assert not any(", absurd" in scene_for_seed("cover", i)["scene"]["description"] for i in range(100))
    assert len(ABSURD) >= 8


# --------------------------------------------------------------------------- the laws


def _car(vid, x, heading, speed):
    return {"id": vid, "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8, "stiffness": 350e3,
            "position": [x, 0.2 if vid == "b" else 0.0], "heading_deg": heading, "speed": speed}


HEAD_ON = {"scene": {"name": "head_on"}, "impact": {"dt": 0.001}, "simulation": {"duration": 0.6},
           "vehicles": [_car("a", -3.0, 0.0, 12.0), _car("b", 3.0, 180.0, 8.0)]}


@pytest.fixture(scope="module")
def clean():
    """A free-body head-on collision that obeys every law: (scene, result dict, size)."""
    from recon.result.run import simulate

    scene = scene_from_dict(copy.deepcopy(HEAD_ON))
    result = simulate(scene)
    return scene, result.to_dict(), len(result.to_json())


def _laws(scene, data, size):
    return {v.law for v in check_result(scene, data, size)}


def test_a_clean_run_obeys_every_law(clean):
    scene, data, size = clean
    assert data["impacts"] and data["impacts"][0]["ended_by"] == "separation"
    assert check_result(scene, data, size) == []


def test_momentum_off_by_more_than_1e_9_is_caught_and_rounding_is_not(clean):
    scene, data, size = clean
    for bump, caught in ((1e-6, True), (1e-12, False)):
        doctored = copy.deepcopy(data)
        doctored["vehicles"]["a"]["trajectory"][-1][4] *= 1.0 + bump
        assert ("momentum" in _laws(scene, doctored, size)) is caught
    doctored = copy.deepcopy(data)  # a shift of one body's position alone: angular momentum only
    doctored["vehicles"]["a"]["trajectory"][-1][2] += 0.01
    assert _laws(scene, doctored, size) == {"angular_momentum"}


def test_energy_gain_of_free_bodies_is_caught(clean):
    scene, data, size = clean
    doctored = copy.deepcopy(data)
    a, b = doctored["vehicles"]["a"]["trajectory"][-1], doctored["vehicles"]["b"]["trajectory"][-1]
    dx, dy = a[1] - b[1], a[2] - b[2]
    k = 15.0 / math.hypot(dx, dy)  # equal and opposite along the line of centres: momentum kept, energy up
    a[4], a[5], b[4], b[5] = a[4] + k * dx, a[5] + k * dy, b[4] - k * dx, b[5] - k * dy
    assert _laws(scene, doctored, size) == {"energy_gain"}


def test_negative_energy_dissipated_is_caught(clean):
    scene, data, size = clean
    doctored = copy.deepcopy(data)
    doctored["impacts"][0]["energy_dissipated"] = -5.0
    assert _laws(scene, doctored, size) == {"negative_energy"}


def test_a_second_record_within_50_ms_of_separating_is_caught_and_a_later_one_is_not(clean):
    scene, data, size = clean
    for gap, ended_by, caught in ((0.01, "separation", True), (0.06, "separation", False), (0.01, "resting", False)):
        doctored = copy.deepcopy(data)
        doctored["impacts"][0]["ended_by"] = ended_by
        again = copy.deepcopy(doctored["impacts"][0])
        again["t_start"], again["t_end"] = again["t_end"] + gap, again["t_end"] + gap + 0.001
        doctored["impacts"].append(again)
        assert ("double_record" in _laws(scene, doctored, size)) is caught


def test_overlap_left_between_bodies_at_rest_or_apart_is_caught(clean):
    scene, data, size = clean
    doctored = copy.deepcopy(data)
    a, b = doctored["vehicles"]["a"]["final"], doctored["vehicles"]["b"]["final"]
    b.update(x=a["x"] + 4.0, y=a["y"], heading_deg=a["heading_deg"])  # 0.5 m of overlap, their impact is over
    assert "overlap" in _laws(scene, doctored, size)
    doctored["impacts"][0]["ended_by"] = "duration"  # still in the impact when the run stopped
    doctored["impacts"][0]["t_end"] = a["t"]
    assert "overlap" not in _laws(scene, doctored, size)
    a["at_rest"] = b["at_rest"] = True  # but at rest, nothing may overlap
    assert "overlap" in _laws(scene, doctored, size)


def test_a_self_intersecting_final_outline_is_caught(clean):
    scene, data, size = clean
    doctored = copy.deepcopy(data)
    doctored["vehicles"]["a"]["outline_final"] = [[2.0, -1.0], [-2.0, 1.0], [-2.0, -1.0], [2.0, 1.0]]  # a bow-tie
    assert "invalid_outline" in _laws(scene, doctored, size)


def test_a_cg_path_through_an_obstacle_is_caught_even_through_a_thin_wall(clean):
    scene, data, size = clean
    path = [(r[1], r[2]) for r in data["vehicles"]["a"]["trajectory"]]
    x = 0.5 * (path[0][0] + path[1][0])  # across a's path before the impact
    for thickness in (0.3, 1e-6):
        doctored = copy.deepcopy(data)
        wall = shapely.LineString([(x, -5.0), (x, 5.0)]).buffer(0.5 * thickness, cap_style="flat")
        ring = [list(p) for p in wall.exterior.coords[:-1]]
        doctored["obstacles"] = {"w": {"kind": "wall", "stiffness": math.inf, "outline": ring, "outline_final": ring}}
        assert "tunnel" in _laws(scene, doctored, size)


def test_a_crush_past_the_cg_must_be_warned_and_then_surviving_material_may_not_pass(clean):
    """When a's outline no longer holds its CG, a pole on the CG's path is no tunnelling if the run
    says so, unless what is left of a (its rear, 1.4 m behind the CG) passes through an obstacle
    too; a vehicle crushed to nothing passes through nothing."""
    from recon.result.run_warnings import crushed_past_cg

    scene, data, size = clean
    path = [(r[1], r[2]) for r in data["vehicles"]["a"]["trajectory"]]
    reach = max(x for x, _ in path)  # a's CG goes no farther forward than this

    def pole(x):
        ring = [list(p) for p in shapely.Point(x, 0.0).buffer(0.15, 16).exterior.coords[:-1]]
        return {"kind": "pole", "stiffness": math.inf, "outline": ring, "outline_final": ring}

    def doctored(outline, x_pole, warn):
        d = copy.deepcopy(data)
        d["vehicles"]["a"]["outline_final"] = outline
        d["obstacles"] = {"p": pole(x_pole)}
        if warn:
            f = d["vehicles"]["a"]["final"]
            d["warnings"] = crushed_past_cg({"a": outline}, {"a": (f["x"], f["y"])}, {"p": d["obstacles"]["p"]["outline"]})
            assert d["warnings"]
        return d

    rear = [[-2.25, -0.9], [-0.5, -0.9], [-0.5, 0.9], [-2.25, 0.9]]
    at_the_cg_only = reach - 0.2  # the CG runs 0.3 m into it; the rear (1.375 m behind) stops 1 m short
    assert "tunnel" in _laws(scene, doctored(rear, at_the_cg_only, warn=False), size)
    assert _laws(scene, doctored(rear, at_the_cg_only, warn=True), size) == set()
    crossed_by_both = path[0][0] + 0.5  # before the impact: the rear too runs through it
    assert "tunnel" in _laws(scene, doctored(rear, crossed_by_both, warn=True), size)
    nothing = [[0.5, 0.5], [0.5002, 0.5], [0.5, 0.5002]]  # 2e-8 m^2: less than any overlap recon sees
    assert _laws(scene, doctored(nothing, crossed_by_both, warn=True), size) == set()


def test_a_real_car_crushed_past_its_cg_by_a_pole_obeys_the_laws_only_because_it_says_so():
    from recon.result.run import simulate

    scene = scene_from_dict({
        "scene": {"name": "pole"}, "impact": {"dt": 0.001}, "simulation": {"duration": 0.4},
        "vehicles": [{"id": "car", "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8,
                      "stiffness": 350e3, "position": [-3.0, 0.0], "heading_deg": 0.0, "speed": 27.0}],
        "obstacles": [{"id": "pole", "kind": "pole", "center": [0.0, 0.0], "radius": 0.15}]})
    result = simulate(scene)
    data, size = result.to_dict(), len(result.to_json())
    assert check_result(scene, data, size) == []
    data["warnings"] = []
    assert _laws(scene, data, size) == {"tunnel"}


def test_nan_anywhere_is_caught_but_a_rigid_stiffness_and_an_open_separation_are_not(clean):
    scene, data, size = clean
    doctored = copy.deepcopy(data)
    doctored["obstacles"] = {"pole": {"kind": "pole", "stiffness": math.inf, "outline": [[50, 50], [51, 50], [51, 51]],
                                      "outline_final": [[50, 50], [51, 50], [51, 51]]}}
    doctored["impacts"][0].update(ended_by="duration", t_separation=math.nan, t_end=data["vehicles"]["a"]["final"]["t"])
    assert _laws(scene, doctored, size) == set()
    doctored["vehicles"]["b"]["trajectory"][3][2] = math.nan
    assert _laws(scene, doctored, size) == {"nan"}
    doctored = copy.deepcopy(data)
    doctored["impacts"][0]["t_separation"] = math.nan  # ended by separation, but when?
    assert _laws(scene, doctored, size) == {"nan"}


def test_a_result_above_its_size_bound_is_caught(clean):
    scene, data, size = clean
    bound = size_bound(data)
    assert size < bound
    assert _laws(scene, data, bound) == set()
    assert _laws(scene, data, bound + 1) == {"oversize"}
    longer = copy.deepcopy(data)  # ten times the simulated time: per vehicle per sample a row, an outline and a pre-crash row
    t = data["vehicles"]["a"]["final"]["t"]
    for v in longer["vehicles"].values():
        v["final"]["t"] = 10.0 * t
    extra_samples = 9.0 * t / data["settings"]["output_interval"]
    per_sample = ROW_BYTES + OUTLINE_VERTICES * VERTEX_BYTES + PRECRASH_ROW_BYTES
    assert size_bound(longer) - bound == pytest.approx(2 * per_sample * extra_samples, abs=2)
    many = copy.deepcopy(data)  # more impact steps or cuts change nothing
    many["impacts"][0]["steps"] *= 100
    many["vehicles"]["a"]["outline_history"] *= 10
    assert size_bound(many) == bound


def test_an_outline_above_the_cap_is_caught(clean):
    scene, data, size = clean
    ring = [[2.25 * math.cos(2 * math.pi * k / 100), 0.9 * math.sin(2 * math.pi * k / 100)] for k in range(100)]
    for n, caught in ((OUTLINE_VERTICES, False), (OUTLINE_VERTICES + 1, True)):
        doctored = copy.deepcopy(data)
        doctored["vehicles"]["b"]["outline_history"].append([0.5, ring[:n]])
        assert ("outline_vertices" in _laws(scene, doctored, size)) is caught
    doctored = copy.deepcopy(data)  # a scene that gave 100 vertices may keep them
    doctored["vehicles"]["b"]["outline_history"][0][1] = ring
    doctored["vehicles"]["b"]["outline_final"] = ring
    assert "outline_vertices" not in _laws(scene, doctored, size)


# --------------------------------------------------------------------------- run_document


def test_run_document_sorts_runs_refusals_and_crashes(monkeypatch):
    ok = run_document(copy.deepcopy(HEAD_ON))
    assert ok.status == "ok" and ok.impacts == 1 and ok.size > 0
    bad = copy.deepcopy(HEAD_ON)
    bad["vehicles"][0]["mass"] = -1.0
    refused = run_document(bad)
    assert refused.status == "refused" and refused.detail.startswith("scene.toml: vehicles[0].mass: ")

    import recon.result.run
    import recon.simulation.engine.world as world

    def boom(*args, **kwargs):
        raise ZeroDivisionError("deep inside")

    monkeypatch.setattr(recon.result.run, "simulate", boom)
    crash = run_document(copy.deepcopy(HEAD_ON))
    assert crash.status == "crash" and crash.detail.startswith("ZeroDivisionError: deep inside at ")
    monkeypatch.undo()

    def refuse(*args, **kwargs):
        raise SimulationError("this run would take 1e9 steps")

    monkeypatch.setattr(world.World, "__init__", refuse)  # before the first step: a refusal
    assert run_document(copy.deepcopy(HEAD_ON)).status == "refused"
    monkeypatch.undo()
    monkeypatch.setattr(world.World, "_resolve", refuse)  # inside World.step: a crash
    during = run_document(copy.deepcopy(HEAD_ON))
    assert during.status == "crash" and during.detail.startswith("SimulationError: ")


# --------------------------------------------------------------------------- tools/fuzz.py


def test_tool_counts_every_class_and_keeps_reproducible_scenes(tmp_path):
    keep = tmp_path / "keep"
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "fuzz.py"), "--scenes", "3", "--seed", "1",
                          "--duration", "0.3", "0.5", "--keep", str(keep)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode in (0, 1), out.stderr
    rows = {line.split()[0]: int(line.split()[1]) for line in out.stdout.splitlines()[3:]
            if line.split() and line.split()[0] in ("ok", "refused", "crash", "hang", "memory", "absurd_accepted",
                                                   *LAWS)}
    assert set(rows) == {"ok", "refused", "crash", "hang", "memory", "absurd_accepted", *LAWS}
    summary = json.loads((keep / "summary.json").read_text())
    assert [o["index"] for o in summary["outcomes"]] == [0, 1, 2]
    assert rows["ok"] + rows["refused"] + rows["crash"] + rows["hang"] + rows["memory"] + sum(
        o["status"] == "violation" for o in summary["outcomes"]) == 3
    assert (out.returncode == 1) == any(o["status"] not in ("ok", "refused") for o in summary["outcomes"])
    for path in keep.glob("*/*.toml"):  # a kept scene is the generated one, runnable as it is
        doc = tomllib.loads(path.read_text())
        assert doc == scene_for_seed(1, int(path.stem[-4:]), duration=(0.3, 0.5), absurd=0.05)


def test_tool_kills_a_scene_that_runs_past_its_timeout(tmp_path):
    keep = tmp_path / "keep"
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "fuzz.py"), "--scenes", "2", "--seed", "1",
                          "--timeout", "0.001", "--jobs", "2", "--keep", str(keep)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 1, out.stderr
    assert [line.split()[:2] for line in out.stdout.splitlines() if line.startswith("hang")] == [["hang", "2"]]
    assert sorted(p.name for p in (keep / "hang").iterdir()) == ["fuzz_1_0000.toml", "fuzz_1_0001.toml"]
    assert "still running after 0.001 s" in (keep / "hang" / "fuzz_1_0000.toml").read_text()
