"""A process pool several run_all calls share (a fit's generations), and its workers' start."""

from __future__ import annotations

import gc
import math
import os

from recon.analysis.executors import Failed, WorkerPool, run_all


def _pid(_: object) -> int:
    return os.getpid()


def _frozen(_: object) -> int:
    return gc.get_freeze_count()


def test_the_calls_of_a_shared_pool_run_on_the_same_workers() -> None:
    with WorkerPool(2) as pool:
        first = set(run_all(_pid, range(6), workers=2, progress=False, pool=pool))
        second = set(run_all(_pid, range(6), workers=2, progress=False, pool=pool))
    assert os.getpid() not in first
    assert second <= first  # no new processes for the second call
    alone = set(run_all(_pid, range(6), workers=2, progress=False))  # without a pool: workers of its own
    assert not alone & first


def test_a_shared_pool_whose_worker_died_is_replaced() -> None:
    with WorkerPool(2) as pool:
        before = set(run_all(_pid, range(4), workers=2, progress=False, pool=pool))
        died = run_all(os._exit, [3, 3], workers=2, progress=False, pool=pool)
        assert all(isinstance(r, Failed) and "died" in r.reason for r in died)
        assert run_all(math.sqrt, [4.0, 9.0], workers=2, progress=False, pool=pool) == [2.0, 3.0]
        after = set(run_all(_pid, range(4), workers=2, progress=False, pool=pool))
    assert not after & before


def test_workers_start_with_what_they_hold_frozen_out_of_the_collector() -> None:
    assert all(n > 1000 for n in run_all(_frozen, range(2), workers=2, progress=False))
