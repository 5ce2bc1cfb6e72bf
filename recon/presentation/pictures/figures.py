"""The pictures recon writes, built headless (``matplotlib.figure.Figure``, never pyplot).

* :func:`trajectories_figure` -- the plan of the run (the paper's Figs. 5 and 6).
* :func:`impact_figure` -- small multiples of an impact (the paper's Fig. 7).
* :func:`compare_figure` -- two runs overlaid (Figs. 5 against 6).
* :func:`save_animation` -- a GIF of the whole run.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from recon.presentation.pictures.data import outline_at, scene_evidence, snapshot_times, speed_text, vehicle_ids, world_outline
from recon.presentation.pictures.draw import (
    PRE_IMPACT_MARKERS,
    PRE_IMPACT_NAMES,
    at_rest,
    draw_axles,
    draw_couplings,
    draw_evidence,
    draw_impact_arrows,
    draw_impact_frame,
    draw_north_arrow,
    draw_obstacles,
    draw_outline,
    draw_pre_impact_marks,
    draw_scale_bar,
    draw_time_labels,
    draw_trajectories,
    draw_welds,
    draw_zones,
    evidence_extent,
    frame_axes,
    vehicle_color,
)

__all__ = ["trajectories_figure", "impact_figure", "compare_figure", "save_animation", "plan_extent",
           "frame_durations_ms", "legend_that_fits", "impact_key"]


def plan_extent(result: dict, *, every: float | None = None) -> np.ndarray:
    """Points that the plan must show: every trajectory and final outline, obstacles, and with
    ``every`` the tip of the velocity arrow of a vehicle still moving at the end."""
    pts = []
    for v in result["vehicles"].values():
        tr = np.asarray(v["trajectory"], dtype=float)
        pts.append(tr[:, 1:3])
        f = v["final"]
        pts.append(world_outline(v["outline_final"], f["x"], f["y"], f["heading_deg"]))
        speed = math.hypot(f["vx"], f["vy"])
        if every is not None and not at_rest(f) and speed > 0.0:
            reach = speed * every + float(np.max(np.hypot(*np.asarray(v["outline_final"], dtype=float).T))) + 0.5
            pts.append(np.array([[f["x"] + f["vx"] / speed * reach, f["y"] + f["vy"] / speed * reach]]))
        first = tr[0]
        pts.append(world_outline(v["outline_history"][0][1] if v.get("outline_history") else v["outline_final"],
                                 first[1], first[2], first[3]))
    for o in result.get("obstacles", {}).values():
        o_pts = np.asarray(o["outline"])
        centre = np.mean(np.vstack(pts), axis=0)
        # a long wall: show only the part near the vehicles
        near = o_pts[np.linalg.norm(o_pts - centre, axis=1) < 60.0]
        if len(near):
            pts.append(near)
    return np.vstack(pts)


def _title(result: dict, extra: str = "") -> str:
    scene = result.get("scene", {})
    s = result.get("settings", {})
    return f"{scene.get('name', '')}: {s.get('impact_model', '')} impact, dt {s.get('dt_impact', 0) * 1e3:g} ms{extra}"


def fixed_margins(fig: Figure, left: float, right: float, bottom: float, top: float, **grid: float) -> None:
    """Fixed margins in inches (no layout engine: a constrained layout measures every text of the
    figure again at each draw, which cost more than the drawing itself)."""
    w, h = fig.get_size_inches()
    fig.subplots_adjust(left=left / w, right=1.0 - right / w, bottom=bottom / h, top=1.0 - top / h, **grid)


def _delta_v_tips(result: dict, seconds: float) -> np.ndarray:
    """The tips of the delta-V arrows (:func:`recon.presentation.pictures.draw.draw_impact_arrows`), for the frame."""
    from recon.presentation.pictures.data import state_at

    pts = []
    for impact in result.get("impacts", []):
        for vid in impact["pair"]:
            if vid in result["vehicles"]:
                row = state_at(result, vid, impact["t_start"])
                pre, post = impact["pre"][vid], impact["post"][vid]
                pts.append((row[1] + (post["vx"] - pre["vx"]) * seconds, row[2] + (post["vy"] - pre["vy"]) * seconds))
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def _text_boxes(ax, furniture: list) -> list:  # type: ignore[no-untyped-def]
    """The data-space boxes of the texts already in the axes (the zones' and obstacles' names, the
    velocity arrows' speeds) and of ``furniture`` (the scale bar, the +y arrow), measured by the
    renderer, for labels placed after them to avoid."""
    renderer = ax.figure.canvas.get_renderer()
    inverse = ax.transData.inverted()
    boxes = []
    for t in list(ax.texts) + list(furniture):
        (x0, y0), (x1, y1) = inverse.transform(t.get_window_extent(renderer).get_points())
        boxes.append((min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)))
    return boxes


def legend_that_fits(fig: Figure, ax, handles: list, labels: list, *, max_cols: int = 4, margin: float = 0.1,
                     **kw):  # type: ignore[no-untyped-def]
    """A legend of ``ax`` in as many columns (up to ``max_cols``) as fit the figure's width less
    ``margin`` inches a side; a label still too wide in one column is wrapped. Placed with ``kw``
    (``loc``, ``bbox_to_anchor``...); the figure needs a canvas with a renderer (Agg)."""
    import textwrap

    renderer = fig.canvas.get_renderer()
    room = fig.bbox.width - 2.0 * margin * fig.dpi
    legend = None
    for ncols in range(max(1, min(max_cols, len(handles))), 0, -1):
        legend = ax.legend(handles, labels, ncols=ncols, **kw)
        if legend.get_window_extent(renderer).width <= room:
            return legend
    width = max(len(t) for t in labels) if labels else 1
    while legend is not None and legend.get_window_extent(renderer).width > room and width > 20:
        width = int(width * 0.8)
        legend = ax.legend(handles, [textwrap.fill(t, width) for t in labels], ncols=1, **kw)
    return legend


def trajectories_figure(result: dict, *, every: float = 0.5, size: tuple = (8.0, 6.5), dpi: int = 150,
                        units: str = "si") -> Figure:
    """The plan view to scale: CG paths, outlines every ``every`` s labelled with their time, first
    contact (dashed), rest (filled) or still moving (open, with a solid arrow of the velocity), the
    ΔV of each vehicle at each impact (a hollow arrow labelled ΔV with its PDOF), every impact's
    start when there are several, obstacles (at a visible minimum size) and zones; the scene's
    measured positions (``[[evidence]]``: rest with its heading, points passed, impact points, each
    in a dashed circle of what meets it) beside what the run computed, and the pre-impact phase's
    reaction point and braking on the paths. Speeds are written in ``units`` (a key of
    :data:`recon.units.OUTPUT_UNITS`). The legend, below the plan, fits the figure's width."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.lines import Line2D

    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)  # labels are measured by its renderer
    ax = fig.add_subplot()
    draw_zones(ax, result.get("road", {}).get("zones", []))
    artists = draw_trajectories(ax, result, every=every, units=units)
    pre_marks = draw_pre_impact_marks(ax, result)
    evidence, problem = scene_evidence(result)
    drawn_evidence = draw_evidence(ax, result, evidence)
    welds = draw_welds(ax, result)
    arrow_seconds = 0.25
    title = f"outlines every {every:g} s, labelled with their time; dashed: first contact; filled: at rest"
    if any(a["moving"] for a in artists.values()):
        title += f"\nopen, with a solid arrow: still moving at the end (arrow: {every:g} s of travel)"
    if result.get("impacts"):
        title += f"\nhollow arrows: each vehicle's ΔV at each impact ({arrow_seconds:g} s of travel), with its PDOF"
    if drawn_evidence["artists"]:
        title += "\nwhite markers in dashed circles: measured at the scene ([[evidence]]), with what meets it"
    if result.get("impacts") and any(e.kind in ("delta_v", "pdof_deg") for e in evidence):
        title += "\na ΔV label's second line: the ΔV and PDOF measured ([[evidence]]), ± what meets them"
    if problem:
        import textwrap

        title += "\n" + textwrap.fill(f"evidence not drawn: {problem}", 110)
    if result.get("hitches"):
        broke = any(h.get("broke") for h in result["hitches"])
        title += ("\ndots: the couplings (the pin) at each outline, filled while they hold" +
                  (", open once broken" if broke else "") +
                  "; across a vehicle at its start and end: its axles and wheels (thick: dual tires)")
    handles, labels = ax.get_legend_handles_labels()
    for handle, label in drawn_evidence["legend"] + welds:
        handles.append(handle)
        labels.append(label)
    for event in PRE_IMPACT_MARKERS:
        if any(e == event for _, e in pre_marks):
            handles.append(Line2D([], [], marker=PRE_IMPACT_MARKERS[event], ms=7, mfc="0.5", mec="k", mew=0.6,
                                  ls="none"))
            labels.append(PRE_IMPACT_NAMES[event])
    # fixed margins (no layout engine, which measured every text again at each draw): the legend,
    # measured once, below the plan, centred on the figure; the axes' place is final before
    # anything is placed in them
    legend = legend_that_fits(fig, ax, handles, labels, loc="lower center", fontsize=8, title=title, title_fontsize=7,
                              framealpha=0.9, bbox_to_anchor=(0.5, 0.04 / size[1]), bbox_transform=fig.transFigure)
    below = legend.get_window_extent(fig.canvas.get_renderer()).height / dpi
    fixed_margins(fig, left=0.75, right=0.15, bottom=0.5 + below + 0.12, top=0.35)
    frame_axes(ax, np.vstack((plan_extent(result, every=every), _delta_v_tips(result, arrow_seconds),
                              evidence_extent(result, evidence))))
    x0, x1 = ax.get_xlim()
    draw_obstacles(ax, result, span=x1 - x0)
    ax.set_title(_title(result), fontsize=10, y=1.0)  # a fixed y: no search for tick labels above the axes
    bar, _ = draw_scale_bar(ax)
    north = draw_north_arrow(ax)
    taken = _text_boxes(ax, [bar, north])
    draw_impact_arrows(ax, result, seconds=arrow_seconds, taken=taken, units=units, evidence=evidence)
    draw_time_labels(ax, result, artists, taken=taken)
    return fig


def _impact_panels(fig_or_sub, result: dict, index: int, panels: int, cols: int) -> list:  # type: ignore[no-untyped-def]
    """Small multiples of one impact in a figure or subfigure; returns the axes."""
    impact = result["impacts"][index]
    frames = impact.get("frames") or []
    if not frames:
        ax = fig_or_sub.add_subplot()
        ax.text(0.5, 0.5, "no impact frames in this result", ha="center", va="center")
        ax.set_axis_off()
        return [ax]
    picks = sorted(set(np.linspace(0, len(frames) - 1, min(panels, len(frames))).round().astype(int).tolist()))
    cols = min(cols, len(picks))
    rows = math.ceil(len(picks) / cols)
    # one common view: the contact region over the whole impact
    pts = np.vstack([np.asarray(o) for f in frames for o in f["outlines"].values()])
    contact = np.asarray([p[1:] for p in impact["impact_point_path"]]) if impact["impact_point_path"] else pts
    centre = contact.mean(axis=0)
    half = max(3.0, 1.3 * float(np.max(np.abs(contact - centre))) + 2.0)
    axes = []
    for n, k in enumerate(picks):  # one view for every panel: shared axes, tick labels outside only
        ax = fig_or_sub.add_subplot(rows, cols, n + 1, sharex=axes[0] if axes else None,
                                    sharey=axes[0] if axes else None)
        draw_impact_frame(ax, result, impact, frames[k])
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"t = {(frames[k]['t'] - impact['t_start']) * 1e3:.0f} ms", fontsize=9, y=1.0)
        ax.tick_params(labelsize=7, labelbottom=n + cols >= len(picks), labelleft=n % cols == 0)
        ax.grid(True, lw=0.3, color="0.85")
        axes.append(ax)
    for axis in (axes[0].xaxis, axes[0].yaxis):  # shared by every panel; each tick is an artist per panel
        axis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
    axes[0].set_ylabel("y [m]")
    axes[-1].set_xlabel("x [m]")
    return axes


def impact_key(result: dict, impacts: list) -> tuple[list, list]:
    """The colour key of the impact figure: ``(handles, labels)``. Per vehicle (in id order) its
    outline as deformed (solid, lightly filled), its crushed region (hatched) and its undeformed
    outline (dashed), in its colour; then the interface, the impact point with its normal and
    the point's path. With one impact ``impacts = [(impact, units)]`` the labels give each
    vehicle's ΔV (in ``units``) and its largest crushed area."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from recon.presentation.pictures.draw import CRUSH_HATCH, UNDEFORMED_STYLE, _rgb

    vehicles = sorted({vid for impact, _ in impacts for vid in impact["pair"] if vid in result["vehicles"]})
    handles, labels = [], []
    one = impacts[0] if len(impacts) == 1 else None
    for vid in vehicles:
        color = vehicle_color(result, vid)
        deformed, crushed = f"{vid}: as deformed then", f"{vid}: crushed (hatched)"
        if one is not None:
            impact, units = one
            if vid in impact.get("delta_v", {}):
                deformed += f" (ΔV {speed_text(impact['delta_v'][vid], units)})"
            area = (impact.get("crushed_area_max") or impact.get("crushed_area") or {}).get(vid)
            if area is not None:
                crushed += f", at most {area:.2f} m²"
        handles += [Patch(facecolor=(*_rgb(color), 0.12), edgecolor=color, lw=1.3),
                    Patch(facecolor="none", edgecolor=color, lw=0.0, hatch=CRUSH_HATCH),
                    Line2D([], [], color=color, lw=0.7, ls=UNDEFORMED_STYLE)]
        labels += [deformed, crushed, f"{vid}: undeformed outline (dashed)"]
    if any(vid not in result["vehicles"] for impact, _ in impacts for vid in impact["pair"]):
        handles.append(Patch(facecolor="0.6", edgecolor="0.2", lw=0.8))
        labels.append("obstacle")
    first = impacts[0][0]["pair"] if len(impacts) == 1 else None
    normal = f"({first[0]} into {first[1]})" if first else "(the first of the pair into the second)"
    handles += [Line2D([], [], color="k", lw=1.0), Line2D([], [], color="k", marker="o", ms=4, lw=1.0),
                Line2D([], [], color="0.3", lw=0.8, ls=":")]
    labels += ["interface", f"impact point and normal {normal}", "path of the impact point"]
    return handles, labels


def impact_figure(result: dict, impact_index: int | None = None, *, panels: int = 6, size: tuple | None = None,
                  dpi: int = 150, units: str = "si") -> Figure:
    """Small multiples of an impact: the deforming outlines at instants during it (Fig. 7).

    ``impact_index`` None draws every impact of the run, a row of three instants each (its
    start, middle and end; one impact: two rows of three); an index draws that impact alone.
    Times are from each impact's start. Each vehicle is drawn as deformed at that instant (solid,
    lightly filled), with its undeformed outline at the same pose dashed and its crushed region
    hatched in its colour (:func:`recon.presentation.pictures.draw.draw_impact_frame`): the deformed outlines
    meet at the interface, so the cars do not seem to pass through each other. A colour key below
    the panels says which is whose (:func:`impact_key`; with one impact, each vehicle's ΔV in
    ``units`` and its largest crushed area).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    impacts = result.get("impacts") or []
    chosen = list(range(len(impacts))) if impact_index is None else [impact_index]
    if len(chosen) <= 1:
        k = chosen[0] if chosen else 0
        fig = Figure(figsize=size or (10.0, 6.5), dpi=dpi)
        if not impacts:
            fig.add_subplot().text(0.5, 0.5, "no impact in this result", ha="center", va="center")
            return fig
        FigureCanvasAgg(fig)
        handles, labels = impact_key(result, [(impacts[k], units)])
        legend = fig.legend(handles, labels, loc="lower center", ncols=3, fontsize=7.5, frameon=False,
                            bbox_to_anchor=(0.5, 0.02), bbox_transform=fig.transFigure)
        below = legend.get_window_extent(fig.canvas.get_renderer()).height / dpi
        fixed_margins(fig, left=0.6, right=0.15, bottom=0.45 + below + 0.05, top=0.55, wspace=0.06, hspace=0.16)
        _impact_panels(fig, result, k, panels, 3)
        a, b = impacts[k]["pair"]
        fig.suptitle(f"impact {a}-{b} ({impacts[k]['model']}), t = {impacts[k]['t_start']:.3f} s: {a} into {b}",
                     fontsize=10)
        return fig
    fig = Figure(figsize=size or (9.0, 3.1 * len(chosen) + 1.0), dpi=dpi, layout="constrained")
    subs = fig.subfigures(len(chosen), 1)
    for sub, k in zip(np.atleast_1d(subs), chosen):
        _impact_panels(sub, result, k, 3, 3)
        i = impacts[k]
        a, b = i["pair"]
        sub.suptitle(f"impact {k + 1}: {a}-{b} ({i['model']}), t = {i['t_start']:.3f}-{i['t_end']:.3f} s, "
                     f"{a} into {b}", fontsize=9, fontweight="bold")
    handles, labels = impact_key(result, [(impacts[k], units) for k in chosen])
    fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize=7.5, frameon=False)
    fig.suptitle("every impact of the run", fontsize=9)
    return fig


def compare_figure(first: dict, second: dict, *, every: float = 0.5, labels: tuple = ("A", "B"),
                   size: tuple = (8.0, 6.0), dpi: int = 150) -> Figure:
    """Two runs of the same scene overlaid: solid ``labels[0]``, dashed ``labels[1]``."""
    fig = Figure(figsize=size, dpi=dpi, layout="constrained")
    ax = fig.add_subplot()
    draw_obstacles(ax, first)
    for result, ls, label in ((first, "-", labels[0]), (second, "--", labels[1])):
        for vid in vehicle_ids(result):
            color = vehicle_color(result, vid)
            tr = np.asarray(result["vehicles"][vid]["trajectory"], dtype=float)
            ax.plot(tr[:, 1], tr[:, 2], color=color, ls=ls, lw=1.2, label=f"{vid} {label}")
            for t in snapshot_times(result, every):
                if t <= result["vehicles"][vid]["final"]["t"] + 1e-9:
                    draw_outline(ax, outline_at(result, vid, t), color=color, lw=0.7, ls=ls)
            f = result["vehicles"][vid]["final"]
            draw_axles(ax, result["vehicles"][vid], [f["t"], f["x"], f["y"], f["heading_deg"]], color=color)
        draw_couplings(ax, result, snapshot_times(result, every))  # a combination's pins, as in the plan
    frame_axes(ax, np.vstack((plan_extent(first), plan_extent(second))))
    fig.canvas.draw()
    draw_scale_bar(ax)
    draw_north_arrow(ax)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"{labels[0]} (solid) against {labels[1]} (dashed), outlines every {every:g} s", fontsize=10)
    return fig


#: a GIF frame lasts at least this long [s]: browsers show a shorter frame (10 ms and less) for
#: 100 ms, which would slow the animation; frames are dropped instead
MIN_FRAME_SECONDS = 0.02
#: the final frame is shown this long [s] before the animation loops
FINAL_HOLD_SECONDS = 1.0


def frame_durations_ms(times: list[float], speed: float = 1.0, *, hold: float = FINAL_HOLD_SECONDS) -> list[int]:
    """The display time of each frame of ``times`` [s of the run] at ``speed`` (1 = real time, 2
    twice as fast), in ms and whole hundredths of a second (what GIF stores): frame ``i`` lasts
    until frame ``i + 1`` is due, each due time rounded to 10 ms (the rounding does not add up:
    the whole plays in the run's time over ``speed``); the final frame lasts ``hold`` seconds
    (or a frame's time, when that is longer)."""
    due = [round((t - times[0]) / speed * 100.0) * 10 for t in times]
    out = [max(10, b - a) for a, b in zip(due, due[1:])]
    step = out[-1] if out else 0
    out.append(max(int(round(hold * 1000.0)), step))
    return out


def save_animation(result: dict, path: str | Path, *, every: float = 0.05, fps: float | None = None,
                   speed: float = 1.0, dpi: int = 100, size: tuple = (10.0, 6.25)) -> int:
    """A GIF of the whole run, one frame every ``every`` seconds of the run, 1000 px wide; returns
    the number of frames.

    It plays at real time times ``speed`` (2: twice as fast, 0.25: four times slower), each frame
    for ``every / speed`` seconds (:func:`frame_durations_ms`); a frame would last less than
    :data:`MIN_FRAME_SECONDS`, then frames are left out (the last always kept) so that each lasts
    at least that and the whole still plays at that speed. The final frame is held for
    :data:`FINAL_HOLD_SECONDS` before the animation loops. ``fps`` (frames per second) instead
    plays every frame at that rate, whatever the run's time.

    The plan (zones, obstacles at a visible minimum size, the scale bar, the whole CG paths
    faintly, the scene's measured positions) is drawn once; each frame redraws only the vehicles,
    their paths so far and the clock over a copy of it, and the frames share one palette.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Polygon as PolygonPatch
    from PIL import Image

    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError(f"speed must be a positive factor, got {speed}")
    fig = Figure(figsize=size, dpi=dpi, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_zones(ax, result.get("road", {}).get("zones", []))
    evidence, _ = scene_evidence(result)
    frame_axes(ax, np.vstack((plan_extent(result), evidence_extent(result, evidence))))
    x0, x1 = ax.get_xlim()
    draw_obstacles(ax, result, span=x1 - x0)
    measured = draw_evidence(ax, result, evidence)["legend"]
    times = snapshot_times(result, every)
    if fps is None:
        stride = max(1, math.ceil(MIN_FRAME_SECONDS * speed / every - 1e-9))
        if stride > 1:
            times = times[::stride] if (len(times) - 1) % stride == 0 else times[::stride] + [times[-1]]
        durations = frame_durations_ms(times, speed)
    else:
        durations = [max(10, int(round(1000.0 / fps / 10.0)) * 10)] * len(times)
    patches, paths = {}, {}
    for vid in vehicle_ids(result):
        color = vehicle_color(result, vid)
        tr = np.asarray(result["vehicles"][vid]["trajectory"], dtype=float)
        ax.plot(tr[:, 1], tr[:, 2], color=color, lw=0.8, alpha=0.25)
        patches[vid] = ax.add_patch(PolygonPatch(outline_at(result, vid, times[0]), closed=True, edgecolor=color,
                                                 facecolor=(*_rgb(color), 0.3), lw=1.2, animated=True))
        (paths[vid],) = ax.plot([], [], color=color, lw=1.4, label=vid, animated=True)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=11, animated=True)
    ax.legend(list(paths.values()) + [h for h, _ in measured], list(paths) + [t for _, t in measured], fontsize=8,
              loc="lower right")
    pace = "real time" if speed == 1.0 else f"{speed:g}× real time"
    ax.set_title(_title(result, f"; {pace}" if fps is None else ""), fontsize=10)
    canvas.draw()
    draw_scale_bar(ax)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    frames = []
    for t in times:
        canvas.restore_region(background)
        for vid in patches:
            v = result["vehicles"][vid]
            patches[vid].set_xy(outline_at(result, vid, min(t, v["final"]["t"])))
            tr = np.asarray(v["trajectory"], dtype=float)
            tr = tr[tr[:, 0] <= t + 1e-9]
            paths[vid].set_data(tr[:, 1], tr[:, 2])
            ax.draw_artist(paths[vid])
            ax.draw_artist(patches[vid])
        end = all(t >= v["final"]["t"] - 1e-9 for v in result["vehicles"].values())
        label.set_text(f"t = {t:+.2f} s" + ("  (end of the run)" if end else ""))
        ax.draw_artist(label)
        frames.append(Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba())).convert("RGB"))
    palette = frames[0].quantize(colors=255, method=Image.Quantize.MEDIANCUT)
    images = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
    images[0].save(str(path), format="GIF", save_all=True, append_images=images[1:], duration=durations,
                   loop=0, disposal=1)
    return len(times)


def _rgb(color: str) -> tuple:
    from matplotlib.colors import to_rgb

    return to_rgb(color)
