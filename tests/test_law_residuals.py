"""The fit's objective, checked on hand-made results: residuals, their scaling, and when evidence is met.

These need no simulation: :func:`recon.analysis.residuals.residuals` compares a result dictionary with
the evidence, and :func:`recon.analysis.reconstruct.evaluate` sums the squares of the scaled residuals.
Every piece of evidence here has its own tolerance or std, so a residual scaled the wrong way
(multiplied instead of divided) changes the numbers -- with equal tolerances it would not.
"""

from __future__ import annotations

import math

import pytest

from recon.analysis.reconstruct import Problem, evaluate
from recon.analysis.residuals import residuals
from recon.scene.evidence import Evidence


def _result(rest_a=(3.0, 4.0), heading_a=350.0, rest_b=(10.0, 0.0), trajectory_b=None, impact=True) -> dict:
    """A result dictionary with what the residuals read: final states, trajectories, first impact."""
    tr_b = trajectory_b or [[0.0, 0.0, 0.0, 0.0, 0, 0, 0], [1.0, 10.0, 0.0, 0.0, 0, 0, 0]]
    impacts = [{"pair": ["a", "b"], "impact_point_path": [[0.0, 1.0, 2.0], [0.01, 1.1, 2.0]],
                "delta_v": {"a": 5.0, "b": 7.0}, "crushed_area": {"a": 0.3, "b": 0.2},
                "pre": {"a": {"vx": 10.0, "vy": 0.0}, "b": {"vx": -10.0, "vy": 0.0}}}] if impact else []
    return {"vehicles": {"a": {"final": {"x": rest_a[0], "y": rest_a[1], "heading_deg": heading_a},
                               "trajectory": [[0.0, 0.0, 0.0, 0.0, 0, 0, 0]]},
                         "b": {"final": {"x": rest_b[0], "y": rest_b[1], "heading_deg": 0.0},
                               "trajectory": tr_b}},
            "impacts": impacts}


def test_each_residual_is_divided_by_its_own_tolerance_or_std():
    evidence = (
        Evidence("a", "rest", (0.0, 0.0), 0.5, True),  # 5 m off, tolerance 0.5 m -> 10
        Evidence("b", "rest", (10.0, 2.0), 4.0, True),  # 2 m off, tolerance 4 m -> 0.5
        Evidence("a", "delta_v", (4.0,), 0.25, False),  # +1 m/s, std 0.25 -> 4
        Evidence("b", "crushed_area", (0.4,), 0.1, True),  # -0.2 m^2 -> -2
    )
    rows = residuals(_result(), evidence)
    assert [r["residual"] for r in rows] == pytest.approx([5.0, 2.0, 1.0, -0.2])
    assert [r["scaled"] for r in rows] == pytest.approx([10.0, 0.5, 4.0, -2.0])
    assert [r["unit"] for r in rows] == ["m", "m", "m/s", "m^2"]


def test_a_tolerance_is_met_within_itself_a_std_within_two_of_them():
    # residual 1.5: beyond a tolerance of 1, within two standard deviations of 1
    evidence = (Evidence("a", "delta_v", (3.5,), 1.0, True), Evidence("a", "delta_v", (3.5,), 1.0, False),
                Evidence("a", "delta_v", (2.5,), 1.0, False))  # residual 2.5: beyond 2 std
    assert [r["met"] for r in residuals(_result(), evidence)] == [False, True, False]


def test_the_heading_residual_is_the_shortest_signed_angle():
    """350 deg against 10 deg is 20 deg clockwise, not 340 deg."""
    e = Evidence("a", "rest", (3.0, 4.0), 1.0, True, heading_deg=10.0, heading_scale=5.0)
    rows = residuals(_result(heading_a=350.0), (e,))
    assert rows[0]["residual"] == pytest.approx(0.0)
    assert rows[1]["label"] == "a.rest_heading"
    assert rows[1]["residual"] == pytest.approx(-20.0)
    assert rows[1]["scaled"] == pytest.approx(-4.0)


def test_a_passed_point_is_its_distance_to_the_path_segment_not_the_nearest_sample():
    """The CG path from (0, 0) to (10, 0): the point (4, 3) is 3 m from it (its samples are >= 5 m away)."""
    rows = residuals(_result(), (Evidence("b", "passed", (4.0, 3.0), 2.0, True),
                                 Evidence("b", "passed", (13.0, 4.0), 1.0, True)))  # beyond the end: to (10, 0)
    assert rows[0]["residual"] == pytest.approx(3.0)
    assert rows[0]["scaled"] == pytest.approx(1.5)
    assert rows[1]["residual"] == pytest.approx(5.0)


def test_the_impact_point_is_where_the_first_impact_began_and_a_missing_impact_is_infinite():
    e = Evidence("a", "impact_point", (4.0, 6.0), 2.5, True)
    assert residuals(_result(), (e,))[0]["residual"] == pytest.approx(5.0)  # from (1, 2)
    assert residuals(_result(), (e,))[0]["scaled"] == pytest.approx(2.0)
    missing = residuals(_result(impact=False), (e,))[0]
    assert math.isinf(missing["residual"]) and not missing["met"]


def test_the_objective_is_the_sum_of_the_squared_scaled_residuals(monkeypatch, tmp_path):
    """evaluate() on a fake run (no physics): objective = sum(scaled^2), consistent iff all met."""
    import recon.result.run

    path = tmp_path / "s.toml"
    path.write_text("""
[scene]
name = "fake"
[[vehicles]]
id = "a"
mass = 1000
yaw_inertia = 1500
length = 4
width = 1.8
stiffness = 350e3
position = [0.0, 0.0]
heading_deg = 0
speed = 10
[[vehicles]]
id = "b"
mass = 1000
yaw_inertia = 1500
length = 4
width = 1.8
stiffness = 350e3
position = [10.0, 5.0]
heading_deg = 0
speed = 10
[unknowns]
"vehicles.a.speed" = [5.0, 15.0]
[[evidence]]
vehicle = "a"
rest = [0.0, 0.0]
tolerance = 0.5
[[evidence]]
vehicle = "b"
rest = [10.0, 2.0]
std = 4.0
""")
    problem = Problem.from_file(path)

    class Fake:
        def __init__(self, data):
            self.data = data

        def to_dict(self):
            return self.data

    result = _result()
    result["impacts"][0]["energy_dissipated"] = 1.0
    monkeypatch.setattr(recon.result.run, "simulate", lambda scene: Fake(result))
    trial = evaluate(problem, {"vehicles.a.speed": 10.0})
    assert trial.error == ""
    assert [r["scaled"] for r in trial.residuals] == pytest.approx([10.0, 0.5])
    assert trial.objective == pytest.approx(10.0**2 + 0.5**2)
    assert trial.consistent is False  # a is 5 m off with a 0.5 m tolerance
    result["vehicles"]["a"]["final"].update(x=0.3, y=0.0)
    trial = evaluate(problem, {"vehicles.a.speed": 10.0})
    assert trial.objective == pytest.approx(0.6**2 + 0.5**2)
    assert trial.consistent is True
