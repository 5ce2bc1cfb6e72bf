"""``recon run SCENE --out DIR``: simulate a scene, write ``DIR/result.json`` (and the CSV files and
pictures) and print what happened.
"""

from __future__ import annotations

import argparse
import math

from recon.cli.flags import add_impact_model
from recon.errors import ReconError
from recon.plumbing.terminal import held_warnings, warning_line
from recon.units import OUTPUT_UNITS, heading_text

__all__ = ["add_parser", "run", "summary_lines", "recorder_lines"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``recon run``."""
    p = sub.add_parser("run", help="simulate a scene and write DIR/result.json")
    p.add_argument("scene", help="scene file (TOML)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    add_impact_model(p)
    p.add_argument("--dt-impact", type=float, metavar="S", help="impact time step in seconds (default: the scene's)")
    p.add_argument("--tire-model", metavar="T", help="tire model for every vehicle (default: each vehicle's tire_model)")
    p.add_argument("--no-pictures", action="store_true",
                   help="write result.json and trajectories.csv only (no PNGs: matplotlib is not loaded)")
    p.add_argument("--units", choices=tuple(OUTPUT_UNITS), default="si",
                   help="speed unit of the printed summary, of the pictures and of trajectories.csv (whose columns "
                        "then carry it, e.g. vx_kmh): si (m/s, the default), kmh or mph; result.json is always SI")


def run(args: argparse.Namespace) -> int:
    """Simulate, write DIR/result.json (and the CSV files and pictures), print the summary."""
    from recon.scene import load_scene

    with held_warnings():  # a scene at fault is one line: its error, not a library's warning before it
        scene = load_scene(args.scene)
    if args.dt_impact is not None and not (math.isfinite(args.dt_impact) and 0.0 < args.dt_impact <= 0.05):
        raise ReconError(f"--dt-impact: must be in (0, 0.05] s, got {args.dt_impact}")
    painter = None
    if not args.no_pictures:  # the pictures' process starts matplotlib while this one simulates
        from recon.presentation.pictures.painter import start_painter

        painter = start_painter()
    try:
        from recon.simulation.compiled import skip_blas_probe

        skip_blas_probe()  # this process is the command's own: numba starts without scipy.linalg
        from recon.result.run import simulate

        result = simulate(scene, impact_model=args.impact_model, dt_impact=args.dt_impact,
                          tire_model=args.tire_model)
        path = result.save(args.out, units=args.units, pictures=not args.no_pictures, painter=painter)
    finally:
        if painter is not None:
            painter.close()
    if args.no_pictures:  # an earlier run's pictures would not show this result
        for name in ("trajectories.png", "impact.png", "timeline.png", "edr.png"):
            (path.parent / name).unlink(missing_ok=True)
    pictures = "" if args.no_pictures else \
        f", trajectories.png{', impact.png' if result.impacts else ''}, timeline.png" + \
        (", edr.png" if any(e.kind == "edr" for e in scene.evidence) else "")
    print(f"wrote {path} (and trajectories.csv, timeline.csv{pictures})")
    data = result.to_dict()
    for line in summary_lines(data, args.units):
        print(line)
    for line in recorder_lines(data, scene.evidence, args.units):
        print(line)
    for warning in result.warnings:
        warning_line(warning)
    return 0


def summary_lines(data: dict, units: str = "si") -> list[str]:
    """What ``recon run`` prints about a result: each impact, then each vehicle's end state.

    Speeds in the unit system ``units`` (:data:`recon.units.OUTPUT_UNITS`), everything else SI.
    An obstacle in an impact is named as one, never given a vehicle's velocities.
    """
    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    lines = []
    for impact in data["impacts"]:
        a, b = impact["pair"]
        lines.append(f"impact {a}-{b} ({impact['model']}): t = {_num(impact['t_start'], '.3f')}-"
                     f"{_num(impact['t_end'], '.3f')} s, {impact['steps']} steps, ended by {impact['ended_by']}, "
                     f"{_num(impact['energy_dissipated'] / 1e3, '.1f')} kJ dissipated")
        if impact.get("closing_speed") is not None:
            e = impact.get("effective_restitution")
            lines.append(f"  at the impact point: closing {_num(impact['closing_speed'] / per, '.1f')} {unit}, "
                         f"separation {_num(impact['separation_speed'] / per, '.1f')} {unit}"
                         + (f", effective restitution {_num(e, '.2f')}" if e is not None else ""))
        for vid in impact["pair"]:
            crushed = _num(impact["crushed_area"].get(vid, 0.0), ".4f")
            deepest = impact.get("crushed_area_max", {}).get(vid)
            if deepest is not None and _num(deepest, ".4f") != crushed:  # it sprang back
                crushed += f" m^2 residual ({_num(deepest, '.4f')} at its deepest)"
            else:
                crushed += " m^2"
            if vid not in data["vehicles"]:
                obstacle = data.get("obstacles", {}).get(vid, {})
                k = obstacle.get("stiffness")
                kind = obstacle.get("kind", "obstacle")
                lines.append(f"  {vid}: rigid obstacle ({kind})" if k is None or not math.isfinite(k) else
                             f"  {vid}: obstacle ({kind}, k = {k:.4g} N/m^2), crushed {crushed}")
                continue
            post = impact["post"][vid]
            lines.append(f"  {vid}: post vx {_num(post['vx'] / per, '+.3f')} {unit}, "
                         f"vy {_num(post['vy'] / per, '+.3f')} {unit}, "
                         f"yaw rate {_num(post['yaw_rate_deg_s'], '+.2f')} deg/s, "
                         f"delta-v {_num(impact['delta_v'][vid] / per, '.3f')} {unit}, crushed {crushed}")
            report = _report_line(impact, vid, unit, per)
            if report:
                lines.append(report)
    if not data["impacts"]:
        lines.append("no impact happened within the simulated duration")
    for weld in data.get("engaged", []):
        if not weld.get("formed"):
            continue  # (a warning says so)
        held = (f"broke at t = {_num(weld['t_broken'], '.3f')} s ({_num(weld['broken_force'] / 1e3, '.1f')} kN > "
                f"release_force {_num(weld['release_force'] / 1e3, '.1f')} kN)" if weld.get("broken") else
                "held to the end")
        lines.append(f"engaged {'-'.join(weld['vehicles'])}: welded at t = {_num(weld['t_formed'], '.3f')} s, {held}; "
                     f"largest force {_num(weld['peak_force'] / 1e3, '.1f')} kN")
    for hitch in data.get("hitches", []):
        held = (f"broke at t = {_num(hitch['t_break'], '.3f')} s (release_force "
                f"{_num(hitch['release_force'] / 1e3, '.1f')} kN)" if hitch.get("broke") else "held to the end")
        final = hitch["samples"][-1][1] if hitch.get("samples") else 0.0
        lines.append(f"coupling {hitch['towing']}-{hitch['towed']}: articulation peak "
                     f"{_num(hitch['peak_articulation_deg'], '.1f')} deg at t = {_num(hitch['t_peak_articulation'], '.2f')} s "
                     f"(stop {_num(hitch['articulation_limit_deg'], '.0f')} deg), {_num(final, '+.1f')} deg at the end; "
                     f"largest force {_num(hitch['peak_force'] / 1e3, '.1f')} kN at t = "
                     f"{_num(hitch['t_peak_force'], '.3f')} s; {held}")
    for vid, vehicle in data["vehicles"].items():
        f = vehicle["final"]
        speed = _num(math.hypot(f["vx"], f["vy"]) / per, ".2f")
        state = "at rest" if f.get("at_rest") else f"moving at {speed} {unit}"
        lines.append(f"{vid}: t = {_num(f['t'], '.2f')} s at ({_num(f['x'], '.2f')}, {_num(f['y'], '.2f')}) m, "
                     f"heading {heading_text(f['heading_deg'])} deg, {state}")
    return lines


def recorder_lines(data: dict, evidence, units: str = "si") -> list[str]:  # type: ignore[no-untyped-def]
    """What ``recon run`` prints of each event data recorder of the scene's evidence: its samples
    beside the run's recorder, and the residuals (:func:`recon.analysis.residuals.recorder_comparison`)."""
    from recon.analysis.residuals import recorder_comparison

    unit, per, _ = OUTPUT_UNITS[units]["speed"]
    lines = []
    for e in evidence:
        if e.kind != "edr":
            continue
        rec = e.recorder
        files = ", ".join(f.path for f in (rec.precrash, rec.pulse) if f is not None)
        c = recorder_comparison(data, e)
        lines.append(f"recorder of {e.vehicle} ({files}):")
        p = c["precrash"]
        if p is not None:
            lines.append(f"  pre-crash, {len(p['time'])} samples {_num(p['offset'], '+.3f')} s off their nominal times "
                         f"({p['how']}); time zero {_num(rec.time_offset, '+.3f')} s after first contact")
            lines.append(f"    speeds in {unit}" + ("; steering-wheel angle in deg, to the left positive"
                                                    if p["recorded_steering"] is not None else ""))
            head = f"    {'t [s]':>6} {'run t [s]':>10} {'recorded':>9} {'the run':>8}"
            if p["recorded_brake"] is not None:
                head += f"  {'brake rec/run':>13}"
            if p["recorded_steering"] is not None:
                head += f"  {'steering rec/run':>16}"
            lines.append(head)
            for k, tau in enumerate(p["time"]):
                row = (f"    {_num(tau, '+.2f'):>6} {_num(p['run_time'][k], '+.3f'):>10} "
                       f"{_num(p['recorded_speed'][k] / per, '.1f'):>9} {_num(p['simulated_speed'][k] / per, '.1f'):>8}")
                if p["recorded_brake"] is not None:
                    on = ("on" if p["recorded_brake"][k] else "off", "on" if p["simulated_brake"][k] else "off")
                    row += f"  {on[0] + '/' + on[1] + ('' if on[0] == on[1] else ' <-'):>13}"
                if p["recorded_steering"] is not None:
                    steer = f"{_num(p['recorded_steering'][k], '+.0f')}/{_num(p['simulated_steering'][k], '+.1f')}"
                    row += f"  {steer:>16}"
                lines.append(row)
            lines.append(f"  at first contact the run's recorder reads {_num(p['speed_at_contact'] / per, '.1f')} {unit}")
        q = c["pulse"]
        if q is not None:
            ends = "is still going at the last sample (truncated)" if q["truncated"] else \
                f"ends {_num(q['end_of_event'] * 1e3, '.0f')} ms after time zero"
            lines.append(f"  pulse at ({rec.module[0]:g}, {rec.module[1]:g}) m: maximum delta-V "
                         f"{_num(q['max_recorded'] / per, '.1f')} {unit} recorded ({_num(q['max_time_recorded'] * 1e3, '.0f')} ms), "
                         f"{_num(q['max_simulated'] / per, '.1f')} {unit} the run ({_num(q['max_time_simulated'] * 1e3, '.0f')} ms); "
                         f"the run's pulse {ends}")
        parts = []
        for r in c["entries"]:
            name = r["label"].split(".edr.", 1)[1]
            if name == "precrash_offset":
                continue
            value = r["residual"]
            shown = f"{_num(value / per, '+.2f')} {unit}" if r["unit"] == "m/s" else \
                (f"{_num(value * 1e3, '+.0f')} ms" if r["unit"] == "s" else f"{_num(value, '+.2f')} {r['unit']}")
            parts.append(f"{name} {shown} ({'met' if r['met'] else 'NOT met'})")
        lines.append("  residuals: " + ", ".join(parts))
    return lines


def _report_line(impact: dict, vid: str, unit: str, per: float) -> str:
    """``    delta-v 29.2 km/h (long -27.5, lat +9.9); PDOF 20 deg (1 o'clock); EES 24.5 km/h; ...``"""
    parts = []
    vector = impact.get("delta_v_vector", {}).get(vid)
    if vector is not None:
        parts.append(f"delta-v {_num(math.hypot(*vector) / per, '.1f')} {unit} (longitudinal "
                     f"{_num(vector[0] / per, '+.1f')}, lateral {_num(vector[1] / per, '+.1f')})")
    pdof = impact.get("pdof_deg", {}).get(vid)
    if pdof is not None:
        parts.append(f"PDOF {_num(pdof, '.0f')} deg ({impact['clock'][vid]} o'clock)")
    ees = impact.get("ees", {}).get(vid)
    if ees is not None:
        parts.append(f"EES {_num(ees / per, '.1f')} {unit}")
    peak, mean = (impact.get(k, {}).get(vid) for k in ("peak_acceleration_g", "mean_acceleration_g"))
    if peak is not None and mean is not None:
        parts.append(f"acceleration peak {_num(peak, '.1f')} g, mean {_num(mean, '.1f')} g")
    return "    " + "; ".join(parts) if parts else ""


def _num(value: float, spec: str) -> str:
    """``format(value, spec)``, without a minus sign on a number that rounds to zero (-0.000)."""
    text = format(value, spec)
    return format(0.0, spec) if float(text) == 0.0 else text
