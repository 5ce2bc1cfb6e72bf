"""The animation of a run in a report: an inline SVG plan to scale, a time slider and a small script.

The frames are the result's own data: each vehicle's trajectory rows ``[t, x, y, heading_deg]``
and its outline history (the deformed outline in body axes from each time it changed), the
obstacles and the friction zones. The script places each outline at the pose of the first
trajectory row at or after the slider's time, as the pictures do (:func:`recon.presentation.pictures.data.state_at`),
and traces each CG path up to it. No library, no network: about sixty lines of plain JavaScript.
SVG y points down, so every y is negated (the plan keeps +y up).
"""

from __future__ import annotations

import json
import math

import numpy as np

from recon.presentation.report.html import esc

__all__ = ["animation_html", "ANIMATION_SCRIPT", "key_frames_html", "key_frame_times", "KEY_FRAMES"]


def _r(value: float, digits: int = 3) -> float:
    return round(float(value), digits)


def _times(result: dict) -> list[float]:
    """The slider's times: the output grid from the run's start to its end (at most 1500 steps)."""
    t0 = min(v["trajectory"][0][0] for v in result["vehicles"].values())
    t1 = max(v["final"]["t"] for v in result["vehicles"].values())
    step = float(result.get("settings", {}).get("output_interval") or 0.01)
    n = int(math.floor((t1 - t0) / step + 1e-9))
    if n > 1500:
        step = (t1 - t0) / 1500
        n = 1500
    times = [_r(t0 + k * step, 4) for k in range(n + 1)]
    if times[-1] < t1 - 1e-9:
        times.append(_r(t1, 4))
    return times


def animation_data(result: dict) -> dict:
    """The data the script needs, rounded to the millimetre and the millisecond."""
    from recon.presentation.pictures.draw import vehicle_color

    vehicles = []
    for vid in sorted(result["vehicles"]):
        v = result["vehicles"][vid]
        rows = [[_r(r[0], 4), _r(r[1]), _r(r[2]), _r(r[3], 2)] for r in v["trajectory"]]
        history = v.get("outline_history") or [[rows[0][0], v["outline_final"]]]
        outlines = [[_r(t, 4), [[_r(x), _r(y)] for x, y in o]] for t, o in history]
        length = float(np.ptp(np.asarray(v["outline_final"], dtype=float)[:, 0])) or 4.0
        vehicles.append({"id": vid, "color": vehicle_color(result, vid), "rows": rows, "outlines": outlines,
                         "mark": _r(0.35 * length), "rest": bool(v["final"].get("at_rest", False)),
                         "points": _marks(result, vid)})
    first = result.get("first_contact") or {}
    return {"times": _times(result), "vehicles": vehicles,
            "start": first.get("t") if first.get("t") is not None else None}


def _marks(result: dict, vid: str) -> list:
    """Body-axes points drawn as dots with a vehicle: its wheels when result.json lists its axles (a
    vehicle of many axles or of a combination), and each coupling point it tows by."""
    v = result["vehicles"][vid]
    out = [[_r(a["x"]), _r(side * 0.5 * a["track"])] for a in v.get("axles") or [] for side in (1.0, -1.0)]
    out += [[_r(h["at"][0]), _r(h["at"][1])] for h in result.get("hitches") or [] if h["towing"] == vid]
    return out


def _points(pts) -> str:  # type: ignore[no-untyped-def]
    return " ".join(f"{_r(x)},{_r(-y)}" for x, y in pts)


def _view(result: dict) -> tuple[float, float, float, float]:
    from recon.presentation.pictures.figures import plan_extent

    pts = plan_extent(result)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.06 * max(float(np.max(hi - lo)), 4.0)
    lo, hi = lo - pad, hi + pad
    w, h = float(hi[0] - lo[0]), float(hi[1] - lo[1])
    aspect = min(max(w / h, 1.0), 1.8)  # the plan's own shape, between square and wide
    if w / h < aspect:
        lo[0], w = lo[0] - (aspect * h - w) / 2, aspect * h
    else:
        lo[1], h = lo[1] - (w / aspect - h) / 2, w / aspect
    return float(lo[0]), float(-(lo[1] + h)), w, h


def _static_layers(result: dict, x0: float, y0: float, w: float, h: float) -> list[str]:
    """What does not move: the friction zones, the obstacles, each CG path faint, the scale bar."""
    from recon.presentation.pictures.draw import _nice_length, vehicle_color

    unit = w / 1000.0  # one thousandth of the width: strokes and text scale with the plan
    parts = []
    for z in (result.get("road") or {}).get("zones") or []:
        c = np.asarray(z["polygon"], dtype=float).mean(axis=0)
        parts.append(f'<polygon class="zone" points="{_points(z["polygon"])}" fill="#f3e9c6" stroke="#b8a25a" '
                     f'stroke-width="{_r(unit)}"/><text x="{_r(c[0])}" y="{_r(-c[1])}" font-size="{_r(16 * unit)}" '
                     f'fill="#6b5a1e" text-anchor="middle">{esc(z.get("name") or "zone")} μ {z["mu"]:g}</text>')
    for oid, o in sorted((result.get("obstacles") or {}).items()):
        pts = np.asarray(o["outline_final"], dtype=float)
        c = pts.mean(axis=0)
        parts.append(f'<polygon class="obstacle" points="{_points(pts)}" fill="#999" stroke="#333" '
                     f'stroke-width="{_r(2 * unit)}"><title>{esc(oid)}</title></polygon>')
        if float(np.max(np.ptp(pts, axis=0))) < 10 * unit:  # a pole: at a visible minimum size
            parts.append(f'<circle class="obstacle-mark" cx="{_r(c[0])}" cy="{_r(-c[1])}" r="{_r(5 * unit)}" '
                         f'fill="#777" stroke="#222" stroke-width="{_r(1.5 * unit)}"/>')
        parts.append(f'<text x="{_r(c[0] + 8 * unit)}" y="{_r(-c[1] - 8 * unit)}" font-size="{_r(16 * unit)}" '
                     f'fill="#333">{esc(oid)}</text>')
    for vid in sorted(result["vehicles"]):
        tr = result["vehicles"][vid]["trajectory"]
        color = vehicle_color(result, vid)
        parts.append(f'<polyline points="{_points([(r[1], r[2]) for r in tr])}" fill="none" stroke="{color}" '
                     f'stroke-opacity="0.25" stroke-width="{_r(1.5 * unit)}"/>')
    bar = _nice_length(w)
    bx, by = x0 + 30 * unit, y0 + h - 30 * unit
    parts.append(f'<g class="scale"><line x1="{_r(bx)}" y1="{_r(by)}" x2="{_r(bx + bar)}" y2="{_r(by)}" stroke="#000" '
                 f'stroke-width="{_r(4 * unit)}"/><text x="{_r(bx)}" y="{_r(by - 10 * unit)}" '
                 f'font-size="{_r(20 * unit)}">{bar:g} m</text></g>')
    return parts


def animation_html(result: dict) -> str:
    """The SVG, the player and the frame data (the script is :data:`ANIMATION_SCRIPT`)."""
    from recon.presentation.pictures.draw import vehicle_color

    x0, y0, w, h = _view(result)
    unit = w / 1000.0
    parts = [f'<svg class="anim" id="anim" viewBox="{_r(x0)} {_r(y0)} {_r(w)} {_r(h)}" role="img">'
             f"<title>animation of the run</title>"]
    parts += _static_layers(result, x0, y0, w, h)
    for vid in sorted(result["vehicles"]):
        color = vehicle_color(result, vid)
        parts.append(f'<polyline class="trace" data-vehicle="{esc(vid)}" points="" fill="none" stroke="{color}" '
                     f'stroke-width="{_r(2.5 * unit)}"/>'
                     f'<polygon class="body" data-vehicle="{esc(vid)}" points="" fill="{color}" fill-opacity="0.35" '
                     f'stroke="{color}" stroke-width="{_r(2.5 * unit)}"/>'
                     f'<line class="front" data-vehicle="{esc(vid)}" stroke="{color}" stroke-width="{_r(2.5 * unit)}"/>'
                     f'<text class="label" data-vehicle="{esc(vid)}" font-size="{_r(22 * unit)}" fill="{color}" '
                     f'font-weight="bold">{esc(vid)}</text>')
        for k, _ in enumerate(_marks(result, vid)):  # wheels and coupling points, placed by the script
            parts.append(f'<circle class="mark" data-vehicle="{esc(vid)}" data-k="{k}" r="{_r(4 * unit)}" '
                         f'fill="{color}" stroke="#000" stroke-width="{_r(unit)}"/>')
    parts.append(f'<text id="anim-clock" x="{_r(x0 + 30 * unit)}" y="{_r(y0 + 50 * unit)}" font-size="{_r(30 * unit)}">'
                 f"</text></svg>")
    frames = animation_data(result)
    frames["dash"] = f"{_r(10 * unit)} {_r(6 * unit)}"
    data = json.dumps(frames, separators=(",", ":")).replace("</", "<\\/")
    times = frames["times"]
    start = (result.get("first_contact") or {}).get("t")
    k0 = int(np.argmin([abs(t - start) for t in times])) if start is not None else 0
    player = (f'<div class="player"><button type="button" id="anim-play">play</button>'
              f'<input type="range" id="anim-slider" min="0" max="{len(times) - 1}" step="1" value="{k0}" '
              f'aria-label="time"><span id="anim-time"></span></div>')
    return "".join(parts) + player + f'<script type="application/json" id="anim-data">{data}</script>'


#: most key frames printed in place of the animation
KEY_FRAMES = 6


def key_frame_times(result: dict) -> list[tuple[float, str]]:
    """The instants printed in place of the animation, each with what happens then.

    The start of the run, each impact's first contact and separation, the middle of the
    run-out after the last impact and the end (at rest or still moving); without an impact,
    the start, three even steps and the end. Instants closer than 2 % of the run to an earlier
    one are left out, and the middle ones when there are more than :data:`KEY_FRAMES`.
    """
    t0 = min(v["trajectory"][0][0] for v in result["vehicles"].values())
    t1 = max(v["final"]["t"] for v in result["vehicles"].values())
    moving = any(not v["final"].get("at_rest", False) for v in result["vehicles"].values())
    end = "the end: still moving" if moving else "the end: at rest"
    impacts = result.get("impacts") or []
    if impacts:
        many = len(impacts) > 1
        marks = [(t0, "start")]
        for k, i in enumerate(impacts):
            tag = f" {k + 1}" if many else ""
            end = "welded (engaged)" if i.get("engaged") else "separation"
            marks += [(float(i["t_start"]), f"first contact{tag}"), (float(i["t_end"]), f"{end}{tag}")]
        last = max(float(i["t_end"]) for i in impacts)
        marks += [(0.5 * (last + t1), "run-out"), (t1, end)]
    else:
        marks = [(t0 + k * (t1 - t0) / 4, "") for k in range(4)] + [(t1, end)]
        marks[0] = (t0, "start")
    chosen: list[tuple[float, str]] = []
    gap = 0.02 * max(t1 - t0, 1e-9)
    for t, what in sorted(marks, key=lambda m: m[0]):
        if chosen and t - chosen[-1][0] < gap:
            if what.startswith("the end"):  # the end names the last frame
                chosen[-1] = (chosen[-1][0], what)
            continue
        chosen.append((t, what))
    while len(chosen) > KEY_FRAMES:  # keep the start and the end; drop from the middle
        chosen.pop(len(chosen) // 2)
    return chosen


def key_frames_html(result: dict) -> str:
    """The run at :func:`key_frame_times` as a row of static SVG plans, each labelled with its time:
    what the printed page shows of the animation (hidden on screen, where the player is)."""
    from recon.presentation.pictures.data import body_outline_at, state_at, world_outline
    from recon.presentation.pictures.draw import vehicle_color

    x0, y0, w, h = _view(result)
    unit = w / 1000.0
    static = "".join(_static_layers(result, x0, y0, w, h))
    frames = []
    for t, what in key_frame_times(result):
        parts = [f'<svg class="keyframe-plan" viewBox="{_r(x0)} {_r(y0)} {_r(w)} {_r(h)}" role="img">'
                 f"<title>the run at t = {t:+.2f} s</title>", static]
        for vid in sorted(result["vehicles"]):
            v = result["vehicles"][vid]
            color = vehicle_color(result, vid)
            row = state_at(result, vid, t)
            trace = [(r[1], r[2]) for r in v["trajectory"] if r[0] <= row[0] + 1e-9]
            outline = world_outline(body_outline_at(result, vid, row[0]), row[1], row[2], row[3])
            ended = row[0] >= v["trajectory"][-1][0] - 1e-9
            dash = f' stroke-dasharray="{_r(10 * unit)} {_r(6 * unit)}"' if ended and not v["final"].get("at_rest") else ""
            length = float(np.ptp(np.asarray(v["outline_final"], dtype=float)[:, 0])) or 4.0
            hx, hy = math.cos(math.radians(row[3])), math.sin(math.radians(row[3]))
            parts.append(f'<polyline points="{_points(trace)}" fill="none" stroke="{color}" '
                         f'stroke-width="{_r(3 * unit)}"/>'
                         f'<polygon class="body" data-vehicle="{esc(vid)}" points="{_points(outline)}" fill="{color}" '
                         f'fill-opacity="0.35" stroke="{color}" stroke-width="{_r(3 * unit)}"{dash}/>'
                         f'<line x1="{_r(row[1])}" y1="{_r(-row[2])}" x2="{_r(row[1] + 0.35 * length * hx)}" '
                         f'y2="{_r(-(row[2] + 0.35 * length * hy))}" stroke="{color}" stroke-width="{_r(3 * unit)}"/>'
                         f'<text x="{_r(row[1] + 0.2 * length)}" y="{_r(-row[2] - 0.25 * length)}" '
                         f'font-size="{_r(34 * unit)}" fill="{color}" font-weight="bold">{esc(vid)}</text>')
        parts.append("</svg>")
        caption = f"t = {t:+.2f} s" + (f": {esc(what)}" if what else "")
        frames.append(f'<figure class="keyframe" data-t="{_r(t, 4)}">{"".join(parts)}'
                      f"<figcaption>{caption}</figcaption></figure>")
    return f'<div class="keyframes print-only">{"".join(frames)}</div>'


#: the player: place every outline at the slider's time, trace the paths, play and pause
ANIMATION_SCRIPT = r"""
(function () {
  var data = JSON.parse(document.getElementById("anim-data").textContent);
  var slider = document.getElementById("anim-slider"), clock = document.getElementById("anim-clock");
  var readout = document.getElementById("anim-time"), play = document.getElementById("anim-play");
  function at(list, t, key) {            // index of the first entry at or after t (the last beyond the end)
    var lo = 0, hi = list.length - 1;
    if (list[hi][key] < t - 1e-9) return hi;
    while (lo < hi) { var mid = (lo + hi) >> 1; if (list[mid][key] < t - 1e-9) lo = mid + 1; else hi = mid; }
    return lo;
  }
  function outlineAt(v, t) {             // the last outline that changed at or before t
    var k = 0;
    for (var i = 0; i < v.outlines.length; i++) { if (v.outlines[i][0] <= t + 1e-9) k = i; }
    return v.outlines[k][1];
  }
  function pick(name, id) { return document.querySelector("#anim ." + name + "[data-vehicle='" + id + "']"); }
  function show(k) {
    var t = data.times[k];
    data.vehicles.forEach(function (v) {
      var row = v.rows[at(v.rows, t, 0)], h = row[3] * Math.PI / 180, c = Math.cos(h), s = Math.sin(h);
      var pts = outlineAt(v, row[0]).map(function (p) {
        return (row[1] + c * p[0] - s * p[1]).toFixed(3) + "," + (-(row[2] + s * p[0] + c * p[1])).toFixed(3);
      });
      var body = pick("body", v.id), ended = t >= v.rows[v.rows.length - 1][0] - 1e-9;
      body.setAttribute("points", pts.join(" "));
      body.setAttribute("stroke-dasharray", ended && !v.rest ? data.dash : "none");  // still moving at the end
      var front = pick("front", v.id);
      front.setAttribute("x1", row[1]); front.setAttribute("y1", -row[2]);
      front.setAttribute("x2", row[1] + v.mark * c); front.setAttribute("y2", -(row[2] + v.mark * s));
      (v.points || []).forEach(function (p, k) {   // wheels and coupling points, with the body
        var dot = document.querySelector("#anim .mark[data-vehicle='" + v.id + "'][data-k='" + k + "']");
        dot.setAttribute("cx", (row[1] + c * p[0] - s * p[1]).toFixed(3));
        dot.setAttribute("cy", (-(row[2] + s * p[0] + c * p[1])).toFixed(3));
      });
      var label = pick("label", v.id);
      label.setAttribute("x", row[1] + 0.6 * v.mark); label.setAttribute("y", -row[2] - 0.6 * v.mark);
      label.textContent = v.id + (ended ? (v.rest ? " (at rest)" : " (still moving)") : "");
      var trace = [];
      for (var i = 0; i < v.rows.length && v.rows[i][0] <= t + 1e-9; i++) trace.push(v.rows[i][1] + "," + (-v.rows[i][2]));
      pick("trace", v.id).setAttribute("points", trace.join(" "));
    });
    var text = "t = " + (t >= 0 ? "+" : "") + t.toFixed(2) + " s";
    clock.textContent = text; readout.textContent = text;
  }
  var timer = null;
  function stop() { if (timer !== null) { clearInterval(timer); timer = null; play.textContent = "play"; } }
  play.addEventListener("click", function () {
    if (timer !== null) { stop(); return; }
    if (+slider.value >= +slider.max) slider.value = 0;
    play.textContent = "pause";
    var t0 = performance.now(), k0 = +slider.value, step = data.times.length > 1 ? data.times[1] - data.times[0] : 0.01;
    timer = setInterval(function () {
      var k = Math.min(+slider.max, k0 + Math.floor((performance.now() - t0) / 1000 / step));
      slider.value = k; show(k);
      if (k >= +slider.max) stop();
    }, 40);
  });
  slider.addEventListener("input", function () { stop(); show(+slider.value); });
  show(+slider.value);
})();
"""
