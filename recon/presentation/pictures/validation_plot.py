"""The validation figure: recon against the measurement, one panel per quantity.

Headless (a :class:`matplotlib.figure.Figure`, never pyplot), as the other figures.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from matplotlib.figure import Figure

__all__ = ["validation_figure", "PANELS"]

#: (quantity, title, unit) in panel order; a quantity with no rows gets no panel
PANELS = (
    ("impulse", "impulse (pair)", "kN s"),
    ("delta_v", "delta-V", "m/s"),
    ("post_velocity", "separation speed", "m/s"),
    ("post_yaw_rate_deg_s", "separation yaw rate", "deg/s"),
    ("pdof_deg", "PDOF (SAE J224)", "deg"),
    ("crushed_area", "residual crushed area", "m^2"),
    ("crush_profile", "mean crush depth", "m"),
    ("rest", "rest: distance", "m"),
    ("edr.speed", "recorder: mean pre-crash speed", "m/s"),
    ("edr.delta_v_max", "recorder: maximum delta-V", "m/s"),
)
MARKERS = {"striking": ("o", "tab:red"), "struck": ("s", "tab:blue"), "other": ("^", "tab:gray")}


def _points(rows: Sequence, summary: dict, quantity: str) -> list[tuple[float, float, str, str]]:
    if quantity == "impulse":
        return [(e["measured"] / 1e3, e["predicted"] / 1e3, "striking", name)
                for name, e in summary["impulse"]["per_scene"].items() if e.get("predicted") is not None]
    out = []
    for r in rows:
        if r.quantity != quantity or not (math.isfinite(r.measured) and math.isfinite(r.predicted)):
            continue
        measured, predicted = r.measured, r.predicted
        if quantity == "pdof_deg":  # show the prediction on the measured value's turn
            predicted = measured + r.error
        out.append((measured, predicted, r.role if quantity != "impulse" else "striking", r.scene))
    return out


def validation_figure(rows: Sequence, summary: dict) -> Figure:
    """Predicted against measured for each quantity of the rows (see :data:`PANELS`)."""
    panels = [(q, t, u, _points(rows, summary, q)) for q, t, u in PANELS]
    panels = [p for p in panels if p[3]]
    columns = min(4, max(1, len(panels)))
    lines = max(1, math.ceil(len(panels) / columns))
    # square panels: 3.6 in wide leave about 3 in of axes, with their titles and labels 3.6 in high
    fig = Figure(figsize=(3.6 * columns, 3.6 * lines + 0.6), layout="constrained")
    if not panels:
        ax = fig.add_subplot(1, 1, 1)
        ax.text(0.5, 0.5, "no evidence to plot", ha="center", va="center")
        ax.set_axis_off()
        return fig
    for k, (quantity, title, unit, points) in enumerate(panels):
        ax = fig.add_subplot(lines, columns, k + 1)
        xs = [p[0] for p in points] + [p[1] for p in points]
        lo, hi = min(xs + [0.0]), max(xs + [0.0])
        pad = 0.06 * (hi - lo or 1.0)
        lo, hi = lo - pad, hi + pad
        ax.plot([lo, hi], [lo, hi], color="0.4", lw=0.8, ls="--", zorder=1)
        if quantity == "crushed_area":
            ax.plot([0.0, hi], [0.0, 1.5 * hi], color="0.7", lw=0.6, ls=":", zorder=1)
            ax.plot([0.0, hi], [0.0, hi / 1.5], color="0.7", lw=0.6, ls=":", zorder=1)
        if quantity == "post_yaw_rate_deg_s":
            ax.axhline(0.0, color="0.85", lw=0.6, zorder=0)
            ax.axvline(0.0, color="0.85", lw=0.6, zorder=0)
        for role, (marker, color) in MARKERS.items():
            chosen = [p for p in points if p[2] == role]
            if chosen:
                ax.scatter([p[0] for p in chosen], [p[1] for p in chosen], marker=marker, s=22, color=color,
                           label=role if quantity != "impulse" else None, zorder=3)
        for m, p, _, scene in points:
            ax.annotate(scene.removeprefix("ricsac"), (m, p), textcoords="offset points", xytext=(3, 2), fontsize=6,
                        color="0.35")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(f"measured [{unit}]", fontsize=8)
        ax.set_ylabel(f"recon [{unit}]", fontsize=8)
        ax.tick_params(labelsize=7)
    first = fig.axes[0] if panels[0][0] != "impulse" or len(fig.axes) < 2 else fig.axes[1]
    first.legend(fontsize=7, loc="upper left", frameon=False)
    settings = ", ".join(summary.get("settings") or []) or "the scene files as written"
    dotted = "; dotted: a factor 1.5" if any(p[0] == "crushed_area" for p in panels) else ""
    fig.suptitle(f"recon against the measurement ({settings}); dashed: equal{dotted}", fontsize=9)
    return fig
