"""Section 4 of a report, first part: the timeline -- the time-distance diagram and its events."""

from __future__ import annotations

from recon.presentation.report.html import Units, esc, note, quantity, table
from recon.presentation.report.svg import figure_svg, with_units

__all__ = ["timeline_section"]

_EVENT_TEXT = {"start": "start of the run", "reaction": "reaction point", "braking": "braking begins",
               "first_contact": "first contact", "separation": "separation", "engaged": "welded (engaged)",
               "rest": "at rest"}


def timeline_section(result: dict, units: Units) -> str:
    """The diagram and a table of every vehicle's events."""
    from recon.presentation.pictures.timeline_plot import timeline_figure
    from recon.result.timeline import timeline_rows

    rows = []
    for r in timeline_rows(result):
        if not r.event:
            continue
        to_go = (quantity(r.distance_to_contact, "+.2f", "m") if r.distance_to_contact is not None
                 else '<span class="note">no contact</span>')
        rows.append([esc(r.vehicle), esc(_EVENT_TEXT.get(r.event, r.event)), quantity(r.t, "+.3f", "s"),
                     quantity(r.distance, ".2f", "m"), to_go, units.speed(r.speed)])
    fig = with_units(timeline_figure, units.system, result)
    first = (result.get("first_contact") or {}).get("t")
    when = "t = 0 is first contact" if first is not None and abs(first) < 1e-9 else "t = 0 is the start of the run"
    return (f"<figure>{figure_svg(fig, 'timeline', title='time-distance diagram')}<figcaption>Each vehicle's CG "
            f"path measured from its position at first contact (negative before it) against time, and its speed; "
            f"{when}.</figcaption></figure>" +
            table(["vehicle", "event", "t", "CG path from the start", "still to go to the first-contact position",
                   "speed"], rows, cls="events") +
            note("The path still to go is measured along the CG path to the vehicle's position at its first "
                 "contact; it is negative after it."))
