"""What a plugin tire or impact model costs against the built-in ones (README, "What a run costs").

* Tire models: one engine step (``World.step``) of ``--vehicles`` cars far apart, each with the
  built-in ``linear`` model (the compiled tire phase), with a trivial model of another package
  (a linear cornering force through the Python seam: its vehicle's ``velocity_func`` and
  ``wheel_forces``), and without wheels (pymunk's bare step); the tire phase's cost per vehicle
  and step is the difference to the bare step, divided by the vehicles.
* Impact models: the paper's pair through ``World.step`` at dt = 1 ms with the built-in
  ``incremental`` model, and with a trivial plugin model (a fixed small impulse, no crush): the
  engine's seam per impact step (participants, impulse, records), whatever the model, and the
  built-in model's own solve on top of it.

CPU time of this thread (``time.thread_time``: a busy machine's other processes count less than
in wall time), best of ``--repeat`` rounds, the variants by turns.

    python tools/bench_plugins.py [--repeat 7] [--vehicles 4]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import recon  # noqa: E402
from baseline import load_average  # noqa: E402
from recon.impact import ImpactStep, IncrementalImpact  # noqa: E402
from recon.simulation.engine.world import World  # noqa: E402
from recon.tires import TireForce, get_tire_model  # noqa: E402

PAPER = Path(__file__).resolve().parents[1] / "scenes" / "paper_table1.toml"


class PluginTire:
    """A tire model from another package: a linear cornering force, capped at mu Fz."""

    name = "plugin_linear"

    def force(self, slip_angle: float, slip_ratio: float, normal_load: float, mu: float) -> TireForce:
        limit = mu * normal_load
        return TireForce(0.0, -max(-limit, min(limit, 16.0 * normal_load * math.tan(slip_angle))))


class PluginImpact:
    """An impact model from another package: a fixed small impulse along +x every step, no crush."""

    name = "plugin_impulse"

    def start(self, a, b):  # type: ignore[no-untyped-def]
        return None

    def step(self, state, a, b, dt):  # type: ignore[no-untyped-def]
        point = 0.5 * (a.position + b.position)
        return ImpactStep(contact=True, finished=False, impulse=np.array([1e-6, 0.0]), point=point,
                          plane_angle=0.0, normal_force=1.0, approach_speed=5.0, compressing=True)


def per_step(build, steps: int, dt: float) -> float:  # type: ignore[no-untyped-def]
    world = build()
    t0 = time.thread_time()
    for _ in range(steps):
        world.step(dt)
    return (time.thread_time() - t0) / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--vehicles", type=int, default=4)
    args = ap.parse_args()
    print(load_average())
    paper = recon.load_scene(PAPER)
    template = paper.vehicles[0]
    cars = [replace(template, id=f"car{k}", position=(60.0 * k, 0.0)) for k in range(args.vehicles)]
    tires = {
        "built-in linear (compiled tire phase)": {c.id: get_tire_model("linear") for c in cars},
        "plugin (Python seam)": {c.id: PluginTire() for c in cars},
    }
    bare = [replace(c, chassis=None) for c in cars]
    builds = {label: (lambda t=t: World(cars, IncrementalImpact(), 0.5, paper.road, t)) for label, t in tires.items()}
    builds["no wheels (pymunk's bare step)"] = lambda: World(bare, IncrementalImpact(), 0.5, paper.road, {})
    best = {label: math.inf for label in builds}
    for _ in range(args.repeat):
        for label, build in builds.items():
            best[label] = min(best[label], per_step(build, 400, 0.005))
    floor = best["no wheels (pymunk's bare step)"]
    print(f"\none engine step of {args.vehicles} cars far apart (CPU time, best of {args.repeat}):")
    for label, t in best.items():
        extra = "" if t is floor else f"  -> tire phase {(t - floor) / args.vehicles * 1e6:5.1f} us per vehicle-step"
        print(f"  {label:40s} {t * 1e6:7.1f} us{extra}")

    s = paper.with_impact(dt=1e-3)
    free = [replace(v, chassis=None, after_impact=None) for v in s.vehicles]
    steps = recon.simulate(s, stop_after_impact=True).impacts[0].steps
    models = {"built-in incremental": lambda: IncrementalImpact(mu=s.impact.mu,
                                                                interface_points=s.impact.interface_points),
              "plugin (trivial step)": PluginImpact}
    worlds = {label: (lambda m=m: World(free, m(), 10.0, s.road, {})) for label, m in models.items()}
    best = {label: math.inf for label in worlds}
    for _ in range(args.repeat):
        for label, build in worlds.items():
            best[label] = min(best[label], per_step(build, steps + 1, 1e-3))
    seam = best["plugin (trivial step)"]
    print(f"\nthe paper's impact at dt = 1 ms through World.step ({steps} steps, no wheels; CPU time):")
    for label, t in best.items():
        print(f"  {label:40s} {t * 1e6:7.1f} us per step")
    print(f"  the engine's seam (participants, impulse, records) ~{seam * 1e6:.0f} us per impact step whatever the "
          f"model; the built-in model's own solve ~{(best['built-in incremental'] - seam) * 1e6:.0f} us on top")
    print(load_average())


if __name__ == "__main__":
    main()
