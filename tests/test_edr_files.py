"""An event data recorder's download read as evidence (issue 24): the two CSV tables, their units and
axes, and one line naming the file, row and column for every fault."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from recon.errors import SceneError
from recon.scene import load_scene
from recon.scene.edr import read_precrash, read_pulse

PRECRASH = """# a CDR pre-crash table
time_s,speed_kmh,accelerator_pct,service_brake,abs_active,steering_deg
-1.0,60,20,off,0,0
# a comment between rows
-0.5,58,0,ON,1,-12
0.0,50,0,on,on,15
"""
PULSE = """time_ms,delta_v_longitudinal_kmh,delta_v_lateral_kmh
0,0,0
10,-4,3
20,-10,6
"""
SCENE = """[scene]
name = "edr_files"
[[vehicles]]
id = "a"
mass = 1500
length = 4.5
width = 1.8
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 0.0
speed = 10.0
[[vehicles]]
id = "b"
mass = 1500
length = 4.5
width = 1.8
stiffness = 350e3
position = [10.0, 0.0]
heading_deg = 0.0
speed = 0.0
[[evidence]]
vehicle = "a"
edr = { EDR }
"""


def _write(folder: Path, precrash: str = PRECRASH, pulse: str = PULSE, edr: str = 'precrash = "pre.csv", pulse = "pulse.csv"',
           extra: str = "") -> Path:
    (folder / "pre.csv").write_text(precrash)
    (folder / "pulse.csv").write_text(pulse)
    scene = folder / "scene.toml"
    scene.write_text(SCENE.replace("EDR", edr) + extra)
    return scene


def test_units_switches_and_comments(tmp_path: Path) -> None:
    scene = load_scene(_write(tmp_path))
    (e,) = scene.evidence
    assert e.kind == "edr" and e.label() == "a.edr"
    pre, pulse = e.recorder.precrash, e.recorder.pulse
    assert pre.time == (-1.0, -0.5, 0.0)
    assert pre.speed == pytest.approx((60 / 3.6, 58 / 3.6, 50 / 3.6))
    assert pre.service_brake == (False, True, True) and pre.abs_active == (False, True, True)
    assert pre.steering_deg == (0.0, -12.0, 15.0)  # Part 563: counter-clockwise (left) positive, as recon's
    assert pre.interval == 0.5 and e.recorder.precrash_offset_max == 0.5  # the default: one sample interval
    assert e.recorder.speed_std == pytest.approx(1 / 3.6) and e.recorder.delta_v_std_pct == 10.0
    assert e.recorder.module == (0.0, 0.0) and e.recorder.time_offset == 0.0
    assert pulse.time == (0.0, 0.01, 0.02)
    assert pulse.longitudinal == pytest.approx((0.0, -4 / 3.6, -10 / 3.6))
    # SAE J670's lateral points right; recon's body y left: turned at reading
    assert pulse.lateral == pytest.approx((0.0, -3 / 3.6, -6 / 3.6))
    # the files' sha256 are the scene's inputs, as vehicle files and meshes
    import hashlib

    inputs = dict(scene.inputs)
    assert inputs["pre.csv"] == hashlib.sha256((tmp_path / "pre.csv").read_bytes()).hexdigest()
    assert inputs["pulse.csv"] == hashlib.sha256((tmp_path / "pulse.csv").read_bytes()).hexdigest()


@pytest.mark.parametrize("column,factor", [("speed_mph", 0.44704), ("speed_m_s", 1.0)])
def test_speed_units(tmp_path: Path, column: str, factor: float) -> None:
    (tmp_path / "p.csv").write_text(f"time_s,{column}\n-0.5,30\n0,20\n")
    pre = read_precrash("p.csv", str(tmp_path / "scene.toml"))
    assert pre.speed == pytest.approx((30 * factor, 20 * factor))
    assert pre.service_brake is None and pre.steering_deg is None


def test_pulse_in_mph_lateral_in_m_s(tmp_path: Path) -> None:
    (tmp_path / "p.csv").write_text("time_ms,delta_v_longitudinal_mph,delta_v_lateral_m_s\n0,0,0\n10,-5,1.5\n")
    pulse = read_pulse("p.csv", str(tmp_path / "scene.toml"))
    assert pulse.longitudinal == pytest.approx((0.0, -5 * 0.44704))
    assert pulse.lateral == pytest.approx((0.0, -1.5))


BAD = [
    # (pre-crash text, pulse text, edr keys, where the message points, a fragment of the reason)
    ("", PULSE, None, "pre.csv: file", "is empty"),
    ("# only a comment\n", PULSE, None, "pre.csv: file", "is empty"),
    ("time_s,speed_kmh\n", PULSE, None, "pre.csv: file", "no data rows"),
    ("time_s,speed_kph\n0,50\n", PULSE, None, "pre.csv: column 'speed_kph'", "unknown unit"),
    ("time_s,speed_kmh,yaw\n0,50,1\n", PULSE, None, "pre.csv: column 'yaw'", "unknown column"),
    ("time_s,speed_kmh\n0,50\n-0.5,40\n", PULSE, None, "pre.csv: row 2 (line 3), time_s", "times must increase"),
    ("time_s,speed_kmh\n-0.5,250\n0,40\n", PULSE, None, "pre.csv: row 1 (line 2), speed_kmh",
     "outside Part 563's range 0 .. 200 km/h"),
    ("time_s,speed_kmh\n0.5,50\n", PULSE, None, "pre.csv: row 1 (line 2), time_s", "outside Part 563's range"),
    ("time_s,speed_kmh,service_brake\n-0.5,50,yes\n0,40,on\n", PULSE, None,
     "pre.csv: row 1 (line 2), service_brake", "must be on or off"),
    ("time_s,speed_kmh\n-0.5,fast\n0,40\n", PULSE, None, "pre.csv: row 1 (line 2), speed_kmh", "must be a number"),
    ("time_s,speed_kmh\n-0.5,50,3\n", PULSE, None, "pre.csv: row 1 (line 2)", "has 3 cells"),
    ("time_s,accelerator_pct\n0,10\n", PULSE, None, "pre.csv: header", "missing the speed column"),
    ("time_s,speed_kmh,steering_deg\n0,10,300\n", PULSE, None, "pre.csv: row 1 (line 2), steering_deg",
     "outside Part 563's range"),
    (PRECRASH, "time_ms,delta_v_longitudinal_kmh\n0,0\n10,-120\n", None,
     "pulse.csv: row 2 (line 3), delta_v_longitudinal_kmh", "outside Part 563's range -100 .. 100 km/h"),
    (PRECRASH, "time_ms,delta_v_longitudinal_kmh\n0,0\n400,-10\n", None, "pulse.csv: row 2 (line 3), time_ms",
     "0 .. 300 ms"),
    (PRECRASH, "time_ms,delta_v_lateral_kmh\n0,0\n", None, "pulse.csv: header",
     "missing the delta_v_longitudinal column"),
    (PRECRASH, "time_ms,delta_v_longitudinal_kmh,delta_v_longitudinal_mph\n0,0,0\n", None,
     "pulse.csv: column 'delta_v_longitudinal_mph'", "give one delta_v_longitudinal column"),
    (PRECRASH, PULSE, 'precrash = "missing.csv"', "missing.csv: file", "not found"),
    (PRECRASH, PULSE, 'module = [0.3, 0.0]', "evidence[0].edr", "give precrash or pulse"),
    (PRECRASH, PULSE, 'precrash = "pre.csv", time_offset = 0.5', "evidence[0].edr.time_offset", "<= 0.1"),
    (PRECRASH, PULSE, 'precrash = "pre.csv", speed_std = "1 kg"', "evidence[0].edr.speed_std", "mass"),
]


@pytest.mark.parametrize("precrash,pulse,edr,where,reason", BAD, ids=[f"{b[3]}|{b[4]}" for b in BAD])
def test_bad_recorder_files_are_one_line(tmp_path: Path, precrash: str, pulse: str, edr: str | None, where: str,
                                         reason: str) -> None:
    scene = _write(tmp_path, precrash, pulse, edr or 'precrash = "pre.csv", pulse = "pulse.csv"')
    with pytest.raises(SceneError) as info:
        load_scene(scene)
    text = str(info.value)
    assert "\n" not in text
    assert where in text and reason in text, text


def test_edr_takes_no_tolerance(tmp_path: Path) -> None:
    scene = _write(tmp_path, extra="tolerance = 1.0\n")
    with pytest.raises(SceneError, match=r"evidence\[0\]\.tolerance: not with edr"):
        load_scene(scene)


def test_recon_check_says_it_in_one_line(tmp_path: Path) -> None:
    scene = _write(tmp_path, precrash="time_s,speed_kmh\n0,50\n-0.5,40\n")
    done = subprocess.run([sys.executable, "-m", "recon", "check", str(scene)], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "pre.csv: row 2 (line 3), time_s: times must increase" in done.stderr
    assert done.stdout == ""


def test_a_single_sample_takes_part_563s_interval(tmp_path: Path) -> None:
    (tmp_path / "p.csv").write_text("time_s,speed_kmh\n0,50\n")
    pre = read_precrash("p.csv", str(tmp_path / "s.toml"))
    assert pre.interval == 0.5 and math.isclose(pre.speed[0], 50 / 3.6)
