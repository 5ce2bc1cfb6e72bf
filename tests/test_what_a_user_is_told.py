"""What a reconstructionist is told (issue 11): end is not rest, warnings, circular headings,
exit statuses, a closed pipe, progress, --units (issue 12)."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import subprocess
import sys
import tomllib
import warnings

import numpy as np
import pytest

import recon
from recon.analysis.distributions import circular_summary, linear_summary, wrap_deg
from recon.analysis.reconstruct import Problem, Trial, diagnose, fit
from recon.analysis.residuals import residuals
from recon.cli import main
from recon.cli.run import summary_lines
from recon.result.run_warnings import PAST_CG, crushed_beyond_footprint, crushed_past_cg, still_moving
from recon.scene import scene_from_dict
from recon.scene.evidence import Evidence
from recon.scene.toml_writer import dumps
from scenes import ROOT

T_BONE = ROOT / "scenes" / "t_bone.toml"
POLE = ROOT / "scenes" / "pole.toml"
CROSSING = ROOT / "scenes" / "fit_crossing.toml"


@pytest.fixture(scope="module")
def t_bone():
    """scenes/t_bone.toml: v1 comes to rest, v2 still rolls at 5.7 m/s when the run stops at 3 s."""
    return recon.simulate(recon.load_scene(T_BONE)).to_dict()


@pytest.fixture(scope="module")
def pole():
    """scenes/pole.toml: a car into a rigid pole (an obstacle in the impact's pair)."""
    return recon.simulate(recon.load_scene(POLE)).to_dict()


@pytest.fixture
def no_pictures(monkeypatch):
    """recon run and the fit's best run write result.json and the CSV only (the pictures are tested elsewhere)."""
    from recon.result.record import Result

    real = Result.save
    monkeypatch.setattr(Result, "save", lambda self, directory, **kw: real(self, directory, **{**kw, "pictures": False}))


def _scene_file(tmp_path, source, change) -> str:
    data = tomllib.loads(source.read_text())
    change(data)
    path = tmp_path / source.name
    path.write_text(dumps(data))
    return str(path)


# --------------------------------------------------------------------------- end is not rest


def test_a_vehicle_still_moving_at_duration_is_warned_about(t_bone):
    v1, v2 = t_bone["vehicles"]["v1"]["final"], t_bone["vehicles"]["v2"]["final"]
    assert v1["at_rest"] and not v2["at_rest"] and math.hypot(v2["vx"], v2["vy"]) > 5.0
    moving = [w for w in t_bone["warnings"] if "still moving" in w]
    assert len(moving) == 1 and moving[0].startswith("v2 is still moving (5.71 m/s")
    assert "duration = 3 s" in moving[0] and "\n" not in moving[0]


def test_the_still_moving_warning_is_one_line_on_stderr(tmp_path, capsys, no_pictures):
    assert main(["run", str(T_BONE), "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err.splitlines()
    said = json.loads((tmp_path / "result.json").read_text())["warnings"]
    assert [line for line in err if "still moving" in line] == [f"warning: {w}" for w in said if "still moving" in w]
    assert any(line.startswith("warning: v2 is still moving") for line in err)


def test_no_warning_for_a_run_stopped_after_its_impacts_on_purpose():
    result = recon.simulate(recon.load_scene(T_BONE), stop_after_impact=True)
    assert not any("still moving" in w for w in result.warnings)


def test_still_moving_names_only_vehicles_not_at_rest():
    finals = {"a": {"t": 3.0, "vx": 0.0, "vy": 0.0, "yaw_rate_deg_s": 0.0, "at_rest": True},
              "b": {"t": 3.0, "vx": 0.01, "vy": 0.0, "yaw_rate_deg_s": 20.0, "at_rest": False}}
    (line,) = still_moving(finals, 3.0)
    assert line.startswith("b is still moving (0.01 m/s, yaw rate +20.0 deg/s)")


def test_the_plan_draws_a_moving_vehicle_open_with_an_arrow_of_its_velocity(t_bone):
    from matplotlib.figure import Figure

    from recon.presentation.pictures.draw import draw_trajectories

    ax = Figure().add_subplot()
    artists = draw_trajectories(ax, t_bone, every=0.5)
    rest, moving = artists["v1"], artists["v2"]
    assert not rest["moving"] and rest["arrow"] is None and rest["rest"].get_facecolor()[3] > 0.0
    assert moving["moving"] and moving["rest"].get_facecolor()[3] == 0.0  # not filled
    f = t_bone["vehicles"]["v2"]["final"]
    # the arrow points along the final velocity, as long as 0.5 s of travel at that speed, from
    # where the line from the CG along the velocity leaves the outline
    arrow = moving["arrow"]
    assert math.hypot(arrow._dx, arrow._dy) == pytest.approx(0.5 * math.hypot(f["vx"], f["vy"]))
    assert math.atan2(arrow._dy, arrow._dx) == pytest.approx(math.atan2(f["vy"], f["vx"]))
    assert moving["rest"].get_path().contains_point((f["x"], f["y"]), transform=None)
    offset = (arrow._x - f["x"], arrow._y - f["y"])
    assert math.atan2(offset[1], offset[0]) == pytest.approx(math.atan2(f["vy"], f["vx"]))
    assert 1.5 < math.hypot(*offset) < 3.0  # about half the car's 4.4 m length
    labels = [t.get_text() for t in ax.texts]
    assert "5.71 m/s" in labels


def test_the_legend_explains_the_open_outline_only_when_one_is_drawn(t_bone):
    from recon.presentation.pictures.figures import trajectories_figure

    title = trajectories_figure(t_bone).axes[0].get_legend().get_title().get_text()
    assert "still moving at the end" in title
    at_rest = json.loads(json.dumps(t_bone))
    at_rest["vehicles"].pop("v2")
    assert "still moving" not in trajectories_figure(at_rest).axes[0].get_legend().get_title().get_text()


def test_rest_evidence_against_a_moving_vehicle_is_flagged_and_not_met(t_bone):
    def rest_at(vid):
        f = t_bone["vehicles"][vid]["final"]
        return Evidence(vehicle=vid, kind="rest", value=(f["x"], f["y"]), scale=0.5, bounded=True)

    moving, still = residuals(t_bone, (rest_at("v2"), rest_at("v1")))
    assert moving["residual"] == 0.0 and not moving["met"]  # exactly where it is, but it is not at rest there
    assert moving["flag"] == "still moving at 5.71 m/s when the run stopped at t = 3 s"
    assert still["met"] and still["flag"] == ""


# --------------------------------------------------------------------------- warnings


def test_crushed_area_above_half_the_footprint_warns():
    (line,) = crushed_beyond_footprint([("v1", 8.19), ("v2", 0.5), ("pole", 99.0)], {"v1": 8.28, "v2": 7.92})
    assert line.startswith("v1: crushed area 8.19 m^2 is more than half its footprint (8.28 m^2)")
    assert crushed_beyond_footprint([("v1", 4.1)], {"v1": 8.28}) == []
    assert crushed_beyond_footprint([("v1", 2.5), ("v1", 2.0)], {"v1": 8.28})  # impacts add up


def test_a_crush_past_the_cg_or_a_cg_inside_an_obstacle_warns():
    box = [[-2.25, -0.9], [2.25, -0.9], [2.25, 0.9], [-2.25, 0.9]]
    rear = [[-2.25, -0.9], [-0.5, -0.9], [-0.5, 0.9], [-2.25, 0.9]]  # all in front of x = -0.5 crushed
    wall = [[4.0, -5.0], [4.3, -5.0], [4.3, 5.0], [4.0, 5.0]]
    outlines = {"v1": box, "v2": rear, "v3": box, "v4": [[0.0, 0.0], [1e-4, 0.0], [0.0, 1e-4]]}
    at = {"v1": (0.0, 0.0), "v2": (10.0, 0.0), "v3": (4.1, 0.0), "v4": (20.0, 0.0)}
    lines = crushed_past_cg(outlines, at, {"wall": wall})
    assert [line.split(":")[0] for line in lines] == ["v2", "v3", "v4"]
    assert all(line.split(": ", 1)[1].startswith(PAST_CG) and "\n" not in line for line in lines)
    assert "its CG is no longer inside its crushed outline)" in lines[0]
    assert "its CG ends inside obstacle 'wall'" in lines[1]
    assert "nothing is left of its outline, 5e-09 m^2" in lines[2]


def test_a_car_into_a_rigid_pole_at_27_m_s_is_crushed_past_its_cg_and_says_so():
    """The linear-plastic crush of a pole w = 0.3 m wide stops 1500 kg at 27 m/s after
    v sqrt(m / (k w)) = 3.23 m, past the CG of a 4.5 m car (2.25 m behind its front); at 10 m/s
    it stops after 1.20 m and nothing is said."""
    def run(speed):
        return recon.simulate(scene_from_dict({
            "scene": {"name": "pole"}, "impact": {"dt": 0.001}, "simulation": {"duration": 0.4},
            "vehicles": [{"id": "car", "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8,
                          "stiffness": 350e3, "position": [-3.0, 0.0], "heading_deg": 0.0, "speed": speed}],
            "obstacles": [{"id": "pole", "kind": "pole", "center": [0.0, 0.0], "radius": 0.15}]}))

    for speed, warned in ((27.0, True), (10.0, False)):
        result = run(speed)
        crush = result.vehicles["car"].final["x"] + 3.0 - 0.6  # the CG's travel past first contact (0.6 m gap)
        assert crush == pytest.approx(speed * math.sqrt(1500.0 / (350e3 * 0.3)), rel=0.05)
        said = [w for w in result.warnings if w.startswith(f"car: {PAST_CG}")]
        assert bool(said) is warned, result.warnings


def test_the_papers_stiffness_in_kn_drives_one_car_through_the_other_and_says_so(tmp_path):
    def soft(data):
        for v in data["vehicles"]:
            v["stiffness"] = 350.0  # meant as kN/m^2

    result = recon.simulate(recon.load_scene(_scene_file(tmp_path, T_BONE, soft)))
    crushed = [w for w in result.warnings if "more than half its footprint" in w]
    assert crushed and crushed[0].startswith("v1: crushed area ")  # of its 4.6 m x 1.8 m = 8.28 m^2
    assert float(crushed[0].split()[3]) > 0.5 * 8.28
    assert result.impacts[0].crushed_area["v1"] > 0.5 * 8.28


def test_the_bundled_t_bone_has_no_crush_warning(t_bone):
    assert not any("footprint" in w for w in t_bone["warnings"])


def test_the_scenes_and_the_libraries_warnings_are_one_line_each(tmp_path, capsys, monkeypatch, no_pictures):
    import recon.scene as scene_package

    real = scene_package.load_scene
    said = "vehicles[0].speed: 50 read as m/s (180 km/h); write \"50 km/h\""

    def with_warnings(path):
        np.float64(1e300) * np.float64(1e300)  # numpy: a RuntimeWarning, normally two lines with the source
        warnings.warn("first line of a library's warning\nand a second line", UserWarning, stacklevel=1)
        scene = real(path)
        object.__setattr__(scene, "warnings", (said,))  # as the loader's Scene.warnings will carry them
        return scene

    monkeypatch.setattr(scene_package, "load_scene", with_warnings)
    assert main(["run", str(POLE), "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "result.json").read_text())
    assert data["warnings"][0] == said
    err = capsys.readouterr().err.splitlines()
    assert err == ["warning: overflow encountered in scalar multiply (RuntimeWarning)",
                   "warning: first line of a library's warning", f"warning: {said}"]


def test_check_and_sweep_print_the_scenes_warnings_once(tmp_path, capsys, monkeypatch):
    import recon.analysis.sweep as sweep
    import recon.scene as scene_package

    real = scene_package.load_scene

    def with_warnings(path):
        scene = real(path)
        object.__setattr__(scene, "warnings", ("vehicles[0].mass: 400 kg is light for a car with wheels",))
        return scene

    monkeypatch.setattr(scene_package, "load_scene", with_warnings)
    assert main(["check", str(POLE)]) == 0
    assert capsys.readouterr().err == "warning: vehicles[0].mass: 400 kg is light for a car with wheels\n"
    monkeypatch.setattr(sweep, "_run_one", lambda task: {**dict.fromkeys(task[6]), **task[3], "impact_model": "x"})
    assert main(["sweep", str(POLE), "--set", "impact.mu=0.3,0.5", "--out", str(tmp_path), "--workers", "1"]) == 0
    assert capsys.readouterr().err.count("400 kg is light") == 1


def test_a_scene_at_fault_is_one_line_even_when_a_library_warned_first(tmp_path, capsys, monkeypatch):
    import recon.scene as scene_package
    from recon.errors import SceneError

    def overflowing(path):
        np.float64(1e300) * np.float64(1e300)  # as a mesh of 1e300 coordinates does inside trimesh
        raise SceneError(str(path), "vehicles[0].mesh", "coordinates beyond 1e6 m")

    monkeypatch.setattr(scene_package, "load_scene", overflowing)
    for command in (["run", str(POLE), "--out", str(tmp_path / "o")], ["check", str(POLE)]):
        assert main(command) == 2
        assert capsys.readouterr().err == f"{POLE}: vehicles[0].mesh: coordinates beyond 1e6 m\n"
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- circular statistics


def test_wrap_to_the_half_open_interval():
    assert [wrap_deg(a) for a in (368.0, -180.0, 180.0, 190.0, -190.0, 0.0, 720.0)] == \
        [8.0, 180.0, 180.0, -170.0, 170.0, 0.0, 0.0]


def test_headings_across_180_have_their_circular_mean_there():
    s = circular_summary([175.0, -175.0, 179.0, -179.0, 180.0 + 360.0])  # the last turned once more
    assert s["circular"] and s["mean"] == pytest.approx(180.0, abs=1e-9)
    assert s["min"] == pytest.approx(175.0) and s["max"] == pytest.approx(-175.0) and s["arc_deg"] == pytest.approx(10.0)
    assert s["median"] == pytest.approx(180.0)
    assert s["std"] < 5.0
    assert linear_summary([175.0, -175.0, 179.0, -179.0, 180.0])["std"] > 150.0  # the same on a line
    assert all(-180.0 < s[k] <= 180.0 for k in ("mean", "min", "p2.5", "median", "p97.5", "max"))


def test_circular_std_closed_forms():
    rng = np.random.default_rng(3)
    narrow = rng.normal(30.0, 4.0, 4000)
    s = circular_summary(narrow)
    assert s["std"] == pytest.approx(np.std(narrow, ddof=1), rel=0.01)  # a narrow spread: the ordinary std
    assert s["mean"] == pytest.approx(np.mean(narrow), abs=0.05)
    bimodal = circular_summary([0.0] * 50 + [100.0] * 50)  # R = cos 50 deg
    assert bimodal["mean"] == pytest.approx(50.0)
    assert bimodal["std"] == pytest.approx(math.degrees(math.sqrt(-2.0 * math.log(math.cos(math.radians(50.0))))))
    assert circular_summary([0.0, 90.0, 180.0, -90.0])["mean"] is None  # no mean direction
    assert circular_summary([])["n"] == 0


def _narrow_problem(tmp_path):
    def narrow(data):
        data["unknowns"] = {"vehicles.a.speed": [8.0, 12.0], "vehicles.b.speed": [6.0, 20.0]}  # a drove 16 m/s

    return _scene_file(tmp_path, CROSSING, narrow)


@pytest.mark.slow  # a Monte Carlo through the command (about 3 s of CPU)
def test_zero_consistent_samples_says_so_and_what_to_widen(tmp_path, capsys):
    scene = _narrow_problem(tmp_path)
    out = tmp_path / "mc"
    assert main(["montecarlo", scene, "--samples", "6", "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["consistent"]["count"] == 0
    assert summary["consistent"]["note"] == "no sample is consistent with every piece of evidence"
    assert any(s.startswith("widen vehicles.a.speed above 12") for s in summary["consistent"]["suggestions"])
    assert "no sample is consistent" in printed and "widen vehicles.a.speed above 12" in printed
    assert summary["outputs"]["a.rest_heading_deg"]["circular"] is True
    with open(out / "samples.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert {"a.at_rest", "b.at_rest"} <= set(rows[0])
    assert summary["at_rest"]["a"] == sum(r["a.at_rest"] == "True" for r in rows)
    assert all(-180.0 < float(r["a.rest_heading_deg"]) <= 180.0 for r in rows)


def test_diagnose_names_the_duration_when_the_closest_samples_are_still_moving():
    problem = Problem.from_file(CROSSING)
    flagged = {"label": "a.rest", "residual": 0.1, "unit": "m", "scaled": 0.2, "met": False, "flag": "still moving"}
    trials = [Trial(values={"vehicles.a.speed": 10.0 + k, "vehicles.b.speed": 11.0}, objective=float(k),
                    residuals=[flagged], outputs={"a.delta_v": 3.0, "b.delta_v": 3.0}) for k in range(5)]
    (first, *_) = diagnose(problem, trials)["suggestions"]
    assert first == "5 of 5 samples end with a vehicle still moving against rest evidence: raise [simulation] duration"


# --------------------------------------------------------------------------- exit statuses, pipe, version


@pytest.mark.slow  # a Monte Carlo in a process pool, interrupted (about 3 s of CPU)
def test_ctrl_c_in_montecarlo_writes_what_finished_and_exits_130(tmp_path, monkeypatch):
    import recon.analysis.reconstruct as reconstruct

    real = reconstruct._trial_task
    calls = {"n": 0}

    def stopped_at_the_third(task):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(reconstruct, "_trial_task", stopped_at_the_third)
    out = tmp_path / "mc"
    assert main(["montecarlo", str(CROSSING), "--samples", "5", "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 130
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] and summary["finished"] == 2


def test_ctrl_c_in_fit_writes_the_best_so_far_and_exits_130(tmp_path, monkeypatch, no_pictures):
    import recon.analysis.reconstruct as reconstruct

    calls = {"n": 0}

    def stopped_in_the_second_generation(problem, values):  # the objective's shape, without the physics
        calls["n"] += 1
        if calls["n"] == 17:  # population 8 (2 unknowns x 2, rounded up for the Sobol start): after generation 1
            raise KeyboardInterrupt
        x = np.array(list(values.values()))
        return Trial(values=dict(values), objective=float(((x - 12.0) ** 2).sum()))

    monkeypatch.setattr(reconstruct, "evaluate", stopped_in_the_second_generation)
    out = tmp_path / "fit"
    assert main(["fit", str(CROSSING), "--out", str(out), "--generations", "3", "--population", "2",
                 "--workers", "1", "--no-progress"]) == 130
    assert json.loads((out / "fit.json").read_text())["interrupted"] is True
    assert (out / "best_fit.toml").is_file()


def test_ctrl_c_in_sweep_writes_what_finished_and_exits_130(tmp_path, monkeypatch):
    import recon.analysis.sweep as sweep

    real = sweep._run_one

    def stopped_at_the_second(task):
        if task[0] == 1:
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(sweep, "_run_one", stopped_at_the_second)
    assert main(["sweep", str(POLE), "--set", "impact.mu=0.3,0.5,0.7", "--out", str(tmp_path), "--workers", "1",
                 "--no-progress"]) == 130
    assert (tmp_path / "sweep.csv").read_text().count("\n") == 4


def test_ctrl_c_in_run_is_one_line_and_130(tmp_path, capsys, monkeypatch):
    import recon.result.run as simulation

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(simulation, "simulate", interrupted)
    assert main(["run", str(POLE), "--out", str(tmp_path / "o")]) == 130
    assert capsys.readouterr().err == "interrupted\n" and not (tmp_path / "o").exists()


def test_a_closed_pipe_is_silent():
    read, write = os.pipe()
    os.close(read)  # the reader (head -4) has gone before recon writes
    try:
        done = subprocess.run([sys.executable, "-m", "recon", "models"], stdout=write, stderr=subprocess.PIPE,
                              text=True, timeout=120)
    finally:
        os.close(write)
    assert done.returncode == 1  # what Python does on EPIPE (docs.python.org, library/signal, note on SIGPIPE)
    assert done.stderr == ""  # no "Broken pipe", no traceback, no "Exception ignored"


def test_a_closed_pipe_after_a_run_is_not_an_output_error(tmp_path, monkeypatch):
    from recon.result.record import Result

    class Gone(io.StringIO):
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(Result, "save", lambda self, out, **kw: (tmp_path / "result.json"))  # no pictures needed
    monkeypatch.setattr(sys, "stdout", Gone())
    errors = io.StringIO()
    monkeypatch.setattr(sys, "stderr", errors)
    assert main(["run", str(POLE), "--out", str(tmp_path)]) == 1  # not 2 with "--out ...: Broken pipe"
    assert "Broken pipe" not in errors.getvalue()


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0 and capsys.readouterr().out == f"recon {recon.__version__}\n"


def test_an_obstacle_is_not_printed_as_a_vehicle(pole):
    lines = summary_lines(pole)
    (pole,) = [line for line in lines if line.strip().startswith("pole:")]
    assert pole == "  pole: rigid obstacle (pole)"
    assert sum("post vx" in line for line in lines) == 1  # the car only


# --------------------------------------------------------------------------- progress


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_on_a_terminal_shows_elapsed_and_eta_and_is_cleared(monkeypatch):
    from recon.analysis.executors import run_all

    screen = _Terminal()
    monkeypatch.setattr(sys, "stderr", screen)
    assert run_all(math.sqrt, [4.0, 9.0, 16.0], workers=1, label="samples") == [2.0, 3.0, 4.0]
    text = screen.getvalue()
    assert "samples:" in text and "[00:00<" in text  # elapsed < ETA
    assert text.endswith("\r") and text.rsplit("\r", 2)[-2].strip() == ""  # the bar is blanked out at the end


def test_no_progress_off_a_terminal(monkeypatch):
    from recon.analysis.executors import run_all

    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    run_all(math.sqrt, [4.0, 9.0], workers=1, label="samples")
    assert pipe.getvalue() == ""


def test_the_fit_shows_progress_for_the_search_and_the_polish(monkeypatch):
    import recon.analysis.reconstruct as reconstruct

    def cheap(problem, values):  # the objective's shape, without the physics: the bar is what is tested
        x = np.array(list(values.values()))
        return Trial(values=dict(values), objective=float(((x - 12.0) ** 2).sum()))

    monkeypatch.setattr(reconstruct, "evaluate", cheap)
    screen = _Terminal()
    monkeypatch.setattr(sys, "stderr", screen)
    fit(Problem.from_file(CROSSING), maxiter=2, popsize=2, polish_iterations=3, workers=1)
    text = screen.getvalue()
    assert "fit: global search" in text and "fit: polish" in text


# --------------------------------------------------------------------------- --units


@pytest.mark.parametrize("units, unit, size", [("kmh", "km/h", 1.0 / 3.6), ("mph", "mph", 0.44704)])
def test_units_change_the_summary_and_the_csv(pole, units, unit, size):
    from recon.result.record import trajectories_csv

    table = list(csv.reader(io.StringIO(trajectories_csv(pole, units))))
    assert table[0] == ["vehicle", "t", "x", "y", "heading_deg", f"vx_{units}", f"vy_{units}", "yaw_rate_deg_s"]
    first = pole["vehicles"]["car"]["trajectory"][0]
    assert float(table[1][5]) == pytest.approx(first[4] / size, rel=1e-12)
    assert float(table[1][2]) == first[1]  # positions stay in metres
    car = pole["impacts"][0]["post"]["car"]
    lines = "\n".join(summary_lines(pole, units))
    assert f"post vx {car['vx'] / size:+.3f} {unit}," in lines and "m/s" not in lines


def test_si_keeps_todays_csv_columns_and_summary(pole):
    from recon.result.record import trajectories_csv

    table = list(csv.reader(io.StringIO(trajectories_csv(pole))))
    assert table[0] == ["vehicle", "t", "x", "y", "heading_deg", "vx", "vy", "yaw_rate_deg_s"]
    assert [float(v) for v in table[1][1:]] == pole["vehicles"]["car"]["trajectory"][0]
    car = pole["impacts"][0]["post"]["car"]
    assert f"post vx {car['vx']:+.3f} m/s, vy {car['vy']:+.3f} m/s," in "\n".join(summary_lines(pole))


def test_result_json_stays_si_whatever_the_units(tmp_path, capsys, no_pictures):
    assert main(["run", str(POLE), "--out", str(tmp_path), "--units", "kmh"]) == 0
    data = json.loads((tmp_path / "result.json").read_text())
    assert "km/h" in capsys.readouterr().out
    assert data["vehicles"]["car"]["initial"]["vx"] == recon.load_scene(POLE).vehicles[0].velocity[0]
    assert (tmp_path / "trajectories.csv").read_text().startswith("vehicle,t,x,y,heading_deg,vx_kmh,vy_kmh,")
