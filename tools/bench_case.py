"""Issue 25's figures, a casework scene end to end, against a pinned base commit, side by side.

Each figure is measured in this tree and in the base (``--base``, default 5d7c70f: the code
before issue 25, laid out before issue 26, so the measurement script imports by the old paths
there), by turns in one run, each the best of several; the ratios (base / now) are what count,
on a shared machine the absolute times are not. Every figure is printed with the load average
seen when it was measured.

Figures (the scene files are this tree's, the same for both):

* ``recon.simulate`` of ``scenes/intersection_case.toml``, warm (best of ``--repeat``);
* its pre-impact phase alone (``plan_pre_impact``; and how far the two trees' start states lie
  apart: the same answer within 1e-9 m is the goal);
* the incremental impact step, paper scene, dt 1 ms, through the engine (``World.step`` of
  the pair without wheels, as ``tools/bench_impact.py`` measures it; per step);
* ``recon fit scenes/fit_crossing.toml`` end to end (a fresh process, every core);
* ``--samples`` (1000) Monte Carlo samples of intersection_case, both speeds uniform within
  +-10 %, rest evidence of both vehicles (their rest in the nominal run, 0.5 m), 2 workers;
* the overhead of one trial outside ``simulate`` (apply the unknowns, validate, score): a
  trial of that problem with ``simulate`` replaced by one that hands back a finished result;
* the paper scene as it is (2 s), warm, and its multiple of real time.

``--clock cpu`` times the in-process figures in the measuring thread's CPU time: on a machine
that other work loads, wall times swing by tens of per cent between turns, CPU times less.

    python tools/bench_case.py [--base 5d7c70f] [--repeat 5] [--rounds 2] [--samples 1000]
                               [--base-samples 100] [--skip fit,montecarlo]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import ROOT, add_argument, load_average, open_trees  # noqa: E402

BASE = "5d7c70f"
CASE = ROOT / "scenes" / "intersection_case.toml"
PAPER = ROOT / "scenes" / "paper_table1.toml"
FIT = ROOT / "scenes" / "fit_crossing.toml"

#: (key, label, unit, goal as a ratio base / now, or None; a limit in the figure's own unit)
FIGURES = (
    ("simulate_case", "simulate intersection_case, warm", "ms", 10.0, None),
    ("pre_impact", "  its pre-impact phase alone", "ms", 20.0, None),
    ("impact_step", "incremental impact step (paper, dt 1 ms)", "us", 5.0, 50.0),
    ("fit", "recon fit fit_crossing.toml, end to end", "s", 3.0, None),
    ("montecarlo", "Monte Carlo intersection_case, 2 workers", "s", None, 60.0),
    ("trial_overhead", "one trial outside simulate", "ms", None, 2.0),
    ("paper", "paper scene as it is (2 s)", "ms", 2.0, None),
)

#: one round of the in-process figures, in the tree it runs in
SCRIPT = r"""
import json, math, os, sys, time
from pathlib import Path
import recon
case_path, paper_path, repeat, which = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4].split(",")
clock = time.thread_time if os.environ.get("BENCH_CLOCK") == "cpu" else time.perf_counter
try:  # the layout of issue 26
    from recon.simulation.loop import tire_models_of
    from recon.simulation.pre_impact import plan_pre_impact
except ImportError:  # a base from before it
    from recon.simulation import tire_models_of
    from recon.pre_impact import plan_pre_impact
out = {}

def load():
    one, five, fifteen = os.getloadavg()
    return [one, five, fifteen]

def best(fn, n):
    fn()  # warm
    b = math.inf
    for _ in range(n):
        t0 = clock(); fn(); b = min(b, clock() - t0)
    return b

case = recon.load_scene(case_path)
if "simulate_case" in which:
    out["simulate_case"] = [best(lambda: recon.simulate(case), repeat) * 1e3, load()]
if "pre_impact" in which:
    tires = tire_models_of(case, None)
    sim = case.simulation
    plan = plan_pre_impact(case, tires, dt=sim.dt, interval=sim.output_interval)
    out["pre_impact"] = [best(lambda: plan_pre_impact(case, tires, dt=sim.dt, interval=sim.output_interval),
                              repeat) * 1e3, load()]
    out["pre_impact:starts"] = {vid: list(s) for vid, s in plan.starts.items()}
if "impact_step" in which:
    from dataclasses import replace
    from recon.impact import IncrementalImpact
    try:
        from recon.simulation.engine.world import World
    except ImportError:  # a base from before issue 26's layout
        from recon.engine.world import World
    s = recon.load_scene(paper_path).with_impact(dt=1e-3)
    steps = recon.simulate(s, stop_after_impact=True).impacts[0].steps
    free = [replace(v, chassis=None, after_impact=None) for v in s.vehicles]  # no wheels: the pure solve's
    b = math.inf
    for _ in range(2 * repeat + 1):
        world = World(free, IncrementalImpact(mu=s.impact.mu, interface_points=s.impact.interface_points),
                      s.impact.max_duration, s.road, {})
        t0 = clock()
        for _ in range(steps + 1):  # the impact's steps and the one that finds the separation
            world.step(1e-3)
        b = min(b, clock() - t0)
    out["impact_step"] = [b / steps * 1e6, load()]
if "paper" in which:
    paper = recon.load_scene(paper_path)
    out["paper"] = [best(lambda: recon.simulate(paper), 3 * repeat) * 1e3, load()]
    out["paper:simulated"] = paper.simulation.duration
if "trial_overhead" in which:
    import numpy as np
    problem_path = sys.argv[5]
    try:
        from recon.analysis import reconstruct as R
        import recon.result.run as sim_module
    except ImportError:
        from recon import reconstruct as R
        import recon.simulation as sim_module
    problem = R.Problem.from_file(problem_path)
    rng = np.random.default_rng(3)
    draws = [{u.name: float(c) for u, c in zip(problem.unknowns, col)}
             for col in zip(*[u.sample(rng, 4 * repeat + 1) for u in problem.unknowns])]
    finished = recon.simulate(problem.scene(draws[0]))
    calls = [0]
    def fake(scene, **kw):
        calls[0] += 1
        return finished
    real = sim_module.simulate
    patched = [m for m in (sim_module, R) if getattr(m, "simulate", None) is real]
    for m in patched:
        m.simulate = fake
    try:
        b = math.inf
        for d in draws:
            t0 = clock(); trial = R.evaluate(problem, d); b = min(b, clock() - t0)
            assert not trial.error, trial.error
    finally:
        for m in patched:
            m.simulate = real
    assert calls[0] == len(draws), "the trial did not go through the replaced simulate"
    out["trial_overhead"] = [b * 1e3, load()]
print(json.dumps(out))
"""

#: ``--samples`` Monte Carlo samples of the problem, 2 workers, in the tree it runs in
MONTECARLO = r"""
import json, os, sys, time
try:
    from recon.analysis.reconstruct import Problem, montecarlo
except ImportError:
    from recon.reconstruct import Problem, montecarlo
problem = Problem.from_file(sys.argv[1])
montecarlo(problem, 2, seed=1, progress=False, workers=1)  # kernels loaded before the fork
t0 = time.perf_counter()
trials = montecarlo(problem, int(sys.argv[2]), seed=1, progress=False, workers=2)
elapsed = time.perf_counter() - t0
print(json.dumps({"montecarlo": [elapsed, list(os.getloadavg())],
                  "montecarlo:failed": sum(1 for t in trials if t is None or t.error),
                  "montecarlo:consistent": sum(1 for t in trials if t is not None and t.consistent)}))
"""

#: the problem file: intersection_case with both speeds unknown (+-10 %) and rest evidence
PROBLEM = r"""
import sys
import recon
try:
    from recon.scene.document import read_document
except ImportError:
    from recon.scene.overrides import read_document
from recon.scene.toml_writer import dumps
case, target = sys.argv[1], sys.argv[2]
scene = recon.load_scene(case)
result = recon.simulate(scene)
data, _ = read_document(case)
data["unknowns"] = {f"vehicles.{v.id}.speed": [0.9 * v.speed, 1.1 * v.speed] for v in scene.vehicles}
data["evidence"] = [{"vehicle": vid, "rest": [round(v.final["x"], 2), round(v.final["y"], 2)], "tolerance": 0.5}
                    for vid, v in sorted(result.vehicles.items())]
open(target, "w").write(dumps(data))
"""


def timed_fit(tree, out: str) -> list:  # type: ignore[no-untyped-def]
    """Wall time of ``recon fit fit_crossing.toml`` in a fresh process of ``tree``, and the load."""
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "recon", "fit", str(FIT), "--out", out, "--no-progress"],
                          env=tree.env(), cwd=tree.path, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{tree.label}: recon fit: {done.stderr[-2000:]}")
    return [elapsed, list(os.getloadavg())]


def keep_best(store: dict, got: dict) -> None:
    for key, value in got.items():
        if key in dict.fromkeys(k for k, *_ in FIGURES) and isinstance(value, list):
            if key not in store or value[0] < store[key][0]:
                store[key] = value
        else:
            store[key] = value


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5, help="repeats inside one round (best kept)")
    ap.add_argument("--rounds", type=int, default=2, help="rounds, the trees by turns (best kept)")
    ap.add_argument("--samples", type=int, default=1000, help="Monte Carlo samples")
    ap.add_argument("--base-samples", type=int, default=None,
                    help="Monte Carlo samples in the base (default --samples); fewer: its time is scaled to "
                         "--samples in proportion and the table says so (the goal is this tree's time)")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="the in-process figures in wall time or in this thread's CPU time (time.thread_time: "
                         "on a loaded machine the other processes' share counts less); fit and Monte Carlo "
                         "are wall time (several processes)")
    ap.add_argument("--skip", default="", help="figures to leave out, comma separated (e.g. fit,montecarlo)")
    add_argument(ap)
    ap.set_defaults(base=BASE)
    args = ap.parse_args()
    skip = {s for s in args.skip.split(",") if s}
    os.environ["BENCH_CLOCK"] = args.clock  # the trees' measuring processes inherit it
    inprocess = [k for k in ("simulate_case", "pre_impact", "impact_step", "paper", "trial_overhead") if k not in skip]
    print(load_average())
    with open_trees(args.base) as (new, base), tempfile.TemporaryDirectory() as tmp:
        trees = [t for t in (new, base) if t is not None]
        problem = str(Path(tmp) / "intersection_problem.toml")
        new.python(PROBLEM, str(CASE), problem)
        got: dict = {t.label: {} for t in trees}
        for r in range(args.rounds):
            for tree in trees:
                if inprocess:
                    keep_best(got[tree.label], tree.json(SCRIPT, str(CASE), str(PAPER), str(args.repeat),
                                                         ",".join(inprocess), problem))
                if "fit" not in skip:
                    keep_best(got[tree.label], {"fit": timed_fit(tree, str(Path(tmp) / f"fit-{r}"))})
                if "montecarlo" not in skip and r == 0:  # minutes at the base: once
                    n = args.samples if tree is new or args.base_samples is None else args.base_samples
                    mc = tree.json(MONTECARLO, problem, str(n))
                    mc["montecarlo:samples"] = n
                    mc["montecarlo"][0] *= args.samples / n
                    keep_best(got[tree.label], mc)
        table(got, new, base, args)
    print(load_average())


def table(got: dict, new, base, args) -> None:  # type: ignore[no-untyped-def]
    a = got[new.label]
    b = got[base.label] if base is not None else {}
    print(f"\n{'figure':44} {'base':>12} {'now':>12} {'ratio':>8}  {'goal':14} {'met':4} load (1 min) base / now")
    for key, label, unit, goal_ratio, limit in FIGURES:
        if key not in a:
            continue
        now, load_now = a[key]
        then, load_then = b.get(key, (None, None))
        ratio = then / now if then else None
        goals = []
        met = []
        if goal_ratio is not None:
            goals.append(f">= {goal_ratio:g}x")
            if ratio is not None:
                met.append(ratio >= goal_ratio)
        if limit is not None:
            goals.append(f"<= {limit:g} {unit}")
            met.append(now <= limit)
        print(f"{label:44} {_num(then, unit):>12} {_num(now, unit):>12} "
              f"{(f'{ratio:.1f}x' if ratio else '-'):>8}  {' & '.join(goals):14} "
              f"{('yes' if met and all(met) else 'no' if met else '-'):4} "
              f"{(f'{load_then[0]:.2f}' if load_then else '-')} / {load_now[0]:.2f}")
    if "paper" in a:
        sim = a["paper:simulated"]
        line = f"paper scene: {sim / (a['paper'][0] / 1e3):.0f}x real time now"
        if "paper" in b:
            line += f", {sim / (b['paper'][0] / 1e3):.0f}x at the base"
        print(line)
    if "pre_impact:starts" in a and "pre_impact:starts" in b:
        worst = max(max(abs(p - q) for p, q in zip(a["pre_impact:starts"][vid][:2], b["pre_impact:starts"][vid][:2]))
                    for vid in a["pre_impact:starts"])
        print(f"pre-impact start states, this tree against the base: {worst:.3g} m apart at most")
    for tree_label, r in got.items():
        if "montecarlo:failed" in r:
            n = r["montecarlo:samples"]
            scaled = f" (its time scaled to {args.samples} samples)" if n != args.samples else ""
            print(f"{tree_label}: {n} Monte Carlo samples{scaled}, {r['montecarlo:failed']} failed, "
                  f"{r['montecarlo:consistent']} consistent with the evidence")


def _num(value: float | None, unit: str) -> str:
    if value is None:
        return "-"
    return f"{value:.3g} {unit}" if value < 100 else f"{value:.0f} {unit}"


if __name__ == "__main__":
    main()
