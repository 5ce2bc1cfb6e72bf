"""``recon validate --inverse``: the posterior's error rate on staged crashes (the command,
:mod:`recon.cli.validate`, writes the files).

For each staged-test scene the speeds of its moving vehicles become the unknowns, all with one
prior (``INVERSE_PRIOR``: uniform on 0.5 .. 30 m/s, 1.8 .. 108 km/h, for every vehicle of every
test: the range of the speeds of road crashes, not of these tests), and the posterior
(:mod:`recon.analysis.posterior`) is sampled from the rest of the evidence. A vehicle the test
had stopped (``speed = 0`` as written, the struck car of RICSAC's front-to-rear tests) stays
stopped: an investigator knows a queuing car stood. The evidence kept (``EVIDENCE_SETS``):

* ``all`` (the default): everything but the measured delta-V (an investigator without a
  recorder does not have it): crush profiles, separation velocities, yaw rates, PDOF, rest
  positions where a test has them;
* ``damage``: the crush profiles and the PDOF alone (speeds from damage, as CRASH does).

Scored per vehicle against the speed the test measured (the scene's ``speed``): the posterior
median's relative error, whether the 90 % credible interval (5 % to 95 %) contains it, the
interval's width over the measured speed. ``inverse.csv``:

``scene, vehicle, role, measured_speed, median, q05, q95, relative_error_pct, covered, width_pct, converged``

``inverse_summary.json``: per role (and ``all``) the mean absolute relative error, the coverage
and the mean width, beside the goals of issue 23 (``GOALS``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from recon.analysis.reconstruct import Problem
from recon.errors import SceneError

__all__ = ["INVERSE_COLUMNS", "INVERSE_PRIOR", "EVIDENCE_SETS", "GOALS", "ImpactOnlyProblem", "inverse_problem",
           "InverseRow", "inverse_scene", "inverse_summary", "inverse_csv", "inverse_markdown", "grid_posterior",
           "grid_scene"]

INVERSE_COLUMNS = ("scene", "vehicle", "role", "measured_speed", "median", "q05", "q95", "relative_error_pct",
                   "covered", "width_pct", "converged")
#: [m/s] the one prior of every moving vehicle's speed (uniform)
INVERSE_PRIOR = (0.5, 30.0)
#: the evidence kinds each set keeps
EVIDENCE_SETS = {"all": ("rest", "passed", "impact_point", "crushed_area", "post_velocity", "post_yaw_rate_deg_s",
                         "pdof_deg", "crush_profile"),
                 "damage": ("crush_profile", "pdof_deg")}
#: issue 23's goals on scenes/ricsac: {metric: (goal, "<=" or ">=")}
GOALS = {"all": {"mean_abs_relative_error_pct": (10.0, "<="), "coverage_pct": (80.0, ">="),
                 "mean_width_pct": (40.0, "<=")},
         "damage": {"mean_abs_relative_error_pct": (20.0, "<=")}}


@dataclass(frozen=True)
class ImpactOnlyProblem(Problem):
    """A problem whose trials run the impact phase alone (``stop_after_impact``), as ``recon
    validate`` runs a scene whose evidence needs no run-out (no rest or passed evidence)."""

    def run(self, values: dict):  # type: ignore[no-untyped-def]
        from recon.result.run import simulate

        if self.impact_model is None:
            return simulate(self.scene(values), stop_after_impact=True)
        return simulate(self.scene(values), impact_model=self.impact_model, stop_after_impact=True)


def inverse_problem(path: str | Path, evidence: str = "all") -> tuple[Problem, dict, dict]:
    """The inverse problem of a staged test: ``(problem, measured speeds {id: m/s}, roles {id: role})``."""
    from recon.analysis.validation import _role
    from recon.scene.evidence import Unknown

    if evidence not in EVIDENCE_SETS:
        raise SceneError(str(path), "--evidence", f"unknown set {evidence!r}; use {' or '.join(EVIDENCE_SETS)}")
    problem = Problem.from_file(path) if _has_unknowns(path) else _without_unknowns(path)
    scene = problem.scene({})
    kept = tuple(e for e in problem.evidence if e.kind in EVIDENCE_SETS[evidence])
    if not kept:
        raise SceneError(str(path), "evidence", f"none of the kinds the {evidence!r} set keeps "
                                                f"({', '.join(EVIDENCE_SETS[evidence])})")
    measured = {v.id: float(v.speed) for v in scene.vehicles}
    roles = {v.id: _role(scene, v.id) for v in scene.vehicles}
    unknowns = tuple(Unknown(f"vehicles.{vid}.speed", "uniform", INVERSE_PRIOR) for vid, s in measured.items()
                     if s > 0.0)
    if not unknowns:
        raise SceneError(str(path), "vehicles", "no vehicle moves: nothing to reconstruct")
    run_out = any(e.kind in ("rest", "passed") for e in kept)
    cls = Problem if run_out else ImpactOnlyProblem
    out = cls(**{f: getattr(problem, f) for f in Problem.__dataclass_fields__})  # type: ignore[arg-type]
    out = replace(out, evidence=kept, unknowns=unknowns)
    return out, measured, roles


def _has_unknowns(path: str | Path) -> bool:
    from recon.scene.document import read_document

    data, _ = read_document(path)
    return bool(data.get("unknowns"))


def _without_unknowns(path: str | Path) -> Problem:
    """A Problem of a scene without [unknowns] (the staged tests have none): read as
    :meth:`Problem.from_file` reads, with a placeholder unknown replaced by the caller."""
    import hashlib

    from recon.scene.document import read_document
    from recon.scene.evidence import read_evidence
    from recon.scene.toml_loader import scene_from_dict

    data, sha = read_document(path)
    scene = scene_from_dict(data, str(path))
    evidence = read_evidence(data, str(path), [v.id for v in scene.vehicles], {v.id: v.outline for v in scene.vehicles})
    base = {k: v for k, v in data.items() if k not in ("evidence", "unknowns")}
    raw = Path(path).read_bytes()
    if hashlib.sha256(raw).hexdigest() != sha:
        raise SceneError(str(path), "file", "changed while it was being read; run again")
    return Problem(str(path), sha, base, evidence, (), dict(scene.inputs), tuple(getattr(scene, "warnings", ())), None,
                   raw.decode("utf-8"), evidence_tables=tuple(data.get("evidence", [])))


@dataclass
class InverseRow:
    """One row of inverse.csv."""

    scene: str
    vehicle: str
    role: str
    measured_speed: float
    median: float | None
    q05: float | None
    q95: float | None
    converged: bool

    @property
    def relative_error_pct(self) -> float | None:
        if self.median is None or self.measured_speed <= 0:
            return None
        return 100.0 * (self.median - self.measured_speed) / self.measured_speed

    @property
    def covered(self) -> bool:
        return self.q05 is not None and self.q95 is not None and self.q05 <= self.measured_speed <= self.q95

    @property
    def width_pct(self) -> float | None:
        if self.q05 is None or self.q95 is None or self.measured_speed <= 0:
            return None
        return 100.0 * (self.q95 - self.q05) / self.measured_speed

    def cells(self) -> list:
        def c(x: float | None) -> str:
            return "" if x is None or not math.isfinite(x) else repr(round(float(x), 6))

        return [self.scene, self.vehicle, self.role, c(self.measured_speed), c(self.median), c(self.q05), c(self.q95),
                c(self.relative_error_pct), "true" if self.covered else "false", c(self.width_pct),
                "true" if self.converged else "false"]


def inverse_scene(path: str | Path, evidence: str = "all", *, walkers: int | None = None, steps: int = 2000,
                  seed: int = 0, workers: int | None = None, progress: bool = False) -> tuple[list[InverseRow], dict]:
    """The posterior of one staged test's speeds and its rows (module doc): ``(rows, summary)``,
    the summary that of :func:`recon.analysis.posterior.summarize` with the seconds it took."""
    import time

    from recon.analysis.posterior import sample_posterior, summarize

    problem, measured, roles = inverse_problem(path, evidence)
    start, cpu = time.perf_counter(), _cpu_seconds()
    run = sample_posterior(problem, walkers=walkers, steps=steps, seed=seed, workers=workers, progress=progress)
    summary = {**summarize(run), "seconds": time.perf_counter() - start, "cpu_seconds": _cpu_seconds() - cpu}
    name = Path(path).stem
    rows = []
    for vid in sorted(measured):
        s = summary["unknowns"].get(f"vehicles.{vid}.speed")
        if s is None:  # stopped in the test, kept stopped
            continue
        rows.append(InverseRow(name, vid, roles[vid], measured[vid], s["median"], s["q05"], s["q95"],
                               bool(summary["converged"])))
    return rows, summary


def _cpu_seconds() -> float:
    """CPU seconds of this process and of its finished children (the sampler's workers, reaped
    when its pool closes): the cost of a posterior on a shared machine, beside its wall time."""
    import resource

    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _group(rows: list[InverseRow]) -> dict:
    errors = [abs(r.relative_error_pct) for r in rows if r.relative_error_pct is not None]
    widths = [r.width_pct for r in rows if r.width_pct is not None]
    return {"n": len(rows), "mean_abs_relative_error_pct": float(np.mean(errors)) if errors else None,
            "coverage_pct": 100.0 * sum(r.covered for r in rows) / len(rows) if rows else None,
            "covered": sum(r.covered for r in rows), "mean_width_pct": float(np.mean(widths)) if widths else None,
            "converged": sum(r.converged for r in rows)}


def inverse_summary(rows: list[InverseRow], evidence: str, scene_summaries: dict | None = None) -> dict:
    """inverse_summary.json: per role and over all vehicles, beside the goals (module doc)."""
    roles = sorted({r.role for r in rows})
    out = {"evidence": evidence, "evidence_kinds": list(EVIDENCE_SETS[evidence]),
           "prior": {"uniform_m_s": list(INVERSE_PRIOR)}, "all": _group(rows),
           "roles": {role: _group([r for r in rows if r.role == role]) for role in roles}}
    goals = {}
    for metric, (goal, sense) in GOALS.get(evidence, {}).items():
        value = out["all"][metric]
        goals[metric] = {"goal": goal, "sense": sense, "value": value,
                         "met": value is not None and (value <= goal if sense == "<=" else value >= goal)}
    out["goals"] = goals
    if scene_summaries:
        out["scenes"] = {name: {"seconds": s.get("seconds"), "cpu_seconds": s.get("cpu_seconds"), "evaluations": s.get("evaluations"),
                                "steps": s.get("steps"), "walkers": s.get("walkers"), "converged": s.get("converged"),
                                "interrupted": bool(s.get("interrupted")), "converged_reason": s.get("converged_reason"), "failed": s.get("failed")}
                         for name, s in scene_summaries.items()}
    return out


def inverse_csv(rows: list[InverseRow]) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(INVERSE_COLUMNS)
    for r in rows:
        w.writerow(r.cells())
    return buf.getvalue()


def inverse_markdown(summary: dict) -> str:
    """validation.md's section on the inverse problem, with the published figures of other methods."""
    from recon.analysis.validation import PUBLISHED

    def f(x: float | None, spec: str = ".1f") -> str:
        return "-" if x is None else format(x, spec)

    a = summary["all"]
    lines = ["## From the evidence to the speeds: the posterior on the staged tests (recon validate --inverse)", "",
             f"Evidence kept: {summary['evidence']} ({', '.join(summary['evidence_kinds'])}); the measured delta-V left "
             f"out. Prior of every moving vehicle's speed: uniform {summary['prior']['uniform_m_s'][0]:g} to "
             f"{summary['prior']['uniform_m_s'][1]:g} m/s; a vehicle the test stopped stays stopped.", "",
             "| vehicles | n | impact-speed error of the median, mean absolute | 90 % interval covers the measured "
             "speed | mean width of the 90 % interval | converged |", "|---|---|---|---|---|---|",
             f"| all | {a['n']} | {f(a['mean_abs_relative_error_pct'])} % | {a['covered']} of {a['n']} "
             f"({f(a['coverage_pct'], '.0f')} %) | {f(a['mean_width_pct'])} % | {a['converged']} |"]
    for role, g in summary["roles"].items():
        lines.append(f"| {role} | {g['n']} | {f(g['mean_abs_relative_error_pct'])} % | {g['covered']} of {g['n']} | "
                     f"{f(g['mean_width_pct'])} % | {g['converged']} |")
    if summary.get("interrupted"):
        lines += ["", f"**Interrupted (Ctrl-C)**: the tests up to it only; left out: "
                      f"{', '.join(summary.get('tests_left_out', [])) or 'none'}."]
    if a["converged"] < a["n"]:
        lines += ["", f"**{a['n'] - a['converged']} of {a['n']} vehicles' posteriors did NOT converge** (too few steps, "
                      "inverse_summary.json has each scene's reason): their scores are those of an unfinished chain, "
                      "not of the method."]
    lines += ["", "| goal (issue 23) | goal | recon | met |", "|---|---|---|---|"]
    for metric, g in summary["goals"].items():
        lines.append(f"| {metric} | {g['sense']} {g['goal']:g} | {f(g['value'])} | {'yes' if g['met'] else 'NO'} |")
    lines += ["", "Published accuracy of other methods on RICSAC (delta-V, as published: no published damage-only "
                  "impact-speed accuracy on RICSAC was found to set beside ours; the CRASH damage-only delta-V spread "
                  "is the nearest published figure):", "", "| method | delta-V error, mean (SD) | source |",
              "|---|---|---|"]
    for model, figure, source in PUBLISHED:
        lines.append(f"| {model} | {figure} | {source} |")
    lines.append("")
    return "\n".join(lines)


def grid_posterior(problem: Problem, *, coarse: int = 60, fine: float = 0.05, within: float = 20.0,
                   workers: int | None = None) -> dict:
    """The posterior of a problem with ONE unknown by quadrature on a grid, no sampler: the
    log-posterior (:func:`recon.analysis.posterior.log_prior` plus the same
    :func:`~recon.analysis.posterior.point_of` log-likelihood the sampler uses) on ``coarse``
    evenly spaced points of the prior's bounds, then every ``fine`` (m/s) across the span where
    it is within ``within`` of the coarse maximum (one coarse step either side; outside it the
    density is below exp(-within) of the peak's, as long as the coarse grid saw the peak). The
    density is integrated by the trapezoidal rule; the quantiles are read off its cumulative by
    linear interpolation.

    ``{"median", "q05", "q95", "evaluations", "failed", "grid": [[x, log_posterior], ...]}``.
    A cheap, exact-in-the-limit check of the sampler on one-speed tests (front-to-rear: the
    struck car stood) and the CI guard of the recorded scores (:func:`grid_scene`)."""
    from recon.analysis.executors import Failed, run_all
    from recon.analysis.posterior import _point_task, log_prior

    if len(problem.unknowns) != 1:
        raise SceneError(problem.path, "unknowns", f"the grid posterior is for one unknown, got {len(problem.unknowns)}")
    u = problem.unknowns[0]
    lo, hi = u.bounds
    vehicles = sorted(str(v["id"]) for v in problem.data.get("vehicles", []))

    def log_post(xs: np.ndarray) -> np.ndarray:
        from recon.analysis.posterior import TOLERANCE_SIGMAS

        tasks = [(problem, {u.name: float(x)}, vehicles, TOLERANCE_SIGMAS, 1.0) for x in xs]
        points = run_all(_point_task, tasks, workers=workers, progress=False, label="grid")
        return np.array([-math.inf if isinstance(p, Failed) else log_prior([u], [x]) + p.log_likelihood
                         for x, p in zip(xs, points)])

    xs = np.linspace(lo, hi, coarse)
    lp = log_post(xs)
    if not np.isfinite(lp).any():
        raise SceneError(problem.path, u.name, "no point of the grid gives the evidence (every run failed)")
    step = xs[1] - xs[0]
    near = xs[lp >= np.nanmax(lp[np.isfinite(lp)]) - within]
    a, b = max(lo, near.min() - step), min(hi, near.max() + step)
    extra = np.arange(a, b + 0.5 * fine, fine)
    extra = extra[np.min(np.abs(extra[:, None] - xs[None, :]), axis=1) > 1e-9]
    x_all = np.concatenate([xs, extra])
    lp_all = np.concatenate([lp, log_post(extra)])
    order = np.argsort(x_all)
    x_all, lp_all = x_all[order], lp_all[order]
    density = np.exp(lp_all - np.max(lp_all[np.isfinite(lp_all)]))
    density[~np.isfinite(density)] = 0.0
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(x_all))])
    cdf /= cdf[-1]
    q05, median, q95 = (float(np.interp(q, cdf, x_all)) for q in (0.05, 0.5, 0.95))
    return {"median": median, "q05": q05, "q95": q95, "evaluations": int(len(x_all)),
            "failed": int(np.sum(~np.isfinite(lp_all))),
            "grid": [[float(x), float(v) if math.isfinite(v) else None] for x, v in zip(x_all, lp_all)]}


def grid_scene(path: str | Path, evidence: str = "all", *, workers: int | None = None, **grid: float) -> InverseRow:
    """The inverse.csv row of a one-speed staged test from :func:`grid_posterior` (``grid``: its
    ``coarse``, ``fine``, ``within``; ``converged``: true, a quadrature has no chain)."""
    problem, measured, roles = inverse_problem(path, evidence)
    if len(problem.unknowns) != 1:
        raise SceneError(str(path), "vehicles", "the grid posterior needs a test with one moving vehicle")
    vid = problem.unknowns[0].name.split(".")[1]
    g = grid_posterior(problem, workers=workers, **grid)  # type: ignore[arg-type]
    return InverseRow(Path(path).stem, vid, roles[vid], measured[vid], g["median"], g["q05"], g["q95"], True)
