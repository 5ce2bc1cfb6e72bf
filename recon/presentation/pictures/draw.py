"""Drawing functions: a matplotlib ``Axes`` and result data in, artists out (no pyplot).

A user can place any of these in a figure of their own; :mod:`recon.presentation.pictures.figures` composes
them into the pictures recon writes.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrow, FancyArrowPatch, Polygon as PolygonPatch, Wedge
from matplotlib.ticker import MaxNLocator

from recon.presentation.pictures.data import (
    body_outline_at,
    crushed_region_at,
    outline_at,
    snapshot_times,
    speed_text,
    state_at,
    vehicle_ids,
    world_outline,
)

__all__ = [
    "COLORS",
    "vehicle_color",
    "draw_outline",
    "draw_trajectories",
    "draw_velocity_arrow",
    "at_rest",
    "draw_obstacles",
    "draw_zones",
    "draw_welds",
    "draw_scale_bar",
    "draw_north_arrow",
    "draw_impact_frame",
    "draw_time_labels",
    "draw_impact_arrows",
    "draw_evidence",
    "draw_axles",
    "draw_couplings",
    "draw_pre_impact_marks",
    "evidence_extent",
    "frame_axes",
    "PRE_IMPACT_MARKERS",
    "EVIDENCE_MARKERS",
    "DELTA_V_ARROW",
]

#: colour-blind-safe vehicle colours (Okabe-Ito), in vehicle-id order
COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")


def vehicle_color(result: dict, vehicle: str) -> str:
    """The colour of a vehicle: its place in the sorted ids."""
    return COLORS[vehicle_ids(result).index(vehicle) % len(COLORS)]


def draw_outline(ax: Axes, outline: np.ndarray, *, color: str, fill: float = 0.0, lw: float = 0.8,
                 heading: tuple | None = None, **kw) -> PolygonPatch:
    """One outline (global frame); with ``heading = (x, y, heading_deg, length)`` a mark at the front."""
    patch = PolygonPatch(np.asarray(outline), closed=True, edgecolor=color, lw=lw,
                         facecolor=color if fill > 0 else "none", alpha=None, **kw)
    if fill > 0:
        patch.set_facecolor((*_rgb(color), fill))
    ax.add_patch(patch)
    if heading is not None:
        x, y, h, length = heading
        r = math.radians(h)
        ax.add_line(Line2D([x, x + 0.35 * length * math.cos(r)], [y, y + 0.35 * length * math.sin(r)],
                           color=color, lw=lw))
    return patch


def _rgb(color: str) -> tuple:
    from matplotlib.colors import to_rgb

    return to_rgb(color)


def draw_trajectories(ax: Axes, result: dict, *, every: float = 0.5, label_wheels: bool = True,
                      units: str = "si") -> dict:
    """CG paths, outlines every ``every`` seconds (deformed as they were), first contact and end.

    The end outline is filled for a vehicle at rest. A vehicle still moving when the run stopped
    is drawn open, with an arrow of its velocity (the distance it covers in ``every`` seconds),
    labelled with its speed in ``units`` (a key of :data:`recon.units.OUTPUT_UNITS`).

    Returns ``{vehicle: {"path": Line2D, "snapshots": [(t, Polygon)], "contact": Polygon | None,
    "rest": Polygon, "moving": bool, "arrow": FancyArrow | None}}`` (``rest`` is the end outline,
    at rest or not).
    """
    artists: dict = {}
    first_contact = {}
    for impact in result.get("impacts", []):
        for vid in impact["pair"]:
            if vid in result["vehicles"] and vid not in first_contact:
                first_contact[vid] = impact["t_start"]
    times = snapshot_times(result, every)
    for vid in vehicle_ids(result):
        color = vehicle_color(result, vid)
        v = result["vehicles"][vid]
        tr = np.asarray(v["trajectory"], dtype=float)
        length = float(np.ptp(np.asarray(v["outline_final"])[:, 0])) or 4.0
        label = vid + _wheel_label(v) if label_wheels else vid
        (path,) = ax.plot(tr[:, 1], tr[:, 2], color=color, lw=1.2, label=label)
        snaps = []
        for t in times:
            if t > v["final"]["t"] + 1e-9:
                break
            row = state_at(result, vid, t)
            snaps.append((t, draw_outline(ax, outline_at(result, vid, t), color=color, lw=0.7,
                                          heading=(row[1], row[2], row[3], length))))
            if len(snaps) == 1:  # a trailer's axles at the start and at the end (more would crowd the plan)
                draw_axles(ax, v, row, color=color)
        contact = None
        if vid in first_contact:
            t0 = first_contact[vid]
            row = state_at(result, vid, t0)
            contact = draw_outline(ax, world_outline(body_outline_at(result, vid, row[0]), *row[1:4]),
                                   color=color, lw=1.6, ls="--")
        f = v["final"]
        moving = not at_rest(f)
        end = world_outline(v["outline_final"], f["x"], f["y"], f["heading_deg"])
        rest = draw_outline(ax, end, color=color, lw=1.6, fill=0.0 if moving else 0.25,
                            heading=(f["x"], f["y"], f["heading_deg"], length))
        draw_axles(ax, v, [f["t"], f["x"], f["y"], f["heading_deg"]], color=color, lw=1.4)
        arrow = draw_velocity_arrow(ax, f, color=color, seconds=every, outline=end, units=units) if moving else None
        artists[vid] = {"path": path, "snapshots": snaps, "contact": contact, "rest": rest, "moving": moving,
                        "arrow": arrow}
    draw_couplings(ax, result, times)
    return artists


#: [m] the length of a wheel's mark along the vehicle (about a truck tire's diameter)
WHEEL_MARK = 0.9


def draw_axles(ax: Axes, vehicle: dict, row: list, *, color: str, lw: float = 0.9) -> list:
    """The axles of a vehicle that lists them in result.json (``axles``: a vehicle with
    ``axles = [...]`` or in a combination) at the pose ``row = [t, x, y, heading_deg, ...]``: a line
    across the track, and each wheel a short dash along the heading (dual tires: a thicker dash).
    Nothing for other vehicles. Returns the lines drawn."""
    axles = vehicle.get("axles")
    if not axles:
        return []
    h = math.radians(row[3])
    c, s = math.cos(h), math.sin(h)
    out = []

    def at(px: float, py: float) -> tuple[float, float]:
        return row[1] + c * px - s * py, row[2] + s * px + c * py

    for axle in axles:
        half = 0.5 * axle["track"]
        (x0, y0), (x1, y1) = at(axle["x"], half), at(axle["x"], -half)
        out.append(ax.add_line(Line2D([x0, x1], [y0, y1], color=color, lw=0.5 * lw, alpha=0.8, zorder=3)))
        for side in (half, -half):
            (a0, b0), (a1, b1) = at(axle["x"] + 0.5 * WHEEL_MARK, side), at(axle["x"] - 0.5 * WHEEL_MARK, side)
            out.append(ax.add_line(Line2D([a0, a1], [b0, b1], color=color, lw=(2.6 if axle["dual"] else 1.6) * lw,
                                          solid_capstyle="butt", zorder=3)))
    return out


def draw_couplings(ax: Axes, result: dict, times: list[float]) -> list:
    """Each coupling of result.json's ``hitches`` at the outlines' times and at the end: a dot on
    the pin (the towing vehicle's coupling point), in the towing vehicle's colour, filled while the
    coupling holds and open once it has broken; the towed vehicle's kingpin is drawn too where a
    break has moved it off. Returns the markers drawn."""
    out = []
    for h in result.get("hitches") or []:
        tower, towed = h["towing"], h["towed"]
        if tower not in result["vehicles"] or towed not in result["vehicles"]:
            continue
        color = vehicle_color(result, tower)
        end = min(result["vehicles"][tower]["final"]["t"], result["vehicles"][towed]["final"]["t"])
        for t in [t for t in times if t <= end + 1e-9] + [end]:
            broken = bool(h.get("broke")) and h.get("t_break") is not None and t >= h["t_break"]
            pin = _body_point(state_at(result, tower, t), h["at"])
            out += ax.plot([pin[0]], [pin[1]], marker="o", ms=4.5, mec="k" if not broken else color, mew=0.8,
                           mfc="none" if broken else color, ls="none", zorder=5)
            if broken:
                kingpin = _body_point(state_at(result, towed, t), h["kingpin"])
                out += ax.plot([kingpin[0]], [kingpin[1]], marker="o", ms=4.5, mec=vehicle_color(result, towed),
                               mew=1.2, mfc="none", ls="none", zorder=5)
    return out


def _body_point(row: list, point: list) -> tuple[float, float]:
    """A body-axes point at the pose ``row = [t, x, y, heading_deg, ...]``, global frame."""
    h = math.radians(row[3])
    return row[1] + math.cos(h) * point[0] - math.sin(h) * point[1], row[2] + math.sin(h) * point[0] + math.cos(h) * point[1]


def at_rest(final: dict) -> bool:
    """Whether a vehicle's final state is a rest: the result's ``at_rest``, or (in a result
    written without it) zero velocities."""
    if "at_rest" in final:
        return bool(final["at_rest"])
    return final["vx"] == 0.0 and final["vy"] == 0.0 and final["yaw_rate_deg_s"] == 0.0


def draw_velocity_arrow(ax: Axes, final: dict, *, color: str, seconds: float = 0.5,
                        outline: np.ndarray | None = None, units: str = "si") -> FancyArrow:
    """An arrow of the final velocity of a vehicle still moving at the end, labelled with the
    speed (in ``units``) and as long as the distance covered in ``seconds`` at that speed. It is
    a solid arrow in the vehicle's colour, as travel goes; a ΔV (:func:`draw_impact_arrows`) is
    hollow.

    It starts at the CG, or, given the end ``outline`` (global frame), where the line from the
    CG along the velocity leaves it, so that it stands clear of the outline.
    """
    x, y, vx, vy = final["x"], final["y"], final["vx"], final["vy"]
    speed = math.hypot(vx, vy)
    if outline is not None and speed > 0.0:
        x, y = _exit_point(np.asarray(outline, dtype=float), (x, y), (vx / speed, vy / speed))
    dx, dy = vx * seconds, vy * seconds
    head = max(0.15, min(0.5, 0.3 * math.hypot(dx, dy)))
    arrow = FancyArrow(x, y, dx, dy, width=0.05, head_width=0.8 * head, head_length=head, length_includes_head=True,
                       color=color, zorder=4)
    ax.add_patch(arrow)
    right, up = dx >= 0.0, dy >= 0.0  # the label beyond the tip, on the side the arrow points to
    ax.annotate(speed_text(speed, units), (x + dx, y + dy), xytext=(4 if right else -4, 3 if up else -3),
                textcoords="offset points", fontsize=7, color=color, ha="left" if right else "right",
                va="bottom" if up else "top")
    return arrow


def _exit_point(outline: np.ndarray, origin: tuple, direction: tuple) -> tuple[float, float]:
    """Where the ray from ``origin`` along the unit ``direction`` first crosses the outline's
    boundary (``origin`` itself if it does not)."""
    ox, oy = origin
    ux, uy = direction
    a, b = outline, np.roll(outline, -1, axis=0)
    ex, ey = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    denom = ux * ey - uy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((a[:, 0] - ox) * ey - (a[:, 1] - oy) * ex) / denom  # along the ray
        s = ((a[:, 0] - ox) * uy - (a[:, 1] - oy) * ux) / denom  # along the edge
    hits = t[(np.abs(denom) > 1e-12) & (t > 0.0) & (s >= 0.0) & (s <= 1.0)]
    if not len(hits):
        return float(ox), float(oy)
    d = float(hits.min())
    return float(ox + d * ux), float(oy + d * uy)


def _wheel_label(vehicle: dict) -> str:
    """`` (after impact: FR locked, drag 0.05 g)`` from the wheel states in force at the end."""
    states = vehicle.get("wheel_states") or []
    applied = [s for s in states if s.get("source") == "after_impact"]
    if not applied:
        return ""
    s = applied[-1]
    short = {"front_left": "FL", "front_right": "FR", "rear_left": "RL", "rear_right": "RR"}
    parts = []
    states = {w: (st if isinstance(st, str) else f"brake {st:g}") for w, st in s["wheels"].items()}
    autos = set(s.get("auto", {}))
    if len(states) == 4 and len(set(states.values())) == 1 and states["front_left"] != "unlocked" \
            and autos in (set(), set(states)):  # one state for all four: said once, short enough to fit
        parts.append(f"all wheels {states['front_left']}{' auto' if autos else ''}")
        states = {}
    for wheel, state in states.items():
        if state != "unlocked":
            auto = " auto" if wheel in autos else ""
            parts.append(f"{short[wheel]} {state}{auto}")
    if s.get("drag_g"):
        parts.append(f"drag {s['drag_g']:g} g")
    if s.get("steer_deg"):
        parts.append(f"steer {s['steer_deg']:g} deg")
    return f" (after impact: {', '.join(parts)})" if parts else " (after impact: wheels free)"


def draw_obstacles(ax: Axes, result: dict, *, span: float | None = None) -> list:
    """Obstacles as grey filled polygons (their deformed outline when they are not rigid).

    Drawn at a visible minimum size: the edge is at least 1.2 points wide, so a thin wall stays
    a line at any scale, and an obstacle smaller than 2 % of ``span`` (the plan's width in m; a
    pole) also gets a round marker of 7 points on its centre. The name stands beside it.
    """
    out = []
    for oid, o in sorted(result.get("obstacles", {}).items()):
        pts = np.asarray(o["outline_final"], dtype=float)
        patch = PolygonPatch(pts, closed=True, facecolor="0.6", edgecolor="0.2", lw=1.2, zorder=2)
        ax.add_patch(patch)
        c = pts.mean(axis=0)
        size = float(np.max(np.ptp(pts, axis=0)))
        small = span is not None and size < 0.02 * span
        if small:
            ax.plot([c[0]], [c[1]], marker="o", ms=7, mfc="0.45", mec="0.1", mew=1.0, ls="none", zorder=3)
        ax.annotate(oid, c, xytext=(6, 4) if small else (0, 0), textcoords="offset points", fontsize=7,
                    color="0.15", ha="left" if small else "center", va="bottom" if small else "center", zorder=5)
        out.append(patch)
    return out


def draw_zones(ax: Axes, zones: list) -> list:
    """Friction zones (``[{polygon, mu, name}]``) as light hatched areas with their mu."""
    out = []
    for z in zones:
        patch = PolygonPatch(np.asarray(z["polygon"]), closed=True, facecolor="#f3e9c6", edgecolor="#b8a25a",
                             lw=0.6, hatch="..", zorder=0)
        ax.add_patch(patch)
        c = np.asarray(z["polygon"]).mean(axis=0)
        ax.annotate(f"{z.get('name') or 'zone'} mu {z['mu']:g}", c, fontsize=7, color="#6b5a1e", ha="center")
        out.append(patch)
    return out


def _data_per_point(ax: Axes) -> tuple[float, float]:
    """Data units per typographic point along x and y in the axes as they are now."""
    pos = ax.get_position()
    w_in, h_in = ax.figure.get_size_inches()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return ((x1 - x0) / max(pos.width * w_in * 72.0, 1e-9), (y1 - y0) / max(pos.height * h_in * 72.0, 1e-9))


_TEXT_SIZES: dict = {}  #: (dpi, text, fontsize, weight, font) -> size [pt]: a label is measured once, not at every spot


def _text_size(ax: Axes, text: str, fontsize: float, weight: str = "normal") -> tuple[float, float]:
    """Width and height [pt] of a label (lines split at newlines) with its white box's pad (0.1
    em a side): measured by the figure's renderer when it has one (Agg, as recon's figures), else
    from the font size (a character about 0.6 em wide, 0.7 em in bold)."""
    canvas = getattr(ax.figure, "canvas", None)
    get = getattr(canvas, "get_renderer", None)
    from matplotlib import rcParams

    key = (ax.figure.dpi, text, fontsize, weight, str(rcParams["font.family"]), str(rcParams["font.sans-serif"][:1]))
    if get is not None and key in _TEXT_SIZES:
        return _TEXT_SIZES[key]
    if get is not None:
        from matplotlib.font_manager import FontProperties

        renderer = get()
        font = FontProperties(size=fontsize, weight=weight)
        lines = text.split("\n")
        w = max(renderer.get_text_width_height_descent(line, font, ismath=False)[0] for line in lines)
        _, h_line, _ = renderer.get_text_width_height_descent("lp", font, ismath=False)
        scale = 72.0 / ax.figure.dpi
        pad = 0.2 * fontsize + 0.5  # the box's pad both sides, and half a point of margin
        # lines 1.2 apart (matplotlib's default spacing)
        if len(_TEXT_SIZES) > 4096:
            _TEXT_SIZES.clear()
        _TEXT_SIZES[key] = (w * scale + pad, h_line * scale * (1.0 + 1.2 * (len(lines) - 1)) + pad)
        return _TEXT_SIZES[key]
    lines = text.split("\n")
    em = 0.7 if weight == "bold" else 0.6
    return em * fontsize * max(len(line) for line in lines), 1.2 * fontsize * len(lines)


def _label_box(ax: Axes, x: float, y: float, text: str, fontsize: float, ha: str, va: str,
               weight: str = "normal", per_pt: tuple | None = None) -> tuple:
    """The data-space box ``(x0, y0, x1, y1)`` a label would take, without drawing it
    (``per_pt``: :func:`_data_per_point`, when the caller has it)."""
    per_pt_x, per_pt_y = per_pt or _data_per_point(ax)
    w_pt, h_pt = _text_size(ax, text, fontsize, weight)
    w, h = w_pt * per_pt_x, h_pt * per_pt_y
    left = x - w / 2 if ha == "center" else (x - w if ha == "right" else x)
    bottom = y - h / 2 if va == "center" else (y - h if va == "top" else y)
    return (left, bottom, left + w, bottom + h)


def _overlaps(a: tuple, b: tuple) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _free_spot(ax: Axes, x: float, y: float, text: str, fontsize: float, taken: list,
               candidates: list[tuple[float, float, str, str]], weight: str = "normal") -> tuple[float, float, str, str] | None:
    """The first of ``candidates`` (offsets in points from (x, y), ha, va) whose label box
    lies within the axes and overlaps none of ``taken``; it is then added to ``taken``. None when
    all are taken."""
    per_pt_x, per_pt_y = _data_per_point(ax)
    for ox, oy, ha, va in candidates:
        cx, cy = x + ox * per_pt_x, y + oy * per_pt_y
        box = _label_box(ax, cx, cy, text, fontsize, ha, va, weight, (per_pt_x, per_pt_y))
        if _inside(ax, box) and not any(_overlaps(box, b) for b in taken):
            taken.append(box)
            return cx, cy, ha, va
    return None


def _inside(ax: Axes, box: tuple) -> bool:
    """Whether a data-space box lies within the axes' limits (a label there is not cut off)."""
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    return x0 <= box[0] and box[2] <= x1 and y0 <= box[1] and box[3] <= y1


def _rest_time(result: dict, vid: str) -> float:
    """When a vehicle at rest at the end came to rest (the timeline's ``rest`` event), or the end."""
    from recon.result.timeline import vehicle_events

    return next((t for t, e in vehicle_events(result, vid) if e == "rest"), result["vehicles"][vid]["final"]["t"])


def _drawn_outlines(artists: dict) -> dict:
    """``{vehicle: [Path of each outline drawn]}`` (data coordinates) of :func:`draw_trajectories`."""
    out = {}
    for vid, a in artists.items():
        patches = [p for _, p in a.get("snapshots", [])] + [a.get("contact"), a.get("rest")]
        out[vid] = [p.get_path().transformed(p.get_patch_transform()) for p in patches if p is not None]
    return out


def _time_label_spots(row: list, width: float, length: float, far: bool = False) -> list[tuple[float, float, str, str]]:
    """Where a time label may go, nearest first: beside the vehicle (left, right), ahead of it and
    behind it, and with ``far`` (the end's label) then farther out to the sides. ``(x, y, ha,
    va)`` in data coordinates, the label on the side away from the vehicle."""
    h = math.radians(row[3])
    left, ahead = (-math.sin(h), math.cos(h)), (math.cos(h), math.sin(h))
    offsets = [(left, side * (0.5 * width + 0.25)) for side in (1.0, -1.0)]
    offsets += [(ahead, side * (0.5 * length + 0.3)) for side in (1.0, -1.0)]
    if far:
        offsets += [(left, side * (0.5 * width + extra)) for extra in (1.0, 2.0) for side in (1.0, -1.0)]
    spots = []
    for (ux, uy), d in offsets:
        x, y = row[1] + d * ux, row[2] + d * uy
        ha = "left" if d * ux > 0.05 else ("right" if d * ux < -0.05 else "center")
        va = "bottom" if d * uy > 0.05 else ("top" if d * uy < -0.05 else "center")
        spots.append((x, y, ha, va))
    return spots


def draw_time_labels(ax: Axes, result: dict, artists: dict, *, fontsize: float = 6.0, taken: list | None = None,
                     crowded: list | None = None) -> list:
    """The time of each outline of :func:`draw_trajectories` beside it (``0.5 s``), and the end's
    (``2.19 s, at rest`` or ``2.00 s, moving``).

    The ends are placed first (every vehicle's), then the outlines' labels in time order. Each
    takes the first free spot of :func:`_time_label_spots` (beside the car, ahead, behind; an
    end's also farther out to the sides): one inside the axes whose box
    overlaps no label placed before and no outline of another vehicle (a label inside another
    car's outline would be read as that car's). An outline's label with no free spot is left
    out; the end's label is always drawn, at its nearest spot clear of other labels if there is
    one, and is then added (its Text) to ``crowded``: the placement found no free spot.

    Call it once the axes limits are final. Returns the texts drawn; ``taken`` (data-space
    boxes) collects what they cover, so that other labels can avoid them.
    """
    from matplotlib.transforms import Bbox

    taken = [] if taken is None else taken
    crowded = [] if crowded is None else crowded
    outlines = _drawn_outlines(artists)
    per_pt = _data_per_point(ax)
    texts = []
    style = {"fontsize": fontsize, "zorder": 6,
             "bbox": {"boxstyle": "square,pad=0.05", "fc": "white", "ec": "none", "alpha": 0.7}}
    labels = []  # (vehicle, row, text, is_end): every vehicle's end first, then the outlines in time order
    for vid in vehicle_ids(result):
        if vid not in artists:
            continue
        v = result["vehicles"][vid]
        f = v["final"]
        # the end has its own label: at the time the vehicle came to rest, or at the run's end
        t_end = _rest_time(result, vid) if not artists[vid]["moving"] else f["t"]
        end = "at rest" if not artists[vid]["moving"] else "moving"
        labels.insert(sum(1 for item in labels if item[3]),
                      (vid, [f["t"], f["x"], f["y"], f["heading_deg"]], f"{t_end:.2f} s, {end}", True))
        labels += [(vid, state_at(result, vid, t), f"{t:g} s", False) for t, _ in artists[vid]["snapshots"]
                   if t < t_end - 1e-6]
    for vid, row, text, is_end in labels:
        body = np.asarray(result["vehicles"][vid]["outline_final"], dtype=float)
        width, length = float(np.ptp(body[:, 1])) or 1.8, float(np.ptp(body[:, 0])) or 4.0
        others = [path for other, paths in outlines.items() if other != vid for path in paths]
        spots = _time_label_spots(row, width, length, far=is_end)
        boxes = [_label_box(ax, x, y, text, fontsize, ha, va, per_pt=per_pt) for x, y, ha, va in spots]
        clear = [_inside(ax, box) and not any(_overlaps(box, b) for b in taken) for box in boxes]
        free = [c and not any(p.intersects_bbox(Bbox.from_extents(*box), filled=True) for p in others)
                for c, box in zip(clear, boxes)]
        k = next((i for i, ok in enumerate(free) if ok), None)
        no_spot = k is None
        if no_spot and is_end:  # the end is always labelled: the nearest spot clear of labels
            k = next((i for i, ok in enumerate(clear) if ok), 0)
        if k is None:
            continue
        x, y, ha, va = spots[k]
        taken.append(boxes[k])
        texts.append(ax.text(x, y, text, color=vehicle_color(result, vid), ha=ha, va=va, **style))
        if no_spot:
            crowded.append(texts[-1])
    return texts


#: how a ΔV arrow is drawn (a hollow arrow, edged in the vehicle's colour): unlike a velocity
#: arrow (solid), so that it cannot be read as a direction of travel
DELTA_V_ARROW = {"arrowstyle": "simple,head_length=0.8,head_width=0.9,tail_width=0.4", "mutation_scale": 13.0,
                 "facecolor": "white", "lw": 1.4, "zorder": 6, "shrinkA": 0.0, "shrinkB": 0.0}


def draw_impact_arrows(ax: Axes, result: dict, *, seconds: float = 0.25, taken: list | None = None,
                       units: str = "si", evidence=()) -> dict:  # type: ignore[no-untyped-def]
    """At each impact, each vehicle's ΔV as a hollow arrow from its CG at the impact's start (as
    long as the distance covered in ``seconds`` at that speed), labelled ``ΔV`` with its value in
    ``units`` and the PDOF; and, when there is more than one impact, the impact's start point
    numbered.

    Returns ``{(impact index, vehicle): FancyArrowPatch}``. The ΔV is the CG velocity change in
    the plan (post minus pre); the impulse on the vehicle, whose direction the PDOF gives in its
    own axes, points the same way. The arrow is hollow, edged in the vehicle's colour
    (:data:`DELTA_V_ARROW`), where a velocity arrow (:func:`draw_velocity_arrow`) is solid.
    ``evidence`` (the scene's, :func:`recon.presentation.pictures.data.scene_evidence`) with a measured
    ``delta_v`` or ``pdof_deg`` of a vehicle adds a second line to its first impact's label:
    ``measured ΔV 19.0 ± 1.9 km/h, PDOF 335 ± 10°`` (± what meets it).
    """
    taken = [] if taken is None else taken
    out = {}
    impacts = result.get("impacts", [])
    _mark_impacts(ax, impacts, taken)
    label_style = {"fontsize": 6.5, "zorder": 7, "fontweight": "bold",
                   "bbox": {"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75}}
    for k, impact in enumerate(impacts):
        for vid in impact["pair"]:
            if vid not in result["vehicles"]:
                continue
            pre, post = impact["pre"][vid], impact["post"][vid]
            dvx, dvy = post["vx"] - pre["vx"], post["vy"] - pre["vy"]
            dv = math.hypot(dvx, dvy)
            if dv < 1e-6:
                continue
            row = state_at(result, vid, impact["t_start"])
            dx, dy = dvx * seconds, dvy * seconds
            color = vehicle_color(result, vid)
            arrow = FancyArrowPatch((row[1], row[2]), (row[1] + dx, row[2] + dy), edgecolor=color, **DELTA_V_ARROW)
            ax.add_patch(arrow)
            pdof = (impact.get("pdof_deg") or {}).get(vid)
            text = f"ΔV {speed_text(dv, units)}" + (f", PDOF {pdof:.0f}°" if pdof is not None else "")
            first = next(j for j, i in enumerate(impacts) if vid in i["pair"]) == k
            measured = _measured_delta_v(evidence, vid, units) if first else ""
            text += f"\n{measured}" if measured else ""
            right, up = dx >= 0.0, dy >= 0.0
            ha, va = ("left" if right else "right"), ("bottom" if up else "top")
            sx, sy = (3 if right else -3), (2 if up else -2)
            step = 1.25 * 6.5 * (1 if up else -1)
            other_ha, other_va = ("right" if right else "left"), ("top" if up else "bottom")
            candidates = [(sx, sy + n * step, ha, va) for n in range(4)] + \
                         [(-sx, sy + n * step, other_ha, va) for n in range(4)] + \
                         [(sx, -sy - n * step, ha, other_va) for n in range(1, 5)] + \
                         [(-sx, -sy - n * step, other_ha, other_va) for n in range(1, 5)] + \
                         [(sx, sy + n * step, ha, va) for n in range(4, 10)]
            tip = (row[1] + dx, row[2] + dy)
            # beside the tip, or moved clear of the labels placed before, with a leader line to the tip
            x, y, ha, va = _free_spot(ax, *tip, text, 6.5, taken, candidates, "bold") or (*tip, ha, va)
            ax.annotate(text, tip, xytext=(x, y), textcoords="data", color=color, ha=ha, va=va,
                        arrowprops={"arrowstyle": "-", "lw": 0.5, "color": color, "shrinkA": 0, "shrinkB": 1},
                        **label_style)
            out[(k, vid)] = arrow
    return out


def _measured_delta_v(evidence, vid: str, units: str) -> str:  # type: ignore[no-untyped-def]
    """``measured ΔV 19.0 ± 1.9 km/h, PDOF 335 ± 10°`` from a vehicle's delta_v and pdof_deg
    evidence (± the tolerance, or ± 2σ); "" without either."""
    from recon.presentation.pictures.data import speed_unit

    unit, per = speed_unit(units)
    digits = 2 if units == "si" else 1
    parts = []
    for e in evidence:
        if e.vehicle != vid:
            continue
        spread = "" if e.bounded else " (2σ)"
        if e.kind == "delta_v":
            parts.append(f"ΔV {e.value[0] / per:.{digits}f} ± {e.met_within() / per:.{digits}f} {unit}{spread}")
        elif e.kind == "pdof_deg":
            parts.append(f"PDOF {e.value[0] % 360.0:.0f} ± {e.met_within():.0f}°{spread}")  # SAE J224: 0..360
    return ("measured " + ", ".join(parts)) if parts else ""


def _mark_impacts(ax: Axes, impacts: list, taken: list) -> None:
    """With more than one impact, a star at each impact's start point and its number and time
    (impacts that start within 0.5 m of each other share one)."""
    if len(impacts) < 2:
        return
    groups: list[tuple[float, float, list]] = []
    for k, impact in enumerate(impacts):
        if not impact.get("impact_point_path"):
            continue
        _, px, py = impact["impact_point_path"][0]
        near = next((g for g in groups if math.hypot(g[0] - px, g[1] - py) < 0.5), None)
        if near is None:
            groups.append((px, py, [(k, impact["t_start"])]))
        else:
            near[2].append((k, impact["t_start"]))
    for px, py, members in groups:
        ax.plot([px], [py], marker="*", ms=10, mfc="gold", mec="k", mew=0.6, ls="none", zorder=7)
        text = ("impact " if len(members) == 1 else "impacts ") + ", ".join(str(k + 1) for k, _ in members) + \
            " at " + ", ".join(f"{t:.2f}" for _, t in members) + " s"
        candidates = [(6, -4, "left", "top"), (6, 4, "left", "bottom"), (-6, -4, "right", "top"),
                      (-6, 4, "right", "bottom"), (0, -9, "center", "top"), (0, 9, "center", "bottom")]
        spot = _free_spot(ax, px, py, text, 6.5, taken, candidates) or (px, py, "left", "top")
        ax.text(spot[0], spot[1], text, fontsize=6.5, ha=spot[2], va=spot[3], zorder=7,
                bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8})


#: the markers of the measured positions on the plan (each in its vehicle's colour, its circle dashed)
EVIDENCE_MARKERS = {"rest": "X", "passed": "P", "impact_point": "D", "combined_rest": "X"}
EVIDENCE_NAMES = {"rest": "measured rest", "passed": "measured point passed", "impact_point": "measured impact point",
                  "combined_rest": "measured rest of a common CG"}
#: the colour of what belongs to several vehicles at once (a weld, a common CG, its measured rest)
COMMON_COLOR = "0.15"
#: the markers of the pre-impact events on the CG path (those of the time-distance diagram)
PRE_IMPACT_MARKERS = {"reaction": "^", "braking": "v"}
PRE_IMPACT_NAMES = {"reaction": "reaction point", "braking": "braking begins"}


def _vehicle_length(result: dict, vid: str) -> float:
    return float(np.ptp(np.asarray(result["vehicles"][vid]["outline_final"], dtype=float)[:, 0])) or 4.0


def evidence_extent(result: dict, evidence) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Points the plan must show for the measured positions: each circle's box and each heading
    mark's tip."""
    pts = []
    for e in evidence:
        if e.kind in EVIDENCE_MARKERS and all(vid in result["vehicles"] for vid in e.vehicle_ids()):
            (x, y), r = e.value, e.met_within()
            pts += [(x - r, y - r), (x + r, y + r)]
            if e.kind == "rest" and e.heading_deg is not None:
                reach = 0.6 * _vehicle_length(result, e.vehicle)
                pts += [(x + reach * math.cos(math.radians(e.heading_deg)), y + reach * math.sin(math.radians(e.heading_deg)))]
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def draw_evidence(ax: Axes, result: dict, evidence) -> dict:  # type: ignore[no-untyped-def]
    """The measured positions of the scene's ``[[evidence]]`` beside what the run computed.

    ``evidence``: :class:`recon.scene.evidence.Evidence` entries (:func:`recon.presentation.pictures.data.scene_evidence`);
    the kinds with a position are drawn, each in its vehicle's colour, in the style of a
    measurement: a marker (:data:`EVIDENCE_MARKERS`: ``X`` a rest position, ``P`` a point the CG
    passed, ``D`` an impact point) in a dashed, lightly filled circle of what meets it (the
    tolerance, or 2 standard deviations for an entry given with ``std``: the std is one number,
    for a distance, so the 2σ region is a circle). A measured rest heading is a dashed arrow
    from the rest position, 0.6 of the car's length, in a wedge of its tolerance (or 2σ).

    Returns ``{"artists": [...], "legend": [(handle, label)]}``: a legend entry per kind and
    way of giving the spread that is drawn (``measured rest (circle: tolerance)``, ``measured rest
    (circle: 2σ)``, ``measured rest heading (wedge: 2σ)``).
    """
    artists, legend = [], {}
    for e in evidence:
        if e.kind not in EVIDENCE_MARKERS or not all(vid in result["vehicles"] for vid in e.vehicle_ids()):
            continue
        # a combined rest (several vehicles' common CG) in the colour of what is common to them
        color = COMMON_COLOR if e.kind == "combined_rest" else vehicle_color(result, e.vehicle)
        (x, y), r = e.value, e.met_within()
        spread = "tolerance" if e.bounded else "2σ"
        circle = Circle((x, y), r, facecolor=(*_rgb(color), 0.1), edgecolor=color, lw=1.0, ls=(0, (3, 2)), zorder=5)
        ax.add_patch(circle)
        (mark,) = ax.plot([x], [y], marker=EVIDENCE_MARKERS[e.kind], ms=7, mfc="white", mec=color, mew=1.3,
                          ls="none", zorder=8)
        artists += [circle, mark]
        label = f"{EVIDENCE_NAMES[e.kind]} (circle: {spread})"
        legend.setdefault(label, _evidence_handle(e.kind))
        if e.kind == "rest" and e.heading_deg is not None:
            reach = 0.6 * _vehicle_length(result, e.vehicle)
            h = e.heading_deg
            within = e.heading_scale if e.bounded else 2.0 * e.heading_scale
            wedge = Wedge((x, y), reach, h - within, h + within, facecolor=(*_rgb(color), 0.12), edgecolor=color,
                          lw=0.6, ls=(0, (2, 2)), zorder=5)
            tip = (x + reach * math.cos(math.radians(h)), y + reach * math.sin(math.radians(h)))
            arrow = FancyArrowPatch((x, y), tip, arrowstyle="-|>,head_length=5,head_width=2.5", mutation_scale=1.0,
                                    color=color, lw=1.3, ls=(0, (3, 1.5)), shrinkA=0.0, shrinkB=0.0, zorder=8)
            ax.add_patch(wedge)
            ax.add_patch(arrow)
            artists += [wedge, arrow]
            legend.setdefault(f"measured rest heading (wedge: {spread})",
                              Line2D([], [], color="0.3", lw=1.3, ls=(0, (3, 1.5)), marker=">", ms=4))
    return {"artists": artists, "legend": list((h, t) for t, h in legend.items())}


def draw_welds(ax: Axes, result: dict) -> list:
    """The welds of the engaged pairs (result.json ``engaged``; :mod:`recon.simulation.weld`).

    Where a weld held: the path of the pair's common CG (mass-weighted) from the weld's forming
    to its end (dotted), a hollow circle at that end, and, when it formed and when it ended
    (broke, or the run's end), the pivot (a small square, fixed in both bodies) with a thin line
    to each CG, labelled with the time. Returns ``[(handle, label)]`` legend entries.
    """
    out: list = []
    for weld in result.get("engaged", []):
        if not weld.get("formed") or any(vid not in result["vehicles"] for vid in weld["vehicles"]):
            continue
        vids = weld["vehicles"]
        t0 = float(weld["t_formed"])
        t1 = float(weld["t_broken"]) if weld.get("broken") else result["vehicles"][vids[0]]["final"]["t"]
        masses = np.array([float(result["vehicles"][v]["inputs"]["values"]["mass"]) for v in vids])
        tracks = [np.asarray(result["vehicles"][v]["trajectory"], dtype=float) for v in vids]
        keep = (tracks[0][:, 0] >= t0 - 1e-9) & (tracks[0][:, 0] <= t1 + 1e-9)
        cg = sum(m * tr[keep][:, 1:3] for m, tr in zip(masses, tracks)) / masses.sum()
        if len(cg):
            ax.plot(cg[:, 0], cg[:, 1], color=COMMON_COLOR, lw=1.0, ls=(0, (1, 1.5)), zorder=6)
            ax.plot([cg[-1, 0]], [cg[-1, 1]], marker="o", ms=6, mfc="none", mec=COMMON_COLOR, mew=1.2, ls="none",
                    zorder=8)
        for t in (t0, t1):
            rows = [state_at(result, v, t) for v in vids]
            pivots = [world_outline([weld["pivot_body"][v]], r[1], r[2], r[3])[0] for v, r in zip(vids, rows)]
            px, py = np.mean(pivots, axis=0)
            for r in rows:
                ax.plot([px, r[1]], [py, r[2]], color=COMMON_COLOR, lw=0.8, zorder=7)
            ax.plot([px], [py], marker="s", ms=4.5, mfc=COMMON_COLOR, mec="white", mew=0.5, ls="none", zorder=8)
        pair = "-".join(vids)
        end = f", broke at {t1:.2f} s" if weld.get("broken") else ""
        out.append((Line2D([], [], color=COMMON_COLOR, lw=0.8, marker="s", ms=4.5, mfc=COMMON_COLOR, mec="white"),
                    f"weld {pair}: pivot, linked to each CG (formed at {t0:.2f} s{end})"))
        out.append((Line2D([], [], color=COMMON_COLOR, lw=1.0, ls=(0, (1, 1.5)), marker="o", ms=6, mfc="none",
                           markevery=[1], mec=COMMON_COLOR), f"common CG of {pair} while welded, and its end"))
    return out


def _evidence_handle(kind: str):  # type: ignore[no-untyped-def]
    """A legend handle of a measured position: the marker in a dashed circle."""
    return Line2D([], [], marker=EVIDENCE_MARKERS[kind], ms=7, mfc="white", mec="0.3", mew=1.3, ls="none")


def draw_pre_impact_marks(ax: Axes, result: dict) -> dict:
    """The pre-impact phase (``[vehicles.pre_impact]``) on each CG path: the reaction point and
    where the braking begins, with the markers of the time-distance diagram
    (:data:`PRE_IMPACT_MARKERS`). Returns ``{(vehicle, event): Line2D}``."""
    out = {}
    for vid in vehicle_ids(result):
        pre = result["vehicles"][vid].get("pre_impact")
        if not pre:
            continue
        color = vehicle_color(result, vid)
        for event, t in (("reaction", pre.get("t_reaction")), ("braking", pre.get("t_braking"))):
            if t is None or not math.isfinite(t):
                continue
            row = state_at(result, vid, t)
            (out[(vid, event)],) = ax.plot([row[1]], [row[2]], marker=PRE_IMPACT_MARKERS[event], ms=7, mfc=color,
                                           mec="k", mew=0.6, ls="none", zorder=7)
    return out



def _nice_length(span: float) -> float:
    target = span / 5.0
    exp = 10 ** math.floor(math.log10(target)) if target > 0 else 1.0
    for m in (1, 2, 5, 10):
        if m * exp >= target:
            return m * exp
    return 10 * exp


def draw_scale_bar(ax: Axes) -> tuple:
    """A scale bar in a white box in the lower left corner; returns (artist, length [m])."""
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    x0, x1 = ax.get_xlim()
    length = _nice_length(x1 - x0)
    bar = AnchoredSizeBar(ax.transData, length, f"{length:g} m", "lower left", pad=0.4, borderpad=0.6,
                          sep=4, frameon=True, size_vertical=0.012 * (ax.get_ylim()[1] - ax.get_ylim()[0]),
                          fontproperties={"size": 8})
    ax.add_artist(bar)
    return bar, length


def draw_north_arrow(ax: Axes) -> FancyArrow:
    """An arrow pointing up (+y, the global frame's 'north') in the upper right corner."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    size = 0.07 * (y1 - y0)
    x, y = x1 - 0.05 * (x1 - x0), y1 - 0.05 * (y1 - y0) - size
    arrow = FancyArrow(x, y, 0, size, width=0.012 * (x1 - x0), head_width=0.03 * (x1 - x0),
                       head_length=0.3 * size, length_includes_head=True, color="k")
    ax.add_patch(arrow)
    ax.annotate("+y", (x, y - 0.03 * (y1 - y0)), ha="center", va="top", fontsize=8)
    return arrow


def frame_axes(ax: Axes, points: np.ndarray, margin: float = 0.08, box_aspect: float | None = None) -> None:
    """Equal axes in metres around ``points`` with a margin.

    The limits are widened to the axes' own width-to-height ratio (``box_aspect``, measured from
    the figure if not given), so equal scaling needs no further change of limits.
    """
    pts = np.asarray(points)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = margin * max(float(np.max(hi - lo)), 1.0)
    lo, hi = lo - pad, hi + pad
    if box_aspect is None:
        fig = ax.figure
        pos = ax.get_position()
        w, h = fig.get_size_inches()
        box_aspect = (pos.width * w) / max(pos.height * h, 1e-9)
    (cx, cy), (dx, dy) = (lo + hi) / 2.0, hi - lo
    if dx / dy < box_aspect:
        dx = dy * box_aspect
    else:
        dy = dx / box_aspect
    ax.set_xlim(cx - dx / 2, cx + dx / 2)
    ax.set_ylim(cy - dy / 2, cy + dy / 2)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.3, color="0.85")
    for axis in (ax.xaxis, ax.yaxis):  # at most six ticks a side: each is an artist, and the scale bar gives the size
        axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))


#: how an impact frame draws a vehicle: its outline as deformed then (solid, lightly filled), its
#: undeformed outline at the same pose (dashed) and the crushed region between them (hatched),
#: each in the vehicle's colour; the deformed outlines meet at the interface and never overlap,
#: so the picture does not read as the cars passing through each other
CRUSH_HATCH = "////"
UNDEFORMED_STYLE = (0, (3.0, 2.0))


def draw_impact_frame(ax: Axes, result: dict, impact: dict, frame: dict, *, path_upto: bool = True) -> dict:
    """One instant of an impact (the paper's Fig. 7): each vehicle as deformed then (solid outline,
    light fill), its undeformed outline at the same pose (dashed) and its crushed region hatched
    (:data:`CRUSH_HATCH`) in its colour; the interface, the impact point and the normal.

    Returns ``{"outlines": {id: Polygon}, "undeformed": {id: Polygon}, "crushed": {id: [Polygon]}}``.
    """
    out: dict = {"outlines": {}, "crushed": {}, "undeformed": {}}
    for vid, outline in frame["outlines"].items():
        if vid in result["vehicles"]:
            color = vehicle_color(result, vid)
            x, y, h = frame["poses"][vid]
            history = result["vehicles"][vid].get("outline_history")
            if history:
                out["undeformed"][vid] = draw_outline(ax, world_outline(history[0][1], x, y, h), color=color, lw=0.7,
                                                      ls=UNDEFORMED_STYLE, zorder=1)
            # outline in body axes at this instant, for the crushed region
            body = _to_body(np.asarray(outline), x, y, h)
            for ring in crushed_region_at(result, vid, body, (x, y, h)):
                patch = PolygonPatch(ring, closed=True, facecolor="none", edgecolor=color, lw=0.0, hatch=CRUSH_HATCH,
                                     zorder=2)
                ax.add_patch(patch)
                out["crushed"].setdefault(vid, []).append(patch)
            out["outlines"][vid] = draw_outline(ax, outline, color=color, lw=1.3, fill=0.12, zorder=3)
        else:
            out["outlines"][vid] = ax.add_patch(PolygonPatch(np.asarray(outline), closed=True, facecolor="0.6",
                                                             edgecolor="0.2", lw=0.8))
    for line in frame.get("interfaces") or []:
        line = np.asarray(line)
        ax.plot(line[:, 0], line[:, 1], color="k", lw=1.0, zorder=4)
    if path_upto:
        pts = np.asarray([p[1:] for p in impact["impact_point_path"] if p[0] <= frame["t"] + 1e-12])
        if len(pts):
            ax.plot(pts[:, 0], pts[:, 1], color="0.3", lw=0.8, ls=":", zorder=4)
    if frame.get("point") is not None:
        px, py = frame["point"]
        ax.plot([px], [py], marker="o", color="k", ms=4, zorder=5)
        if frame.get("plane_deg") is not None:
            r = math.radians(frame["plane_deg"])
            n = (math.sin(r), -math.cos(r))  # the normal, from the first vehicle of the pair into the second
            size = 0.6
            ax.add_patch(FancyArrow(px, py, size * n[0], size * n[1], width=0.02, head_width=0.1, head_length=0.12,
                                    length_includes_head=True, color="k", zorder=5))
    return out


def _to_body(outline: np.ndarray, x: float, y: float, heading_deg: float) -> np.ndarray:
    h = math.radians(heading_deg)
    c, s = math.cos(h), math.sin(h)
    d = outline - np.array([x, y])
    return np.column_stack((c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]))
