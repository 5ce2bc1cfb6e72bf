"""Vehicle outlines from 3-D meshes: ``recon.scene.mesh`` and the ``mesh`` keys of a scene."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
import trimesh
from shapely import Point as ShapelyPoint, Polygon

import recon
from recon.errors import SceneError
from recon.scene import load_scene, scene_from_dict
from recon.scene.mesh import MAX_VERTICES, MeshError, mesh_footprint

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "mesh_sedan_into_car.toml"
SEDAN = ROOT / "scenes" / "meshes" / "sedan.stl"

L, W, H = 4.4, 1.75, 1.4  #: [m] the test box


def _box(extents=(L, W, H), at=(0.0, 0.0, 0.0), scale: float = 1.0) -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=extents)
    box.apply_translation(at)
    box.apply_scale(scale)
    return box


def _save(mesh: trimesh.Trimesh | trimesh.Scene, path: Path) -> Path:
    data = mesh.export(file_type=path.suffix[1:])
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


def _assert_rectangle(outline, length: float, width: float, centre=(0.0, 0.0)) -> None:
    poly = Polygon(outline)
    cx, cy = centre
    assert poly.area == pytest.approx(length * width, abs=1e-6)
    assert poly.bounds == pytest.approx((cx - length / 2, cy - width / 2, cx + length / 2, cy + width / 2), abs=1e-6)


def _assert_good_outline(outline) -> None:
    poly = Polygon(outline)
    assert poly.is_valid and poly.exterior.is_ccw
    assert len(outline) <= MAX_VERTICES
    assert poly.contains(ShapelyPoint(0.0, 0.0))


def _same_ring(a, b) -> None:
    """Two outlines describe the same polygon (any start vertex)."""
    pa, pb = Polygon(a), Polygon(b)
    assert pa.symmetric_difference(pb).area < 1e-9, (a, b)
    assert len(a) == len(b)


# --------------------------------------------------------------------------- the footprint


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply", ".glb"])
def test_box_footprint_is_its_rectangle(tmp_path: Path, suffix: str) -> None:
    # off the origin and off the ground: the default CG is the centre of the footprint's bounds
    path = _save(_box(at=(0.3, -0.2, 0.8)), tmp_path / f"box{suffix}")
    outline = mesh_footprint(path)
    _assert_rectangle(outline, L, W)
    _assert_good_outline(outline)
    assert len(outline) == 4


def test_units_millimetres(tmp_path: Path) -> None:
    path = _save(_box(scale=1000.0), tmp_path / "box_mm.stl")
    _assert_rectangle(mesh_footprint(path, units="mm"), L, W)


@pytest.mark.parametrize("units, scale", [("cm", 100.0), ("in", 1.0 / 0.0254), ("m", 1.0)])
def test_other_units(tmp_path: Path, units: str, scale: float) -> None:
    path = _save(_box(scale=scale), tmp_path / "box.ply")
    _assert_rectangle(mesh_footprint(path, units=units), L, W)


def test_up_axis_y(tmp_path: Path) -> None:
    # the same car with y up (glTF style): height along y, width along z
    path = _save(_box(extents=(L, H, W), at=(0.0, 0.5 * H, 0.0)), tmp_path / "y_up.obj")
    _assert_rectangle(mesh_footprint(path, up_axis="+y", forward_axis="+x"), L, W)
    # the same file read as z up shows its side: L x H
    _assert_rectangle(mesh_footprint(path), L, H)


def _nosed_car(tmp_path: Path) -> Path:
    """A body with a narrow nose on its front-left: its footprint has no symmetry."""
    body = _box(extents=(4.0, 1.8, 1.0), at=(0.0, 0.0, 0.5))
    nose = _box(extents=(0.6, 0.6, 0.5), at=(2.3, 0.5, 0.25))
    return _save(trimesh.util.concatenate([body, nose]), tmp_path / "nosed.stl")


def test_forward_minus_x_flips(tmp_path: Path) -> None:
    path = _nosed_car(tmp_path)
    ahead = mesh_footprint(path)
    behind = mesh_footprint(path, forward_axis="-x")
    # forward -x with z up: body x = -mesh x and body y (left) = -mesh y, a half turn
    _same_ring(behind, [(-x, -y) for x, y in ahead])
    assert max(x for x, _ in ahead) == pytest.approx(2.3, abs=1e-6)   # nose in front, ...
    assert min(x for x, _ in behind) == pytest.approx(-2.3, abs=1e-6)  # ... or behind
    _assert_good_outline(behind)


def test_forward_y_turns_a_quarter(tmp_path: Path) -> None:
    path = _nosed_car(tmp_path)
    ahead = mesh_footprint(path)
    sideways = mesh_footprint(path, forward_axis="+y")
    # forward +y, z up: left = z x y = -x, so body (x, y) = (mesh y, -mesh x)
    _same_ring(sideways, [(y, -x) for x, y in ahead])


def test_mesh_cg_moves_the_outline(tmp_path: Path) -> None:
    path = _save(_box(at=(0.5, 0.0, 0.7)), tmp_path / "box.stl")
    # mesh_cg is in the mesh's plan coordinates: 0.3 m behind the box centre at x = 0.5
    outline = mesh_footprint(path, cg=(0.2, 0.1))
    _assert_rectangle(outline, L, W, centre=(0.3, -0.1))
    with pytest.raises(MeshError) as info:
        mesh_footprint(path, cg=(3.0, 0.0))
    assert info.value.field == "mesh_cg"


def test_fine_mesh_is_simplified(tmp_path: Path) -> None:
    path = _save(trimesh.creation.cylinder(radius=1.0, height=1.0, sections=400), tmp_path / "disc.stl")
    outline = mesh_footprint(path)
    _assert_good_outline(outline)
    assert 16 <= len(outline) <= MAX_VERTICES
    assert Polygon(outline).area == pytest.approx(math.pi, rel=0.01)


def test_glb_scene_graph_transforms_apply(tmp_path: Path) -> None:
    scene = trimesh.Scene()
    scene.add_geometry(_box(extents=(2.0, 1.0, 1.0)), node_name="front",
                       transform=trimesh.transformations.translation_matrix((1.0, 0.0, 0.5)))
    scene.add_geometry(_box(extents=(2.0, 1.0, 1.0)), node_name="rear",
                       transform=trimesh.transformations.translation_matrix((-1.0, 0.0, 0.5)))
    _assert_rectangle(mesh_footprint(_save(scene, tmp_path / "two.glb")), 4.0, 1.0)


def test_sedan_footprint() -> None:
    outline = mesh_footprint(SEDAN)
    _assert_good_outline(outline)
    xmin, ymin, xmax, ymax = Polygon(outline).bounds
    assert (xmax - xmin, ymax - ymin) == pytest.approx((4.6, 1.8), abs=1e-6)
    assert Polygon(outline).area < 4.6 * 1.8 - 0.05  # chamfered front, rounded rear corners
    assert SEDAN.stat().st_size < 20_000


@pytest.mark.parametrize(
    "kwargs, field, fragment",
    [
        ({"units": "km"}, "mesh_units", "unknown value 'km'"),
        ({"up_axis": "up"}, "mesh_up_axis", "unknown value 'up'"),
        ({"forward_axis": "+q"}, "mesh_forward_axis", "unknown value '+q'"),
        ({"up_axis": "+y", "forward_axis": "-y"}, "mesh_forward_axis", "perpendicular"),
        ({"cg": (float("nan"), 0.0)}, "mesh_cg", "finite"),
    ],
)
def test_bad_options(tmp_path: Path, kwargs: dict, field: str, fragment: str) -> None:
    path = _save(_box(), tmp_path / "box.stl")
    with pytest.raises(MeshError) as info:
        mesh_footprint(path, **kwargs)
    assert info.value.field == field
    assert fragment in info.value.reason


def test_bad_files(tmp_path: Path) -> None:
    def reason(path: Path) -> str:
        with pytest.raises(MeshError) as info:
            mesh_footprint(path)
        assert info.value.field == "mesh"
        assert "\n" not in info.value.reason
        return info.value.reason

    assert "file not found" in reason(tmp_path / "none.stl")
    (tmp_path / "car.fbx").write_bytes(b"x")
    assert "unsupported file type (.fbx)" in reason(tmp_path / "car.fbx")
    (tmp_path / "junk.ply").write_text("garbage\n", encoding="utf-8")
    assert "cannot be read as PLY" in reason(tmp_path / "junk.ply")
    (tmp_path / "junk.glb").write_bytes(bytes(range(256)) * 4)
    assert "cannot be read as GLB" in reason(tmp_path / "junk.glb")
    cloud = trimesh.PointCloud(np.random.default_rng(1).uniform(-1, 1, (50, 3)))
    assert "has no faces" in reason(_save(cloud, tmp_path / "cloud.ply"))
    sheet = trimesh.Trimesh([[-2, 0, 0], [2, 0, 0], [2, 0, 1], [-2, 0, 1]], [[0, 1, 2], [0, 2, 3]])
    assert "has no plan-view footprint" in reason(_save(sheet, tmp_path / "sheet.obj"))
    (tmp_path / "folder.stl").mkdir()
    assert "is a directory" in reason(tmp_path / "folder.stl")


# --------------------------------------------------------------------------- in a scene


def _doc() -> dict:
    with SCENE.open("rb") as handle:
        return tomllib.load(handle)


def test_bundled_scene_loads_and_simulates() -> None:
    scene = load_scene(SCENE)
    sedan = scene.vehicle("sedan")
    assert (sedan.length, sedan.width) == pytest.approx((4.6, 1.8), abs=1e-6)
    assert len(sedan.outline) > 4  # the footprint, not the rectangle
    assert sedan.outline == mesh_footprint(SEDAN)
    assert sedan.chassis is not None and sedan.chassis.track_front == 1.55
    result = recon.simulate(scene, duration=0.5)
    data = result.to_dict()
    assert data["impacts"], "the sedan must strike the car"
    assert data["impacts"][0]["t_start"] == pytest.approx(0.0, abs=1e-9)
    assert data["vehicles"]["car"]["final"]["vx"] < -1.0  # pushed along the sedan's travel


def test_the_result_records_the_mesh_files_digest(tmp_path: Path) -> None:
    import hashlib

    doc = _doc()
    _save(trimesh.load_mesh(SEDAN), tmp_path / "sedan.stl")
    doc["vehicles"][1]["mesh"] = "sedan.stl"
    scene = scene_from_dict(copy.deepcopy(doc), str(tmp_path / "scene.toml"))
    digest = hashlib.sha256((tmp_path / "sedan.stl").read_bytes()).hexdigest()
    assert scene.inputs == (("sedan.stl", digest),)
    assert hash(scene)  # a Scene stays hashable
    assert recon.simulate(scene, duration=0.05).to_dict()["scene"]["inputs"] == {"sedan.stl": digest}
    # the same scene text with another mesh file under that name is another input
    _save(_box(extents=(4.6, 1.8, 1.4)), tmp_path / "sedan.stl")
    changed = dict(scene_from_dict(copy.deepcopy(doc), str(tmp_path / "scene.toml")).inputs)["sedan.stl"]
    assert changed != digest
    assert load_scene(ROOT / "scenes" / "paper_table1.toml").inputs == ()  # no mesh, no inputs


def test_length_and_width_default_from_the_mesh_or_are_checked() -> None:
    doc = _doc()
    sedan = doc["vehicles"][1]
    sedan.update(length=4.7, width=1.75)  # within 5 %: kept as given
    v = scene_from_dict(doc, str(SCENE)).vehicle("sedan")
    assert (v.length, v.width) == (4.7, 1.75)
    sedan["width"] = 2.0
    with pytest.raises(SceneError) as info:
        scene_from_dict(doc, str(SCENE))
    assert info.value.field == "vehicles[1].width"
    assert "(1.800 m)" in info.value.reason and "got 2" in info.value.reason


def test_mesh_path_is_relative_to_the_scene_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    doc = _doc()
    (tmp_path / "cars").mkdir()
    _save(trimesh.load_mesh(SEDAN), tmp_path / "cars" / "sedan.stl")
    doc["vehicles"][1]["mesh"] = "cars/sedan.stl"
    scene_from_dict(copy.deepcopy(doc), str(tmp_path / "scene.toml"))  # next to the scene file
    with pytest.raises(SceneError) as info:
        scene_from_dict(copy.deepcopy(doc), str(SCENE))
    assert info.value.field == "vehicles[1].mesh" and "file not found" in info.value.reason
    # a scene built in code resolves from the current directory
    monkeypatch.chdir(tmp_path)
    scene = scene_from_dict(copy.deepcopy(doc))
    assert scene.vehicle("sedan").width == pytest.approx(1.8, abs=1e-6)


def test_mesh_with_y_up_in_a_scene(tmp_path: Path) -> None:
    _save(_box(extents=(4.6, 1.45, 1.8), at=(0.0, 0.725, 0.0)), tmp_path / "y_up.glb")
    doc = _doc()
    doc["vehicles"][1].update(mesh="y_up.glb", mesh_up_axis="+y", mesh_forward_axis="+x")
    v = scene_from_dict(doc, str(tmp_path / "scene.toml")).vehicle("sedan")
    _assert_rectangle(v.outline, 4.6, 1.8)
    assert (v.length, v.width) == pytest.approx((4.6, 1.8), abs=1e-6)


def test_without_mesh_length_is_still_required() -> None:
    doc = _doc()
    del doc["vehicles"][1]["mesh"]
    for key in ("mesh_units", "mesh_up_axis", "mesh_forward_axis"):
        del doc["vehicles"][1][key]
    with pytest.raises(SceneError) as info:
        scene_from_dict(doc, str(SCENE))
    assert str(info.value).endswith("vehicles[1].length: missing required key")
