"""What a user sees of a combination (a tractor and its semitrailer): the plan and the compare plan
draw each coupling's pin where the results put it and the axles at the vehicles' poses, the
timeline plots the articulation of result.json's samples with its stop, the report lists the hitch
and axles among the inputs and a table of the couplings, and the animation carries the pins."""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from recon.presentation.pictures.figures import compare_figure, trajectories_figure
from recon.presentation.pictures.timeline_plot import timeline_figure
from recon.presentation.report.animation import animation_data
from recon.presentation.report.case import inputs_table
from recon.presentation.report.html import Units
from recon.presentation.report.timeline import couplings_table
from tests.scenes import combination_scene


@pytest.fixture(scope="module")
def turning() -> dict:
    """A combination turning at 8 m/s for 3 s: an articulation of some 20 deg."""
    scene = combination_scene(tractor={"speed": 8.0, "steer_deg": 12.0},
                              simulation={"duration": 3.0, "stop_at_rest": False})
    return recon.simulate(scene).to_dict()


def _global(row: list, point: list) -> np.ndarray:
    h = math.radians(row[3])
    return np.array((row[1] + math.cos(h) * point[0] - math.sin(h) * point[1],
                     row[2] + math.sin(h) * point[0] + math.cos(h) * point[1]))


def _marker_points(ax) -> np.ndarray:  # type: ignore[no-untyped-def]
    return np.array([line.get_xydata()[0] for line in ax.get_lines()
                     if line.get_marker() == "o" and len(line.get_xdata()) == 1])


def _pin_at_the_end(result: dict) -> np.ndarray:
    h = result["hitches"][0]
    f = result["vehicles"][h["towing"]]["final"]
    return _global([f["t"], f["x"], f["y"], f["heading_deg"]], h["at"])


def test_the_plan_draws_the_pin_at_the_results_pose_and_the_axles(turning):
    fig = trajectories_figure(turning)
    ax = fig.axes[0]
    pins = _marker_points(ax)
    assert len(pins) >= 6  # one per outline and one at the end
    assert np.min(np.linalg.norm(pins - _pin_at_the_end(turning), axis=1)) < 1e-9
    # the trailer's axles at its end pose: each axle a line across its track, centred on the axle
    trailer = turning["vehicles"]["trailer"]
    f = trailer["final"]
    row = [f["t"], f["x"], f["y"], f["heading_deg"]]
    centres = [_global(row, [a["x"], 0.0]) for a in trailer["axles"]]
    lines = [line.get_xydata() for line in ax.get_lines() if len(line.get_xdata()) == 2]
    mids = np.array([xy.mean(axis=0) for xy in lines])
    for c, axle in zip(centres, trailer["axles"]):
        k = int(np.argmin(np.linalg.norm(mids - c, axis=1)))
        assert np.linalg.norm(mids[k] - c) < 1e-9
        assert np.linalg.norm(lines[k][1] - lines[k][0]) == pytest.approx(axle["track"], rel=1e-9)


def test_the_compare_plan_draws_the_pins_of_both_runs(turning):
    fig = compare_figure(turning, turning)
    pins = _marker_points(fig.axes[0])
    assert np.min(np.linalg.norm(pins - _pin_at_the_end(turning), axis=1)) < 1e-9


def test_the_timeline_plots_the_articulation_samples(turning):
    fig = timeline_figure(turning)
    assert len(fig.axes) == 3
    ax = fig.axes[2]
    assert ax.get_ylabel() == "articulation [deg]"
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == "tractor - trailer"]
    samples = np.array(turning["hitches"][0]["samples"])
    assert np.array_equal(line.get_xdata(), samples[:, 0]) and np.array_equal(line.get_ydata(), samples[:, 1])
    assert np.max(np.abs(samples[:, 1])) > 10.0


def test_the_report_lists_the_hitch_the_axles_and_the_couplings(turning):
    html = inputs_table(turning, Units("si"))
    assert "towed by" in html and "kingpin" in html and "dual" in html
    table = couplings_table(turning)
    h = turning["hitches"][0]
    assert 'class="couplings"' in table
    assert f"{h['peak_articulation_deg']:.1f}" in table and f"{h['peak_force'] / 1e3:.1f}" in table
    assert couplings_table({**turning, "hitches": []}) == ""


def test_the_animation_carries_the_wheels_and_the_pin(turning):
    data = animation_data(turning)
    tractor = next(v for v in data["vehicles"] if v["id"] == "tractor")
    axles = turning["vehicles"]["tractor"]["axles"]
    assert len(tractor["points"]) == 2 * len(axles) + 1
    assert tractor["points"][-1] == pytest.approx(turning["hitches"][0]["at"], abs=1e-3)
