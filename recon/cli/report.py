"""``recon report DIR [--out FILE.html] [--units si|kmh|mph] [--format html|pdf]``: the case's report.

Writes one self-contained HTML page (:mod:`recon.presentation.report`) from a folder that ``recon run``,
``recon fit`` or ``recon montecarlo`` wrote, by default ``DIR/report.html``; ``--format pdf``
prints the same page to PDF through a headless browser (:mod:`recon.presentation.report.browser`) and says
which. Whole or not at all; bad input is one line and exit status 2.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from recon.errors import ReconError
from recon.units import OUTPUT_UNITS

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``recon report``."""
    p = sub.add_parser("report", help="one self-contained HTML page (or a PDF) of a run, fit or Monte Carlo folder")
    p.add_argument("folder", metavar="DIR", help="the folder recon run, recon fit, recon montecarlo or recon posterior wrote")
    p.add_argument("--out", metavar="FILE", help="the report file (default DIR/report.html, or .pdf)")
    p.add_argument("--units", choices=tuple(OUTPUT_UNITS), default="si",
                   help="speed unit of the report: si (m/s, the default), kmh or mph; the rest is SI")
    p.add_argument("--format", choices=("html", "pdf"), default=None,
                   help="html (default) or pdf, printed through a headless Chromium-family browser")


def run(args: argparse.Namespace) -> int:
    """Write the report."""
    from recon.plumbing.output_files import atomic_write
    from recon.presentation.report import build_report, read_folder

    folder = read_folder(args.folder)
    fmt = args.format or (Path(args.out).suffix.lstrip(".").lower() if args.out else "html")
    if fmt not in ("html", "pdf"):
        raise ReconError(f"--out: give a .html or .pdf file, got {Path(args.out).name}")
    out = Path(args.out) if args.out else folder.path / f"report.{fmt}"
    if out.suffix.lower() != f".{fmt}":
        raise ReconError(f"--out: {out.name} is not a .{fmt} file (--format {fmt})")
    if not out.parent.is_dir():
        raise ReconError(f"--out: folder {out.parent} does not exist")
    browser = None
    if fmt == "pdf":
        from recon.presentation.report.browser import require_browser

        browser = require_browser()  # before the work, not after
    html = build_report(folder, units=args.units)
    if fmt == "html":
        atomic_write(out, lambda tmp: Path(tmp).write_text(html, encoding="utf-8"))
        print(f"wrote {out}")
        return 0
    import tempfile

    from recon.presentation.report.browser import print_pdf

    with tempfile.TemporaryDirectory(prefix="recon-report-") as tmp:
        page = Path(tmp) / "report.html"
        page.write_text(html, encoding="utf-8")
        name = print_pdf(page, out, browser)
    print(f"wrote {out} (printed by {name})")
    return 0
