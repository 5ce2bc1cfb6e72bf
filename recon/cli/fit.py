"""``recon fit SCENE --out DIR``: the scene's [unknowns] fitted to its [[evidence]] (:mod:`recon.analysis.reconstruct`).

Writes ``best_fit.toml``, ``fit.json``, ``history.csv``, ``residuals.csv`` and the best fit's
result and pictures into ``DIR``, whole or not at all. Beside the best values it reports a local
uncertainty (:mod:`recon.analysis.laplace`: the Laplace approximation at the best fit, fit.json's
``uncertainty``), so that a best fit never stands alone.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from recon.cli.flags import check_executor, executor_flags
from recon.cli.shared import csv_text, json_text, problem_of, unit_of, write_all
from recon.errors import ReconError
from recon.plumbing.terminal import INTERRUPTED_STATUS, warning_line

__all__ = ["add_parser", "run", "best_fit_header"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``recon fit``."""
    f = sub.add_parser("fit", help="fit the scene's [unknowns] to its [[evidence]]: best values and residuals")
    f.add_argument("scene", help="scene file with [[evidence]] and [unknowns]")
    f.add_argument("--out", required=True, metavar="DIR")
    f.add_argument("--generations", type=int, default=15, help="generations of the global search (default 15)")
    f.add_argument("--population", type=int, default=8, help="population per unknown (default 8)")
    f.add_argument("--polish", type=int, default=40, help="iterations of the local polish (default 40)")
    executor_flags(f)


def best_fit_header(scene: str, seed: int, problem, best: dict, trial) -> tuple[str, dict]:  # type: ignore[no-untyped-def]
    """best_fit.toml's header comment and the values it sets: the fitted values, and the impact
    model when ``--impact-model`` chose another than the scene's (the file then reproduces the fit)."""
    def shown(name: str, value: float) -> str:
        return f"{name} = {value:.6g}{unit_of(name)}"

    values: dict = dict(best)
    lines = [f"Best fit of {scene} by recon fit (seed {seed}): " + ", ".join(shown(k, v) for k, v in best.items()),
             f"objective (sum of squared scaled residuals) {trial.objective:.6g}; "
             + ("every piece of evidence met" if trial.consistent else "NOT every piece of evidence met")]
    written = (problem.data.get("impact") or {}).get("model")
    if problem.impact_model is not None and problem.impact_model != written:
        values["impact.model"] = problem.impact_model
        lines.append(f"impact.model = \"{problem.impact_model}\": recon fit --impact-model {problem.impact_model}")
    lines.append(f"Apart from this header, only these values differ from {scene}: its comments, evidence and "
                 "unknowns are kept.")
    return "\n".join(lines), values


def run(args: argparse.Namespace) -> int:
    """``recon fit``."""
    from recon.analysis.reconstruct import fit
    from recon.scene.toml_edit import with_values

    check_executor(args)
    for flag in ("generations", "population"):
        if getattr(args, flag) < 1:
            raise ReconError(f"--{flag}: must be >= 1, got {getattr(args, flag)}")
    problem = problem_of(args, needs_evidence="a fit")
    result = fit(problem, seed=args.seed, workers=args.workers, executor=args.executor, scheduler=args.scheduler,
                 maxiter=args.generations, popsize=args.population, polish_iterations=args.polish,
                 progress=not args.no_progress)
    trial = result.trial
    if trial.error:
        raise ReconError(f"{args.scene}: the best fit does not run: {trial.error}")
    from recon.analysis.laplace import LocalEstimate, laplace

    local = LocalEstimate(names=problem.names, error="interrupted: no local estimate") if result.interrupted else \
        laplace(problem, result.best, workers=args.workers, executor=args.executor, scheduler=args.scheduler)
    header, values = best_fit_header(args.scene, args.seed, problem, result.best, trial)
    out = Path(args.out)
    report = {"scene": {"path": args.scene, "sha256": problem.sha256, "inputs": problem.inputs}, "seed": args.seed,
              "impact_model": problem.impact_model_name, "best": result.best,
              "objective": trial.objective, "consistent": trial.consistent, "residuals": trial.residuals,
              "evidence_entries": [e.record() for e in problem.evidence],
              "evaluations": result.evaluations, "history": result.history, "interrupted": result.interrupted,
              "uncertainty": local.record(),
              "unknowns": [{"name": u.name, "prior": u.prior, "parameters": list(u.parameters)} for u in problem.unknowns]}
    history_rows = [{"stage": h["stage"], "iteration": h["iteration"], "objective": h["objective"], **h["values"]}
                    for h in result.history]
    residual_rows = [{"evidence": r["label"], "residual": r["residual"], "unit": r["unit"], "scaled": r["scaled"],
                      "met": r["met"], "flag": r["flag"], "note": r.get("note", "")} for r in trial.residuals]
    best_run = problem.shown_run(result.best)  # the usual result and pictures, for the best fit
    import tempfile

    with tempfile.TemporaryDirectory() as staging:
        best_run.save(staging)
        extra = {p.name: p.read_bytes() for p in Path(staging).iterdir()}
    write_all(out, {"best_fit.toml": with_values(problem.source, values, args.scene, header=header),
                     "fit.json": json_text(report),
                     "history.csv": csv_text(["stage", "iteration", "objective", *problem.names], history_rows),
                     "residuals.csv": csv_text(["evidence", "residual", "unit", "scaled", "met", "flag", "note"], residual_rows),
                     **extra})
    print(f"wrote {out}/best_fit.toml, fit.json, history.csv, residuals.csv and the best fit's result"
          + (" (interrupted: the best of the generations that finished)" if result.interrupted else ""))
    for name, value in result.best.items():
        sd = local.sd.get(name)
        spread = f" +- {sd:.3g}{unit_of(name)} (1 sd, local estimate)" if sd is not None else ""
        print(f"  {name} = {value:.6g}{unit_of(name)}{spread}")
    if local.error:
        print(f"  no local uncertainty: {local.error}")
    print("  the uncertainty is a Laplace estimate at the best fit (fit.json, uncertainty: its assumptions); "
          "recon posterior gives credible intervals")
    for r in trial.residuals:
        verdict = "met" if r["met"] else "NOT met" + (f": {r['flag']}" if r["flag"] else "")
        if r.get("met_scaled", 1.0) == float("inf"):
            verdict = "a nuisance, fitted: not evidence"
        print(f"  {r['label']}: residual {r['residual']:+.4g} {r['unit']} ({verdict})")
        if r.get("note"):
            print(f"    {r['note']}")
    for warning in best_run.warnings:
        if warning not in problem.warnings:
            warning_line(f"best fit: {warning}")
    return INTERRUPTED_STATUS if result.interrupted else 0
