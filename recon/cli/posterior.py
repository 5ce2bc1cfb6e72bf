"""``recon posterior SCENE --out DIR``: the posterior of the scene's [unknowns] given its [[evidence]]
(:mod:`recon.analysis.posterior`).

Writes ``posterior.csv``, ``summary.json``, ``corner.png``, ``trace.png``, ``rest_positions.png``
(when the scene has evidence on the plan: a rest position, a point passed, an impact point) and
the result (and pictures) of the kept draw of the highest posterior density into ``DIR``,
whole or not at all; after Ctrl-C, what the finished steps hold, marked interrupted (exit 130).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from recon.cli.flags import check_executor, executor_flags
from recon.cli.shared import csv_text, json_text, problem_of, write_all
from recon.errors import ReconError
from recon.plumbing.terminal import INTERRUPTED_STATUS, warning_line
from recon.units import OUTPUT_UNITS

__all__ = ["add_parser", "run", "interval_lines", "posterior_rows", "POSTERIOR_COLUMNS_TAIL"]

#: posterior.csv's last columns, after ``draw, walker, step``, the unknowns and the outputs
POSTERIOR_COLUMNS_TAIL = ("consistent", "log_likelihood", "log_posterior")
#: evidence drawn on the plan: rest_positions.png is drawn when the scene has one of these
PLAN_EVIDENCE = ("rest", "passed", "impact_point")
#: the default and the most steps
DEFAULT_STEPS = 2000


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``recon posterior``."""
    p = sub.add_parser("posterior", help="the posterior of the [unknowns] given the [[evidence]]: credible "
                                         "intervals, by an ensemble MCMC sampler run until converged")
    p.add_argument("scene", help="scene file with [[evidence]] and [unknowns]")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--walkers", type=int, default=None, metavar="N",
                   help="walkers of the ensemble (default max(16, 4 x unknowns))")
    p.add_argument("--steps", type=int, default=DEFAULT_STEPS, metavar="N",
                   help=f"the most steps; it stops earlier once converged (default {DEFAULT_STEPS})")
    p.add_argument("--moves", choices=("de", "stretch"), default="de",
                   help="the ensemble's moves: differential evolution (default) or the stretch move")
    p.add_argument("--units", choices=tuple(OUTPUT_UNITS), default="si", help="speed unit of what it prints")
    executor_flags(p)


def _value(name: str, value: float | None, units: str, *, quantity: str | None = None) -> str:
    """A value with its unit; a speed in ``units``."""
    from recon.scene.overrides import parameter_unit

    if value is None or not math.isfinite(value):
        return "–"
    unit = parameter_unit(name) if quantity is None else {
        "speed_at_contact": "m/s", "delta_v": "m/s", "ees": "m/s", "pdof_deg": "deg", "rest_x": "m", "rest_y": "m",
        "rest_heading_deg": "deg"}[quantity]
    if unit == "m/s":
        shown, per, _ = OUTPUT_UNITS[units]["speed"]
        return f"{value / per:.4g} {shown}"
    return f"{value:.4g} {unit}" if unit else f"{value:.4g}"


def interval_lines(summary: dict, units: str = "si") -> list[str]:
    """What ``recon posterior`` prints: the verdict first (converged or not, and why), then each
    unknown's and each derived output's median and 90 % credible interval."""
    verdict = summary["converged_reason"] if summary["converged"] else \
        f"NOT converged, the intervals below are not to be relied on: {summary['converged_reason']}"
    lines = [verdict,
             f"  {summary['evaluations']} runs, {summary['failed']} with likelihood zero; acceptance fraction "
             f"{summary['acceptance_fraction']:.2f}; {summary['draws']} draws kept (burn-in {summary['burn_in']} "
             f"steps, thinned by {summary['thin']})",
             "  median [90 % credible interval: 5 % to 95 %]" + ("" if summary["converged"] else " (NOT converged)")]
    for name, s in summary["unknowns"].items():
        lines.append(f"  {name} = {_value(name, s['median'], units)} [{_value(name, s['q05'], units)} to "
                     f"{_value(name, s['q95'], units)}]")
    for name, s in summary["outputs"].items():
        quantity = name.split(".", 1)[1]
        if quantity in ("speed_at_contact", "delta_v") and s.get("median") is not None:
            lines.append(f"  {name} = {_value(name, s['median'], units, quantity=quantity)} "
                         f"[{_value(name, s['q05'], units, quantity=quantity)} to "
                         f"{_value(name, s['q95'], units, quantity=quantity)}]")
    return lines


def posterior_rows(run) -> tuple[list[str], list[dict]]:  # type: ignore[no-untyped-def]
    """posterior.csv: the kept draws (after the burn-in, thinned), one row each, walker by walker
    within a step: ``draw, walker, step``, each sampled unknown, each ``ID.QUANTITY`` (SI; the
    outputs of :data:`recon.analysis.posterior.QUANTITIES`), then ``consistent`` (every residual
    within its tolerance or 2 std), ``log_likelihood`` and ``log_posterior`` (up to a constant)."""
    chain, log_prob, blobs = run.kept()
    outputs = run.outputs
    columns = ["draw", "walker", "step", *run.names, *outputs, *POSTERIOR_COLUMNS_TAIL]
    rows = []
    draw = 0
    for k in range(chain.shape[0]):
        step = run.burn + k * run.thin
        for w in range(chain.shape[1]):
            b = blobs[k, w]
            row = {"draw": draw, "walker": w, "step": step}
            row.update({n: float(chain[k, w, j]) for j, n in enumerate(run.names)})
            row.update({n: (float(b[j]) if math.isfinite(b[j]) else None) for j, n in enumerate(outputs)})
            row["consistent"] = bool(b[-2] == 1.0)
            row["log_likelihood"] = float(b[-1]) if math.isfinite(b[-1]) else None
            row["log_posterior"] = float(log_prob[k, w]) if math.isfinite(log_prob[k, w]) else None
            rows.append(row)
            draw += 1
    return columns, rows


def run(args: argparse.Namespace) -> int:
    """``recon posterior``."""
    from recon.analysis.posterior import sample_posterior, summarize
    from recon.presentation.pictures.posterior_plot import corner_figure, rest_cloud_figure, trace_figure
    from recon.render import save_figure

    check_executor(args)
    if args.steps < 1:
        raise ReconError(f"--steps: must be >= 1, got {args.steps}")
    if args.walkers is not None and args.walkers < 2:
        raise ReconError(f"--walkers: must be >= 2, got {args.walkers}")
    problem = problem_of(args, needs_evidence="a posterior")
    result = sample_posterior(problem, walkers=args.walkers, steps=args.steps, seed=args.seed, workers=args.workers,
                              executor=args.executor, scheduler=args.scheduler, progress=not args.no_progress,
                              moves=args.moves)
    summary = {"scene": {"path": args.scene, "sha256": problem.sha256, "inputs": problem.inputs},
               "impact_model": problem.impact_model_name, **summarize(result),
               "evidence_entries": [e.record() for e in problem.evidence],
               "priors": [{"name": u.name, "prior": u.prior, "parameters": list(u.parameters)}
                          for u in problem.unknowns]}
    columns, rows = posterior_rows(result)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    pictures: dict[str, bytes] = {}
    best = max((r for r in rows if r["log_posterior"] is not None), key=lambda r: r["log_posterior"], default=None)
    values = {**result.fixed, **({n: best[n] for n in result.names} if best else {})}
    summary["shown"] = {"draw": best["draw"] if best else None, "values": values,
                        "why": "the kept draw of the highest posterior density" if best else "the scene as written"}
    shown_data = None
    try:
        shown_run = problem.shown_run(values)
    except ReconError as err:
        warning_line(f"no result.json: the run of the draw shown failed: {str(err).splitlines()[0]}")
    else:
        shown_data = shown_run.to_dict()
        import tempfile

        with tempfile.TemporaryDirectory() as staging:
            shown_run.save(staging)
            pictures.update({p.name: p.read_bytes() for p in Path(staging).iterdir()})
    records = summary["evidence_entries"]
    figures = [("corner.png", corner_figure(result.names, rows, units=args.units, converged=result.converged)),
               ("trace.png", trace_figure(result.names, result.chain, result.burn, units=args.units,
                                          converged=result.converged, reason=result.converged_reason))]
    if any(r["kind"] in PLAN_EVIDENCE for r in records):  # the cloud against evidence on the plan
        figures.append(("rest_positions.png", rest_cloud_figure(records, rows, shown_data)))
    for name, fig in figures:
        tmp = out / f".{name}.tmp.png"
        save_figure(fig, tmp)
        pictures[name] = tmp.read_bytes()
        tmp.unlink()
    write_all(out, {"posterior.csv": csv_text(columns, rows), "summary.json": json_text(summary), **pictures})
    plan = ", rest_positions.png" if "rest_positions.png" in pictures else ""
    print(f"wrote {out}/posterior.csv, summary.json, corner.png, trace.png{plan} and the result of "
          f"the draw of the highest posterior density ({result.steps} steps of {result.walkers} walkers"
          f"{', interrupted' if result.interrupted else ''})")
    for line in interval_lines(summary, args.units):
        print(line)
    if result.interrupted:
        print("interrupted: the outputs hold the steps that finished", file=sys.stderr)
        return INTERRUPTED_STATUS
    return 0
