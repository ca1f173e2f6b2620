"""The ISO 14242-1 walking-cycle inputs as a dataset (article Figs. 6-7).

One NetCDF file holds the axial load f_y(t), the flexion/extension angle theta(t), the
angular velocity omega(t) and the angular acceleration theta''(t) on a uniform grid over one
cycle, t in [0, T] (both ends included), exactly as :class:`hipdyn.model.iso14242.WalkingCycle`
defines them for the simulations.  The file records the ``iso14242`` section of the
configuration and its SHA-256, so that a reused file can be matched to a configuration.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from ..config import Config
from .netcdf import write_netcdf
from .provenance import TIME_ATTRS, global_attributes, iso_duration, set_content_types, sha256

DEFAULT_STEP_S = 1.0e-3

# name -> (units, long_name)
VARIABLES = {
    "load": ("N", "ISO 14242-1 axial load f_y, pushing the head into the cup"),
    "theta": ("rad", "ball flexion/extension angle"),
    "omega": ("rad s-1", "ball angular velocity d theta / dt"),
    "theta_ddot": ("rad s-2", "ball angular acceleration"),
}


def cycle_yaml(cfg: Config) -> str:
    """The ``iso14242`` section of a configuration as canonical YAML (sorted keys)."""
    return yaml.safe_dump({"iso14242": cfg.cycle_data}, sort_keys=True)


def cycle_sha256(cfg: Config) -> str:
    """SHA-256 of :func:`cycle_yaml`: the fingerprint recorded in the inputs file."""
    return sha256(cycle_yaml(cfg))


def cycle_grid(period: float, step: float) -> np.ndarray:
    """Uniform times over one cycle, 0 and ``period`` included [s].

    The step is adjusted down so that a whole number of steps spans the period.
    """
    if not step > 0:
        raise ValueError(f"step: {step!r} s must be > 0")
    n = max(1, int(np.ceil(round(period / step, 9))))
    return np.linspace(0.0, period, n + 1)


def inputs_dataset(cfg: Config, step: float = DEFAULT_STEP_S) -> xr.Dataset:
    """ISO 14242-1 load and kinematics over one walking cycle.

    Parameters
    ----------
    cfg : Config
        The checked configuration (its ``iso14242`` section, load scale 1).
    step : float
        Sample step [s] (adjusted so the grid ends exactly at the period).

    Returns
    -------
    xr.Dataset
        Variables ``load`` [N], ``theta`` [rad], ``omega`` [rad s-1], ``theta_ddot``
        [rad s-2] on dimension ``time`` [s].
    """
    cycle = cfg.cycle
    t = cycle_grid(cycle.period, step)
    values = {
        "load": cycle.load_array(t),
        "theta": np.asarray(cycle.theta(t), dtype=float),
        "omega": cycle.omega_array(t),
        "theta_ddot": np.asarray(cycle.theta_ddot(t), dtype=float),
    }
    data_vars = {
        name: ("time", values[name], {"units": units, "long_name": long_name})
        for name, (units, long_name) in VARIABLES.items()
    }
    coords = {"time": ("time", t, TIME_ATTRS)}
    ds = xr.Dataset(data_vars, coords=coords)
    text = cycle_yaml(cfg)
    ds.attrs = global_attributes(
        "ISO 14242-1 walking cycle: axial load and flexion/extension",
        "Axial load (periodic PCHIP through the configured control points) and "
        "flexion/extension theta = mean + amplitude cos(2 pi t / T), as used by the hipdyn simulations",
        "inputs",
        ident=f"inputs-iso14242_1-{sha256(text)[:12]}",
        keywords=("walking cycle", "gait"),
    )
    set_content_types(ds, default="referenceInformation")
    ds.attrs.update({
        "time_coverage_duration": iso_duration(t[-1] - t[0]),
        "time_coverage_resolution": iso_duration(t[1] - t[0]),
        "iso14242_config_yaml": text,
        "iso14242_config_sha256": sha256(text),
        "step_s": float(t[1] - t[0]),
    })
    return ds


def write_inputs(cfg: Config, path, step: float = DEFAULT_STEP_S) -> Path:
    """Write :func:`inputs_dataset` to ``path`` (atomic NetCDF4 write)."""
    return write_netcdf(inputs_dataset(cfg, step), path)
