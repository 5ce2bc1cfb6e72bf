"""Speed of the impact solve on the paper's Table 1 scene, and what the pymunk glue costs.

For dt = 5, 1 and 0.5 ms: the time per impact step through the pymunk engine (``World.step``,
the vehicles without wheels, as in the pure solve) and through the pure functions alone
(``recon.simulation.impact.reference.solve_impact``), best of ``--repeat`` rounds (engine and
pure in turn in each), and their ratio; and a whole ``recon.simulate`` to the end of the impact
(wheels and all). Each figure is the wall time and, beside it, the process's CPU time (which a
busy machine inflates less). With ``--base REF`` (a commit, e.g. ``5d7c70f``, in a temporary git
worktree, or a checkout) the same measurement runs in that tree too, by turns with this one
(``--rounds`` times each, the best kept), and the ratios are printed (issue 25's goal: the step
at dt = 1 ms five times faster). Then the post-impact velocities at several interface
resolutions, to show that the geometry is not coarsened until the answer moves.

    python tools/bench_impact.py [--repeat 10] [--rounds 3] [--base 5d7c70f]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import add_argument, load_average, open_trees  # noqa: E402

#: the measurement, run in this tree and in the base (whose modules may sit where they sat
#: before the re-layout of issue 26)
SCRIPT = r"""
import json, math, sys, time
from dataclasses import replace
import numpy as np
import recon
from recon.impact import IncrementalImpact, Participant
try:  # the layout of issue 26
    from recon.simulation.engine.world import World
    from recon.simulation.impact.reference import solve_impact
except ImportError:  # a base from before it
    from recon.engine.world import World
    from recon.impact.reference import solve_impact
repeat = int(sys.argv[1])
paper = recon.load_scene("scenes/paper_table1.toml")


def participants(scene):
    return [Participant(v.id, v.mass, v.yaw_inertia, v.stiffness, np.array(v.position), v.heading,
                        np.array(v.velocity), v.yaw_rate, np.array(v.outline))
            for v in sorted(scene.vehicles, key=lambda v: v.id)]


def engine_world(scene):  # the vehicles without wheels, as in the pure solve: the same solve
    free = [replace(v, chassis=None, after_impact=None) for v in scene.vehicles]
    return World(free, IncrementalImpact(mu=scene.impact.mu, interface_points=scene.impact.interface_points),
                 scene.impact.max_duration, scene.road, {})


out = {}
for dt in (5e-3, 1e-3, 5e-4):
    s = paper.with_impact(dt=dt)
    recon.simulate(s, stop_after_impact=True)  # warm: compiled kernels loaded, caches filled
    best = {k: math.inf for k in ("engine", "pure", "simulate", "engine_cpu", "pure_cpu", "simulate_cpu")}
    steps = None
    model = IncrementalImpact(mu=s.impact.mu, interface_points=s.impact.interface_points)
    a, b = participants(s)
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        result = recon.simulate(s, stop_after_impact=True)
        t1, c1 = time.perf_counter(), time.process_time()
        steps = result.impacts[0].steps
        world = engine_world(s)  # (building the pymunk space is set-up, not the impact solve)
        t2, c2 = time.perf_counter(), time.process_time()
        for _ in range(steps + 1):  # the impact's steps and the one that finds the separation
            world.step(dt)
        t3, c3 = time.perf_counter(), time.process_time()
        solve_impact(model, a, b, dt)
        t4, c4 = time.perf_counter(), time.process_time()
        for key, wall, cpu in (("simulate", t1 - t0, c1 - c0), ("engine", t3 - t2, c3 - c2), ("pure", t4 - t3, c4 - c3)):
            best[key] = min(best[key], wall)
            best[key + "_cpu"] = min(best[key + "_cpu"], cpu)
    out[f"{dt * 1e3:g}"] = dict(best, steps=steps)
print(json.dumps(out))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=3, help="runs of the measurement per tree, by turns (best kept)")
    ap.add_argument("--no-resolution", action="store_true", help="leave out the interface-resolution table")
    add_argument(ap)
    args = ap.parse_args()
    print(load_average())
    with open_trees(args.base) as (new, base):
        trees = [t for t in (new, base) if t is not None]
        results: dict = {t.label: None for t in trees}
        for _ in range(args.rounds):
            for tree in trees:
                got = tree.json(SCRIPT, str(args.repeat))
                old = results[tree.label]
                results[tree.label] = got if old is None else {
                    dt: {k: (min(v, got[dt][k]) if k != "steps" else v) for k, v in row.items()}
                    for dt, row in old.items()}
    print(f"paper scene, incremental model, best of {args.repeat} x {args.rounds} rounds; per impact step, "
          f"wall [CPU] in us")
    print("engine: the impact's steps through World.step (pymunk bodies, collision handler, impulses; no wheels);")
    print("pure: the same steps through recon.simulation.impact.reference.solve_impact (no pymunk);")
    print("simulate: recon.simulate to the end of the impact (wheels and all), the whole run in ms")
    for label, r in results.items():
        print(f"{label}:")
        print(f"  {'dt [ms]':>8} {'steps':>6} {'engine':>16} {'pure':>16} {'engine/pure':>12} {'simulate [ms]':>16}")
        for dt, m in r.items():
            n = m["steps"]
            print(f"  {dt:>8} {n:6d} {m['engine'] / n * 1e6:7.1f} [{m['engine_cpu'] / n * 1e6:6.1f}] "
                  f"{m['pure'] / n * 1e6:7.1f} [{m['pure_cpu'] / n * 1e6:6.1f}] {m['engine'] / m['pure']:12.3f} "
                  f"{m['simulate'] * 1e3:7.2f} [{m['simulate_cpu'] * 1e3:6.2f}]")
    if base is not None:
        a, b = results[new.label], results[base.label]
        print(f"speed-up against {base.label} (wall [CPU]):")
        for dt in a:
            print(f"  dt {dt} ms: engine {b[dt]['engine'] / a[dt]['engine']:.1f}x "
                  f"[{b[dt]['engine_cpu'] / a[dt]['engine_cpu']:.1f}x], pure {b[dt]['pure'] / a[dt]['pure']:.1f}x "
                  f"[{b[dt]['pure_cpu'] / a[dt]['pure_cpu']:.1f}x], simulate "
                  f"{b[dt]['simulate'] / a[dt]['simulate']:.1f}x [{b[dt]['simulate_cpu'] / a[dt]['simulate_cpu']:.1f}x]")
    print(load_average())
    if not args.no_resolution:
        resolution()


def resolution() -> None:
    """The post-impact velocities at several interface resolutions (dt = 1 ms), in this tree."""
    import numpy as np

    import recon
    from recon.impact import IncrementalImpact, Participant
    from recon.simulation.impact import crush
    from recon.simulation.impact.reference import solve_impact

    scene = recon.load_scene(Path(__file__).resolve().parents[1] / "scenes" / "paper_table1.toml")
    a, b = (Participant(v.id, v.mass, v.yaw_inertia, v.stiffness, np.array(v.position), v.heading,
                        np.array(v.velocity), v.yaw_rate, np.array(v.outline))
            for v in sorted(scene.vehicles, key=lambda v: v.id))
    print("\npost-impact velocities against the interface resolution (dt = 1 ms)")
    rows = []
    for points in (8, 16, 32):
        for tol in (0.05, 0.1, 0.2):
            for kept in (0.5, 1.0, 2.0):
                model = IncrementalImpact(mu=scene.impact.mu, interface_points=points,
                                          interface_tolerance=tol, kept_tolerance=kept)
                a2, b2, _ = solve_impact(model, a, b, 1e-3)
                v = np.array([a2.velocity[0], a2.velocity[1], math.degrees(a2.yaw_rate),
                              b2.velocity[0], b2.velocity[1], math.degrees(b2.yaw_rate)])
                rows.append((points, tol, kept, v))
    base = next(v for p, t, k, v in rows if (p, t, k) == (16, crush.INTERFACE_TOLERANCE, crush.KEPT_TOLERANCE))
    print(f"{'points':>6} {'tol':>5} {'kept':>5}  v1 vx, vy, yaw [deg/s] | v2 vx, vy, yaw   max rel. change")
    worst = 0.0
    for points, tol, kept, v in rows:
        rel = float(np.max(np.abs(v - base) / np.maximum(np.abs(base), 1e-9)))
        worst = max(worst, rel)
        print(f"{points:6d} {tol:5.2f} {kept:5.1f}  " + " ".join(f"{x:8.3f}" for x in v) + f"   {rel * 100:6.2f} %")
    print(f"largest change against the defaults: {worst * 100:.2f} %")


if __name__ == "__main__":
    main()
