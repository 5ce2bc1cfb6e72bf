"""``recon validate PATH... --out DIR``: run scenes whose evidence is measured data and score it.

``--inverse`` runs the posterior of each test's speeds instead (:mod:`recon.analysis.inverse`) and
writes ``DIR/inverse.csv``, ``inverse_summary.json``, ``validation.md`` and ``inverse.png``.
Otherwise it writes ``DIR/validation.csv``, ``DIR/summary.json``, ``DIR/validation.md`` and
``DIR/validation.png`` (:func:`write_report`; the scores are :mod:`recon.analysis.validation`'s). ``--set NAME=VALUE`` (as in ``recon sweep``, one
value each) applies to every scene. Exit 0 whatever the errors (it is a report); 2 on bad input
(a missing file, a malformed scene, a bad ``--set``), with one line and nothing written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from recon.errors import ReconError
from recon.plumbing.terminal import one_line_errors

if TYPE_CHECKING:
    from recon.analysis.validation import SceneScore

__all__ = ["add_parser", "run", "write_report"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``validate`` subcommand; return its parser."""
    p = subparsers.add_parser(
        "validate",
        help="run scenes with measured evidence and score it: DIR/validation.csv, summary.json, .md, .png",
        description="Run every scene given (files, or folders of *.toml) and score each piece of its evidence "
                    "against the run.",
    )
    p.add_argument("paths", nargs="+", metavar="PATH", help="scene files or folders of them")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--inverse", action="store_true",
                   help="from the evidence to the speeds: each test's impact speeds become unknowns (one wide prior), "
                        "the measured delta-V is left out, and the posterior is scored against the measured speeds: "
                        "DIR/inverse.csv, inverse_summary.json, validation.md, inverse.png")
    p.add_argument("--evidence", choices=("all", "damage"), default="all",
                   help="with --inverse: everything but delta-V (all, default) or crush profiles and PDOF alone (damage)")
    p.add_argument("--walkers", type=int, default=None, metavar="N", help="with --inverse: walkers of each posterior (default: max(16, 4 x its unknowns))")
    p.add_argument("--steps", type=int, default=2000, metavar="N", help="with --inverse: the most steps of each posterior (it stops when converged; default 2000)")
    p.add_argument("--seed", type=int, default=0, help="with --inverse: the posterior's seed")
    p.add_argument("--workers", type=int, default=None, help="with --inverse: worker processes (default: every core)")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                   help="a dotted scene key and one value, applied to every scene, e.g. impact.restitution=0 or "
                        "vehicles.v1.stiffness=350e3; repeat for more")
    return p


@one_line_errors
def run(args: argparse.Namespace) -> int:
    """Validate; print where it wrote and the headline numbers; return the exit status."""
    from recon.analysis.validation import scene_paths, validate_scene
    from recon.scene.document import read_document
    from recon.scene.overrides import apply_overrides, parse_set

    overrides: dict = {}
    for text in args.sets:
        name, values = parse_set(text)
        if len(values) != 1:
            raise ReconError(f"--set {text!r}: validate takes one value per name (a sweep takes several)")
        if name in overrides:
            raise ReconError(f"--set {text!r}: {name} is already set by an earlier --set")
        overrides[name] = values[0]
    paths = scene_paths(args.paths)
    if not args.inverse:
        given = [flag for flag, value, default in (("--evidence", args.evidence, "all"), ("--walkers", args.walkers, None),
                                                     ("--steps", args.steps, 2000), ("--seed", args.seed, 0),
                                                     ("--workers", args.workers, None)) if value != default]
        if given:
            raise ReconError(f"{given[0]}: only with --inverse (the forward validation runs each scene once)")
    if args.inverse:
        if overrides:
            raise ReconError("--set: not with --inverse (the staged tests are reconstructed as written)")
        return _inverse(args, paths)
    for path in paths:  # every scene and every --set checked before anything runs
        from recon.plumbing.terminal import held_warnings
        from recon.scene.toml_loader import scene_from_dict

        data, _ = read_document(path)
        with held_warnings():
            scene_from_dict(apply_overrides(data, overrides, str(path)) if overrides else data, str(path))
    scores = [validate_scene(str(path), overrides) for path in paths]
    settings = [f"{k}={v}" for k, v in overrides.items()]
    summary = write_report(args.out, scores, settings)
    out = Path(args.out)
    print(f"wrote {out / 'validation.csv'} ({sum(len(s.rows) for s in scores)} rows from {len(scores)} scenes), "
          f"summary.json, validation.md, validation.png")
    imp, dv = summary["impulse"], summary["delta_v"]
    if imp["n"]:
        print(f"impulse: mean error {imp['mean_error_pct']:+.1f} %, mean absolute {imp['mean_abs_error_pct']:.1f} % "
              f"({imp['n']} scenes)")
    if dv["n"]:
        print(f"delta-V: mean absolute error {dv['mean_abs_error_pct']:.1f} % ({dv['n']} vehicles; the data's floor for "
              f"any momentum-conserving model {dv['momentum_floor_pct']:.1f} %)")
    yaw = summary["yaw_rate_sign"]
    if yaw["n"]:
        print(f"yaw-rate sign right in {yaw['agree']} of {yaw['n']} (measured |w| >= {yaw['threshold_rad_s']} rad/s)")
    crushed = summary["crushed_area"]
    if crushed["n"]:
        print(f"residual crushed area within a factor {crushed['factor']} in {crushed['within']} of {crushed['n']} "
              f"vehicles")
    return 0


def write_report(out_dir: str | os.PathLike, scores: list[SceneScore], settings: list[str]) -> dict:
    """Write validation.csv, summary.json, validation.md and validation.png into ``out_dir``, each
    whole or not at all (staged, then renamed together); return the summary."""
    from recon.analysis.validation import csv_text, markdown, summarize
    from recon.plumbing.output_files import StagedFiles
    from recon.presentation.pictures.validation_plot import validation_figure
    from recon.render import save_figure
    from recon.result.record import _finite

    rows = [r for s in scores for r in s.rows]
    summary = summarize(scores)
    summary["settings"] = list(settings)
    with StagedFiles(out_dir) as files:
        files.text("validation.csv", csv_text(rows))
        files.text("summary.json", json.dumps(_finite(summary), indent=1, allow_nan=False) + "\n")
        files.text("validation.md", markdown(summary, settings))
        save_figure(validation_figure(rows, summary), files.path("validation.png"))
    return summary


def _inverse(args: argparse.Namespace, paths: list) -> int:
    """``recon validate --inverse``: a posterior per staged test, scored (:mod:`recon.analysis.inverse`)."""
    from recon.analysis.inverse import inverse_csv, inverse_markdown, inverse_problem, inverse_scene, inverse_summary
    from recon.plumbing.output_files import StagedFiles
    from recon.plumbing.terminal import held_warnings
    from recon.presentation.pictures.validation_plot import inverse_figure
    from recon.render import save_figure
    from recon.result.record import _finite

    if args.steps < 1:
        raise ReconError(f"--steps: must be >= 1, got {args.steps}")
    if args.workers is not None and args.workers < 1:
        raise ReconError(f"--workers: must be >= 1, got {args.workers}")
    with held_warnings():
        for path in paths:  # every scene checked before anything runs
            inverse_problem(path, args.evidence)
    rows, summaries = [], {}
    interrupted = False
    for path in paths:
        try:
            with held_warnings():
                scene_rows, summary = inverse_scene(path, args.evidence, walkers=args.walkers, steps=args.steps,
                                                    seed=args.seed, workers=args.workers)
        except KeyboardInterrupt:  # before the posterior's first step finished: nothing of this test
            interrupted = True
            print(f"{Path(path).stem}: interrupted (Ctrl-C) before its first step finished; left out", file=sys.stderr)
            break
        rows += scene_rows
        summaries[Path(path).stem] = summary
        verdict = ("interrupted (Ctrl-C)" if summary.get("interrupted") else
                   "converged" if summary["converged"] else "NOT converged")
        print(f"{Path(path).stem}: {verdict}, {summary['evaluations']} runs in {summary['seconds']:.0f} s: "
              + ", ".join(f"{r.vehicle} median {r.median:.3g} m/s [{r.q05:.3g} to {r.q95:.3g}] against "
                          f"{r.measured_speed:.3g}" for r in scene_rows))
        if summary.get("interrupted"):
            interrupted = True
            break
    if interrupted and not rows:
        print("recon validate --inverse: interrupted before any test had a posterior; nothing written", file=sys.stderr)
        return 130
    result = inverse_summary(rows, args.evidence, summaries)
    if interrupted:
        result["interrupted"] = True
        result["tests_left_out"] = [Path(p).stem for p in paths if Path(p).stem not in summaries]
    with StagedFiles(args.out) as files:
        files.text("inverse.csv", inverse_csv(rows))
        files.text("inverse_summary.json", json.dumps(_finite(result), indent=1, allow_nan=False) + "\n")
        files.text("validation.md", "# Validation\n\n" + inverse_markdown(result))
        save_figure(inverse_figure(rows, result), files.path("inverse.png"))
    a = result["all"]
    print(f"wrote {Path(args.out) / 'inverse.csv'} ({len(rows)} vehicles), inverse_summary.json, validation.md, "
          f"inverse.png: impact-speed error of the median {a['mean_abs_relative_error_pct'] or float('nan'):.1f} % mean "
          f"absolute; 90 % interval covers {a['covered']} of {a['n']}; mean width "
          f"{a['mean_width_pct'] or float('nan'):.1f} %; {a['converged']} of {a['n']} from converged posteriors")
    if interrupted:
        print(f"interrupted (Ctrl-C): the files hold the tests up to it; left out: "
              f"{', '.join(result['tests_left_out']) or 'none'}", file=sys.stderr)
        return 130
    return 0
