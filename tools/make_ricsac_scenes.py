"""Write ``scenes/ricsac/ricsacNN.toml`` from the RICSAC data tables (one scene per staged test).

    python tools/make_ricsac_scenes.py [DATA_DIR] [--out scenes/ricsac]

``DATA_DIR`` (default ``scenes/ricsac/data``, in the project) holds ``vehicles.csv``,
``tests.csv`` and ``separation.csv`` (its README gives the sources of every column). Every
scene gets the same ``[impact]`` table, :data:`IMPACT` below: one global setting for the whole
suite, never a tuning per test (``tests/test_ricsac.py`` checks that the files agree). Each file's
header says how its geometry follows from the tables and which known data problems it meets.

The geometry rules (the same for every test of a configuration):

* Frame: the tables' separation frame, vehicle 1 heading 180 deg (the data's x axis along -v1,
  Vossou's frame); vehicle 2 (struck) at the origin with the tables' heading.
* Front-to-side (60 and 90 deg): ``corner-to-side``, vehicle 1's front-right corner on vehicle
  2's right side (the side that faces vehicle 1's approach), ``angle_deg = 180 - heading_2``.
  At first contact the centre of vehicle 1's front damage (D1 right of its centreline) lies
  beside the centre of vehicle 2's side damage (D2 forward of its CG): the corner's offset is
  ``D2 + (W1/2 - D1) cos(angle_deg - 90)`` (the front face runs back from the corner at that angle
  to the side). Where that puts the corner past an end of the struck side (beyond vehicle 2's
  front or rear, where ``[placement]`` refuses it), the corner is put at that end instead, and the
  file's header says so (:func:`side_offset`).
* Front-to-rear (10 deg, struck car stopped) and offset frontal (10 deg): ``front-to-rear`` and
  ``front-to-front`` with the offset that puts the centres of the two damages on one line along
  vehicle 2's axis at first contact: ``offset = -D2 - x_f1 sin(angle) + D1 cos(angle)`` with
  ``x_f1`` vehicle 1's CG to front (rotated into vehicle 2's axes, as ``[placement]`` does).
* Stiffness: each vehicle's CRASH3 A and B of its damaged face, in SI, for the whole vehicle.
* Evidence: Brach & Smith's corrected delta-V (McHenry's for test 2, whose accelerometers
  failed), Vossou's separation velocities, yaw rates and the PDOF of his delta-V vectors, and the
  crush profiles; tolerances by one rule for all tests (:data:`TOLERANCE`).

Every scene is loaded as ``recon run`` loads it before its file is written: a row that gives a
scene recon refuses stops the tool with recon's one line, and no file of that row is written.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import tempfile
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the tables, in the project
DATA = ROOT / "scenes" / "ricsac" / "data"

#: The suite's one [impact] table (identical in every file).
IMPACT = {"model": "incremental", "mu": 0.5, "dt": 0.001, "restitution": 0.1}
#: Tolerances of the evidence, one rule for all tests.
TOLERANCE = {
    "delta_v": ("10 % of the measured value (the two published corrections differ by up to 13 %)", 0.10),
    "post_velocity": ("1 m/s (Vossou's vectors are contaminated by the rotation)", 1.0),
    "post_yaw_rate_deg_s": ("15 deg/s (the yaw rates are rounded to multiples of about 30 deg/s)", 15.0),
    "pdof_deg": ("10 deg (the goal for the striking car's delta-V direction)", 10.0),
    "crush_profile": ("0.05 m root-mean-square over the stations", 0.05),
}


def _rows(path: Path) -> list[dict]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _f(row: dict, key: str) -> float:
    return float(row[key])


def _pdof(dvx: float, dvy: float, heading_deg: float) -> float:
    """SAE J224 PDOF of a delta-V vector (the impulse's direction) on a vehicle at a heading."""
    h = math.radians(heading_deg)
    lon, lat = math.cos(h) * dvx + math.sin(h) * dvy, -math.sin(h) * dvx + math.cos(h) * dvy
    return math.degrees(math.atan2(lat, -lon)) % 360.0


def _num(x: float, digits: int = 4) -> str:
    text = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return text if text not in ("-0", "") else "0"


#: known data problems, by test: (what, how it is treated)
PROBLEMS = {
    "2": [("the accelerometers failed: no corrected delta-V from Brach & Smith; no Vossou vectors",
           "McHenry & McHenry's corrected delta-V are the evidence; no separation evidence")],
    "7": [("vehicle 2's 771 kg is implausible for any car of the fleet (momentum implies about 1020 kg)",
           "kept as published: changing it from the delta-V would fit the inputs to the evidence; its "
           "delta-V pair is the least momentum-consistent of the 60 deg tests")],
    "12": [("vehicle 1's D = +7 cm contradicts its own profile (deepest at C1, its left, in a left-to-left "
            "offset frontal)", "D = -7 cm (the sign flipped) for the geometry and the profile"),
           ("Vossou's vectors are rotated about 16 deg from his stated frame, and his vehicle 1 initial "
            "speed (15.4 m/s) disagrees with the test's 13.6 m/s",
            "his vectors (separation velocities, PDOF) are not used; his yaw rates (frame-free) are")],
}


def side_offset(offset: float, cg_to_front: float, length: float) -> tuple[float, str]:
    """``(offset, note)``: the corner's offset along the struck vehicle's side, kept on that side.

    The struck side runs from ``cg_to_front - length`` (the rear) to ``cg_to_front`` (the front) of
    the struck CG. An offset past either end is put at that end (the corner on the struck car's
    corner), and ``note`` says so for the file's header; inside, ``note`` is empty.
    """
    rear, front = cg_to_front - length, cg_to_front
    if rear <= offset <= front:
        return offset, ""
    end, which = (front, "front") if offset > front else (rear, "rear")
    return end, (f"Clamped: the rule gives offset = {_num(offset)} m, past the {which} end of vehicle 2's side "
                 f"({_num(rear)} .. {_num(front)} m from its CG), where [placement] refuses the corner; "
                 f"the corner is put at that end, offset = {_num(end)} m.")


def scene_text(test: dict, v1: dict, v2: dict, sep: dict | None) -> str:
    """The TOML of one test."""
    n = test["test"]
    config = test["configuration"]
    h2 = _f(test, "heading_v2_deg")
    angle = 180.0 - h2
    d1 = _f(v1, "damage_offset_D_cm") / 100.0
    d2 = _f(v2, "damage_offset_D_cm") / 100.0
    problems = PROBLEMS.get(n, [])
    if n == "12":
        d1 = -d1
    w1 = _f(v1, "width_m")
    xf1 = _f(v1, "cg_to_front_m")
    lines = [f"# RICSAC test {n}: {config}. Generated by tools/make_ricsac_scenes.py from the tables in",
             "# scenes/ricsac/data (sources: scenes/ricsac/README.md); do not edit by hand.", "#"]
    placement: list[str]
    if "side" in config:
        phi = abs(angle - 90.0)
        offset = d2 + (0.5 * w1 - d1) * math.cos(math.radians(phi))
        offset, clamped = side_offset(offset, _f(v2, "cg_to_front_m"), _f(v2, "length_m"))
        lines += ["# Geometry: vehicle 1 (heading 180 deg) strikes with its front-right corner the right side of",
                  f"# vehicle 2 (heading {_num(h2)} deg), angle_deg = 180 - {_num(h2)} = {_num(angle)}. The centre of",
                  f"# vehicle 1's front damage (D1 = {_num(d1)} m right of its centreline, {_num(0.5 * w1 - d1)} m from",
                  f"# the corner) lies beside the centre of vehicle 2's side damage (D2 = {_num(d2)} m forward of",
                  f"# its CG) at first contact: offset = D2 + (W1/2 - D1) cos({_num(phi)} deg) = {_num(offset)} m."]
        if clamped:
            lines[-1] = lines[-1][:-len(f" = {_num(offset)} m.")] + "."
            lines += ["# " + line.replace("\0", " ") for line in textwrap.wrap(clamped.replace(" m", "\0m"), 96)]
        placement = ['configuration = "corner-to-side"', 'striking = "v1"', 'corner = "front-right"',
                     'struck = "v2"', 'side = "right"', f"offset = {_num(offset)}", f"angle_deg = {_num(angle)}"]
        face1, face2 = "front", "right"
    else:
        a = math.radians(angle)
        offset = -d2 - xf1 * math.sin(a) + d1 * math.cos(a)
        kind = "front-to-rear" if "rear" in config else "front-to-front"
        face1, face2 = "front", ("rear" if kind == "front-to-rear" else "front")
        lines += [f"# Geometry: {kind}, vehicle 1 heading 180 deg, vehicle 2 heading {_num(h2)} deg:",
                  f"# angle_deg = 180 - ({_num(h2)}) = {_num(angle)}. The centres of the two damages (D1 = {_num(d1)} m,",
                  f"# D2 = {_num(d2)} m right of each centreline) lie on one line along vehicle 2's axis at first",
                  f"# contact: offset = -D2 - x_f1 sin(angle) + D1 cos(angle) = {_num(offset)} m (x_f1 = {_num(xf1)} m,",
                  "# vehicle 1's CG to front)."]
        placement = [f'configuration = "{kind}"', 'striking = "v1"', 'struck = "v2"', f"offset = {_num(offset)}",
                     f"angle_deg = {_num(angle)}"]
    lines += ["# Vehicles: the tables' masses, yaw inertias, class-generic lengths and widths, CG to front;",
              "# each vehicle's CRASH3 A and B (of its damaged face) for the whole vehicle. Impact phase only",
              "# (no wheels: the evidence is of the impact)."]
    for what, how in problems:
        lines += ["#"] + ["# " + line for line in textwrap.wrap(f"Data problem: {what}.", 96)]
        lines += ["# " + line for line in textwrap.wrap(f"Treatment: {how}.", 96)]

    tolerances = "Tolerances (one rule for every test): " + "; ".join(f"{k} {t[0]}" for k, t in TOLERANCE.items()) + "."
    lines += ["#"] + ["# " + line for line in textwrap.wrap(tolerances, 96)]
    body = [f'[scene]\nname = "ricsac{int(n):02d}"\ndescription = "RICSAC test {n}: {config}"\n']
    body.append("[impact]  # the suite's one global setting: identical in every file (tests/test_ricsac.py)\n"
                + "".join(f"{k} = {json(v)}\n" for k, v in IMPACT.items()))
    speeds = {"1": _f(test, "impact_speed_v1_m_s"), "2": _f(test, "impact_speed_v2_m_s")}
    for v, vid, extra in ((v2, "v2", f"position = [0.0, 0.0]\nheading_deg = {_num(h2)}\n"), (v1, "v1", "")):
        a_si = _f(v, "crash3_A_N_per_cm") * 100.0
        b_si = _f(v, "crash3_B_N_per_cm2") * 1e4
        body.append(f"[[vehicles]]  # vehicle {v['vehicle']}: {v['role']}\nid = \"{vid}\"\n"
                    f"mass = {_num(_f(v, 'mass_kg'), 1)}\nyaw_inertia = {_num(_f(v, 'yaw_inertia_kg_m2'), 1)}\n"
                    f"length = {_num(_f(v, 'length_m'))}\nwidth = {_num(_f(v, 'width_m'))}\n"
                    f"cg_to_front = {_num(_f(v, 'cg_to_front_m'))}\n"
                    f"stiffness = {{ A = {_num(a_si, 1)}, B = {_num(b_si, 1)} }}  # CRASH3: A = "
                    f"{v['crash3_A_N_per_cm']} N/cm, B = {v['crash3_B_N_per_cm2']} N/cm^2\n"
                    f"{extra}speed = {_num(speeds[v['vehicle']])}\n")
    body.append("[placement]\n" + "\n".join(placement) + "\n")
    evidence = []
    source = "Brach & Smith, SAE 2002-01-1305" if test["delta_v1_brach_smith_m_s"] else "McHenry & McHenry, SAE 970961"
    key = "brach_smith" if test["delta_v1_brach_smith_m_s"] else "mchenry"
    for vid, k in (("v1", "1"), ("v2", "2")):
        dv = _f(test, f"delta_v{k}_{key}_m_s")
        evidence.append((vid, f"delta_v = {_num(dv)}", dv * TOLERANCE["delta_v"][1], source + ", corrected"))
    if sep is not None:
        headings = {"v1": 180.0, "v2": h2}
        for vid, k in (("v1", "1"), ("v2", "2")):
            w = math.degrees(_f(sep, f"w{k}_out_rad_s"))
            evidence.append((vid, f"post_yaw_rate_deg_s = {_num(w, 2)}", TOLERANCE["post_yaw_rate_deg_s"][1],
                             f"Vossou & Koulocheris 2018, Table 1 ({sep[f'w{k}_out_rad_s']} rad/s)"))
            if n in ("12",):
                continue
            vx, vy = _f(sep, f"v{k}_out_x"), _f(sep, f"v{k}_out_y")
            evidence.append((vid, f"post_velocity = [{_num(vx, 3)}, {_num(vy, 3)}]", TOLERANCE["post_velocity"][1],
                             "Vossou & Koulocheris 2018, Table 1: separation velocity"))
            dvx, dvy = vx - _f(sep, f"v{k}_in_x"), vy - _f(sep, f"v{k}_in_y")
            evidence.append((vid, f"pdof_deg = {_num(_pdof(dvx, dvy, headings[vid]), 2)}", TOLERANCE["pdof_deg"][1],
                             "the direction of Vossou's delta-V vector (separation minus initial velocity)"))
    for vid, v, face in (("v1", v1, face1), ("v2", v2, face2)):
        depths = [_f(v, f"C{i}_cm") / 100.0 for i in range(1, 7)]
        off = d1 if vid == "v1" else d2
        evidence.append((vid, "crush_profile = { face = \"%s\", width = %s, offset = %s, depths = [%s] }"
                         % (face, _num(_f(v, "damage_width_L_cm") / 100.0), _num(off),
                            ", ".join(_num(c) for c in depths)), TOLERANCE["crush_profile"][1],
                         "Neades 2011, App. D (Jones & Baum, RICSAC Vol. IV)"))
    for vid, what, tol, note in evidence:
        body.append(f"[[evidence]]\nvehicle = \"{vid}\"\n{what}\ntolerance = {_num(tol, 4)}\nnote = \"{note}\"\n")
    return "\n".join(lines) + "\n\n" + "\n".join(body)


def json(value: object) -> str:
    """A TOML scalar."""
    if isinstance(value, str):
        return f'"{value}"'
    return repr(value)


def write_checked(text: str, path: Path) -> str:
    """Write ``text`` to ``path`` if recon loads it as a scene; otherwise write nothing and return
    recon's one line (naming the field and the reason)."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from recon.errors import ReconError
    from recon.scene import load_scene
    from recon.plumbing.terminal import one_line

    fd, staged = tempfile.mkstemp(prefix=path.stem + "-", suffix=".toml", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        try:
            load_scene(staged)
        except ReconError as err:
            return (one_line(err) or str(err)).replace(staged, path.name)
        os.replace(staged, path)
        return ""
    finally:
        if os.path.exists(staged):
            os.unlink(staged)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DATA), help="the folder of the tables (default: %(default)s)")
    parser.add_argument("--out", default=str(ROOT / "scenes" / "ricsac"))
    args = parser.parse_args(argv)
    data = Path(args.data)
    for name in ("tests.csv", "vehicles.csv", "separation.csv"):
        if not (data / name).is_file():
            print(f"{data / name}: no such table (the RICSAC tables are in {DATA})", file=sys.stderr)
            return 2
    tests = _rows(data / "tests.csv")
    vehicles = {(r["test"], r["vehicle"]): r for r in _rows(data / "vehicles.csv")}
    separation = {r["test"]: r for r in _rows(data / "separation.csv")}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for test in tests:
        n = test["test"]
        text = scene_text(test, vehicles[(n, "1")], vehicles[(n, "2")], separation.get(n))
        path = out / f"ricsac{int(n):02d}.toml"
        refused = write_checked(text, path)
        if refused:
            print(f"{data / 'tests.csv'}: test {n}: recon refuses its scene: {refused}", file=sys.stderr)
            return 2
        print(f"wrote {path}" + (" (the corner clamped to the end of the struck side)" if "# Clamped:" in text else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
