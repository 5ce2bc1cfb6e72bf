"""``recon report``: one self-contained HTML page per case, from the folder a run, fit or Monte
Carlo study wrote.

The page has six sections: the case (the scene, its files' sha256, the versions, the settings,
every vehicle's inputs and where each came from), the impacts (a table and a figure each), the
plan to scale with an animation of the whole run, the timeline (and for a fit or a Monte Carlo
folder the evidence, the fitted values or consistent ranges, the histograms), a convergence note
(the first impact at half the impact step) and the warnings; and, after the timeline, a section
per event data recorder of the scene's evidence (:mod:`recon.presentation.report.edr`). Everything is inline: no network,
no external script, style or font. The pictures are drawn from ``result.json`` (and the fit's
or the study's own files) alone; only the convergence note runs the scene again.
:func:`recon.presentation.report.browser.print_pdf` prints the page through a headless browser.
"""

from __future__ import annotations

from pathlib import Path

from recon.presentation.report.folder import CaseFolder, read_folder

__all__ = ["build_report", "read_folder", "CaseFolder"]


#: the sections that start a new printed page: the plan (a full-width figure and the key frames)
#: and the timeline (the reconstruction follows it). The others flow on after the section before
#: them, so that a short section (the convergence note, the warnings) or the last lines of a long
#: one (the case's inputs) do not stand on a page of their own.
PRINT_PAGE_BREAKS = ("plan", "timeline")


def _plan(result: dict, units) -> str:  # type: ignore[no-untyped-def]
    from recon.presentation.pictures.figures import trajectories_figure
    from recon.presentation.report.animation import animation_html, key_frames_html
    from recon.presentation.report.html import esc, note
    from recon.presentation.report.svg import figure_svg, with_units

    moving = [vid for vid, v in sorted(result["vehicles"].items()) if not v["final"].get("at_rest", False)]
    end = (f" {esc(', '.join(moving))} {'is' if len(moving) == 1 else 'are'} still moving when the run stops at "
           f"t = {max(v['final']['t'] for v in result['vehicles'].values()):.2f} s: drawn open, with an arrow of "
           f"the velocity; their end is not a rest position.") if moving else ""
    from recon.presentation.pictures.data import scene_evidence
    from recon.presentation.pictures.draw import EVIDENCE_MARKERS

    measured = (" The white markers in dashed circles are the scene's measured positions ([[evidence]]), each "
                "circle what meets it." if any(e.kind in EVIDENCE_MARKERS for e in scene_evidence(result)[0]) else "")
    return (f"<figure>{figure_svg(with_units(trajectories_figure, units.system, result), 'plan', title='plan of the run')}<figcaption>The plan "
            f"to scale: each vehicle's CG path and its outline every 0.5 s (labelled with its time, where the label "
            f"finds room), as deformed at that time; dashed the first contact, filled the rest position; the "
            f"hollow arrows are each vehicle's ΔV at each impact, labelled with its PDOF.{measured}{end}"
            f"</figcaption></figure>"
            '<h3 class="screen-only">Animation</h3>' + animation_html(result) +
            note("Move the slider, or play: each outline is placed at the vehicle's pose of the first trajectory "
                 "sample at or after the time shown, as deformed then; the line behind it is its CG path so far. "
                 "At the end, a vehicle at rest is labelled so, one still moving is dashed.", "note screen-only") +
            '<h3 class="print-only">Key frames</h3>' + key_frames_html(result) +
            note("The animation of the page, printed: the run at these instants, each outline at the vehicle's pose "
                 "of the first trajectory sample at or after the time, as deformed then, its CG path so far drawn "
                 "behind it; a vehicle still moving at the end is dashed.", "note print-only"))


def _warnings(folder: CaseFolder, units) -> str:  # type: ignore[no-untyped-def]
    """Section 6: the run's warnings and the fit's or the study's, each speed in the report's unit."""
    from recon.presentation.report.html import note

    lines = list(folder.result.get("warnings") or [])
    if folder.kind == "fit" and not (folder.fit or {}).get("consistent", True):
        lines.append("the best fit does not meet every piece of evidence (section 4)")
    if folder.kind == "montecarlo":
        c = (folder.summary or {}).get("consistent", {})
        if c.get("note"):
            lines.append(c["note"] + " (section 4)")
        if (folder.summary or {}).get("failed"):
            lines.append(f"{folder.summary['failed']} samples failed to run (samples.csv, column error)")  # type: ignore[index]
    if not lines:
        return note("None: the run raised no warning.")
    return '<ul class="warnings">' + "".join(f"<li>{units.text(w)}</li>" for w in lines) + "</ul>"


def build_report(folder: str | Path | CaseFolder, *, units: str = "si") -> str:
    """The report of a case folder as one HTML document (a string)."""
    from recon.presentation.report.animation import ANIMATION_SCRIPT
    from recon.presentation.report.case import case_section
    from recon.presentation.report.convergence import convergence_section
    from recon.presentation.report.evidence import reconstruction_section
    from recon.presentation.report.html import Units, esc, page, section
    from recon.presentation.report.impacts import impacts_section
    from recon.presentation.report.timeline import timeline_section

    case = folder if isinstance(folder, CaseFolder) else read_folder(folder)
    u = Units(units)
    result = case.result
    scene = result["scene"]
    kind = {"run": "run", "fit": "fit", "montecarlo": "Monte Carlo study"}[case.kind]
    from recon.presentation.report.edr import recorder_sections

    recorders = recorder_sections(result, u)
    titles = ["The case", "The impacts", "The plan", "The timeline" + (" and the reconstruction" if case.kind != "run"
                                                                        else "")] + \
        [t for _, t, _ in recorders] + ["Convergence", "Warnings"]
    anchors = ["case", "impacts", "plan", "timeline"] + [a for a, _, _ in recorders] + ["convergence", "warnings"]
    toc = "".join(f'<li><a href="#{a}">{esc(t)}</a></li>' for a, t in zip(anchors, titles))
    first = result.get("first_contact") or {}
    if first.get("t") is not None and abs(first["t"]) < 1e-9:
        when = "Times are seconds, t = 0 at first contact."
    elif first.get("t") is not None:
        when = f"Times are seconds from the start of the run; first contact at t = {first['t']:.3f} s."
    else:
        when = "Times are seconds from the start of the run; no impact happened."
    header = (f"<header><h1>{esc(scene.get('name', 'case'))}</h1>"
              f"<p class=\"lead\">{esc(scene.get('description') or '')}"
              f"{' — ' if scene.get('description') else ''}reconstruction report of a {esc(kind)} by recon; speeds in "
              f"{esc(u.speed_unit)}, everything else SI. {when}</p>"
              f'<nav class="toc"><ol>{toc}</ol></nav></header>')
    bodies = [case_section(case, u), impacts_section(result, u), _plan(result, u),
              timeline_section(result, u) + reconstruction_section(case, u)] + [b for _, _, b in recorders] + \
        [convergence_section(result, u), _warnings(case, u)]
    sections = "".join(section(k + 1, a, t, b, new_page=a in PRINT_PAGE_BREAKS)
                       for k, (a, t, b) in enumerate(zip(anchors, titles, bodies)))
    # (not printed: on paper, section 1's files table names result.json and its sha256)
    footer = (f"<footer>Written by <span class=\"mono\">recon report</span> from {esc(case.path)} (result.json sha256 "
              f"<span class=\"mono\">{esc(case.result_sha256)}</span>). The page is self-contained: it loads nothing "
              f"from anywhere.</footer>")
    return page(f"{scene.get('name', 'case')}: reconstruction report", header + sections + footer,
                script=ANIMATION_SCRIPT)
