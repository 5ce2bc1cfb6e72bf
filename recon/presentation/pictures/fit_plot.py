"""The picture of a fit (``fit.json``): how the objective fell, and each residual against what meets it."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from recon.presentation.pictures.draw import COLORS

__all__ = ["fit_history_figure"]


def fit_history_figure(history: list[dict], residuals: list[dict], evidence: list | tuple = (), *,
                       size: tuple = (9.0, 3.2), dpi: int = 120) -> Figure:
    """Left: the best objective per iteration (log scale), global search and polish apart.
    Right: each residual over what meets it (its tolerance, or 2 standard deviations for
    evidence given with a ``std``, from the ``evidence`` records): a bar inside |x| <= 1 is met
    (unless flagged: rest evidence against a vehicle still moving)."""
    from recon.scene.evidence import SIGMA_MET

    by_std = {e["label"] for e in evidence if "std" in e}
    fig = Figure(figsize=size, dpi=dpi, layout="constrained")
    ax_h, ax_r = fig.subplots(1, 2, width_ratios=(3, 2))
    for stage, color in (("global", COLORS[0]), ("polish", COLORS[1])):
        pts = [(h["iteration"], h["objective"]) for h in history if h.get("stage") == stage]
        if pts:
            it, obj = np.asarray(pts, dtype=float).T
            ax_h.plot(it, np.maximum(obj, 1e-12), marker="o", ms=3, lw=1.2, color=color,
                      label="differential evolution" if stage == "global" else "Nelder–Mead polish")
    ax_h.set_yscale("log")
    ax_h.set_xlabel("iteration", fontsize=8)
    ax_h.set_ylabel("objective (sum of squared scaled residuals)", fontsize=8)
    ax_h.grid(True, lw=0.3, color="0.85")
    ax_h.tick_params(labelsize=7)
    if ax_h.get_legend_handles_labels()[0]:
        ax_h.legend(fontsize=7)
    labels, x, met = [], [], []
    for r in residuals:
        s = r.get("scaled")
        bound = r.get("met_scaled") or (SIGMA_MET if r["label"].removesuffix("_heading") in by_std else 1.0)
        bound = bound if np.isfinite(bound) else 1.0  # a nuisance (a recorder's offset): scaled is its cost
        labels.append(r["label"])
        x.append(float(s) / bound if s is not None and np.isfinite(s) else np.nan)
        met.append(bool(r.get("met")))
    if labels:
        x = np.asarray(x)
        y = np.arange(len(labels))
        ax_r.barh(y, np.nan_to_num(x), color=[COLORS[2] if m else COLORS[1] for m in met], height=0.6)
        ax_r.axvspan(-1.0, 1.0, color="0.9", zorder=0)
        ax_r.set_yticks(y, labels, fontsize=7)
        ax_r.invert_yaxis()
        lim = max(1.5, float(np.nanmax(np.abs(x))) * 1.15 if np.isfinite(x).any() else 1.5)
        ax_r.set_xlim(-lim, lim)
    ax_r.set_xlabel("residual / what meets it", fontsize=8)
    ax_r.tick_params(labelsize=7)
    ax_r.grid(True, axis="x", lw=0.3, color="0.85")
    fig.suptitle("the fit: objective per iteration; residuals (green: met)", fontsize=9)
    return fig
