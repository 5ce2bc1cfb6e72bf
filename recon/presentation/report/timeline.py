"""Section 4 of a report, first part: the timeline -- the time-distance diagram and its events."""

from __future__ import annotations

from recon.presentation.report.html import Units, esc, note, quantity, table
from recon.presentation.report.svg import figure_svg, with_units

__all__ = ["timeline_section", "couplings_table"]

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
    couplings = (" Below them, each coupling's articulation (the towing vehicle's heading minus the towed one's) "
                 "and its stop.") if result.get("hitches") else ""
    return (f"<figure>{figure_svg(fig, 'timeline', title='time-distance diagram')}<figcaption>Each vehicle's CG "
            f"path measured from its position at first contact (negative before it) against time, and its speed; "
            f"{when}.{couplings}</figcaption></figure>" + couplings_table(result) +
            table(["vehicle", "event", "t", "CG path from the start", "still to go to the first-contact position",
                   "speed"], rows, cls="events") +
            note("The path still to go is measured along the CG path to the vehicle's position at its first "
                 "contact; it is negative after it."))


def couplings_table(result: dict) -> str:
    """Every coupling of result.json's ``hitches``: who tows whom, the stop, the largest articulation
    and coupling force and when, and whether and when it broke ("" without couplings)."""
    hitches = result.get("hitches") or []
    if not hitches:
        return ""
    rows = []
    for h in hitches:
        broke = (f"at {quantity(h['t_break'], '.3f', 's')}" if h.get("broke") else "no") + (
            f" (releases above {quantity(h['release_force'] / 1e3, '.1f', 'kN', si=h['release_force'])})"
            if h.get("release_force") is not None else " (no release force)")
        rows.append([esc(h["towing"]), esc(h["towed"]), f"±{quantity(h['articulation_limit_deg'], 'g', 'deg')}",
                     f"{quantity(h['peak_articulation_deg'], '.1f', 'deg')} at {quantity(h['t_peak_articulation'], '.2f', 's')}",
                     f"{quantity(h['peak_force'] / 1e3, '.1f', 'kN', si=h['peak_force'])} at "
                     f"{quantity(h['t_peak_force'], '.3f', 's')}", broke])
    return (table(["towing", "towed", "articulation stop", "largest articulation", "largest coupling force",
                   "broke"], rows, cls="couplings", caption="The couplings") +
            note("The coupling force is the towing vehicle's pull on the towed one at the pin (result.json: "
                 "hitches, per output sample in the towing vehicle's axes, x forward); its largest is over every "
                 "step of the run."))
