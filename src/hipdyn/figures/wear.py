"""Figures of the spatial model (beyond the article), from the datasets written by ``hipdyn
wear``, ``hipdyn spatial-case`` and ``hipdyn wear-study``: the wear depth map of the steady
cycle on the cup and the wear volume against cycles (``results/wear/<case>.nc``,
:func:`plot_wear`); the head centre's path and the moment components over the steady cycle
(``results/spatial/<case>.nc`` and ``results/spatial_cases/<case>.nc``, :func:`plot_spatial`);
the wear study (``results/wear_study.nc``, :func:`plot_wear_study`).

The notebooks ``notebooks/wear.ipynb``, ``spatial.ipynb`` and ``wear_study.ipynb`` draw them;
they open their dataset with :func:`load_wear_run`, :func:`load_spatial_case` or
:func:`load_wear_study`, which refuse a file that is not the run the configuration asks for.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..io.provenance import ProvenanceError
from .style import COLOR, PAGE_WIDTH, panel_label, style

# ---------------------------------------------------------------------------------------
# the datasets, checked against the configuration
# ---------------------------------------------------------------------------------------
#: what each figure reads of its dataset (variables, attributes) and the command that writes one
DATASET_INPUTS = {
    "wear": (("depth_per_cycle", "polar", "azimuth", "volume_per_cycle", "cycle"),
             ("case", "couple", "steady_cycle", "volume_per_million_cycles_mm3"), "hipdyn wear"),
    "spatial": (("time", "position", "moment"), ("case", "period_s"), "hipdyn wear or hipdyn spatial-case"),
    "wear_study": (("head_diameter", "couple", "clearance", "radial_clearance", "load_sliding_per_cycle",
                    "wear_volume_per_million_cycles", "wear_factor", "wear_factor_origin", "peak_p_max",
                    "peak_abs_moment"), ("wear_study_sha256",), "hipdyn wear-study"),
    # the worn cup's figure (hipdyn.figures.worn_cup)
    "worn_cup": (("cycles", "volume", "volume_linear", "max_depth", "max_depth_linear", "depth", "polar", "azimuth"),
                 ("worn_cup", "worn_cup_sha256", "worn_cup_source_label", "couple", "liner_thickness_mm",
                  "linear_tolerance", "linear_holds_until_volume", "linear_holds_until_max_depth"), "hipdyn worn-cup"),
}
#: the two datasets ``hipdyn wear`` writes for a wear run: its wear map and its spatial trajectory
RUN_KINDS = ("wear", "spatial")


def _require(ds: xr.Dataset, key: str, path, kind: str) -> xr.Dataset:
    """``ds`` if it has what the ``kind`` figure reads (:data:`DATASET_INPUTS`), else a
    one-line ProvenanceError naming the parameter ``key``, the file and the first lack."""
    variables, attrs, writer = DATASET_INPUTS[kind]
    missing = [v for v in variables if v not in ds.variables] + [a for a in attrs if a not in ds.attrs]
    if missing:
        raise ProvenanceError(f"{key}: {str(path)!r} is not a {kind} dataset ({writer} writes one): it lacks "
                              f"{missing[0]!r}" + (f" and {len(missing) - 1} more" if len(missing) > 1 else ""))
    return ds


def _load(key: str, path, kind: str, make: str) -> xr.Dataset:
    """The NetCDF file ``path`` (the notebook parameter ``key``), loaded, with what the
    ``kind`` figure reads.  A missing file raises FileNotFoundError with the command
    ``make`` that writes it; a file that is not NetCDF, or lacks a variable, ProvenanceError."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"{key}: {str(path)!r} does not exist (make it with: {make})")
    try:
        ds = xr.load_dataset(p)
    except (OSError, ValueError, RuntimeError) as exc:
        reason = (str(exc).splitlines() or [type(exc).__name__])[0][:80]
        raise ProvenanceError(f"{key}: {str(path)!r} is not a NetCDF dataset ({reason})") from None
    return _require(ds, key, path, kind)


def wear_run_settings(cfg, run: str) -> dict:
    """The settings that the configuration's wear run ``run`` (section ``wear``) fixes and that
    its datasets record as attributes: case, couple, head diameter [mm], wear factor [mm3
    N-1 m-1] (the run's, else the couple's of checked source), cup inclination and anteversion
    [deg] (default 0, the schema's) and, when the run names one, the engine."""
    from ..model.materials import COUPLES

    spec = cfg.wear_runs.get(run)
    if spec is None:
        known = ", ".join(cfg.wear_runs) or "none"
        raise KeyError(f"wear.{run}: not a wear run of the configuration (its wear runs: {known})")
    couple = spec["couple"]
    factor = spec.get("wear_factor_mm3_per_Nm", COUPLES[couple].wear_factor_mm3_per_Nm)
    settings = {"case": run, "couple": couple, "head_diameter_mm": float(spec["head_diameter_mm"]),
                "wear_factor_mm3_per_Nm": float(factor),
                "cup_inclination_deg": float(spec.get("cup_inclination_deg", 0.0)),
                "cup_anteversion_deg": float(spec.get("cup_anteversion_deg", 0.0))}
    if "engine" in spec:
        settings["engine"] = spec["engine"]
    return settings


def recorded_cycles(ds: xr.Dataset, kind: str) -> int:
    """The walking cycles a wear run's dataset holds: the length of ``cycle`` (wear map) or
    the trajectory's span over the period ``period_s`` (spatial trajectory)."""
    if kind == "wear":
        return int(ds.sizes["cycle"])
    t = ds["time"].values
    return int(round(float(t[-1] - t[0]) / float(ds.attrs["period_s"]))) if t.size else 0


def load_wear_run(path, cfg, run: str, kind: str = "wear", key: str | None = None) -> xr.Dataset:
    """The dataset of the configuration's wear run ``run`` at ``path``: its wear map and
    volumes (``kind`` "wear", ``results/wear/<run>.nc``) or its spatial trajectory ("spatial",
    ``results/spatial/<run>.nc``), both written by ``hipdyn wear``, loaded.

    The file must record the settings :func:`wear_run_settings` gives, the run's cycles
    (:func:`recorded_cycles`) and its motion (a gait CSV of the configured file name, or the
    ISO 14242-1 motion); the base case's configuration is not recorded in these files, so it
    is not checked.  ``key`` names the notebook parameter in the messages (default
    ``<kind>_path``).

    Raises
    ------
    FileNotFoundError
        No such file (the message gives the command that writes it).
    ProvenanceError
        Not NetCDF, lacking what the figure reads, or another run's file: one line naming
        the parameter, the file, the attribute and the recorded and configured values.
    KeyError
        ``run`` is not a wear run of ``cfg``.
    """
    if kind not in RUN_KINDS:
        raise ValueError(f"kind: {kind!r} must be one of {', '.join(RUN_KINDS)}")
    key = key or f"{kind}_path"
    expected = wear_run_settings(cfg, run)
    spec = cfg.wear_runs[run]
    ds = _load(key, path, kind, f"hipdyn wear {run} (snakemake -j2 wear)")
    expected["cycles"] = int(spec["cycles"])
    # NetCDF attributes read back as numpy scalars: compared and named as Python numbers
    recorded = {name: np.asarray(ds.attrs.get(name)).tolist() for name in expected if name != "cycles"}
    recorded["cycles"] = recorded_cycles(ds, kind)
    for name, value in expected.items():
        if recorded[name] != value:
            raise ProvenanceError(f"{key}: {str(path)!r} records {name} {recorded[name]!r}, but the configuration's "
                                  f"wear.{run} gives {value!r} (rerun it: snakemake -j2 wear, or give this run's file)")
    motion = str(ds.attrs.get("motion", ""))
    gait = cfg.gait_path(run)
    if gait is None:
        same, wanted = motion.startswith("ISO 14242-1"), "the ISO 14242-1 motion"
    else:
        prefix = "gait CSV "
        same = motion.startswith(prefix) and Path(motion[len(prefix):]).name == gait.name
        wanted = f"the gait CSV {gait.name}"
    if not same:
        raise ProvenanceError(f"{key}: {str(path)!r} records motion {motion!r}, but the configuration's wear.{run} "
                              f"gives {wanted} (rerun it: snakemake -j2 wear, or give this run's file)")
    return ds


def load_spatial_case(path, cfg, case: str, key: str = "spatial_path") -> xr.Dataset:
    """The trajectory of ``case`` of ``cfg`` run in the spatial model by ``hipdyn spatial-case``
    (``results/spatial_cases/<case>.nc``), loaded after :func:`hipdyn.io.cases.checked_case`
    found it to be that case with that configuration (FileNotFoundError: no such file,
    ProvenanceError: another case or configuration, or lacking what the figure reads)."""
    from ..io.cases import checked_case

    if not Path(path).is_file():
        raise FileNotFoundError(f"{key}: {str(path)!r} does not exist (make it with: hipdyn spatial-case {case} "
                                f"--out {path})")
    try:
        ds = checked_case(path, cfg, case)
    except ProvenanceError as exc:
        raise ProvenanceError(f"{key}: {exc}") from None
    return _require(ds, key, path, "spatial")


#: where a spatial trajectory comes from (the ``source`` of :func:`load_spatial`)
SPATIAL_SOURCES = ("wear", "spatial_case")


def load_spatial(path, cfg, case: str, source: str, key: str = "spatial_path") -> xr.Dataset:
    """A spatial trajectory for :func:`plot_spatial`, checked as its ``source`` requires: the
    trajectory of the wear run ``case`` (``source`` "wear", ``results/spatial/<case>.nc``,
    :func:`load_wear_run`) or the case ``case`` run as configured ("spatial_case",
    ``results/spatial_cases/<case>.nc``, :func:`load_spatial_case`)."""
    if source == "wear":
        return load_wear_run(path, cfg, case, "spatial", key=key)
    if source == "spatial_case":
        return load_spatial_case(path, cfg, case, key=key)
    raise ValueError(f"source: {source!r} must be one of {', '.join(SPATIAL_SOURCES)}")


def load_wear_study(path, cfg, key: str = "study_path") -> xr.Dataset:
    """The wear study ``results/wear_study.nc`` (``hipdyn wear-study``), loaded after checking
    that it records the fingerprint of the configuration's ``wear_study`` section and base
    case (``wear_study_sha256``, :func:`hipdyn.io.wear_study_dataset.study_fingerprint`)."""
    from ..io.wear_study_dataset import study_fingerprint

    if cfg.wear_study is None:
        raise KeyError("wear_study: the configuration has no wear study")
    ds = _load(key, path, "wear_study", "snakemake -j2 wear_study")
    expected, recorded = study_fingerprint(cfg), ds.attrs["wear_study_sha256"]
    if recorded != expected:
        raise ProvenanceError(f"{key}: {str(path)!r} records wear_study_sha256 {str(recorded)[:12]}, but the "
                              f"configuration's wear study has {expected[:12]} (rerun it: snakemake -j2 wear_study)")
    return ds


# ---------------------------------------------------------------------------------------
# the figures
# ---------------------------------------------------------------------------------------


def plot_wear(wear: xr.Dataset):
    """Two panels: (a) the wear depth of the steady cycle extrapolated linearly to 10^6
    cycles [um] on the cup, seen from its opening (azimuth phi as the angle, polar angle beta
    from the pole as the radius, 90 deg at the rim); (b) the Archard volume of each simulated
    cycle [1e-6 mm3] and its cumulative sum, with the steady cycle marked.  Returns the figure."""
    depth_um = wear["depth_per_cycle"].values * 1e6 * 1e6  # m per cycle -> um per 1e6 cycles
    beta = wear["polar"].values  # rad, as every angle of a dataset
    phi = wear["azimuth"].values
    db, dp = beta[1] - beta[0], phi[1] - phi[0]
    b_edges = np.concatenate([beta - db / 2, [beta[-1] + db / 2]])
    p_edges = np.concatenate([phi - dp / 2, [phi[-1] + dp / 2]])
    vols = wear["volume_per_cycle"].values * 1e15  # m3 -> 1e-6 mm3
    cycles = wear["cycle"].values + 1
    steady = int(wear.attrs["steady_cycle"])
    with style():
        fig = plt.figure(figsize=(PAGE_WIDTH, 3.1))
        ax = fig.add_subplot(1, 2, 1, projection="polar")
        mesh = ax.pcolormesh(p_edges, np.degrees(b_edges), depth_um, shading="flat", cmap="viridis")
        ax.set_ylim(0, 90)
        ax.set_yticks([30, 60, 90])
        ax.set_yticklabels(["β 30°", "60°", "90°"])
        # the polar-angle labels between the 135 and 180 deg azimuth labels, clear of both
        ax.set_rlabel_position(157.5)
        ax.set_xlabel(r"azimuth $\varphi$ = atan2(z, x); radius: polar angle from the pole")
        fig.colorbar(mesh, ax=ax, pad=0.12, label=r"wear depth per $10^6$ cycles ($\mu$m, linear)")
        panel_label(ax, "a")
        ax2 = fig.add_subplot(1, 2, 2)
        ax2.bar(cycles, vols, color=COLOR, alpha=0.5, label="volume of the cycle")
        ax2.plot(cycles, np.cumsum(vols), "o-", color="k", label="cumulative volume")
        ax2.axvline(steady + 1, color="0.5", ls=":", label=f"steady cycle ({steady + 1})")
        ax2.set_xlabel("cycle")
        ax2.set_ylabel(r"Archard wear volume ($10^{-6}$ mm$^3$)")
        ax2.set_xticks(cycles)
        per_million = wear.attrs["volume_per_million_cycles_mm3"]
        ax2.set_title(f"{wear.attrs['couple'].replace('_', '-')}: {per_million:.3g} mm$^3$ per $10^6$ cycles", loc="right")
        ax2.legend(loc="upper left")
        panel_label(ax2, "b")
        fig.tight_layout()
    return fig


def steady_cycle(spatial: xr.Dataset) -> xr.Dataset:
    """The samples of the last whole walking cycle of a spatial trajectory (attribute
    ``period_s``; the whole span when the dataset does not give the period)."""
    t = spatial["time"].values
    period = spatial.attrs.get("period_s")
    if period is None or t[-1] - t[0] < period:
        return spatial
    return spatial.isel(time=t >= t[-1] - period + 0.5 * (t[1] - t[0]))


def plot_spatial(spatial: xr.Dataset):
    """The head centre's path and the moment of the steady cycle of a spatial run (from
    ``results/spatial/<case>.nc``): (a-c) the path of the head centre relative to the cup
    centre in the cup frame [um], projected on the sagittal (x-y), transverse (x-z) and
    frontal (z-y) planes, coloured by the time in the cycle, on one scale (the clearance c
    is written in (b): the head penetrates the liner by |r| - c); (d) the components M_x,
    M_y, M_z and |M| of the moment that drives the prescribed rotation [N m]
    (I omega' - (R_j n) x F_t, docs/spatial.md section 2) over the cycle.  Returns the figure."""
    cyc = steady_cycle(spatial)
    t = cyc["time"].values
    tc = t - t[0]
    pos = {k: cyc["position"].sel(component=k).values * 1e6 for k in ("x", "y", "z")}
    m = cyc["moment"].values
    c_um = spatial.attrs.get("radial_clearance_um")
    # one scale for the three views: the largest extent of the path, centred on each coordinate
    half = 0.58 * max(float(np.ptp(v)) for v in pos.values()) + 1e-3
    mid = {k: 0.5 * (v.min() + v.max()) for k, v in pos.items()}
    with style():
        fig = plt.figure(figsize=(PAGE_WIDTH, 5.8), layout="constrained")
        grid = fig.add_gridspec(2, 3, height_ratios=[1.0, 0.8])
        views = [("x", "y", "sagittal"), ("x", "z", "transverse"), ("z", "y", "frontal")]
        for i, (hname, vname, plane) in enumerate(views):
            ax = fig.add_subplot(grid[0, i])
            sc = ax.scatter(pos[hname], pos[vname], c=tc, s=0.5, cmap="viridis", rasterized=True)
            ax.set_xlim(mid[hname] - half, mid[hname] + half)
            ax.set_ylim(mid[vname] - half, mid[vname] + half)
            ax.set_aspect("equal", adjustable="box")
            ax.set_xlabel(f"{hname} ($\\mu$m)")
            ax.set_ylabel(f"{vname} ($\\mu$m)")
            ax.set_title(plane, loc="right")
            panel_label(ax, "abc"[i])
        if c_um:  # beyond |r| = c the head penetrates the liner by |r| - c
            fig.axes[1].text(0.03, 0.03, f"clearance c = {c_um:.0f} $\\mu$m", transform=fig.axes[1].transAxes,
                             ha="left", va="bottom")
        fig.colorbar(sc, ax=fig.axes[2], label="time in the cycle (s)")
        ax = fig.add_subplot(grid[1, :])
        for k, name in enumerate(("x", "y", "z")):
            ax.plot(tc, m[k], lw=0.8, label=f"$M_{name}$")
        ax.plot(tc, np.sqrt((m * m).sum(axis=0)), color="k", lw=0.8, label="|M|")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_xlabel("time in the cycle (s)")
        ax.set_ylabel("moment (N m)")
        ax.set_xlim(tc[0], tc[-1])
        ax.legend(loc="upper right", ncol=4)
        panel_label(ax, "d")
    return fig


#: colour of each bearing couple in the wear study's figure
COUPLE_COLORS = {"ceramic_on_polyethylene": "#0b4f9c", "metal_on_polyethylene": "#2e8b57",
                 "ceramic_on_ceramic": "#c0392b", "metal_on_metal": "#8e44ad"}
LEVEL_MARKERS = ("o", "s", "^", "D", "v", "P")


def plot_wear_study(study: xr.Dataset):
    """The wear study (``results/wear_study.nc``) against head diameter [mm], one line per
    couple (colour) and clearance (marker, the clearance in um in the legend): (a) the
    load-sliding integral sum F_n |v_t| dt of the steady cycle [N m], which compares every
    couple; (b) the Archard wear volume per 10^6 cycles [mm3], only for couples with a wear
    factor (the legend says whether it is sourced or the user's); (c) peak contact pressure
    [MPa], on a log scale; (d) peak |M| [N m].  Returns the figure."""
    heads = study["head_diameter"].values * 1e3
    couples = [str(c) for c in study["couple"].values]
    panels = [("load_sliding_per_cycle", 1.0, r"$\sum F_n |v_t|\, dt$ per cycle (N m)"),
              ("wear_volume_per_million_cycles", 1e9, r"wear volume per $10^6$ cycles (mm$^3$)"),
              ("peak_p_max", 1e-6, r"peak $P_{max}$ (MPa)"),
              ("peak_abs_moment", 1.0, r"peak $|M|$ (N m)")]
    with style():
        fig, axes = plt.subplots(2, 2, figsize=(PAGE_WIDTH, 5.6), sharex=True)
        for ax, (var, sc, ylabel), letter in zip(axes.flat, panels, "abcd"):
            drawn = 0
            for cp in couples:
                color = COUPLE_COLORS.get(cp, "0.3")
                for lev in study["clearance"].values:
                    y = study[var].sel(couple=cp, clearance=lev).values * sc
                    if not np.isfinite(y).any():
                        continue
                    c_um = float(study["radial_clearance"].sel(couple=cp, clearance=lev)) * 1e6
                    ax.plot(heads, y, marker=LEVEL_MARKERS[int(lev) % len(LEVEL_MARKERS)], ms=3.5, color=color,
                            lw=0.8, alpha=1.0 - 0.25 * int(lev) / max(1, study.sizes["clearance"] - 1),
                            label=f"{cp.replace('_', '-')}, c = {c_um:g} $\\mu$m")
                    drawn += 1
            ax.set_ylabel(ylabel)
            if var == "peak_p_max":  # polyethylene and hard-on-hard couples differ tenfold
                ax.set_yscale("log")
            if var == "wear_volume_per_million_cycles":
                kinds = [f"{cp.replace('_', '-')}: k {study['wear_factor_origin'].sel(couple=cp).item()}"
                         for cp in couples if np.isfinite(study["wear_factor"].sel(couple=cp).item())]
                ax.set_title("; ".join(kinds) if kinds else "no couple has a wear factor", loc="right", fontsize=6.5)
                if not drawn:
                    ax.text(0.5, 0.5, "no wear factor given", transform=ax.transAxes, ha="center", va="center")
            panel_label(ax, letter)
        for ax in axes[1]:
            ax.set_xlabel("head diameter (mm)")
            ax.set_xticks(heads)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=6.0, frameon=False)
        fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig
