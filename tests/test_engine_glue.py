"""The engine's glue computes from one batch read what pymunk would tell body by body.

``World._relative_velocity`` (the approach speed at the impact point, the work of each impulse)
reads the bodies' state from one ``pymunk.batch`` read instead of asking each body's
``velocity_at_world_point``: it must give the same bits, at every call of whole runs (impacts with
a rewind, resting contacts, obstacles), and the read must never be stale (a body changed after it).
"""

from __future__ import annotations

import pytest

import recon
from recon.simulation.engine.world import World
from tests.scenes import ROOT

SCENES_DIR = ROOT / "scenes"

CASES = ["paper_table1.toml", "intersection_case.toml"]


def _pymunk_relative_velocity(world: World, pair, point):  # type: ignore[no-untyped-def]
    out = []
    for k in pair:
        if world.obstacle[k]:
            out.append((0.0, 0.0))
        else:
            v = world.bodies[k].velocity_at_world_point(point)
            out.append((v.x, v.y))
    (ax, ay), (bx, by) = out
    return ax - bx, ay - by


@pytest.mark.parametrize("name", CASES)
def test_relative_velocity_from_the_batch_read_is_pymunks_bit_for_bit(name, monkeypatch):
    original = World._relative_velocity
    seen = []

    def checked(self, pair, point):  # type: ignore[no-untyped-def]
        got = original(self, pair, point)
        seen.append((got, _pymunk_relative_velocity(self, pair, point), any(self.obstacle[k] for k in pair)))
        return got

    monkeypatch.setattr(World, "_relative_velocity", checked)
    recon.simulate(recon.load_scene(SCENES_DIR / name))
    assert len(seen) > 20, "the run made too few impact steps to check anything"
    bad = [(got, want) for got, want, _ in seen if got != want]
    assert not bad, f"{len(bad)} of {len(seen)} calls differ from pymunk's, first {bad[0]}"
    if name == "intersection_case.toml":
        assert any(obst for _, _, obst in seen), "the post's impacts were not checked"


def test_step_record_sets_every_field_of_a_step_record():
    """``records.step_record`` (the engine's fast constructor) takes every field of ``StepRecord``
    and gives the object the dataclass gives: a field added to one and not the other fails here."""
    import dataclasses
    import inspect

    from recon.simulation.records import StepRecord, step_record

    names = [f.name for f in dataclasses.fields(StepRecord)]
    assert list(inspect.signature(step_record).parameters) == names
    values = {name: (k + 0.5, -k - 0.25) if name not in ("instantaneous", "weld") else bool(k % 2)
              for k, name in enumerate(names)}
    made = step_record(**values)
    assert made == StepRecord(**values)
    assert all(getattr(made, n) == values[n] for n in names)
