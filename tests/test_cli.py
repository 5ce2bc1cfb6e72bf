"""The ``recon`` command: what a run writes, and one-line failures that write nothing."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from recon.cli import main
from scenes import PAPER

BAD = Path(__file__).parent / "data" / "bad_scenes"


def test_run_writes_result_json_with_the_schema(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["run", str(PAPER), "--out", str(out), "--dt-impact", "0.002"]) == 0
    data = json.loads((out / "result.json").read_text())
    assert data["schema"] == "recon.result/1"
    assert data["scene"]["name"] == "paper_table1" and len(data["scene"]["sha256"]) == 64
    assert data["settings"]["impact_model"] == "incremental" and data["settings"]["dt_impact"] == 0.002
    assert set(data["vehicles"]) == {"v1", "v2"}
    v2 = data["vehicles"]["v2"]
    for key in ("x", "y", "heading_deg", "vx", "vy", "yaw_rate_deg_s"):
        assert key in v2["initial"] and key in v2["final"]
    assert "t" in v2["final"] and len(v2["outline_final"]) >= 4
    assert len(v2["trajectory"][0]) == 7 and v2["trajectory"][0][0] == 0.0
    (impact,) = data["impacts"]
    assert impact["pair"] == ["v1", "v2"] and impact["ended_by"] == "separation"
    for key in ("t_start", "t_end", "steps", "pre", "post", "delta_v", "crushed_area",
                "energy_dissipated", "impulse", "impact_point_path", "model"):
        assert key in impact
    assert impact["post"]["v2"]["yaw_rate_deg_s"] < 0.0
    assert not list(out.glob(".result.*"))  # no temporary file left behind
    assert "wrote" in capsys.readouterr().out


def test_run_without_pictures_writes_the_data_only_and_loads_no_matplotlib(tmp_path):
    out = tmp_path / "paper"
    out.mkdir()
    (out / "trajectories.png").write_bytes(b"an earlier run's picture")
    script = ("import sys\nfrom recon.cli import main\n"
              f"status = main(['run', {str(PAPER)!r}, '--out', {str(out)!r}, '--no-pictures'])\n"
              "print(status, 'matplotlib' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.stdout.splitlines()[-1] == "0 False", done.stderr[-2000:]
    assert done.stdout.splitlines()[0] == f"wrote {out / 'result.json'} (and trajectories.csv, timeline.csv)"
    assert sorted(p.name for p in out.iterdir()) == ["result.json", "timeline.csv", "trajectories.csv"]


def test_run_with_the_rigid_model(tmp_path):
    assert main(["run", str(PAPER), "--out", str(tmp_path), "--impact-model", "rigid"]) == 0
    impact = json.loads((tmp_path / "result.json").read_text())["impacts"][0]
    assert impact["model"] == "rigid" and impact["post"]["v2"]["yaw_rate_deg_s"] > 0.0


@pytest.mark.parametrize("name", ["negative_mass.toml", "syntax_error.toml", "unknown_key.toml",
                                  "missing_mass.toml", "vehicles_overlap.toml", "nan_mass.toml"])
def test_bad_scene_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, name):
    out = tmp_path / "out"
    assert main(["run", str(BAD / name), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert err.startswith(str(BAD / name) + ": ")
    assert not out.exists()


def test_unknown_impact_model_is_one_line(tmp_path, capsys):
    assert main(["run", str(PAPER), "--out", str(tmp_path / "o"), "--impact-model", "rigd"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "did you mean 'rigid'" in err
    assert not (tmp_path / "o").exists()


def test_check_prints_the_resolved_scene(capsys):
    assert main(["check", str(PAPER)]) == 0
    data = json.loads(capsys.readouterr().out)
    v1 = next(v for v in data["vehicles"] if v["id"] == "v1")
    assert v1["heading_deg"] == pytest.approx(-150.0)  # 90 + 120 = 210 deg, shown in (-180, 180]


def test_models_lists_impact_and_tire_models_one_per_line(capsys):
    assert main(["models"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    names = [line.split(":")[0] for line in lines]
    assert names[:2] == ["impact incremental", "impact rigid"]
    assert {"tire coulomb", "tire linear", "tire fiala", "tire dugoff", "tire magic_formula"} <= set(names)
    assert all(len(line.split(": ", 1)[1]) > 10 for line in lines)


def test_tire_model_flag_changes_the_run_out(tmp_path):
    rests = {}
    for tire in ("linear", "magic_formula"):
        out = tmp_path / tire
        assert main(["run", str(PAPER), "--out", str(out), "--tire-model", tire]) == 0
        data = json.loads((out / "result.json").read_text())
        assert data["settings"]["tire_models"] == {"v1": tire, "v2": tire}
        rests[tire] = data["vehicles"]["v2"]["final"]["heading_deg"]
    assert rests["linear"] != rests["magic_formula"]


def test_unknown_tire_model_flag_is_one_line(tmp_path, capsys):
    assert main(["run", str(PAPER), "--out", str(tmp_path / "o"), "--tire-model", "fialla"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("--tire-model: ") and "did you mean 'fiala'" in err and "\n" not in err


def test_python_dash_m_recon(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "recon", "run", str(BAD / "negative_mass.toml"),
                           "--out", str(tmp_path / "x")], capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1


@pytest.mark.slow  # whole commands in subprocesses (about 5 s of CPU)
def test_the_command_ends_its_process_early_with_everything_written_and_its_status(tmp_path):
    """recon run ends without Python's module teardown (console_main): its files are whole,
    its printed summary complete (also into a pipe, whose buffer is flushed first), its status
    kept; a command with worker processes (sweep) exits as usual with the same promise."""
    run = subprocess.run([sys.executable, "-m", "recon", "run", str(PAPER), "--out", str(tmp_path / "r")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("wrote ") and run.stdout.rstrip().splitlines()[-1].startswith("v2: t = 2.00 s")
    result = json.loads((tmp_path / "r" / "result.json").read_text())
    assert result["vehicles"]["v2"]["final"]["t"] == pytest.approx(2.0)
    for name in ("trajectories.png", "impact.png", "timeline.png"):
        assert (tmp_path / "r" / name).read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == sorted(
        ["result.json", "trajectories.csv", "timeline.csv", "trajectories.png", "impact.png", "timeline.png"])
    check = subprocess.run([sys.executable, "-m", "recon", "check", str(PAPER)], capture_output=True, text=True)
    assert check.returncode == 0 and sorted(v["id"] for v in json.loads(check.stdout)["vehicles"]) == ["v1", "v2"]
    bad = subprocess.run([sys.executable, "-m", "recon", "check", str(BAD / "negative_mass.toml")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1


def test_an_out_folder_that_cannot_be_made_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    assert main(["run", str(PAPER), "--out", str(blocker)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith(f"--out {blocker}")


def test_a_rerun_without_impacts_leaves_no_stale_impact_picture(tmp_path):
    assert main(["run", str(PAPER), "--out", str(tmp_path), "--dt-impact", "0.005"]) == 0
    assert (tmp_path / "impact.png").exists()
    lonely = tmp_path / "one.toml"
    lonely.write_text('[scene]\nname = "one"\n[simulation]\nduration = 0.2\n[[vehicles]]\nid = "a"\nmass = 1000\n'
                      'yaw_inertia = 1000\nlength = 4.0\nwidth = 1.8\nstiffness = 3e5\nposition = [0.0, 0.0]\n'
                      'heading_deg = 0.0\nspeed = 1.0\n')
    assert main(["run", str(lonely), "--out", str(tmp_path)]) == 0
    assert not (tmp_path / "impact.png").exists()


@pytest.mark.parametrize("verb, study", [("fit", "a fit"), ("posterior", "a posterior")])
def test_a_study_without_evidence_is_one_line_naming_it(verb, study, tmp_path):
    """fit and posterior read their scene through one helper: no [[evidence]] is one line, nothing written."""
    text = (Path(__file__).parents[1] / "scenes" / "fit_crossing.toml").read_text()
    assert text.index("[unknowns]") < text.index("[[evidence]]")  # the evidence comes last: cut it off
    scene = tmp_path / "no_evidence.toml"
    scene.write_text(text.split("[[evidence]]")[0])
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "recon", verb, str(scene), "--out", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    assert run.stderr.strip().splitlines()[-1] == (
        f"{scene}: evidence: {study} needs at least one [[evidence]] entry")
    assert not out.exists()
