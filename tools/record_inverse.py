"""The goals of issue 23 (recon validate --inverse) measured on scenes/ricsac, and their record.

    python tools/record_inverse.py DIR...            # the goals table of these runs' folders
    python tools/record_inverse.py DIR... --record   # also rewrite scenes/ricsac/inverse_expected.json
    python tools/record_inverse.py --grid ricsac03 ricsac04 ricsac05 --grid-out DIR   # one-speed tests by grid

Each DIR is the ``--out`` folder of one ``recon validate --inverse`` run (one or more tests, one
evidence set; the settings are the run's own and are recorded as given with ``--settings``). The
posteriors are too costly to run in CI (minutes per test on a 2-core machine), so the record
holds two things:

* ``measured``: the scores of the folders given, per evidence set (``all``, ``damage``): the
  rows of inverse.csv, inverse_summary.json's groups, the seconds each test took: what the
  report quotes, never recomputed by a test;
* ``grid``: the same scores of one-speed tests computed by the grid posterior (``--grid``:
  written to ``--grid-out``/EVIDENCE in the folders' format, then given as DIRs like the
  others), a check of the sampler where both ran and a cheap measurement where it did not;
* ``EVIDENCE/combined``: every test once, the sampler's scores where it ran, else the grid's;
* ``guard``: the scores of the grid posterior (:func:`recon.analysis.inverse.grid_posterior`,
  an exact quadrature of the same posterior, no sampler) of the one-speed tests ``GUARD_TESTS``
  with the evidence ``all``, computed here; ``tests/test_inverse_scores.py`` computes them again
  and fails when any is worse than recorded by more than its slack.

The record is updated on purpose only, never by the tests.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SUITE = ROOT / "scenes" / "ricsac"
RECORD = SUITE / "inverse_expected.json"
#: the front-to-rear tests (the struck car stood: one speed): the guard's grid posteriors
GUARD_TESTS = ("ricsac03", "ricsac04")
#: {metric: (worse, slack)} of the guard (inverse_summary.json's ``all`` group)
GUARD_METRICS = {"mean_abs_relative_error_pct": ("higher", 1.0), "covered": ("lower", 0),
                 "mean_width_pct": ("higher", 3.0)}
#: the guard's grid (cheaper than grid_posterior's defaults: the CI budget is a minute)
GUARD_GRID = {"coarse": 30, "fine": 0.1}


def read_folder(folder: Path) -> tuple[str, list, dict]:
    """(evidence set, rows, inverse_summary.json) of one recon validate --inverse folder."""
    from recon.analysis.inverse import InverseRow

    summary = json.loads((folder / "inverse_summary.json").read_text(encoding="utf-8"))
    rows = []
    with (folder / "inverse.csv").open(encoding="utf-8") as fh:
        for r in csv.DictReader(fh):
            def num(key: str) -> float | None:
                return float(r[key]) if r[key] else None

            rows.append(InverseRow(r["scene"], r["vehicle"], r["role"], float(r["measured_speed"]), num("median"),
                                   num("q05"), num("q95"), r["converged"] == "true"))
    return summary["evidence"], rows, summary


def _cpu() -> float:
    from recon.analysis.inverse import _cpu_seconds

    return _cpu_seconds()


def write_grid_folder(names: list[str], evidence: str, out: Path, workers: int | None = None) -> None:
    """The grid posteriors of these one-speed tests as a recon validate --inverse folder
    (inverse.csv, inverse_summary.json with ``"method": "grid"``)."""
    from recon.analysis.inverse import grid_scene, inverse_csv, inverse_summary

    rows, scenes = [], {}
    for name in names:
        start, cpu = time.perf_counter(), _cpu()
        rows.append(grid_scene(SUITE / f"{name}.toml", evidence, workers=workers))
        scenes[name] = {"seconds": time.perf_counter() - start, "cpu_seconds": _cpu() - cpu, "converged": True,
                        "converged_reason": "grid quadrature (no chain)"}
        r = rows[-1]
        print(f"grid {evidence} {name}: {r.vehicle} median {r.median:.3f} [{r.q05:.3f}, {r.q95:.3f}] m/s against "
              f"{r.measured_speed} ({scenes[name]['seconds']:.0f} s)", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "inverse.csv").write_text(inverse_csv(rows), encoding="utf-8")
    summary = {**inverse_summary(rows, evidence, scenes), "method": "grid"}
    (out / "inverse_summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")


def measured(folders: list[Path]) -> dict:
    """Per evidence set (``EVIDENCE`` for the sampler's folders, ``EVIDENCE/grid`` for the grid's):
    the rows, the summary over all of them, the seconds per test."""
    from recon.analysis.inverse import inverse_summary

    by_set: dict = {}
    for folder in folders:
        evidence, rows, summary = read_folder(folder)
        key = f"{evidence}/grid" if summary.get("method") == "grid" else evidence
        entry = by_set.setdefault(key, {"rows": [], "scenes": {}})
        entry["rows"] += rows
        entry["scenes"].update(summary.get("scenes", {}))
    for evidence in sorted({k.split("/")[0] for k in by_set}):
        sampler, grid = by_set.get(evidence), by_set.get(f"{evidence}/grid")
        if sampler and grid:  # every test once: the sampler's where it ran, else the grid's
            ran = {r.scene for r in sampler["rows"]}
            extra = [r for r in grid["rows"] if r.scene not in ran]
            if extra:
                by_set[f"{evidence}/combined"] = {
                    "rows": sampler["rows"] + extra,
                    "scenes": {**{k: v for k, v in grid["scenes"].items() if k not in ran}, **sampler["scenes"]}}
    out = {}
    for key, entry in sorted(by_set.items()):
        evidence = key.split("/")[0]
        s = inverse_summary(entry["rows"], evidence, entry["scenes"])
        s["method"] = key.split("/")[1] if "/" in key else "sampler"
        seconds = [v["seconds"] for v in entry["scenes"].values() if v.get("seconds") is not None]
        s["seconds_per_test"] = {"mean": sum(seconds) / len(seconds), "max": max(seconds)} if seconds else None
        cpu = [v["cpu_seconds"] for v in entry["scenes"].values() if v.get("cpu_seconds") is not None]
        s["cpu_seconds_per_test"] = {"mean": sum(cpu) / len(cpu), "max": max(cpu), "n": len(cpu)} if cpu else None
        s["tests"] = sorted(entry["scenes"])
        s["rows"] = [dict(zip(("scene", "vehicle", "role", "measured_speed", "median", "q05", "q95",
                               "relative_error_pct", "covered", "width_pct", "converged"), r.cells()))
                     for r in entry["rows"]]
        out[key] = s
    return out


def guard_scores(workers: int | None = None) -> tuple[dict, list, float]:
    """The guard's summary (the grid posteriors of GUARD_TESTS, evidence all), its rows, seconds."""
    from recon.analysis.inverse import grid_scene, inverse_summary

    start = time.perf_counter()
    rows = [grid_scene(SUITE / f"{name}.toml", "all", workers=workers, **GUARD_GRID) for name in GUARD_TESTS]
    return inverse_summary(rows, "all"), rows, time.perf_counter() - start


def regressions(summary: dict, rows: list, record: dict) -> list[str]:
    """Every guard score of ``summary`` (and per-test error of ``rows``) worse than ``record`` by
    more than its slack."""
    failures = []
    for name, spec in record["metrics"].items():
        now, then, slack = summary["all"][name], spec["value"], spec["slack"]
        worse = now > then + slack if spec["worse"] == "higher" else now < then - slack
        if worse:
            failures.append(f"{name}: {now:.4g} now, {then:.4g} recorded ({spec['worse']} is worse, slack {slack})")
    for r in rows:
        then = record["abs_relative_error_pct"][r.scene]
        if abs(r.relative_error_pct) > then + record["per_test_slack_pct"]:
            failures.append(f"{r.scene}: impact-speed error {abs(r.relative_error_pct):.2f} % now, {then:.2f} % recorded")
    return failures


def goals_table(m: dict) -> str:
    def f(x: float | None, spec: str = ".1f") -> str:
        return "-" if x is None else format(x, spec)

    lines = ["| evidence | tests | vehicles | error of the median, mean abs | 90 % covers | mean width | converged "
             "| seconds per test (mean, max) | CPU seconds per test (mean) | goals |", "|---|---|---|---|---|---|---|---|---|---|"]
    for evidence, s in m.items():
        a = s["all"]
        goals = ", ".join(f"{k} {'met' if g['met'] else 'NOT met'}" for k, g in s["goals"].items())
        sec, cpu = s["seconds_per_test"], s.get("cpu_seconds_per_test")
        lines.append(f"| {evidence} | {len(s['tests'])} | {a['n']} | {f(a['mean_abs_relative_error_pct'])} % | "
                     f"{a['covered']} of {a['n']} ({f(a['coverage_pct'], '.0f')} %) | {f(a['mean_width_pct'])} % | "
                     f"{a['converged']} of {a['n']} | {f(sec and sec['mean'], '.0f')}, {f(sec and sec['max'], '.0f')} "
                     f"| {f(cpu and cpu['mean'], '.0f')} | {goals} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folders", nargs="*", type=Path, metavar="DIR")
    p.add_argument("--grid", nargs="+", default=[], metavar="TEST", help="one-speed tests to run by grid posterior")
    p.add_argument("--grid-evidence", nargs="+", default=["all", "damage"], help="the evidence sets of --grid")
    p.add_argument("--grid-out", type=Path, help="--grid's folder: one subfolder per evidence set")
    p.add_argument("--record", action="store_true", help=f"rewrite {RECORD.relative_to(ROOT)}")
    p.add_argument("--settings", default="", help="the runs' settings as run, e.g. '--walkers 8 --steps 400 --seed 0'")
    p.add_argument("--workers", type=int, default=None, help="the guard's workers")
    p.add_argument("--png", type=Path, help="inverse.png of each measured set: FILE with the set's name added")
    args = p.parse_args(argv)
    if args.grid:
        if args.grid_out is None:
            p.error("--grid needs --grid-out")
        for evidence in args.grid_evidence:
            write_grid_folder(args.grid, evidence, args.grid_out / evidence, args.workers)
        if not args.folders:
            return 0
    m = measured(args.folders)
    print(goals_table(m))
    if args.png:
        from recon.analysis.inverse import InverseRow
        from recon.presentation.pictures.validation_plot import inverse_figure
        from recon.render import save_figure

        for key, s in m.items():
            rows = [InverseRow(r["scene"], r["vehicle"], r["role"], float(r["measured_speed"]), float(r["median"]),
                               float(r["q05"]), float(r["q95"]), r["converged"] == "true") for r in s["rows"]]
            path = args.png.with_name(f"{args.png.stem}_{key.replace('/', '_')}{args.png.suffix}")
            save_figure(inverse_figure(rows, s), path)
            print(f"wrote {path}")
    if args.record:
        import tomllib

        summary, rows, seconds = guard_scores(args.workers)
        print(f"guard: {', '.join(f'{r.scene} {r.median:.3f} [{r.q05:.3f}, {r.q95:.3f}] m/s against {r.measured_speed}' for r in rows)}"
              f" ({seconds:.0f} s)")
        impact = tomllib.loads(next(SUITE.glob("ricsac*.toml")).read_text(encoding="utf-8"))["impact"]
        record = {
            "note": "recon validate --inverse on scenes/ricsac with the files as written; made by "
                    "tools/record_inverse.py --record, on purpose only (tests/test_inverse_scores.py fails when "
                    "the guard's scores get worse than this)",
            "impact": impact,
            "settings": args.settings,
            "measured": m,
            "guard": {"tests": list(GUARD_TESTS), "evidence": "all", "grid": GUARD_GRID,
                      "metrics": {k: {"value": round(float(summary["all"][k]), 6), "worse": w, "slack": s}
                                  for k, (w, s) in GUARD_METRICS.items()},
                      "abs_relative_error_pct": {r.scene: round(abs(r.relative_error_pct), 4) for r in rows},
                      "per_test_slack_pct": 1.5,
                      "rows": [dict(zip(("scene", "vehicle", "median", "q05", "q95"),
                                        (r.scene, r.vehicle, round(r.median, 4), round(r.q05, 4), round(r.q95, 4))))
                               for r in rows]},
        }
        RECORD.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        print(f"wrote {RECORD}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
