"""scenes/engaged_intersection.toml (issue 22): two cars that engage and slide to rest as one, held
to the closed-form cross-check in the file's header, and reconstructed by ``recon fit`` from the
rest of their common CG (the field finding: without engagement one speed came out 43 % low)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import recon
from recon.analysis.reconstruct import Problem, evaluate, fit
from scenes import ROOT

SCENE = ROOT / "scenes" / "engaged_intersection.toml"
TRUTH = {"vehicles.sedan.speed": 60.0 / 3.6, "vehicles.suv.speed": 25.0 / 3.6}  # the speeds the file gives


@pytest.fixture(scope="module")
def run() -> tuple:
    scene = recon.load_scene(SCENE)
    return scene, recon.simulate(scene).to_dict()


def test_the_pair_moves_off_with_the_total_momentum_over_the_total_mass(run):
    scene, result = run
    impact = result["impacts"][0]
    assert impact["engaged"] and impact["ended_by"] == "engaged" and len(result["impacts"]) == 1
    masses = {v.id: v.mass for v in scene.vehicles}
    total = sum(masses.values())
    common = sum(masses[v.id] * np.array(v.velocity) for v in scene.vehicles) / total
    for vid in masses:
        post = impact["post"][vid]
        assert math.hypot(post["vx"] - common[0], post["vy"] - common[1]) < 0.01 * math.hypot(*common)


def test_the_common_cg_slides_v2_over_2_mu_g_along_v_to_the_headers_rest(run):
    """The header's cross-check: the common CG moves on at V during the impact, then slides
    |V|^2 / (2 mu g) along V on its locked wheels (the pair barely turns: -0.1 deg/s)."""
    scene, result = run
    masses = {v.id: v.mass for v in scene.vehicles}
    total = sum(masses.values())
    velocity = sum(masses[v.id] * np.array(v.velocity) for v in scene.vehicles) / total
    start = sum(masses[v.id] * np.array(v.position) for v in scene.vehicles) / total
    weld = result["engaged"][0]
    assert weld["formed"] and not weld["broken"]
    slide = float(velocity @ velocity) / (2.0 * scene.road.mu * scene.road.gravity)
    rest = start + velocity * weld["t_formed"] + slide * velocity / np.linalg.norm(velocity)
    ends = [result["vehicles"][vid]["final"] for vid in masses]
    assert all(f["at_rest"] for f in ends)
    end = sum(masses[vid] * np.array([f["x"], f["y"]]) for vid, f in zip(masses, ends)) / total
    assert np.linalg.norm(end - rest) < 0.01 * slide
    assert rest == pytest.approx([3.140, 3.111], abs=2e-3)  # as the header writes it
    assert abs(result["impacts"][0]["post"]["sedan"]["yaw_rate_deg_s"]) < 1.0
    assert result["warnings"] == []


def test_the_evidence_is_met_at_the_files_speeds():
    problem = Problem.from_file(SCENE)
    trial = evaluate(problem, TRUTH)
    assert not trial.error and trial.consistent


@pytest.mark.slow
def test_fit_recovers_both_speeds_from_the_pairs_rest():
    problem = Problem.from_file(SCENE)
    assert not evaluate(problem, {"vehicles.sedan.speed": 45.0 / 3.6, "vehicles.suv.speed": 35.0 / 3.6}).consistent
    result = fit(problem, seed=2, workers=2, maxiter=6, popsize=6, polish_iterations=30, progress=False)
    for name, truth in TRUTH.items():
        assert result.best[name] == pytest.approx(truth, rel=0.02)
    assert result.trial.consistent
