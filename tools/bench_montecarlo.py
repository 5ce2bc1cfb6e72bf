"""Throughput of Monte Carlo runs: 1 worker, 2 workers, and a local Dask cluster.

Runs ``--samples`` samples (default 200) of the paper scene with its speeds drawn around
Table 1's, the whole scene (impact and run-out to 2 s) each time, and prints runs per second
for each executor and the 2-worker speed-up (target >= 1.7 on this 2-core machine), the Dask
overhead per run against the process pool, and where one run's time goes (impact, tire phase,
result building), measured in process.

    python tools/bench_montecarlo.py [--samples 200]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import recon
from recon.reconstruct import Problem, montecarlo
from recon.scene.overrides import read_document
from recon.scene.toml_writer import dumps

PAPER = Path(__file__).resolve().parents[1] / "scenes" / "paper_table1.toml"


def problem_file(folder: Path) -> Path:
    data, _ = read_document(PAPER)
    data["unknowns"] = {"vehicles.v1.speed": {"normal": [9.6, 0.5]}, "vehicles.v2.speed": {"normal": [9.6, 0.5]}}
    path = folder / "paper_unknowns.toml"
    path.write_text(dumps(data))
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--samples", type=int, default=200)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        problem = Problem.from_file(problem_file(Path(tmp)))
        rates = {}
        montecarlo(problem, 2, seed=1, progress=False, workers=1)  # warm: compiled kernels loaded
        for label, kw in (("1 worker", {"workers": 1}), ("2 workers", {"workers": 2})):
            t0 = time.perf_counter()
            montecarlo(problem, args.samples, seed=1, progress=False, **kw)
            rates[label] = args.samples / (time.perf_counter() - t0)
            print(f"{label:>10}: {rates[label]:6.1f} runs/s")
        print(f"speed-up with 2 workers: {rates['2 workers'] / rates['1 worker']:.2f} (target >= 1.7)")
        try:
            import distributed
        except ImportError:
            print("dask: not installed (pip install 'recon[dask]')")
        else:
            with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                          dashboard_address=None) as cluster, distributed.Client(cluster) as client:
                montecarlo(problem, 4, seed=1, executor="dask", scheduler=client, progress=False)  # warm up
                t0 = time.perf_counter()
                montecarlo(problem, args.samples, seed=1, executor="dask", scheduler=client, progress=False)
                rates["dask"] = args.samples / (time.perf_counter() - t0)
            overhead = (1.0 / rates["dask"] - 1.0 / rates["2 workers"]) * 1e3
            print(f"{'dask (2)':>10}: {rates['dask']:6.1f} runs/s; overhead {overhead:+.1f} ms per run against the pool")
        # where one run goes
        scene = problem.scene({"vehicles.v1.speed": 9.6, "vehicles.v2.speed": 9.6})
        t0 = time.perf_counter()
        recon.simulate(scene, stop_after_impact=True)
        t_impact = time.perf_counter() - t0
        t0 = time.perf_counter()
        result = recon.simulate(scene)
        t_run = time.perf_counter() - t0
        t0 = time.perf_counter()
        result.to_dict()
        t_dict = time.perf_counter() - t0
        print(f"one run: {t_run * 1e3:.0f} ms = impact {t_impact * 1e3:.0f} ms + tire phase to 2 s "
              f"{(t_run - t_impact) * 1e3:.0f} ms; building the result dict {t_dict * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
