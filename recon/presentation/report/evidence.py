"""Section 4 of a report, second part: the reconstruction -- for a fit folder the evidence with its
residuals, the fitted values and the fit's convergence; for a Monte Carlo folder the evidence and
how many samples meet it, the consistent ranges of the unknowns and the outputs, and the histograms."""

from __future__ import annotations

import math

from recon.presentation.report.folder import CaseFolder
from recon.presentation.report.html import Units, esc, heading_quantity, note, quantity, table
from recon.presentation.report.svg import figure_svg, with_units

__all__ = ["reconstruction_section", "evidence_of"]


def evidence_of(record: dict):  # type: ignore[no-untyped-def]
    """An :class:`~recon.scene.evidence.Evidence` from its ``evidence_entries`` record."""
    from recon.scene.evidence import SIGMA_MET, Evidence

    bounded = "tolerance" in record
    scale = float(record["tolerance"] if bounded else record["std"])
    heading = record.get("rest_heading_deg")
    within = record.get("heading_met_within_deg")
    profile = None
    if record.get("profile"):
        from recon.geometry.crush_profile import CrushProfile

        p = record["profile"]
        profile = CrushProfile(p["face"], float(p["width"]), float(p["offset"]), tuple(float(d) for d in p["depths"]))
    return Evidence(vehicle=record["vehicle"], kind=record["kind"], value=tuple(record["value"]), scale=scale,
                    bounded=bounded, heading_deg=heading,
                    heading_scale=math.nan if within is None else (within if bounded else within / SIGMA_MET),
                    note=record.get("note", ""), profile=profile, vehicles=tuple(record.get("vehicles", ())))


def _value(v, unit: str, units: Units) -> str:  # type: ignore[no-untyped-def]
    """A measured or simulated value: a point, or a number in its unit (speeds in the report's)."""
    if isinstance(v, (list, tuple)) and len(v) == 2:
        if unit == "m/s":
            return f"({units.speed(v[0], sign=True)}, {units.speed(v[1], sign=True)})"
        return f"({quantity(v[0], '.2f', unit, shown=False)}, {quantity(v[1], '.2f', unit)})"
    x = v[0] if isinstance(v, (list, tuple)) else v
    if unit == "m/s":
        return units.speed(x)
    return quantity(x, ".3f" if unit == "m^2" else ".2f", unit.replace("^2", "²"))


def _simulated(result: dict, record: dict, units: Units) -> str:
    """What the run shown gives for one piece of evidence."""
    vid, kind = record["vehicle"], record["kind"]
    if kind == "combined_rest":
        from recon.analysis.residuals import combined_cg

        (x, y), moving = combined_cg(result, tuple(record["vehicles"]))
        return _value([x, y], "m", units) + (' <span class="tag estimated">still moving</span>' if moving else "")
    v = result["vehicles"].get(vid)
    if v is None:
        return "–"
    impact = next((i for i in result.get("impacts", []) if vid in i["pair"]), None)
    if kind == "rest":
        f = v["final"]
        text = _value([f["x"], f["y"]], "m", units)
        if record.get("rest_heading_deg") is not None:
            text += f", heading {_heading(f['heading_deg'])}"
        if not f.get("at_rest", True):
            text += ' <span class="tag estimated">still moving</span>'
        return text
    if kind == "passed":
        return '<span class="note">nearest point of its path</span>'
    if impact is None:
        return '<span class="note">no impact</span>'
    if kind == "impact_point":
        p = impact["impact_point_path"][0] if impact["impact_point_path"] else None
        return _value(p[1:], "m", units) if p else "–"
    if kind == "delta_v":
        return units.speed(impact["delta_v"][vid])
    if kind == "crushed_area":
        return _value(impact["crushed_area"][vid], "m^2", units)
    from recon.analysis.residuals import simulated

    got = simulated(result, evidence_of(record))
    if kind == "crush_profile":
        return "depths " + ", ".join(quantity(d, ".2f", "m", shown=False) for d in got) + "&nbsp;m"
    return _value(list(got) if isinstance(got, tuple) else got, record["unit"], units)


def _measured(record: dict, units: Units) -> tuple[str, str]:
    unit = record["unit"]
    if record.get("profile"):
        p = record["profile"]
        value = (f"{esc(p['face'])} face, L {quantity(p['width'], '.2f', 'm')}, offset {quantity(p['offset'], '+.2f', 'm')}, "
                 f"depths " + ", ".join(quantity(d, ".2f", "m", shown=False) for d in p["depths"]) + "&nbsp;m")
    else:
        value = _value(record["value"], unit, units)
    if record.get("rest_heading_deg") is not None:
        value += f", heading {_heading(record['rest_heading_deg'])}"
    scale = "±" if "tolerance" in record else "2σ, σ = "
    width = record.get("tolerance", record.get("std"))
    within = _value(record["met_within"], unit, units) if unit != "m/s" else units.speed(record["met_within"])
    within = f"{within} <span class=\"note\">({scale.strip()} {esc(f'{width:g}')})</span>" if scale != "±" else within
    if record.get("heading_met_within_deg") is not None:
        within += f", {quantity(record['heading_met_within_deg'], 'g', 'deg')}"
    return value, within


def _residual_rows(folder: CaseFolder, units: Units, records: list[dict], residuals: list[dict],
                   met_counts: dict | None = None) -> list[list[str]]:
    by_label = {}
    for r in residuals:
        by_label.setdefault(r["label"].removesuffix("_heading"), []).append(r)
    rows = []
    for rec in records:
        if rec.get("kind") == "edr":
            rows.append(_recorder_row(rec, residuals, units, met_counts))
            continue
        value, within = _measured(rec, units)
        res = by_label.get(rec["label"], [])
        residual = ", ".join(
            (units.speed(r["residual"], sign=True) if r["unit"] == "m/s" else
             quantity(r["residual"], "+.3g", r["unit"].replace("^2", "²"), q="residual", label=r["label"]))
            for r in res) or "–"
        met = all(r["met"] for r in res) if res else False
        flags = "; ".join(r["flag"] for r in res if r.get("flag"))
        verdict = ('<b>met</b>' if met else '<b class="warn">not met</b>') + (f": {units.text(flags)}" if flags else "")
        row = [esc(rec["label"]), value, within, _simulated(folder.result, rec, units), residual, verdict]
        if met_counts is not None:
            row.append(f"{esc(met_counts.get(rec['label'], 0))}")
        if rec.get("note"):
            row[0] += f'<br><span class="note">{esc(rec["note"])}</span>'
        rows.append(row)
    return rows


def _recorder_row(rec: dict, residuals: list[dict], units: Units, met_counts: dict | None) -> list[str]:
    """An event data recorder's row: its files, its accuracy, each of its residual entries."""
    r = rec.get("recorder") or {}
    files = ", ".join(f'<span class="mono">{esc(f)}</span>' for f in (r.get("precrash"), r.get("pulse")) if f)
    within = (f"speed σ {units.speed(r.get('speed_std'))}, delta-V σ "
              f"{quantity(r.get('delta_v_std_pct'), '.3g', '%')} of its maximum (2σ)")
    mine = [x for x in residuals if x["label"].startswith(rec["label"] + ".")]
    scored = [x for x in mine if not x["label"].endswith(".precrash_offset")]
    residual = "<br>".join(
        f'{esc(x["label"].split(".edr.", 1)[-1])}: '
        + (units.speed(x["residual"], sign=True) if x["unit"] == "m/s" else
           quantity(x["residual"], "+.3g", x["unit"], q="residual", label=x["label"]))
        + ("" if x["met"] or x["label"].endswith(".precrash_offset") else ' <b class="warn">not met</b>')
        for x in mine) or "–"
    met = bool(scored) and all(x["met"] for x in scored)
    vid = rec.get("vehicle", "")
    row = [esc(rec["label"]), f"the recorder's download: {files}", within,
           f'<span class="note">section "Event data recorder: {esc(vid)}"</span>', residual,
           '<b>met</b>' if met else '<b class="warn">not met</b>']
    if met_counts is not None:
        row.append(", ".join(f"{esc(x['label'].split('.edr.', 1)[-1])} {esc(met_counts.get(x['label'], 0))}"
                             for x in scored))
    if rec.get("note"):
        row[0] += f'<br><span class="note">{esc(rec["note"])}</span>'
    return row


def _evidence_objects(folder: CaseFolder, records: list[dict]) -> tuple:
    """The Evidence of each record; a recorder's is read again from the run's scene document (its
    files), as the pictures read it."""
    from recon.presentation.pictures.data import scene_evidence

    recorders = [e for e in scene_evidence(folder.result)[0] if e.kind == "edr"]
    out = []
    for r in records:
        if r.get("kind") == "edr":
            out.extend(e for e in recorders if e.vehicle == r["vehicle"])
        else:
            out.append(evidence_of(r))
    return tuple(out)


def _prior(u: dict, unit: str, units: Units) -> str:
    """``uniform [28.8, 86.4] km/h``: the prior's parameters in the unknown's unit (speeds in the report's)."""
    per = units.per if unit == "m/s" else 1.0
    unit = units.speed_unit if unit == "m/s" else unit
    p = [quantity(x / per, ".4g", unit, si=x, shown=False, q="prior") for x in u["parameters"]]
    text = {"uniform": f"uniform [{', '.join(p)}]", "normal": f"normal, mean {p[0]}, σ {p[-1]}",
            "triangular": f"triangular [{', '.join(p)}]"}.get(u["prior"], f"{esc(u['prior'])} {', '.join(p)}")
    return text + (f"&nbsp;{esc(unit)}" if unit else "")


def _unknown_value(name: str, value: float | None, units: Units) -> str:
    return units.parameter(name, value, q="unknown", name=name)


def _heading(value: float) -> str:
    """A heading as the page prints every heading (README, Conventions; :func:`heading_quantity`)."""
    return heading_quantity(value, q="heading")


def _fit(folder: CaseFolder, units: Units) -> str:
    from recon.presentation.pictures.fit_plot import fit_history_figure
    from recon.scene.overrides import parameter_unit

    fit = folder.fit or {}
    records = fit.get("evidence_entries")
    parts = [f"<h3>The fit</h3><p>Differential evolution over the unknowns' bounds, then a Nelder–Mead polish, "
             f"minimising the sum of squared scaled residuals: {esc(fit.get('evaluations'))} runs, objective "
             f"{quantity(fit.get('objective'), '.4g', '', q='objective')}; "
             + ("<b>every piece of evidence is met</b>." if fit.get("consistent") else
                "<b>not every piece of evidence is met</b>.")
             + (" The fit was interrupted: the best of the generations that finished." if fit.get("interrupted") else "")
             + "</p>"]
    rows = []
    priors = {u["name"]: u for u in fit.get("unknowns", [])}
    for name, value in fit["best"].items():
        unit = parameter_unit(name)
        prior = _prior(priors[name], unit, units) if name in priors else "–"
        rows.append([f'<span class="mono">{esc(name)}</span>', prior, _unknown_value(name, value, units)])
    parts.append(table(["unknown", "prior (search bounds)", "fitted value"], rows, cls="fitted"))
    if records:
        parts.append("<h3>Evidence</h3>")
        parts.append(table(["evidence", "measured", "met within", "the best fit", "residual", ""],
                           _residual_rows(folder, units, records, fit["residuals"]), cls="evidence"))
    else:
        rows = [[esc(r["label"]), (units.speed(r["residual"], sign=True) if r["unit"] == "m/s" else
                                   quantity(r["residual"], "+.4g", r["unit"])), quantity(r["scaled"], "+.3f", ""),
                 "met" if r["met"] else "not met"] for r in fit["residuals"]]
        parts.append(table(["evidence", "residual", "scaled", ""], rows, cls="evidence"))
    if fit.get("history"):
        fig = with_units(fit_history_figure, units.system, fit["history"], fit.get("residuals", []), records or ())
        parts.append(f"<figure>{figure_svg(fig, 'fit-history', title='the fit')}<figcaption>Left: the objective "
                     f"(sum of squared scaled residuals) of the best trial so far, per generation and polish "
                     f"iteration. Right: each residual over what meets it (|scaled| ≤ 1 is met).</figcaption></figure>")
    parts.append(note("A fit gives one set of values that explains the evidence; it says nothing of the other "
                      "values that would too. A Monte Carlo study of the same scene (recon montecarlo) gives their "
                      "range."))
    return "".join(parts)


def _range(s: dict, name: str, units: Units) -> str:
    if not s or not s.get("n"):
        return "–"
    return (f"{_unknown_value(name, s['min'], units)} to {_unknown_value(name, s['max'], units)}"
            f' <span class="note">(median {_plain(name, s["median"], units)}, {esc(s["n"])} samples)</span>')


def _plain(name: str, value: float, units: Units) -> str:
    return units.parameter(name, value)


def _output_cell(s: dict, column: str, units: Units) -> str:
    if not s or not s.get("n"):
        return "–"
    unit = {"rest_x": "m", "rest_y": "m", "rest_heading_deg": "deg", "delta_v": "m/s", "crushed_area": "m²"}.get(
        column.split(".", 1)[-1], "J")

    def f(x: float) -> str:
        if unit == "m/s":
            return units.speed(x)
        if unit == "J":
            return quantity(x / 1e3, ".1f", "kJ", si=x)
        if unit == "deg":
            return _heading(x)
        return quantity(x, ".3f" if unit == "m²" else ".2f", unit)

    lo, hi = s.get("p2.5", s.get("min")), s.get("p97.5", s.get("max"))
    return f"{f(s['median'])} <span class=\"note\">[{f(lo)}, {f(hi)}]</span>"


def _montecarlo(folder: CaseFolder, units: Units) -> str:
    from recon.presentation.pictures.montecarlo_plot import histogram_figure_of_rows, rest_scatter_figure_of_rows

    s = folder.summary or {}
    consistent = s.get("consistent", {})
    n_ok = s.get("finished", 0) - s.get("failed", 0)
    parts = [f"<h3>The samples</h3><p>{esc(s.get('finished'))} of {esc(s.get('samples'))} samples ran"
             + (f" ({esc(s['failed'])} failed)" if s.get("failed") else "")
             + (" (interrupted)" if s.get("interrupted") else "")
             + f"; <b>{esc(consistent.get('count', 0))}</b> of them are consistent with every piece of evidence. "
             + "At rest at the end: " + ", ".join(f"{esc(v)} {esc(n)} of {esc(n_ok)}" for v, n in
                                                  sorted(s.get("at_rest", {}).items())) + ".</p>"]
    if consistent.get("note"):
        parts.append(f'<p class="warn"><b>{units.text(consistent["note"])}.</b> To try:</p><ul class="warnings">'
                     + "".join(f"<li>{units.text(x)}</li>" for x in consistent.get("suggestions", [])) + "</ul>")
    records = s.get("evidence_entries") or []
    if records:
        from recon.analysis.residuals import residuals

        shown = residuals(folder.result, _evidence_objects(folder, records))
        parts.append("<h3>Evidence</h3>")
        parts.append(table(["evidence", "measured", "met within", "the run shown", "its residual", "",
                            "samples meeting it"],
                           _residual_rows(folder, units, records, shown, s.get("evidence_met", {})), cls="evidence"))
    rows = []
    for name, all_s in s.get("unknowns", {}).items():
        rows.append([f'<span class="mono">{esc(name)}</span>', _range(all_s, name, units),
                     _range(consistent.get("unknowns", {}).get(name, {}), name, units)])
    parts.append("<h3>The unknowns</h3>" + table(["unknown", "all samples", "consistent with the evidence"], rows,
                                                  cls="ranges"))
    rows = []
    for column, all_s in s.get("outputs", {}).items():
        rows.append([f'<span class="mono">{esc(column)}</span>', _output_cell(all_s, column, units),
                     _output_cell(consistent.get("outputs", {}).get(column, {}), column, units)])
    parts.append("<h3>The outputs</h3>" + table(["output", "all samples: median [2.5 %, 97.5 %]",
                                                 "consistent: median [2.5 %, 97.5 %]"], rows, cls="ranges"))
    if any(isinstance(v, dict) and v.get("circular") for v in s.get("outputs", {}).values()):
        parts.append(note("Rest headings are directions (circular statistics, summary.json): the median and the "
                          "percentiles are those of the deviations from the circular mean, shown as headings in "
                          "(−180, 180] like every heading on this page; the bracket runs counter-clockwise from its "
                          "first heading to its second."))
    names = list(s.get("unknowns", {}))
    columns = list(s.get("outputs", {}))
    circular = {c for c, v in s.get("outputs", {}).items() if isinstance(v, dict) and v.get("circular")}
    ok = [r for r in folder.samples if not r.get("error")]
    fig = with_units(histogram_figure_of_rows, units.system, names, ok, columns, circular=circular, evidence=records)
    parts.append(f"<figure>{figure_svg(fig, 'histograms', title='histograms', tall=True)}<figcaption>Histograms of every "
                 f"unknown and output over the samples that ran (grey) and the consistent ones "
                 f"(coloured).</figcaption></figure>")
    if records:
        fig = with_units(rest_scatter_figure_of_rows, units.system, records, ok, folder.result)
        parts.append(f"<figure>{figure_svg(fig, 'rest-positions', title='rest positions')}<figcaption>Every "
                     f"sample's rest position near the evidence; the dashed circles are the evidence and what meets "
                     f"it. Samples beyond the frame are marked at its edge.</figcaption></figure>")
    return "".join(parts)


def _interval(s: dict, name: str, units: Units, *, quantity_name: str | None = None) -> list[str]:
    """median, 90 % interval, 94 % HDI of one STATS entry, each in its unit (a speed in the report's)."""
    def f(v: float | None) -> str:
        if v is None:
            return "–"
        if quantity_name is None:
            return units.parameter(name, v)
        unit = {"speed_at_contact": "m/s", "delta_v": "m/s", "ees": "m/s", "pdof_deg": "deg", "rest_x": "m",
                "rest_y": "m", "rest_heading_deg": "deg"}[quantity_name]
        if unit == "m/s":
            return units.speed(v)
        if quantity_name == "rest_heading_deg":
            return _heading(v)
        return quantity(v, ".1f" if unit == "deg" else ".2f", unit)

    hdi = s.get("hdi94") or [None, None]
    return [f(s.get("median")), f"{f(s.get('q05'))} to {f(s.get('q95'))}", f"{f(hdi[0])} to {f(hdi[1])}"]


def _diagnostics(s: dict) -> list[str]:
    def g(v: float | None, spec: str) -> str:
        return "–" if v is None else format(v, spec)

    return [g(s.get("ess_bulk"), ".0f"), g(s.get("ess_tail"), ".0f"), g(s.get("r_hat"), ".3f"), g(s.get("tau"), ".3g")]


def _posterior(folder: CaseFolder, units: Units) -> str:
    """Section 4 of a posterior folder: the verdict, the credible intervals, the corner plot, the
    walkers' paths, the rest positions of the draws."""
    import numpy as np

    from recon.presentation.pictures.posterior_plot import corner_figure, rest_cloud_figure, trace_figure

    s = folder.summary or {}
    rules = s.get("rules") or {}
    reason = units.text(s.get("converged_reason", ""))
    verdict = (f"<b>{reason}</b>." if s.get("converged") else
               f"<b>NOT converged: the intervals below are not to be relied on</b> ({reason}).")
    parts = [f"<h3>The posterior</h3><p class=\"{'lead' if s.get('converged') else 'warn'}\">{verdict}</p>",
             f"<p>{esc(s.get('walkers'))} walkers, {esc(s.get('steps'))} steps ({esc(s.get('moves', 'de'))} moves), "
             f"{esc(s.get('evaluations'))} runs, {esc(s.get('failed'))} of them with likelihood zero; acceptance "
             f"fraction {s.get('acceptance_fraction', 0):.2f}; {esc(s.get('draws'))} draws kept after a burn-in of "
             f"{esc(s.get('burn_in'))} steps, thinned by {esc(s.get('thin'))}.</p>",
             note(f"The likelihood: each piece of evidence is a Gaussian measurement of its residual, its std the "
                  f"standard deviation, and a tolerance read as {rules.get('tolerance_sigmas', 2):g} standard "
                  f"deviations; the prior: the scene's [unknowns], truncated to their bounds. Converged means: "
                  f"the autocorrelation time tau stable within {100 * rules.get('tau_change', 0.05):g} % between "
                  f"checks, the chain at least {rules.get('tau_lengths', 50):g} tau long, and the bulk and tail "
                  f"effective sample sizes of every unknown at least {rules.get('ess_min', 400):g}. The walkers of "
                  "an ensemble are not independent chains: R-hat and ESS across them (arviz) are indicative; tau is "
                  "the measure the rule leans on.")]
    if s.get("failures"):
        parts.append('<ul class="warnings">' + "".join(f"<li>{units.text(k)}: {esc(v)} runs</li>"
                                                       for k, v in s["failures"].items()) + "</ul>")
    heads = ["", "median", "90 % credible interval", "94 % HDI", "ESS bulk", "ESS tail", "R-hat", "tau [steps]"]
    rows = [[f'<span class="mono">{esc(n)}</span>', *_interval(v, n, units), *_diagnostics(v)]
            for n, v in s.get("unknowns", {}).items()]
    parts.append("<h3>The unknowns</h3>" + table(heads, rows, cls="ranges"))
    rows = [[f'<span class="mono">{esc(n)}</span>', *_interval(v, n, units, quantity_name=n.split(".", 1)[1]),
             *_diagnostics(v)] for n, v in s.get("outputs", {}).items()]
    parts.append("<h3>The derived outputs</h3>" + table(heads, rows, cls="ranges"))
    names = list(s.get("unknowns", {}))
    draws = folder.samples
    if draws and names:
        fig = with_units(corner_figure, units.system, names, draws, converged=bool(s.get("converged")))
        parts.append(f"<figure>{figure_svg(fig, 'corner', title='corner plot')}<figcaption>The kept draws: each "
                     "unknown's marginal (the median, dashed the 90 % credible interval) and each pair; red, the "
                     "draws meeting every piece of evidence (each residual within its tolerance or 2 std).</figcaption>"
                     "</figure>")
        walkers = sorted({int(r["walker"]) for r in draws})
        steps = sorted({int(r["step"]) for r in draws})
        chain = np.full((len(steps), len(walkers), len(names)), np.nan)
        where = {st: k for k, st in enumerate(steps)}
        for r in draws:
            chain[where[int(r["step"])], int(r["walker"]), :] = [r.get(n) if r.get(n) is not None else np.nan
                                                                 for n in names]
        fig = with_units(trace_figure, units.system, names, chain, 0, converged=bool(s.get("converged")),
                         steps=np.asarray(steps))
        parts.append(f"<figure>{figure_svg(fig, 'trace', title='walkers')}<figcaption>The walkers' paths over the "
                     "kept steps (after the burn-in, thinned): a converged ensemble mixes, with no trend and no "
                     "walker apart.</figcaption></figure>")
    records = s.get("evidence_entries") or []
    if draws and any(r["kind"] in ("rest", "passed", "impact_point") for r in records):
        fig = rest_cloud_figure(records, draws, folder.result)
        parts.append(f"<figure>{figure_svg(fig, 'rest-positions', title='rest positions')}<figcaption>The rest "
                     "positions of the kept draws against the evidence (dashed circles: what meets it).</figcaption>"
                     "</figure>")
    return "".join(parts)


def reconstruction_section(folder: CaseFolder, units: Units) -> str:
    """The reconstruction part of section 4 ("" for a single run)."""
    if folder.kind == "fit":
        return _fit(folder, units)
    if folder.kind == "montecarlo":
        return _montecarlo(folder, units)
    if folder.kind == "posterior":
        return _posterior(folder, units)
    return ""
