"""Reconstruction: evidence and unknowns, fit, Monte Carlo, executors (issue 6)."""

from __future__ import annotations

import json
import math
import os
import tomllib

import pytest

import recon
from recon.analysis.executors import Failed, run_all
from recon.analysis.reconstruct import Problem, evaluate, fit, montecarlo
from recon.cli import main
from recon.errors import SceneError
from scenes import ROOT

CROSSING = ROOT / "scenes" / "fit_crossing.toml"
TRUTH = {"vehicles.a.speed": 16.0, "vehicles.b.speed": 11.0}


def _problem_with(tmp_path, **unknowns):
    data = tomllib.loads(CROSSING.read_text())
    data["unknowns"] = unknowns
    from recon.scene.toml_writer import dumps

    path = tmp_path / "scene.toml"
    path.write_text(dumps(data))
    return Problem.from_file(path)


@pytest.mark.snapshot  # the scene's evidence was taken from a run of the code itself
def test_the_evidence_in_the_scene_is_the_truth_runs_rest_positions():
    problem = Problem.from_file(CROSSING)
    trial = evaluate(problem, TRUTH)
    assert not trial.error and trial.consistent
    assert all(r["residual"] < 0.01 for r in trial.residuals)  # the scene's evidence was taken from this run


@pytest.mark.slow
@pytest.mark.snapshot  # it recovers the speeds of the run the evidence was taken from
def test_fit_recovers_the_speeds_from_the_rest_positions():
    problem = Problem.from_file(CROSSING)
    assert evaluate(problem, {"vehicles.a.speed": 14.0, "vehicles.b.speed": 14.0}).consistent is False
    result = fit(problem, seed=2, workers=2, maxiter=15, popsize=8, progress=False)
    for name, truth in TRUTH.items():
        assert result.best[name] == pytest.approx(truth, rel=0.03)
    assert result.trial.consistent
    objectives = [h["objective"] for h in result.history]
    assert objectives[-1] <= objectives[0]


def test_montecarlo_with_a_degenerate_prior_reproduces_the_single_run(tmp_path):
    problem = _problem_with(tmp_path, **{"vehicles.a.speed": [16.0, 16.0], "vehicles.b.speed": {"normal": [11.0, 0.0]}})
    trials = montecarlo(problem, 3, seed=5, workers=1, progress=False)
    single = recon.simulate(problem.scene(TRUTH)).to_dict()
    for t in trials:
        assert t.values == TRUTH
        assert t.outputs["a.rest_x"] == single["vehicles"]["a"]["final"]["x"]
        assert t.outputs["b.rest_y"] == single["vehicles"]["b"]["final"]["y"]


@pytest.mark.slow  # a process pool and a dask cluster start (about 4 s of CPU)
def test_same_seed_same_numbers_with_one_two_workers_and_dask(tmp_path):
    problem = _problem_with(tmp_path, **{"vehicles.a.speed": {"normal": [16.0, 1.0]},
                                          "vehicles.b.speed": {"triangular": [9.0, 11.0, 13.0]}})
    one = montecarlo(problem, 4, seed=11, workers=1, progress=False)
    two = montecarlo(problem, 4, seed=11, workers=2, progress=False)
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            dask = montecarlo(problem, 4, seed=11, executor="dask", scheduler=client, progress=False)
    for a, b, c in zip(one, two, dask):
        assert a.values == b.values == c.values
        assert a.outputs == b.outputs == c.outputs
    assert montecarlo(problem, 4, seed=12, workers=1, progress=False)[0].values != one[0].values


def test_interrupt_keeps_what_finished():
    calls = []

    def fn(task):
        if task == 3:
            raise KeyboardInterrupt
        calls.append(task)
        return task * 10

    results = run_all(fn, range(6), workers=1, progress=False)
    assert results == [0, 10, 20, None, None, None]


def test_a_worker_that_dies_is_retried_then_reported():
    results = run_all(os._exit, [3, 3], workers=2, progress=False)  # two tasks: a pool, not this process
    assert all(isinstance(r, Failed) and "died" in r.reason for r in results)


def test_workers_fork_only_from_a_single_threaded_process_on_linux():
    import subprocess
    import sys
    import threading

    from recon.analysis.executors import start_method

    fresh = subprocess.run([sys.executable, "-c", "from recon.analysis.executors import start_method; print(start_method())"],
                           capture_output=True, text=True, check=True).stdout.strip()
    assert fresh == ("fork" if sys.platform == "linux" and sys.version_info < (3, 12) else "spawn")
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)  # (Dask, for one, leaves a thread behind)
    other.start()
    try:
        assert start_method() == "spawn"  # forking a threaded process can deadlock the child
        assert run_all(math.sqrt, [4.0, 9.0], workers=2, progress=False) == [2.0, 3.0]
    finally:
        stop.set()
        other.join()


def test_a_progress_bar_leaves_the_process_single_threaded_so_that_the_pool_forks():
    """tqdm starts a monitor thread with its first bar (drawn or not); then the pool would spawn
    its workers, each importing recon and loading the kernels again, instead of forking them."""
    import subprocess
    import sys

    script = ("from recon.plumbing.terminal import progress\nbar = progress(3, 'samples', enabled=False)\nbar.update(3)\n"
              "bar.close()\nimport threading\nfrom recon.analysis.executors import start_method\n"
              "print(threading.active_count(), start_method())")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout.split()
    assert out[0] == "1"
    assert out[1] == ("fork" if sys.platform == "linux" and sys.version_info < (3, 12) else "spawn")


def test_a_failing_sample_is_a_row_not_a_crash():
    results = run_all(math.sqrt, [4.0, -1.0], workers=1, progress=False)
    assert results[0] == 2.0 and isinstance(results[1], Failed) and "ValueError" in results[1].reason


@pytest.mark.slow  # a fit and a Monte Carlo through the commands (about 4.5 s of CPU)
def test_fit_and_montecarlo_commands_write_their_outputs(tmp_path):
    out = tmp_path / "fit"
    assert main(["fit", str(CROSSING), "--out", str(out), "--generations", "2", "--population", "3",
                 "--polish", "2", "--workers", "1", "--no-progress"]) == 0
    for name in ("best_fit.toml", "fit.json", "history.csv", "residuals.csv", "result.json", "trajectories.png"):
        assert (out / name).is_file(), name
    best = recon.load_scene(out / "best_fit.toml")  # the scene file as written, the fitted values changed
    source = recon.load_scene(CROSSING)
    assert best.evidence == source.evidence and best.unknowns == source.unknowns  # part of the case file
    report = json.loads((out / "fit.json").read_text())
    assert best.vehicle("a").speed == report["best"]["vehicles.a.speed"]
    assert [r["label"] for r in report["residuals"]] == ["a.rest", "b.rest"]
    mc = tmp_path / "mc"
    assert main(["montecarlo", str(CROSSING), "--samples", "6", "--out", str(mc), "--workers", "1", "--no-progress"]) == 0
    lines = (mc / "samples.csv").read_text().splitlines()
    assert len(lines) == 7 and lines[0].startswith("sample,vehicles.a.speed,vehicles.b.speed,a.rest_x")
    summary = json.loads((mc / "summary.json").read_text())
    assert summary["finished"] == 6 and not summary["interrupted"]
    assert (mc / "histograms.png").is_file() and (mc / "rest_positions.png").is_file()


@pytest.mark.parametrize("change, field", [
    ({"unknowns": {"vehicles.c.speed": [1.0, 2.0]}}, "unknowns.vehicles.c.speed"),  # issue 11: not --set
    ({"unknowns": {"vehicles.a.speed": {"gaussian": [1.0, 2.0]}}}, "unknowns.vehicles.a.speed"),
    ({"unknowns": {"vehicles.a.speed": [20.0, 2.0]}}, "unknowns.vehicles.a.speed"),
    ({"evidence": [{"vehicle": "z", "rest": [0.0, 0.0], "tolerance": 1.0}]}, "evidence[0].vehicle"),
    ({"evidence": [{"vehicle": "a", "rest": [0.0, 0.0]}]}, "evidence[0]"),
    ({"evidence": [{"vehicle": "a", "rest": [0.0, 0.0], "tolerance": 1.0, "delta_v": 3.0}]}, "evidence[0]"),
    ({"evidence": [{"vehicle": "a", "rest": [0.0, 0.0], "tolerence": 1.0}]}, "evidence[0].tolerence"),
])
def test_bad_evidence_and_unknowns_name_the_field(tmp_path, change, field):
    data = tomllib.loads(CROSSING.read_text())
    data.update(change)
    from recon.scene.toml_writer import dumps

    path = tmp_path / "bad.toml"
    path.write_text(dumps(data))
    with pytest.raises(SceneError) as info:
        Problem.from_file(path)
    assert info.value.field == field and str(info.value).count("\n") == 0


def test_after_impact_damage_can_be_an_unknown(tmp_path):
    """Issue 7's damage values are fit like any other: vehicles.b.after_impact.drag."""
    problem = _problem_with(tmp_path, **{"vehicles.b.after_impact.drag": [0.0, 0.3]})
    slow = evaluate(problem, {"vehicles.b.after_impact.drag": 0.0})
    fast = evaluate(problem, {"vehicles.b.after_impact.drag": 0.3})
    assert not slow.error and not fast.error
    assert fast.outputs["b.rest_y"] != slow.outputs["b.rest_y"]
