"""Running many independent simulations: in this process, on a process pool, or on Dask.

:func:`run_all` maps a module-level function over picklable tasks and returns the results in
task order, whatever the scheduling, so a job gives the same numbers with 1 worker, 2 workers or
a Dask cluster. Failures do not stop a job:

* a task that raises becomes an :class:`Failed` entry (its message, one line);
* a worker process that dies takes its tasks with it: they are retried once on a fresh pool,
  then reported as failed;
* Ctrl-C (KeyboardInterrupt) stops the job and returns what has finished, the rest as
  ``None``, so the caller can still write its outputs.

Dask (``pip install recon[dask]``): ``executor="dask"`` with ``scheduler`` the address of a
running scheduler (``tcp://host:8786``), or a ``distributed.Client``/``LocalCluster`` object.
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any

from recon.errors import ReconError
from recon.plumbing.forking import start_method

__all__ = ["Failed", "run_all", "default_workers", "start_method", "pool_context", "WorkerPool"]


@dataclass(frozen=True)
class Failed:
    """A task that did not give a result."""

    reason: str


def default_workers() -> int:
    """Every core of this machine."""
    return max(os.cpu_count() or 1, 1)


def _safe(fn: Callable, task: Any) -> Any:
    try:
        return fn(task)
    except Exception as exc:  # one run's failure must not stop the job
        return Failed(f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}")


class WorkerPool:
    """A process pool that several :func:`run_all` calls share (``pool=``): a fit's generations
    run on the same workers, which keep their loaded kernels and their trials' scene parts,
    instead of forking new ones for every generation. ``with WorkerPool(n) as pool:``; a pool
    whose worker died is replaced on the next call."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._executor: ProcessPoolExecutor | None = None

    def executor(self, n: int) -> ProcessPoolExecutor:
        """The pool's executor (started on first use with ``max(n, workers)`` processes at most
        ``workers``)."""
        if self._executor is None:
            from recon.plumbing.terminal import installed

            self._executor = ProcessPoolExecutor(max_workers=min(max(n, 1), self.workers), mp_context=pool_context(),
                                                 initializer=_worker_start, initargs=(installed(),))
        return self._executor

    def discard(self) -> None:
        """Shut a broken (or interrupted) executor down; the next call starts another."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.discard()


def run_all(fn: Callable[[Any], Any], tasks: Sequence[Any], *, workers: int | None = None,
            executor: str = "process", scheduler: Any = None, progress: bool = True,
            label: str = "runs", bar: Any = None, pool: WorkerPool | None = None) -> list:
    """``[fn(task) for task in tasks]``, in parallel, in task order (see the module doc).

    ``progress`` draws a bar (:func:`recon.plumbing.terminal.progress`: on a terminal only, with elapsed
    time and ETA, cleared when the job ends); ``bar`` is an open bar of the caller's to advance
    instead, by one per finished task (the fit counts all its generations on one bar); ``pool`` a
    :class:`WorkerPool` to run the process pool's tasks on (else one is started for this call).
    """
    from recon.plumbing.terminal import progress as progress_bar

    tasks = list(tasks)
    own = bar is None
    if own:
        bar = progress_bar(len(tasks), label, enabled=progress, unit=label.split()[-1].rstrip("s") or "run")
    results: list = [None] * len(tasks)
    interrupted = False
    try:
        if executor == "dask":
            _run_dask(fn, tasks, scheduler, results, bar)
        elif executor == "process":
            n = min(workers or default_workers(), max(len(tasks), 1))
            if n <= 1:
                for k, task in enumerate(tasks):
                    results[k] = _safe(fn, task)
                    bar.update(1)
            else:
                _run_pool(fn, tasks, n, results, bar, pool)
        else:
            raise ReconError(f"--executor: unknown executor '{executor}'; use process or dask")
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if own:
            bar.close()  # cleared from the screen before the next line
    if interrupted:
        if not own:
            bar.clear()
        sys.stderr.write(f"interrupted: {sum(r is not None for r in results)} of {len(tasks)} {label} finished\n")
    return results


def pool_context() -> Any:
    """The multiprocessing context for a worker pool; before a fork, the kernels are loaded here
    (:func:`recon.simulation.compiled.load_kernels`) so that no worker compiles them."""
    method = start_method()
    if method == "fork":
        from recon.simulation.compiled import load_kernels

        load_kernels()
    return get_context(method)


def _worker_start(warning_lines: bool) -> None:
    """In a worker: leave Ctrl-C to the parent, which stops the job and keeps what finished (a
    worker's own KeyboardInterrupt would only print its traceback); print warnings as the
    parent does (one line each, when the command line asked for it). What the worker holds at
    its start (modules, kernels, the parent's objects after a fork) is frozen out of the cyclic
    garbage collector (``gc.freeze``): its full collections then walk only what the runs made,
    not some 150 000 objects of numba, numpy and shapely (a 60-200 ms pause every few runs)."""
    import gc

    gc.freeze()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if warning_lines:
        from recon.plumbing.terminal import install_warning_lines

        install_warning_lines()


def _run_pool(fn: Callable, tasks: list, n: int, results: list, bar: Any, shared: WorkerPool | None = None) -> None:
    pending = list(range(len(tasks)))
    for attempt in range(2):
        if not pending:
            return
        lost: list[int] = []
        own = shared is None
        pool = WorkerPool(n) if own else shared
        assert pool is not None
        try:
            executor = pool.executor(n)
            futures = {executor.submit(_safe, fn, tasks[k]): k for k in pending}
            try:
                remaining = set(futures)
                while remaining:
                    done, remaining = wait(remaining, return_when=FIRST_COMPLETED)
                    for f in done:
                        k = futures[f]
                        try:
                            results[k] = f.result()
                            bar.update(1)
                        except BrokenProcessPool:
                            lost.append(k)
            except KeyboardInterrupt:
                for f in futures:
                    f.cancel()
                pool.discard()
                raise
            if lost:
                pool.discard()  # a worker died: the next attempt (or call) starts a fresh pool
        finally:
            if own:
                pool.discard()
        pending = sorted(lost)
    for k in pending:
        results[k] = Failed("its worker process died twice")
        bar.update(1)


def _run_dask(fn: Callable, tasks: list, scheduler: Any, results: list, bar: Any) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ReconError("--executor dask: Dask is not installed; pip install 'recon[dask]'") from None
    own = False
    if scheduler is None:
        raise ReconError("--executor dask: give --scheduler ADDRESS (tcp://host:8786)")
    if isinstance(scheduler, Client):
        client = scheduler
    elif hasattr(scheduler, "scheduler_address"):
        client, own = Client(scheduler), True
    else:
        try:
            client, own = Client(str(scheduler), timeout="10s"), True
        except Exception as exc:
            raise ReconError(f"--scheduler: cannot reach the Dask scheduler at {scheduler} ({exc})") from None
    try:
        futures = client.map(_safe, [fn] * len(tasks), tasks, pure=False, retries=1)
        index = {f.key: k for k, f in enumerate(futures)}
        for future in as_completed(futures):
            k = index[future.key]
            try:
                results[k] = future.result()
            except Exception as exc:  # a worker died twice, or the cluster went away
                results[k] = Failed(f"dask: {type(exc).__name__}: {exc}")
            bar.update(1)
    finally:
        if own:
            client.close()
