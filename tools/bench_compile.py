"""What compiling the kernels costs on a new machine: each unit and each kernel, and the first run.

Every measurement runs in a fresh interpreter with a cold numba cache of its own (an empty
``NUMBA_CACHE_DIR``), so nothing this machine compiled before counts:

* ``units``: :data:`recon.simulation.compiled.UNITS` one after the other in one process, as
  ``load_kernels`` does: each unit's CPU time and wall time (after the units before it, whose
  shared kernels it then finds compiled), and each kernel numba compiled on the way, with its
  wall time (inclusive of the kernels it calls that were not compiled yet), largest first;
* ``alone``: each unit in a process of its own (what a compile worker pays for it);
* ``parallel``: ``compile_kernels(jobs)`` for each ``--jobs``: wall time, and CPU time of the
  process and its workers;
* ``first-run``: ``recon run scenes/paper_table1.toml --no-pictures`` with a cold cache, then
  again: wall time, and what the first printed on standard error.

CPU times are the fairer figure on a shared machine (the load average is printed before each
part); wall times are what a user waits.

    python tools/bench_compile.py [--parts units,alone,parallel,first-run] [--jobs 1,2] [--base main]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import add_argument, load_average, open_trees  # noqa: E402

UNITS_SCRIPT = r"""
import json, sys, time
import numba.core.event as ev
try:
    from recon.simulation import compiled
except ImportError:  # a base from before issue 26's layout
    from recon import compiled
UNITS = getattr(compiled, "UNITS", None) or {"load_kernels": compiled.load_kernels}  # (a base without units)
names = sys.argv[1:] or list(UNITS)
units, kernels = [], {}
for name in names:
    c0, w0 = time.process_time(), time.perf_counter()
    with ev.install_recorder("numba:compile") as rec:
        UNITS[name]()
    units.append([name, time.process_time() - c0, time.perf_counter() - w0])
    depth, starts = 0, []
    for ts, e in rec.buffer:
        d = e.data.get("dispatcher") if e.data else None
        label = (d.py_func.__module__.rsplit(".", 1)[-1] + "." + d.py_func.__name__) if d is not None else "?"
        if e.is_start:
            starts.append((label, ts))
        else:
            label, t = starts.pop()
            if label.split(".")[0].endswith("kernels"):
                kernels[label] = kernels.get(label, 0.0) + (ts - t if not any(s[0] == label for s in starts) else 0.0)
print(json.dumps({"units": units, "kernels": kernels}))
"""

PARALLEL_SCRIPT = r"""
import json, resource, sys, time
try:
    from recon.simulation import compiled
except ImportError:  # a base from before issue 26's layout
    from recon import compiled
jobs = int(sys.argv[1])
w0 = time.perf_counter()
compiled.compile_kernels(jobs=jobs, stream=sys.stderr)
wall = time.perf_counter() - w0
own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime
print(json.dumps({"wall": wall, "cpu": cpu, "left": compiled.uncached_kernels()}))
"""


def _cold_env(tree, cache: str) -> dict:  # type: ignore[no-untyped-def]
    env = tree.env()
    env["NUMBA_CACHE_DIR"] = cache
    return env


def _run(tree, argv: list[str], cache: str, timeout: float = 1800) -> subprocess.CompletedProcess:  # type: ignore[no-untyped-def]
    done = subprocess.run([sys.executable, *argv], env=_cold_env(tree, cache), cwd=tree.path, capture_output=True,
                          text=True, timeout=timeout)
    if done.returncode != 0:
        raise RuntimeError(f"{tree.label}: {' '.join(argv[:3])}: {done.stderr[-2000:]}")
    return done


def units(tree, names: list[str] | None = None) -> dict:  # type: ignore[no-untyped-def]
    with tempfile.TemporaryDirectory(prefix="recon-nb-") as cache:
        return json.loads(_run(tree, ["-c", UNITS_SCRIPT, *(names or [])], cache).stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--parts", default="units,alone,parallel,first-run")
    ap.add_argument("--jobs", default="1,2", help="comma-separated process counts for the parallel part")
    ap.add_argument("--top", type=int, default=25, help="kernels listed in the units part")
    add_argument(ap)
    args = ap.parse_args()
    parts = {p.strip() for p in args.parts.split(",") if p.strip()}
    with open_trees(args.base) as (new, base):
        for tree in (t for t in (new, base) if t is not None):
            print(f"== {tree.label}")
            if "units" in parts:
                print(f"units in one process, in order ({load_average()}):")
                got = units(tree)
                for name, cpu, wall in got["units"]:
                    print(f"  {name:<10} {cpu:6.1f} s CPU  {wall:6.1f} s wall")
                total_cpu = sum(u[1] for u in got["units"])
                print(f"  {'all':<10} {total_cpu:6.1f} s CPU  {sum(u[2] for u in got['units']):6.1f} s wall")
                print(f"  kernels compiled on the way (wall, inclusive of callees not yet compiled), top {args.top}:")
                for label, seconds in sorted(got["kernels"].items(), key=lambda kv: -kv[1])[:args.top]:
                    print(f"    {seconds:6.2f} s  {label}")
            if "alone" in parts:
                print(f"each unit alone, cold ({load_average()}):")
                script = ("try:\n    from recon.simulation import compiled\nexcept ImportError:\n    from recon import compiled\n"
                          "print(' '.join(getattr(compiled, 'UNITS', None) or ['load_kernels']))")
                with tempfile.TemporaryDirectory(prefix="recon-nb-") as cache:
                    names = _run(tree, ["-c", script], cache).stdout.split()
                for name in names:
                    _, cpu, wall = units(tree, [name])["units"][0]
                    print(f"  {name:<10} {cpu:6.1f} s CPU  {wall:6.1f} s wall")
            where = next(p for p in (tree.path / "recon" / "simulation" / "compiled.py", tree.path / "recon" / "compiled.py")
                         if p.exists())
            if "parallel" in parts and "compile_kernels" not in where.read_text():
                print("compile_kernels: not in this tree")
            elif "parallel" in parts:
                for jobs in [int(j) for j in args.jobs.split(",") if j.strip()]:
                    with tempfile.TemporaryDirectory(prefix="recon-nb-") as cache:
                        load = load_average()
                        done = _run(tree, ["-c", PARALLEL_SCRIPT, str(jobs)], cache)
                        got = json.loads(done.stdout.strip().splitlines()[-1])
                    print(f"compile_kernels(jobs={jobs}): {got['wall']:5.1f} s wall, {got['cpu']:5.1f} s CPU "
                          f"({load}); left uncached: {got['left'] or 'none'}")
                    print(f"  stderr: {done.stderr.strip()}")
            if "first-run" in parts:
                with tempfile.TemporaryDirectory(prefix="recon-nb-") as cache, \
                        tempfile.TemporaryDirectory(prefix="recon-out-") as out:
                    argv = ["-m", "recon", "run", "scenes/paper_table1.toml", "--out", out, "--no-pictures"]
                    load = load_average()
                    t0 = time.perf_counter()
                    first = _run(tree, argv, cache)
                    t1 = time.perf_counter()
                    second = _run(tree, argv, cache)
                    t2 = time.perf_counter()
                print(f"first recon run (cold cache): {t1 - t0:5.1f} s; the next: {t2 - t1:4.1f} s ({load})")
                notice = [line for line in first.stderr.splitlines() if line.startswith("recon:")]
                print(f"  first run said: {notice[0] if notice else '(nothing)'}")
                again = [line for line in second.stderr.splitlines() if line.startswith("recon:")]
                print(f"  the next said: {again[0] if again else '(nothing)'}")
    return None


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    main()
