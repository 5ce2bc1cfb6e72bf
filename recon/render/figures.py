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

from recon.render.data import outline_at, snapshot_times, vehicle_ids, world_outline
from recon.render.draw import (
    at_rest,
    draw_impact_frame,
    draw_north_arrow,
    draw_obstacles,
    draw_outline,
    draw_scale_bar,
    draw_trajectories,
    draw_zones,
    frame_axes,
    vehicle_color,
)

__all__ = ["trajectories_figure", "impact_figure", "compare_figure", "save_animation", "plan_extent", "fixed_margins"]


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


def trajectories_figure(result: dict, *, every: float = 0.5, size: tuple = (8.0, 6.0), dpi: int = 150) -> Figure:
    """The plan view to scale: CG paths, outlines every ``every`` s, first contact (dashed), rest (filled)."""
    fig = Figure(figsize=size, dpi=dpi)
    fixed_margins(fig, left=0.75, right=0.15, bottom=0.55, top=0.35)
    ax = fig.add_subplot()
    draw_zones(ax, result.get("road", {}).get("zones", []))
    draw_obstacles(ax, result)
    artists = draw_trajectories(ax, result, every=every)
    frame_axes(ax, plan_extent(result, every=every))  # limits to the fixed box's aspect: final already
    draw_scale_bar(ax)
    draw_north_arrow(ax)
    title = f"outlines every {every:g} s; dashed: first contact; filled: at rest"
    if any(a["moving"] for a in artists.values()):
        title += f"\nopen, with arrow: still moving at the end (arrow: {every:g} s of travel)"
    ax.legend(loc="best", fontsize=8, title=title, title_fontsize=7, framealpha=0.9)
    ax.set_title(_title(result), fontsize=10, y=1.0)  # a fixed y: no search for tick labels above the axes
    return fig


def impact_figure(result: dict, impact_index: int = 0, *, panels: int = 6, size: tuple = (10.0, 6.5),
                  dpi: int = 150) -> Figure:
    """Small multiples of one impact: the deforming outlines at instants during it (Fig. 7)."""
    impact = result["impacts"][impact_index]
    frames = impact.get("frames") or []
    fig = Figure(figsize=size, dpi=dpi)
    if not frames:
        ax = fig.add_subplot()
        ax.text(0.5, 0.5, "no impact frames in this result", ha="center", va="center")
        return fig
    picks = sorted(set(np.linspace(0, len(frames) - 1, min(panels, len(frames))).round().astype(int).tolist()))
    cols = min(3, len(picks))
    rows = math.ceil(len(picks) / cols)
    # one common view: the contact region over the whole impact
    pts = np.vstack([np.asarray(o) for f in frames for o in f["outlines"].values()])
    contact = np.asarray([p[1:] for p in impact["impact_point_path"]]) if impact["impact_point_path"] else pts
    centre = contact.mean(axis=0)
    half = max(3.0, 1.3 * float(np.max(np.abs(contact - centre))) + 2.0)
    # one view for every panel: shared axes, tick labels on the outer panels only (fewer texts to lay out)
    fixed_margins(fig, left=0.6, right=0.15, bottom=0.5, top=0.65, wspace=0.06, hspace=0.16)
    grid = fig.add_gridspec(rows, cols)
    axes = []
    for n, k in enumerate(picks):
        ax = fig.add_subplot(grid[n // cols, n % cols], sharex=axes[0] if axes else None,
                             sharey=axes[0] if axes else None)
        draw_impact_frame(ax, result, impact, frames[k])
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"t = {(frames[k]['t'] - impact['t_start']) * 1e3:.0f} ms", fontsize=9, y=1.0)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, color="0.85")
        axes.append(ax)
    for n, ax in enumerate(axes):
        below = n + cols < len(axes)  # another panel under this one
        ax.tick_params(labelbottom=not below, labelleft=n % cols == 0)
    for axis in (axes[0].xaxis, axes[0].yaxis):  # shared by every panel; each tick is an artist per panel
        axis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
    axes[0].set_ylabel("y [m]")
    axes[-1].set_xlabel("x [m]")
    a, b = impact["pair"]
    fig.suptitle(f"impact {a}-{b} ({impact['model']}): shaded = crushed, black line = interface, "
                 f"dot and arrow = impact point and normal ({a} into {b}), dotted = its path", fontsize=9)
    return fig


def compare_figure(first: dict, second: dict, *, every: float = 0.5, labels: tuple = ("A", "B"),
                   size: tuple = (8.0, 6.0), dpi: int = 150) -> Figure:
    """Two runs of the same scene overlaid: solid ``labels[0]``, dashed ``labels[1]``."""
    fig = Figure(figsize=size, dpi=dpi)
    fixed_margins(fig, left=0.75, right=0.15, bottom=0.55, top=0.35)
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
    frame_axes(ax, np.vstack((plan_extent(first), plan_extent(second))))
    draw_scale_bar(ax)
    draw_north_arrow(ax)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"{labels[0]} (solid) against {labels[1]} (dashed), outlines every {every:g} s", fontsize=10, y=1.0)
    return fig


def save_animation(result: dict, path: str | Path, *, every: float = 0.05, fps: int = 20, dpi: int = 80) -> int:
    """A GIF of the whole run, one frame every ``every`` seconds; returns the number of frames."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Polygon as PolygonPatch

    fig = Figure(figsize=(6.0, 4.5), dpi=dpi)
    fixed_margins(fig, left=0.65, right=0.12, bottom=0.5, top=0.12)  # fixed: every frame is drawn again
    ax = fig.add_subplot()
    draw_zones(ax, result.get("road", {}).get("zones", []))
    draw_obstacles(ax, result)
    frame_axes(ax, plan_extent(result))
    times = snapshot_times(result, every)
    patches, paths = {}, {}
    for vid in vehicle_ids(result):
        color = vehicle_color(result, vid)
        patches[vid] = ax.add_patch(PolygonPatch(outline_at(result, vid, 0.0), closed=True, edgecolor=color,
                                                 facecolor=(*_rgb(color), 0.3), lw=1.0))
        (paths[vid],) = ax.plot([], [], color=color, lw=1.0, label=vid)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)
    ax.legend(fontsize=7, loc="lower right")

    def update(k: int):
        t = times[k]
        for vid in patches:
            patches[vid].set_xy(outline_at(result, vid, min(t, result["vehicles"][vid]["final"]["t"])))
            tr = np.asarray(result["vehicles"][vid]["trajectory"], dtype=float)
            tr = tr[tr[:, 0] <= t + 1e-9]
            paths[vid].set_data(tr[:, 1], tr[:, 2])
        label.set_text(f"t = {t:.2f} s")
        return [*patches.values(), *paths.values(), label]

    animation = FuncAnimation(fig, update, frames=len(times), blit=False)
    animation.save(str(path), writer=PillowWriter(fps=fps))
    return len(times)


def _rgb(color: str) -> tuple:
    from matplotlib.colors import to_rgb

    return to_rgb(color)
