"""``recon validate --inverse``: the inverse problem of a staged test (its speeds the unknowns,
one prior, delta-V left out, a stopped car kept stopped), its files and columns."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from recon.analysis.inverse import EVIDENCE_SETS, INVERSE_COLUMNS, INVERSE_PRIOR, inverse_problem
from recon.cli import main

RICSAC = Path(__file__).resolve().parents[1] / "scenes" / "ricsac"


def test_the_inverse_problem_is_the_speeds_from_the_evidence_without_delta_v():
    problem, measured, roles = inverse_problem(RICSAC / "ricsac01.toml")
    assert [u.name for u in problem.unknowns] == ["vehicles.v2.speed", "vehicles.v1.speed"]
    assert all(u.prior == "uniform" and u.parameters == INVERSE_PRIOR for u in problem.unknowns)
    kinds = {e.kind for e in problem.evidence}
    assert "delta_v" not in kinds and {"post_velocity", "crush_profile", "pdof_deg"} <= kinds
    assert measured == {"v1": 8.8, "v2": 8.8} and roles == {"v1": "striking", "v2": "struck"}
    damage, _, _ = inverse_problem(RICSAC / "ricsac01.toml", "damage")
    assert {e.kind for e in damage.evidence} == set(EVIDENCE_SETS["damage"])
    # a car the test had stopped stays stopped: one unknown in a front-to-rear test
    rear, measured, _ = inverse_problem(RICSAC / "ricsac03.toml")
    assert measured["v2"] == 0.0 and [u.name for u in rear.unknowns] == ["vehicles.v1.speed"]


def test_validate_inverse_writes_the_files_and_columns_of_the_issue(tmp_path, capsys):
    out = tmp_path / "inv"
    assert main(["validate", "--inverse", str(RICSAC / "ricsac03.toml"), "--out", str(out), "--walkers", "4",
                 "--steps", "3", "--workers", "1"]) == 0
    assert "NOT converged" in capsys.readouterr().out
    with (out / "inverse.csv").open() as fh:
        reader = csv.reader(fh)
        assert tuple(next(reader)) == INVERSE_COLUMNS
        rows = list(reader)
    assert [r[:4] for r in rows] == [["ricsac03", "v1", "striking", "9.4"]]
    summary = json.loads((out / "inverse_summary.json").read_text())
    assert summary["evidence"] == "all" and summary["all"]["n"] == 1
    assert {"mean_abs_relative_error_pct", "coverage_pct", "mean_width_pct"} <= set(summary["all"])
    assert set(summary["roles"]) == {"striking"}
    md = (out / "validation.md").read_text()
    assert "did NOT converge" in md and "Neades 2011" in md
    assert (out / "inverse.png").is_file()


def test_a_row_is_scored_against_the_measured_speed():
    from recon.analysis.inverse import InverseRow, inverse_summary

    inside = InverseRow("t", "v1", "striking", 10.0, 11.0, 9.0, 12.0, True)
    assert inside.relative_error_pct == pytest.approx(10.0) and inside.covered and inside.width_pct == pytest.approx(30.0)
    below = InverseRow("t", "v2", "struck", 10.0, 7.0, 6.0, 9.5, False)  # the interval ends below the speed
    above = InverseRow("u", "v1", "striking", 10.0, 12.0, 10.5, 13.0, True)  # ... or starts above it
    assert not below.covered and not above.covered and below.relative_error_pct == pytest.approx(-30.0)
    s = inverse_summary([inside, below, above], "all")
    assert s["all"]["mean_abs_relative_error_pct"] == pytest.approx((10 + 30 + 20) / 3)
    assert s["all"]["covered"] == 1 and s["all"]["coverage_pct"] == pytest.approx(100 / 3)
    assert s["all"]["mean_width_pct"] == pytest.approx((30 + 35 + 25) / 3) and s["all"]["converged"] == 2
    assert s["roles"]["striking"]["n"] == 2 and s["roles"]["struck"]["covered"] == 0
    assert s["goals"]["coverage_pct"]["met"] is False and s["goals"]["mean_width_pct"]["met"] is True


def test_ctrl_c_in_validate_inverse_writes_the_tests_so_far_and_exits_130(tmp_path, monkeypatch):
    import recon.analysis.posterior as posterior

    real = posterior._point_task
    calls = {"n": 0}

    def stopped(task):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 8:  # the start (4 walkers), then a few steps in (a proposal out of bounds is not run)
            raise KeyboardInterrupt
        return real(task)

    monkeypatch.setattr(posterior, "_point_task", stopped)
    out = tmp_path / "inv"
    assert main(["validate", "--inverse", str(RICSAC / "ricsac03.toml"), str(RICSAC / "ricsac04.toml"), "--out",
                 str(out), "--walkers", "4", "--steps", "5", "--workers", "1"]) == 130
    summary = json.loads((out / "inverse_summary.json").read_text())
    assert summary["interrupted"] is True and summary["tests_left_out"] == ["ricsac04"]
    assert summary["scenes"]["ricsac03"]["interrupted"] is True and summary["all"]["n"] == 1
    assert "Interrupted (Ctrl-C)" in (out / "validation.md").read_text()


def test_the_inverse_flags_alone_are_one_line(tmp_path, capsys):
    out = tmp_path / "v"
    assert main(["validate", str(RICSAC / "ricsac01.toml"), "--out", str(out), "--evidence", "damage"]) == 2
    assert capsys.readouterr().err.strip() == "--evidence: only with --inverse (the forward validation runs each scene once)"
    assert main(["validate", "--inverse", str(RICSAC / "ricsac01.toml"), "--out", str(out), "--set",
                 "impact.restitution=0"]) == 2
    assert "--set: not with --inverse" in capsys.readouterr().err and not out.exists()
