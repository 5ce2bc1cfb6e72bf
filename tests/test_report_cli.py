"""``recon report``'s command line: bad input is one line and exit 2, nothing written; the units
flag; ``--format pdf`` through the headless browser, and one line when there is none."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from browser import browser_or_skip
from recon.cli import main

ROOT = Path(__file__).resolve().parents[1]
POLE = ROOT / "scenes" / "pole.toml"


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("pole")
    assert main(["run", str(POLE), "--out", str(out), "--units", "kmh"]) == 0
    return out


def _one_line(capsys) -> str:  # type: ignore[no-untyped-def]
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_a_folder_without_result_json_is_one_line(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("not a run")
    assert main(["report", str(tmp_path)]) == 2
    assert "no result.json" in _one_line(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize("content, words", [
    ({"schema": "recon.sweep/1"}, "schema: expected 'recon.result/1', got 'recon.sweep/1'"),
    ([1, 2, 3], "schema: expected 'recon.result/1'"),
    ("{ not json", "not a readable result.json"),
    ({"schema": "recon.result/1", "vehicles": {}}, "scene: missing"),
])
def test_a_result_of_another_schema_is_one_line(tmp_path, capsys, content, words):
    (tmp_path / "result.json").write_text(content if isinstance(content, str) else json.dumps(content))
    assert main(["report", str(tmp_path)]) == 2
    assert words in _one_line(capsys)
    assert not (tmp_path / "report.html").exists()


def test_a_missing_folder_and_a_bad_out_are_one_line(tmp_path, capsys, run):
    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "not found" in _one_line(capsys)
    assert main(["report", str(run), "--out", str(tmp_path / "no" / "r.html")]) == 2
    assert "does not exist" in _one_line(capsys)
    assert main(["report", str(run), "--out", str(tmp_path / "r.docx")]) == 2
    assert ".html or .pdf" in _one_line(capsys)


def test_the_units_flag_sets_the_speeds(tmp_path, run):
    out = tmp_path / "r.html"
    assert main(["report", str(run), "--out", str(out), "--units", "kmh"]) == 0
    html = out.read_text(encoding="utf-8")
    result = json.loads((run / "result.json").read_text())
    impact = result["impacts"][0]
    vid = next(p for p in impact["pair"] if p in result["vehicles"])
    found = re.search(rf'<span class="q" data-q="delta_v" data-vehicle="{vid}" data-impact="0" '
                      rf'data-si="([^"]+)" data-unit="km/h"><span class="n">([^<]+)</span>&nbsp;km/h', html)
    assert found, "delta-v in km/h"
    assert float(found.group(1)) == impact["delta_v"][vid]
    assert float(found.group(2)) == pytest.approx(impact["delta_v"][vid] * 3.6, abs=0.05)
    assert "pole" in html and "rigid obstacle" in html  # the pole, named in its impact's table


def test_without_a_browser_pdf_is_one_line(tmp_path, capsys, run, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # nothing to find
    monkeypatch.delenv("RECON_BROWSER", raising=False)
    assert main(["report", str(run), "--format", "pdf", "--out", str(tmp_path / "r.pdf")]) == 2
    err = _one_line(capsys)
    assert err.startswith("--format pdf: no headless browser found") and "chromium" in err
    assert not (tmp_path / "r.pdf").exists()


@pytest.mark.slow  # the browser prints the report (about 3 s of CPU)
def test_pdf_is_printed_by_the_browser_and_says_which(tmp_path, run):
    """As a user runs it: a process of its own, whose file descriptors 3 and 4 are free (the
    browser's pipe goes there in its child only)."""
    import subprocess
    import sys

    browser = browser_or_skip()
    out = tmp_path / "case.pdf"
    done = subprocess.run([sys.executable, "-m", "recon", "report", str(run), "--format", "pdf", "--out", str(out)],
                          capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    said = done.stdout
    assert f"wrote {out} (printed by " in said and browser in said
    data = out.read_bytes()
    assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
    pages = len(re.findall(rb"/Type\s*/Page[^s]", data))
    assert 2 <= pages <= 8, pages  # six sections that flow, the plan and the timeline from a new page
    assert shutil.which(Path(browser).name) or Path(browser).is_file()
