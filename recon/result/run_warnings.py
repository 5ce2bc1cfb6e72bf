"""Warnings about a finished run: what a reconstructionist must not take at face value.

Each function takes plain numbers of the run (no pymunk) and returns one-line strings for
``result.json``'s ``warnings`` (the command line prints each on standard error). A warning never
stops a run.

* :func:`run_warnings` -- all of them for one run, in this order: the scene's own
  (``Scene.warnings``, implausible inputs found by the loader), no impact at all, impacts cut
  short, engaged pairs never welded, crush beyond half a footprint, vehicles still moving at the end.
* :func:`no_impact` -- a scene with bodies that could collide (two vehicles, or a vehicle and
  an obstacle) in which none touched before the run ended: the case recon was asked about did
  not happen (a speed, a position or a heading is off, or ``duration`` is too short).
* :func:`impacts_cut_short` -- an impact ended by ``max_duration`` or by the end of the run.
* :func:`never_engaged` -- an ``[[engaged]]`` pair whose weld never formed (they never collided,
  or their impact never ended its compression): they moved as two bodies.
* :func:`still_moving` -- a vehicle not at rest when the run stopped at ``duration``: its end
  position is not a rest position.
* :func:`crushed_beyond_footprint` -- a vehicle that lost more than half its plan area to crush:
  the bodies went through each other, which a real collision does not do (typically a
  stiffness written in kN/m^2, the paper's unit, where recon reads N/m^2).
* :func:`crushed_past_cg` -- a vehicle whose crush reached past its CG: the CG is no longer
  inside its own crushed outline, or ends inside an obstacle. The linear-plastic crush (Eq. 6)
  of a contact of width w stops a closing speed v after a depth ``v sqrt(m / (K w))``: a rigid
  pole of 0.3 m at 27 m/s needs about 3 m, deeper than half a car, and a soft wall may be
  crushed through. The model then carries the CG through the obstacle's place; it did not
  miss the obstacle, but what it shows after the impact is not a car's motion.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

__all__ = ["run_warnings", "no_impact", "NO_IMPACT", "impacts_cut_short", "never_engaged", "still_moving", "crushed_beyond_footprint", "crushed_past_cg",
           "CRUSHED_FOOTPRINT_SHARE", "PAST_CG"]

#: a vehicle whose crushed area exceeds this share of its footprint gets a warning
CRUSHED_FOOTPRINT_SHARE = 0.5
#: the words that begin the reason of :func:`crushed_past_cg`'s warning, after ``"ID: "``
#: (recon.testing.laws looks for them)
PAST_CG = "the crush reached past its CG"
#: the words that begin :func:`no_impact`'s warning
NO_IMPACT = "no impact happened within the duration"


def run_warnings(scene: Any, impacts: Sequence[Any], vehicles: Mapping[str, Any], outlines: Mapping[str, Any], *,
                 duration: float, end_is_rest: bool = True, obstacles: Mapping[str, Any] | None = None,
                 engaged: Sequence[Mapping[str, Any]] = ()) -> list[str]:
    """Every warning of a run (see the module doc), one line each.

    ``impacts`` are :class:`recon.result.record.ImpactResult` (or anything with ``pair``, ``t_start``,
    ``ended_by`` and ``crushed_area``), ``vehicles`` maps ids to objects with a ``final`` dict
    (and an ``outline_final``, body axes, for :func:`crushed_past_cg`), ``outlines`` maps vehicle
    ids to their undeformed outlines (body axes, ``(n, 2)``), ``obstacles`` obstacle ids to their
    final outlines (global frame). ``end_is_rest=False`` (a run stopped after its impacts on
    purpose) skips :func:`still_moving`.
    """
    from recon.geometry.outline import signed_area

    footprints = {vid: abs(signed_area(outline)) for vid, outline in outlines.items()}
    out = [one for w in getattr(scene, "warnings", ()) if (one := " ".join(str(w).split()))]
    # a combination (a tractor and what it tows) is one body that could strike: its towed vehicles do not count
    units = [v for v in getattr(scene, "vehicles", ()) if getattr(v, "hitch", None) is None]
    out += no_impact(impacts, len(units), len(getattr(scene, "obstacles", ())), duration)
    out += impacts_cut_short(impacts)
    out += never_engaged(engaged, impacts, duration)
    out += crushed_beyond_footprint(((vid, a) for i in impacts for vid, a in i.crushed_area.items()), footprints)
    finals = {vid: v for vid, v in vehicles.items() if getattr(v, "outline_final", None) is not None}
    out += crushed_past_cg({vid: v.outline_final for vid, v in finals.items()},
                           {vid: (v.final["x"], v.final["y"]) for vid, v in finals.items()}, obstacles or {})
    if end_is_rest:
        out += still_moving({vid: v.final for vid, v in vehicles.items()}, duration)
    return out


def no_impact(impacts: Sequence[Any], vehicles: int, obstacles: int, duration: float) -> list[str]:
    """The warning that nothing collided, when something could have: at least two vehicles (a
    combination counts as one), or a vehicle and an obstacle, and no impact record.

    >>> no_impact([], 2, 0, 3.0)
    ['no impact happened within the duration (3 s): no two bodies touched; check the speeds, positions and headings, or raise [simulation] duration']
    >>> no_impact([], 1, 0, 3.0)
    []
    """
    if impacts or vehicles + obstacles < 2 or vehicles < 1:
        return []
    return [f"{NO_IMPACT} ({duration:g} s): no two bodies touched; check the speeds, positions and headings, "
            f"or raise [simulation] duration"]


def impacts_cut_short(impacts: Sequence[Any]) -> list[str]:
    """One warning per impact that neither separated nor came to a resting contact."""
    return [f"impact {i.pair[0]}-{i.pair[1]} at t = {i.t_start:.4f} s ended by {i.ended_by}"
            for i in impacts if i.ended_by not in ("separation", "resting", "engaged")]


def never_engaged(engaged: Sequence[Mapping[str, Any]], impacts: Sequence[Any], duration: float) -> list[str]:
    """One warning per ``[[engaged]]`` pair whose weld never formed: they never collided (a slow
    touch, closing under 1 m/s, is no impact), or their first impact never ended its compression.

    ``engaged`` are result.json's ``engaged`` entries (``{vehicles, formed, ...}``).

    >>> never_engaged([{"vehicles": ["a", "b"], "formed": False}], [], 3.0)
    ['engaged pair a-b never collided within the duration (3 s): no weld formed, they moved as two bodies']
    """
    out = []
    for e in engaged:
        if e.get("formed"):
            continue
        a, b = e["vehicles"]
        hit = next((i for i in impacts if set(i.pair) == {a, b}), None)
        if hit is None:
            out.append(f"engaged pair {a}-{b} never collided within the duration ({duration:g} s): no weld formed, "
                       f"they moved as two bodies")
        else:
            out.append(f"engaged pair {a}-{b}: their impact at t = {hit.t_start:.4f} s ended by {hit.ended_by} before "
                       f"its compression ended: no weld formed, they moved as two bodies")
    return out


def still_moving(finals: Mapping[str, Mapping[str, float]], duration: float) -> list[str]:
    """One warning per vehicle whose ``final`` state is not ``at_rest``.

    ``finals`` maps a vehicle id to its final state ``{t, vx, vy, yaw_rate_deg_s, at_rest}``
    (SI, as in result.json).
    """
    out = []
    for vid, f in finals.items():
        if f.get("at_rest", False):
            continue
        speed = math.hypot(f["vx"], f["vy"])
        yaw = f["yaw_rate_deg_s"]
        motion = f"{speed:.2f} m/s" + (f", yaw rate {yaw:+.1f} deg/s" if abs(yaw) >= 0.05 else "")
        out.append(f"{vid} is still moving ({motion}) when the run stops at duration = {duration:g} s: "
                   f"its end position is not a rest position (raise [simulation] duration)")
    return out


def crushed_beyond_footprint(crushed: Iterable[tuple[str, float]], footprints: Mapping[str, float],
                             share: float = CRUSHED_FOOTPRINT_SHARE) -> list[str]:
    """One warning per vehicle whose total crushed area is above ``share`` of its footprint.

    ``crushed`` gives ``(vehicle id, crushed area [m^2])`` of every impact the vehicle had (they
    add up: the crush accumulates on the deformed outline); ``footprints`` maps each vehicle id
    to the area [m^2] of its undeformed outline. Ids not in ``footprints`` (obstacles) are skipped.
    """
    total: dict[str, float] = {}
    for vid, area in crushed:
        if vid in footprints:
            total[vid] = total.get(vid, 0.0) + float(area)
    out = []
    for vid in sorted(total):
        area, footprint = total[vid], footprints[vid]
        if footprint > 0.0 and area > share * footprint:
            out.append(f"{vid}: crushed area {area:.2f} m^2 is more than half its footprint ({footprint:.2f} m^2): "
                       f"the bodies went through each other; is the stiffness in N/m^2 (350 kN/m^2 is 350e3)?")
    return out


def crushed_past_cg(final_outlines: Mapping[str, Any], final_positions: Mapping[str, tuple[float, float]],
                    obstacles: Mapping[str, Any]) -> list[str]:
    """One warning per vehicle whose crush reached past its CG (see the module doc).

    ``final_outlines`` maps a vehicle id to its crushed outline in its body axes (CG at the
    origin), ``final_positions`` to its final CG ``(x, y)``, ``obstacles`` an obstacle id to its
    final (crushed) outline in the global frame. Warned: a CG outside the vehicle's own final
    outline (nothing of the vehicle is left at its CG), or a final CG inside an obstacle. An
    outline smaller than the smallest overlap recon sees as contact (``MIN_OVERLAP_AREA``)
    counts as nothing left.
    """
    import shapely

    from recon.simulation.impact.contact import MIN_OVERLAP_AREA

    def polygon(ring: Any) -> shapely.Polygon:
        ring = [tuple(map(float, p)) for p in ring]
        shape = shapely.Polygon(ring) if len(ring) >= 3 else shapely.Polygon()
        return shape if shape.is_valid else shape.buffer(0)

    hosts_of = {oid: polygon(ring) for oid, ring in obstacles.items()}
    out = []
    for vid in sorted(final_outlines):
        own = polygon(final_outlines[vid])
        x, y = (float(v) for v in final_positions[vid])
        hosts = [oid for oid in sorted(hosts_of) if hosts_of[oid].contains(shapely.Point(x, y))]
        kept = own.area >= MIN_OVERLAP_AREA and own.contains(shapely.Point(0.0, 0.0))
        if kept and not hosts:
            continue
        seen = []
        if own.area < MIN_OVERLAP_AREA:  # less than any overlap recon sees: it can touch nothing
            seen.append(f"nothing is left of its outline, {own.area:.2g} m^2")
        elif not kept:
            seen.append("its CG is no longer inside its crushed outline")
        if hosts:
            seen.append("its CG ends inside obstacle " + ", ".join(repr(h) for h in hosts))
        out.append(f"{vid}: {PAST_CG} ({'; '.join(seen)}): at this closing speed the linear-plastic crush, about "
                   f"v sqrt(m / (K w)) deep for a contact w wide, goes deeper than the vehicle reaches behind its CG "
                   f"(a narrow pole, a soft wall, a light or short body); its motion after the impact is not a car's")
    return out
