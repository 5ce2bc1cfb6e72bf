"""The code a benchmark compares against: another commit of recon, run in processes of its own.

``--base REF`` (a commit, branch or tag, e.g. ``main``) checks REF out into a temporary
``git worktree`` (removed at the end), ``--base DIR`` uses a checkout that is already there. Either
way the benchmark runs the same measurement script in this tree and in that one, by turns, each
with the tree first on ``PYTHONPATH`` (the venv's numpy, pymunk and numba serve both). The
first run in a fresh checkout compiles its kernels (15-30 s, cached in the checkout).

The machine is shared: every benchmark takes the best of its repeats, alternates the two trees
so that both see the same load, and prints the load average (``uptime``) it saw.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

__all__ = ["ROOT", "Tree", "open_trees", "load_average", "add_argument"]

ROOT = Path(__file__).resolve().parents[1]


class Tree:
    """A recon source tree, and how to run Python or the command in it."""

    def __init__(self, path: Path, label: str) -> None:
        self.path = Path(path)
        self.label = label

    def env(self) -> dict:
        env = dict(os.environ)
        env["PYTHONPATH"] = str(self.path) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        return env

    def python(self, code: str, *args: str, timeout: float = 1800) -> str:
        """Run ``python -c code args`` in this tree; its standard output (its last line is
        usually a JSON document)."""
        done = subprocess.run([sys.executable, "-c", code, *args], env=self.env(), cwd=self.path,
                              capture_output=True, text=True, timeout=timeout)
        if done.returncode != 0:
            raise RuntimeError(f"{self.label}: {done.stderr[-3000:]}")
        return done.stdout

    def json(self, code: str, *args: str, timeout: float = 1800):  # type: ignore[no-untyped-def]
        return json.loads(self.python(code, *args, timeout=timeout).strip().splitlines()[-1])

    def command(self, *args: str) -> list[str]:
        """``python -m recon ARGS`` for this tree (the same entry point for both trees)."""
        return [sys.executable, "-m", "recon", *args]


class open_trees:
    """``with open_trees(args.base) as (new, base):`` -- this tree and the base (None without
    ``--base``); a temporary worktree is removed on leaving."""

    def __init__(self, base: str | None) -> None:
        self.spec = base
        self._tmp: tempfile.TemporaryDirectory | None = None

    def __enter__(self) -> tuple[Tree, Tree | None]:
        new = Tree(ROOT, "this tree")
        if not self.spec:
            return new, None
        if Path(self.spec).is_dir():
            base = Tree(Path(self.spec).resolve(), f"base {self.spec}")
        else:
            self._tmp = tempfile.TemporaryDirectory(prefix="recon-base-")
            where = Path(self._tmp.name) / "tree"
            commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", self.spec], capture_output=True,
                                    text=True, check=True).stdout.strip()
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(where), self.spec],
                           capture_output=True, text=True, check=True)
            base = Tree(where, f"base {self.spec} ({commit})")
            print(f"{base.label}: compiling its kernels in a temporary worktree (once)...", file=sys.stderr)
        base.python("import recon\nrecon.simulate(recon.load_scene('scenes/paper_table1.toml'))")  # compiled, cached
        return new, base

    def __exit__(self, *exc: object) -> None:
        if self._tmp is not None:
            where = Path(self._tmp.name) / "tree"
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(where)], capture_output=True)
            self._tmp.cleanup()


def load_average() -> str:
    """The 1, 5 and 15 minute load averages, as ``uptime`` gives them."""
    try:
        one, five, fifteen = os.getloadavg()
    except OSError:  # pragma: no cover
        return "load unknown"
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores"


def add_argument(parser) -> None:  # type: ignore[no-untyped-def]
    parser.add_argument("--base", metavar="REF|DIR", default=None,
                        help="also measure another commit (e.g. main, in a temporary git worktree) or checkout, "
                             "side by side")
