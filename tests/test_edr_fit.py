"""A synthetic recorder download fitted back (issue 24): tools/make_edr.py writes the files a run's
recorder would have stored, with Part 563's accuracy as noise and a known asynchronous offset;
``recon fit`` of the same scene with the speed unknown finds the speed at first contact within the
noise, and the offset."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

TRUTH = """[scene]
name = "edr_synthetic"
[impact]
dt = 0.002
[simulation]
duration = 0.6
[road]
mu = 0.8
[[vehicles]]
id = "a"
mass = 1500
yaw_inertia = 2500
length = 4.5
width = 1.8
stiffness = 350e3
speed = "SPEED"
wheelbase = 2.7
[vehicles.pre_impact]
duration = 2.0
reaction_time = 0.5
brake_lag = 0.2
braking = 0.7
[[vehicles]]
id = "b"
mass = 1300
yaw_inertia = 2000
length = 4.3
width = 1.8
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 90.0
speed = 0.0
wheelbase = 2.6
[placement]
striking = "a"
corner = "front-left"
struck = "b"
side = "left"
offset = 0.6
angle_deg = -90.0
"""
EVIDENCE = """
[[evidence]]
vehicle = "a"
edr = { precrash = "a_precrash.csv", pulse = "a_pulse.csv", time_offset = 0.003 }
[unknowns]
"vehicles.a.speed" = ["30 km/h", "70 km/h"]
"""


@pytest.mark.slow
def test_a_synthetic_download_is_fitted_back(tmp_path: Path) -> None:
    truth = tmp_path / "truth.toml"
    truth.write_text(TRUTH.replace("SPEED", "45 km/h"))
    made = subprocess.run([sys.executable, str(ROOT / "tools" / "make_edr.py"), str(truth), "--vehicle", "a",
                           "--out", str(tmp_path), "--seed", "11", "--offset", "-0.3", "--time-offset", "0.003"],
                          capture_output=True, text=True, cwd=ROOT)
    assert made.returncode == 0, made.stderr
    header = (tmp_path / "a_precrash.csv").read_text()
    assert "SYNTHETIC" in header and "-0.3000 s off their nominal times" in header
    case = tmp_path / "case.toml"
    case.write_text(TRUTH.replace("SPEED", "60 km/h") + EVIDENCE)

    from recon.analysis.reconstruct import Problem, fit

    problem = Problem.from_file(case)
    found = fit(problem, seed=0, workers=1, maxiter=3, popsize=4, polish_iterations=12, progress=False)
    speed = found.best["vehicles.a.speed"]
    # the noise: 1 km/h on each of 11 samples (and the 1 km/h rounding): the speed's level is known to
    # about 0.4 km/h; 1.5 km/h is about four of that
    assert speed * 3.6 == pytest.approx(45.0, abs=1.5)
    by_label = {r["label"]: r for r in found.trial.residuals}
    offset = by_label["a.edr.precrash_offset"]["residual"]
    assert offset == pytest.approx(-0.3, abs=0.06)
    assert "minimised over [-0.5, 0] s" in by_label["a.edr.precrash_offset"]["note"]
    assert all(by_label[f"a.edr.{k}"]["met"] for k in ("speed", "service_brake", "pulse", "delta_v_max"))
    # and the guess it started from (60 km/h) is not met: the evidence discriminates
    from recon.analysis.reconstruct import evaluate

    guess = {r["label"]: r for r in evaluate(problem, {"vehicles.a.speed": 60 / 3.6}).residuals}
    assert not guess["a.edr.speed"]["met"]
