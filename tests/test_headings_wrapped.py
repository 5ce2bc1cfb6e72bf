"""Every heading recon shows is in (-180, 180] (README, Conventions; recon.units.wrap_heading_deg),
while result.json keeps the yaw total (issue 21: ``heading 389.1 deg`` was printed).

The scene: b starts at heading 300 deg turning at 250 deg/s and is struck; after 1 s its heading
is 565 deg (one turn and 205 deg) in result.json, and -154.8 deg everywhere it is shown."""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest

from recon.cli import main
from recon.units import heading_text, wrap_heading_deg

SCENE = """
[scene]
name = "spin"
[simulation]
duration = 1.0
[[vehicles]]
id = "a"
mass = 1500
length = 4.5
width = 1.8
stiffness = 350e3
speed = 12
[[vehicles]]
id = "b"
mass = 1300
length = 4.2
width = 1.7
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 300
yaw_rate_deg_s = 250
speed = 2
[placement]
striking = "a"
corner = "front-left"
struck = "b"
side = "right"
offset = 1.0
angle_deg = 90
[unknowns]
"vehicles.a.speed" = [11.0, 13.0]
[[evidence]]
vehicle = "b"
rest = [5.0, 3.0]
rest_heading_deg = 200
heading_tolerance_deg = 20
tolerance = 2.0
"""


def _shown(value: float) -> bool:
    return -180.0 < value <= 180.0


def _number(text: str) -> float:
    return float(text.replace("\u2212", "-"))


@pytest.fixture(scope="module")
def case(tmp_path_factory) -> dict:
    root = tmp_path_factory.mktemp("spin")
    scene = root / "spin.toml"
    scene.write_text(SCENE, encoding="utf-8")
    return {"root": root, "scene": scene}


@pytest.fixture(scope="module")
def run(case) -> dict:
    out = case["root"] / "run"
    buf = io.StringIO()
    import contextlib

    with contextlib.redirect_stdout(buf):
        assert main(["run", str(case["scene"]), "--out", str(out), "--no-pictures"]) == 0
    data = json.loads((out / "result.json").read_text())
    return {"out": out, "printed": buf.getvalue(), "data": data}


def test_result_json_keeps_the_yaw_total(run):
    rows = np.asarray(run["data"]["vehicles"]["b"]["trajectory"], dtype=float)
    assert rows[:, 3].max() > 540.0  # past one and a half turns: the case is what it should be
    assert np.all(np.abs(np.diff(rows[:, 3])) < 30.0)  # continuous, no jump of 360
    assert run["data"]["vehicles"]["b"]["final"]["heading_deg"] == pytest.approx(rows[-1, 3])


def test_the_run_summary_wraps(run):
    headings = [float(h) for h in re.findall(r"heading (-?[\d.]+) deg", run["printed"])]
    assert len(headings) == 2 and all(_shown(h) for h in headings)
    final = run["data"]["vehicles"]["b"]["final"]["heading_deg"]
    assert f"heading {heading_text(final)} deg" in run["printed"]
    assert float(heading_text(final)) == pytest.approx(final - 720.0, abs=0.051)


def test_trajectories_csv_wraps(run):
    with open(run["out"] / "trajectories.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["vehicle"] == "b"]
    shown = [float(r["heading_deg"]) for r in rows]
    assert all(_shown(h) for h in shown)
    continuous = [r[3] for r in run["data"]["vehicles"]["b"]["trajectory"]]
    assert shown == pytest.approx([wrap_heading_deg(h) for h in continuous], abs=1e-9)
    assert np.any(np.asarray(continuous) > 360.0)


def test_check_wraps(case, capsys):
    assert main(["check", str(case["scene"])]) == 0
    resolved = json.loads(capsys.readouterr().out)
    assert {v["id"]: v["heading_deg"] for v in resolved["vehicles"]}["b"] == -60.0  # 300 as shown


def test_the_report_wraps(run):
    assert main(["report", str(run["out"])]) == 0
    html = (run["out"] / "report.html").read_text(encoding="utf-8")
    row = re.search(r"heading at t = 0.*?</tr>", html).group(0)
    values = [_number(v) for v in re.findall(r'<span class="n">([^<]+)</span>&nbsp;deg', row)]
    assert values == [30.0, -60.0]


@pytest.mark.slow  # a Monte Carlo through the command, reported (about 5 s of CPU)
def test_montecarlo_and_its_report_wrap(case):
    out = case["root"] / "mc"
    assert main(["montecarlo", str(case["scene"]), "--samples", "3", "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 0
    with open(out / "samples.csv", newline="") as fh:
        assert all(_shown(float(r["b.rest_heading_deg"])) for r in csv.DictReader(fh))
    summary = json.loads((out / "summary.json").read_text())
    stats = summary["outputs"]["b.rest_heading_deg"]
    assert stats["circular"] and all(_shown(stats[k]) for k in ("mean", "min", "p2.5", "median", "p97.5", "max"))
    assert main(["report", str(out)]) == 0
    html = (out / "report.html").read_text(encoding="utf-8")
    shown = [_number(v) for v in re.findall(r'heading <span class="q"[^>]*><span class="n">([^<]+)</span>&nbsp;deg', html)]
    assert shown and all(_shown(h) for h in shown)
    assert -160.0 in shown  # the evidence's 200 deg, as shown


def test_sweep_and_validate_wrap(case):
    out = case["root"] / "sweep"
    assert main(["sweep", str(case["scene"]), "--set", "vehicles.a.speed=12", "--full", "--out", str(out),
                 "--workers", "1", "--no-progress"]) == 0
    with open(out / "sweep.csv", newline="") as fh:
        row = next(csv.DictReader(fh))
    assert _shown(float(row["b.final_heading_deg"])) and float(row["b.final_heading_deg"]) < -90.0
    out = case["root"] / "validate"
    assert main(["validate", str(case["scene"]), "--out", str(out)]) == 0
    with open(out / "validation.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["quantity"] == "rest_heading_deg"]
    assert rows and float(rows[0]["measured"]) == -160.0 and _shown(float(rows[0]["predicted"]))


def test_a_histogram_of_headings_labels_its_ticks_as_headings():
    """Rest headings about 175 deg are drawn as one hump across +-180; its ticks read 170, 180, -170."""
    from recon.presentation.pictures.montecarlo_plot import histogram_figure_of_rows

    rng = np.random.default_rng(0)
    rows = [{"b.rest_heading_deg": wrap_heading_deg(175.0 + float(d)), "consistent": False}
            for d in rng.normal(0.0, 8.0, 200)]
    fig = histogram_figure_of_rows([], rows, ["b.rest_heading_deg"], circular={"b.rest_heading_deg"})
    fig.canvas.draw()
    ax = fig.axes[0]
    lo, hi = ax.get_xlim()
    assert lo < 180.0 < hi  # the hump is whole, about the circular mean
    labels = [_number(t.get_text()) for t in ax.get_xticklabels() if t.get_text()]
    assert labels and all(_shown(v) for v in labels)
    assert any(v < 0 for v in labels) and any(v > 0 for v in labels)
