"""The posterior over a scene's ``[unknowns]`` given its ``[[evidence]]``: emcee's ensemble sampler.

``recon posterior`` (:mod:`recon.cli.posterior`) answers what ``recon fit`` (a best value) and
``recon montecarlo`` (prior samples filtered by tolerance) cannot: a credible interval with a
stated meaning (Davis, *Bayesian reconstruction of traffic accidents*, Law, Probability and Risk
2 (2003) 69-89, is the method's anchor).

The model
---------
* **Prior**: each unknown's prior as the scene writes it (:class:`recon.scene.evidence.Unknown`:
  uniform on its bounds, normal, triangular), truncated to its bounds (a normal's are its mean
  +- 4 std); the unknowns are independent a priori (:func:`log_prior`, :func:`prior_draws`).
* **Likelihood**: every piece of evidence is one Gaussian measurement of the residual that
  :func:`recon.analysis.residuals.residuals` computes, read through the residuals' common fields
  alone (``residual``, ``scale``, ``scale_kind``), so any kind of evidence counts the same way
  (:func:`log_likelihood`). A ``std`` is the standard deviation sigma; **a ``tolerance`` is read
  as two standard deviations** (``TOLERANCE_SIGMAS``: sigma = tolerance / 2, the same rule by
  which a std is "met within 2 sigma", :data:`recon.scene.evidence.SIGMA_MET`). A position or a
  separation velocity, whose residual is the distance between two points or vectors, is an
  isotropic two-dimensional Gaussian with that sigma per axis (its density depends on the
  distance alone: ``exp(-d^2 / 2 sigma^2)``); a crush profile's residual (the root mean square
  of its depths' differences) is one measurement. Directions are wrapped before they are scaled
  (a PDOF or a rest heading 359 deg from the measured one is 1 deg off). The measurements are
  taken as independent.
* **Zero likelihood**: a trial that cannot produce a piece of its evidence has likelihood zero
  and is counted as ``failed``, with its reason: a run that is refused or fails (a bad
  combination of unknowns), a vehicle with impact evidence that has no impact, rest evidence
  against a vehicle still moving when the run stopped (no rest position).

The sampler
-----------
emcee's affine-invariant ensemble sampler (Goodman & Weare 2010; Foreman-Mackey et al. 2013),
which needs no gradient: rest positions are not smooth in the inputs. Its moves (``MOVES``,
``--moves``): by default ``de``, emcee's differential-evolution move (ter Braak 2006, as emcee
implements it after Nelson et al., ApJS 210 (2014) 11) 80 % of the time and its DE snooker move (ter Braak &
Vrugt 2008) 20 %, both affine-invariant ensemble moves; or ``stretch``, emcee's default
(Goodman & Weare's stretch move). On ``tests/data/sbc_collinear.toml`` (two speeds, a nearly
Gaussian posterior; 16 walkers, seed 1) the DE mixture's tau was 5.7 steps and it converged by
the rule below in 300 steps; the stretch move's tau was 20 and it had not converged after 400. Each half-step's walkers (the half of
the ensemble that moves together) are evaluated together, as one batch through
:func:`recon.analysis.executors.run_all` (in this process, a process pool or Dask), whose results
come back in task order: with emcee's random state seeded from ``--seed``, the chain is the same
whatever the number of workers. The walkers start from the prior (a walker whose draw cannot
run is drawn again, at most ``REDRAWS`` times).

Convergence (checked every ``CHECK_EVERY`` steps; the run stops at the first check that passes,
or after ``steps``):

1. the integrated autocorrelation time tau of every unknown (emcee's estimate over the walkers,
   the primary measure for an ensemble) changed by less than ``TAU_CHANGE`` (5 %) since the
   previous check, and
2. the chain is at least ``TAU_LENGTHS`` (50) times the largest tau long, and
3. after the burn-in, the bulk and tail effective sample sizes of every unknown (arviz, the
   walkers taken as chains) are at least ``ESS_MIN`` (400).

The ensemble caveat: the walkers are not independent chains (each move of a walker is drawn
along the line to another walker), so arviz's split R-hat and ESS across walkers, which assume
independent chains, are indicative only: R-hat near 1 shows the walkers agree, not that they
are independent; tau, computed for the ensemble, is the measure the stopping rule leans on.

What is kept: the burn-in is ``min(max(ceil(2 max tau), J), steps // 2)`` steps, where J is the
first step from which every walker stays within the log-posterior range of the chain's second
half (:func:`joined`: the walkers start from the prior, and one that lingers in its tail is not
yet a draw of the posterior); the kept draws (``posterior.csv``, the statistics) are
thinned by ``max(1, floor(min tau / 2))`` (emcee's documentation's rule of thumb). ESS, R-hat
and tau are computed on the whole chain after the burn-in, unthinned.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from recon.errors import ReconError
from recon.scene.evidence import SIGMA_MET, Unknown

__all__ = ["TOLERANCE_SIGMAS", "MOVES", "moves_of", "ESS_MIN", "TAU_LENGTHS", "TAU_CHANGE", "CHECK_EVERY", "QUANTITIES", "DIRECTIONS",
           "evidence_sigma", "log_likelihood", "unusable", "log_prior", "prior_draws", "default_walkers", "joined",
           "PosteriorRun", "sample_posterior", "stats", "summarize", "output_names"]

#: a tolerance is read as this many standard deviations (the rule by which a std is met)
TOLERANCE_SIGMAS = SIGMA_MET
#: the least bulk and tail effective sample size of every unknown for a converged chain
ESS_MIN = 400.0
#: the chain must be at least this many autocorrelation times long
TAU_LENGTHS = 50.0
#: ... and tau must have changed by less than this share since the previous check
TAU_CHANGE = 0.05
#: steps between two convergence checks
CHECK_EVERY = 25
#: a walker whose prior draw cannot run is drawn again at most this many times
REDRAWS = 5
#: the probability of the highest-density interval in summary.json (``hdi94``)
HDI_PROB = 0.94
#: the ensemble's moves by name (``--moves``): emcee move objects with their weights
MOVES = ("de", "stretch")


def moves_of(name: str):  # type: ignore[no-untyped-def]
    """emcee's moves for ``name`` (:data:`MOVES`, module doc)."""
    import emcee

    if name == "de":
        return [(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)]
    if name == "stretch":
        return emcee.moves.StretchMove()
    raise ReconError(f"--moves: unknown moves '{name}'; use {' or '.join(MOVES)}")


#: the derived outputs of each vehicle (``ID.QUANTITY``), SI; directions in degrees
QUANTITIES = ("speed_at_contact", "delta_v", "ees", "pdof_deg", "rest_x", "rest_y", "rest_heading_deg")
#: the outputs that are directions, with the interval they are given in: PDOF (SAE J224) in
#: [0, 360), headings in (-180, 180] (README Conventions)
DIRECTIONS = {"pdof_deg": 0.0, "rest_heading_deg": -180.0}


# --------------------------------------------------------------------------- the model

def evidence_sigma(residual: dict, *, tolerance_sigmas: float = TOLERANCE_SIGMAS) -> float:
    """The standard deviation of one piece of evidence, from the residual's common fields: its
    ``std``, or its ``tolerance`` / ``tolerance_sigmas`` (module doc).

    >>> evidence_sigma({"scale": 0.5, "scale_kind": "tolerance"}), evidence_sigma({"scale": 0.5, "scale_kind": "std"})
    (0.25, 0.5)
    """
    scale = float(residual["scale"])
    return scale / tolerance_sigmas if residual["scale_kind"] == "tolerance" else scale


def unusable(residuals: Sequence[dict]) -> str:
    """Why these residuals give no likelihood ("" when they all do): a residual that is not a
    finite number (no impact for impact evidence) or is flagged (rest evidence against a vehicle
    still moving); one short reason, the same for every trial that fails the same way."""
    for r in residuals:
        value = r["residual"]
        if value is None or not math.isfinite(float(value)):
            return f"{r['label']}: the run cannot give it (no impact for that vehicle)"
        if r.get("flag"):
            return f"{r['label']}: {r['flag'].split(' at ')[0]} when the run stopped (no rest position)"
    return ""


def log_likelihood(residuals: Sequence[dict], *, tolerance_sigmas: float = TOLERANCE_SIGMAS,
                   sigma_scale: float = 1.0) -> float:
    """The log-likelihood of the evidence given one run, up to a constant that does not depend on
    the unknowns: ``-1/2 sum (residual / sigma)^2`` over the residuals (module doc), or ``-inf``
    when a residual cannot be had (:func:`unusable`).

    ``sigma`` is :func:`evidence_sigma` times ``sigma_scale`` (1: the evidence as stated; the
    simulation-based calibration's check runs a likelihood whose sigma is off on purpose).
    """
    if unusable(residuals):
        return -math.inf
    total = 0.0
    for r in residuals:
        z = float(r["residual"]) / (evidence_sigma(r, tolerance_sigmas=tolerance_sigmas) * sigma_scale)
        total += z * z
    return -0.5 * total


def _support(u: Unknown) -> tuple[float, float]:
    return u.bounds


def log_prior(unknowns: Sequence[Unknown], x: Sequence[float]) -> float:
    """The log prior density of the values ``x`` (in the unknowns' order), up to a constant:
    ``-inf`` outside any unknown's bounds; a uniform adds 0, a normal ``-z^2 / 2`` (truncated to
    its bounds), a triangular the log of its density."""
    total = 0.0
    for u, value in zip(unknowns, x):
        lo, hi = _support(u)
        if not lo <= value <= hi:
            return -math.inf
        p = u.parameters
        if u.prior == "normal":
            total += -0.5 * ((value - p[0]) / p[1]) ** 2 if p[1] > 0 else 0.0
        elif u.prior == "triangular" and p[2] > p[0]:
            a, c, b = p
            density = (2.0 * (value - a) / ((b - a) * (c - a)) if value < c else
                       2.0 * (b - value) / ((b - a) * (b - c)) if value > c else 2.0 / (b - a))
            if density <= 0.0:
                return -math.inf
            total += math.log(density)
    return total


def prior_draws(unknowns: Sequence[Unknown], rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` draws of the unknowns from their priors truncated to their bounds, shape ``(n, len)``
    (a draw outside the bounds, which only a normal prior gives, is drawn again)."""
    out = np.empty((n, len(unknowns)))
    for j, u in enumerate(unknowns):
        lo, hi = _support(u)
        column = u.sample(rng, n)
        for _ in range(100):
            outside = (column < lo) | (column > hi)
            if not outside.any():
                break
            column[outside] = u.sample(rng, int(outside.sum()))
        out[:, j] = np.clip(column, lo, hi)
    return out


def default_walkers(dimensions: int) -> int:
    """The default ensemble: ``max(16, 4 * dimensions)`` walkers (emcee needs at least twice the
    dimensions; more walkers explore a correlated posterior better)."""
    return max(16, 4 * dimensions)


# --------------------------------------------------------------------------- one trial

def output_names(vehicles: Sequence[str]) -> list[str]:
    """``ID.QUANTITY`` for every vehicle and :data:`QUANTITIES`, in that order."""
    return [f"{v}.{q}" for v in vehicles for q in QUANTITIES]


@dataclass(frozen=True)
class Point:
    """What one trial gives the sampler: its log-likelihood, its derived outputs (in
    :func:`output_names` order, nan where it has none), whether it meets every piece of evidence
    (the evidence-consistent region of the pictures) and, if it failed, why."""

    log_likelihood: float
    outputs: tuple
    consistent: bool = False
    failure: str = ""


def point_of(problem, values: dict, vehicles: Sequence[str], *, tolerance_sigmas: float = TOLERANCE_SIGMAS,  # type: ignore[no-untyped-def]
             sigma_scale: float = 1.0) -> Point:
    """Run the problem with these values (:func:`recon.analysis.reconstruct.evaluate`) and read it."""
    from recon.analysis.reconstruct import evaluate

    trial = evaluate(problem, values)
    outputs = tuple(float(trial.outputs.get(name, math.nan)) for name in output_names(vehicles))
    if trial.error:
        return Point(-math.inf, outputs, False, f"the run failed: {trial.error}")
    why = unusable(trial.residuals)
    if why:
        return Point(-math.inf, outputs, False, why)
    return Point(log_likelihood(trial.residuals, tolerance_sigmas=tolerance_sigmas, sigma_scale=sigma_scale),
                 outputs, bool(trial.consistent))


def _point_task(task: tuple) -> Point:
    problem, values, vehicles, tolerance_sigmas, sigma_scale = task
    return point_of(problem, values, vehicles, tolerance_sigmas=tolerance_sigmas, sigma_scale=sigma_scale)


class _Interrupted(Exception):
    """Ctrl-C during a batch."""


class _Batch:
    """emcee's log-probability of a whole batch of walkers (``vectorize=True``): each walker's
    trial run through :func:`run_all`, in order; counts the evaluations and the failures."""

    def __init__(self, problem, names: list[str], fixed: dict, vehicles: list[str], *, workers: int | None,  # type: ignore[no-untyped-def]
                 executor: str, scheduler: Any, tolerance_sigmas: float, sigma_scale: float) -> None:
        self.problem, self.names, self.fixed, self.vehicles = problem, names, fixed, vehicles
        self.workers, self.executor, self.scheduler = workers, executor, scheduler
        self.tolerance_sigmas, self.sigma_scale = tolerance_sigmas, sigma_scale
        self.unknowns = [u for u in problem.unknowns if u.name in names]
        self.width = len(output_names(vehicles)) + 2  # outputs, consistent, log-likelihood
        self.evaluations = 0
        self.failures: Counter = Counter()
        self.pool: Any = None  #: an open WorkerPool for the whole run (process executor)

    def points(self, coords: np.ndarray) -> list[Point | None]:
        """The points of these walkers; None where the prior is zero (no run)."""
        from recon.analysis.executors import Failed, run_all

        tasks, where = [], []
        for k, x in enumerate(np.atleast_2d(coords)):
            if math.isfinite(log_prior(self.unknowns, x)):
                values = {**self.fixed, **{n: float(v) for n, v in zip(self.names, x)}}
                tasks.append((self.problem, values, self.vehicles, self.tolerance_sigmas, self.sigma_scale))
                where.append(k)
        results = run_all(_point_task, tasks, workers=self.workers, executor=self.executor,
                          scheduler=self.scheduler, progress=False, label="trials", pool=self.pool) if tasks else []
        if any(r is None for r in results):
            raise _Interrupted
        out: list[Point | None] = [None] * len(np.atleast_2d(coords))
        nan = tuple([math.nan] * (self.width - 2))
        for k, r in zip(where, results):
            point = Point(-math.inf, nan, False, f"the run failed: {r.reason}") if isinstance(r, Failed) else r
            self.evaluations += 1
            if point.failure:
                self.failures[point.failure] += 1
            out[k] = point
        return out

    def __call__(self, coords: np.ndarray) -> list[tuple[float, np.ndarray]]:
        out = []
        for x, point in zip(np.atleast_2d(coords), self.points(coords)):
            blob = np.full(self.width, math.nan)
            if point is None:
                out.append((-math.inf, blob))
                continue
            blob[:-2] = point.outputs
            blob[-2] = 1.0 if point.consistent else 0.0
            blob[-1] = point.log_likelihood
            out.append((log_prior(self.unknowns, x) + point.log_likelihood, blob))
        return out


# --------------------------------------------------------------------------- the run

@dataclass
class PosteriorRun:
    """The outcome of :func:`sample_posterior`."""

    names: list  #: the sampled unknowns' names (those with a range)
    fixed: dict  #: unknowns with no range, at their one value
    vehicles: list
    chain: np.ndarray  #: (steps, walkers, unknowns)
    log_prob: np.ndarray  #: (steps, walkers): log prior + log likelihood
    blobs: np.ndarray  #: (steps, walkers, outputs + 2): outputs, consistent, log-likelihood
    acceptance_fraction: np.ndarray  #: (walkers,)
    evaluations: int
    failed: int
    failures: dict  #: {reason: count}
    converged: bool
    converged_reason: str
    tau: list  #: per unknown, at the last check (nan if none)
    burn: int
    thin: int
    checks: list = field(default_factory=list)  #: [{step, tau: [...], ess_bulk_min, ess_tail_min}]
    interrupted: bool = False
    walkers: int = 0
    seed: int = 0
    initial_failed: int = 0  #: walkers whose start could not run after every redraw
    moves: str = "de"

    @property
    def steps(self) -> int:
        """How many steps the chain has."""
        return int(self.chain.shape[0])

    @property
    def outputs(self) -> list[str]:
        return output_names(self.vehicles)

    def kept(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The kept draws, after the burn-in and thinned: ``(chain, log_prob, blobs)``, each of
        shape ``(kept steps, walkers, ...)``."""
        sl = slice(self.burn, None, self.thin)
        return self.chain[sl], self.log_prob[sl], self.blobs[sl]


def _ess(samples: np.ndarray, method: str) -> float:
    """arviz's ESS of ``samples`` (walkers, draws); nan when it cannot be had."""
    az = _arviz()
    finite = samples[np.all(np.isfinite(samples), axis=1)] if samples.ndim == 2 else samples
    if finite.size < 8 or finite.shape[1] < 4:
        return math.nan
    if np.ptp(finite) == 0.0:
        return math.nan
    return float(az.ess(finite, method=method))


def _rhat(samples: np.ndarray) -> float:
    az = _arviz()
    finite = samples[np.all(np.isfinite(samples), axis=1)]
    if finite.shape[0] < 2 or finite.shape[1] < 4 or np.ptp(finite) == 0.0:
        return math.nan
    return float(az.rhat(finite, method="rank"))


def _arviz():  # type: ignore[no-untyped-def]
    """arviz, imported without its announcement of a coming refactor (a FutureWarning at import)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import arviz

    return arviz


def _tau(chain: np.ndarray) -> np.ndarray:
    """emcee's integrated autocorrelation time of each column of ``chain`` (steps, walkers, n),
    an estimate however short the chain (nan where it has no spread)."""
    from emcee.autocorr import integrated_time

    out = np.full(chain.shape[2], math.nan)
    for j in range(chain.shape[2]):
        column = chain[:, :, j]
        if column.shape[0] < 2 or not np.all(np.isfinite(column)) or np.ptp(column) == 0.0:
            continue
        with np.errstate(invalid="ignore", divide="ignore"):  # a walker that has not moved: no estimate
            out[j] = float(integrated_time(column[:, :, None], quiet=True, tol=0)[0])
    return out


def joined(log_prob: np.ndarray) -> int:
    """The first step from which every walker stays within the log-posterior range of the chain's
    second half (``log_prob``: steps, walkers): a walker that starts far out in the prior's tail
    and lingers there is burn-in, however short tau says the burn-in may be.

    >>> lp = np.zeros((10, 3)); lp[:4, 1] = -50.0
    >>> joined(lp)
    4
    """
    steps = log_prob.shape[0]
    if steps < 2:
        return 0
    second = log_prob[steps // 2:]
    finite = second[np.isfinite(second)]
    if not len(finite):
        return steps // 2
    low = float(finite.min())
    below = np.where(np.any(~(log_prob[: steps // 2] >= low), axis=1))[0]
    return int(below[-1]) + 1 if len(below) else 0


def _burn_thin(tau: np.ndarray, steps: int, log_prob: np.ndarray | None = None) -> tuple[int, int]:
    """The burn-in and the thinning of the module doc."""
    finite = tau[np.isfinite(tau)]
    if not len(finite):
        return steps // 2, 1
    burn = int(math.ceil(2.0 * finite.max()))
    if log_prob is not None:
        burn = max(burn, joined(log_prob))
    return min(burn, steps // 2), max(1, int(math.floor(0.5 * finite.min())))


def _check(chain: np.ndarray, previous: np.ndarray | None, log_prob: np.ndarray | None = None) -> tuple[bool, str, dict]:
    """The convergence rule of the module doc on the chain so far: (converged, why, numbers)."""
    steps = chain.shape[0]
    tau = _tau(chain)
    burn, _ = _burn_thin(tau, steps, log_prob)
    after = chain[burn:]
    ess_bulk = [_ess(after[:, :, j].T, "bulk") for j in range(chain.shape[2])]
    ess_tail = [_ess(after[:, :, j].T, "tail") for j in range(chain.shape[2])]
    numbers = {"step": steps, "tau": [float(t) for t in tau], "ess_bulk_min": float(np.nanmin(ess_bulk))
               if np.isfinite(ess_bulk).any() else math.nan,
               "ess_tail_min": float(np.nanmin(ess_tail)) if np.isfinite(ess_tail).any() else math.nan}
    if not np.all(np.isfinite(tau)):
        return False, "the autocorrelation time cannot be estimated yet (a walker has not moved)", numbers
    change = (np.abs(previous - tau) / tau).max() if previous is not None and np.all(np.isfinite(previous)) else math.inf
    numbers["tau_change"] = float(change)
    lengths = steps / tau.max()
    ess_min = min(numbers["ess_bulk_min"], numbers["ess_tail_min"])
    facts = (f"largest tau {tau.max():.3g} steps, the chain {lengths:.3g} of them long "
             f"(needs {TAU_LENGTHS:g}), tau changed {change * 100:.3g} % since the previous check "
             f"(needs < {TAU_CHANGE * 100:g} %), least ESS {ess_min:.4g} (needs {ESS_MIN:g})")
    ok = lengths >= TAU_LENGTHS and change < TAU_CHANGE and math.isfinite(ess_min) and ess_min >= ESS_MIN
    return bool(ok), facts, numbers


def sample_posterior(problem, *, walkers: int | None = None, steps: int = 2000, seed: int = 0,  # type: ignore[no-untyped-def]
                     workers: int | None = None, executor: str = "process", scheduler: Any = None,
                     progress: bool = True, tolerance_sigmas: float = TOLERANCE_SIGMAS, sigma_scale: float = 1.0,
                     check_every: int = CHECK_EVERY, moves: str = "de", on_check: Callable[[dict], None] | None = None) -> PosteriorRun:
    """Sample the posterior of ``problem`` (a :class:`recon.analysis.reconstruct.Problem`) until it
    converges or for ``steps`` steps (module doc); Ctrl-C stops it with what it has
    (``interrupted``). Deterministic for a seed, whatever ``workers``."""
    import emcee

    from recon.plumbing.terminal import progress as progress_bar

    names = [u.name for u in problem.unknowns if u.bounds[1] > u.bounds[0]]
    fixed = {u.name: float(u.bounds[0]) for u in problem.unknowns if not u.bounds[1] > u.bounds[0]}
    if not names:
        raise ReconError(f"{problem.path}: unknowns: a posterior needs at least one unknown with a range "
                         "(every one is fixed: lo = hi)")
    ndim = len(names)
    n_walkers = walkers or default_walkers(ndim)
    least = max(2 * ndim, 4 if moves == "de" else 2)
    if n_walkers < least:
        raise ReconError(f"--walkers: the ensemble needs at least twice as many walkers as unknowns"
                         f"{' and, with the de moves, two in each half (4)' if moves == 'de' else ''}: "
                         f"at least {least}, got {n_walkers}")
    vehicles = sorted(str(v["id"]) for v in problem.data.get("vehicles", []))
    batch = _Batch(problem, names, fixed, vehicles, workers=workers, executor=executor, scheduler=scheduler,
                   tolerance_sigmas=tolerance_sigmas, sigma_scale=sigma_scale)
    unknowns = [u for u in problem.unknowns if u.name in names]
    rng = np.random.default_rng(seed)
    sampler = emcee.EnsembleSampler(n_walkers, ndim, batch, vectorize=True, blobs_dtype=float, moves=moves_of(moves))
    interrupted = False
    converged, reason = False, ""
    checks: list = []
    initial_failed = 0
    bar = progress_bar(steps, "posterior", enabled=progress, unit="step")
    from recon.analysis.executors import WorkerPool, default_workers

    pool = WorkerPool(workers or default_workers()) if executor == "process" and (workers or default_workers()) > 1 \
        else None
    batch.pool = pool
    try:
        coords = prior_draws(unknowns, rng, n_walkers)
        results = batch(coords)
        for _ in range(REDRAWS):
            bad = [k for k, (lp, _) in enumerate(results) if not math.isfinite(lp)]
            if not bad:
                break
            coords[bad] = prior_draws(unknowns, rng, len(bad))
            for k, r in zip(bad, batch(coords[bad])):
                results[k] = r
        log_prob0 = np.array([lp for lp, _ in results])
        initial_failed = int(np.sum(~np.isfinite(log_prob0)))
        if initial_failed == n_walkers:
            raise ReconError(f"{problem.path}: no walker could start: every draw from the prior failed "
                             f"({batch.failures.most_common(1)[0][0] if batch.failures else 'no run'}); "
                             "check the unknowns' ranges")
        state = emcee.State(coords, log_prob=log_prob0, blobs=np.array([b for _, b in results]),
                            random_state=np.random.RandomState(seed).get_state())
        previous = None
        for _ in sampler.sample(state, iterations=steps, skip_initial_state_check=True):
            bar.update(1)
            if sampler.iteration % check_every == 0:
                converged, reason, numbers = _check(sampler.get_chain(), previous, sampler.get_log_prob())
                previous = np.asarray(numbers["tau"])
                checks.append(numbers)
                bar.set_postfix_str(f"tau {np.nanmax(previous):.3g}" if np.isfinite(previous).any() else "tau ?",
                                    refresh=False)
                if on_check is not None:
                    on_check(numbers)
                if converged:
                    break
    except (_Interrupted, KeyboardInterrupt):
        interrupted = True
    finally:
        bar.close()
        if pool is not None:
            pool.__exit__(None, None, None)
    if sampler.iteration == 0:
        raise KeyboardInterrupt("the posterior stopped before its first step finished; nothing written")
    chain, log_prob = sampler.get_chain(), sampler.get_log_prob()
    tau = _tau(chain)
    if not converged:
        done, why, _ = _check(chain, previous, log_prob) if not checks or checks[-1]["step"] != chain.shape[0] \
            else (False, reason, {})
        why = why or reason
        head = (f"interrupted (Ctrl-C) after {chain.shape[0]} steps" if interrupted else
                f"not converged after {chain.shape[0]} steps (--steps {steps})")
        reason = f"{head}: {why}" if why else head
    else:
        reason = f"converged after {chain.shape[0]} steps: {reason}"
    burn, thin = _burn_thin(tau, chain.shape[0], log_prob)
    return PosteriorRun(names=names, fixed=fixed, vehicles=vehicles, chain=chain, log_prob=log_prob,
                        blobs=sampler.get_blobs(), acceptance_fraction=np.asarray(sampler.acceptance_fraction),
                        evaluations=batch.evaluations, failed=sum(batch.failures.values()),
                        failures=dict(batch.failures.most_common()), converged=converged and not interrupted,
                        converged_reason=reason, tau=[float(t) for t in tau], burn=burn, thin=thin, checks=checks,
                        interrupted=interrupted, walkers=n_walkers, seed=seed, initial_failed=initial_failed,
                        moves=moves)


# --------------------------------------------------------------------------- the numbers

def _unwrapped(values: np.ndarray, low: float) -> tuple[np.ndarray, Callable[[float], float]]:
    """Directions about their circular mean, as a line (no jump at the wrap), and the map back to
    ``[low, low + 360)`` (``low = -180``: (-180, 180])."""
    finite = values[np.isfinite(values)]
    if not len(finite):
        return values, lambda v: v
    r = np.radians(finite)
    mean = math.degrees(math.atan2(float(np.mean(np.sin(r))), float(np.mean(np.cos(r)))))
    line = mean + ((values - mean + 180.0) % 360.0 - 180.0)

    def back(v: float) -> float:
        if low == -180.0:
            w = (v + 180.0) % 360.0 - 180.0
            return 180.0 if w == -180.0 else w
        return v % 360.0

    return line, back


def stats(samples: np.ndarray, thin: int = 1, *, direction: float | None = None) -> dict:
    """STATS of one quantity: ``samples`` (walkers, draws after the burn-in, unthinned).

    ``{mean, sd, median, q05, q95, hdi94: [lo, hi], ess_bulk, ess_tail, r_hat, tau}``: the
    moments, quantiles and the 94 % highest-density interval of the kept (thinned) draws; ESS,
    split R-hat (arviz, walkers as chains: see the ensemble caveat) and tau of the unthinned
    draws. A direction (``direction``: the low end of its interval) is summarised about its
    circular mean (so that an interval does not break at the wrap), its values then given in
    its interval; ``None`` for what cannot be had (no finite draw)."""
    az = _arviz()
    samples = np.asarray(samples, dtype=float)
    back: Callable[[float], float] = lambda v: v  # noqa: E731
    if direction is not None:
        samples, back = _unwrapped(samples, direction)
    kept = samples[:, ::thin].ravel()
    kept = kept[np.isfinite(kept)]
    if not len(kept):
        return {k: None for k in ("mean", "sd", "median", "q05", "q95", "hdi94", "ess_bulk", "ess_tail", "r_hat", "tau")}
    q05, median, q95 = (float(v) for v in np.percentile(kept, [5.0, 50.0, 95.0]))
    hdi = [float(v) for v in az.hdi(kept, hdi_prob=HDI_PROB)] if len(kept) > 2 and np.ptp(kept) > 0 else \
        [float(kept.min()), float(kept.max())]
    tau = _tau(samples.T[:, :, None])[0] if samples.shape[1] > 1 else math.nan
    out = {"mean": back(float(kept.mean())), "sd": float(kept.std(ddof=1)) if len(kept) > 1 else 0.0,
           "median": back(median), "q05": back(q05), "q95": back(q95), "hdi94": [back(hdi[0]), back(hdi[1])],
           "ess_bulk": _ess(samples, "bulk"), "ess_tail": _ess(samples, "tail"), "r_hat": _rhat(samples),
           "tau": float(tau)}
    if direction is not None:
        out["circular"] = True
    return out


def summarize(run: PosteriorRun) -> dict:
    """summary.json's numbers: ``{unknowns: {NAME: STATS}, outputs: {ID.QUANTITY: STATS},
    acceptance_fraction, evaluations, failed, converged, converged_reason}`` and what the run was
    (steps, walkers, burn-in, thinning, kept draws, tau, the failures by reason, the checks)."""
    after = slice(run.burn, None)
    unknowns = {name: stats(run.chain[after, :, j].T, run.thin) for j, name in enumerate(run.names)}
    outputs = {}
    for j, name in enumerate(run.outputs):
        quantity = name.split(".", 1)[1]
        outputs[name] = stats(run.blobs[after, :, j].T, run.thin, direction=DIRECTIONS.get(quantity))
    kept = run.chain[after][::run.thin]
    return {"unknowns": unknowns, "outputs": outputs,
            "acceptance_fraction": float(np.mean(run.acceptance_fraction)),
            "evaluations": run.evaluations, "failed": run.failed, "converged": run.converged,
            "converged_reason": run.converged_reason, "interrupted": run.interrupted,
            "walkers": run.walkers, "moves": run.moves, "seed": run.seed, "steps": run.steps, "burn_in": run.burn, "thin": run.thin,
            "draws": int(kept.shape[0] * kept.shape[1]), "fixed": run.fixed, "tau": dict(zip(run.names, run.tau)),
            "failures": run.failures, "initial_failed": run.initial_failed, "checks": run.checks,
            "rules": {"tolerance_sigmas": TOLERANCE_SIGMAS, "ess_min": ESS_MIN, "tau_lengths": TAU_LENGTHS,
                      "tau_change": TAU_CHANGE, "check_every": CHECK_EVERY, "hdi_prob": HDI_PROB,
                      "likelihood": "Gaussian in each residual; sigma = std, or tolerance / 2",
                      "burn_in": "min(max(ceil(2 max tau), every walker within the second half's log-posterior range), steps // 2)", "thin": "max(1, floor(min tau / 2))"}}
