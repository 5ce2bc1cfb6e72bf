"""Every ``[impact]`` setting of a scene reaches the model that uses it.

A setting that the loader reads and the result echoes (``settings.interface_points``) but that
never reaches the physics would pass every test that only looks at the echo. Here each setting
is followed to where it acts: the model built from the scene holds it, the crush geometry is
called with it, and the run changes when it changes.
"""

from __future__ import annotations

import pytest

import recon
from recon.impact import get_impact_model
from recon.simulation.impact import crush
from scenes import paper_scene


def test_the_incremental_model_built_from_a_scene_has_its_settings():
    scene = paper_scene(interface_points=7, mu=0.3)
    model = get_impact_model(scene.impact.model, scene.impact)
    assert model.name == "incremental"
    assert model.interface_points == 7
    assert model.mu == pytest.approx(0.3)


def test_the_rigid_model_built_from_a_scene_has_its_settings():
    scene = paper_scene(model="rigid", mu=0.2, restitution=0.4, impact_point=[0.5, 1.0], impact_plane_deg=80.0)
    model = get_impact_model(scene.impact.model, scene.impact)
    assert model.name == "rigid"
    assert (model.mu, model.restitution) == pytest.approx((0.2, 0.4))
    assert tuple(model.impact_point) == pytest.approx((0.5, 1.0))
    assert model.impact_plane_deg == pytest.approx(80.0)


@pytest.mark.parametrize("points", [3, 41])
def test_every_crush_split_of_a_run_uses_the_scenes_interface_points(points, monkeypatch):
    seen = []
    split, joined = crush.crush_step, crush.overlap_and_split  # every step's split, point, plane and cuts

    def spy(points, starts, outline_1, outline_2_in_1, outline_2, to_2, share_1, n_points, *args, **kwargs):
        seen.append(n_points)
        return split(points, starts, outline_1, outline_2_in_1, outline_2, to_2, share_1, n_points, *args, **kwargs)

    def spy_joined(*args):  # the overlap and the split (n_points its tenth argument)
        out = joined(*args)
        if out[2] is not None:
            seen.append(args[9])
        return out

    monkeypatch.setattr(crush, "crush_step", spy)
    monkeypatch.setattr(crush, "overlap_and_split", spy_joined)
    impact = recon.simulate(paper_scene(interface_points=points, dt=0.005), stop_after_impact=True).impacts[0]
    assert len(seen) == impact.steps > 10
    assert set(seen) == {points}


def test_the_interface_resolution_changes_the_run_a_little():
    """More transverse lines, a finer interface: the post-impact state moves (by well under 1 %)."""
    posts = []
    for points in (3, 41):
        impact = recon.simulate(paper_scene(interface_points=points, dt=0.005), stop_after_impact=True).impacts[0]
        posts.append([impact.post[v][k] for v in ("v1", "v2") for k in ("vx", "vy", "yaw_rate_deg_s")])
    assert posts[0] != posts[1]
    assert posts[0] == pytest.approx(posts[1], rel=0.01, abs=0.05)
