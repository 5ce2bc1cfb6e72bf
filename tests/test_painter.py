"""``recon run`` draws its pictures in a forked painter process while it simulates: the same
pictures as drawing them in process, whole or not at all, and in process again if the painter
fails (recon/render/painter.py)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import recon
from scenes import PAPER

pytestmark = pytest.mark.skipif(
    subprocess.run([sys.executable, "-c", "from recon.executors import start_method; print(start_method())"],
                   capture_output=True, text=True).stdout.strip() != "fork",
    reason="the painter forks only where forking is safe (Linux, Python < 3.12)")

RUN = """
import json, os, sys
{patch}
from recon.cli import main
status = main(["run", sys.argv[1], "--out", sys.argv[2]])
try:
    os.waitpid(-1, os.WNOHANG)
    children = True
except ChildProcessError:
    children = False
print(json.dumps([status, "matplotlib" in sys.modules, children]))
"""


def _run(out, patch: str = "") -> list:  # type: ignore[no-untyped-def]
    done = subprocess.run([sys.executable, "-c", RUN.format(patch=patch), str(PAPER), str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.splitlines()[-1])


def test_the_painter_draws_the_pictures_this_process_would_draw(tmp_path):
    status, parent_drew, children_left = _run(tmp_path / "painted")
    assert status == 0 and not parent_drew and not children_left  # the child drew them, and is gone
    recon.simulate(recon.load_scene(PAPER)).save(tmp_path / "here")
    names = ["result.json", "trajectories.csv", "timeline.csv", "trajectories.png", "impact.png", "timeline.png"]
    for name in names:
        assert (tmp_path / "painted" / name).read_bytes() == (tmp_path / "here" / name).read_bytes(), name
    assert sorted(p.name for p in (tmp_path / "painted").iterdir()) == sorted(names)  # no temporary file left


def test_a_painter_that_fails_leaves_the_pictures_to_this_process(tmp_path):
    patch = ("import recon.render.painter as p\n"
             "def failing_child(conn):\n    conn.send(('error', 'RuntimeError: no fonts here'))\n"
             "p._child = failing_child\n")
    status, parent_drew, children_left = _run(tmp_path / "out", patch)
    assert status == 0 and parent_drew and not children_left
    recon.simulate(recon.load_scene(PAPER)).save(tmp_path / "here")
    for name in ("trajectories.png", "impact.png", "timeline.png"):
        assert (tmp_path / "out" / name).read_bytes() == (tmp_path / "here" / name).read_bytes()
