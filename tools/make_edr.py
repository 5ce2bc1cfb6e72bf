"""Write a synthetic event data recorder download from a run: the truth known, the noise at Part 563's accuracy.

    python tools/make_edr.py SCENE --vehicle ID --out DIR [--seed 1] [--offset S] [--time-offset S]
                             [--module X,Y] [--samples 11] [--interval 0.5] [--steering-ratio 16]
                             [--exact]

Runs SCENE (with its ``[vehicles.pre_impact]``), and writes ``DIR/ID_precrash.csv`` and
``DIR/ID_pulse.csv`` as :mod:`recon.scene.edr` reads them: what the run's recorder
(:mod:`recon.result.edr`) stored, with

* the pre-crash samples at nominal times ``-(samples - 1) * interval .. 0`` s taken ``--offset``
  seconds off them (the asynchronous offset, <= 0; default drawn uniformly in ``[-interval, 0]``),
  the recorder's time zero ``--time-offset`` after first contact;
* the speed with a Gaussian error of 1 km/h (Part 563 Table III: +-1 km/h) and rounded to its
  1 km/h resolution; the steering-wheel angle (``--steering-ratio`` times the front wheels' steer)
  with a gain error uniform in +-5 %, rounded to 1 deg; the service brake exact; the accelerator
  a stand-in (recon has no engine: 15 % until the driver brakes or steers, then 0);
* the delta-V (longitudinal and lateral, SAE J670: y to the right) every 10 ms from 0 to 250 ms or
  to the end of event plus 30 ms, whichever is shorter (Part 563 Table I; the end of event of the
  run's pulse, :func:`recon.result.edr.end_of_event`), with one gain error uniform in +-10 % (Table
  III), rounded to 1 km/h.

``--exact`` writes the recorder's values without noise or rounding (the offset still applies).
Each file's header comment says all of it: the truth that a fit of these files should find.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene")
    p.add_argument("--vehicle", required=True)
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--offset", type=float, default=None, help="asynchronous offset of the pre-crash samples, s (<= 0)")
    p.add_argument("--time-offset", type=float, default=0.0, help="the recorder's time zero minus first contact, s")
    p.add_argument("--module", default="0,0", help="the module's position in body axes, m: x,y (y left)")
    p.add_argument("--samples", type=int, default=11)
    p.add_argument("--interval", type=float, default=0.5)
    p.add_argument("--steering-ratio", type=float, default=16.0)
    p.add_argument("--exact", action="store_true", help="no noise, no rounding")
    args = p.parse_args(argv)

    import recon
    from recon.errors import ReconError
    from recon.result.edr import end_of_event, module_delta_v, precrash_at

    try:
        module = tuple(float(x) for x in args.module.split(","))
    except ValueError:
        module = ()
    if len(module) != 2 or not all(np.isfinite(module)):
        print(f"--module: must be two numbers x,y (m, body axes, y left), got {args.module!r}", file=sys.stderr)
        return 2
    if args.samples < 1 or not args.interval > 0.0 or not args.steering_ratio > 0.0:
        print("--samples, --interval, --steering-ratio: must be positive", file=sys.stderr)
        return 2
    rng = np.random.default_rng(args.seed)
    try:
        scene = recon.load_scene(args.scene)
    except ReconError as exc:  # one line: the file, the field and the reason
        print(str(exc).splitlines()[0], file=sys.stderr)
        return 2
    if args.vehicle not in [v.id for v in scene.vehicles]:
        print(f"{args.scene}: no vehicle {args.vehicle!r}", file=sys.stderr)
        return 2
    offset = float(rng.uniform(-args.interval, 0.0)) if args.offset is None else args.offset
    if offset > 0.0:
        print("--offset: the asynchronous offset is <= 0 (a sample lies at or before its nominal time)", file=sys.stderr)
        return 2
    result = recon.simulate(scene).to_dict()
    record = result["vehicles"][args.vehicle]["recorder"]
    t_c = record["first_contact"]
    if t_c is None:
        print(f"{args.scene}: {args.vehicle!r} has no impact in the run: a recorder would not have triggered",
              file=sys.stderr)
        return 2
    tau = -args.interval * np.arange(args.samples - 1, -1, -1)
    speed, brake, steer = precrash_at(record, t_c + args.time_offset + tau + offset)
    wheel = args.steering_ratio * steer
    if args.exact:
        speed_kmh, steering = speed * 3.6, wheel
        steer_gain = 1.0
    else:
        speed_kmh = np.round(np.clip(speed * 3.6 + rng.normal(0.0, 1.0, len(tau)), 0.0, 200.0))
        steer_gain = float(rng.uniform(0.95, 1.05))
        steering = np.round(np.clip(wheel * steer_gain, -250.0, 250.0))
    on = brake > 1e-9
    moved = on | (np.abs(steer) > 0.5)
    reacted = np.maximum.accumulate(moved)
    accelerator = np.where(reacted, 0.0, 15.0)
    eoe = end_of_event(record, module, t_c + args.time_offset)  # Part 563: 0-250 ms or to end of event + 30 ms
    last = 0.25 if eoe is None else min(0.25, eoe + 0.03)
    pulse_t = np.arange(0, int(round(last / 0.01)) + 1) * 0.01
    dvx, dvy = module_delta_v(record, module, t_c + args.time_offset, pulse_t)
    gain = 1.0 if args.exact else float(rng.uniform(0.9, 1.1))
    along, right = dvx * gain * 3.6, -dvy * gain * 3.6  # recon's y left -> SAE J670's y right
    if not args.exact:
        along, right = np.round(along), np.round(right)
    along = np.clip(along, -100.0, 100.0)
    right = np.clip(right, -100.0, 100.0)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    truth = (f"# SYNTHETIC: written by tools/make_edr.py from a run of {args.scene}, vehicle {args.vehicle!r} "
             f"(seed {args.seed}{', exact' if args.exact else ''}); not a real download.\n"
             f"# truth: first contact at run time {t_c:.6g} s; the recorder's time zero {args.time_offset:+.3f} s after "
             f"it; module at ({module[0]:g}, {module[1]:g}) m (body axes, y left)\n")
    pre = out / f"{args.vehicle}_precrash.csv"
    lines = [truth,
             f"# pre-crash samples taken {offset:+.4f} s off their nominal times (the asynchronous offset); "
             f"speed noise N(0, 1 km/h) then rounded to 1 km/h; steering gain {steer_gain:.4f} "
             f"(ratio {args.steering_ratio:g}), rounded to 1 deg; accelerator a stand-in\n"
             if not args.exact else f"# pre-crash samples taken {offset:+.4f} s off their nominal times; no noise\n",
             f"# the run's recorder read {float(precrash_at(record, [t_c])[0][0]) * 3.6:.3f} km/h at first contact\n",
             "time_s,speed_kmh,accelerator_pct,service_brake,steering_deg\n"]
    for k in range(len(tau)):
        lines.append(f"{tau[k] + 0.0:.1f},{speed_kmh[k]:.6g},{accelerator[k]:.0f},{'on' if on[k] else 'off'},"
                     f"{steering[k]:.6g}\n")
    pre.write_text("".join(lines))
    pulse = out / f"{args.vehicle}_pulse.csv"
    ends = "not ended by 250 ms" if eoe is None else f"end of event {eoe * 1e3:.1f} ms"
    lines = [truth, f"# the run's pulse: {ends}; recorded to {last * 1e3:.0f} ms; delta-V gain {gain:.4f}" + ("" if args.exact else ", rounded to 1 km/h")
             + "; axes SAE J670 (x forward, y to the right)\n",
             "time_ms,delta_v_longitudinal_kmh,delta_v_lateral_kmh\n"]
    for k in range(len(pulse_t)):
        lines.append(f"{pulse_t[k] * 1e3:.0f},{along[k]:.6g},{right[k] + 0.0:.6g}\n")
    pulse.write_text("".join(lines))
    print(f"wrote {pre} and {pulse} (offset {offset:+.4f} s, delta-V gain {gain:.4f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
