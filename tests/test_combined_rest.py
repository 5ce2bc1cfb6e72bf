"""``combined_rest = [x, y]`` with ``vehicles = [...]`` (issue 22): the rest of several vehicles'
common, mass-weighted CG, as rest evidence is scored (fit, Monte Carlo, validate)."""

from __future__ import annotations

import copy

import pytest

from recon.analysis.residuals import combined_cg, residuals
from recon.errors import SceneError
from recon.scene.evidence import read_evidence

IDS = ["a", "b", "c"]


def _result(at_rest: bool = True) -> dict:
    """A run's result.json data: a (1000 kg) ends at (0, 0), b (3000 kg) at (4, 0)."""
    def vehicle(mass: float, x: float) -> dict:
        row = [2.0, x, 0.0, 0.0, 0.0 if at_rest else 1.5, 0.0, 0.0]
        return {"inputs": {"values": {"mass": mass}}, "trajectory": [[0.0, x - 5.0, 0.0, 0.0, 3.0, 0.0, 0.0], row],
                "final": {"t": 2.0, "x": x, "y": 0.0, "heading_deg": 0.0, "vx": row[4], "vy": 0.0,
                          "yaw_rate_deg_s": 0.0, "at_rest": at_rest}}
    return {"vehicles": {"a": vehicle(1000.0, 0.0), "b": vehicle(3000.0, 4.0)}, "impacts": []}


def _evidence(**entry: object):  # type: ignore[no-untyped-def]
    item = {"vehicles": ["a", "b"], "combined_rest": [3.0, 0.3], "tolerance": 0.5, **entry}
    return read_evidence({"evidence": [item]}, "x.toml", IDS)


def test_combined_rest_is_the_mass_weighted_common_cg():
    (e,) = _evidence()
    assert e.kind == "combined_rest" and e.vehicles == ("a", "b") and e.vehicle_ids() == ("a", "b")
    assert e.label() == "a+b.combined_rest"
    assert e.record()["vehicles"] == ["a", "b"] and e.record()["unit"] == "m"
    assert combined_cg(_result(), ("a", "b"))[0] == pytest.approx((3.0, 0.0))  # (1000 * 0 + 3000 * 4) / 4000
    (r,) = residuals(_result(), (e,))
    assert r["label"] == "a+b.combined_rest" and r["unit"] == "m"
    assert r["residual"] == pytest.approx(0.3) and r["met"] and r["flag"] == ""  # the plain mean (2, 0) misses it
    (far,) = residuals(_result(), _evidence(combined_rest=[2.0, 0.0]))
    assert far["residual"] == pytest.approx(1.0) and not far["met"]


def test_combined_rest_of_vehicles_still_moving_is_never_met():
    (r,) = residuals(_result(at_rest=False), _evidence())
    assert not r["met"] and r["residual"] == pytest.approx(0.3)
    assert r["flag"] == "a still moving at 1.50 m/s when the run stopped at t = 2 s; b still moving at 1.50 m/s " \
                        "when the run stopped at t = 2 s"


@pytest.mark.parametrize("entry,field,words", [
    ({"vehicles": None}, "evidence[0].combined_rest", "needs vehicles"),
    ({"combined_rest": None, "rest": [1.0, 2.0]}, "evidence[0].vehicles", "only with combined_rest"),
    ({"vehicles": ["a", "x"]}, "evidence[0].vehicles[1]", "unknown vehicle 'x'"),
    ({"vehicles": ["a"]}, "evidence[0].vehicles", "must name 2 .. 64 vehicles, got 1"),
    ({"vehicles": ["a", "a"]}, "evidence[0].vehicles[1]", "'a' is named twice"),
    ({"vehicle": "a"}, "evidence[0].vehicle", "give vehicle or vehicles, not both"),
    ({"vehicles": None, "combined_rest": None, "rest": [1.0, 2.0]}, "evidence[0].vehicle", "missing required key"),
])
def test_bad_combined_rest_is_one_clear_error(entry, field, words):
    item = {"vehicles": ["a", "b"], "combined_rest": [3.0, 0.3], "tolerance": 0.5}
    item.update(entry)
    item = {k: v for k, v in item.items() if v is not None}
    with pytest.raises(SceneError) as err:
        read_evidence({"evidence": [copy.deepcopy(item)]}, "x.toml", IDS)
    assert err.value.field == field and words in err.value.reason, str(err.value)


def test_combined_rest_is_scored_by_montecarlo_and_validate(tmp_path):
    """The engaged scene's evidence (its pair's rest) through a Monte Carlo study of the file's
    speeds and through recon validate: met, as rest evidence is, at the truth."""
    import tomllib

    from recon.analysis.reconstruct import Problem, montecarlo
    from recon.analysis.validation import validate_scene
    from recon.scene.toml_writer import dumps
    from scenes import ROOT

    scene = ROOT / "scenes" / "engaged_intersection.toml"
    data = tomllib.loads(scene.read_text(encoding="utf-8"))
    data["unknowns"] = {"vehicles.sedan.speed": ["60 km/h", "60 km/h"], "vehicles.suv.speed": ["25 km/h", "25 km/h"]}
    path = tmp_path / "scene.toml"
    path.write_text(dumps(data))
    trials = montecarlo(Problem.from_file(path), 2, seed=1, workers=1, progress=False)
    for t in trials:
        (r,) = t.residuals
        assert r["label"] == "sedan+suv.combined_rest" and r["met"] and t.consistent
    (row,) = validate_scene(str(scene)).rows
    assert (row.vehicle, row.role, row.quantity, row.within_tolerance) == ("sedan+suv", "other", "combined_rest", True)
    assert row.error == pytest.approx(trials[0].residuals[0]["residual"], abs=1e-12)
    assert row.measured == pytest.approx(row.predicted, abs=0.25)  # how far the common CG went, measured and run
