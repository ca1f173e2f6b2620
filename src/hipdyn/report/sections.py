"""The sections of the reproduction report (``notebooks/report.ipynb``): Tables 1 and 2, the
claims table (C1-C12, :mod:`hipdyn.analysis.claims`) with its supporting per-case tables, the
assumptions, the frequency of the vibration, the model variants and the claims at the fit,
and the spatial model, wear, the wear study, the like-for-like wear comparisons and the cups that
wear beyond the article; built from the configuration, the table CSV files and the datasets with the primitives
of :mod:`hipdyn.report.html`.

The results shown come from the configuration, a CSV file or a dataset; the published values
set beside them are module constants that name their sources (:data:`SQUEAK_HZ`,
:data:`hipdyn.analysis.wear_study.HEAD_SIZE_SIMULATOR`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..analysis import claims, tables
from ..analysis.spectra import MIN_FREQUENCY_HZ
from ..analysis.timeseries import TREND_WINDOW_S
from .html import esc, fmt, html_table, read_csv

TABLE2_COLUMNS = (
    ("p_dyn_MPa", "P<sub>max</sub> dynamic (MPa)"),
    ("p_qs_MPa", "P<sub>max</sub> quasi-static (MPa)"),
    ("area_dyn_mm2", "area dynamic (mm<sup>2</sup>)"),
    ("area_qs_mm2", "area quasi-static (mm<sup>2</sup>)"),
)


# ---------------------------------------------------------------------------------------
# Table 1
# ---------------------------------------------------------------------------------------
def table1_html(cfg, table1_csv=None) -> str:
    """Table 1 (material and geometric inputs) from ``table1_csv`` when it exists, else
    from the configuration through :func:`hipdyn.analysis.tables.table1`."""
    if table1_csv is not None and Path(table1_csv).exists():
        rows = read_csv(table1_csv)
        source = f"read from {esc(table1_csv)}"
    else:
        rows = tables.table1(cfg)
        source = "built from the configuration"
    if not rows:
        raise ValueError(f"table1_csv: {str(table1_csv)!r} holds no rows")
    header = list(rows[0])
    body = [[esc(str(r[h]).replace(";", "; ")) for h in header] for r in rows]
    return html_table([esc(h.replace("_", " ")) for h in header], body, "table1",
                      f"Table 1. Material and geometric inputs ({source})")


# ---------------------------------------------------------------------------------------
# Table 2
# ---------------------------------------------------------------------------------------
def table2_rows_from_csv(path) -> list[dict]:
    """Table 2 rows from the CSV written by the pipeline (columns of
    :func:`hipdyn.analysis.tables.table2`), numbers as floats."""
    rows = read_csv(path)
    out = []
    for r in rows:
        o = {"case": r["case"]}
        for k, v in r.items():
            if k != "case":
                o[k] = float(v) if v not in ("", None) else math.nan
        out.append(o)
    return out


def _signed(v: float) -> str:
    """``+1.23`` / ``-1.23``, and ``0.00`` for values that round to zero (no "-0.00")."""
    text = f"{v:+.2f}"
    return "0.00" if text in ("+0.00", "-0.00") else text


def table2_html(rows: list[dict], t_s: float) -> str:
    """Table 2: ours, published and the relative difference [%] for each column.

    Ours and published are printed with two decimals (the article's precision), the
    difference with two decimals in per cent.
    """
    header = ["case", "R<sub>b</sub> (mm)", "c (&micro;m)"]
    for _, name in TABLE2_COLUMNS:
        header += [f"{name}<br>ours", "published", "diff (%)"]
    body = []
    for r in rows:
        cells = [esc(r["case"]), f"{r['cup_radius_mm']:g}", f"{r['radial_clearance_um']:g}"]
        for col, _ in TABLE2_COLUMNS:
            ours, pub, rel = r[col], r[col + "_published"], r[col + "_rel_diff"]
            cells += [
                "n/a" if not math.isfinite(ours) else f"{ours:.2f}",
                f"{pub:.2f}",
                "n/a" if not math.isfinite(rel) else _signed(100 * rel),
            ]
        body.append(cells)
    return html_table(header, body, "table2",
                      f"Table 2. Maximum contact pressure and contact area at t = {t_s:g} s (first load peak)")


# ---------------------------------------------------------------------------------------
# claims
# ---------------------------------------------------------------------------------------
_VERDICT_CLASS = {claims.SUPPORTED: "verdict-yes", claims.PARTLY: "verdict-partly", claims.CONTRADICTED: "verdict-no",
                  claims.NOT_EVALUATED: "verdict-none"}


def _verdict(text: str) -> str:
    """A verdict of :mod:`hipdyn.analysis.claims` as a coloured HTML span."""
    return f'<span class="{_VERDICT_CLASS[text]}">{esc(text)}</span>'


def claims_table_html(results) -> str:
    """The claims table: one row per :class:`hipdyn.analysis.claims.ClaimResult` with its
    id, the claim (and the article's section and figures), the numbers that test it, the
    criterion and the verdict; a line below counts the verdicts."""
    body = [[f"<b>{esc(r.id)}</b>", f"{esc(r.statement)}<br><small>(article {esc(r.section)})</small>",
             esc(r.value_text), f"<small>{esc(r.criterion)}</small>", _verdict(r.verdict)] for r in results]
    table = html_table(["id", "claim", "number(s)", "criterion", "verdict"], body, "claims",
                       "The article's claims and the numbers that test them")
    counts = {}
    for r in results:
        counts[r.verdict] = counts.get(r.verdict, 0) + 1
    order = (claims.SUPPORTED, claims.PARTLY, claims.CONTRADICTED, claims.NOT_EVALUATED)
    summary = ", ".join(f"{counts[v]} {_verdict(v)}" for v in order if v in counts)
    return table + f"<p>{len(results)} claims: {summary}. The thresholds and why: <code>docs/claims.md</code>.</p>"


def _details(results, cid: str) -> dict:
    for r in results:
        if r.id == cid and r.verdict != claims.NOT_EVALUATED:
            return r.details
    return {}


def fig8_cases_html(results) -> str:
    """Supporting table: the numbers of each Fig. 8 case behind C1, C2, C4 and C6 (from the
    claims' details; "n/a" where a claim was not evaluated)."""
    per = {}
    for cid in ("C1", "C2", "C4", "C6"):
        for row in _details(results, cid).get("rows", []):
            per.setdefault(row["case"], {}).update(row)
    if not per:
        return "<p>No Fig. 8 case could be tabulated (see the claims table).</p>"

    def g(d, key, scale=1.0, digits=4):
        v = d.get(key)
        return "n/a" if v is None else fmt(scale * v if not isinstance(v, (int, np.integer)) else v, digits)

    body = [[esc(name), g(d, "mean_p_max_MPa"), g(d, "mean_abs_moment_N_m"), g(d, "peak_p_max_MPa"),
             g(d, "n_impacts"), g(d, "rebounds_before_seat"), g(d, "seat_time_s", 1e3), g(d, "rise_rate_N_per_s", 1e-6, 3),
             g(d, "max_rise_time_s", 1e6, 3), g(d, "relative_amplitude", 100, 3), g(d, "frequency_Hz", 1, 3),
             g(d, "separations_after_seat"), g(d, "share_swing", 100)] for name, d in per.items()]
    return html_table(["case", "cycle-mean P<sub>max</sub> (MPa)", "cycle-mean |M| (N m)", "peak P<sub>max</sub> (MPa)",
                       "impacts", "rebounds before sitting", "sits at (ms)", "first rise rate (N &micro;s<sup>-1</sup>)",
                       "slowest rise (&micro;s)", "P<sub>max</sub> oscillation / mean (%)", "dominant frequency (Hz)",
                       "separations after sitting", "contact in swing (%)"], body, "claims-fig8",
                      "Fig. 8 cases: the numbers behind C1, C2, C4 and C6")


def friction_cases_html(results) -> str:
    """Supporting table: the two friction levels of Fig. 12 behind C11 and C12."""
    scaling = _details(results, "C11").get("scaling")
    start = _details(results, "C12")
    if not scaling:
        return "<p>The friction pair of Fig. 12 could not be tabulated (see the claims table).</p>"
    body = []
    for tag in ("high", "low"):
        h = scaling[tag]
        s = start.get(tag, {})
        body.append([esc(h["case"]), f"{h['static']:g} / {h['dynamic']:g}", f"{h['mean_p_max_MPa']:.3f}",
                     fmt(h["mean_abs_moment_N_m"]), fmt(h["mean_abs_friction_moment_N_m"]),
                     fmt(h["mean_abs_inertial_moment_N_m"]), fmt(s.get("impacts_before_seat")),
                     fmt(1e3 * s["seat_time_s"]) if s else "n/a"])
    body.append(["ratio high / low", f"{scaling['friction_ratio']:.4g}", f"{scaling['p_max_ratio']:.4f}",
                 f"{scaling['moment_ratio']:.4g}", f"{scaling['friction_moment_ratio']:.4g}", "1", "", ""])
    return html_table(["case", "c<sub>f</sub> / c<sub>d</sub>", "cycle-mean P<sub>max</sub> (MPa)", "cycle-mean |M| (N m)",
                       "cycle-mean |R<sub>j</sub> &mu; F<sub>n</sub>| (N m)", "cycle-mean |I &theta;''| (N m)",
                       "impacts before sitting", "sits at (ms)"], body, "claims-friction",
                      "Fig. 12 friction levels: the numbers behind C11 and C12")


# ---------------------------------------------------------------------------------------
# assumptions
# ---------------------------------------------------------------------------------------
def assumptions_html(cfg) -> str:
    """Where the article is silent or in error: what we assumed, with the configured values."""
    d = cfg.data["defaults"]
    iso = cfg.cycle_data
    fr = d["friction"]
    con = d["contact"]
    pts = ", ".join(f"({t:g} s, {f / 1e3:g} kN)" for t, f in zip(iso["load_time_s"], iso["load_force_N"]))
    radii = sorted({cfg.case(n).geometry.cup_radius * 1e3 for n in sum((cfg.figures.get(f, []) for f in ("fig08", "fig09")), [])})
    law = ("(1 &minus; c<sub>e</sub><sup>2</sup>) (the original Lankarani-Nikravesh law; the article prints (1 &minus; c<sub>e</sub>))"
           if con["damping_law"] == "lankarani_nikravesh" else "(1 &minus; c<sub>e</sub>), as the article prints it")
    t2 = float(cfg.analysis.get("table2_time_s", 0.11))
    items = [
        ("ISO 14242-1 load curve", "The standard's tables are not public. The vertical load is a periodic monotone cubic "
         f"(PCHIP) through the control points {pts}, period {iso['period_s']:g} s; each peak is exactly its control value."),
        ("ISO 14242-1 flexion/extension", f"&theta;(t) = {iso['flexion_mean_deg']:g}&deg; + {iso['flexion_amplitude_deg']:g}&deg; "
         "cos(2&pi;t/T); &omega; and &theta;'' follow analytically."),
        ("Stribeck velocity v<sub>0</sub> and decay &xi;", f"Not given in the article: v<sub>0</sub> = {fr['stribeck_velocity_m_per_s']:g} m/s, "
         f"&xi; = {fr['decay_s_per_m']:g} s/m (configuration keys friction.stribeck_velocity_m_per_s, friction.decay_s_per_m)."),
        ("Cup radius of Figs. 8-9", f"Not stated for these figures; we use R<sub>b</sub> = {', '.join(f'{r:g}' for r in radii)} mm "
         "(the configuration's default)."),
        ("Impact-velocity floor", f"A near-zero impact velocity makes the damping term blow up; v<sub>imp</sub> is raised to at least "
         f"{con['impact_velocity_floor_m_per_s']:g} m/s (contact.impact_velocity_floor_m_per_s)."),
        ("Damping law", f"Hysteresis factor 3/4 {law}; restitution c<sub>e</sub> = {con['restitution_coefficient']:g}."),
        ("Table 2 dynamic values", f"F<sub>n</sub> oscillates during contact (claim C4), so the dynamic P<sub>max</sub> and area are an "
         f"instantaneous sample at the output point nearest t = {t2:g} s, not an average; a sample a fraction of a "
         "millisecond earlier or later can differ by the oscillation amplitude."),
        ("Corrections to printed equations", "As listed in the project's docs/model.md: Hertz stiffness with the square root, "
         "atan2 for &alpha;, &alpha;' = (x v<sub>y</sub> &minus; y v<sub>x</sub>)/r<sup>2</sup>, the &minus;m g term of the "
         "equations of motion, and n &times; F<sup>t</sup> in the moment (Eq. 29)."),
    ]
    return "<ul>" + "".join(f"<li><b>{k}.</b> {v}</li>" for k, v in items) + "</ul>"


def rebuild_html() -> str:
    """How to rebuild this report and one figure by hand."""
    return (
        "<h2>Rebuilding</h2><p>Everything: <code>make reproduce</code> from a clean clone. One figure by hand, from the "
        "repository root, after its cases exist in <code>results/cases/</code> (<code>.venv/bin/hipdyn run CASE</code>): "
        "<code>.venv/bin/papermill --cwd . -k hipdyn notebooks/fig08.ipynb /tmp/fig08.ipynb</code>. This report: "
        "<code>.venv/bin/papermill --cwd . -k hipdyn notebooks/report.ipynb /tmp/report.ipynb</code>, then "
        "<code>.venv/bin/hipdyn html /tmp/report.ipynb /tmp/report.html</code> (one self-contained page, "
        "code cells hidden, as the workflow makes it).</p>"
    )


# ---------------------------------------------------------------------------------------
# frequency of the vibration
# ---------------------------------------------------------------------------------------
#: squeaking frequencies of ceramic-on-ceramic hips reported in the literature [Hz]: an in vivo
#: recording and a dry hip simulator ("A numerical model to reproduce squeaking of
#: ceramic-on-ceramic total hip arthroplasty. Influence of design and material", abstract at
#: https://discovery.researcher.life/article/a-numerical-model-to-reproduce-squeaking-of-ceramic-on-ceramic-total-hip-arthroplasty-influence-of-design-and-material/792e74fda7dc3403a15189e132fb5529)
SQUEAK_HZ = {"in vivo": 1521.0, "hip simulator": 2755.0}


def frequencies_html(datasets: dict) -> str:
    """Dominant frequency of the vibration of P_max and |M| per gait phase for each case
    (stored in the case datasets), beside squeaking frequencies reported for
    ceramic-on-ceramic hips (:data:`SQUEAK_HZ`)."""
    rows = []
    phases = None
    for name, ds in datasets.items():
        if "dominant_frequency_p_max" not in ds:
            continue
        phases = [str(p) for p in ds["gait_phase"].values]
        cells = [f"{fp:.0f} / {fm:.0f}" if math.isfinite(fp) and math.isfinite(fm) else "&ndash;"
                 for fp, fm in zip(ds["dominant_frequency_p_max"].values, ds["dominant_frequency_moment"].values)]
        rows.append([esc(name)] + cells)
    if not rows:
        return "<p>No case dataset holds dominant frequencies.</p>"
    table = html_table(["case"] + [esc(p.replace("_", " ")) for p in phases], rows, "frequencies")
    ref = ", ".join(f"{k} {v:.0f} Hz" for k, v in SQUEAK_HZ.items())
    return (
        "<p>Dominant frequency (Hz) of P<sub>max</sub> / |M| per gait phase: the largest peak above "
        f"{MIN_FREQUENCY_HZ:g} Hz of Welch's periodogram of the signal minus its {1e3 * TREND_WINDOW_S:g} ms moving "
        "average, in contact "
        "(<code>hipdyn.analysis.spectra</code>). Squeaking of ceramic-on-ceramic hips has been reported at "
        f"{ref} (see <code>hipdyn.report.SQUEAK_HZ</code> for the source).</p>" + table
    )


# ---------------------------------------------------------------------------------------
# model variants
# ---------------------------------------------------------------------------------------
#: the claims about the vibration itself, which the default model does not reproduce
VIBRATION_CLAIMS = ("C5", "C8", "C10")


def variants_html(ds) -> str:
    """Summary of a model-variants study dataset (``results/studies/model_variants.nc``): per
    variant its claims score and the verdicts on :data:`VIBRATION_CLAIMS`, Table 2's
    P_dyn / P_qs beside the published range, and whether any variant reproduces them all."""
    variants = [str(v) for v in ds["variant"].values]
    claims_ = [c for c in VIBRATION_CLAIMS if c in ds["claim"].values]
    pub = ds["p_dyn_over_p_qs_published"].values
    rows = []
    for v in variants:
        verdicts = [str(x) for x in ds["claim_verdict"].sel(variant=v).values]
        r = ds["p_dyn_over_p_qs"].sel(variant=v).values
        rows.append([esc(v), f"{claims.score(verdicts):g}"]
                    + [_verdict(str(ds["claim_verdict"].sel(variant=v, claim=c).values)) for c in claims_]
                    + [f"{np.nanmin(r):.4f} &ndash; {np.nanmax(r):.4f}" if np.isfinite(r).any() else "&ndash;"])
    table = html_table(["variant", "claims score (of 12)"] + claims_ + ["P<sub>dyn</sub>/P<sub>qs</sub> (Table 2 rows)"],
                       rows, "variants")
    all_three = [v for v in variants
                 if all(str(ds["claim_verdict"].sel(variant=v, claim=c).values) == claims.SUPPORTED for c in claims_)]
    verdict_line = (f"Variants that reproduce {', '.join(claims_)} all: {', '.join(all_three)}." if all_three else
                    f"<b>No variant reproduces {', '.join(claims_)}</b>: the friction-induced vibration the article "
                    "describes does not come out of any reading of its equations tried here.")
    return (f"<p>{verdict_line} Published P<sub>dyn</sub>/P<sub>qs</sub>: {pub.min():.4f} &ndash; {pub.max():.4f} in "
            "all six rows. The study's figure (<code>results/figures/study_model_variants.png</code>) shows every "
            "claim under every variant.</p>" + table)


def claims_at_fit_html(points, calibrations: dict) -> str:
    """The claims at the v0 and xi fitted to Table 2 (``results/calibration/claims_at_fit.nc``,
    :mod:`hipdyn.claims_at_fit`), one row per point: the reading, the point (the refined fit
    or a grid point of the valley), the set of (v0, xi) that Table 2 leaves open (from the
    reading's calibration dataset in ``calibrations``), the RMS of P_dyn/P_qs over the six rows
    at the point, the claims score and the numbers and verdicts of C5, C8 and C10."""
    rows = []
    for i in range(points.sizes["point"]):
        p = points.isel(point=i)
        reading, kind = str(p["reading"].values), str(p["kind"].values)
        cal = calibrations.get(reading)
        v0, xi = float(p["v0"]), float(p["xi"])
        rms, open_set = math.nan, "&ndash;"
        if cal is not None:
            a = cal.attrs
            has_xi = bool(a.get("fit_xi", 1))
            open_set = (f"v<sub>0</sub> {a['valley_v0_low']:.2g}&ndash;{a['valley_v0_high']:.2g} m/s"
                        + (f", &xi; {a['valley_xi_low']:.2g}&ndash;{a['valley_xi_high']:.2g} s/m" if has_xi else "")
                        + (" (valley)" if a.get("valley_is_valley") else ""))
            if kind == "fit":
                rms = float(a["fit_rms"])
            else:
                m = float(cal["misfit"].sel(v0=v0, xi=xi, method="nearest"))
                rms = math.sqrt(m / cal.sizes["row"])
        cells = [esc(reading), esc(kind), f"{v0:.3g}", f"{xi:.3g}" if cal is None or cal.attrs.get("fit_xi", 1) else "unused",
                 open_set, fmt(rms, 2), f"{float(p['score']):g}"]
        for c in ("C5", "C8", "C10"):
            cells.append(f"{fmt(float(p['value'].sel(claim=c)), 3)} {_verdict(str(p['verdict'].sel(claim=c).values))}")
        if str(p["failure"].values):
            cells[-1] += f" <small>({esc(str(p['failure'].values)[:120])})</small>"
        rows.append(cells)
    return html_table(["reading", "point", "v<sub>0</sub> [m/s]", "&xi; [s/m]", "what Table 2 leaves open",
                       "RMS of P<sub>dyn</sub>/P<sub>qs</sub>", "claims score (of 12)", "C5", "C8", "C10"], rows,
                      "claims-at-fit")


# ---------------------------------------------------------------------------------------
# beyond the article: the spatial model, wear and the wear study
# ---------------------------------------------------------------------------------------
def _steady(ds):
    """The last whole cycle of a spatial trajectory (the whole span if shorter)."""
    from ..figures.wear import steady_cycle

    return steady_cycle(ds)


def spatial_planar_html(planar, spatial, case: str) -> str:
    """The planar case ``case`` (its dataset ``planar``) beside the same case run in the
    spatial model under the full ISO 14242-1 motion (``spatial``, ``hipdyn spatial-case``):
    peak P_max and peak |M| over the output grid, the peaks of |M|'s components, the largest
    excursion out of the flexion plane |z| and the mean sliding speed in contact."""
    in_p = planar["in_contact"].values.astype(bool)
    in_s = spatial["in_contact"].values.astype(bool)
    m = spatial["moment"].values
    p_p, p_s = float(planar["p_max_dyn"].max()), float(spatial["p_max_dyn"].max())
    m_p, m_s = float(np.abs(planar["moment"]).max()), float(np.sqrt((m * m).sum(axis=0)).max())
    v_p = float(np.abs(planar["v_t"].values[in_p]).mean()) if in_p.any() else math.nan
    v_s = float(spatial["slip"].values[in_s].mean()) if in_s.any() else math.nan
    comp = {k: float(np.abs(spatial["moment"].sel(component=k)).max()) for k in ("x", "y", "z")}
    z_um = float(np.abs(spatial["position"].sel(component="z")).max()) * 1e6
    rows = [["peak P<sub>max</sub> (MPa), output grid", fmt(p_p * 1e-6, 5), fmt(p_s * 1e-6, 5), f"{100 * (p_s / p_p - 1):+.3f}"],
            ["peak |M| (N m)", fmt(m_p), fmt(m_s), f"{100 * (m_s / m_p - 1):+.2f}"],
            ["peak |M<sub>x</sub>|, |M<sub>y</sub>|, |M<sub>z</sub>| (N m)", "0, 0, " + fmt(m_p),
             ", ".join(fmt(comp[k], 3) for k in ("x", "y", "z")), ""],
            ["largest |z| out of the flexion plane (&micro;m)", "0", fmt(z_um, 3), ""],
            ["mean sliding speed in contact (m/s)", fmt(v_p, 3), fmt(v_s, 3), f"{100 * (v_s / v_p - 1):+.1f}"]]
    t = planar["time"].values
    table = html_table(["quantity", "planar", "spatial", "diff (%)"], rows, "spatial-planar",
                       f"Case {esc(case)}, {t[0]:g}-{t[-1]:g} s: the planar model and the spatial model under the full "
                       "ISO 14242-1 motion")
    return ("<p>The spatial model (<code>docs/spatial.md</code>) adds abduction/adduction and internal/external "
            "rotation to the flexion of the article; the load stays in the flexion plane. Same case, same solver "
            "settings, same output grid; the planar moment is about the flexion axis only.</p>" + table)


def wear_saikko_html(wear, uhmwpe_density: float) -> str:
    """The wear run ``wear`` (``results/wear/<case>.nc``) against Saikko's simulator
    (:data:`hipdyn.analysis.wear_study.SAIKKO_1994`): our volume [mm3] and mass [mg] per
    million cycles (density ``uhmwpe_density`` [kg m-3]), the ratio to his mean, and the
    load-sliding integrals [N m] per cycle, ours and the one his mass and k imply."""
    from ..analysis.wear_study import SAIKKO_1994 as S

    a = wear.attrs
    vol = float(a["volume_per_million_cycles_mm3"])
    rho = uhmwpe_density * 1e-3  # kg m-3 -> mg mm-3
    mass = vol * rho
    k = float(a["wear_factor_mm3_per_Nm"])
    ours_ls = vol / k / 1e6
    his_ls = S["mass_per_million_mg"] / rho / S["wear_factor_mm3_per_Nm"] / 1e6
    lo, hi = S["range_mg"]
    rows = [["couple, head", f"{esc(a['couple'].replace('_', '-'))}, {a['head_diameter_mm']:g} mm, "
                             f"c = {a['radial_clearance_um']:g} &micro;m",
             f"zirconia on UHMWPE, {S['head_diameter_mm']:g} mm"],
            ["wear factor k (mm<sup>3</sup> N<sup>-1</sup> m<sup>-1</sup>)", f"{k:g} (his, not adjusted)",
             f"{S['wear_factor_mm3_per_Nm']:g}"],
            ["wear per 10<sup>6</sup> cycles", f"{fmt(vol)} mm<sup>3</sup> = {fmt(mass, 3)} mg",
             f"{S['mass_per_million_mg']:g} mg (five cups, {lo:g}-{hi:g})"],
            ["&sum; F<sub>n</sub> |v<sub>t</sub>| dt per cycle (N m)", fmt(ours_ls, 3), f"{fmt(his_ls, 3)} (implied)"],
            ["ours / his", f"<b>{mass / S['mass_per_million_mg']:.2f}</b>", ""]]
    table = html_table(["", "ours", "Saikko (1994)"], rows, "wear-saikko",
                       f"Archard wear of the cup, steady cycle {int(a['steady_cycle']) + 1} of {wear.sizes['cycle']}, "
                       "beside the hip simulator")
    inside = "inside" if lo <= mass <= hi else "outside"
    return (table + f"<p>Our rate is {inside} the spread of his five cups. Archard's volume is k &times; &sum; "
            "F<sub>n</sub> |v<sub>t</sub>| dt, so with his k the ratio is that of the load-sliding products. What "
            "differs: the motion (ours: ISO 14242-1 flexion, abduction and rotation as assumed in "
            "<code>docs/spatial.md</code>; his simulator predates the standard and its motion is not in the abstract), "
            "the load (Paul's double peak 0.3-3 kN here; his waveform is not known to us), the lubricant and the "
            "weighing of soaked cups, and the model (constant k, no geometry update, a Hertz contact on a liner where "
            f"Hertz is not fair, no creep). Source: {esc(S['source'])}.</p>")


def wear_study_html(study) -> str:
    """A short table of the wear study (``results/wear_study.nc``): per couple and clearance,
    at each head diameter, the load-sliding integral [N m], the peak contact pressure [MPa]
    and the wear volume per million cycles [mm3] (n/a without a wear factor)."""
    heads = [float(d) * 1e3 for d in study["head_diameter"].values]
    rows = []
    for cp in [str(c) for c in study["couple"].values]:
        origin = str(study["wear_factor_origin"].sel(couple=cp).values)
        for lev in study["clearance"].values:
            s = study.sel(couple=cp, clearance=lev)
            c_um = float(s["radial_clearance"]) * 1e6
            rows.append([f"{esc(cp.replace('_', '-'))} <small>(k: {esc(origin)})</small>", f"{c_um:g}"]
                        + [fmt(v, 3) for v in s["load_sliding_per_cycle"].values]
                        + [fmt(v * 1e-6, 3) for v in s["peak_p_max"].values]
                        + [fmt(v * 1e9, 3) for v in s["wear_volume_per_million_cycles"].values])
    hd = [f"{h:g}" for h in heads]
    header = (["couple", "c (&micro;m)"] + [f"&sum;F|v|dt (N m)<br>{h} mm" for h in hd]
              + [f"peak P<sub>max</sub> (MPa)<br>{h} mm" for h in hd] + [f"V / 10<sup>6</sup> (mm<sup>3</sup>)<br>{h} mm" for h in hd])
    return html_table(header, rows, "wear-study",
                      f"Wear study: steady cycle {int(study.attrs['steady_cycle']) + 1} of {study.attrs['cycles']} per point, "
                      f"case {esc(study.attrs['base_case'])}")


def head_size_html(study, couple: str = "ceramic_on_polyethylene") -> str:
    """Our head-size trend of ``couple`` (the wear study's load-sliding ratios, which are
    Archard's volume ratios for any one k) beside the published simulator trend
    (:data:`hipdyn.analysis.wear_study.HEAD_SIZE_SIMULATOR`)."""
    from ..analysis.wear_study import HEAD_SIZE_SIMULATOR as H, head_size_trend

    pub = H["volume_per_million_mm3"]
    pub_ratio = pub[28.0] / pub[22.0]
    pub_rate = 100.0 * (pub_ratio - 1.0) / (28.0 - 22.0)  # per mm of diameter, as ours
    lo, hi = H["percent_per_mm"]
    rows = []
    if study is not None and couple in [str(c) for c in study["couple"].values]:
        for lev in study["clearance"].values:
            tr = head_size_trend(study, couple, int(lev))
            if tr is None:
                continue
            c_um = float(study["radial_clearance"].sel(couple=couple, clearance=lev)) * 1e6
            rows.append([f"ours, c = {c_um:g} &micro;m", f"{tr['ratio'][26.0]:.3f}", f"{tr['ratio'][28.0]:.3f}",
                         f"{tr['percent_per_mm']:.1f}"])
    if not rows:
        rows.append(["ours", "not in this build: snakemake -j2 wear_study", "", ""])
    rows.append(["published (simulator)", "n/a", f"{pub_ratio:.3f} ({pub[28.0]:g} / {pub[22.0]:g} mm<sup>3</sup>)",
                 f"{pub_rate:.1f} (stated: {lo:g}-{hi:g})"])
    table = html_table(["", "V(26 mm) / V(22 mm)", "V(28 mm) / V(22 mm)", "% per mm (22 to 28 mm)"], rows, "head-size",
                       f"Head-size trend of {esc(couple.replace('_', '-'))} wear, no wear factor involved")
    return (table + f"<p>The published simulator ran a {esc(H['load'])}; ours is the ISO 14242-1 double peak "
            "(0.3-3 kN) with the ISO motion of <code>docs/spatial.md</code>. With one k, Archard's volume scales with "
            "the sliding distance, which grows with the head radius, and with the load, which the head size does "
            f"not change; a measured trend also holds what Archard with one k leaves out. Source: {esc(H['source'])}.</p>")


#: the columns of the wear comparison table (:func:`hipdyn.analysis.wear_compare.comparison_table`) and their headers
WEAR_COMPARE_COLUMNS = (("test", "test"), ("contact_model", "contact model"), ("quantity", "quantity"),
                        ("ours", "ours"), ("published", "published"), ("ratio", "ours / published"),
                        ("what_differs", "what still differs"))


def wear_compare_html(table: list[dict]) -> str:
    """The like-for-like wear comparisons (``results/wear_compare/table.csv``, read by
    :func:`hipdyn.io.wear_compare.read_table`) as a table: ours beside the published value,
    their ratio and what still differs; numbers to 4 digits, text as it is."""
    rows = [[esc(v) if isinstance(v, str) else fmt(v) for v in (r[k] for k, _ in WEAR_COMPARE_COLUMNS)] for r in table]
    return html_table([esc(h) for _, h in WEAR_COMPARE_COLUMNS], rows, "wear-compare")


def worn_cup_html(datasets: dict) -> str:
    """The worn cups (``results/worn_cup/<name>.nc``, ``hipdyn worn-cup``): per entry of
    ``datasets`` (name -> dataset, in the configuration's order) its source, the cycles worn
    [10^6] and the update interval [10^6 cycles], the volume at the end with and without the
    update [mm3], and the cycle counts [10^6] until which the linear extrapolation of the
    volume and of the deepest point holds within the dataset's tolerance (5 %)."""
    rows, tol = [], None
    for name, ds in datasets.items():
        a = ds.attrs
        tol = float(a["linear_tolerance"])
        until = []
        for quantity in ("volume", "max_depth"):
            v = float(a[f"linear_holds_until_{quantity}"])
            until.append(f"beyond {float(a['million_cycles']):g}" if math.isnan(v) else fmt(v * 1e-6, 3))
        rows.append([esc(name), esc(a["worn_cup_source_label"]), f"{float(a['million_cycles']):g}",
                     f"{float(a['update_every_million_cycles']):g}", fmt(float(ds["volume"][-1]) * 1e9, 4),
                     fmt(float(ds["volume_linear"][-1]) * 1e9, 4), *until])
    if not rows:
        return ("<p>The configuration has no <code>worn_cup</code> entry: add one with <code>in_report: true</code> "
                "(docs/spatial.md, section 14) and <code>snakemake -j2</code> builds it with this report.</p>")
    pct = f"{tol:.0%}".replace("%", " %")
    return html_table(["entry", "source", "10<sup>6</sup> cycles", "update every (10<sup>6</sup> cycles)",
                       "volume, updated (mm<sup>3</sup>)", "volume, linear (mm<sup>3</sup>)",
                       f"linear volume within {pct} until (10<sup>6</sup> cycles)",
                       f"linear deepest point within {pct} until (10<sup>6</sup> cycles)"], rows, "worn-cup",
                      "Cups that wear: the surface updated with the elastic-foundation wear map of the steady cycle, "
                      "against the linear extrapolation of its first cycle")
