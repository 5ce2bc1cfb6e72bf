"""``recon report --units``: every speed on the page, in its advice and in the figures drawn with a
unit, is in the chosen unit and says so; every other number keeps its SI unit, labelled.

The page is parsed: each number a reader may check is a ``<span class="q">`` with its SI value
(``data-si``) and its unit (``data-unit``, "" for a number without one); the unit is printed in
the span or, for the parts of a group (``(+40.7, +20.7) km/h``), after it in the same cell. Texts
written in SI by the run, the fit or the study (warnings, the residual flags, the Monte Carlo
advice) are shown with their speeds converted into such spans.
"""

from __future__ import annotations

import json
import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path

import pytest

from recon.cli import main
from recon.presentation.report import build_report, read_folder
from recon.scene.toml_writer import dumps
from recon.units import OUTPUT_UNITS, speeds_in, wrap_heading_deg

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenes" / "paper_table1.toml"
CROSSING = ROOT / "scenes" / "fit_crossing.toml"

#: the units a number on the page may carry besides the speed unit: SI, labelled
SI_UNITS = {"", "m", "s", "ms", "kg", "kg m²", "kN/m²", "kN/m", "deg", "deg/s", "m²", "kJ", "kN", "kN s", "g", "m/s²"}
#: the blocks whose text holds a group's unit
BLOCKS = ("td", "th", "li", "p", "figcaption", "caption", "h1", "h2", "h3")


@pytest.fixture(scope="module")
def folders(tmp_path_factory) -> dict:
    base = tmp_path_factory.mktemp("units")
    run = base / "run"
    assert main(["run", str(PAPER), "--out", str(run), "--no-pictures"]) == 0  # stops at 2 s: still moving
    data = tomllib.loads(CROSSING.read_text())
    for e in data["evidence"]:
        e["tolerance"] = 3.5  # m: a few of 30 samples of the wide priors meet both (2 today)
    study = base / "crossing.toml"
    study.write_text(dumps(data))
    data["impact"]["restitution"] = {"closing_speed": [5.0, 15.0], "e": [0.1, 0.05]}  # speeds in a setting
    scene = base / "crossing_e.toml"
    scene.write_text(dumps(data))
    fit, mc = base / "fit", base / "mc"
    assert main(["fit", str(scene), "--out", str(fit), "--generations", "1", "--population", "2", "--polish", "2",
                 "--workers", "2", "--no-progress"]) == 0
    assert main(["montecarlo", str(study), "--samples", "30", "--out", str(mc), "--workers", "2",
                 "--no-progress"]) == 0
    return {"run": run, "fit": fit, "montecarlo": mc}


class Page(HTMLParser):
    """The page's text (outside scripts and styles), its figures' texts by title, and its numbers."""

    def __init__(self) -> None:
        super().__init__()
        self.text: list[str] = []  # outside the figures
        self.figures: dict[str, list[str]] = {}
        self.numbers: list[dict] = []
        self._skip = 0
        self._figure: str | None = None
        self._figure_depth = 0
        self._title = False
        self._blocks: list[list[str]] = []
        self._spans: list[dict | None] = []
        self._in_n: dict | None = None

    def handle_starttag(self, tag, attrs):  # type: ignore[no-untyped-def]
        a = dict(attrs)
        if tag in ("script", "style"):
            self._skip += 1
        if tag == "svg" and "figure" in (a.get("class") or "").split():
            self._figure, self._figure_depth = "", 1
        elif tag == "svg" and self._figure is not None:
            self._figure_depth += 1
        if tag == "title" and self._figure == "":
            self._title = True
        if tag in BLOCKS:
            self._blocks.append([])
        if tag == "span":
            if a.get("class") == "q":
                q = {"attrs": a, "n": "", "inner": "", "block": None}
                self.numbers.append(q)
                self._spans.append(q)
            else:
                self._spans.append(None)
                if a.get("class") == "n" and self._spans[:-1] and self._spans[-2] is not None:
                    self._in_n = self._spans[-2]

    def handle_endtag(self, tag):  # type: ignore[no-untyped-def]
        if tag in ("script", "style"):
            self._skip -= 1
        if tag == "svg" and self._figure is not None:
            self._figure_depth -= 1
            if self._figure_depth == 0:
                self._figure = None
        if tag == "title":
            self._title = False
        if tag in BLOCKS and self._blocks:
            text = "".join(self._blocks.pop())
            for q in self.numbers:
                if q["block"] is None and q.get("open_block") == len(self._blocks):
                    q["block"] = text
            if self._blocks:
                self._blocks[-1].append(text)
        if tag == "span" and self._spans:
            q = self._spans.pop()
            if q is None and self._in_n is not None:
                self._in_n = None

    def handle_data(self, data):  # type: ignore[no-untyped-def]
        if self._skip:
            return
        if self._title:
            self._figure = data
            self.figures.setdefault(data, [])
            return
        if self._figure is not None:
            self.figures.setdefault(self._figure, []).append(data)
            return
        self.text.append(data)
        if self._blocks:
            self._blocks[-1].append(data)
        for q in (s for s in self._spans if s is not None):
            q["inner"] += data
            q.setdefault("open_block", len(self._blocks) - 1)
        if self._in_n is not None:
            self._in_n["n"] += data


def _parse(html: str) -> Page:
    p = Page()
    p.feed(html)
    return p


def _number(text: str) -> float:
    return float(text.replace("−", "-").replace("+", ""))


def _figure_functions():  # type: ignore[no-untyped-def]
    """Each inline figure's title -> the function that draws it."""
    from recon.presentation.pictures.figures import impact_figure, trajectories_figure
    from recon.presentation.pictures.fit_plot import fit_history_figure
    from recon.presentation.pictures.montecarlo_plot import histogram_figure_of_rows, rest_scatter_figure_of_rows
    from recon.presentation.pictures.timeline_plot import timeline_figure

    return {"plan of the run": trajectories_figure, "time-distance diagram": timeline_figure, "the fit": fit_history_figure,
            "histograms": histogram_figure_of_rows, "rest positions": rest_scatter_figure_of_rows, "Impact": impact_figure}


KINDS = ("run", "fit", "montecarlo")


@pytest.fixture(scope="module")
def pages(folders) -> dict:
    """Each folder's page in each unit; the convergence note's reruns (the same in any unit) once per folder."""
    import recon.presentation.report.convergence as convergence

    checks: dict = {}
    once = convergence.half_step_check

    def cached(result: dict):  # type: ignore[no-untyped-def]
        key = json.dumps(result["settings"], sort_keys=True, default=str) + json.dumps(result["impacts"][:1], default=str)
        if key not in checks:
            checks[key] = once(result)
        return checks[key]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(convergence, "half_step_check", cached)
        return {(kind, units): build_report(read_folder(folders[kind]), units=units)
                for kind in KINDS for units in ("kmh", "mph", "si")}


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
@pytest.mark.parametrize("units", ["kmh", "mph"])
@pytest.mark.parametrize("kind", KINDS)
def test_no_speed_on_the_page_is_in_metres_per_second(pages, kind, units):
    from recon.presentation.report.svg import accepts_units

    page = _parse(pages[kind, units])
    text = "".join(page.text)
    assert not re.search(r"m/s(?![²^])", text), re.findall(r".{60}m/s(?![²^]).{20}", text)
    unit = OUTPUT_UNITS[units]["speed"][0]
    assert f"speeds in {unit}" in text
    functions = _figure_functions()
    checked = 0
    for title, texts in page.figures.items():
        func = functions.get(title) or functions["Impact"]
        if not accepts_units(func):  # drawn in SI until its function takes units (recon/render)
            continue
        checked += 1
        words = " ".join(texts)
        assert not re.search(r"m/s(?![²^])", words), (title, words[:300])
    assert checked >= 1  # at least the time-distance diagram


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
@pytest.mark.parametrize("units", ["kmh", "mph", "si"])
@pytest.mark.parametrize("kind", KINDS)
def test_every_speed_carries_the_unit_and_is_the_si_value_converted(pages, kind, units):
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    page = _parse(pages[kind, units])
    speeds = [q for q in page.numbers if q["attrs"].get("data-unit") == unit]
    assert len(speeds) >= 20
    for q in page.numbers:
        u = q["attrs"].get("data-unit")
        assert u is not None, q  # every number says its unit, "" for none
        assert u == unit or u in SI_UNITS, q  # (no m/s on a km/h page: m/s is not among the others)
    for q in speeds:
        printed = q["n"].strip()
        decimals = len(printed.split(".")[1]) if "." in printed else 0
        si = float(q["attrs"]["data-si"])
        assert _number(printed) == pytest.approx(si / per, abs=0.5001 * 10 ** -decimals), q
        if q["inner"].strip().endswith(unit):
            continue
        after = q["block"].split(q["inner"], 1)[-1]  # a group's part: its unit follows in the same cell
        assert unit in after, q


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
@pytest.mark.parametrize("units", ["kmh", "mph"])
def test_the_fit_best_values_and_priors_are_in_the_unit(pages, folders, units):
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    fit = json.loads((folders["fit"] / "fit.json").read_text())
    page = _parse(pages["fit", units])
    best = {q["attrs"]["data-name"]: q for q in page.numbers if q["attrs"].get("data-q") == "best"}
    fitted = {q["attrs"]["data-name"]: q for q in page.numbers if q["attrs"].get("data-q") == "unknown"}
    for name, value in fit["best"].items():
        for q in (best[name], fitted[name]):  # section 1 and the fitted table
            assert q["attrs"]["data-unit"] == unit and float(q["attrs"]["data-si"]) == value
            assert q["inner"].strip() == f"{value / per:.1f}\xa0{unit}"
    priors = [float(q["attrs"]["data-si"]) for q in page.numbers if q["attrs"].get("data-q") == "prior"]
    assert priors == [x for u in fit["unknowns"] for x in u["parameters"]]


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
@pytest.mark.parametrize("units", ["kmh", "mph"])
def test_warnings_and_advice_written_in_si_are_shown_in_the_unit(pages, folders, units):
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    result = json.loads((folders["run"] / "result.json").read_text())
    moving = [w for w in result["warnings"] if "still moving (" in w]
    assert moving  # the paper scene stops at 2 s
    page = _parse(pages["run", units])
    text = "".join(page.text)
    for w in moving:
        speed = float(re.search(r"\(([\d.]+) m/s\)", w).group(1))
        assert f"({speed / per:.1f}\xa0{unit})" in text or f"({speed / per:.2f}\xa0{unit})" in text
    summary = json.loads((folders["montecarlo"] / "summary.json").read_text())
    page = _parse(pages["montecarlo", units])
    text = "".join(page.text)
    for s in summary["consistent"]["suggestions"]:
        assert speeds_in(s, units).replace(f" {unit}", f"\xa0{unit}") in text


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
def test_the_montecarlo_study_that_kept_few_samples_points_to_the_fit(pages, folders):
    from recon.analysis.reconstruct import FEW_CONSISTENT, few_samples_advice

    summary = json.loads((folders["montecarlo"] / "summary.json").read_text())
    kept = summary["consistent"]["count"]
    assert 0 < kept < FEW_CONSISTENT and kept < 0.1 * summary["finished"]  # the scene keeps a few of 30
    assert summary["consistent"]["suggestions"] == [few_samples_advice()]
    assert summary["consistent"]["note"] == (f"only {kept} of {summary['finished']} samples "
                                             f"{'is' if kept == 1 else 'are'} consistent with every piece of evidence")
    text = "".join(_parse(pages["montecarlo", "kmh"]).text)
    assert few_samples_advice() in text and "recon fit" in few_samples_advice()
    assert text.count(few_samples_advice()) == 1


@pytest.mark.slow  # its pages: a fit and a 30-sample Monte Carlo through the commands, reported (about 24 s of CPU)
def test_headings_on_the_page_follow_the_one_rule(pages):
    for html in (pages[k, "si"] for k in KINDS):
        headings = [q for q in _parse(html).numbers if q["attrs"].get("data-q") == "heading"]
        assert headings
        for q in headings:
            shown = _number(q["n"])
            assert -180.0 < shown <= 180.0  # README, Conventions
            assert shown == pytest.approx(wrap_heading_deg(float(q["attrs"]["data-si"])), abs=0.051)


def test_si_speeds_in_a_text_are_converted_and_accelerations_are_not():
    text = "still moving at 5.71 m/s; widen x below 6 m/s; g 9.81 m/s² or 3 m/s^2; +0.30 m/s"
    assert speeds_in(text, "kmh") == ("still moving at 20.6 km/h; widen x below 21.6 km/h; g 9.81 m/s² or 3 m/s^2; "
                                      "+1.08 km/h")
    assert speeds_in(text, "si") == text


def test_the_few_samples_rule():
    from recon.analysis.reconstruct import few_consistent, few_samples_advice

    advice = few_samples_advice()
    assert few_consistent(50, 1000) is None  # enough to trust the ranges
    assert few_consistent(30, 100) is None  # a third kept: draw more samples, the prior is fine
    assert few_consistent(3, 100) == {"note": "only 3 of 100 samples are consistent with every piece of evidence",
                                      "suggestions": [advice]}
    assert few_consistent(1, 30)["note"].startswith("only 1 of 30 samples is ")
    none = few_consistent(0, 100, ["loosen a.rest"])
    assert none == {"note": "no sample is consistent with every piece of evidence",
                    "suggestions": ["loosen a.rest", advice]}
    widen = few_consistent(0, 100, ["widen vehicles.a.speed above 24 m/s: ..."])
    assert advice not in widen["suggestions"]  # the answer lies past a bound: tightening would be wrong
    assert few_consistent(0, 0, ["every sample failed to run"])["suggestions"] == ["every sample failed to run"]
