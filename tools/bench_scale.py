"""How the cost of a run grows with the number of vehicles.

(a) Spread out: each vehicle drives in its own lane, 10 m from the next, braking gently, never
touching. (b) With ``--pile-up``, also a pile-up: all in one lane 6.5 m apart, the leader braking
hard so that every car runs into the one ahead. For 2, 5, 10, 20 and 40 vehicles: the multiple
of real time (best of ``--repeat``), the cost per simulated second and per vehicle, and how
that per-vehicle cost changes from 10 to 40 vehicles (issue 16's goals: >= 40x real time at 20
vehicles spread out; the per-vehicle cost flat within 1.5x from 10 to 40).

With ``--base main`` the same script runs in that commit too, by turns, side by side.

    python tools/bench_scale.py [--repeat 3] [--duration 3] [--pile-up] [--base main]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import add_argument, load_average, open_trees  # noqa: E402

COUNTS = (2, 5, 10, 20, 40)

SCRIPT = r"""
import json, sys, time
import recon
from recon.scene import scene_from_dict
repeat, duration, kinds = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3].split(",")
counts = [int(c) for c in sys.argv[4].split(",")]

def car(vid, x, y, speed, brake):
    return {"id": vid, "mass": 1500.0, "yaw_inertia": 2500.0, "length": 4.5, "width": 1.8,
            "stiffness": 350e3, "position": [x, y], "heading_deg": 0.0, "speed": speed,
            "wheelbase": 2.7, "track_front": 1.55, "track_rear": 1.55, "wheels": brake}

def scene(n, kind):
    if kind == "spread":
        vehicles = [car(f"v{k:02d}", 0.0, 10.0 * k, 15.0, 0.2) for k in range(n)]
    else:
        vehicles = [car(f"v{k:02d}", -6.5 * k, 0.0, 15.0, 1.0 if k == 0 else 0.0) for k in range(n)]
    return scene_from_dict({"scene": {"name": f"{kind}{n}"}, "impact": {"dt": 0.002},
                            "simulation": {"duration": duration, "stop_at_rest": False},
                            "road": {"mu": 0.8}, "vehicles": vehicles})

out = {}
for kind in kinds:
    for n in counts:
        s = scene(n, kind)
        recon.simulate(s)
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            result = recon.simulate(s)
            best = min(best, time.perf_counter() - t0)
        out[f"{kind}:{n}"] = {"best": best, "impacts": len(result.impacts)}
print(json.dumps(out))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=2, help="runs of the script per tree, by turns (best kept)")
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--pile-up", action="store_true", help="the pile-up too (slow: impact-bound)")
    add_argument(ap)
    args = ap.parse_args()
    kinds = ["spread"] + (["pile-up"] if args.pile_up else [])
    print(load_average())
    with open_trees(args.base) as (new, base):
        trees = [t for t in (new, base) if t is not None]
        best: dict = {t.label: {} for t in trees}
        for _ in range(args.rounds):
            for tree in trees:
                got = tree.json(SCRIPT, str(args.repeat), str(args.duration), ",".join(kinds),
                                ",".join(map(str, COUNTS)))
                for key, m in got.items():
                    old = best[tree.label].get(key)
                    if old is None or m["best"] < old["best"]:
                        best[tree.label][key] = m
        for kind in kinds:
            print(f"{kind}: {args.duration:g} s simulated, best of {args.repeat} x {args.rounds}")
            header = f"{'vehicles':>9}" + "".join(f" | {t.label[:24]:>24}: x real  ms/s/veh" for t in trees)
            print(header)
            for n in COUNTS:
                row = f"{n:9d}"
                for t in trees:
                    m = best[t.label][f"{kind}:{n}"]
                    row += f" | {'':>24}  {args.duration / m['best']:7.1f} {m['best'] / args.duration * 1e3 / n:8.2f}"
                print(row)
            for t in trees:
                per = {n: best[t.label][f"{kind}:{n}"]["best"] / n for n in (10, 40)}
                print(f"  {t.label}: per-vehicle cost at 40 vehicles / at 10 = {per[40] / per[10]:.2f}")
        if base is not None:
            for kind in kinds:
                ratio = best[base.label][f"{kind}:20"]["best"] / best[new.label][f"{kind}:20"]["best"]
                print(f"speed-up at 20 vehicles, {kind}: {ratio:.1f}x")
    print(load_average())


if __name__ == "__main__":
    main()
