"""The kernels compile once on a machine, all at once, saying so -- and never again after that.

``recon.simulation.compiled.compile_kernels`` fills numba's cache with every kernel recon calls, in the
specializations a run asks for (its units call them as the engine does), in parallel processes;
the command line calls it before any command that simulates, and the test session before its
workers start (``conftest.py``). A cached kernel is valid for its own module's source and for
those of the kernel modules it calls into (``recon.geometry.kernels.source_stamp``), so an edit
of one recompiles every kernel holding its code and no stale machine code runs.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from recon.simulation import compiled
from scenes import ROOT

NO_COMPILE_AFTER = r"""
import glob, json, sys
import numba.core.event as ev
import recon
compiled = []
def record(event):
    if event.is_start and event.data and event.data.get("dispatcher") is not None:
        d = event.data["dispatcher"]
        compiled.append(d.py_func.__module__ + "." + d.py_func.__qualname__)
class Recorder(ev.Listener):
    def on_start(self, event):
        record(event)
    def on_end(self, event):
        pass
ev.register("numba:compile", Recorder())
paths = sorted(glob.glob("scenes/*.toml")) + ["scenes/ricsac/ricsac01.toml"]
for path in paths:  # (short runs: each kernel is called with the argument types of every step by then)
    recon.simulate(recon.load_scene(path), duration=0.6)
recon.simulate(recon.load_scene("scenes/paper_table1.toml"), impact_model="rigid", duration=0.6)
print(json.dumps({"runs": len(paths) + 1, "compiled": sorted(set(compiled))}))
"""


def _cache_in_use() -> bool:
    from recon.geometry import kernels as gk

    return os.environ.get("NUMBA_DISABLE_JIT") != "1" and type(getattr(gk.ring_signed_area, "_cache", None)).__name__ \
        not in ("NullCache", "NoneType")


@pytest.mark.skipif(not _cache_in_use(), reason="no numba cache in this environment: every process compiles")
def test_no_run_compiles_anything_once_the_kernels_are_compiled():
    """Every bundled scene (incremental and rigid, tires, obstacles, meshes, a pre-impact phase,
    CRASH3; 0.6 s of each, impact and run-out) in a fresh process after compile_kernels: numba
    compiles nothing -- the units gave the cache every specialization a run calls."""
    assert compiled.compile_kernels(stream=io.StringIO()) is False  # the session compiled them (conftest)
    done = subprocess.run([sys.executable, "-c", NO_COMPILE_AFTER], cwd=ROOT, capture_output=True, text=True,
                          timeout=600, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert done.returncode == 0, done.stderr[-2000:]
    got = json.loads(done.stdout.strip().splitlines()[-1])
    assert got["runs"] >= 15
    assert got["compiled"] == []


def test_the_plan_gives_every_unit_to_one_worker_and_spreads_them():
    assert set(compiled.UNIT_SECONDS) == set(compiled.UNITS)  # every unit has its measured cost
    for jobs in (1, 2, 3, 8):
        plan = compiled._plan(jobs)
        units = [u for names in plan for u in names]
        assert sorted(units) == sorted(compiled.UNITS)
        assert len(plan) == min(jobs, len(compiled.UNITS))
    total = sum(compiled.UNIT_SECONDS.values())
    assert compiled.compile_estimate(1) == pytest.approx(total + compiled._WORKER_START)
    assert compiled.compile_estimate(2) < compiled.compile_estimate(1)
    assert compiled.compile_estimate(2) >= max(compiled.UNIT_SECONDS.values())
    assert compiled.compile_estimate(2) >= total / 2


def test_the_command_says_it_compiles_in_one_line_on_any_stderr(monkeypatch, capsys, tmp_path):
    """Not only on a terminal: one line on standard error, what it does and the estimate, finished
    with the time it took; then the run as usual (the compile itself stubbed here: the slow test
    below does it for real)."""
    from recon.cli import main

    calls = []
    monkeypatch.setattr(compiled, "uncached_kernels", lambda impact_only=False: ["split_ring"])
    monkeypatch.setattr(compiled, "_compile_in_workers", lambda plan: calls.append(plan))
    monkeypatch.setattr(compiled, "load_kernels", lambda: calls.append("load"))
    monkeypatch.setattr(compiled, "compile_jobs", lambda: 2)
    assert main(["run", str(ROOT / "scenes" / "paper_table1.toml"), "--out", str(tmp_path), "--no-pictures"]) == 0
    err = capsys.readouterr().err
    notice = [line for line in err.splitlines() if line.startswith("recon: compiling")]
    assert len(notice) == 1, err
    estimate = compiled.compile_estimate(2)
    assert f"(about {estimate:.0f} s on 2 cores)... done in " in notice[0]
    assert calls == [compiled._plan(2), "load"]
    assert (tmp_path / "result.json").is_file()


def test_nothing_is_said_or_compiled_when_the_cache_is_full(monkeypatch):
    monkeypatch.setattr(compiled, "uncached_kernels", lambda impact_only=False: [])
    monkeypatch.setattr(compiled, "_compile_in_workers", lambda plan: pytest.fail("compiled"))
    out = io.StringIO()
    assert compiled.compile_kernels(stream=out) is False
    assert out.getvalue() == ""


def _write(path: Path, text: str) -> None:
    path.write_text(textwrap.dedent(text), encoding="utf-8")


CALL_G = ("import sys; sys.path.insert(0, sys.argv[1]); from kmods import b; "
          "print(b.g(1.0), sum(b.g.stats.cache_hits.values()))")


@pytest.mark.slow  # compiles kernels of a copied module with a cold cache (about 4 s of CPU)
def test_a_cached_kernel_follows_the_kernels_it_calls_in_another_module(tmp_path):
    """numba alone would keep b.g's machine code, with a.f inside it, after a.f changed."""
    pkg = tmp_path / "kmods"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("", encoding="utf-8")
    _write(pkg / "a.py", """
        from recon.geometry.kernels import jit

        @jit
        def f(x):
            return x + 1.0
        """)
    _write(pkg / "b.py", """
        from recon.geometry.kernels import jit
        from kmods.a import f

        @jit
        def g(x):
            return 2.0 * f(x)
        """)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join((str(ROOT), os.environ.get("PYTHONPATH", ""))))

    def g_of_1() -> tuple[float, int]:
        done = subprocess.run([sys.executable, "-c", CALL_G, str(tmp_path)], capture_output=True, text=True,
                              env=env, timeout=300)
        assert done.returncode == 0, done.stderr[-2000:]
        value, hits = done.stdout.split()
        return float(value), int(hits)

    assert g_of_1()[0] == 4.0
    assert g_of_1() == (4.0, 1)  # the second process loads g from the cache
    _write(pkg / "a.py", """
        from recon.geometry.kernels import jit

        @jit
        def f(x):
            return x + 2.0
        """)
    assert g_of_1()[0] == 6.0  # recompiled with the new f, not the cached 4.0


@pytest.mark.slow  # compile workers in fresh processes (about 3 s of CPU)
def test_compile_workers_write_each_cache_entry_under_the_lock(tmp_path):
    """Two workers that compile two specializations of one kernel at once must not pair one's
    index with the other's data: a worker's write waits for the lock of its cache folder."""
    import fcntl

    pkg = tmp_path / "lockmods"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("", encoding="utf-8")
    _write(pkg / "k.py", """
        from recon.geometry.kernels import jit

        @jit
        def h(x):
            return x * 3
        """)
    cache = tmp_path / "cache"
    cache.mkdir()
    script = textwrap.dedent("""
        import pathlib, sys
        sys.path.insert(0, sys.argv[1])
        from numba.core.caching import IndexDataCacheFile
        from recon.simulation.compiled import _lock_cache_writes
        _lock_cache_writes()
        locked_save = IndexDataCacheFile.save
        def save(self, key, data):  # (the test's marker: the write begins)
            pathlib.Path(sys.argv[1], "saving").touch()
            return locked_save(self, key, data)
        IndexDataCacheFile.save = save
        from lockmods import k
        k.h(2)
        print("saved")
        """)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache),
               PYTHONPATH=os.pathsep.join((str(ROOT), os.environ.get("PYTHONPATH", ""))))
    # the folder numba will write in, and its lock, taken here first
    probe = subprocess.run([sys.executable, "-c", "import sys; sys.path.insert(0, sys.argv[1]); from lockmods import k; "
                            "print(k.h._cache._cache_path)", str(tmp_path)], capture_output=True, text=True, env=env,
                           timeout=300, check=True)
    folder = Path(probe.stdout.strip())
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "recon-compile.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        worker = subprocess.Popen([sys.executable, "-c", script, str(tmp_path)], stdout=subprocess.PIPE, text=True,
                                  env=env)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and worker.poll() is None and not (tmp_path / "saving").exists():
            time.sleep(0.05)
        time.sleep(0.5)  # time enough to write two small files, had it not waited
        held = (tmp_path / "saving").exists() and worker.poll() is None and not list(folder.glob("*.nb[ic]"))
        fcntl.flock(lock, fcntl.LOCK_UN)
    out, _ = worker.communicate(timeout=120)
    assert held, "the worker wrote its cache entry while the lock was held"
    assert worker.returncode == 0 and out.strip() == "saved"
    assert list(folder.glob("*.nbi")) and list(folder.glob("*.nbc"))


@pytest.mark.slow  # compiles every kernel with a cold cache (about 20 s on two cores)
def test_the_first_run_on_a_new_machine_compiles_once_says_so_and_the_next_does_not(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    argv = [sys.executable, "-m", "recon", "run", "scenes/paper_table1.toml", "--out", str(tmp_path / "out"),
            "--no-pictures"]
    first = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert first.returncode == 0, first.stderr[-2000:]
    lines = first.stderr.splitlines()
    assert lines[0].startswith("recon: compiling the numba kernels for this machine, once (about ")
    assert " done in " in lines[0] and lines[0].endswith(" s")
    assert not any(line.startswith("recon: compiling") for line in lines[1:])
    second = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr[-2000:]
    assert "compiling" not in second.stderr
    assert json.loads((tmp_path / "out" / "result.json").read_text(encoding="utf-8"))["impacts"]
