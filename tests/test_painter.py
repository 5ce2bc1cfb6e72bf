"""``recon run`` draws its pictures in a forked painter process while it simulates: the same
pictures as drawing them in process, whole or not at all, and in process again if the painter
fails (recon/presentation/pictures/painter.py)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import recon
from scenes import PAPER

pytestmark = pytest.mark.skipif(
    subprocess.run([sys.executable, "-c", "from recon.analysis.executors import start_method; print(start_method())"],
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


@pytest.mark.slow  # a forked painter drawing every picture twice over (about 5 s of CPU)
def test_the_painter_draws_the_pictures_this_process_would_draw(tmp_path):
    status, parent_drew, children_left = _run(tmp_path / "painted")
    assert status == 0 and not parent_drew and not children_left  # the child drew them, and is gone
    recon.simulate(recon.load_scene(PAPER)).save(tmp_path / "here")
    names = ["result.json", "trajectories.csv", "timeline.csv", "trajectories.png", "impact.png", "timeline.png"]
    for name in names:
        assert (tmp_path / "painted" / name).read_bytes() == (tmp_path / "here" / name).read_bytes(), name
    assert sorted(p.name for p in (tmp_path / "painted").iterdir()) == sorted(names)  # no temporary file left


@pytest.mark.slow  # a failing forked painter, then the pictures drawn here (about 4 s of CPU)
def test_a_painter_that_fails_leaves_the_pictures_to_this_process(tmp_path):
    patch = ("import recon.presentation.pictures.painter as p\n"
             "def failing_child(conn):\n    conn.send(('error', 'RuntimeError: no fonts here'))\n"
             "p._child = failing_child\n")
    status, parent_drew, children_left = _run(tmp_path / "out", patch)
    assert status == 0 and parent_drew and not children_left
    recon.simulate(recon.load_scene(PAPER)).save(tmp_path / "here")
    for name in ("trajectories.png", "impact.png", "timeline.png"):
        assert (tmp_path / "out" / name).read_bytes() == (tmp_path / "here" / name).read_bytes()


SLOW_HELPER = """
import os, sys, time
from pathlib import Path
import recon
from recon.render import ImpactRenderer, TimelineRenderer, TrajectoryRenderer
from recon.presentation.pictures.painter import start_painter
draw_impact = ImpactRenderer.render
def slow(self, data, path, every=0.5):
    time.sleep(0.5)
    return draw_impact(self, data, path, every=every)
def broken(self, data, path, every=0.5):
    raise ValueError("a renderer bug")
ImpactRenderer.render = slow        # the painter's helper draws impact.png, slowly
TrajectoryRenderer.render = broken  # the painter itself fails on its first picture
painter = start_painter()
result = recon.simulate(recon.load_scene(sys.argv[1]))
out = Path(sys.argv[2])
ok = painter.render(result.to_dict(), [(ImpactRenderer(), 0.5, out / ".impact.tmp.png"),
                                       (TrajectoryRenderer(), 0.5, out / ".trajectories.tmp.png")])
written = sorted(p.name for p in out.iterdir())
(out / ".impact.tmp.png").unlink(missing_ok=True)
time.sleep(1.0)  # a helper still running would write its file now
import json
print(json.dumps([ok, written, sorted(p.name for p in out.iterdir())]))
"""


@pytest.mark.slow  # a forked painter and its helper process (about 5 s of CPU)
def test_a_painter_whose_picture_fails_waits_for_its_helper_before_it_says_so(tmp_path):
    done = subprocess.run([sys.executable, "-c", SLOW_HELPER, str(PAPER), str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    ok, when_told, later = json.loads(done.stdout.splitlines()[-1])
    assert ok is False
    assert when_told == [".impact.tmp.png"]  # the helper had finished when the failure was reported
    assert later == []  # and nothing appeared afterwards


def test_closing_a_painter_twice_leaves_other_child_processes_alone():
    from recon.presentation.pictures.painter import start_painter

    painter = start_painter()
    other = subprocess.Popen([sys.executable, "-c", "import time, sys; time.sleep(0.5); sys.exit(7)"])
    painter.close()
    painter.close()  # a second close must not wait for, or reap, any other child
    assert other.wait(timeout=30) == 7
