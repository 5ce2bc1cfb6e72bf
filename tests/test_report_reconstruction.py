"""Reports of a fit folder and of a Monte Carlo folder: their evidence, fitted values or consistent
ranges, and histograms, from the folders' own files."""

from __future__ import annotations

import csv
import json
import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path

import pytest

from recon.cli import main
from recon.scene.toml_writer import dumps

ROOT = Path(__file__).resolve().parents[1]
CROSSING = ROOT / "scenes" / "fit_crossing.toml"


#: every test here reads the folders of a fit and a Monte Carlo through the commands, reported (about 8 s of CPU)
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def folders(tmp_path_factory) -> dict:
    base = tmp_path_factory.mktemp("reconstruction")
    data = tomllib.loads(CROSSING.read_text())
    # priors about the speeds the evidence came from (16 and 11 m/s): most samples are consistent
    data["unknowns"] = {"vehicles.a.speed": [15.7, 16.3], "vehicles.b.speed": {"normal": [11.0, 0.1]}}
    for e in data["evidence"]:
        e["tolerance"] = 1.2  # m: the rest positions move by about a metre over these priors
    scene = base / "crossing.toml"
    scene.write_text(dumps(data))
    fit, mc = base / "fit", base / "mc"
    assert main(["fit", str(scene), "--out", str(fit), "--generations", "1", "--population", "2", "--polish", "2",
                 "--workers", "1", "--no-progress"]) == 0
    assert main(["montecarlo", str(scene), "--samples", "6", "--out", str(mc), "--workers", "1",
                 "--no-progress"]) == 0
    for d in (fit, mc):
        assert main(["report", str(d), "--units", "kmh"]) == 0
    return {"fit": fit, "mc": mc}


class _Tables(HTMLParser):
    """The text of every table cell, by table class; the titles of the inline figures."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.figures: list[str] = []
        self._cls, self._row, self._cell, self._in_title = None, None, None, False

    def handle_starttag(self, tag, attrs):  # type: ignore[no-untyped-def]
        a = dict(attrs)
        if tag == "table":
            self._cls = a.get("class", "")
            self.tables.setdefault(self._cls, [])
        elif tag == "tr" and self._cls is not None:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
        elif tag == "title":
            self._in_title = True

    def handle_endtag(self, tag):  # type: ignore[no-untyped-def]
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell).strip())  # type: ignore[union-attr]
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._cls].append(self._row)  # type: ignore[index]
            self._row = None
        elif tag == "table":
            self._cls = None
        elif tag == "title":
            self._in_title = False

    def handle_data(self, data):  # type: ignore[no-untyped-def]
        if self._cell is not None:
            self._cell.append(data)
        if self._in_title:
            self.figures.append(data)


def _parse(folder: Path) -> _Tables:
    p = _Tables()
    p.feed((folder / "report.html").read_text(encoding="utf-8"))
    return p


def test_the_fit_report_has_its_evidence_residuals_and_fitted_values(folders):
    fit = json.loads((folders["fit"] / "fit.json").read_text())
    page = _parse(folders["fit"])
    evidence = page.tables["evidence"]
    assert [r[0] for r in evidence[1:]] == ["a.rest", "b.rest"] == [r["label"] for r in fit["residuals"]]
    for row, r in zip(evidence[1:], fit["residuals"]):
        assert row[1] == {"a.rest": "(10.24, 5.41\xa0m)", "b.rest": "(5.01, 0.66\xa0m)"}[row[0]]  # measured, as written
        assert row[2] == "1.20\xa0m"  # met within the tolerance
        assert float(row[4].split()[0].replace("−", "-")) == pytest.approx(r["residual"], rel=1e-3, abs=1e-4)
        assert row[5].startswith("met" if r["met"] else "not met")
    fitted = {r[0]: r[2] for r in page.tables["fitted"][1:]}
    for name, value in fit["best"].items():
        assert fitted[name] == f"{value * 3.6:.1f}\xa0km/h"  # a speed, in the report's unit
    assert "the fit" in page.figures  # the objective's history and the residual bars


def test_the_montecarlo_report_has_its_evidence_ranges_and_histograms(folders):
    summary = json.loads((folders["mc"] / "summary.json").read_text())
    page = _parse(folders["mc"])
    assert summary["consistent"]["count"] >= 3  # the priors hold the truth
    evidence = page.tables["evidence"]
    assert [r[0] for r in evidence[1:]] == ["a.rest", "b.rest"]
    assert [int(r[-1]) for r in evidence[1:]] == [summary["evidence_met"][k] for k in ("a.rest", "b.rest")]
    ranges = {r[0]: r for r in page.tables["ranges"][1:]}
    for name in ("vehicles.a.speed", "vehicles.b.speed"):
        s = summary["consistent"]["unknowns"][name]
        assert ranges[name][2].startswith(f"{s['min'] * 3.6:.1f}\xa0km/h to {s['max'] * 3.6:.1f}\xa0km/h")
    assert "histograms" in page.figures and "rest positions" in page.figures
    html = (folders["mc"] / "report.html").read_text(encoding="utf-8")
    for name in summary["unknowns"]:  # a panel per unknown in the histograms
        assert html.count(f">{name}</text>") >= 1


def test_montecarlo_writes_the_run_of_the_sample_closest_to_the_evidence(folders):
    summary = json.loads((folders["mc"] / "summary.json").read_text())
    with (folders["mc"] / "samples.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if not r["error"]]
    best = min(rows, key=lambda r: float(r["objective"]))
    assert summary["shown"]["sample"] == int(best["sample"])
    result = json.loads((folders["mc"] / "result.json").read_text())
    initial = result["vehicles"]["a"]["initial"]
    assert (initial["vx"] ** 2 + initial["vy"] ** 2) ** 0.5 == pytest.approx(float(best["vehicles.a.speed"]))
    html = (folders["mc"] / "report.html").read_text(encoding="utf-8")
    assert re.search(rf"run shown in sections 2, 3 and 5 is sample {best['sample']}\b", html)


def test_the_fit_and_montecarlo_folders_plans_draw_the_scenes_evidence(folders):
    """The runs a fit or a study shows carry the scene's [[evidence]] in their scene document (the
    trials drop it), so their trajectories.png and report plan draw it beside what they computed."""
    from matplotlib.patches import Circle

    from recon.presentation.pictures.figures import trajectories_figure

    written = tomllib.loads((Path(folders["fit"]).parent / "crossing.toml").read_text())["evidence"]
    for d in (folders["fit"], folders["mc"]):
        result = json.loads((Path(d) / "result.json").read_text())
        assert result["scene"]["document"]["evidence"] == written
        circles = [p for p in trajectories_figure(result).axes[0].patches if isinstance(p, Circle)]
        assert sorted(tuple(c.center) for c in circles) == sorted(tuple(e["rest"]) for e in written)
        assert "unknowns" not in result["scene"]["document"]  # a run of values, not the problem
