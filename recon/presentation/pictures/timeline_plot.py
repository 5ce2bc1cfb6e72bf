"""The time-distance diagram of a run (``DIR/timeline.png``) and of an avoidance answer.

Top: each vehicle's CG path measured from its position at first contact (negative before it),
against time, so every vehicle that takes part in the first contact passes through (0, 0).
Below it: the speeds, with an event data recorder's pre-crash speeds where the scene's evidence has one.
Events (:mod:`recon.result.timeline`) are marked on both. A run with
couplings (result.json's ``hitches``) has a third panel: each coupling's articulation, its stop
and, where it broke, when.
"""

from __future__ import annotations

import math

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from recon.presentation.pictures.draw import PRE_IMPACT_MARKERS, vehicle_color
from recon.result.timeline import EVENTS, TimelineRow, timeline_rows
from recon.units import OUTPUT_UNITS

__all__ = ["timeline_figure", "avoid_figure", "draw_timeline", "draw_articulation", "place_labels", "recorder_samples",
           "EVENT_MARKERS",
           "EVENT_LABELS"]

#: marker of each event
EVENT_MARKERS = {"start": "o", "reaction": PRE_IMPACT_MARKERS["reaction"], "braking": PRE_IMPACT_MARKERS["braking"],
                 "first_contact": "X", "separation": "D", "engaged": "h", "rest": "s"}
EVENT_LABELS = {"start": "start", "reaction": "reaction point", "braking": "braking begins",
                "first_contact": "first contact", "separation": "separation", "engaged": "welded (engaged)",
                "rest": "rest"}


def _relative(rows: list[TimelineRow]) -> tuple[list[float], str]:
    """Path from the first-contact position (or, without a contact, from the position at t = 0)."""
    if rows and rows[0].distance_to_contact is not None:
        return [-r.distance_to_contact for r in rows], ""  # type: ignore[operator]
    at_zero = min(rows, key=lambda r: abs(r.t)).distance if rows else 0.0
    return [r.distance - at_zero for r in rows], " (no contact: from t = 0)"


def draw_timeline(ax_distance: Axes, ax_speed: Axes, result: dict, *, units: str = "si",
                  vehicles: list[str] | None = None, label_events: bool = True) -> dict:
    """Draw every vehicle's time-distance and time-speed curves with its events; returns
    ``{vehicle: (distance line, speed line)}``.

    The events' labels (time and path above, speed below) are placed once the axes' limits are
    final, each at the first of its candidate spots (:func:`place_labels`) that lies inside its
    axes and overlaps no label placed before: two vehicles with the same speed at first contact
    get one label above the other, not one on top of the other.
    """
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    by_vehicle: dict[str, list[TimelineRow]] = {}
    for r in timeline_rows(result):
        by_vehicle.setdefault(r.vehicle, []).append(r)
    out = {}
    labels: dict = {ax_distance: [], ax_speed: []}
    for vid in vehicles or sorted(by_vehicle):
        rows = by_vehicle[vid]
        color = vehicle_color(result, vid)
        ts = [r.t for r in rows]
        rel, note = _relative(rows)
        (line_d,) = ax_distance.plot(ts, rel, color=color, lw=1.4, label=f"{vid}{note}")
        (line_v,) = ax_speed.plot(ts, [r.speed / per for r in rows], color=color, lw=1.4, label=vid)
        for r, y in zip(rows, rel):
            if not r.event:
                continue
            marker = EVENT_MARKERS[r.event]
            for ax, value in ((ax_distance, y), (ax_speed, r.speed / per)):
                ax.plot([r.t], [value], marker=marker, ms=6, mfc="white" if r.event == "start" else color,
                        mec=color, ls="none", zorder=3)
            if label_events and r.event in ("reaction", "braking", "rest"):
                # the run's last instant (rest): its label to the left, inside the axes
                first = [(-7, -11, "right"), (-7, 3, "right")] if r.event == "rest" else [(7, 3, "left"), (7, -11, "left")]
                labels[ax_distance].append((f"{r.t:+.2f} s, {y:+.1f} m", (r.t, y), color,
                                            first + [(-ox, oy, "left" if ha == "right" else "right")
                                                     for ox, oy, ha in first]))
            if label_events and r.event in ("reaction", "braking", "first_contact"):
                # the separation marker sits just right of the first contact: its label goes left,
                # unless the run starts there (the axis' tick labels are left of it), then above
                left = r.event == "first_contact" and r.t - ts[0] > 0.1 * (ts[-1] - ts[0])
                above = r.event == "first_contact" and not left
                dx, ha = (-7, "right") if left else ((4, "left") if above else (7, "left"))
                dy = 9 if above else 3
                # another label there (two vehicles at one speed): beside it above the curve, else stacked
                beside = [(dx + 48 * k, dy, ha) for k in range(1, 3)] if above else []
                spots = [(dx, dy, ha)] + beside + [(dx, dy + 10 * k, ha) for k in range(1, 4)] + \
                    [(dx, -dy - 10 - 10 * k, ha) for k in range(3)]
                labels[ax_speed].append((f"{r.speed / per:.1f} {unit}", (r.t, r.speed / per), color, spots))
        out[vid] = (line_d, line_v)
    samples = recorder_samples(result)
    for vid, (times, speeds) in samples.items():
        if vehicles and vid not in vehicles:
            continue
        ax_speed.plot(times, [v / per for v in speeds], "+", ms=8, color=vehicle_color(result, vid), mew=1.6,
                      zorder=4)
    if samples:  # a legend entry on the upper panel, whose legend is the figure's
        ax_distance.plot([], [], "+", ms=8, color="0.3", mew=1.6,
                         label="EDR speed, at its fitted times")
    for ax in (ax_distance, ax_speed):
        ax.axvline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
        ax.grid(True, lw=0.3, color="0.85")
        ax.tick_params(labelsize=8)
    ax_distance.axhline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax_distance.set_ylabel("CG path from the first-contact position [m]", fontsize=8)
    ax_speed.set_ylabel(f"speed [{unit}]", fontsize=8)
    ax_speed.set_xlabel("t [s] (0 = first contact)" if _has_contact(result) else "t [s]", fontsize=8)
    top = max((max(line.get_ydata(), default=0.0) for _, line in out.values()), default=0.0)
    ax_speed.set_ylim(0.0, 1.15 * top if top > 0 else 1.0)  # room above the highest speed for its label
    for ax, items in labels.items():
        place_labels(ax, items)
    return out


def recorder_samples(result: dict) -> dict:
    """``{vehicle: (run times, recorded speeds [m/s])}`` of the pre-crash speeds of the scene's event
    data recorders, at the run times their comparison fits (:func:`recon.analysis.residuals.recorder_comparison`:
    nominal time, the recorder's time zero and the asynchronous offset)."""
    from recon.analysis.residuals import recorder_comparison
    from recon.presentation.pictures.edr_plot import recorder_entries

    out = {}
    for e in recorder_entries(result):
        drawn = recorder_comparison(result, e)["precrash"]
        if drawn is not None:
            out[e.vehicle] = (drawn["run_time"], drawn["recorded_speed"])
    return out


def place_labels(ax: Axes, items: list) -> list:
    """Annotate ``ax`` with ``items`` ``(text, (x, y), colour, [(dx, dy, ha), ...])`` (offsets in
    points, nearest first): each at the first offset whose box lies inside the axes and overlaps
    no label placed before (measured in display coordinates by the figure's renderer); at the
    first offset when none is free. Call it once the axes' limits are final. Returns the texts."""
    get = getattr(ax.figure.canvas, "get_renderer", None)
    renderer = get() if get is not None else None
    frame = ax.get_window_extent(renderer) if renderer is not None else None
    placed, texts = [], []
    for text, xy, color, spots in items:
        for dx, dy, ha in spots:
            t = ax.annotate(text, xy, textcoords="offset points", xytext=(dx, dy), ha=ha, fontsize=7, color=color)
            if renderer is None:
                break
            box = t.get_window_extent(renderer)
            inside = frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
            if inside and not any(box.overlaps(b) for b in placed):
                break
            t.remove()
        else:  # no free spot: the first one
            dx, dy, ha = spots[0]
            t = ax.annotate(text, xy, textcoords="offset points", xytext=(dx, dy), ha=ha, fontsize=7, color=color)
        if renderer is not None:
            placed.append(t.get_window_extent(renderer))
        texts.append(t)
    return texts


def _has_contact(result: dict) -> bool:
    first = result.get("first_contact")
    return bool(first) and abs(float(first["t"])) < 1e-9


def event_legend(ax: Axes, events: set[str]) -> None:
    """A legend of the event markers in use and the vehicles' lines."""
    handles, labels = ax.get_legend_handles_labels()
    for e in EVENTS:
        if e in events:
            handles.append(Line2D([], [], marker=EVENT_MARKERS[e], color="0.3", mfc="white" if e == "start" else "0.3",
                                  ls="none", ms=6))
            labels.append(EVENT_LABELS[e])
    ax.legend(handles, labels, fontsize=7, loc="best", framealpha=0.9)


def draw_articulation(ax: Axes, result: dict) -> dict:
    """Each coupling's articulation [deg] against time (the towing vehicle's heading minus the
    towed one's, positive: the tower turned left of what it tows), in the towing vehicle's colour
    and the towed one's dashes; its stop as a faint band edge at +-articulation_limit_deg (when the
    articulation comes near it) and its break as a cross. Returns ``{towed id: Line2D}``."""
    out = {}
    peak = 0.0
    for h in result.get("hitches") or []:
        if not h.get("samples"):
            continue
        ts = [r[0] for r in h["samples"]]
        angles = [r[1] for r in h["samples"]]
        color = vehicle_color(result, h["towing"])
        (line,) = ax.plot(ts, angles, color=color, lw=1.4, label=f"{h['towing']} - {h['towed']}")
        line.set_dashes((6, 2)) if h["towed"] != h["towing"] and len(result["hitches"]) > 1 else None
        out[h["towed"]] = line
        peak = max(peak, max(abs(a) for a in angles))
        limit = h.get("articulation_limit_deg")
        if limit is not None and peak >= 0.5 * limit:
            for sign in (1.0, -1.0):
                ax.axhline(sign * limit, color=color, lw=0.8, ls=":", zorder=0)
            ax.annotate(f"stop +-{limit:g} deg", (ts[0], limit if max(angles) > 0 else -limit), fontsize=7,
                        color=color, textcoords="offset points", xytext=(2, 3 if max(angles) > 0 else -10))
        if h.get("broke") and h.get("t_break") is not None:
            k = min(range(len(ts)), key=lambda i: abs(ts[i] - h["t_break"]))
            ax.plot([h["t_break"]], [angles[k]], marker="x", color=color, ms=8, mew=1.6, ls="none")
            ax.annotate(f"broke at {h['t_break']:.3f} s", (h["t_break"], angles[k]), fontsize=7, color=color,
                        textcoords="offset points", xytext=(5, 4))
    ax.axhline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax.axvline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax.grid(True, lw=0.3, color="0.85")
    ax.tick_params(labelsize=8)
    ax.set_ylabel("articulation [deg]", fontsize=8)
    if out:
        ax.legend(fontsize=7, loc="best", framealpha=0.9)
    return out


def timeline_figure(result: dict, *, units: str = "si", size: tuple = (8.0, 6.5), dpi: int = 150) -> Figure:
    """The time-distance diagram (top) and the speeds (below) of every vehicle, events marked; with
    couplings, their articulation at the bottom (:func:`draw_articulation`)."""
    from recon.presentation.pictures.figures import fixed_margins

    from matplotlib.backends.backend_agg import FigureCanvasAgg

    hitches = bool(result.get("hitches"))
    if hitches:
        size = (size[0], size[1] + 2.0)
    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)  # the labels are placed by measuring them
    fixed_margins(fig, left=0.75, right=0.15, bottom=0.5, top=0.4, hspace=0.06)
    if hitches:
        ax_distance, ax_speed, ax_articulation = fig.subplots(3, 1, sharex=True, height_ratios=(3, 2, 2))
        draw_articulation(ax_articulation, result)
        ax_speed.set_xlabel("")
    else:
        ax_distance, ax_speed = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    draw_timeline(ax_distance, ax_speed, result, units=units)
    if hitches:
        ax_articulation.set_xlabel(ax_speed.get_xlabel(), fontsize=8)
        ax_speed.set_xlabel("")
    event_legend(ax_distance, {r.event for r in timeline_rows(result) if r.event})
    name = result.get("scene", {}).get("name", "")
    t0 = min(v["trajectory"][0][0] for v in result["vehicles"].values())
    start = f"; the run starts at t = {t0:.2f} s" if t0 < 0.0 and math.isfinite(t0) else ""
    fig.suptitle(f"{name}: time-distance diagram{start}", fontsize=10)
    return fig


def avoid_figure(answer: dict, *, units: str = "si", size: tuple = (8.0, 6.0), dpi: int = 150) -> Figure:
    """``recon avoid``'s picture: the actual drive and the one at the other speed, from the same
    reaction point, against the first-contact position (path from the reaction point)."""
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    fig = Figure(figsize=size, dpi=dpi, layout="constrained")
    ax_d, ax_v = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    contact = answer["first_contact"]["distance"]
    actual, other = answer["actual"], answer["at_speed"]
    drives = (("actual", "#0072B2", "-", f"actual ({actual['speed'] / per:.1f} {unit} at the reaction point)"),
              ("at_speed", "#D55E00", "--", f"at {other['speed'] / per:.1f} {unit}"))
    for key, color, ls, label in drives:
        rows = answer["samples"][key]
        if key == "actual":  # the actual vehicle collided: its drive ends at first contact
            rows = [r for r in rows if r[0] <= 1e-9]
        ts = [r[0] for r in rows]
        ax_d.plot(ts, [r[1] for r in rows], color=color, ls=ls, lw=1.4, label=label)
        ax_v.plot(ts, [r[2] / per for r in rows], color=color, ls=ls, lw=1.4)
    ax_d.axhline(contact, color="0.3", lw=0.9, ls=":", label=f"first-contact position ({contact:.2f} m)")
    for key, color in (("actual", "#0072B2"), ("at_speed", "#D55E00")):
        summary = answer[key]
        if summary["reaches_contact"]:
            ax_d.plot([summary["t_contact"]], [contact], marker="X", color=color, ms=8, ls="none")
            ax_v.plot([summary["t_contact"]], [summary["speed_at_contact"] / per], marker="X", color=color, ms=8,
                      ls="none")
        elif summary["stopped"]:
            ax_d.plot([summary["t_stop"]], [summary["stop_distance"]], marker="s", color=color, ms=7, ls="none")
            ax_d.annotate(f"stops {summary['margin']:.2f} m short", (summary["t_stop"], summary["stop_distance"]),
                          textcoords="offset points", xytext=(-6, -14), ha="right", fontsize=8, color=color)
    for t, name in ((answer["reaction_point"]["t"], "reaction point"), (answer.get("t_braking"), "braking begins")):
        if t is not None:
            for ax in (ax_d, ax_v):
                ax.axvline(t, color="0.75", lw=0.8, zorder=0)
            ax_d.annotate(name, (t, 0.0), textcoords="offset points", xytext=(3, 3), fontsize=7, color="0.35")
    for ax in (ax_d, ax_v):
        ax.grid(True, lw=0.3, color="0.85")
        ax.tick_params(labelsize=8)
    ax_d.set_ylabel("CG path from the reaction point [m]", fontsize=8)
    ax_v.set_ylabel(f"speed [{unit}]", fontsize=8)
    ax_v.set_xlabel("t [s] (0 = the actual first contact)", fontsize=8)
    ax_v.set_ylim(bottom=0.0)
    ax_d.legend(fontsize=7, loc="best")
    verdict = "would have stopped short" if answer["avoided"] else "would still have reached the first-contact position"
    fig.suptitle(f"{answer['scene']['name']}: {answer['vehicle']} at {other['speed'] / per:.1f} {unit} {verdict}",
                 fontsize=10)
    return fig
