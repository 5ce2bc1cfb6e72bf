"""Do the bundled scenes give the same trajectories as another commit (issue 16: 1e-9 relative,
or each difference explained)?

For every scene in scenes/, against the base (``--base main``: a temporary git worktree):

* ``rel``: the largest relative difference over every trajectory sample of every vehicle
  (``|a - b| / max(|b|, 1)``), and the largest difference of a CG position [m] and of a
  heading [deg] between the two trees' samples at the same times;
* ``circles``: the same with the base's near-contact rule put back in this tree (bounding
  circles and the sum of the bodies' speeds): 0 says the contact rule is the only change;
* ``fine``: both trees with ``[simulation] dt`` set to ``[impact] dt`` (every step the impact
  step, so the contact rule chooses nothing): 0 says everything else is the same to the bit;
* ``run-out dt``: how far this tree's positions move when its whole run goes at the impact step
  (the size of the time-step effect that the new rule brings: the run-out after a separation
  goes on at the scene's ``dt`` once the outlines are a step's approach apart, where the base
  kept the impact step until the bounding circles parted; and the approach to a contact switches
  to the impact step later, so a contact may begin one impact step apart).

With ``--ricsac`` the RICSAC scenes (scenes/ricsac/) are compared too, with ``--impact-model
rigid`` every scene runs with that model, and ``--only-as-is`` leaves out the ``circles``,
``fine`` and ``run-out dt`` columns (issue 16's; a change that should move no number needs only
``rel``, ``pos`` and ``deg``, which must then be 0).

    python tools/compare_base.py [--base main] [--ricsac] [--impact-model rigid] [--only-as-is]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import load_average, open_trees  # noqa: E402

DUMP = r"""
import glob, json, os, sys
from dataclasses import replace
import recon
mode = sys.argv[1]
patterns = sys.argv[2].split(",") if len(sys.argv) > 2 else ["scenes/*.toml"]
model = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
if mode == "circles":  # the base's World.near_contact, as it was before issue 16
    import shapely
    from recon.simulation.engine import world as engine
    def near_contact(self, horizon):
        vehicles = self.vehicle_indices
        obstacles = {k: shapely.polygons(self.original_outlines[k]) for k in range(len(self.entities))
                     if self.obstacle[k]}
        for n, i in enumerate(vehicles):
            bi = self.bodies[i]
            own = 0.0 if self.at_rest[i] else bi.velocity.length + abs(bi.angular_velocity) * self.radii[i]
            for j in vehicles[n + 1:]:
                bj = self.bodies[j]
                reach = own + (0.0 if self.at_rest[j] else bj.velocity.length + abs(bj.angular_velocity) * self.radii[j])
                if (bi.position - bj.position).length - self.radii[i] - self.radii[j] <= reach * horizon + 0.01:
                    return True
            if own > 0.0:
                for polygon in obstacles.values():
                    if shapely.distance(polygon, shapely.Point(bi.position.x, bi.position.y)) - self.radii[i] \
                            <= own * horizon + 0.01:
                        return True
        return False
    engine.World.near_contact = near_contact
out = {}
for path in sorted(p for pattern in patterns for p in glob.glob(pattern)):
    scene = recon.load_scene(path)
    if mode == "fine":
        scene = replace(scene, simulation=replace(scene.simulation, dt=scene.impact.dt))
    result = recon.simulate(scene) if model is None else recon.simulate(scene, impact_model=model)
    out[os.path.basename(path)] = {"dt": [scene.impact.dt, scene.simulation.dt],
                                   "trajectories": {vid: v.trajectory for vid, v in result.vehicles.items()}}
print(json.dumps(out))
"""


def difference(a: dict, b: dict) -> tuple[float, float, float]:
    """(largest relative difference, largest position difference [m], largest heading difference
    [deg]) over the samples the two runs have at the same times."""
    rel = pos = head = 0.0
    for vid, rows in a.items():
        other = {round(r[0], 9): r for r in b.get(vid, [])}
        for ra in rows:
            rb = other.get(round(ra[0], 9))
            if rb is None:
                continue  # an event sample (an impact's start or end) at another time
            rel = max(rel, max(abs(x - y) / max(abs(y), 1.0) for x, y in zip(ra, rb)))
            pos = max(pos, ((ra[1] - rb[1]) ** 2 + (ra[2] - rb[2]) ** 2) ** 0.5)
            head = max(head, abs((ra[3] - rb[3] + 180.0) % 360.0 - 180.0))
    return rel, pos, head


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", metavar="REF|DIR", default="main", help="the commit or checkout to compare with")
    ap.add_argument("--ricsac", action="store_true", help="the RICSAC scenes (scenes/ricsac/) too")
    ap.add_argument("--impact-model", default="", help="run every scene with this impact model (e.g. rigid)")
    ap.add_argument("--only-as-is", action="store_true", help="only the rel, pos and deg columns")
    args = ap.parse_args()
    print(load_average())
    scenes = ",".join(["scenes/*.toml"] + (["scenes/ricsac/*.toml"] if args.ricsac else []))
    with open_trees(args.base) as (new, base):
        def run(tree, mode):  # type: ignore[no-untyped-def]
            if args.only_as_is and mode != "as_is":
                return ours if tree is new else theirs  # (the columns are not printed)
            return tree.json(DUMP, mode, scenes, args.impact_model)

        ours = theirs = None
        ours = run(new, "as_is")
        theirs = run(base, "as_is")
        circles, ours_fine, theirs_fine = run(new, "circles"), run(new, "fine"), run(base, "fine")
        print(f"trajectories against {base.label} (see the docstring for the columns):")
        print(f"{'scene':32s} {'dt imp/run ms':>13} | {'rel':>8} {'pos m':>8} {'deg':>8} | {'circles':>8} "
              f"{'fine':>8} | {'run-out dt: m':>13}")
        for name in sorted(theirs):
            if name not in ours:
                continue
            dt = ours[name]["dt"]
            rel, pos, head = difference(ours[name]["trajectories"], theirs[name]["trajectories"])
            back = difference(circles[name]["trajectories"], theirs[name]["trajectories"])[0]
            fine = difference(ours_fine[name]["trajectories"], theirs_fine[name]["trajectories"])[0]
            step = difference(ours[name]["trajectories"], ours_fine[name]["trajectories"])[1]
            if args.only_as_is:
                print(f"{name:32s} {dt[0] * 1e3:6.1f}/{dt[1] * 1e3:4.1f}  | {rel:8.2g} {pos:8.2g} {head:8.2g} |")
                continue
            print(f"{name:32s} {dt[0] * 1e3:6.1f}/{dt[1] * 1e3:4.1f}  | {rel:8.2g} {pos:8.2g} {head:8.2g} | "
                  f"{back:8.2g} {fine:8.2g} | {step:13.2g}")
    print(load_average())


if __name__ == "__main__":
    main()
