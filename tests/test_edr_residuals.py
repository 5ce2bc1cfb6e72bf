"""A recorder's residuals against the run that wrote it (issue 24): an exact download (tools/make_edr.py
--exact) of a run is met by that run with residuals at the rounding, its asynchronous offset found,
its lateral delta-V in SAE J670 read back into recon's axes; the offset's two modes; the CG
accelerometer against the impact's impulses in the body's axes of each instant."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from recon.analysis.residuals import recorder_comparison, residuals
from recon.result.edr import module_delta_v
from recon.result.run import simulate
from recon.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]

SCENE = """[scene]
name = "edr_exact"
[impact]
dt = 0.001
[simulation]
duration = 0.8
[road]
mu = 0.8
[[vehicles]]
id = "a"
mass = 1500
yaw_inertia = 2500
length = 4.5
width = 1.8
stiffness = 350e3
speed = "50 km/h"
wheelbase = 2.7
[vehicles.pre_impact]
duration = 2.5
reaction_time = 0.6
brake_lag = 0.2
braking = 0.7
steer_deg = -2.0
[[vehicles]]
id = "b"
mass = 1300
yaw_inertia = 2000
length = 4.3
width = 1.8
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 90.0
speed = "15 km/h"
wheelbase = 2.6
[placement]
striking = "a"
corner = "front-left"
struck = "b"
side = "left"
offset = 0.9
angle_deg = -90.0
"""


@pytest.fixture(scope="module")
def exact(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """An exact download of vehicle a: samples 0.2 s early, time zero 5 ms after contact, the
    module 0.4 m ahead of the CG and 0.2 m to its left; and the run it was written from."""
    folder = tmp_path_factory.mktemp("edr_exact")
    truth = folder / "truth.toml"
    truth.write_text(SCENE)
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "make_edr.py"), str(truth), "--vehicle", "a", "--out",
                           str(folder), "--exact", "--offset", "-0.2", "--time-offset", "0.005", "--module", "0.4,0.2"],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    return folder, simulate(load_scene(truth)).to_dict()


def _evidence(folder: Path, keys: str):  # type: ignore[no-untyped-def]
    case = folder / "case.toml"
    keys = ", ".join(k for k in ('precrash = "a_precrash.csv"', 'pulse = "a_pulse.csv"', keys) if k)
    case.write_text(SCENE + f'[[evidence]]\nvehicle = "a"\nedr = {{ {keys} }}\n')
    return load_scene(case).evidence


def test_an_exact_download_is_met_by_its_run(exact: tuple[Path, dict]) -> None:
    folder, result = exact
    evidence = _evidence(folder, "time_offset = 0.005, module = [0.4, 0.2]")
    got = {r["label"]: r for r in residuals(result, evidence)}
    assert set(got) == {f"a.edr.{k}" for k in ("speed", "service_brake", "steering", "precrash_offset", "pulse",
                                                "delta_v_max", "delta_v_max_time")}
    for r in got.values():  # the common fields, as every evidence's
        assert set(r) >= {"label", "residual", "unit", "scaled", "met", "flag"} and r["flag"] == ""
        assert r["met"], r
    assert abs(got["a.edr.speed"]["residual"]) < 1e-3  # m/s: the offset found to well under a sample's step
    assert got["a.edr.precrash_offset"]["residual"] == pytest.approx(-0.2, abs=2e-3)
    assert got["a.edr.service_brake"]["residual"] == 0.0
    assert abs(got["a.edr.steering"]["residual"]) < 1e-6
    # the file's six digits, and the lateral column read back from J670 (y right)
    assert abs(got["a.edr.pulse"]["residual"]) < 1e-4
    assert abs(got["a.edr.delta_v_max"]["residual"]) < 1e-4
    assert abs(got["a.edr.delta_v_max_time"]["residual"]) < 1e-3  # 10 ms samples against the run's 1 ms
    # the file's lateral column is J670's: opposite in sign to recon's lateral
    comparison = recorder_comparison(result, evidence[0])["pulse"]
    lateral = np.asarray(comparison["recorded_lateral"])
    assert np.max(np.abs(lateral)) > 0.5
    text = (folder / "a_pulse.csv").read_text().splitlines()
    file_lateral = [float(line.split(",")[2]) for line in text if line and line[0].isdigit()]
    assert np.allclose(np.asarray(file_lateral) / 3.6, -lateral, atol=1e-9)


def test_the_module_point_matters_when_the_car_yaws(exact: tuple[Path, dict]) -> None:
    """The same download scored with the module at the CG misses by the yaw terms."""
    folder, result = exact
    at_cg = {r["label"]: r for r in residuals(result, _evidence(folder, "time_offset = 0.005"))}
    assert abs(at_cg["a.edr.pulse"]["residual"]) > 1e-2


def test_a_wrong_time_zero_shows(exact: tuple[Path, dict]) -> None:
    folder, result = exact
    late = {r["label"]: r for r in residuals(result, _evidence(folder, "time_offset = 0.03, module = [0.4, 0.2]"))}
    assert abs(late["a.edr.pulse"]["residual"]) > 0.3
    assert late["a.edr.delta_v_max_time"]["residual"] < -0.003  # the run's pulse seen from a later zero: earlier


def test_the_offset_minimised_or_marginalised(exact: tuple[Path, dict]) -> None:
    """Minimised, the offset costs nothing; marginalised over its uniform prior, it costs
    -2 ln mean exp(-(chi2 - chi2_min) / 2) >= 0, carried by its own entry; the other entries are
    those of the best offset in both modes. No offset allowed: the samples lie at their nominal
    times, and the speed then misses by the braking over 0.2 s."""
    folder, result = exact
    evidence = _evidence(folder, "time_offset = 0.005, module = [0.4, 0.2]")
    low = {r["label"]: r for r in residuals(result, evidence)}
    marg = {r["label"]: r for r in residuals(result, evidence, nuisance="marginalise")}
    assert low["a.edr.precrash_offset"]["scaled"] == 0.0
    penalty = marg["a.edr.precrash_offset"]["scaled"]
    assert penalty > 0.5  # exact data: the likelihood is narrow in the offset, the average pays for it
    assert "marginalised" in marg["a.edr.precrash_offset"]["note"]
    assert marg["a.edr.speed"]["residual"] == pytest.approx(low["a.edr.speed"]["residual"], abs=1e-3)
    none = {r["label"]: r for r in residuals(result, _evidence(folder, "time_offset = 0.005, module = [0.4, 0.2], "
                                                                      "precrash_offset_max = 0"))}
    assert none["a.edr.precrash_offset"]["residual"] == 0.0
    assert abs(none["a.edr.speed"]["residual"]) > 0.3
    with pytest.raises(ValueError):
        residuals(result, evidence, nuisance="sampled")


def test_no_impact_gives_infinite_residuals(exact: tuple[Path, dict]) -> None:
    folder, result = exact
    evidence = _evidence(folder, "")
    empty = dict(result)
    empty["vehicles"] = {k: dict(v) for k, v in result["vehicles"].items()}
    empty["vehicles"]["a"]["recorder"] = dict(result["vehicles"]["a"]["recorder"], first_contact=None)
    got = residuals(empty, evidence)
    assert got and all(math.isinf(r["scaled"]) and not r["met"] for r in got)


def test_the_cg_accelerometer_is_the_impulse_in_the_axes_of_each_instant() -> None:
    """The CG's accelerometer integrated over a spinning impact of free bodies equals the impulse
    resolved in the body's axes at each step, over the mass: the integral of the report's pulse
    (the mean acceleration in the body's own axes over each stretch; the paper's Table 1 case without
    its wheels, whose v2 turns by several degrees while it is struck). With wheels the tires act as
    well once compression is over, and an accelerometer senses them, the impulses' pulse not."""
    from recon.scene import scene_from_dict
    from recon.scene.document import read_document

    data, _ = read_document(ROOT / "scenes" / "paper_table1.toml")
    chassis = ("wheelbase", "track_front", "track_rear", "steer_deg", "wheels")
    data["vehicles"] = [{k: v for k, v in car.items() if k not in chassis} for car in data["vehicles"]]
    data["simulation"]["duration"] = 0.5  # free bodies: only the impact's impulses act on them
    result = simulate(scene_from_dict(data)).to_dict()
    impact = result["impacts"][0]
    for vid in impact["pair"]:
        record = result["vehicles"][vid]["recorder"]
        t0, t1 = impact["t_start"], impact["t_end"]
        dvx, dvy = module_delta_v(record, (0.0, 0.0), t0, [t1 - t0])
        pulse = np.asarray(impact["pulse"][vid])
        width = (t1 - t0) / len(pulse)
        g = result["settings"]["gravity"]
        expected = pulse[:, 1:].sum(axis=0) * width * g
        size = math.hypot(*expected)
        assert math.hypot(dvx[0] - expected[0], dvy[0] - expected[1]) < 1e-3 * size
        # and it is not the change of the CG velocity in the axes at first contact, which the report
        # quotes as delta_v_vector: the body turned meanwhile
        fixed = impact["delta_v_vector"][vid]
        assert math.hypot(dvx[0] - fixed[0], dvy[0] - fixed[1]) > 0.01 * size


def test_the_common_evidence_path_takes_the_offset_either_way(exact: tuple[Path, dict]) -> None:
    """fit, Monte Carlo and posterior score a trial through reconstruct.evaluate: a recorder's
    entries are in its residuals and its objective (the sum of squared scaled values), and the
    problem's ``nuisance`` says how the offset is taken out: marginalised, the objective is the
    minimised one plus the offset entry's cost squared."""
    import dataclasses

    from recon.analysis.reconstruct import Problem, evaluate

    folder, _ = exact
    _evidence(folder, "time_offset = 0.005, module = [0.4, 0.2]")
    case = folder / "case.toml"
    case.write_text(case.read_text() + '[unknowns]\n"vehicles.a.speed" = ["30 km/h", "70 km/h"]\n')
    problem = Problem.from_file(case)
    assert problem.nuisance == "minimise"
    low = evaluate(problem, {"vehicles.a.speed": 50 / 3.6})
    marg = evaluate(dataclasses.replace(problem, nuisance="marginalise"), {"vehicles.a.speed": 50 / 3.6})
    labels = [r["label"] for r in low.residuals]
    assert labels == [r["label"] for r in marg.residuals] and "a.edr.pulse" in labels
    assert low.objective == pytest.approx(sum(r["scaled"] ** 2 for r in low.residuals), rel=1e-12)
    assert low.consistent and low.objective < 1e-2
    cost = {r["label"]: r for r in marg.residuals}["a.edr.precrash_offset"]["scaled"]
    assert cost > 0.5
    assert marg.objective == pytest.approx(low.objective + cost ** 2, rel=1e-6, abs=1e-9)
    off = evaluate(problem, {"vehicles.a.speed": 40 / 3.6})  # 10 km/h off: the recorder says so
    assert not off.consistent and off.objective > 100 * low.objective + 10


def test_a_truncated_pulse_is_compared_as_recorded(exact: tuple[Path, dict]) -> None:
    """A download cut before the run's pulse ends (Niehoff, Gabler et al., ESV 2005: a truncated
    pulse under-reports the delta-V) is met all the same: the run's delta-V is taken at the file's
    times, so its maximum is the cut one too; the note says the pulse is truncated. The whole
    file's note gives the end of event instead."""
    folder, result = exact
    whole = (folder / "a_pulse.csv").read_text().splitlines(keepends=True)
    rows = [line for line in whole if line[:1].isdigit()]
    cut = [line for line in whole if not line[:1].isdigit()] + rows[:5]  # 0 .. 40 ms
    (folder / "cut_pulse.csv").write_text("".join(cut))
    full = _evidence(folder, "time_offset = 0.005, module = [0.4, 0.2]")
    case = folder / "cut.toml"
    case.write_text(SCENE + '[[evidence]]\nvehicle = "a"\nedr = { pulse = "cut_pulse.csv", time_offset = 0.005, '
                    'module = [0.4, 0.2] }\n')
    short = load_scene(case).evidence
    got_full = {r["label"]: r for r in residuals(result, full)}
    got_cut = {r["label"]: r for r in residuals(result, short)}
    assert set(got_cut) == {"a.edr.pulse", "a.edr.delta_v_max", "a.edr.delta_v_max_time"}
    assert all(r["met"] for r in got_cut.values())
    assert "truncated" in got_cut["a.edr.pulse"]["note"]
    assert "truncated" not in got_full["a.edr.pulse"]["note"] and "end of event" in got_full["a.edr.pulse"]["note"]
    c_full = recorder_comparison(result, full[0])["pulse"]
    c_cut = recorder_comparison(result, short[0])["pulse"]
    assert c_cut["truncated"] and not c_full["truncated"]
    assert c_cut["max_recorded"] < 0.8 * c_full["max_recorded"]  # the cut file under-reports the crash's delta-V
    assert abs(got_cut["a.edr.delta_v_max"]["residual"]) < 1e-4  # and the run, read the same way, agrees


def test_the_entries_carry_the_common_scale_fields(exact: tuple[Path, dict]) -> None:
    """Every entry has ``scale`` and ``scale_kind`` as other evidence's: a standard deviation with
    ``scaled = residual / scale``, or the offset, a nuisance of infinite scale whose ``scaled`` is its
    cost. So a likelihood read as (residual / scale)^2 is the fit's objective (minimised offset)."""
    folder, result = exact
    evidence = _evidence(folder, "time_offset = 0.02, module = [0.4, 0.2]")  # a wrong time zero: nothing is 0
    for mode in ("minimise", "marginalise"):
        got = residuals(result, evidence, nuisance=mode)
        for r in got:
            if r["label"].endswith(".precrash_offset"):
                assert r["scale_kind"] == "nuisance" and math.isinf(r["scale"])
                assert (r["scaled"] == 0.0) == (mode == "minimise")
            else:
                assert r["scale_kind"] == "std" and 0.0 < r["scale"] < math.inf
                assert r["scaled"] == pytest.approx(r["residual"] / r["scale"], rel=1e-12)
        profile = sum((r["residual"] / r["scale"]) ** 2 for r in got)
        objective = sum(r["scaled"] ** 2 for r in got)
        assert profile > 1.0
        if mode == "minimise":
            assert profile == pytest.approx(objective, rel=1e-12)
        else:
            assert objective > profile
