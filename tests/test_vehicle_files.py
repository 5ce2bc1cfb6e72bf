"""Reusable vehicles (issue 12): ``use = "vehicles/x.toml"``, an estimated ``yaw_inertia``, ``cg_to_front``."""

from __future__ import annotations

import copy
import json
import shutil
from dataclasses import asdict, replace
from pathlib import Path

import pytest

from recon.cli import main
from recon.errors import SceneError
from recon.scene import load_scene, scene_from_dict
from recon.scene.plausibility import plate_yaw_inertia
from tests.scenes import paper_dict

ROOT = Path(__file__).resolve().parents[1]
VEHICLES = ROOT / "scenes" / "vehicles"
PAPER = ROOT / "scenes" / "paper_table1.toml"
FILE_KEYS = ("mass", "yaw_inertia", "length", "width", "stiffness", "wheelbase", "track_front", "track_rear")


def _same_scene(a, b) -> None:  # type: ignore[no-untyped-def]
    """Equal apart from where they came from."""
    assert replace(a, name="", description="", path="", sha256="", inputs=()) == \
        replace(b, name="", description="", path="", sha256="", inputs=())


def test_the_bundled_vehicle_files_give_the_paper_scene() -> None:
    files = load_scene(ROOT / "scenes" / "paper_table1_vehicle_files.toml")
    _same_scene(files, load_scene(PAPER))
    assert dict(files.inputs) == {
        f"vehicles/{p.name}": __import__("hashlib").sha256(p.read_bytes()).hexdigest()
        for p in sorted(VEHICLES.glob("paper_table1_v*.toml"))
    }


def _using(folder: Path, name: str) -> dict:
    """The paper scene with both vehicles' own keys taken from files under ``folder/vehicles``."""
    data = copy.deepcopy(paper_dict())
    for v in data["vehicles"]:
        suffix = "v1" if v["id"] == "v1" else "v2"
        for key in FILE_KEYS:
            v.pop(key)
        v["use"] = f"vehicles/paper_table1_{suffix}.toml"
    return data


def test_one_vehicle_file_used_by_two_scenes_is_the_inline_vehicle(tmp_path: Path) -> None:
    inline = load_scene(PAPER)
    for name in ("first", "second"):
        folder = tmp_path / name
        (folder / "vehicles").mkdir(parents=True)
        for p in VEHICLES.glob("paper_table1_v*.toml"):
            shutil.copy(p, folder / "vehicles" / p.name)
        scene = scene_from_dict(_using(folder, name), str(folder / "scene.toml"))
        _same_scene(scene, inline)
    damage = copy.deepcopy(paper_dict())  # a second scene: other speeds, same vehicle file
    damage["vehicles"][0]["speed"] = 5.0
    with_file = _using(tmp_path / "first", "third")
    with_file["vehicles"][0]["speed"] = 5.0
    _same_scene(scene_from_dict(with_file, str(tmp_path / "first" / "scene.toml")), scene_from_dict(damage))


def test_keys_in_the_scene_win(tmp_path: Path) -> None:
    (tmp_path / "car.toml").write_text("[vehicle]\nmass = 1500\nyaw_inertia = 2500\nlength = 4.5\nwidth = 1.8\n"
                                       "stiffness = 4e5\n", encoding="utf-8")
    data = {"scene": {"name": "x"}, "vehicles": [
        {"id": "a", "use": "car.toml", "mass": "3300 lb", "position": [0, 0], "heading_deg": 0, "speed": 10},
        {"id": "b", "use": "car.toml", "position": [10, 0], "heading_deg": 180, "speed": 10}]}
    scene = scene_from_dict(data, str(tmp_path / "s.toml"))
    assert scene.vehicle("a").mass == pytest.approx(1496.85, abs=0.01)
    assert scene.vehicle("b").mass == 1500.0
    assert [name for name, _ in scene.inputs] == ["car.toml"]


@pytest.mark.parametrize(("text", "where", "reason"), [
    (None, "vehicles[0].use", "file not found: "),
    ("[vehicle\nmass = 1", "toml", "syntax error: line 1 column"),
    ("[vehicle]\nmas = 1500\n", "vehicle.mas", "unknown key (did you mean 'mass'?)"),
    ("[vehicles]\nmass = 1500\n", "vehicles", "unknown key (did you mean 'vehicle'?)"),
    ("mass = 1500\n", "mass", "unknown key"),
    ("[vehicle]\nmass = -5\n", "vehicle.mass", "must be >= 1, got -5"),
    ("[vehicle]\nuse = \"other.toml\"\n", "vehicle.use", "unknown key"),
])
def test_a_bad_vehicle_file_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                               text: str | None, where: str, reason: str) -> None:
    if text is not None:
        (tmp_path / "car.toml").write_text(text, encoding="utf-8")
    scene = tmp_path / "scene.toml"
    scene.write_text('[scene]\nname = "x"\n[[vehicles]]\nid = "a"\nuse = "car.toml"\nposition = [0, 0]\n'
                     'heading_deg = 0\nspeed = 1\nyaw_inertia = 2000\nlength = 4\nwidth = 1.8\nstiffness = 3e5\n',
                     encoding="utf-8")
    assert main(["check", str(scene)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    file = scene if where.startswith("vehicles[") else tmp_path / "car.toml"
    assert err.startswith(f"{file}: {where}: {reason}"), err


def test_a_vehicle_file_that_is_a_fifo_is_refused(tmp_path: Path) -> None:
    import os

    os.mkfifo(tmp_path / "car.toml")
    data = {"scene": {"name": "x"}, "vehicles": [{"id": "a", "use": "car.toml"}]}
    with pytest.raises(SceneError) as info:
        scene_from_dict(data, str(tmp_path / "s.toml"))
    assert info.value.field == "vehicles[0].use" and "FIFO" in info.value.reason


def test_yaw_inertia_is_estimated_and_marked(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    data = copy.deepcopy(paper_dict())
    del data["vehicles"][0]["yaw_inertia"]
    scene = scene_from_dict(data)
    v2 = scene.vehicle("v2")
    assert v2.estimated == ("yaw_inertia",) and scene.vehicle("v1").estimated == ()
    assert v2.yaw_inertia == pytest.approx(1189 * (3.9 ** 2 + 1.5 ** 2) / 12, rel=1e-12)
    path = tmp_path / "no_inertia.toml"
    text = PAPER.read_text(encoding="utf-8").replace("yaw_inertia = 2263", "", 1)
    path.write_text(text, encoding="utf-8")
    assert main(["check", str(path)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["vehicles"][0]["estimated"] == ["yaw_inertia"]
    assert printed["vehicles"][1]["estimated"] == []


def test_cg_to_front_places_the_cg_of_the_rectangle() -> None:
    data = copy.deepcopy(paper_dict(tires=False))
    v2 = data["vehicles"][0]
    v2["cg_to_front"] = 1.5
    del v2["yaw_inertia"]
    vehicle = scene_from_dict(data).vehicle("v2")
    xs = [p[0] for p in vehicle.outline]
    assert (max(xs), min(xs)) == (1.5, 1.5 - 3.9)
    offset = 3.9 / 2 - 1.5  # the rectangle's centre lies 0.45 m behind the CG
    plate = 1189 * ((3.9 ** 2 + 1.5 ** 2) / 12 + offset ** 2)
    assert vehicle.yaw_inertia == pytest.approx(plate, rel=1e-12)
    assert plate_yaw_inertia(1189, vehicle.outline) == pytest.approx(plate, rel=1e-12)


@pytest.mark.parametrize(("change", "field", "reason"), [
    ({"cg_to_front": 4.0}, "vehicles[0].cg_to_front", "must be < length (3.9 m), got 4.0"),
    ({"cg_to_front": 1.0, "outline": [[1.0, -0.7], [1.0, 0.7], [-2.0, 0.7], [-2.0, -0.7]]},
     "vehicles[0].cg_to_front", "only with the rectangle"),
])
def test_cg_to_front_errors(change: dict, field: str, reason: str) -> None:
    data = copy.deepcopy(paper_dict(tires=False))
    data["vehicles"][0].update(change)
    with pytest.raises(SceneError) as info:
        scene_from_dict(data)
    assert info.value.field == field and reason in info.value.reason



def test_each_input_records_where_it_came_from():
    """result.json's vehicles.ID.inputs: a vehicle file's keys name the file, the scene's the
    scene, [placement]'s pose, an estimated yaw inertia and the defaults say so."""
    from recon.scene.provenance import vehicle_inputs

    files = load_scene(ROOT / "scenes" / "paper_table1_vehicle_files.toml")
    v1 = vehicle_inputs(files.vehicle("v1"), placed=True)["sources"]
    assert v1["mass"] == v1["wheelbase"] == "vehicles/paper_table1_v1.toml"
    assert v1["speed"] == "scene" and v1["velocity"] == "derived"
    assert v1["position"] == v1["heading_deg"] == "placement"
    assert v1["track_front"] == "vehicles/paper_table1_v1.toml" and v1["cg_to_front_axle"] == "default"
    data = copy.deepcopy(paper_dict())
    data["vehicles"][0].pop("yaw_inertia")
    from recon.scene.toml_loader import scene_from_dict

    scene = scene_from_dict(data, "x.toml")
    record = vehicle_inputs(scene.vehicles[0])
    assert record["sources"]["yaw_inertia"] == "estimated"
    assert record["values"]["yaw_inertia"] == pytest.approx(scene.vehicles[0].yaw_inertia)
