"""``recon posterior``: the likelihood and the prior as laws, the posterior of a linear-Gaussian
scene against its closed form, the files of the issue, determinism whatever the workers, Ctrl-C."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from recon.analysis.posterior import (QUANTITIES, TOLERANCE_SIGMAS, evidence_sigma, joined, log_likelihood, log_prior,
                                      prior_draws, sample_posterior, summarize, unusable)
from recon.cli import main
from recon.scene.evidence import Unknown

SCENE = Path(__file__).parent / "data" / "sbc_collinear.toml"
STATS = {"mean", "sd", "median", "q05", "q95", "hdi94", "ess_bulk", "ess_tail", "r_hat", "tau"}


def _r(residual, scale, kind, label="v1.x", flag=""):  # type: ignore[no-untyped-def]
    return {"label": label, "residual": residual, "unit": "", "scaled": residual / scale, "met": True,
            "flag": flag, "scale": scale, "scale_kind": kind}


# --------------------------------------------------------------------------- the likelihood, alone

def test_a_tolerance_is_two_standard_deviations():
    """One rule (module doc): a tolerance t reads as sigma = t / 2, so evidence with tolerance t
    and the same evidence with std t / 2 have one likelihood, and a residual of one tolerance
    is two sigma: log L = -2."""
    assert TOLERANCE_SIGMAS == 2.0
    for residual in (0.0, 0.3, -1.7, 4.0):
        assert log_likelihood([_r(residual, 1.0, "tolerance")]) == log_likelihood([_r(residual, 0.5, "std")])
    assert log_likelihood([_r(1.0, 1.0, "tolerance")]) == pytest.approx(-2.0)
    assert evidence_sigma(_r(0.0, 0.8, "tolerance")) == pytest.approx(0.4)


def test_the_likelihood_is_gaussian_and_independent_across_evidence():
    """-1/2 z^2 for each residual, summed: quadratic in the residual, the product of the pieces."""
    one = log_likelihood([_r(0.6, 0.2, "std")])
    assert one == pytest.approx(-0.5 * 9.0)
    assert log_likelihood([_r(1.2, 0.2, "std")]) == pytest.approx(4.0 * one)
    both = log_likelihood([_r(0.6, 0.2, "std"), _r(-0.5, 1.0, "tolerance", "v2.y")])
    assert both == pytest.approx(one + log_likelihood([_r(-0.5, 1.0, "tolerance", "v2.y")]))
    assert log_likelihood([_r(0.6, 0.2, "std")], sigma_scale=2.0) == pytest.approx(one / 4.0)


def test_any_kind_of_evidence_counts_through_the_common_fields():
    """A kind the likelihood has never heard of (a recorder's, ``v1.edr.speed``) counts by its
    residual, scale and kind of scale alone."""
    new = _r(2.0, 1.0, "std", label="v1.edr.speed_kmh")
    assert log_likelihood([new]) == pytest.approx(-2.0)


def test_a_trial_that_cannot_give_the_evidence_has_likelihood_zero():
    no_impact = _r(math.inf, 1.0, "std", "v1.delta_v")
    moving = _r(0.1, 1.0, "tolerance", "v1.rest", flag="still moving at 3.00 m/s when the run stopped at t = 8 s")
    assert log_likelihood([_r(0.0, 1.0, "std"), no_impact]) == -math.inf
    assert log_likelihood([moving]) == -math.inf
    assert "no impact" in unusable([no_impact]) and "still moving" in unusable([moving])
    assert unusable([_r(0.0, 1.0, "std")]) == ""
    # one reason for every trial that fails the same way (counted together in summary.json)
    other = _r(0.3, 1.0, "tolerance", "v1.rest", flag="still moving at 5.71 m/s when the run stopped at t = 3 s")
    assert unusable([moving]) == unusable([other])


def test_the_prior_is_the_scenes_truncated_to_its_bounds():
    uniform = Unknown("a", "uniform", (10.0, 20.0))
    normal = Unknown("b", "normal", (5.0, 1.0))
    tri = Unknown("c", "triangular", (0.0, 1.0, 4.0))
    assert log_prior([uniform], [9.99]) == -math.inf and log_prior([uniform], [12.0]) == log_prior([uniform], [19.0])
    assert log_prior([normal], [7.0]) - log_prior([normal], [5.0]) == pytest.approx(-2.0)
    assert log_prior([normal], [9.01]) == -math.inf  # mean + 4 std
    # the triangular density integrates to one and peaks at its mode
    x = np.linspace(0.0, 4.0, 4001)
    density = np.exp([log_prior([tri], [v]) for v in x])
    assert np.trapezoid(density, x) == pytest.approx(1.0, abs=1e-3)
    assert x[np.argmax(density)] == pytest.approx(1.0, abs=1e-3)
    draws = prior_draws([uniform, normal, tri], np.random.default_rng(3), 20000)
    assert draws[:, 1].min() >= 1.0 and draws[:, 1].max() <= 9.0
    assert draws[:, 0].min() >= 10.0 and draws[:, 0].max() <= 20.0
    assert abs(draws[:, 2].mean() - 5.0 / 3.0) < 0.02  # (lo + mode + hi) / 3


def test_a_walker_lingering_in_the_tail_is_burn_in():
    lp = np.zeros((40, 4))
    lp[:13, 2] = -80.0  # one walker far out for 13 steps
    assert joined(lp) == 13
    assert joined(np.zeros((40, 4))) == 0


# --------------------------------------------------------------------------- a posterior with a closed form

def _closed_form():  # type: ignore[no-untyped-def]
    """The scene's posterior in closed form: the rigid impact of two collinear cars gives
    delta-V of a = (1 + e) m_b / (m_a + m_b) (v_a - v_b) and b's separation velocity
    v_b + (1 + e) m_a / (m_a + m_b) (v_a - v_b); both linear, with Gaussian noise of std 0.4 and
    flat priors wide of the answer, the posterior is Gaussian: mean the least-squares solution,
    covariance (A^T A)^-1."""
    e, ma, mb, sigma = 0.2, 1500.0, 1200.0, 0.4
    ka, kb = (1 + e) * mb / (ma + mb), (1 + e) * ma / (ma + mb)
    A = np.array([[ka, -ka], [kb, 1.0 - kb]]) / sigma
    y = np.array([5.0, 10.0]) / sigma
    mean = np.linalg.solve(A, y)
    cov = np.linalg.inv(A.T @ A)
    return mean, np.sqrt(np.diag(cov))


def test_the_posterior_of_a_linear_gaussian_scene_is_its_closed_form():
    from recon.analysis.reconstruct import Problem

    problem = Problem.from_file(SCENE)
    run = sample_posterior(problem, walkers=16, steps=200, seed=4, workers=1, progress=False)
    summary = summarize(run)
    mean, sd = _closed_form()
    for j, name in enumerate(("vehicles.a.speed", "vehicles.b.speed")):
        s = summary["unknowns"][name]
        assert s["ess_bulk"] > 150, s
        assert abs(s["mean"] - mean[j]) < 4.0 * sd[j] / math.sqrt(s["ess_bulk"]), (name, s, mean[j])
        assert s["sd"] == pytest.approx(sd[j], rel=0.15), (name, s, sd[j])
        # a Gaussian's 90 % interval is mean +- 1.645 sd
        assert s["q95"] - s["q05"] == pytest.approx(2 * 1.645 * sd[j], rel=0.2)
    # the derived outputs follow the unknowns: a's speed at first contact is its speed
    assert summary["outputs"]["a.speed_at_contact"]["median"] == pytest.approx(
        summary["unknowns"]["vehicles.a.speed"]["median"], rel=1e-9)


# --------------------------------------------------------------------------- the command

def _run(out: Path, *extra: str) -> int:
    return main(["posterior", str(SCENE), "--out", str(out), "--walkers", "8", "--steps", "30", "--no-progress",
                 *extra])


@pytest.mark.slow  # a posterior through the command, its files and its report page (about 4 s of CPU)
def test_posterior_writes_the_files_and_keys_of_the_issue(tmp_path, capsys):
    out = tmp_path / "post"
    assert _run(out, "--workers", "1", "--units", "kmh") == 0
    printed = capsys.readouterr().out
    assert "NOT converged" in printed  # 30 steps: it says so before any interval
    assert printed.index("NOT converged") < printed.index("vehicles.a.speed =")
    assert "km/h" in printed
    for name in ("posterior.csv", "summary.json", "corner.png", "trace.png", "result.json"):
        assert (out / name).is_file(), name
    assert not (out / "rest_positions.png").exists()  # no evidence on the plan
    summary = json.loads((out / "summary.json").read_text())
    for key in ("unknowns", "outputs", "acceptance_fraction", "evaluations", "failed", "converged", "converged_reason"):
        assert key in summary, key
    assert summary["converged"] is False and summary["converged_reason"].startswith("not converged after 30 steps")
    assert set(summary["unknowns"]) == {"vehicles.a.speed", "vehicles.b.speed"}
    assert set(summary["outputs"]) == {f"{v}.{q}" for v in ("a", "b") for q in QUANTITIES}
    for stats in (*summary["unknowns"].values(), *summary["outputs"].values()):
        assert STATS <= set(stats)
    assert summary["outputs"]["b.pdof_deg"]["circular"] is True
    assert 150.0 < summary["outputs"]["b.pdof_deg"]["median"] <= 210.0  # b is struck from behind: PDOF 180
    assert 8 <= summary["evaluations"] <= 8 * 31  # a proposal outside the prior's bounds is not run
    with (out / "posterior.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[:5] == ["draw", "walker", "step", "vehicles.a.speed", "vehicles.b.speed"]
    assert list(rows[0])[-3:] == ["consistent", "log_likelihood", "log_posterior"]
    assert "a.speed_at_contact" in rows[0] and "b.rest_heading_deg" in rows[0]
    assert len(rows) == summary["draws"]
    assert all(int(r["step"]) >= summary["burn_in"] for r in rows)
    # recon report renders it: the verdict, the intervals in the chosen unit, the corner plot
    from recon.presentation.report import build_report

    page = build_report(out, units="kmh")
    assert "NOT converged: the intervals below are not to be relied on" in page
    assert "90 % credible interval" in page and "km/h" in page and 'id="corner' in page


@pytest.mark.slow  # three posteriors through the command, one with a worker pool (about 9 s of CPU)
def test_posterior_is_the_same_whatever_the_workers(tmp_path):
    assert _run(tmp_path / "one", "--workers", "1", "--seed", "7") == 0
    assert _run(tmp_path / "two", "--workers", "2", "--seed", "7") == 0
    assert (tmp_path / "one" / "posterior.csv").read_bytes() == (tmp_path / "two" / "posterior.csv").read_bytes()
    assert _run(tmp_path / "other", "--workers", "1", "--seed", "8") == 0
    assert (tmp_path / "one" / "posterior.csv").read_bytes() != (tmp_path / "other" / "posterior.csv").read_bytes()


def test_ctrl_c_in_posterior_writes_the_steps_that_finished_and_exits_130(tmp_path, monkeypatch):
    import recon.analysis.posterior as posterior

    real = posterior._point_task
    calls = {"n": 0}

    def stopped(task):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 8 + 8 * 3 + 2:  # the start (8 walkers), then some steps (a proposal out of bounds is not run)
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(posterior, "_point_task", stopped)
    out = tmp_path / "post"
    assert _run(out, "--workers", "1") == 130
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True and summary["converged"] is False
    assert summary["converged_reason"].startswith("interrupted")
    assert 3 <= summary["steps"] < 30  # the steps that finished
    assert (out / "posterior.csv").is_file() and (out / "corner.png").is_file()


def test_bad_flags_are_one_line(tmp_path, capsys):
    assert main(["posterior", str(SCENE), "--out", str(tmp_path / "x"), "--walkers", "3"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("--walkers:") and "\n" not in err
    assert main(["posterior", str(SCENE), "--out", str(tmp_path / "x"), "--steps", "0"]) == 2
    assert not (tmp_path / "x").exists()


# --------------------------------------------------------------------------- the fit's local uncertainty

def test_the_fits_laplace_estimate_is_the_closed_form_on_a_linear_gaussian_scene():
    """Residuals linear in the unknowns, Gaussian evidence: the Laplace covariance H^-1 is the
    exact posterior covariance (A^T A)^-1."""
    from recon.analysis.laplace import laplace
    from recon.analysis.reconstruct import Problem

    mean, sd = _closed_form()
    problem = Problem.from_file(SCENE)
    best = {"vehicles.a.speed": float(mean[0]), "vehicles.b.speed": float(mean[1])}
    estimate = laplace(problem, best, workers=1)
    assert not estimate.error, estimate.error
    assert estimate.evaluations == 2 * 2 * 2 + 1
    assert [estimate.sd["vehicles.a.speed"], estimate.sd["vehicles.b.speed"]] == pytest.approx(sd, rel=1e-3)


def test_recon_fit_reports_an_uncertainty_beside_its_best_values(tmp_path, capsys):
    out = tmp_path / "fit"
    assert main(["fit", str(SCENE), "--out", str(out), "--generations", "4", "--population", "4", "--polish", "30",
                 "--workers", "1", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "(1 sd, local estimate)" in printed and "recon posterior" in printed
    uncertainty = json.loads((out / "fit.json").read_text())["uncertainty"]
    assert uncertainty["method"] == "laplace" and not uncertainty["error"]
    assert set(uncertainty["sd"]) == {"vehicles.a.speed", "vehicles.b.speed"}
    assert "mode" in uncertainty["assumptions"]
    _, sd = _closed_form()
    assert uncertainty["sd"]["vehicles.a.speed"] == pytest.approx(sd[0], rel=0.05)


def test_the_corner_plot_says_whether_the_chain_converged():
    """A picture of intervals, like every printed interval, says whether they can be relied on."""
    from recon.presentation.pictures.posterior_plot import corner_figure

    rows = [{"vehicles.a.speed": 10.0 + 0.1 * k, "consistent": k % 2 == 0} for k in range(40)]
    titles = {}
    for converged in (True, False, None):
        fig = corner_figure(["vehicles.a.speed"], rows, converged=converged)
        titles[converged] = fig._suptitle.get_text()
    assert "NOT converged" in titles[False] and "not to be relied on" in titles[False]
    assert titles[True].endswith("converged") and "NOT" not in titles[True]
    assert "not known" in titles[None]
