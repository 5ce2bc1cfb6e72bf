"""A length, width, wheelbase or yaw inertia out of proportion to the mass warns (issue 21:
``length = 15.7``, feet typed as metres, on a 1500 kg car went unflagged), against the ranges of
measured vehicles in recon.scene.plausibility; no bundled scene, RICSAC's cars included, warns."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import recon
from recon.cli import main
from recon.scene import scene_from_dict
from recon.scene.plausibility import size_warnings

ROOT = Path(__file__).resolve().parents[1]
SIZES = ("length", "width", "wheelbase", "yaw_inertia")


def _car(**keys: object) -> dict:
    car = {"id": "car", "mass": 1500.0, "length": 4.7, "width": 1.8, "stiffness": 350e3, "position": [0.0, 0.0],
           "heading_deg": 0.0, "speed": 10.0, "wheelbase": 2.7}
    car.update(keys)
    return {"scene": {"name": "sizes"}, "simulation": {"duration": 0.5}, "vehicles": [car]}


def _size_warnings(scene) -> dict[str, str]:  # type: ignore[no-untyped-def]
    out = {}
    for w in scene.warnings:
        field, _, reason = w.partition(": ")
        key = field.rsplit(".", 1)[-1]
        if key in SIZES:
            out[key] = reason
    return out


def test_the_issue_s_car_warns_and_says_feet(tmp_path, capsys):
    path = tmp_path / "feet.toml"
    path.write_text("""
[scene]
name = "feet"
[[vehicles]]
id = "car"
mass = 1500
length = 15.7
width = 1.8
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 0
speed = 10
""", encoding="utf-8")
    assert main(["check", str(path)]) == 0
    err = capsys.readouterr().err
    assert "warning: vehicles[0].length: 15.7 m is implausible for a vehicle of 1500 kg" in err
    assert "15.7 ft is 4.79 m" in err
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-pictures"]) == 0
    import json

    warnings = json.loads((tmp_path / "out" / "result.json").read_text())["warnings"]
    assert any(w.startswith("vehicles[0].length: 15.7 m is implausible") for w in warnings)


@pytest.mark.parametrize("keys, warned", [
    ({"length": 15.7, "width": 5.9, "wheelbase": 8.86}, {"length", "width", "wheelbase"}),  # every size in feet
    ({"width": 2.9}, {"width"}),  # wider than a road vehicle may be
    ({"wheelbase": 1.0}, {"wheelbase"}),
    ({"yaw_inertia": 2500.0 / 0.1129848}, {"yaw_inertia"}),  # 2500 kg m^2 written in lbf in s^2
    ({"yaw_inertia": 2500.0}, set()),
    ({"mass": 40000.0, "length": 16.5, "width": 2.55, "wheelbase": 3.8, "yaw_inertia": 40000.0 * 4.0 ** 2}, set()),
    ({"mass": 40000.0}, {"length", "wheelbase"}),  # a car's size for a 40 t mass
])
def test_sizes_against_the_mass(keys, warned):
    assert set(_size_warnings(scene_from_dict(_car(**keys)))) == warned


def test_the_bands_scale_with_the_cube_root_of_the_mass():
    """The same shape at eight times the mass is twice the size: it stays as plausible."""
    for factor, expected in ((1.0, {}), (8.0, {})):
        m = 1500.0 * factor
        s = factor ** (1.0 / 3.0)
        assert size_warnings(m, 4.7 * s, 1.8 * min(s, 1.4), 2.7 * s, m * (1.3 * s) ** 2) == expected
    # and the edges are where the docstring puts them: twice the measured range of length / m^(1/3)
    lo, hi = 0.3725 / 2.0 * 1500.0 ** (1 / 3), 0.4540 * 2.0 * 1500.0 ** (1 / 3)
    assert "length" not in size_warnings(1500.0, hi * 0.999, 1.8) and "length" in size_warnings(1500.0, hi * 1.001, 1.8)
    assert "length" not in size_warnings(1500.0, lo * 1.001, 1.8) and "length" in size_warnings(1500.0, lo * 0.999, 1.8)


def test_an_estimated_yaw_inertia_is_not_judged_against_the_mass():
    scene = scene_from_dict(_car(length=15.7))
    assert set(_size_warnings(scene)) == {"length"}  # the plate's inertia of a 15.7 m car: one warning, its cause


SCENES = [p for p in sorted((ROOT / "scenes").rglob("*.toml")) if p.parent.name != "vehicles"]


@pytest.mark.parametrize("path", SCENES, ids=[str(p.relative_to(ROOT / "scenes")) for p in SCENES])
def test_no_bundled_vehicle_warns(path):
    """The bundled scenes, among them RICSAC's twenty cars (ten tests, 771 to 2259 kg; test 7's 771 kg
    is the data's own oddity, inside the bands) and the paper's Table 1."""
    scene = recon.load_scene(path)
    assert _size_warnings(scene) == {}
    for v in scene.vehicles:
        k = math.sqrt(v.yaw_inertia / v.mass)
        if v.mass <= 3500.0:
            assert 0.5 < k < 2.0  # what the bands judge: radii of gyration of cars
        else:  # a truck or a semitrailer, outside the bands' light-vehicle data: near a uniform plate's
            plate = math.sqrt((v.length ** 2 + v.width ** 2) / 12.0)
            assert 0.7 * plate < k < 1.2 * plate
