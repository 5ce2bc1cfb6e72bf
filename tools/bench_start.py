"""What a command costs in a fresh process (wall time, best of ``--repeat``, the OS file cache
warm after the first round, each tree's bytecode compiled first as an installed package's is): ``import recon``, ``recon models``, ``recon check`` and ``recon run``
of the paper scene with its pictures and with ``--no-pictures``. The floor is printed too: a
bare interpreter, and one that imports numpy and shapely, which reading a scene needs.

Issue 16's goals: ``recon check`` and ``recon models`` under 0.15 s, ``recon run`` with pictures
at most 1.0 s. With ``--base main`` the same commands run in that commit too, by turns (a
command it does not have is skipped).

    python tools/bench_start.py [--repeat 7] [--base main]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from baseline import add_argument, load_average, open_trees  # noqa: E402

PAPER = "scenes/paper_table1.toml"


def commands(out: str) -> list[tuple[str, list[str], bool]]:
    """(label, argv after the interpreter, whether it is a recon command)."""
    return [
        ("python -c pass (floor)", ["-c", "pass"], False),
        ("import numpy, shapely (floor of a scene read)", ["-c", "import numpy, shapely"], False),
        ("import recon", ["-c", "import recon"], False),
        ("recon models", ["-m", "recon", "models"], True),
        ("recon check scenes/paper_table1.toml", ["-m", "recon", "check", PAPER], True),
        ("recon run scenes/paper_table1.toml --no-pictures", ["-m", "recon", "run", PAPER, "--out", out,
                                                             "--no-pictures"], True),
        ("recon run scenes/paper_table1.toml (with pictures)", ["-m", "recon", "run", PAPER, "--out", out], True),
    ]


def timed(tree, argv: list[str]) -> float | None:  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, *argv], env=tree.env(), cwd=tree.path, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if done.returncode != 0:
        if "unrecognized arguments" in done.stderr:
            return None  # the base has no such flag
        raise RuntimeError(f"{tree.label}: {' '.join(argv)}: {done.stderr[-2000:]}")
    return elapsed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7)
    add_argument(ap)
    args = ap.parse_args()
    print(load_average())
    with open_trees(args.base) as (new, base), tempfile.TemporaryDirectory() as tmp:
        trees = [t for t in (new, base) if t is not None]
        for tree in trees:  # the bytecode an installed package has (pip compiles it; PYTHONDONTWRITEBYTECODE
            # would otherwise leave every edited module to be compiled again in every process)
            subprocess.run([sys.executable, "-m", "compileall", "-q", "recon"], env=tree.env(), cwd=tree.path,
                           capture_output=True, check=True)
        table = commands(str(Path(tmp) / "out"))
        times: dict = {(t.label, label): [] for t in trees for label, _, _ in table}
        for _ in range(args.repeat + 1):  # the first round warms the file cache and is dropped
            for label, argv, _ in table:
                for tree in trees:
                    times[(tree.label, label)].append(timed(tree, argv))
        width = max(len(label) for label, _, _ in table)
        print(f"{'':{width}}" + "".join(f" | {t.label[:28]:>28} best / median" for t in trees))
        for label, _, _ in table:
            row = f"{label:{width}}"
            for t in trees:
                got = [x for x in times[(t.label, label)][1:] if x is not None]
                row += f" | {'':>21}{min(got):5.3f} / {statistics.median(got):5.3f} s" if got else \
                    f" | {'(no such command)':>36}"
            print(row)
        if base is not None:
            for label, _, is_recon in table:
                a = [x for x in times[(new.label, label)][1:] if x is not None]
                b = [x for x in times[(base.label, label)][1:] if x is not None]
                if is_recon and a and b:
                    print(f"speed-up, {label}: {min(b) / min(a):.1f}x")
    print(load_average())


if __name__ == "__main__":
    main()
