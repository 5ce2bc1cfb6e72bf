"""A report section per event data recorder: the download beside the run's simulated recorder.

For each ``edr`` entry of the scene's evidence (read again from the result's ``scene.document``,
as the pictures read it): the files and the comparison's settings, ``edr.png``'s panels of that
recorder, the pre-crash samples (nominal and run time, recorded and simulated speed, brake and
steering), the crash pulse's maxima and end of event, and the residuals with what meets them
(:func:`recon.analysis.residuals.recorder_comparison`).
"""

from __future__ import annotations

import math

from recon.presentation.report.html import Units, esc, note, quantity, table
from recon.presentation.report.svg import figure_svg, with_units

__all__ = ["recorder_sections"]


def recorder_sections(result: dict, units: Units) -> list[tuple[str, str, str]]:
    """``[(anchor, title, body)]``, one per recorder of the scene's evidence (none without any)."""
    from recon.presentation.pictures.edr_plot import recorder_entries

    return [(f"edr-{e.vehicle}", f"Event data recorder: {e.vehicle}", _body(result, e, units))
            for e in recorder_entries(result)]


def _body(result: dict, e, units: Units) -> str:  # type: ignore[no-untyped-def]
    from recon.analysis.residuals import recorder_comparison
    from recon.presentation.pictures.edr_plot import edr_figure

    rec = e.recorder
    c = recorder_comparison(result, e)
    files = [f"<span class=\"mono\">{esc(f.path)}</span> (sha256 <span class=\"mono\">{esc(f.sha256[:16])}…</span>)"
             for f in (rec.precrash, rec.pulse) if f is not None]
    parts = [f"<p>The download of {esc(e.vehicle)}'s recorder: {', '.join(files)}. The run's recorder reads the "
             f"mean of the {esc(len(result['vehicles'][e.vehicle]['recorder']['wheels_read']) or 'no')} wheels' "
             f"speeds (a locked wheel reads zero) and integrates the acceleration of the module at "
             f"({quantity(rec.module[0], '.2f', 'm', shown=False)}, {quantity(rec.module[1], '.2f', 'm')}) in body "
             f"axes{'' if rec.module_given else ' (the CG: the default)'}; the recorder's time zero is "
             f"{quantity(rec.time_offset * 1e3, '+.1f', 'ms', si=rec.time_offset)} after first contact. Each recorded "
             f"speed has a standard deviation of {units.speed(rec.speed_std)}, the delta-V one of "
             f"{quantity(rec.delta_v_std_pct, '.3g', '%')} of its maximum (Part 563's accuracy by default).</p>"]
    fig = with_units(edr_figure, units.system, result, vehicles=[e.vehicle])
    parts.append(f"<figure>{figure_svg(fig, f'edr-{e.vehicle}', title=f'event data recorder of {e.vehicle}')}"
                 "<figcaption>Grey: what the recorder stored, with the band that meets it (two standard deviations); "
                 "colour: the run's recorder. The pre-crash samples are drawn at the run times the comparison fits "
                 "them to (their nominal time, the recorder's time zero and the asynchronous offset); the pulse in "
                 "recon's body axes (x forward, y to the left: the file's SAE J670 lateral turned).</figcaption></figure>")
    p = c["precrash"]
    if p is not None:
        headers = ["nominal t", "run t", "recorded speed", "the run's recorder"]
        rows = []
        for k, tau in enumerate(p["time"]):
            row = [quantity(tau, "+.2f", "s"), quantity(p["run_time"][k], "+.3f", "s"),
                   units.speed(p["recorded_speed"][k]), units.speed(p["simulated_speed"][k])]
            if p["recorded_brake"] is not None:
                rb, sb = p["recorded_brake"][k], p["simulated_brake"][k]
                row.append(("on" if rb else "off") + " / " + ("on" if sb else "off")
                           + ("" if rb == sb else ' <b class="warn">disagree</b>'))
            if p["recorded_steering"] is not None:
                row.append(f"{quantity(p['recorded_steering'][k], '+.0f', 'deg', shown=False)} / "
                           f"{quantity(p['simulated_steering'][k], '+.1f', 'deg')}")
            if p["accelerator_pct"] is not None:
                row.append(quantity(p["accelerator_pct"][k], ".0f", "%"))
            rows.append(row)
        if p["recorded_brake"] is not None:
            headers.append("service brake, recorded / run")
        if p["recorded_steering"] is not None:
            headers.append("steering wheel, recorded / run")
        if p["accelerator_pct"] is not None:
            headers.append("accelerator (shown)")
        parts.append("<h3>Pre-crash</h3>" + table(headers, rows, cls="edr-precrash") +
                     note(f"The samples lie {quantity(p['offset'], '+.3f', 's')} off their nominal times "
                          f"({esc(p['how'])}; Part 563: pre-crash and crash data are asynchronous). At first contact "
                          f"the run's recorder reads {units.speed(p['speed_at_contact'])}."))
    q = c["pulse"]
    if q is not None:
        ends = ("is still going at the file's last sample: <b>truncated</b>, as the recorder's would be"
                if q["truncated"] else f"ends {quantity(q['end_of_event'] * 1e3, '.0f', 'ms', si=q['end_of_event'])} "
                                       "after the recorder's time zero (Part 563's end of event)")
        parts.append("<h3>Crash pulse</h3>" + note(
            f"Maximum delta-V {units.speed(q['max_recorded'])} recorded, reached at "
            f"{quantity(q['max_time_recorded'] * 1e3, '.0f', 'ms', si=q['max_time_recorded'])}; the run's "
            f"{units.speed(q['max_simulated'])} at "
            f"{quantity(q['max_time_simulated'] * 1e3, '.0f', 'ms', si=q['max_time_simulated'])}. The run's pulse {ends}."))
    rows = []
    for r in c["entries"]:
        name = r["label"]
        value = r["residual"]
        if not math.isfinite(value):
            shown = "–"
        elif r["unit"] == "m/s":
            shown = units.speed(value, sign=True)
        else:
            shown = quantity(value, "+.3g", r["unit"])
        nuisance = name.endswith(".precrash_offset")
        verdict = "a nuisance, taken out" if nuisance else ("<b>met</b>" if r["met"] else '<b class="warn">not met</b>')
        rows.append([f'<span class="mono">{esc(name)}</span>', shown,
                     quantity(r["scaled"], "+.2f", ""), verdict, units.text(r.get("note", ""))])
    parts.append("<h3>Residuals</h3>" + table(["evidence", "residual", "scaled", "", "note"], rows, cls="evidence"))
    return "".join(parts)
