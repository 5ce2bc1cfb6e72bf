"""A rigid impulse acts at the instant of contact, inside a step: the paths around it in closed form.

Two free bodies (no wheels: nothing but the impact changes their velocities) on one line, A
behind B, closing at speed u over a gap s. They touch at t_c = s / u, which is not on the step
grid. Newton's restitution e with equal masses m gives

    v_A' = v_A - (1 + e) u / 2,    v_B' = v_B + (1 + e) u / 2,

and every position is piecewise linear in time: x(t) = x0 + v t before t_c and
x(t_c) + v' (t - t_c) after. The engine finds the overlap at the end of the step containing t_c,
moves the bodies back by tau (to the contact), applies the impulse, and carries them forward by
tau with the new velocities (``ImpactStep.rewind``): after the step, and at the end of the run,
the positions are the closed form to rounding. Leaving out the move back or forward puts a body
off by tau times a velocity (millimetres at these steps); applying the impulse at the step's end
without any rewind leaves the bodies overlapping by u tau.
"""

from __future__ import annotations

import pytest

import recon
from recon.scene import scene_from_dict

M = 1400.0
LENGTH = 4.0


def _scene(gap: float, v_a: float, v_b: float, e: float, dt: float, duration: float):
    x_a, x_b = -LENGTH / 2 - gap, LENGTH / 2  # A's front at -gap, B's rear at 0
    box = {"mass": M, "yaw_inertia": 2000.0, "length": LENGTH, "width": 1.8, "stiffness": 350e3,
           "heading_deg": 0.0, "yaw_rate_deg_s": 0.0}
    return scene_from_dict({
        "scene": {"name": "rewind"},
        "impact": {"model": "rigid", "mu": 0.0, "restitution": e, "dt": dt},
        "simulation": {"duration": duration, "dt": dt},
        "vehicles": [{"id": "a", **box, "position": [x_a, 0.0], "velocity": [v_a, 0.0]},
                     {"id": "b", **box, "position": [x_b, 0.0], "velocity": [v_b, 0.0]}]})


@pytest.mark.parametrize("gap, v_a, v_b, e, dt", [
    (1.0037, 10.0, 0.0, 0.5, 1e-3),   # contact 0.63 of the way into a step
    (0.5111, 12.0, 3.0, 0.2, 2e-3),   # both moving, another fraction of a step
    (0.7003, 8.0, -4.0, 0.0, 5e-3),   # head-on-like closing, plastic: they move on together
])
def test_positions_after_a_rigid_impulse_inside_a_step_are_the_closed_form(gap, v_a, v_b, e, dt):
    duration = 0.5
    result = recon.simulate(_scene(gap, v_a, v_b, e, dt, duration))
    closing = v_a - v_b
    t_c = gap / closing
    assert abs(t_c / dt - round(t_c / dt)) > 0.05  # the contact is inside a step, not on its edge
    dv = (1.0 + e) * closing / 2.0
    post_a, post_b = v_a - dv, v_b + dv
    (impact,) = result.impacts
    assert impact.post["a"]["vx"] == pytest.approx(post_a, abs=1e-9)
    assert impact.post["b"]["vx"] == pytest.approx(post_b, abs=1e-9)
    final_a, final_b = result.vehicles["a"].final, result.vehicles["b"].final
    t_end = final_a["t"]
    assert t_end == pytest.approx(duration)
    x_a = -LENGTH / 2 - gap + v_a * t_c + post_a * (t_end - t_c)
    x_b = LENGTH / 2 + v_b * t_c + post_b * (t_end - t_c)
    assert final_a["x"] == pytest.approx(x_a, abs=1e-7)
    assert final_b["x"] == pytest.approx(x_b, abs=1e-7)
    assert final_b["x"] - final_a["x"] >= LENGTH - 1e-7  # never left overlapping


def test_every_sampled_position_after_the_impact_is_on_the_closed_form_path():
    gap, v_a, v_b, e, dt = 1.0037, 10.0, 0.0, 0.5, 1e-3
    result = recon.simulate(_scene(gap, v_a, v_b, e, dt, 0.3))
    t_c = gap / (v_a - v_b)
    dv = (1.0 + e) * (v_a - v_b) / 2.0
    rows = [r for r in result.vehicles["b"].trajectory if r[0] > t_c + dt]
    assert len(rows) >= 3
    for t, x, *_ in rows:
        assert x == pytest.approx(LENGTH / 2 + v_b * t_c + (v_b + dv) * (t - t_c), abs=1e-7), t
