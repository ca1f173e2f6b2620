"""The figure of a cup that wears (beyond the article, ``docs/spatial.md``, section 14), from
the dataset ``hipdyn worn-cup NAME`` writes (``results/worn_cup/<name>.nc``):
:func:`plot_worn_cup` draws the worn volume and the deepest point against the cycles, with the
surface updated and linearly extrapolated, and the final recession on the cup.

The notebook ``notebooks/worn_cup.ipynb`` draws it; it opens the dataset with
:func:`load_worn_cup`, which refuses a file that is not the entry the configuration asks for.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..io.provenance import ProvenanceError
from ..io.worn_cup_dataset import worn_cup_settings
from .style import COLOR, PAGE_WIDTH, REF_COLOR, panel_label, style
from .wear import _load

def load_worn_cup(path, cfg, name: str, key: str = "worn_cup_path") -> xr.Dataset:
    """The dataset of the configuration's worn cup ``name`` at ``path`` (``hipdyn worn-cup``,
    ``results/worn_cup/<name>.nc``), loaded.

    The file must record the entry's name, the settings :func:`hipdyn.io.worn_cup_dataset.worn_cup_settings` gives and
    the fingerprint of the entry, its source's entry and the base case's configuration
    (``worn_cup_sha256``, :func:`hipdyn.io.worn_cup_dataset.worn_cup_fingerprint`).  ``key``
    names the notebook parameter in the messages.

    Raises
    ------
    FileNotFoundError
        No such file (the message gives the command that writes it).
    ProvenanceError
        Not NetCDF, lacking what the figure reads, or another entry's or configuration's
        file: one line naming the parameter, the file, the attribute, the recorded and the
        configured values.
    KeyError
        ``name`` is not an entry of ``cfg``'s ``worn_cup`` section.
    """
    from ..io.worn_cup_dataset import worn_cup_fingerprint

    expected = {"worn_cup": name, **worn_cup_settings(cfg, name)}
    ds = _load(key, path, "worn_cup", f"hipdyn worn-cup {name} (snakemake -j2 worn_cup)")
    rerun = "(rerun it: snakemake -j2 worn_cup, or give this entry's file)"
    for attr, value in expected.items():
        recorded = np.asarray(ds.attrs.get(attr)).tolist()  # numpy scalars read back: compared as Python numbers
        if recorded != value:
            raise ProvenanceError(f"{key}: {str(path)!r} records {attr} {recorded!r}, but the configuration's "
                                  f"worn_cup.{name} gives {value!r} {rerun}")
    fingerprint, recorded = worn_cup_fingerprint(cfg, name), str(ds.attrs["worn_cup_sha256"])
    if recorded != fingerprint:
        raise ProvenanceError(f"{key}: {str(path)!r} records worn_cup_sha256 {recorded[:12]}, but the configuration's "
                              f"worn_cup.{name}, its source and base case give {fingerprint[:12]} {rerun}")
    return ds


def holds_until(ds: xr.Dataset, quantity: str) -> float | None:
    """The cycle count until which the linear extrapolation of ``quantity`` (``volume`` or
    ``max_depth``) holds within the dataset's ``linear_tolerance``; None when it holds over
    the whole history (the attribute is NaN)."""
    v = float(ds.attrs[f"linear_holds_until_{quantity}"])
    return None if math.isnan(v) else v


def _history_panel(ax, ds, quantity: str, scale: float, ylabel: str, unit: str):
    """One quantity against 10^6 cycles: updated (markers at the updates) and linear, with the
    cycle count where they part by the tolerance marked; the legend gives the values at the
    end and that cycle count."""
    mc = ds["cycles"].values * 1e-6
    y, lin = ds[quantity].values * scale, ds[f"{quantity}_linear"].values * scale
    end = f"{mc[-1]:g}" + r" $\times 10^6$"
    ax.plot(mc, y, "o-", ms=2.2, color=COLOR, label=f"updated: {y[-1]:.3g} {unit} at {end}")
    ax.plot(mc, lin, "--", color=REF_COLOR, label=f"linear, no update: {lin[-1]:.3g} {unit}")
    tol = float(ds.attrs["linear_tolerance"])
    until = holds_until(ds, quantity)
    if until is None:
        ax.plot([], [], " ", label=f"within {tol:.0%} of linear throughout")
    else:
        at = until * 1e-6
        ax.axvline(at, color="0.35", ls=":", lw=0.9, label=f"{tol:.0%} apart after {at:.2g}" + r" $\times 10^6$")
        ax.plot([at], [np.interp(at, mc, y)], "o", ms=4.5, mfc="none", mec="0.2", mew=0.8)
    ax.set_xlabel(r"walking cycles ($10^6$)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(0.0, mc[-1] * 1.02)
    ax.set_ylim(0.0, max(y.max(), lin.max()) * 1.32)  # room for the legend above the curves
    ax.legend(loc="upper left", fontsize=6.0, frameon=True, framealpha=0.9, edgecolor="none", borderaxespad=0.3)


def plot_worn_cup(ds: xr.Dataset):
    """Three panels of a worn cup (``results/worn_cup/<name>.nc``): (a) the worn volume
    [mm3] and (b) the deepest recession of the surface [um] against the walking cycles
    [10^6], with the surface updated at each marker and linearly extrapolated from the first
    cycle, the cycle count where the two part by the tolerance (5 %) marked by a dotted line;
    (c) the final recession [um] on the cup seen from its opening (azimuth as the angle,
    polar angle from the pole as the radius, 90 deg at the rim).  Returns the figure."""
    beta, phi = ds["polar"].values, ds["azimuth"].values
    db = beta[1] - beta[0] if beta.size > 1 else 0.5 * np.pi
    dp = phi[1] - phi[0] if phi.size > 1 else 2.0 * np.pi
    # the cells' edges in deg, the pole's exactly 0 (a radius of -4e-16 would hide the first ring)
    b_edges = np.clip(np.degrees(np.concatenate([beta - db / 2, [beta[-1] + db / 2]])), 0.0, 90.0)
    p_edges = np.concatenate([phi - dp / 2, [phi[-1] + dp / 2]])
    a = ds.attrs
    depth_um = ds["depth"].values * 1e6
    worn = beta[(depth_um > 0.01 * depth_um.max()).any(axis=1)] if depth_um.max() > 0 else beta[:1]
    r_max = min(90.0, 15.0 * math.ceil((math.degrees(float(worn.max()) + db / 2) + 5.0) / 15.0))
    with style():
        fig = plt.figure(figsize=(PAGE_WIDTH, 2.9))
        grid = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 1.2], wspace=0.36)
        ax = fig.add_subplot(grid[0, 0])
        _history_panel(ax, ds, "volume", 1e9, r"worn volume (mm$^3$)", "mm$^3$")
        panel_label(ax, "a")
        ax = fig.add_subplot(grid[0, 1])
        _history_panel(ax, ds, "max_depth", 1e6, r"deepest recession ($\mu$m)", r"$\mu$m")
        panel_label(ax, "b")
        ax = fig.add_subplot(grid[0, 2], projection="polar")
        mesh = ax.pcolormesh(p_edges, b_edges, depth_um, shading="flat", cmap="viridis")
        ax.set_ylim(0, r_max)
        ticks = [r_max * k / 3 for k in (1, 2, 3)]
        ax.set_yticks(ticks)
        ax.set_yticklabels([f"{t:g}°" for t in ticks[:2]] + [""], color="w", fontsize=6.0)
        ax.set_rlabel_position(202.5)
        ax.tick_params(axis="x", labelsize=6.0, pad=0)
        ax.grid(True, lw=0.3, alpha=0.5)
        fig.colorbar(mesh, ax=ax, pad=0.12, shrink=0.9,
                     label=f"recession after {float(a['million_cycles']):g}" + r" $\times 10^6$ cycles ($\mu$m)")
        ax.set_xlabel(r"azimuth $\varphi$; radius: polar angle $\beta$" + f"\nfrom the pole, 0-{r_max:g}°"
                      + (" (the rim at 90°)" if r_max < 90 else " (the rim)"), fontsize=6.3)
        panel_label(ax, "c")
        fig.suptitle(f"{a['worn_cup']}: {a['worn_cup_source_label']}; {a['couple'].replace('_', '-')}, "
                     f"{float(a['liner_thickness_mm']):g} mm liner; surface updated every "
                     f"{float(a['update_every_million_cycles']):g}" + r" $\times 10^6$ cycles", fontsize=7.5, y=1.02)
    return fig
