"""Figures of the parameter studies (beyond the article), in the style of :mod:`.style`.

Each function takes the gathered dataset of one study (:func:`hipdyn.analysis.studies.gather`,
summary quantities on the grid of swept parameters) and returns a matplotlib figure; the
study notebooks save it with :func:`.style.save_figure`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..analysis import claims
from .article import plot_trajectory
from .style import COLOR, PAGE_WIDTH, REF_COLOR, panel_label, panel_letters, plot_series, style

#: summary variable -> (factor from SI, label with unit)
SUMMARY_LABELS = {
    "max_p_max": (1e-6, r"peak $P_{max}$ (MPa)"),
    "mean_p_max": (1e-6, r"cycle-mean $P_{max}$ (MPa)"),
    "max_abs_moment": (1.0, "peak |M| (N m)"),
    "mean_abs_moment": (1.0, "cycle-mean |M| (N m)"),
    "p_max_at_probe": (1e-6, r"$P_{max}$ at t = 0.11 s (MPa)"),
    "impacts_before_settling": (1.0, "impacts before settling"),
    "contact_share": (1.0, "time in contact (%)"),
    "p_max_oscillation": (100.0, r"$P_{max}$ oscillation / mean (%)"),
}

#: swept dimension -> (factor from the config unit, axis label)
DIM_LABELS = {
    "geometry__radial_clearance_um": (1.0, r"radial clearance c ($\mu$m)"),
    "geometry__cup_radius_mm": (1.0, r"cup radius $R_b$ (mm)"),
    "friction__stribeck_velocity_m_per_s": (1e3, r"Stribeck velocity $v_0$ (mm s$^{-1}$)"),
    "friction__decay_s_per_m": (1.0, r"decay $\xi$ (s m$^{-1}$)"),
    "solver__contact__rtol": (1.0, "relative tolerance in contact"),
    "solver__contact__max_step_s": (1e6, r"max. step in contact ($\mu$s)"),
}


def _dim_label(dim):
    return DIM_LABELS.get(dim, (1.0, dim))


def _tick_text(values, factor):
    return [f"{v * factor:g}" for v in values]


def study_maps(ds: xr.Dataset, variables, reference: dict | None = None, relative: bool = False):
    """One heat map per summary variable over the two swept parameters of a study.

    Parameters
    ----------
    ds : Dataset
        A gathered study with exactly two dimensions.
    variables : list of str
        Summary variables (keys of :data:`SUMMARY_LABELS`).
    reference : dict, optional
        {dim: value} of the reference point (e.g. the article's case), outlined on every map.
    relative : bool
        Show the change relative to the reference point in % instead of the values.
    """
    if len(ds[variables[0]].dims) != 2:
        raise ValueError(f"study_maps: needs a two-parameter study, got dims {ds[variables[0]].dims}")
    dim_y, dim_x = ds[variables[0]].dims
    fy, ly = _dim_label(dim_y)
    fx, lx = _dim_label(dim_x)
    n = len(variables)
    ncol = 2 if n > 1 else 1
    nrow = int(np.ceil(n / ncol))
    with style():
        fig, axes = plt.subplots(nrow, ncol, figsize=(PAGE_WIDTH, 2.6 * nrow), squeeze=False, constrained_layout=True)
        for ax, name, letter in zip(axes.flat, variables, panel_letters(n)):
            factor, lab = SUMMARY_LABELS[name]
            z = ds[name].values * factor
            if relative:
                ref = float(ds[name].sel(reference).values) * factor
                z = 100.0 * (z / ref - 1.0)
                lab = f"change of {lab.split(' (')[0]} (%)"
                vmax = max(float(np.nanmax(np.abs(z))), 1e-9)
                im = ax.imshow(z, origin="lower", aspect="auto", cmap="RdBu_r", vmin=-vmax, vmax=vmax)
            else:
                im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
            for (i, j), v in np.ndenumerate(z):
                if np.isfinite(v):
                    ax.text(j, i, f"{v:.3g}", ha="center", va="center", fontsize=6,
                            color="white" if not relative else "black")
            ax.set_xticks(range(ds.sizes[dim_x]), _tick_text(ds[dim_x].values, fx))
            ax.set_yticks(range(ds.sizes[dim_y]), _tick_text(ds[dim_y].values, fy))
            ax.set_xlabel(lx)
            ax.set_ylabel(ly)
            ax.grid(False)
            if reference:
                i = int(np.flatnonzero(ds[dim_y].values == reference[dim_y])[0])
                j = int(np.flatnonzero(ds[dim_x].values == reference[dim_x])[0])
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=1.5, ec="red"))
            fig.colorbar(im, ax=ax, label=lab, shrink=0.9)
            panel_label(ax, letter)
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
    return fig


def convergence_plot(ds: xr.Dataset, variables=("p_max_at_probe", "max_p_max", "max_abs_moment"),
                     criterion_pct: float = 0.1):
    """Relative change of summary quantities against the tolerance, one line per maximum
    step, taking the tightest setting (smallest rtol and step) as the reference [%]; the
    dashed line is the ``criterion_pct`` criterion.  The legend is above the panels, and
    each y axis reaches 12 % of its span (at least a third of a decade) beyond the data and
    the criterion, so that neither the legend nor the criterion's label sits on a point or
    on the frame."""
    dim_tol, dim_step = "solver__contact__rtol", "solver__contact__max_step_s"
    ref = {dim_tol: float(ds[dim_tol].min()), dim_step: float(ds[dim_step].min())}
    fs, _ = _dim_label(dim_step)
    with style():
        fig, axes = plt.subplots(1, len(variables), figsize=(PAGE_WIDTH, 2.6), constrained_layout=True)
        for ax, name, letter in zip(np.atleast_1d(axes), variables, panel_letters(len(variables))):
            r = float(ds[name].sel(ref))
            shown = [criterion_pct]
            for step in ds[dim_step].values:
                rel = np.abs(ds[name].sel({dim_step: step}).values / r - 1.0) * 100.0
                rel = np.where(rel == 0.0, np.nan, rel)  # the reference itself
                shown.extend(rel[np.isfinite(rel)])
                ax.loglog(ds[dim_tol].values, rel, "o-", ms=3, label=f"max step {step * fs:g} $\\mu$s")
            lo, hi = np.log10(min(shown)), np.log10(max(shown))
            pad = max(1 / 3, 0.12 * (hi - lo))  # decades: room for the criterion's label
            ax.set_ylim(10 ** (lo - pad), 10 ** (hi + pad))
            ax.axhline(criterion_pct, color="0.4", lw=0.6, ls="--")
            ax.annotate(f"{criterion_pct:g} %", (0.0, criterion_pct), xycoords=("axes fraction", "data"),
                        xytext=(3, 1.5), textcoords="offset points", va="bottom", fontsize=6, color="0.3")
            ax.set_xlabel("relative tolerance in contact")
            ax.set_ylabel(f"|change| of {SUMMARY_LABELS[name][1].split(' (')[0]} (%)")
            panel_label(ax, letter)
        handles, labels = np.atleast_1d(axes)[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside upper center", ncol=len(labels), frameon=False,
                   title=f"reference (not drawn): rtol {ref[dim_tol]:g} with max step {ref[dim_step] * fs:g} $\\mu$s",
                   title_fontsize=7)
    return fig


#: verdict -> colour of the claims matrix (green, amber, red, grey)
VERDICT_COLORS = {
    "supported": "#2e7d32",
    "partly supported": "#f2a900",
    "contradicted": "#c62828",
    "not evaluated": "#9e9e9e",
}
def variant_scores(ds: xr.Dataset) -> dict:
    """Claims score (:func:`hipdyn.analysis.claims.score`) of each variant of a model-variants
    study."""
    return {str(v): claims.score(np.ravel(ds["claim_verdict"].sel(variant=v).values)) for v in ds["variant"].values}


def best_variants(ds: xr.Dataset, n: int = 2, exclude=("default",)) -> list[str]:
    """The ``n`` variants with the highest claims score (ties: configuration order)."""
    scores = variant_scores(ds)
    order = [v for v in scores if v not in exclude]
    return sorted(order, key=lambda v: -scores[v])[:n]


def _claims_matrix_on(fig, ds: xr.Dataset):
    variants = [str(v) for v in ds["variant"].values]
    claim_ids = [str(c) for c in ds["claim"].values]
    scores = variant_scores(ds)
    ax = fig.subplots()
    for i, v in enumerate(variants):
        for j, c in enumerate(claim_ids):
            verdict = str(ds["claim_verdict"].sel(variant=v, claim=c).values)
            ax.add_patch(plt.Rectangle((j, i), 0.96, 0.92, color=VERDICT_COLORS.get(verdict, "white")))
    ax.set_xlim(0, len(claim_ids))
    ax.set_ylim(len(variants), 0)
    ax.set_xticks(np.arange(len(claim_ids)) + 0.48, claim_ids)
    ax.set_yticks(np.arange(len(variants)) + 0.46, [f"{v} ({scores[v]:g})" for v in variants])
    ax.tick_params(length=0)
    for side in ("top", "right", "bottom", "left"):
        ax.spines[side].set_visible(False)
    handles = [plt.Rectangle((0, 0), 1, 1, color=col) for col in VERDICT_COLORS.values()]
    ax.legend(handles, list(VERDICT_COLORS), ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.04 - 0.5 / len(variants)),
              frameon=False, fontsize=6)
    ax.grid(False)
    ax.set_title("verdict per claim; in brackets the score (supported 1, partly 0.5)", loc="right", fontsize=7)
    panel_label(ax, "a")


def _variant_cases_on(fig, ds_by_variant: dict, c_mm: float, first_letter: int = 0):
    n = len(ds_by_variant)
    letters = panel_letters(first_letter + 2 * n)[first_letter:]
    axes = fig.subplots(2, n, squeeze=False)
    for k, (v, ds) in enumerate(ds_by_variant.items()):
        t = ds["time"].values
        ax = axes[0, k]
        ax.plot(t, ds["p_max_qs"].values * 1e-6, color=REF_COLOR, lw=0.6, ls="--", label="quasi-static")
        plot_series(ax, t, ds["p_max_dyn"].values * 1e-6, color=COLOR, label="dynamic")
        ax.set_xlim(t[0], t[-1])
        ax.set_xlabel("time (s)")
        if k == 0:
            ax.set_ylabel(r"$P_{max}$ (MPa)")
            ax.legend(loc="lower center", fontsize=6)
        ax.set_title(v, loc="right")
        panel_label(ax, letters[k])
        ax = axes[1, k]
        plot_trajectory(ax, ds, c_mm, lw=0.6)
        if k > 0:
            ax.set_ylabel("")
        panel_label(ax, letters[n + k])


def model_variants_figure(ds: xr.Dataset, ds_by_variant: dict, c_mm: float):
    """The model-variants study in one figure: (a) the verdict on each of the article's claims
    (columns) under each variant (rows), with each variant's claims score; below, Fig. 8d
    (P_max over the cycle, dynamic and quasi-static) and Fig. 10a (the ball-centre
    trajectory in the clearance circle of radius ``c_mm`` [mm]) of one case under the variants
    of ``ds_by_variant`` (variant -> case dataset)."""
    n_rows = ds.sizes["variant"]
    top = 0.28 * n_rows + 1.2
    with style():
        fig = plt.figure(figsize=(PAGE_WIDTH, top + 4.6), layout="constrained")
        upper, lower = fig.subfigures(2, 1, height_ratios=[top, 4.6])
        _claims_matrix_on(upper, ds)
        _variant_cases_on(lower, ds_by_variant, c_mm, first_letter=1)
    return fig


def variant_sweep_maps(ds: xr.Dataset, case: str, variable: str = "p_max_oscillation", ncols: int = 4):
    """One small heat map per model variant of ``variable`` of ``case`` over the two swept
    parameters of a model-variants study with ``parameters`` (for example v0 x xi), with the
    value in each cell and, in each title, the best verdict on claim C5 over the grid."""
    gdims = [d for d in ds[variable].dims if d not in ("variant", "case")]
    if len(gdims) != 2:
        raise ValueError(f"variant_sweep_maps: needs two swept parameters, got {gdims}")
    dim_y, dim_x = gdims
    fy, ly = _dim_label(dim_y)
    fx, lx = _dim_label(dim_x)
    factor, lab = SUMMARY_LABELS[variable]
    variants = [str(v) for v in ds["variant"].values]
    rank = {"supported": 3, "partly supported": 2, "contradicted": 1, "not evaluated": 0}
    nrow = int(np.ceil(len(variants) / ncols))
    z_all = ds[variable].sel(case=case).values * factor
    vmin, vmax = np.nanmin(z_all), np.nanmax(z_all)
    with style():
        fig, axes = plt.subplots(nrow, ncols, figsize=(PAGE_WIDTH, 1.9 * nrow + 0.6), squeeze=False,
                                 constrained_layout=True)
        for ax, v, letter in zip(axes.flat, variants, panel_letters(len(variants))):
            z = ds[variable].sel(variant=v, case=case).transpose(dim_y, dim_x).values * factor
            mesh = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis", vmin=vmin, vmax=vmax)
            for (iy, ix), val in np.ndenumerate(z):
                ax.text(ix, iy, f"{val:.3g}", ha="center", va="center", fontsize=5, color="white")
            ax.set_xticks(range(ds.sizes[dim_x]), _tick_text(ds[dim_x].values, fx), fontsize=5)
            ax.set_yticks(range(ds.sizes[dim_y]), _tick_text(ds[dim_y].values, fy), fontsize=5)
            if "claim_verdict" in ds and "C5" in ds["claim"].values:
                c5 = [str(x) for x in np.ravel(ds["claim_verdict"].sel(variant=v, claim="C5").values)]
                best = max(c5, key=lambda x: rank.get(x, 0))
                ax.set_title(f"{v}\nC5 at best: {best}", fontsize=5.5)
            else:
                ax.set_title(v, fontsize=6)
            ax.grid(False)
            panel_label(ax, letter)
        for ax in list(axes.flat)[len(variants):]:
            ax.set_visible(False)
        fig.supxlabel(lx, fontsize=7)
        fig.supylabel(ly, fontsize=7)
        fig.colorbar(mesh, ax=axes, shrink=0.6, label=f"{lab}, case {case}")
    return fig


def variant_sweep_lines(ds: xr.Dataset, variable: str = "p_max_oscillation"):
    """``variable`` over the one swept parameter of a model-variants study, one panel per case
    and one line per variant (a failed point is a gap)."""
    gdims = [d for d in ds[variable].dims if d not in ("variant", "case")]
    if len(gdims) != 1:
        raise ValueError(f"variant_sweep_lines: needs one swept parameter, got {gdims}")
    (dim,) = gdims
    f, label = _dim_label(dim)
    factor, lab = SUMMARY_LABELS[variable]
    cases = [str(c) for c in ds["case"].values]
    with style():
        fig, axes = plt.subplots(1, len(cases), figsize=(PAGE_WIDTH, 2.2), squeeze=False, constrained_layout=True)
        for ax, case, letter in zip(axes.flat, cases, panel_letters(len(cases))):
            for v in ds["variant"].values:
                ax.plot(ds[dim].values * f, ds[variable].sel(variant=v, case=case).values * factor, "o-", ms=3,
                        label=str(v))
            ax.set_xscale("log")
            ax.set_xlabel(label)
            ax.set_ylabel(lab)
            ax.set_title(case, loc="right")
            panel_label(ax, letter)
        axes.flat[0].legend(fontsize=6)
    return fig


def relative_range(spread: xr.DataArray) -> xr.DataArray:
    """(max - min) / |mean| over the members, from a ``*_spread`` variable of an ensemble
    (:func:`hipdyn.analysis.studies.gather_ensemble`); NaN where the mean is 0 or undefined."""
    mean = abs(spread.sel(statistic="mean"))
    return ((spread.sel(statistic="max") - spread.sel(statistic="min")) / mean.where(mean > 0)).drop_vars("statistic")


def ensemble_spread_maps(ds: xr.Dataset, variables=("max_p_max", "mean_p_max", "mean_abs_moment", "p_max_oscillation")):
    """The spread of an ensemble: per relative perturbation eps (columns of panels), a heat
    map of log10 of the relative range (max - min) / |mean| over the members of each summary
    quantity in ``variables`` (columns) for each (variant, case) (rows); below, when the
    ensemble evaluated any claim, the same for the claim values (rows: variants). Cells with
    no range (all members equal) show -16, the round-off of a double."""
    eps = ds["initial_position_relative"].values
    variants = [str(v) for v in ds["variant"].values]
    cases = [str(c) for c in ds["case"].values]
    rows = [(v, c) for v in variants for c in cases]
    row_labels = [f"{v} / {c}" if len(variants) > 1 else c for v, c in rows]
    evaluated = "claim_value_spread" in ds and bool(np.any(ds["claim_value_spread"].sel(statistic="count") > 0))
    n_panels = 2 if evaluated else 1

    def log_range(a):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.log10(np.maximum(a, 1e-16))

    with style():
        height = 0.12 * len(rows) + 1.0 + (0.14 * len(variants) + 1.0 if evaluated else 0.0)
        fig, axes = plt.subplots(n_panels, len(eps), figsize=(PAGE_WIDTH, height), squeeze=False, layout="constrained")
        letters = iter(panel_letters(n_panels * len(eps)))
        mesh = None
        for k, e in enumerate(eps):
            z = np.array([[float(relative_range(ds[f"{name}_spread"]).sel(initial_position_relative=e, variant=v, case=c))
                           for name in variables] for v, c in rows])
            ax = axes[0, k]
            mesh = ax.imshow(log_range(z), aspect="auto", cmap="magma", vmin=-16, vmax=0)
            ax.set_xticks(range(len(variables)), [SUMMARY_LABELS[n][1] for n in variables], rotation=30, ha="right", fontsize=5)
            ax.set_yticks(range(len(rows)), row_labels if k == 0 else [], fontsize=4.5)
            ax.set_title(f"eps = {e:g}", fontsize=7)
            ax.grid(False)
            panel_label(ax, next(letters))
            if evaluated:
                rr = relative_range(ds["claim_value_spread"]).sel(initial_position_relative=e)
                ax = axes[1, k]
                ax.imshow(log_range(rr.transpose("variant", "claim").values), aspect="auto", cmap="magma", vmin=-16, vmax=0)
                ax.set_xticks(range(ds.sizes["claim"]), [str(c) for c in ds["claim"].values], fontsize=5)
                ax.set_yticks(range(len(variants)), variants if k == 0 else [], fontsize=5)
                ax.set_title("claim values", fontsize=6)
                ax.grid(False)
                panel_label(ax, next(letters))
        fig.colorbar(mesh, ax=axes, shrink=0.6, label="log10 (max - min) / |mean| over the members")
    return fig


#: the summary quantities of :func:`study_overview`
OVERVIEW = ("max_p_max", "mean_p_max", "max_abs_moment", "mean_abs_moment")


def study_overview(ds: xr.Dataset, variables=OVERVIEW):
    """A first figure of any study, for a study without its own notebook.

    A model-variants study: the claims matrix (at the first point of its swept parameters,
    if any).  A grid study: with one swept parameter a line per summary quantity; with two,
    :func:`study_maps`; with more, the maps over the first two with every other parameter at
    its first value (named in the figure's title).
    """
    if "claim_verdict" in ds:
        extra = {d: 0 for d in ds["claim_verdict"].dims if d not in ("variant", "claim")}
        sub = ds.isel(extra)
        with style():
            fig = plt.figure(figsize=(PAGE_WIDTH, 0.28 * sub.sizes["variant"] + 1.2), layout="constrained")
            _claims_matrix_on(fig, sub)
            if extra:
                fig.suptitle("at " + ", ".join(f"{_dim_label(d)[1]} = {sub[d].item() * _dim_label(d)[0]:g}" for d in extra),
                             fontsize=7)
        return fig
    dims = list(ds[variables[0]].dims)
    if len(dims) == 1:
        (dim,) = dims
        f, label = _dim_label(dim)
        with style():
            fig, axes = plt.subplots(1, len(variables), figsize=(PAGE_WIDTH, 2.2), squeeze=False, constrained_layout=True)
            for ax, name, letter in zip(axes.flat, variables, panel_letters(len(variables))):
                factor, lab = SUMMARY_LABELS[name]
                ax.plot(ds[dim].values * f, ds[name].values * factor, "o-", ms=3, color=COLOR)
                ax.set_xlabel(label)
                ax.set_ylabel(lab)
                panel_label(ax, letter)
        return fig
    rest = {d: 0 for d in dims[2:]}
    fig = study_maps(ds.isel(rest), list(variables))
    if rest:
        sub = ds.isel(rest)
        fig.suptitle("at " + ", ".join(f"{_dim_label(d)[1]} = {sub[d].item() * _dim_label(d)[0]:g}" for d in rest),
                     fontsize=7)
    return fig
