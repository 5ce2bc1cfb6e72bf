"""``edr.png``: each event data recorder's download beside what the run's recorder would have stored.

One row of panels per ``edr`` evidence entry (a vehicle's recorder):

* **pre-crash speed**: the recorded samples at the run times they fit (their nominal times plus
  the recorder's time zero and the asynchronous offset the comparison found), each with its
  tolerance band (two ``speed_std``, what meets it), the module's simulated reading (the mean of
  its wheels' speeds, :mod:`recon.result.edr`) and, dashed, the CG's speed: where the two part,
  the wheels slip or lock;
* **service brake** (and accelerator, ABS where recorded): the recorded switch at each sample
  beside the run's braking;
* **steering** (where recorded): the steering-wheel angle, recorded and simulated
  (``steering_ratio`` times the front wheels' steer), with its band;
* **crash pulse**: the recorded delta-V samples (longitudinal, lateral; recon's axes, y to the
  left: the file's SAE J670 lateral turned) with the band of two ``delta_v_std_pct`` of the
  recorded maximum, the module's simulated delta-V and its samples, the maxima and the end of
  event (Part 563), and whether the pulse is truncated.

Headless (a :class:`matplotlib.figure.Figure`), from ``result.json`` data and the scene's evidence
alone (:func:`recon.presentation.pictures.data.scene_evidence`).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from recon.presentation.pictures.data import scene_evidence, speed_unit
from recon.presentation.pictures.draw import vehicle_color

__all__ = ["edr_figure", "recorder_entries"]

RECORDED = "0.15"  #: the recorded samples' colour (black-ish: a measurement)


def recorder_entries(result: dict) -> list:
    """The scene's ``edr`` evidence entries (empty without any, or when the evidence cannot be read)."""
    evidence, _ = scene_evidence(result)
    return [e for e in evidence if e.kind == "edr" and e.vehicle in result["vehicles"]]


def edr_figure(result: dict, *, units: str = "si", dpi: int = 150, vehicles: list | None = None) -> Figure:
    """Every recorder of the scene against the run (see the module doc): a block of 2 x 2 panels
    each, the pre-crash speed and the crash pulse above, the brake and the steering (or, without a
    steering column, the residuals) below; ``vehicles``: only their recorders."""
    from recon.analysis.residuals import recorder_comparison

    entries = [e for e in recorder_entries(result) if vehicles is None or e.vehicle in vehicles]
    fig = Figure(figsize=(11.0, 7.4 * max(1, len(entries)) + 0.3), dpi=dpi, layout="constrained")
    if not entries:
        ax = fig.add_subplot()
        ax.axis("off")
        ax.text(0.5, 0.5, "no event data recorder in the scene's evidence", ha="center", va="center")
        return fig
    grid = fig.subplots(2 * len(entries), 2, squeeze=False)
    for n, e in enumerate(entries):
        c = recorder_comparison(result, e)
        color = vehicle_color(result, e.vehicle)
        (speed_ax, pulse_ax), (brake_ax, last_ax) = grid[2 * n], grid[2 * n + 1]
        pre = c["precrash"]
        if e.recorder.precrash is None:
            for ax in (speed_ax, brake_ax):
                _absent(ax, f"{e.vehicle}: no pre-crash table given")
        elif pre is None:
            for ax in (speed_ax, brake_ax):
                _no_contact(ax, e)
        else:
            _speed_panel(speed_ax, result, e, pre, color, units)
            _brake_panel(brake_ax, result, e, pre, color)
        if e.recorder.pulse is None:
            _absent(pulse_ax, f"{e.vehicle}: no crash-pulse table given")
        elif c["pulse"] is None:
            _no_contact(pulse_ax, e)
        else:
            _pulse_panel(pulse_ax, e, c["pulse"], color, units)
        if pre is not None and pre["recorded_steering"] is not None:
            _steering_panel(last_ax, result, e, pre, color)
        else:
            _summary_panel(last_ax, e, c["entries"], units)
    name = result.get("scene", {}).get("name", "")
    fig.suptitle(f"{name}: event data recorders. Grey: recorded, with the band that meets it (2 std); "
                 "colour: the run's recorder", fontsize=10)
    return fig


def _absent(ax, text: str) -> None:  # type: ignore[no-untyped-def]
    ax.axis("off")
    ax.text(0.5, 0.5, text, ha="center", va="center", fontsize=8, color="0.4")


def _summary_panel(ax, e, entries: list, units: str) -> None:  # type: ignore[no-untyped-def]
    """The recorder's residuals as text (when there is no steering to draw)."""
    unit, per = speed_unit(units)
    ax.axis("off")
    lines = [f"{e.vehicle}'s recorder against the run:"]
    for r in entries:
        value = r["residual"]
        if r["unit"] == "m/s":
            shown = f"{value / per:+.2f} {unit}"
        elif r["unit"] == "s":
            shown = f"{value:+.3f} s"
        else:
            shown = f"{value:+.3g} {r['unit']}"
        verdict = "" if r["label"].endswith("precrash_offset") else ("  met" if r["met"] else "  NOT met")
        lines.append(f"  {r['label'].split('.edr.')[-1]:<17} {shown:>13}{verdict}")
    ax.text(0.02, 0.98, "\n".join(lines), ha="left", va="top", fontsize=8, family="monospace", transform=ax.transAxes)


def _no_contact(ax, e) -> None:  # type: ignore[no-untyped-def]
    ax.axis("off")
    ax.text(0.5, 0.5, f"{e.vehicle}: no impact in the run,\nnothing for its recorder to compare", ha="center",
            va="center", fontsize=8)


def _style(ax, title: str) -> None:  # type: ignore[no-untyped-def]
    ax.set_title(title, fontsize=8.5)
    ax.grid(True, lw=0.3, color="0.85")
    ax.tick_params(labelsize=7)


def _speed_panel(ax, result: dict, e, p: dict, color: str, units: str) -> None:  # type: ignore[no-untyped-def]
    unit, per = speed_unit(units)
    record = result["vehicles"][e.vehicle]["recorder"]
    rows = np.asarray(record["precrash"], dtype=float).reshape(-1, 4)
    run_t = np.asarray(p["run_time"])
    lo = float(run_t.min()) - 0.2
    hi = max(float(run_t.max()), record["first_contact"]) + 0.03
    shown = rows[(rows[:, 0] >= lo) & (rows[:, 0] <= hi)]
    if len(shown) and shown[0, 0] > lo:  # before the run's start: constant velocity (the first sample)
        shown = np.vstack(([lo, *shown[0, 1:]], shown))
    ax.plot(shown[:, 0], shown[:, 1] / per, color=color, lw=1.4, label="the run's recorder (wheel speeds)")
    tr = np.asarray(result["vehicles"][e.vehicle]["trajectory"], dtype=float)
    tr = tr[(tr[:, 0] >= lo) & (tr[:, 0] <= hi)]
    if len(tr):
        ax.plot(tr[:, 0], np.hypot(tr[:, 4], tr[:, 5]) / per, color=color, lw=0.9, ls="--", label="the run's CG speed")
    band = 2.0 * p["speed_std"] / per
    rec = np.asarray(p["recorded_speed"]) / per
    ax.errorbar(run_t, rec, yerr=band, fmt="o", ms=3.5, color=RECORDED, ecolor="0.6", elinewidth=3, capsize=0,
                alpha=0.9, label=f"recorded, ± {band:.2g} {unit} (2 std)")
    t_c = record["first_contact"]
    ax.axvline(t_c, color="0.6", lw=0.8, ls=":")
    ax.annotate("first contact", (t_c, ax.get_ylim()[1]), textcoords="offset points", xytext=(-3, -3), ha="right",
                fontsize=6.5, color="0.4", rotation=90, va="top")
    ax.set_xlabel("run time [s]", fontsize=8)
    ax.set_ylabel(f"speed [{unit}]", fontsize=8)
    ax.legend(fontsize=6.5, loc="lower left")
    _style(ax, f"{e.vehicle}: pre-crash speed, the samples {p['offset']:+.2f} s off their nominal times\n"
               f"({p['how']}); at first contact the run's recorder reads {p['speed_at_contact'] / per:.1f} {unit}")


def _brake_panel(ax, result: dict, e, p: dict, color: str) -> None:  # type: ignore[no-untyped-def]
    record = result["vehicles"][e.vehicle]["recorder"]
    rows = np.asarray(record["precrash"], dtype=float).reshape(-1, 4)
    run_t = np.asarray(p["run_time"])
    lo, hi = float(run_t.min()) - 0.2, max(float(run_t.max()), 0.0) + 0.1
    shown = rows[(rows[:, 0] >= lo) & (rows[:, 0] <= hi)]
    if len(shown) and shown[0, 0] > lo:
        shown = np.vstack(([lo, *shown[0, 1:]], shown))
    ax.plot(shown[:, 0], shown[:, 2], color=color, lw=1.4, label="the run's braking fraction")
    ax.step(shown[:, 0], (shown[:, 2] > 1e-9).astype(float), where="post", color=color, lw=0.8, ls="--",
            label="the run's brake switch")
    if p["recorded_brake"] is not None:
        ax.plot(run_t, np.asarray(p["recorded_brake"], dtype=float), "s", ms=4.5, color=RECORDED,
                label="recorded service brake")
        wrong = np.asarray(p["recorded_brake"]) != np.asarray(p["simulated_brake"])
        if wrong.any():
            ax.plot(run_t[wrong], np.asarray(p["recorded_brake"], dtype=float)[wrong], "x", ms=9, color="tab:red",
                    label="disagrees with the run")
    if p["abs_active"] is not None:
        ax.plot(run_t, 0.92 * np.asarray(p["abs_active"], dtype=float) + 0.04, "^", ms=3.5, color="0.55",
                label="recorded ABS active")
    if p["accelerator_pct"] is not None:
        ax.plot(run_t, np.asarray(p["accelerator_pct"]) / 100.0, "d", ms=3.5, mfc="none", color="0.45",
                label="recorded accelerator (÷100 %)")
    ax.set_ylim(-0.1, 1.25)
    ax.set_yticks([0.0, 0.5, 1.0])
    ax.set_yticklabels(["off / 0", "0.5", "on / 1"], fontsize=7)
    ax.set_xlabel("run time [s]", fontsize=8)
    ax.legend(fontsize=6.5, loc="upper left")
    _style(ax, f"{e.vehicle}: service brake\n(recon has no engine: the accelerator is shown, not scored)")


def _steering_panel(ax, result: dict, e, p: dict, color: str) -> None:  # type: ignore[no-untyped-def]
    record = result["vehicles"][e.vehicle]["recorder"]
    rows = np.asarray(record["precrash"], dtype=float).reshape(-1, 4)
    run_t = np.asarray(p["run_time"])
    lo, hi = float(run_t.min()) - 0.2, max(float(run_t.max()), 0.0) + 0.1
    shown = rows[(rows[:, 0] >= lo) & (rows[:, 0] <= hi)]
    if len(shown) and shown[0, 0] > lo:
        shown = np.vstack(([lo, *shown[0, 1:]], shown))
    ratio = e.recorder.steering_ratio
    ax.plot(shown[:, 0], ratio * shown[:, 3], color=color, lw=1.4, label=f"the run: {ratio:g} x front steer")
    band = 2.0 * p["steering_std"]
    ax.errorbar(run_t, p["recorded_steering"], yerr=band, fmt="o", ms=3.5, color=RECORDED, ecolor="0.75",
                elinewidth=2, capsize=0, label=f"recorded, ± {band:.2g} deg (2 std)")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("run time [s]", fontsize=8)
    ax.set_ylabel("steering-wheel angle [deg], left +", fontsize=8)
    ax.legend(fontsize=6.5, loc="upper left")
    _style(ax, f"{e.vehicle}: steering-wheel angle\n(Part 563: counter-clockwise, to the left, positive)")


def _pulse_panel(ax, e, p: dict, color: str, units: str) -> None:  # type: ignore[no-untyped-def]
    unit, per = speed_unit(units)
    tau_ms = np.asarray(p["time"]) * 1e3
    fine_ms = np.asarray(p["fine_time"]) * 1e3
    band = 2.0 * p["std"] / per
    along = np.asarray(p["recorded_longitudinal"]) / per
    ax.fill_between(tau_ms, along - band, along + band, color="0.85", lw=0, label=f"± {band:.2g} {unit} (2 std)")
    ax.plot(tau_ms, along, "o", ms=3.5, color=RECORDED, label="recorded longitudinal")
    ax.plot(fine_ms, np.asarray(p["fine_longitudinal"]) / per, color=color, lw=1.4, label="the run: longitudinal")
    if p["recorded_lateral"] is not None:
        across = np.asarray(p["recorded_lateral"]) / per
        ax.fill_between(tau_ms, across - band, across + band, color="0.92", lw=0)
        ax.plot(tau_ms, across, "^", ms=3.5, color=RECORDED, mfc="white", label="recorded lateral (left +)")
        ax.plot(fine_ms, np.asarray(p["fine_lateral"]) / per, color=color, lw=1.0, ls="--",
                label="the run: lateral (left +)")
    ax.axhline(0.0, color="0.6", lw=0.6)
    end = p["end_of_event"]
    if end is not None and end <= float(fine_ms[-1]) / 1e3 + 1e-9:
        ax.axvline(end * 1e3, color=color, lw=0.8, ls=":")
        ax.annotate("end of event", (end * 1e3, ax.get_ylim()[1]), textcoords="offset points", xytext=(3, -3),
                    va="top", fontsize=6.5, color=color)
    verdict = "pulse goes on past the last sample: TRUNCATED" if p["truncated"] else \
        f"pulse ends at {end * 1e3:.0f} ms"
    ax.set_xlabel("time from the recorder's time zero [ms]", fontsize=8)
    ax.set_ylabel(f"delta-V [{unit}], body axes", fontsize=8)
    ax.legend(fontsize=6.5, loc="best")
    _style(ax, f"{e.vehicle}: crash pulse at the module ({e.recorder.module[0]:g}, {e.recorder.module[1]:g}) m; "
               f"the run's {verdict}\nmaximum {p['max_recorded'] / per:.1f} {unit} recorded "
               f"({p['max_time_recorded'] * 1e3:.0f} ms), {p['max_simulated'] / per:.1f} {unit} the run "
               f"({p['max_time_simulated'] * 1e3:.0f} ms)")
