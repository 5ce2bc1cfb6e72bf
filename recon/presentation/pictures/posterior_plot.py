"""Pictures of a posterior (``recon posterior``): the corner plot of the unknowns, the walkers'
traces, and the rest positions of the kept draws over the plan.

All are drawn from the kept draws as rows (the columns of ``posterior.csv``: each unknown, each
``ID.QUANTITY``, ``consistent``) or the chain, and the evidence records (``evidence_entries`` of
``summary.json``), so that a report can draw them again from the folder alone. Speeds are in
the chosen unit (``units``); everything else SI.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from recon.presentation.pictures.draw import COLORS
from recon.presentation.pictures.montecarlo_plot import _column_unit, rest_scatter_figure_of_rows

__all__ = ["corner_figure", "trace_figure", "rest_cloud_figure"]

#: the colour of the draws that meet every piece of evidence (the evidence-consistent region)
CONSISTENT = "#d62728"


def _label(name: str, units: str) -> tuple[str, float]:
    unit, per = _column_unit(name, units, unknown=True)
    return (f"{name} [{unit}]" if unit else name), per


def corner_figure(names: list[str], rows: list[dict], *, units: str = "si", truth: dict | None = None,
                  converged: bool | None = None) -> Figure:
    """Marginals (diagonal: histograms, the median and the 90 % credible interval dashed) and the
    pairs (below it: every kept draw a grey dot) of the unknowns; the draws that meet every piece
    of evidence (``consistent``: each residual within its tolerance or 2 std) are drawn red, the
    evidence-consistent region, when there are some. ``truth`` marks known values (a test's).
    ``converged``: whether the chain converged (the title says so, as every interval recon prints
    does; ``None``: not known, said too)."""
    n = len(names)
    size = 2.4 * n + 1.0
    fig = Figure(figsize=(max(size, 4.5), max(size, 4.0)), dpi=110, layout="constrained")
    axes = np.atleast_2d(fig.subplots(n, n, squeeze=False))
    scaled, labels, pers = {}, {}, {}
    for name in names:
        label, per = _label(name, units)
        scaled[name] = np.asarray([r.get(name, np.nan) for r in rows], dtype=float) / per
        labels[name], pers[name] = label, per
    ok = np.asarray([bool(r.get("consistent")) for r in rows], dtype=bool)
    for i, yi in enumerate(names):
        for j, xj in enumerate(names):
            ax = axes[i, j]
            if j > i:
                ax.set_visible(False)
                continue
            x = scaled[xj]
            if i == j:
                finite = x[np.isfinite(x)]
                ax.hist(finite, bins=30, color="0.7", edgecolor="0.45", lw=0.4, label="kept draws")
                if ok.any():
                    ax.hist(x[ok & np.isfinite(x)], bins=np.histogram_bin_edges(finite, 30), color=CONSISTENT,
                            alpha=0.6, label="meeting every piece of evidence")
                if len(finite):
                    q05, q50, q95 = np.percentile(finite, [5, 50, 95])
                    for q, ls in ((q05, "--"), (q50, "-"), (q95, "--")):
                        ax.axvline(q, color="k", ls=ls, lw=0.9)
                    ax.set_title(f"{xj}\nmedian {q50:.4g}, 90 %: {q05:.4g} to {q95:.4g}", fontsize=7.5)
                ax.set_yticks([])
            else:
                y = scaled[yi]
                ax.scatter(x, y, s=3, color="0.45", alpha=0.35, lw=0, label="kept draws")
                if ok.any():
                    ax.scatter(x[ok], y[ok], s=4, color=CONSISTENT, alpha=0.6, lw=0,
                               label="meeting every piece of evidence")
                if truth and xj in truth and yi in truth:
                    ax.plot(truth[xj] / pers[xj], truth[yi] / pers[yi], marker="*", color="k", ms=9, label="truth")
                ax.set_ylabel(labels[yi], fontsize=7.5) if j == 0 else ax.set_yticklabels([])
            if i == n - 1:
                ax.set_xlabel(labels[xj], fontsize=7.5)
            ax.tick_params(labelsize=7)
            ax.grid(True, lw=0.3, color="0.88")
    handles, texts = axes[n - 1, 0].get_legend_handles_labels() if n > 1 else axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, texts, loc="outside lower center", ncols=2, fontsize=7.5, frameon=False)
    verdict = {True: "converged", False: "NOT converged: the intervals are not to be relied on",
               None: "convergence not known"}[None if converged is None else bool(converged)]
    fig.suptitle("posterior of the unknowns: marginals (the median, dashed\nthe 90 % credible interval) and pairs\n"
                 + verdict, fontsize=9, color="k" if converged else "#b2182b")
    return fig


def trace_figure(names: list[str], chain: np.ndarray, burn: int, *, units: str = "si",
                 converged: bool = False, reason: str = "", steps: np.ndarray | None = None) -> Figure:
    """Each walker's path (``chain``: steps, walkers, unknowns) per unknown, the burn-in shaded;
    the title says whether the chain converged. ``steps``: the step of each row of ``chain``
    (the kept draws of posterior.csv, thinned), by default 0, 1, 2, ..."""
    n = len(names)
    fig = Figure(figsize=(8.5, 1.9 * n + 1.0), dpi=110, layout="constrained")
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0])
    steps = np.arange(chain.shape[0]) if steps is None else np.asarray(steps)
    for j, (ax, name) in enumerate(zip(axes, names)):
        label, per = _label(name, units)
        ax.plot(steps, chain[:, :, j] / per, lw=0.5, alpha=0.5, color=COLORS[j % len(COLORS)])
        if burn > 0:
            ax.axvspan(0, burn, color="0.9", zorder=0, label="burn-in (not kept)")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_ylabel(label, fontsize=7.5)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, color="0.88")
    axes[-1].set_xlabel("step")
    verdict = "converged" if converged else "NOT converged"
    fig.suptitle(f"the walkers' paths ({chain.shape[1]} walkers, {int(steps[-1]) + 1 if len(steps) else 0} steps): "
                 f"{verdict}", fontsize=9)
    if reason:
        import textwrap

        fig.supxlabel("\n".join(textwrap.wrap(reason, 170)), fontsize=6.5)  # below the axes' own label (constrained layout)
    return fig


def rest_cloud_figure(evidence: list, rows: list[dict], result: dict | None = None) -> Figure:
    """The rest positions of the kept draws over the plan, against the evidence and what meets it
    (Monte Carlo's picture, :func:`recon.presentation.pictures.montecarlo_plot.rest_scatter_figure_of_rows`,
    of the posterior's draws: a draw meeting every piece of evidence is drawn as a consistent sample)."""
    fig = rest_scatter_figure_of_rows(evidence, rows, result)
    ax = fig.axes[0]
    ax.set_title(ax.get_title().replace("rest positions of the samples", "rest positions of the posterior's draws"),
                 fontsize=9)
    for legend in [a.get_legend() for a in fig.axes] + list(fig.legends):
        for text in legend.get_texts() if legend is not None else ():
            text.set_text(text.get_text().replace("of a sample", "of a draw"))  # the posterior's words
    return fig


def sbc_figure(calibration: dict) -> Figure:
    """The rank histograms of a simulation-based calibration (:func:`recon.analysis.calibration.calibrate`):
    per unknown the counts of the truth's rank in each bin, the count a uniform rank gives (line)
    and its central 99 % binomial band (shaded), titled with the chi-square p-value and verdict."""
    from scipy.stats import binom

    per = calibration["unknowns"]
    n = max(len(per), 1)
    fig = Figure(figsize=(3.6 * n + 0.6, 3.4), dpi=110, layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, n, squeeze=False)[0])
    replications, bins = calibration["replications"], calibration["bins"]
    lo, hi = binom.ppf([0.005, 0.995], replications, 1.0 / bins) if replications else (0, 0)
    for k, (ax, (name, u)) in enumerate(zip(axes, per.items())):
        ax.axhspan(lo, hi, color="0.88", zorder=0, label="99 % band of a uniform rank")
        ax.axhline(replications / bins, color="0.4", lw=1.0, label="uniform")
        ax.bar(np.arange(bins), u["counts"], width=0.85, color=COLORS[k % len(COLORS)], zorder=2)
        ax.set_xticks(np.arange(bins))
        width = (calibration["draws"] + 1) // bins
        ax.set_xticklabels([f"{b * width}-{(b + 1) * width - 1}" for b in range(bins)], fontsize=7)
        ax.set_xlabel(f"rank of the truth among {calibration['draws']} draws", fontsize=7.5)
        verdict = "uniform" if u["uniform"] else "NOT uniform"
        ax.set_title(f"{name}\nchi-square p = {u['p_value']:.3g}: {verdict}", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].set_ylabel("replications", fontsize=7.5)
    axes[0].legend(fontsize=6.5, loc="upper left")
    fig.suptitle(f"simulation-based calibration: {replications} replications, likelihood sigma x "
                 f"{calibration['sigma_scale']:g}", fontsize=9)
    return fig
