"""Runs of the v0 / xi calibration on Table 2 (docs/calibration.md).

For one reading of the article's equations (a case override, such as the model-variants
study's), :func:`run_grid` simulates the six Table 2 cases to just past t = 0.11 s at every
point of a (v0, xi) grid and returns P_max dynamic / quasi-static at 0.11 s per row (Eqs.
22-24: P_dyn / P_qs = (F_n / f_y)^(1/3)), with each failed run's reason.
:func:`calibrate_reading` adds the fit of :mod:`hipdyn.analysis.calibration`: the grid's
least-squares point, the misfit profiles, the valley, and a scipy.optimize refinement whose
every evaluation is a simulation of the six rows.  :func:`calibrate` does it for several
readings and writes one NetCDF file per reading.

The runs use the configuration's cases as they are, with these changes only: the reading's
override, v0 (``friction.stribeck_velocity_m_per_s``) and xi (``friction.decay_s_per_m``) of
the point, the compiled engine, the end of the span (``end_s``) and the step budget
(``max_steps``: a deterministic cap on the cost of one case; a case that needs more is a
failed point, recorded with its reason).
"""

from __future__ import annotations

import copy
import math
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from .analysis import calibration as cal
from .config import Config
from .config.loading import load_config
from .config.schema import ConfigError, deep_merge
from .engines.base import SimulationError
from .engines.driver import simulate
from .model.dynamics import Model

#: default v0 grid [m s-1]: 1e-5 to 1 m/s, 9 values (0.625 decade apart)
V0_VALUES = tuple(np.logspace(-5.0, 0.0, 9).tolist())
#: default xi grid [s m-1]: 0.01 to 1e4 s/m, 9 values (0.75 decade apart)
XI_VALUES = tuple(np.logspace(-2.0, 4.0, 9).tolist())
#: readings of the printed equations that the calibration runs, by name -> case override
#: (the model-variants study's overrides, plus the printed Eq. 13)
READINGS = {
    "default": {},
    "alpha_dot_printed": {"kinematics": {"alpha_dot": "printed"}},
    "friction_sign_twice": {"friction": {"sign": "twice"}},
    "spin_minus": {"kinematics": {"spin_sign": -1}},
    "coulomb_tanh": {"friction": {"law": "coulomb_tanh"}},
    "motion_printed": {"equations": {"motion": "printed"}},
    "friction_moment_only": {"friction": {"acts_on": "moment_only"}},
}
#: readings whose friction law has no xi: their grid has one xi and only v0 is fitted
NO_XI = {"coulomb_tanh"}

_SECTIONS_KEPT = ("defaults", "iso14242", "analysis", "table2")


def table2_config_data(cfg_data: dict, override: dict, v0: float, xi: float, end_s: float = 0.111,
                       max_steps: int = 1_000_000, max_wall_time_s: float = 600.0, iso14242: dict | None = None) -> dict:
    """The configuration (a data dict for :class:`hipdyn.config.Config`) of the Table 2
    cases at one calibration point.

    Parameters
    ----------
    cfg_data : dict
        The project's configuration (its ``defaults``, ``cases``, ``iso14242``, ``analysis``
        and ``table2``; the other sections are dropped).
    override : dict
        The reading's case override, merged onto each Table 2 case.
    v0 : float
        Stribeck velocity [m s-1].
    xi : float
        Stribeck decay [s m-1].
    end_s : float
        End of every case's span [s]; must reach ``analysis.table2_time_s``.
    max_steps : int
        Step budget of one case (``solver.max_steps``).
    max_wall_time_s : float
        Wall-clock budget of one case [s], a backstop behind ``max_steps``.
    iso14242 : dict, optional
        Keys merged into the ``iso14242`` section (another load shape).
    """
    out = {k: copy.deepcopy(cfg_data[k]) for k in _SECTIONS_KEPT if k in cfg_data}
    if iso14242:
        out["iso14242"] = deep_merge(out["iso14242"], iso14242)
    point = {
        "friction": {"stribeck_velocity_m_per_s": float(v0), "decay_s_per_m": float(xi)},
        "solver": {"engine": "compiled", "max_steps": int(max_steps), "max_wall_time_s": float(max_wall_time_s)},
        "time": {"end_s": float(end_s)},
    }
    cases = {}
    for row in out.get("table2", []):
        own = cfg_data["cases"][row["case"]] or {}
        cases[row["case"]] = deep_merge(deep_merge(own, override or {}), point)
    out["cases"] = cases
    return out


def probe_ratio(traj, probe_time: float, window_s: float) -> dict:
    """P_max dynamic / quasi-static [-] of a trajectory at the output sample nearest
    ``probe_time`` [s] (as :func:`hipdyn.analysis.studies.item_summary` reads it), its lowest
    and highest value over the samples within +-``window_s`` [s] (the phase of the stick-slip
    oscillation), and v_t [m s-1], mu [-], F_n [N] at the probe."""
    t = traj.grid_t
    i = int(np.argmin(np.abs(t - probe_time)))
    sel = np.flatnonzero(np.abs(t - t[i]) <= window_s + 1e-12)
    der = Model(traj.case).derived(t[sel], traj.grid_z[:, sel], traj.grid_contact[sel], traj.grid_vimp[sel])
    ratio = der["p_max_dyn"] / der["p_max_qs"]
    k = int(np.flatnonzero(sel == i)[0])
    return {"ratio": float(ratio[k]), "ratio_low": float(ratio.min()), "ratio_high": float(ratio.max()),
            "v_t": float(der["v_t"][k]), "mu": float(der["mu"][k]), "f_n": float(der["f_n"][k]),
            "time": float(t[i])}


_EMPTY = {"ratio": math.nan, "ratio_low": math.nan, "ratio_high": math.nan, "v_t": math.nan, "mu": math.nan,
          "f_n": math.nan, "time": math.nan}


def run_row(data: dict, case_name: str, window_s: float = 1e-3) -> dict:
    """Simulate one Table 2 case of the configuration ``data`` and read its ratio at
    ``analysis.table2_time_s`` (:func:`probe_ratio`); a failed run gives NaN values and its
    one-line reason in ``failure`` (empty when the run finished)."""
    cfg = Config(data)
    case = cfg.case(case_name)
    probe = float(cfg.analysis.get("table2_time_s", 0.11))
    start = time.perf_counter()
    try:
        traj = simulate(case)
    except SimulationError as exc:
        return {**_EMPTY, "n_steps": -1, "wall_time": time.perf_counter() - start, "failure": str(exc)}
    out = probe_ratio(traj, probe, window_s)
    return {**out, "n_steps": int(traj.n_steps), "wall_time": time.perf_counter() - start, "failure": ""}


class _Runner:
    """Runs row tasks in this process (``workers = 1``) or in a pool of processes."""

    def __init__(self, workers: int):
        if not (isinstance(workers, int) and workers >= 1):
            raise cal.CalibrationError(f"workers: {workers!r} must be an integer >= 1")
        self.pool = ProcessPoolExecutor(max_workers=workers) if workers > 1 else None

    def map(self, tasks):
        if self.pool is None:
            return [run_row(*t) for t in tasks]
        return list(self.pool.map(run_row, *zip(*tasks)))

    def close(self):
        if self.pool is not None:
            self.pool.shutdown()


_ROW_VARS = {
    "ratio": ("1", "P_max dynamic / quasi-static at the probe time (Table 2)"),
    "ratio_low": ("1", "lowest P_max dynamic / quasi-static within the window around the probe time"),
    "ratio_high": ("1", "highest P_max dynamic / quasi-static within the window around the probe time"),
    "v_t": ("m s-1", "tangential velocity of the contact point at the probe time (Eq. 7)"),
    "mu": ("1", "friction coefficient at the probe time (Eq. 20)"),
    "f_n": ("N", "normal contact force at the probe time"),
    "n_steps": ("1", "accepted solver steps (-1: the run failed)"),
    "wall_time": ("s", "wall-clock time of the run"),
}


def _check_run_args(v0_values, xi_values, end_s, max_steps, probe):
    v0 = cal.check_grid("v0_values", v0_values)
    xi = cal.check_grid("xi_values", xi_values)
    if not (isinstance(max_steps, (int, np.integer)) and max_steps >= 1):
        raise cal.CalibrationError(f"max_steps: {max_steps!r} must be an integer >= 1")
    if not (math.isfinite(end_s) and end_s >= probe):
        raise cal.CalibrationError(f"end_s: {end_s!r} must be >= analysis.table2_time_s ({probe!r} s)")
    return v0, xi


def _row_dataset(results: list[dict], shape: tuple, rows: list, leading: dict) -> xr.Dataset:
    dims = (*leading, "row")
    data_vars = {}
    for name, (units, long_name) in _ROW_VARS.items():
        a = np.array([r[name] for r in results], dtype=float).reshape(shape)
        data_vars[name] = (dims, a, {"units": units, "long_name": long_name})
    fail = np.array([r["failure"] for r in results], dtype=object).reshape(shape).astype(str)
    data_vars["failure"] = (dims, fail, {"long_name": "why the run failed (empty: it finished)"})
    coords = {**leading, "row": ("row", np.array([r["case"] for r in rows], dtype=object).astype(str),
                                 {"long_name": "Table 2 row (its case)"}),
              "cup_radius_mm": ("row", np.array([float(r["cup_radius_mm"]) for r in rows]), {"units": "mm"}),
              "radial_clearance_um": ("row", np.array([float(r["radial_clearance_um"]) for r in rows]), {"units": "um"})}
    return xr.Dataset(data_vars, coords=coords)


def run_grid(cfg_data: dict, override: dict | None = None, v0_values=V0_VALUES, xi_values=XI_VALUES,
             end_s: float = 0.111, max_steps: int = 1_000_000, max_wall_time_s: float = 600.0,
             iso14242: dict | None = None, window_s: float = 1e-3, workers: int = 1, reading: str = "",
             _runner: _Runner | None = None) -> xr.Dataset:
    """P_dyn / P_qs of every Table 2 row at every (v0, xi) of the grid, for one reading.

    Parameters
    ----------
    cfg_data : dict
        The project's configuration (``Config.data``).
    override : dict, optional
        The reading's case override (:data:`READINGS`).
    v0_values, xi_values : sequence of float
        The grid [m s-1], [s m-1]; positive, strictly increasing.
    end_s, max_steps, max_wall_time_s, iso14242 :
        As :func:`table2_config_data`.
    window_s : float
        Half width of the window of ``ratio_low`` / ``ratio_high`` [s].
    workers : int
        Processes running the cases (1: this process).
    reading : str
        Name recorded in the attributes.

    Returns
    -------
    xr.Dataset with dims (v0, xi, row): ``ratio``, ``ratio_low``, ``ratio_high``, ``v_t``,
    ``mu``, ``f_n``, ``n_steps``, ``wall_time``, ``failure`` (text, empty when the run
    finished); ``ratio_published`` (row); ``misfit`` (v0, xi), NaN where a row failed.
    """
    probe = float(cfg_data.get("analysis", {}).get("table2_time_s", 0.11))
    v0, xi = _check_run_args(v0_values, xi_values, end_s, max_steps, probe)
    rows = cfg_data.get("table2") or []
    published = cal.published_ratios(rows)
    tasks = []
    for a in v0:
        for b in xi:
            data = table2_config_data(cfg_data, override or {}, a, b, end_s, max_steps, max_wall_time_s, iso14242)
            Config(data)  # a bad point is refused here, before any run
            tasks += [(data, r["case"], window_s) for r in rows]
    runner = _runner or _Runner(workers)
    start = time.perf_counter()
    try:
        results = runner.map(tasks)
    finally:
        if _runner is None:
            runner.close()
    wall = time.perf_counter() - start
    ds = _row_dataset(results, (v0.size, xi.size, len(rows)), rows, {
        "v0": ("v0", v0, {"units": "m s-1", "long_name": "Stribeck velocity (friction.stribeck_velocity_m_per_s)"}),
        "xi": ("xi", xi, {"units": "s m-1", "long_name": "Stribeck decay (friction.decay_s_per_m)"}),
    })
    ds["ratio_published"] = ("row", published, {"units": "1", "long_name": "published P_max dynamic / quasi-static (Table 2)"})
    ds["misfit"] = (("v0", "xi"), cal.misfit(ds["ratio"].values, published),
                    {"units": "1", "long_name": "sum over the rows of (ratio - published ratio)^2; NaN where a row failed"})
    ds.attrs = {"title": "hipdyn calibration of v0 and xi on Table 2", "reading": reading,
                "reading_override": yaml.safe_dump(override or {}, sort_keys=True).strip(),
                "iso14242_override": yaml.safe_dump(iso14242 or {}, sort_keys=True).strip(),
                "probe_time_s": probe, "end_s": float(end_s), "max_steps": int(max_steps),
                "window_s": float(window_s), "grid_wall_time_s": wall, "failed_runs": int(np.sum(ds["failure"].values != ""))}
    return ds


def calibrate_reading(cfg_data: dict, reading: str = "default", override: dict | None = None, v0_values=V0_VALUES,
                      xi_values=XI_VALUES, fit_xi: bool | None = None, refine: bool = True, method: str = "Nelder-Mead",
                      max_evaluations: int = 30, factor: float = 2.0, end_s: float = 0.111,
                      max_steps: int = 1_000_000, max_wall_time_s: float = 600.0, iso14242: dict | None = None,
                      window_s: float = 1e-3, workers: int = 1) -> xr.Dataset:
    """The calibration of v0 and xi on Table 2 for one reading: :func:`run_grid`, then the
    grid's least-squares point, the profiles and the valley (tolerance: ``factor`` times the
    minimum misfit or the table's rounding floor above it,
    :func:`hipdyn.analysis.calibration.valley`), and with ``refine`` a scipy.optimize
    refinement from the grid's best point inside the grid's bounds, each evaluation a run of
    the six rows.

    ``override`` defaults to ``READINGS[reading]``; ``fit_xi`` defaults to False for the
    readings of :data:`NO_XI` (their grid keeps only its first xi), else True.  The other
    parameters are those of :func:`run_grid` and
    :func:`hipdyn.analysis.calibration.refine`.

    Returns
    -------
    xr.Dataset: that of :func:`run_grid`, plus ``profile_v0`` (v0), ``profile_xi`` (xi),
    ``valley`` (v0, xi), the fit (``fit_v0``, ``fit_xi``, ``fit_misfit``, ``fit_rms``,
    ``fit_ratio`` and ``fit_failure`` per row) and the refinement's evaluations
    (``evaluation_v0``, ``evaluation_xi``, ``evaluation_misfit`` along ``evaluation``); the
    attributes give the grid minimum, the valley's extent and the wall times.
    """
    if override is None:
        if reading not in READINGS:
            raise cal.CalibrationError(f"reading: {reading!r} is not one of {', '.join(READINGS)}; give its override")
        override = READINGS[reading]
    if fit_xi is None:
        fit_xi = reading not in NO_XI
    xi_values = list(xi_values) if fit_xi else [float(np.asarray(xi_values, dtype=float).ravel()[0])]
    start = time.perf_counter()
    runner = _Runner(workers)
    try:
        ds = run_grid(cfg_data, override, v0_values, xi_values, end_s, max_steps, max_wall_time_s, iso14242,
                      window_s, reading=reading, _runner=runner)
        rows = cfg_data["table2"]
        floor = cal.rounding_floor(rows)
        v0, xi, surface = ds["v0"].values, ds["xi"].values, ds["misfit"].values
        best = cal.grid_minimum(v0, xi, surface)
        prof = cal.profiles(v0, xi, surface)
        val = cal.valley(v0, xi, surface, factor=factor, floor=floor)
        # the misfit that the stick-slip oscillation alone gives at the grid minimum: a
        # sinusoid of half range A has the variance A^2 / 2 about its mean (Table 2 reads one sample of it)
        half = (ds["ratio_high"].values[best["i"], best["j"]] - ds["ratio_low"].values[best["i"], best["j"]]) / 2
        phase_floor = float(np.sum(half**2 / 2))
        val_noise = cal.valley(v0, xi, surface, factor=1.0, floor=phase_floor)
        fit = {"v0": best["v0"], "xi": best["xi"], "misfit": best["misfit"], "evaluations": [], "message": "grid only"}
        fit_rows = [ds["ratio"].values[best["i"], best["j"]].tolist(), ds["failure"].values[best["i"], best["j"]].tolist()]
        refine_wall = 0.0
        if refine:
            cache = {}

            def objective(a, b):
                data = table2_config_data(cfg_data, override, a, b, end_s, max_steps, max_wall_time_s, iso14242)
                res = runner.map([(data, r["case"], window_s) for r in rows])
                cache[(a, b)] = res
                return float(cal.misfit([r["ratio"] for r in res], ds["ratio_published"].values))

            t0 = time.perf_counter()
            step = (np.log10(v0[1] / v0[0]) if v0.size > 1 else 0.5, np.log10(xi[1] / xi[0]) if xi.size > 1 else 0.5)
            fit = cal.refine(objective, best["v0"], best["xi"], (v0[0], v0[-1]) if v0.size > 1 else (v0[0], 10 * v0[0]),
                             (xi[0], xi[-1]) if xi.size > 1 else (xi[0], 10 * xi[0]), step_decades=step, method=method,
                             max_evaluations=max_evaluations, fit_xi=fit_xi)
            refine_wall = time.perf_counter() - t0
            if not fit["misfit"] <= best["misfit"]:  # the refinement found nothing better than the grid
                fit.update(v0=best["v0"], xi=best["xi"], misfit=best["misfit"])
            else:
                res = cache[(fit["v0"], fit["xi"])]
                fit_rows = [[r["ratio"] for r in res], [r["failure"] for r in res]]
    finally:
        runner.close()
    ds["profile_v0"] = ("v0", prof["v0"], {"units": "1", "long_name": "misfit profile: minimum over xi at each v0"})
    ds["profile_xi"] = ("xi", prof["xi"], {"units": "1", "long_name": "misfit profile: minimum over v0 at each xi"})
    ds["best_xi_for_v0"] = ("v0", prof["best_xi_for_v0"], {"units": "s m-1", "long_name": "xi of the profile's minimum at each v0"})
    ds["best_v0_for_xi"] = ("xi", prof["best_v0_for_xi"], {"units": "m s-1", "long_name": "v0 of the profile's minimum at each xi"})
    ds["valley"] = (("v0", "xi"), val["mask"].astype(np.int8),
                    {"long_name": f"1: misfit <= {val['threshold']:.4g}, connected to the grid minimum", "units": "1"})
    ds["valley_noise"] = (("v0", "xi"), val_noise["mask"].astype(np.int8),
                          {"long_name": f"1: misfit <= {val_noise['threshold']:.4g} (the minimum plus the stick-slip "
                                        "oscillation's misfit), connected to the grid minimum", "units": "1"})
    ds["fit_ratio"] = ("row", np.array(fit_rows[0], float), {"units": "1", "long_name": "P_dyn / P_qs at the fitted v0, xi"})
    ds["fit_failure"] = ("row", np.array(fit_rows[1], dtype=object).astype(str), {"long_name": "why the run failed at the fit"})
    ev = fit["evaluations"]
    ds["evaluation_v0"] = ("evaluation", np.array([e[0] for e in ev], float), {"units": "m s-1"})
    ds["evaluation_xi"] = ("evaluation", np.array([e[1] for e in ev], float), {"units": "s m-1"})
    ds["evaluation_misfit"] = ("evaluation", np.array([e[2] for e in ev], float), {"units": "1"})
    n_rows = ds.sizes["row"]
    ds.attrs.update({
        "fit_xi": int(fit_xi), "grid_min_v0": best["v0"], "grid_min_xi": best["xi"], "grid_min_misfit": best["misfit"],
        "fit_v0": float(fit["v0"]), "fit_xi_value": float(fit["xi"]), "fit_misfit": float(fit["misfit"]),
        "fit_rms": math.sqrt(float(fit["misfit"]) / n_rows), "refine_method": method if refine else "none",
        "refine_message": fit["message"], "refine_wall_time_s": refine_wall, "rounding_floor": floor,
        "valley_factor": float(factor), "valley_threshold": val["threshold"], "valley_is_valley": int(val["is_valley"]),
        "valley_size": val["size"], "valley_v0_low": val["v0_range"][0], "valley_v0_high": val["v0_range"][1],
        "valley_xi_low": val["xi_range"][0], "valley_xi_high": val["xi_range"][1],
        "valley_v0_decades": val["v0_decades"], "valley_xi_decades": val["xi_decades"],
        "phase_floor": phase_floor, "valley_noise_threshold": val_noise["threshold"],
        "valley_noise_is_valley": int(val_noise["is_valley"]), "valley_noise_size": val_noise["size"],
        "valley_noise_v0_low": val_noise["v0_range"][0], "valley_noise_v0_high": val_noise["v0_range"][1],
        "valley_noise_xi_low": val_noise["xi_range"][0], "valley_noise_xi_high": val_noise["xi_range"][1],
        "wall_time_s": time.perf_counter() - start,
    })
    return ds


def piecewise_linear_load(iso14242: dict, step_s: float = 1e-3) -> dict:
    """``load_time_s`` / ``load_force_N`` that make the configuration's PCHIP load
    piecewise-linear between its control points: points every ``step_s`` [s] on the straight
    lines between them (PCHIP through collinear points is that line), so that only the
    ``step_s`` on either side of a control point where the slope changes sign is curved."""
    t = np.asarray(iso14242["load_time_s"], dtype=float)
    f = np.asarray(iso14242["load_force_N"], dtype=float)
    period = float(iso14242["period_s"])
    if not (math.isfinite(step_s) and 0 < step_s < period):
        raise cal.CalibrationError(f"step_s: {step_s!r} must be > 0 and below iso14242.period_s ({period!r})")
    ends = np.append(t, period) if t[-1] < period else t
    vals = np.append(f, f[0]) if t[-1] < period else f
    times, forces = [], []
    for k in range(ends.size - 1):
        n = max(1, int(round((ends[k + 1] - ends[k]) / step_s)))
        s = ends[k] + (ends[k + 1] - ends[k]) * np.arange(n) / n
        times += s.tolist()
        forces += np.interp(s, ends, vals).tolist()
    return {"load_time_s": times, "load_force_N": forces}


def calibrate(config_path, readings: list[str] | dict | None = None, out_dir=None, **kwargs) -> dict[str, xr.Dataset]:
    """:func:`calibrate_reading` for each reading (names of :data:`READINGS`, or a mapping
    name -> override); with ``out_dir``, each dataset is written to ``<out_dir>/<reading>.nc``.
    ``kwargs`` go to :func:`calibrate_reading`."""
    cfg = load_config(config_path)
    if readings is None:
        readings = dict(READINGS)
    elif not isinstance(readings, dict):
        unknown = [r for r in readings if r not in READINGS]
        if unknown:
            raise cal.CalibrationError(f"readings: {unknown[0]!r} is not one of {', '.join(READINGS)}")
        readings = {r: READINGS[r] for r in readings}
    out = {}
    for name, override in readings.items():
        ds = calibrate_reading(cfg.data, name, override, **kwargs)
        out[name] = ds
        if out_dir is not None:
            path = Path(out_dir) / f"{name}.nc"
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".nc.tmp")
            ds.to_netcdf(tmp)
            tmp.replace(path)
    return out


def summary(ds: xr.Dataset) -> dict:
    """The numbers of one reading's calibration for the table of docs/calibration.md."""
    a = ds.attrs
    return {
        "reading": a["reading"], "fit_v0": a["fit_v0"], "fit_xi": a["fit_xi_value"] if a["fit_xi"] else math.nan,
        "fit_rms": a["fit_rms"], "grid_min_misfit": a["grid_min_misfit"], "is_valley": bool(a["valley_is_valley"]),
        "valley_v0": (a["valley_v0_low"], a["valley_v0_high"]), "valley_xi": (a["valley_xi_low"], a["valley_xi_high"]),
        "fit_ratio": ds["fit_ratio"].values.tolist(), "published": ds["ratio_published"].values.tolist(),
        "failed_runs": a["failed_runs"], "wall_time_s": a["wall_time_s"],
    }


def _g(v, digits=3) -> str:
    return "—" if not math.isfinite(v) else f"{v:.{digits}g}"


def markdown_table(datasets: dict[str, xr.Dataset]) -> str:
    """The results table of docs/calibration.md: per reading the fitted v0 and xi, the
    extent of the set of grid points within the valley tolerance (and whether it spans more
    than a decade, a valley), the residual RMS of the ratio, the six ratios at the fit, the
    failed runs and the wall time; the published ratios last."""
    first = next(iter(datasets.values()))
    rows = first["row"].values.tolist()
    head = ("| reading | v0 fit [m/s] | xi fit [s/m] | set v0 [m/s] | set xi [s/m] | valley | RMS | "
            + " | ".join(rows) + " | failed runs | wall [s] |")
    lines = [head, "|" + "---|" * (7 + len(rows) + 2)]
    for name, ds in datasets.items():
        s = summary(ds)
        has_xi = bool(ds.attrs["fit_xi"])
        v_range = f"{_g(s['valley_v0'][0], 2)} – {_g(s['valley_v0'][1], 2)}"
        x_range = f"{_g(s['valley_xi'][0], 2)} – {_g(s['valley_xi'][1], 2)}" if has_xi else "unused"
        ratios = " | ".join(f"{r:.5f}" for r in s["fit_ratio"])
        runs = ds.sizes["v0"] * ds.sizes["xi"] * ds.sizes["row"]
        lines.append(f"| {name} | {_g(s['fit_v0'])} | {_g(s['fit_xi']) if has_xi else 'unused'} | {v_range} | {x_range} | "
                     f"{'yes' if s['is_valley'] else 'no'} | {s['fit_rms']:.2g} | {ratios} | "
                     f"{s['failed_runs']} of {runs} | {s['wall_time_s']:.0f} |")
    pub = " | ".join(f"{r:.5f}" for r in first["ratio_published"].values)
    lines.append(f"| published (Table 2) | | | | | | | {pub} | | |")
    return "\n".join(lines)


def profile_table(datasets: dict[str, xr.Dataset], axis: str) -> str:
    """log10 of the misfit profile along ``axis`` (``"v0"``: minimum over xi at each v0;
    ``"xi"``: minimum over v0 at each xi) per reading, one column per grid value."""
    if axis not in ("v0", "xi"):
        raise cal.CalibrationError(f"axis: {axis!r} must be 'v0' or 'xi'")
    grids = [ds[axis].values for ds in datasets.values() if ds.sizes[axis] > 1]
    if not grids:
        return ""
    grid = grids[0]
    unit = "m/s" if axis == "v0" else "s/m"
    lines = [f"| reading \\ {axis} [{unit}] | " + " | ".join(f"{v:.2g}" for v in grid) + " |",
             "|---|" + "---|" * grid.size]
    for name, ds in datasets.items():
        if ds.sizes[axis] != grid.size or not np.allclose(ds[axis].values, grid):
            continue
        p = ds[f"profile_{axis}"].values
        lines.append(f"| {name} | " + " | ".join("failed" if not np.isfinite(v) else f"{math.log10(v):.2f}" for v in p) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """``python -m hipdyn.calibrate``: one reading's calibration into one NetCDF file (the
    workflow's rule ``calibration_reading``)."""
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m hipdyn.calibrate", description="Fit v0 and xi to Table 2 for one reading")
    ap.add_argument("reading", help=f"one of {', '.join(READINGS)}, or NAME_load_linear for the same reading under a "
                                    "piecewise-linear load through the ISO control points")
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--out", required=True, help="the NetCDF file to write")
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args(argv)
    base, linear = (args.reading[: -len("_load_linear")], True) if args.reading.endswith("_load_linear") else (args.reading, False)
    try:
        if base not in READINGS:
            raise cal.CalibrationError(f"reading: {args.reading!r} is not one of {', '.join(READINGS)} (or NAME_load_linear)")
        cfg = load_config(args.config)
        iso = piecewise_linear_load(cfg.data["iso14242"]) if linear else None
        ds = calibrate_reading(cfg.data, base, READINGS[base], iso14242=iso, workers=args.workers)
    except (cal.CalibrationError, ConfigError) as exc:
        print(f"hipdyn calibrate: error: {exc}", file=sys.stderr)
        return 1
    ds.attrs["reading"] = args.reading
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    ds.to_netcdf(tmp)
    tmp.replace(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
