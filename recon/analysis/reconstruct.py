"""Reconstruction proper: fit the unknowns to the evidence, and their uncertainty by Monte Carlo.

A :class:`Problem` is a scene file with ``[[evidence]]`` and ``[unknowns]``
(:mod:`recon.scene.evidence`). Every trial sets the unknowns by their dotted names on the parsed
document (:func:`recon.scene.overrides.apply_overrides`), so each trial is validated exactly like
a hand-written scene (what the unknowns change is read and checked again, the rest of the scene
once per process: :func:`trial_parts`), then runs the whole scene and compares the result with
the evidence.

* :func:`fit` -- a global, derivative-free search (differential evolution: rest positions are
  discontinuous in the inputs, so gradients alone fail) then a local polish (Nelder-Mead), of
  the sum of squared scaled residuals (:func:`recon.analysis.residuals.residuals`). Deterministic for a given seed, with any number of
  workers (the population is evaluated in deferred mode, in order).
* :func:`montecarlo` -- draws the unknowns from their priors, runs every sample, and keeps the
  samples consistent with all the evidence (each residual within its tolerance, or within
  SIGMA_MET standard deviations).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from recon.analysis.distributions import wrap_deg
from recon.analysis.executors import Failed, WorkerPool, default_workers, run_all
from recon.analysis.residuals import residuals, vehicle_impact
from recon.errors import ReconError, SceneError
from recon.scene.document import read_document
from recon.scene.evidence import Evidence, Unknown, read_evidence, read_unknowns
from recon.scene.overrides import apply_overrides, parameter_unit

__all__ = ["Problem", "Trial", "evaluate", "fit", "montecarlo", "diagnose", "few_consistent",
           "few_samples_advice", "FitResult", "OUTPUTS", "CIRCULAR_OUTPUTS", "trial_parts"]

#: the per-vehicle outputs every trial reports (Monte Carlo distributions, CSV columns);
#: besides them a trial reports ``ID.at_rest`` (whether the end state is a rest)
OUTPUTS = ("rest_x", "rest_y", "rest_heading_deg", "delta_v", "crushed_area")
#: outputs that are directions: wrapped to (-180, 180] deg, summarised by circular statistics
CIRCULAR_OUTPUTS = ("rest_heading_deg",)
#: objective value of a trial that failed (a bad combination of unknowns)
FAILED_OBJECTIVE = 1e12


@dataclass(frozen=True)
class Problem:
    """A scene with evidence and unknowns, ready to be tried with values of the unknowns."""

    path: str
    sha256: str
    data: dict  #: the parsed document without evidence and unknowns
    evidence: tuple[Evidence, ...]
    unknowns: tuple[Unknown, ...]
    inputs: dict = field(default_factory=dict)  #: other files the scene reads: {path as written: sha256}
    warnings: tuple = ()  #: the scene's warnings as written (implausible inputs), one line each
    #: the impact model of every trial (``--impact-model``); None: the scene's ``[impact] model``
    impact_model: str | None = None
    #: the scene file's text as read (best_fit.toml is it with the fitted values changed)
    source: str = ""
    evidence_tables: tuple = ()  #: the [[evidence]] tables as written, for the result.json a folder shows
    #: how a recorder's asynchronous pre-crash offset is taken out of every trial's residuals
    #: (:data:`recon.analysis.residuals.NUISANCE_MODES`): ``"minimise"`` for a fit or Monte Carlo
    #: (the best offset), ``"marginalise"`` for a posterior (``dataclasses.replace(problem,
    #: nuisance="marginalise")``: the likelihood averaged over the offset's uniform prior)
    nuisance: str = "minimise"

    @classmethod
    def from_file(cls, path: str | Path, *, impact_model: str | None = None) -> Problem:
        """Read and check a scene file; it must have evidence (for fit) and unknowns.

        ``impact_model`` (a registered name) replaces the scene's ``[impact] model`` in every trial,
        as ``recon run --impact-model`` does in its run."""
        from recon.scene.toml_loader import scene_from_dict

        data, sha = read_document(path)
        source = _source_text(path, sha)
        scene = scene_from_dict(data, str(path))  # the scene as written must be valid
        unknowns = read_unknowns(data, str(path))
        evidence = read_evidence(data, str(path), [v.id for v in scene.vehicles],
                                 {v.id: v.outline for v in scene.vehicles})
        base = {k: v for k, v in data.items() if k not in ("evidence", "unknowns")}
        problem = cls(str(path), sha, base, evidence, unknowns, dict(scene.inputs),
                      tuple(getattr(scene, "warnings", ())), impact_model, source,
                      evidence_tables=tuple(data.get("evidence", [])))
        if not unknowns:
            raise SceneError(str(path), "unknowns", "missing: give at least one unknown, e.g. \"vehicles.v1.speed\" = [5.0, 25.0]")
        for u in unknowns:  # every dotted name must resolve (a typo is caught before any run)
            apply_overrides(base, {u.name: 0.5 * (u.bounds[0] + u.bounds[1])}, str(path))
        return problem

    @property
    def names(self) -> list[str]:
        """The unknowns' dotted names, in file order."""
        return [u.name for u in self.unknowns]

    @property
    def bounds(self) -> list[tuple[float, float]]:
        """Search bounds of the unknowns."""
        return [u.bounds for u in self.unknowns]

    def document(self, values: dict) -> dict:
        """The scene document with the unknowns set (evidence and unknowns dropped)."""
        return apply_overrides(self.data, values, self.path)

    def shown_run(self, values: dict):  # type: ignore[no-untyped-def]
        """The run of these values whose result a folder shows (the best fit, the Monte Carlo
        sample shown, :meth:`run`): its ``scene.document`` carries the scene's ``[[evidence]]``
        again, so that its pictures and report draw the evidence beside what it computed."""
        run = self.run(values)
        if self.evidence_tables:
            run.scene = {**run.scene, "document": {**run.scene["document"], "evidence": list(self.evidence_tables)}}
        return run

    def scene(self, values: dict):  # type: ignore[no-untyped-def]
        """The validated scene for these values of the unknowns: the scene a fresh read of the
        document with them set gives, with the same checks and messages, but only the parts
        they change read and checked again (:func:`trial_parts`)."""
        from recon.scene.toml_loader import scene_from_dict

        data, cache = trial_parts(self)
        return scene_from_dict(apply_overrides(data, values, self.path, share=True), self.path, cache=cache)

    @property
    def impact_model_name(self) -> str:
        """The impact model every trial uses: ``--impact-model``, else the scene's (or its default)."""
        if self.impact_model is not None:
            return self.impact_model
        written = (self.data.get("impact") or {}).get("model")
        if written is None:
            from recon.scene import fields as F

            written = F.table("impact").field("model").default
        return str(written)

    def run(self, values: dict):  # type: ignore[no-untyped-def]
        """The scene run with these values of the unknowns, with the problem's impact model."""
        from recon.result.run import simulate

        if self.impact_model is None:
            return simulate(self.scene(values))
        return simulate(self.scene(values), impact_model=self.impact_model)


#: this process's trials: per problem (path and digest), its document and the scene cache its
#: trials share (a worker unpickles a new Problem with every task: the cache outlives it)
_TRIAL_PARTS: dict[tuple[str, str], tuple[dict, Any]] = {}
#: problems whose trial parts one process keeps at most (the oldest is dropped)
_TRIAL_PARTS_KEPT = 4


def trial_parts(problem: Problem) -> tuple[dict, Any]:
    """``(document, cache)`` for the trials of ``problem`` in this process: the first document
    seen for it (equal to ``problem.data``: its parts are the objects the cache knows) and the
    :class:`~recon.scene.toml_loader.SceneCache` of its trials. The static parts of the scene --
    outlines, zones, obstacles, vehicle files, meshes -- are so read once per process; what an
    unknown changes is read and checked again in every trial."""
    from recon.scene.toml_loader import SceneCache

    key = (problem.path, problem.sha256)
    known = _TRIAL_PARTS.get(key)
    if known is None or (known[0] is not problem.data and known[0] != problem.data):
        if len(_TRIAL_PARTS) >= _TRIAL_PARTS_KEPT:
            del _TRIAL_PARTS[next(iter(_TRIAL_PARTS))]
        known = _TRIAL_PARTS[key] = (problem.data, SceneCache())
    return known


def _source_text(path: str | Path, sha256: str) -> str:
    """The scene file's text, the bytes whose sha256 the problem records (read twice: the reader
    parses, this keeps the text); a file changed between the two reads is a SceneError."""
    import hashlib

    raw = Path(path).read_bytes()
    if hashlib.sha256(raw).hexdigest() != sha256:
        raise SceneError(str(path), "file", "changed while it was being read; run again")
    return raw.decode("utf-8")


@dataclass
class Trial:
    """One run of the problem."""

    values: dict
    objective: float = FAILED_OBJECTIVE
    residuals: list = field(default_factory=list)
    outputs: dict = field(default_factory=dict)
    consistent: bool = False
    error: str = ""


def evaluate(problem: Problem, values: dict) -> Trial:
    """Run the scene with these values of the unknowns and compare it with the evidence."""
    trial = Trial(values=dict(values))
    try:
        result = problem.run(values).to_dict()
    except (SceneError, ReconError) as exc:
        trial.error = str(exc).splitlines()[0]
        return trial
    except Exception as exc:  # a combination the engine cannot run is a failed trial, not a crash
        trial.error = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
        return trial
    for vid, v in sorted(result["vehicles"].items()):
        f = v["final"]
        impact = vehicle_impact(result, vid)
        trial.outputs.update({f"{vid}.rest_x": f["x"], f"{vid}.rest_y": f["y"],
                              f"{vid}.rest_heading_deg": wrap_deg(f["heading_deg"]),
                              f"{vid}.delta_v": impact["delta_v"][vid] if impact else math.nan,
                              f"{vid}.crushed_area": impact["crushed_area"][vid] if impact else math.nan,
                              f"{vid}.at_rest": bool(f.get("at_rest", True))})
        trial.outputs.update(_impact_outputs(impact, vid))
    trial.outputs["energy_dissipated"] = sum(i["energy_dissipated"] for i in result["impacts"])
    trial.residuals = residuals(result, problem.evidence, nuisance=problem.nuisance)
    scaled = [r["scaled"] for r in trial.residuals]
    trial.objective = float(sum(s * s for s in scaled)) if all(math.isfinite(s) for s in scaled) else FAILED_OBJECTIVE
    trial.consistent = all(r["met"] for r in trial.residuals)
    return trial


def _impact_outputs(impact: dict | None, vid: str) -> dict:
    """What a case quotes of a vehicle's first impact beyond its delta-V (nan without one):
    ``ID.speed_at_contact`` (its speed when the impact began, m/s), ``ID.ees`` (its energy
    equivalent speed, m/s, :mod:`recon.result.crash_metrics`) and ``ID.pdof_deg`` (SAE J224, 0-360)."""
    if impact is None:
        return {f"{vid}.speed_at_contact": math.nan, f"{vid}.ees": math.nan, f"{vid}.pdof_deg": math.nan}
    pre = impact["pre"][vid]
    ees = (impact.get("ees") or {}).get(vid)
    pdof = (impact.get("pdof_deg") or {}).get(vid)
    return {f"{vid}.speed_at_contact": math.hypot(pre["vx"], pre["vy"]),
            f"{vid}.ees": math.nan if ees is None else float(ees),
            f"{vid}.pdof_deg": math.nan if pdof is None else float(pdof)}


class _Objective:
    """A picklable objective over the unknowns' vector (for the optimiser's workers)."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem

    def values(self, x) -> dict:  # type: ignore[no-untyped-def]
        return {name: float(v) for name, v in zip(self.problem.names, x)}

    def __call__(self, x) -> float:  # type: ignore[no-untyped-def]
        return evaluate(self.problem, self.values(x)).objective


def _trial_task(task: tuple) -> Trial:
    problem, values = task
    return evaluate(problem, values)


class _Map:
    """``map(func, iterable)`` for scipy's optimiser, through recon's executors, in order."""

    def __init__(self, workers: int | None, executor: str, scheduler: Any, bar: Any = None,
                 generations: int = 0, pool: Any = None) -> None:
        self.workers, self.executor, self.scheduler = workers, executor, scheduler
        self.bar, self.generations, self.pool = bar, generations, pool

    def __call__(self, func, iterable) -> list:  # type: ignore[no-untyped-def]
        items = list(iterable)
        if self.bar is not None and self.bar.total is None:  # the population is known at the first call
            self.bar.total = len(items) * (self.generations + 1)
            self.bar.refresh()
        results = run_all(func, items, workers=self.workers, executor=self.executor, scheduler=self.scheduler,
                          progress=False, label="trials", bar=self.bar, pool=self.pool)
        if any(r is None for r in results):
            raise _Interrupted  # Ctrl-C: stop the search, keep the best found so far
        return [FAILED_OBJECTIVE if isinstance(r, Failed) else r for r in results]


class _Interrupted(Exception):
    """Ctrl-C during a fit."""


@dataclass
class FitResult:
    """The outcome of :func:`fit`."""

    best: dict  #: {name: value}
    trial: Trial  #: the best trial, with its residuals
    history: list  #: [{stage, iteration, objective, values}]
    evaluations: int
    interrupted: bool = False  #: Ctrl-C stopped the search: the best of the finished generations


def fit(problem: Problem, *, seed: int = 0, workers: int | None = None, executor: str = "process",
        scheduler: Any = None, maxiter: int = 20, popsize: int = 8, polish_iterations: int = 40,
        progress: bool = True) -> FitResult:
    """Best values of the unknowns: differential evolution over their bounds, then Nelder-Mead."""
    from scipy.optimize import differential_evolution, minimize

    objective = _Objective(problem)
    history: list = []
    bounds = problem.bounds
    count = {"n": 0}

    def counted(x):  # type: ignore[no-untyped-def]
        count["n"] += 1
        return objective(x)

    from recon.plumbing.terminal import progress as progress_bar

    search_bar: Any = None

    def on_generation(intermediate_result) -> None:  # type: ignore[no-untyped-def]
        history.append({"stage": "global", "iteration": len(history), "objective": float(intermediate_result.fun),
                        "values": objective.values(intermediate_result.x)})
        search_bar.set_postfix_str(f"generation {len(history)}/{maxiter}, best {intermediate_result.fun:.4g}",
                                   refresh=False)

    fixed = all(lo == hi for lo, hi in bounds)
    interrupted = False
    if fixed:
        x0 = np.array([lo for lo, _ in bounds])
    else:
        search_bar = progress_bar(None, "fit: global search", enabled=progress, unit="run")
        pool = WorkerPool(workers or default_workers())  # every generation on the same workers
        try:
            search = differential_evolution(
                objective, bounds=[(lo, hi) if hi > lo else (lo, lo + 1e-12) for lo, hi in bounds], seed=seed,
                maxiter=maxiter, popsize=popsize, tol=1e-8, polish=False, init="sobol", updating="deferred",
                workers=_Map(workers, executor, scheduler, search_bar, maxiter, pool), callback=on_generation)
            x0 = search.x
        except (_Interrupted, KeyboardInterrupt):
            interrupted = True
            if not history:
                raise KeyboardInterrupt("the fit stopped before its first generation finished; nothing written") from None
            best_so_far = min(history, key=lambda h: h["objective"])
            x0 = np.array([best_so_far["values"][n] for n in problem.names])
        finally:
            pool.discard()
            search_bar.close()
    evaluations = (len(history) + 1) * popsize * len(bounds) if not fixed else 0
    if not fixed and polish_iterations > 0 and not interrupted:
        polish_bar = progress_bar(polish_iterations, "fit: polish", enabled=progress, unit="iteration")

        def on_iteration(intermediate_result) -> None:  # type: ignore[no-untyped-def]
            polish_bar.update(1)
            polish_bar.set_postfix_str(f"best {intermediate_result.fun:.4g}", refresh=False)

        try:
            local = minimize(counted, x0, method="Nelder-Mead", bounds=bounds, callback=on_iteration,
                             options={"maxiter": polish_iterations, "xatol": 1e-6, "fatol": 1e-9})
        except KeyboardInterrupt:  # keep the global search's best
            interrupted = True
        else:
            history.append({"stage": "polish", "iteration": len(history), "objective": float(local.fun),
                            "values": objective.values(local.x)})
            if local.fun <= objective(x0):
                x0 = local.x
        finally:
            polish_bar.close()
    best = objective.values(x0)
    trial = evaluate(problem, best)
    return FitResult(best=best, trial=trial, history=history, evaluations=evaluations + count["n"],
                     interrupted=interrupted)


def montecarlo(problem: Problem, samples: int, *, seed: int = 0, workers: int | None = None,
               executor: str = "process", scheduler: Any = None, progress: bool = True) -> list[Trial | None]:
    """Draw ``samples`` sets of unknowns from their priors and run them all (None: interrupted)."""
    rng = np.random.default_rng(seed)
    columns = {u.name: u.sample(rng, samples) for u in problem.unknowns}
    draws = [{name: float(columns[name][k]) for name in problem.names} for k in range(samples)]
    results = run_all(_trial_task, [(problem, d) for d in draws], workers=workers, executor=executor,
                      scheduler=scheduler, progress=progress, label="samples")
    out: list[Trial | None] = []
    for d, r in zip(draws, results):
        if isinstance(r, Failed):
            out.append(Trial(values=d, error=r.reason))
        else:
            out.append(r)
    return out


#: the first word of a suggestion to widen an unknown's prior (see :func:`diagnose`)
WIDEN = "widen"
#: the share of the finished samples, closest to the evidence first, that :func:`diagnose` reads
CLOSEST_SHARE = 0.1
#: the most bins :func:`pushed_edge` cuts an unknown's samples into (a tenth of them each)
EDGE_BINS = 10
#: how many times its share of a study that told nothing the edge bin must hold
EDGE_ENRICHMENT = 2.0


def pushed_edge(every: Sequence[float], closest: Sequence[float]) -> str | None:
    """``"low"`` or ``"high"`` when the evidence pushes an unknown against that edge of its
    samples, else None.

    ``every`` is the unknown's value in every sample that ran, ``closest`` in those closest to
    the evidence (a subset). The samples are cut by rank into ``B = min(EDGE_BINS, max(3, n //
    10))`` bins of equal counts (each a 1/B quantile of what was drawn, so the prior's own
    density, normal or triangular, does not count as evidence); the edge bin holds the lowest
    (highest) n/B draws. The closest samples' share in each bin estimates the relative likelihood
    of the evidence there (its posterior over its prior). The evidence pushes against an edge
    when that likelihood is highest at the edge:

    1. the edge bin holds at least ``EDGE_ENRICHMENT`` (2) times the share 1/B that a study in
       which this unknown told nothing would give it; and
    2. it holds more of the closest samples than the next bin inward and no fewer than any bin:
       the closest samples pile up against the edge, rather than peaking inside the range and
       spilling into the edge bin.

    An answer inside the range, even near an edge, peaks in its own bin with the closest samples
    on both sides of it and is not pushed (issue 21: 40 closest of 400 with median 10.7 on
    [5, 40] and the best fit at 12.07 had been told to widen below 5 by a rule that read only the
    median's distance from the edge). With few samples the bins are coarse (three bins below 40
    samples): the rule then says only that the closest lie in the lowest or highest third.

    >>> import numpy as np
    >>> every = np.linspace(5.0, 40.0, 400)
    >>> pushed_edge(every, every[:40]), pushed_edge(every, every[60:100]), pushed_edge(every, every[-30:])
    ('low', None, 'high')
    """
    values = np.sort(np.asarray(every, dtype=float))
    near = np.asarray(closest, dtype=float)
    n, k = len(values), len(near)
    if n < 3 or k == 0 or values[-1] <= values[0]:
        return None
    bins = min(EDGE_BINS, max(3, n // 10))
    low_rank = np.searchsorted(values, near, side="left")
    high_rank = np.searchsorted(values, near, side="right") - 1  # (a value drawn many times: the middle of its ranks)
    rank = (low_rank + high_rank) / 2.0
    counts = np.bincount(np.minimum((rank * bins / n).astype(int), bins - 1), minlength=bins)
    enough = EDGE_ENRICHMENT * k / bins
    if counts[0] >= enough and counts[0] > counts[1] and counts[0] == counts.max() and counts[0] > counts[-1]:
        return "low"
    if counts[-1] >= enough and counts[-1] > counts[-2] and counts[-1] == counts.max() and counts[-1] > counts[0]:
        return "high"
    return None


def diagnose(problem: Problem, trials: list[Trial]) -> dict:
    """Why samples are not consistent with the evidence, and what to widen.

    ``trials`` are the samples that ran (no error). Returns ``{evidence_met, closest, suggestions}``:
    how many samples met each piece of evidence, the smallest scaled residual of each, and
    one-line suggestions. The suggestions read the closest samples (the ``CLOSEST_SHARE`` with
    the lowest objective, at least one): an unknown whose closest samples pile up against an edge
    of the range sampled (:func:`pushed_edge`) is to be widened past that edge; rest evidence against vehicles still moving
    at the end asks for a longer ``[simulation] duration``; with neither, the tightest evidence
    is named, with the closest any sample came to it.
    """
    labels = [r["label"] for r in trials[0].residuals] if trials else []
    met = {label: sum(1 for t in trials for r in t.residuals if r["label"] == label and r["met"]) for label in labels}
    closest_scaled = {label: min((abs(r["scaled"]) for t in trials for r in t.residuals if r["label"] == label),
                                 default=math.inf) for label in labels}
    suggestions: list[str] = []
    if not trials:
        return {"evidence_met": met, "closest": closest_scaled,
                "suggestions": ["every sample failed to run: see the error column of samples.csv"]}
    with_evidence = sorted({vid for e in problem.evidence for vid in e.vehicle_ids()})

    def missed(t: Trial) -> bool:  # a vehicle with evidence had no impact
        return any(not math.isfinite(t.outputs.get(f"{v}.delta_v", math.nan)) for v in with_evidence)

    no_impact = sum(1 for t in trials if missed(t))
    if no_impact:
        suggestions.append(f"{no_impact} of {len(trials)} samples had no impact for a vehicle with evidence: "
                           f"the unknowns' ranges hold values where the vehicles miss each other")
    moving = sum(1 for t in trials if not missed(t) and any(r["flag"] for r in t.residuals))
    if moving:
        suggestions.append(f"{moving} of {len(trials)} samples end with a vehicle still moving against rest "
                           f"evidence: raise [simulation] duration")
    ranked = sorted(trials, key=lambda t: t.objective)
    closest = ranked[:max(1, int(round(CLOSEST_SHARE * len(trials))))]
    for unknown in problem.unknowns:
        name = unknown.name
        every = np.asarray([t.values[name] for t in trials], dtype=float)
        lo, hi = float(every.min()), float(every.max())
        if hi <= lo:
            continue
        if unknown.prior != "normal":  # a bounded prior: name its bounds, not the extreme draws
            lo, hi = unknown.bounds
        edge = pushed_edge(every, [t.values[name] for t in closest])
        unit = parameter_unit(name)
        unit = f" {unit}" if unit else ""
        if edge == "high":
            suggestions.append(f"{WIDEN} {name} above {hi:.4g}{unit}: the samples closest to the evidence lie at the "
                               f"top of its range")
        elif edge == "low":
            suggestions.append(f"{WIDEN} {name} below {lo:.4g}{unit}: the samples closest to the evidence lie at the "
                               f"bottom of its range")
    if not suggestions and labels:
        tight = max(labels, key=lambda label: (met[label] == 0, closest_scaled[label]))
        r = min((r for t in trials for r in t.residuals if r["label"] == tight), key=lambda r: abs(r["scaled"]))
        suggestions.append(f"no unknown's closest samples lie at an edge of its range: {tight} is met by {met[tight]} "
                           f"samples (closest {abs(r['residual']):.3g} {r['unit']}, {abs(r['scaled']):.3g} times its "
                           f"tolerance or std); loosen it, add an unknown, or draw more samples")
    return {"evidence_met": met, "closest": closest_scaled, "suggestions": suggestions}


#: fewer consistent samples than this ...
FEW_CONSISTENT = 40
#: ... that are also less than this share of the samples that ran: the study kept few samples
FEW_SHARE = 0.1
#: what to sample the evidence's region with instead of the prior; named here alone
FINER_SAMPLER = "the posterior's sampler (recon posterior), which finds the evidence's region"


def few_samples_advice() -> str:
    """The one advice for a Monte Carlo study that kept few samples (see :func:`few_consistent`)."""
    return ("few samples are consistent with the evidence: tighten the prior around the fit's best value "
            f"(recon fit) or use {FINER_SAMPLER}")


def few_consistent(consistent: int, ran: int, suggestions: list[str] = ()) -> dict | None:  # type: ignore[assignment]
    """The note and suggestions of a study that kept few samples, or None.

    The rule: with evidence, fewer than ``FEW_CONSISTENT`` consistent samples that are also less
    than ``FEW_SHARE`` of the samples that ran. With fewer than 40 (41 with numpy's linear
    percentiles) the 2.5 and 97.5 % values of the consistent ranges fall between the two most
    extreme samples: the ranges rest on a handful of runs, and the prior spends most of its
    samples where the evidence is not. Drawing more samples of a prior that keeps most of
    them helps; one that keeps under a tenth wants a prior around the answer, or a sampler
    that finds its region. With none kept, ``suggestions`` (:func:`diagnose`'s) come first, and
    the advice follows unless one of them is to widen a prior (the answer lies past a bound:
    tightening would be wrong).
    """
    if consistent == 0:
        out = list(suggestions)
        if ran > 0 and not any(s.startswith(WIDEN + " ") for s in out):
            out.append(few_samples_advice())
        return {"note": "no sample is consistent with every piece of evidence", "suggestions": out}
    if consistent >= FEW_CONSISTENT or consistent >= FEW_SHARE * ran:
        return None
    return {"note": f"only {consistent} of {ran} samples {'is' if consistent == 1 else 'are'} consistent with every "
                    "piece of evidence",
            "suggestions": [few_samples_advice()]}
