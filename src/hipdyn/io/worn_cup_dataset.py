"""The dataset of a cup that wears (``hipdyn worn-cup NAME``, results/worn_cup/<name>.nc): the
worn volume and the deepest recession at each update of the surface, with and without the
update, the volume per cycle of each interval, and the final recession and wear map on the cup
grid, with the CF/ACDD attributes of every hipdyn dataset; and the fingerprint of the
configuration it is made from (:func:`worn_cup_fingerprint`) and the entry's settings it
records (:func:`worn_cup_settings`), which the figure's loader checks."""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from .provenance import global_attributes, iso_duration, set_content_types, sha256


def worn_cup_settings(cfg, name: str) -> dict:
    """The settings of the configuration's worn cup ``name`` (section ``worn_cup``) that its
    dataset records as attributes, in the dataset's units: its source and the source's name,
    the head [mm], the cycles and the update interval [10^6 cycles], the liner's thickness [mm]
    and the cup grid's cells.  The job writes them (:mod:`hipdyn.runs.worn_cup`) and the
    figure's loader checks them (:func:`hipdyn.figures.worn_cup.load_worn_cup`).

    Raises
    ------
    KeyError
        For a name the configuration's ``worn_cup`` section does not have.
    """
    wc = cfg.worn_cups.get(name)
    if wc is None:
        raise KeyError(f"worn_cup.{name}: not an entry of the configuration (its entries: "
                       f"{', '.join(cfg.worn_cups) or 'none'})")
    return {"worn_cup_source": wc.source, "worn_cup_source_name": wc.source_name,
            "head_diameter_mm": round(wc.head_diameter * 1e3, 9), "million_cycles": wc.million_cycles,
            "update_every_million_cycles": wc.update_every_million_cycles,
            "liner_thickness_mm": wc.liner_thickness * 1e3, "grid_polar_cells": wc.grid_cells[0],
            "grid_azimuth_cells": wc.grid_cells[1]}


def worn_cup_fingerprint(cfg, name: str) -> str:
    """SHA-256 of what the configuration's worn cup ``name`` is made from: its ``worn_cup``
    entry (but its ``in_report``) and its source's entry (``wear.RUN`` or ``simulators.SIM``) as written, and the
    merged configuration of the base case.  A gait CSV enters by its path (the workflow's rule
    takes the file itself as an input).

    Raises
    ------
    ConfigError
        For a name the configuration's ``worn_cup`` section does not have.
    """
    wc = cfg.worn_cup(name)
    section = "wear" if wc.source == "wear_run" else "simulators"
    entry = {k: v for k, v in cfg.data["worn_cup"][name].items() if k != "in_report"}  # not what it is made from
    entries = {"worn_cup": entry, section: cfg.data[section][wc.source_name]}
    return sha256(json.dumps(entries, sort_keys=True, default=str) + cfg.case_yaml(wc.case))


def _nan_if_none(value):
    return math.nan if value is None else float(value)


def worn_cup_dataset(history, grid, attrs: dict, command: str, rev: str | None = None) -> xr.Dataset:
    """A wearing cup's history as a dataset.

    Parameters
    ----------
    history : hipdyn.analysis.worn_cup.WearHistory
        The cycles at the updates (from 0), the volumes [m3] and deepest recessions [m] with
        and without the update, the volume per cycle of each interval [m3], the final
        recession and map [m].
    grid : hipdyn.analysis.wear.CupGrid
        Its cells: polar angle from the pole and azimuth [rad], areas [m2].
    attrs : dict
        The run's settings, kept as attributes; ``worn_cup`` (the entry's name) and
        ``worn_cup_sha256`` name the dataset; ``linear_tolerance`` is the relative departure of
        ``linear_holds_until_volume`` and ``linear_holds_until_max_depth`` [cycles], which
        the caller gives (NaN: the linear extrapolation holds over the whole history).
    command : str
        The hipdyn command that made it.
    """
    cycles = np.asarray(history.cycles, dtype=float)
    surface = ("polar", "azimuth")
    ds = xr.Dataset(
        {"volume": ("cycles", history.volume, {"units": "m3", "long_name": "worn volume with the surface updated"}),
         "volume_linear": ("cycles", history.volume_linear,
                           {"units": "m3", "long_name": "worn volume without the update: the first cycle's times the "
                                                        "cycle count"}),
         "max_depth": ("cycles", history.max_depth,
                       {"units": "m", "long_name": "deepest recession of the surface with the update"}),
         "max_depth_linear": ("cycles", history.max_depth_linear,
                              {"units": "m", "long_name": "deepest map depth without the update: the first cycle's "
                                                          "times the cycle count"}),
         "volume_per_cycle": ("interval", history.volume_per_cycle,
                              {"units": "m3", "long_name": "map volume per cycle on the surface at the interval's "
                                                           "start"}),
         "depth": (surface, history.depth, {"units": "m", "long_name": "recession of the cup surface after the last "
                                                                        "update"}),
         "map_depth": (surface, history.map_depth, {"units": "m", "long_name": "wear map after the last update: sum "
                                                                                "of the cycles times the depth per "
                                                                                "cycle"}),
         "cell_area": (surface, grid.area, {"units": "m2", "long_name": "area of the cup grid's cell (unworn)"})},
        coords={"cycles": ("cycles", cycles, {"units": "1", "long_name": "walking cycles worn at the update (0: "
                                                                         "unworn)"}),
                "interval": ("interval", cycles[:-1], {"units": "1", "long_name": "walking cycles at the interval's "
                                                                                  "start"}),
                "polar": ("polar", grid.polar, {"units": "rad", "long_name": "polar angle from the cup pole"}),
                "azimuth": ("azimuth", grid.azimuth, {"units": "rad", "long_name": "azimuth atan2(z, x)"})})
    name = attrs["worn_cup"]
    what = f"worn cup {name} ({attrs['worn_cup_source_label']}, {attrs['couple']})"
    ds.attrs = global_attributes(f"hipdyn wearing cup: {what}", "Wear of a cup whose surface is updated with the "
                                 "elastic-foundation wear map of a steady walking cycle, beside the linear "
                                 f"extrapolation: {what}", command,
                                 ident=f"worn_cup-{name}-{attrs['worn_cup_sha256'][:12]}", rev=rev,
                                 keywords=("wear", "Archard wear", "elastic foundation", "UHMWPE"))
    ds.attrs.update({k: _nan_if_none(v) if k.startswith("linear_holds_until") else v for k, v in attrs.items()})
    ds.attrs["time_coverage_duration"] = iso_duration(float(cycles[-1]) * float(attrs["period_s"]))
    ds.attrs["time_coverage_resolution"] = iso_duration(float(attrs["update_every_million_cycles"]) * 1e6
                                                        * float(attrs["period_s"]))
    return set_content_types(ds, cell_area="auxiliaryInformation")
