"""``recon montecarlo SCENE --samples N --out DIR``: the [unknowns] sampled from their priors
(:mod:`recon.analysis.reconstruct`): output distributions and the samples consistent with the evidence.

Writes ``samples.csv``, ``summary.json``, ``histograms.png``, ``rest_positions.png`` and the
result of one sample into ``DIR``, whole or not at all.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from recon.cli.flags import check_executor, executor_flags
from recon.cli.shared import csv_text, json_text, problem_of, unit_of, write_all
from recon.errors import ReconError
from recon.plumbing.terminal import INTERRUPTED_STATUS, warning_line

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``recon montecarlo``."""
    m = sub.add_parser("montecarlo", help="sample the [unknowns] from their priors: output distributions, "
                                          "the samples consistent with the evidence")
    m.add_argument("scene", help="scene file with [unknowns] (and [[evidence]] for consistency)")
    m.add_argument("--samples", type=int, required=True, metavar="N")
    m.add_argument("--out", required=True, metavar="DIR")
    executor_flags(m)


def _shown_sample(problem, trials: list) -> tuple[int | None, dict, str]:  # type: ignore[no-untyped-def]
    """The run a Monte Carlo folder's ``result.json`` holds: ``(sample, values, why)``.

    With evidence, the sample of the lowest objective (the closest to the evidence) among those
    that ran; without evidence (or when none ran), the scene as written (``sample`` None).
    """
    ran = [(t.objective, k) for k, t in enumerate(trials) if t is not None and not t.error]
    if problem.evidence and ran:
        objective, k = min(ran)
        return k, dict(trials[k].values), f"the sample closest to the evidence, objective {objective:.4g}"
    return None, {}, "the scene as written" + ("" if problem.evidence else ": the scene has no evidence")


def run(args: argparse.Namespace) -> int:
    """``recon montecarlo``."""
    from recon.analysis.distributions import circular_summary, linear_summary
    from recon.analysis.reconstruct import CIRCULAR_OUTPUTS, OUTPUTS, diagnose, few_consistent, montecarlo
    from recon.presentation.pictures.montecarlo_plot import histogram_figure, rest_scatter_figure

    check_executor(args)
    if args.samples < 1:
        raise ReconError(f"--samples: must be >= 1, got {args.samples}")
    problem = problem_of(args)
    trials = montecarlo(problem, args.samples, seed=args.seed, workers=args.workers, executor=args.executor,
                        scheduler=args.scheduler, progress=not args.no_progress)
    done = [t for t in trials if t is not None]
    interrupted = len(done) < len(trials)
    if not done:
        raise KeyboardInterrupt("no sample finished; nothing written")
    vehicles = sorted({k.split(".")[0] for t in done for k in t.outputs if "." in k})
    output_columns = [f"{v}.{o}" for v in vehicles for o in OUTPUTS] + ["energy_dissipated"]
    circular = {f"{v}.{o}" for v in vehicles for o in CIRCULAR_OUTPUTS}
    rest_columns = [f"{v}.at_rest" for v in vehicles]
    rows = []
    for k, t in enumerate(trials):
        if t is None:
            continue
        rows.append({"sample": k, **t.values, **{c: t.outputs.get(c) for c in output_columns + rest_columns},
                     "objective": t.objective if not t.error else None, "consistent": t.consistent, "error": t.error})
    columns = ["sample", *problem.names]
    for v in vehicles:
        columns += [f"{v}.{o}" for o in OUTPUTS] + [f"{v}.at_rest"]
    columns += ["energy_dissipated", "objective", "consistent", "error"]

    def stats(column: str, values: list) -> dict:
        return circular_summary(values) if column in circular else linear_summary(values)

    ok = [t for t in done if not t.error]
    consistent = [t for t in ok if t.consistent]
    summary = {"scene": {"path": args.scene, "sha256": problem.sha256, "inputs": problem.inputs}, "seed": args.seed,
               "impact_model": problem.impact_model_name,
               "samples": args.samples, "finished": len(done), "interrupted": interrupted, "failed": len(done) - len(ok),
               "evidence": [e.label() for e in problem.evidence],
               "evidence_entries": [e.record() for e in problem.evidence],
               "outputs": {c: stats(c, [t.outputs.get(c) for t in ok]) for c in output_columns},
               "at_rest": {v: sum(1 for t in ok if t.outputs.get(f"{v}.at_rest")) for v in vehicles},
               "unknowns": {n: linear_summary([t.values[n] for t in ok]) for n in problem.names},
               "consistent": {"count": len(consistent),
                              "unknowns": {n: linear_summary([t.values[n] for t in consistent]) for n in problem.names},
                              "outputs": {c: stats(c, [t.outputs.get(c) for t in consistent]) for c in output_columns}}}
    if problem.evidence:
        diagnosis = diagnose(problem, ok)
        summary["evidence_met"] = diagnosis["evidence_met"]
        few = few_consistent(len(consistent), len(ok), diagnosis["suggestions"])
        if few is not None:
            summary["consistent"].update(few)
    from recon.render import save_figure

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    shown, values, why = _shown_sample(problem, trials)
    summary["shown"] = {"sample": shown, "values": values, "why": why}
    pictures: dict[str, bytes] = {}
    shown_data = None
    try:
        shown_run = problem.shown_run(values)  # the usual result and pictures, of that sample
    except ReconError as err:
        warning_line(f"no result.json: the run of {why} failed: {str(err).splitlines()[0]}")
        summary["shown"]["error"] = str(err).splitlines()[0]
    else:
        shown_data = shown_run.to_dict()
        import tempfile

        with tempfile.TemporaryDirectory() as staging:
            shown_run.save(staging)
            pictures.update({p.name: p.read_bytes() for p in Path(staging).iterdir()})
    for name, fig in (("histograms.png", histogram_figure(problem, ok, output_columns, circular=circular)),
                      ("rest_positions.png", rest_scatter_figure(problem, ok, shown_data))):
        tmp = out / f".{name}.tmp.png"
        save_figure(fig, tmp)
        pictures[name] = tmp.read_bytes()
        tmp.unlink()
    write_all(out, {"samples.csv": csv_text(columns, rows), "summary.json": json_text(summary), **pictures})
    print(f"wrote {out}/samples.csv, summary.json, histograms.png, rest_positions.png "
          f"({len(done)} of {args.samples} samples{', interrupted' if interrupted else ''}; {len(consistent)} consistent)"
          f" and the result of {'sample ' + str(shown) if shown is not None else 'the scene as written'} ({why})")
    for n in problem.names:
        s = summary["consistent"]["unknowns"][n]
        if s.get("n"):
            u = unit_of(n)
            print(f"  {n}: consistent with the evidence from {s['min']:.4g}{u} to {s['max']:.4g}{u} "
                  f"(median {s['median']:.4g}{u})")
    if summary["consistent"].get("note"):
        print(f"  {summary['consistent']['note']} (samples meeting each: "
              + ", ".join(f"{label} {n}" for label, n in summary["evidence_met"].items()) + "); to try:")
        for suggestion in summary["consistent"]["suggestions"]:
            print(f"  - {suggestion}")
    if interrupted:
        print("interrupted: the outputs hold the samples that finished", file=sys.stderr)
        return INTERRUPTED_STATUS
    return 0
