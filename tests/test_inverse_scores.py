"""recon validate --inverse on scenes/ricsac, in CI: the recorded scores and their guard.

``scenes/ricsac/inverse_expected.json`` (``python tools/record_inverse.py DIR... --record``, on
purpose only) holds the measured scores of the posteriors (too costly for CI: minutes per test)
and the guard: the grid posterior (an exact quadrature of the same posterior, no sampler) of the
two front-to-rear tests, whose one unknown is the striking car's speed. A change that makes the
reconstruction of those speeds worse than recorded, by more than the slack, fails here.
"""

from __future__ import annotations

import importlib.util
import json

import pytest

from recon.analysis.inverse import EVIDENCE_SETS, GOALS, INVERSE_COLUMNS, InverseRow, inverse_summary
from scenes import ROOT

RECORD = json.loads((ROOT / "scenes" / "ricsac" / "inverse_expected.json").read_text(encoding="utf-8"))


def _tool():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("record_inverse", ROOT / "tools" / "record_inverse.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def test_the_record_was_made_with_the_suites_setting_and_holds_what_the_issue_names():
    import tomllib

    impact = tomllib.loads((ROOT / "scenes" / "ricsac" / "ricsac01.toml").read_text(encoding="utf-8"))["impact"]
    assert RECORD["impact"] == impact
    assert "all" in RECORD["measured"]  # the sampler's; "EVIDENCE/grid": the grid posterior's; "/combined": both
    for key, m in RECORD["measured"].items():
        evidence = key.split("/")[0]
        assert evidence in EVIDENCE_SETS and m["method"] == (key.split("/")[1] if "/" in key else "sampler")
        assert {"mean_abs_relative_error_pct", "coverage_pct", "mean_width_pct"} <= set(m["all"])
        assert set(m["goals"]) == set(GOALS[evidence])
        assert all(set(r) == set(INVERSE_COLUMNS) for r in m["rows"])
        # the summary is the rows' own (nothing typed in by hand)
        rows = [InverseRow(r["scene"], r["vehicle"], r["role"], float(r["measured_speed"]), float(r["median"]),
                           float(r["q05"]), float(r["q95"]), r["converged"] == "true") for r in m["rows"]]
        again = inverse_summary(rows, evidence)
        assert again["all"]["covered"] == m["all"]["covered"]
        assert again["all"]["mean_abs_relative_error_pct"] == pytest.approx(m["all"]["mean_abs_relative_error_pct"],
                                                                            abs=1e-3)


def test_the_comparison_trips_on_worse_scores():
    tool = _tool()
    guard = RECORD["guard"]
    rows = [InverseRow(r["scene"], r["vehicle"], "striking", 10.0, 10.0 * (1 + guard["abs_relative_error_pct"][r["scene"]]
                                                                            / 100), r["q05"], r["q95"], True)
            for r in guard["rows"]]
    as_recorded = {"all": {k: spec["value"] for k, spec in guard["metrics"].items()}}
    assert tool.regressions(as_recorded, rows, guard) == []
    worse = {"all": {**as_recorded["all"], "mean_abs_relative_error_pct": as_recorded["all"]["mean_abs_relative_error_pct"] + 2}}
    assert [f.split(":")[0] for f in tool.regressions(worse, rows, guard)] == ["mean_abs_relative_error_pct"]
    off = [InverseRow(r.scene, r.vehicle, r.role, r.measured_speed, r.median * 1.05, r.q05, r.q95, True) for r in rows]
    assert len(tool.regressions(as_recorded, off, guard)) == len(rows)


@pytest.mark.slow  # the grid posteriors of two tests: about 130 runs of the impact phase (20-60 s of CPU)
def test_the_reconstructed_speeds_of_the_front_to_rear_tests_are_not_worse_than_recorded():
    tool = _tool()
    summary, rows, _ = tool.guard_scores(workers=2)
    failures = tool.regressions(summary, rows, RECORD["guard"])
    assert not failures, "\n".join(failures)
