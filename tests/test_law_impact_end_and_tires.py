"""When the incremental impact ends (Eq. 10), and the tires being off during it (assumption 1).

Every step of an impact until its end is a contact step, counted in ``steps``, with its impact
point in ``impact_point_path``; the impact ends once a step adds no crushed area (Eq. 10). The
true end lies between the last contact step and that next step, and ``t_end`` must too.

Which of the two it should be: in a collinear head-on of linear-plastic bodies the approach
ends at t = pi / (2 omega) (test_impact_laws.py), and the last contact step is the step in which
the relative motion stops -- the next step only finds that nothing is crushed any more. So
``t_end`` is the last contact step, and the end is found (``t_separation``, when the after-impact
state begins) in the step right after it: the first step with no new crushed area ends the
impact, not a later one. The model's own step sequence is checked for that too, without the
engine: every step whose outlines overlap is a contact step that crushes, and the first step
whose outlines do not overlap is the last.

The paper's assumption 1: the road's forces on the tires are negligible against those between
the bodies. recon switches the tires off while the compression lasts (they act in the step in
which contact is first found, and again once the compression is over). So the post-impact
velocities of the paper's scene with its four-wheel vehicles equal those of the same scene
without wheels, to within what the tires can do in those few steps -- a bound that shrinks with
the time step, while tires left on through the impact would change the velocities by the tire
forces times the whole impact duration (about 0.25 m/s and 16 deg/s on this scene).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import recon
from recon.impact import IncrementalImpact, Participant
from recon.simulation.impact.contact import MIN_OVERLAP_AREA
from scenes import head_on, paper_scene


@pytest.mark.parametrize("scene, dt", [
    (lambda: paper_scene(dt=0.002), 0.002),
    (lambda: paper_scene(tires=True, dt=0.005), 0.005),
    (lambda: head_on(speed_a=12.0, speed_b=8.0, dt=1e-3), 1e-3),
], ids=["paper-2ms", "paper-tires-5ms", "head-on-1ms"])
def test_the_impact_ends_between_its_last_contact_step_and_the_next(scene, dt):
    impact = recon.simulate(scene(), stop_after_impact=True).impacts[0]
    assert impact.ended_by == "separation"
    times = [row[0] for row in impact.impact_point_path]
    assert len(times) == impact.steps
    assert times[0] == pytest.approx(impact.t_start + dt, abs=1e-9)  # the step in which contact was found
    assert np.diff(times) == pytest.approx(dt, abs=1e-9)  # every step until the end is a contact step
    assert times[-1] - 1e-9 <= impact.t_end <= times[-1] + dt + 1e-9


@pytest.mark.parametrize("dt", [1e-3, 5e-4])
def test_t_end_is_the_last_contact_step_and_the_head_on_lasts_its_closed_form(dt):
    m1, m2, v1, v2, k1, k2, w = 1000.0, 1500.0, 12.0, 8.0, 350e3, 700e3, 1.5
    impact = recon.simulate(head_on(mass_a=m1, mass_b=m2, speed_a=v1, speed_b=v2, k_a=k1, k_b=k2, width_a=w,
                                    dt=dt), stop_after_impact=True).impacts[0]
    omega = math.sqrt(k1 * k2 / (k1 + k2) * w / (m1 * m2 / (m1 + m2)))
    assert impact.t_end - impact.t_start == pytest.approx(math.pi / 2 / omega, abs=0.5 * dt)
    assert impact.t_end == pytest.approx(impact.impact_point_path[-1][0], abs=1e-9)


@pytest.mark.parametrize("scene, dt", [
    (lambda: paper_scene(dt=0.002), 0.002),
    (lambda: paper_scene(tires=True, dt=0.005), 0.005),
    (lambda: head_on(speed_a=12.0, speed_b=8.0, dt=1e-3), 1e-3),
    (lambda: head_on(speed_a=12.0, speed_b=8.0, dt=1e-3, restitution=0.3), 1e-3),
], ids=["paper-2ms", "paper-tires-5ms", "head-on-1ms", "head-on-e0.3"])
def test_the_first_step_without_new_crush_ends_the_impact(scene, dt):
    """Eq. (10): the step after the last contact step adds no crushed area, and that step ends the
    impact -- its separation (when the after-impact state begins) is found then, not a step later."""
    impact = recon.simulate(scene(), stop_after_impact=True).impacts[0]
    assert impact.ended_by == "separation"
    assert impact.t_end == pytest.approx(impact.t_start + impact.steps * dt, abs=1e-9)  # the last contact step
    assert impact.t_separation == pytest.approx(impact.t_end + dt, abs=1e-9)


def _square_participant(pid: str, x: float, heading: float, speed: float, width: float, mass: float) -> Participant:
    length = 4.0
    outline = np.array([[length / 2, -width / 2], [length / 2, width / 2], [-length / 2, width / 2],
                        [-length / 2, -width / 2]])
    velocity = speed * np.array([math.cos(heading), math.sin(heading)])
    return Participant(pid, mass, 1500.0, 350e3, np.array([x, 0.0]), heading, velocity, 0.0, outline)


def _world_outline(p: Participant) -> "shapely.Polygon":
    import shapely

    c, s = math.cos(p.angle), math.sin(p.angle)
    return shapely.Polygon(p.outline @ np.array([[c, s], [-s, c]]) + p.position)


@pytest.mark.parametrize("restitution", [0.0, 0.3])
def test_the_models_step_sequence_ends_at_the_first_step_whose_outlines_do_not_overlap(restitution):
    """The incremental model alone, stepped as the engine steps it (positions first, then the
    impact step at the new pose, then its impulse on the velocities), in a collinear head-on of
    free bodies: while the current (crushed) outlines overlap, each step crushes and goes on; the
    first step in which they do not (no new crushed area, Eq. 10) finishes the impact. With
    restitution the unloading steps that follow the compression need no overlap (they act at the
    last impact point) and the same rule ends the impact once the unloading is over."""
    dt = 1e-3
    model = IncrementalImpact(mu=0.5, restitution=restitution)
    a = _square_participant("a", -2.0, 0.0, 12.0, 1.5, 1000.0)
    b = _square_participant("b", 2.0, math.pi, 8.0, 1.9, 1500.0)
    state = model.start(a, b)
    steps = []
    for _ in range(1000):
        a, b = (replace(p, position=p.position + p.velocity * dt) for p in (a, b))
        overlap = _world_outline(a).intersection(_world_outline(b)).area
        step = model.step(state, a, b, dt)
        steps.append((overlap, step))
        if step.finished:
            break
        j = np.asarray(step.impulse, dtype=float)  # on b, minus on a, along the line of centres
        assert abs(j[1]) <= 1e-9 * abs(j[0]) + 1e-12  # (so no torque: the bodies keep their headings)
        a = replace(a, velocity=a.velocity - j / a.mass,
                    outline=a.outline if step.outline_a is None else step.outline_a)
        b = replace(b, velocity=b.velocity + j / b.mass,
                    outline=b.outline if step.outline_b is None else step.outline_b)
    assert steps[-1][1].finished, "the impact never ended"
    crushing = [s for overlap, s in steps if overlap > MIN_OVERLAP_AREA]
    assert len(crushing) >= 20  # about pi / (2 omega) / dt steps of approach
    first_apart = next(k for k, (overlap, _) in enumerate(steps) if overlap <= MIN_OVERLAP_AREA)
    for overlap, s in steps[:first_apart]:
        assert s.contact and not s.finished and s.crushed_area_a + s.crushed_area_b > 0.0
    unloading = [s for _, s in steps[first_apart:-1]]
    if restitution == 0.0:
        assert not unloading  # the first step without new crush is the last step
    for s in unloading:  # the unloading: contact steps at the last point, each giving impulse back
        assert s.contact and not s.finished and s.crushed_area_a == s.crushed_area_b == 0.0
        assert float(np.hypot(*s.impulse)) > 0.0
    last_overlap, last = steps[-1]
    assert last_overlap <= MIN_OVERLAP_AREA and last.finished and not last.contact
    assert float(np.hypot(*last.impulse)) == 0.0
    if restitution > 0.0:  # the bodies part: after the unloading's impulse they separate at e times the closing speed
        closing = 12.0 + 8.0
        assert (b.velocity[0] - a.velocity[0]) == pytest.approx(restitution * closing, rel=0.05)


def test_post_impact_velocities_do_not_depend_on_the_tires_during_the_impact():
    dt, mu, g = 0.001, 0.87, 9.81
    free = recon.simulate(paper_scene(tires=False, dt=dt), stop_after_impact=True).impacts[0]
    scene = paper_scene(tires=True, dt=dt)
    wheeled = recon.simulate(scene, stop_after_impact=True).impacts[0]
    assert scene.road.mu == mu and all(v.chassis is not None for v in scene.vehicles)
    steps = 3  # the tires may act in the step that finds the contact and once the compression is over
    for v in scene.vehicles:
        c = v.chassis
        # the most a wheel set can do: mu m g on the CG; mu m g at the farthest wheel for the yaw
        reach = math.hypot(max(c.cg_to_front_axle, c.wheelbase - c.cg_to_front_axle), max(c.track_front, c.track_rear) / 2)
        dv_max = steps * dt * mu * g
        dw_max = steps * dt * mu * v.mass * g * reach / v.yaw_inertia
        a, b = free.post[v.id], wheeled.post[v.id]
        assert abs(a["vx"] - b["vx"]) <= dv_max and abs(a["vy"] - b["vy"]) <= dv_max, (v.id, a, b, dv_max)
        assert abs(math.radians(a["yaw_rate_deg_s"] - b["yaw_rate_deg_s"])) <= dw_max, (v.id, a, b, dw_max)
