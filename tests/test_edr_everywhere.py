"""An event data recorder goes everywhere evidence goes (issue 24): ``recon run`` prints the comparison
and draws edr.png (and the recorder's speeds on the timeline), ``recon report`` has a section per
recorder, ``recon validate``, ``recon fit`` and ``recon montecarlo`` score it under the labels
``ID.edr.QUANTITY``; a scene without one writes nothing of it."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from recon.cli import main

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "scenes" / "edr_case.toml"
LABELS = {f"car.edr.{k}" for k in ("speed", "service_brake", "steering", "precrash_offset", "pulse", "delta_v_max",
                                    "delta_v_max_time")}


@pytest.fixture(scope="module")
def ran(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("edr_run")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["run", str(CASE), "--out", str(out), "--units", "kmh"]) == 0
    return out, buf.getvalue()


def test_run_prints_the_comparison_and_draws_it(ran: tuple[Path, str]) -> None:
    out, printed = ran
    assert "edr.png" in printed.splitlines()[0]
    assert "recorder of car (edr/car_precrash.csv, edr/car_pulse.csv):" in printed
    lines = printed.splitlines()
    table = lines.index(next(line for line in lines if line.strip().startswith("t [s]")))
    assert len([line for line in lines[table + 1:table + 12] if line.strip()[:1] in "+-"]) == 11  # every sample
    assert any(line.startswith("  residuals: speed ") for line in lines)
    assert (out / "edr.png").stat().st_size > 20_000
    data = json.loads((out / "result.json").read_text())
    recorder = data["vehicles"]["car"]["recorder"]
    assert recorder["wheels_read"] == ["front_left", "front_right", "rear_left", "rear_right"]
    assert recorder["first_contact"] == data["first_contact"]["t"]
    from recon.presentation.pictures.timeline_plot import recorder_samples

    times, speeds = recorder_samples(data)["car"]
    assert len(times) == 11 and max(times) <= 0.004 + 1e-9  # the last sample at or before time zero


def test_report_has_a_section_per_recorder(ran: tuple[Path, str]) -> None:
    out, _ = ran
    assert main(["report", str(out), "--units", "kmh"]) == 0
    html = (out / "report.html").read_text()
    assert 'id="edr-car"' in html and "Event data recorder: car" in html
    assert all(label in html for label in LABELS)
    assert html.index('id="timeline"') < html.index('id="edr-car"') < html.index('id="convergence"')


def test_a_scene_without_a_recorder_draws_none(tmp_path: Path) -> None:
    (tmp_path / "edr.png").write_bytes(b"an earlier run's")
    assert main(["run", str(ROOT / "scenes" / "paper_table1.toml"), "--out", str(tmp_path), "--no-pictures"]) == 0
    assert not (tmp_path / "edr.png").exists()
    data = json.loads((tmp_path / "result.json").read_text())
    assert data["vehicles"]["v1"]["recorder"]["pulse"]  # every run records its recorders all the same
    assert main(["report", str(tmp_path)]) == 0
    assert "Event data recorder" not in (tmp_path / "report.html").read_text()


def test_validate_scores_it(tmp_path: Path) -> None:
    assert main(["validate", str(CASE), "--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "validation.csv").open()))
    assert {r["quantity"] for r in rows} == {"edr.speed", "edr.service_brake", "edr.steering", "edr.pulse",
                                             "edr.delta_v_max", "edr.delta_v_max_time"}
    assert all(r["vehicle"] == "car" and r["role"] == "striking" for r in rows)


@pytest.mark.slow
def test_fit_and_montecarlo_score_it(tmp_path: Path) -> None:
    fit = tmp_path / "fit"
    assert main(["fit", str(CASE), "--out", str(fit), "--generations", "1", "--population", "2", "--polish", "1",
                 "--workers", "1", "--no-progress"]) == 0
    report = json.loads((fit / "fit.json").read_text())
    assert {r["label"] for r in report["residuals"]} == LABELS
    rows = list(csv.DictReader((fit / "residuals.csv").open()))
    assert "note" in rows[0] and "minimised over" in next(r["note"] for r in rows if r["evidence"].endswith("offset"))
    assert (fit / "edr.png").is_file()  # the best fit's run carries the evidence: its pictures draw it
    mc = tmp_path / "mc"
    assert main(["montecarlo", str(CASE), "--samples", "2", "--out", str(mc), "--workers", "1", "--no-progress"]) == 0
    summary = json.loads((mc / "summary.json").read_text())
    assert set(summary["evidence_met"]) == LABELS
    assert main(["report", str(mc)]) == 0
    assert "Event data recorder: car" in (mc / "report.html").read_text()


@pytest.mark.slow  # tools/make_edr.py through a subprocess, byte for byte (about 3 s of CPU)
def test_the_bundled_download_is_what_make_edr_writes_of_its_truth(tmp_path: Path) -> None:
    """scenes/edr/ is a synthetic download of a documented truth: the command in truth.toml's header
    writes it again byte for byte (same scene, same seed, same numbers)."""
    import re
    import subprocess
    import sys

    header = (ROOT / "scenes" / "edr" / "truth.toml").read_text()
    command = re.search(r"python tools/make_edr\.py (.*?)\n#\s+(.*?)\n", header)
    assert command, "truth.toml's header gives the command"
    args = (command.group(1).rstrip(" \\") + " " + command.group(2)).split()
    args[args.index("--out") + 1] = str(tmp_path)
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "make_edr.py"), *args], capture_output=True,
                          text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    for name in ("car_precrash.csv", "car_pulse.csv"):
        assert (tmp_path / name).read_text() == (ROOT / "scenes" / "edr" / name).read_text(), name
    assert "SYNTHETIC" in (ROOT / "scenes" / "edr" / "car_pulse.csv").read_text().splitlines()[0]


@pytest.mark.parametrize("args,line", [
    (["missing.toml", "--vehicle", "car"], "missing.toml: file: not found"),
    (["scenes/edr/truth.toml", "--vehicle", "bus"], "scenes/edr/truth.toml: no vehicle 'bus'"),
    (["scenes/edr/truth.toml", "--vehicle", "car", "--module", "0.3"], "--module: must be two numbers"),
    (["scenes/edr/truth.toml", "--vehicle", "car", "--offset", "0.2"], "--offset: the asynchronous offset is <= 0"),
])
def test_make_edr_refuses_in_one_line(tmp_path: Path, args: list, line: str) -> None:
    import subprocess
    import sys

    done = subprocess.run([sys.executable, str(ROOT / "tools" / "make_edr.py"), *args, "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith(line) and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert not (tmp_path / "o").exists()  # nothing half-written


def test_every_vehicle_of_a_combination_has_a_recorder() -> None:
    """A vehicle on axles = [...] (a tractor, its semitrailer on the tractor's fifth wheel) reads the
    mean of all its wheels, named as its axles name them, with the wheels the run started with
    (a trailer's loads come from the combination: a rebuilt lone WheelSet could not stand on one
    axle group). Rolling straight at the start, every reading is the CG speed."""
    import math

    from recon.result.run import simulate
    from recon.scene import load_scene

    data = simulate(load_scene(ROOT / "scenes" / "truck_trailer_car.toml")).to_dict()
    for vid, vehicle in data["vehicles"].items():
        recorder = vehicle["recorder"]
        axles = vehicle.get("axles")
        names = ([f"axle{n}_{side}" for n in range(1, len(axles) + 1) for side in ("left", "right")] if axles else
                 ["front_left", "front_right", "rear_left", "rear_right"])
        assert recorder["wheels_read"] == names, vid
        first = recorder["precrash"][0]
        assert first[1] == pytest.approx(math.hypot(vehicle["initial"]["vx"], vehicle["initial"]["vy"]), abs=1e-8)
    assert any(len(v["recorder"]["wheels_read"]) == 6 for v in data["vehicles"].values())  # the three-axle trailer
