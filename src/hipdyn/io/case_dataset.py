"""One case as an xarray Dataset (CF/ACDD attributes), written by :func:`write_netcdf`.

The case's name is a scalar coordinate ``case`` (and the ``case`` global attribute), the
event index a coordinate ``event``, so that ``xr.concat(datasets, dim="case")`` labels the
cases and pads their event logs.  Variables on the uniform output grid come from the solver's dense output; peak values
(``peak_*``, :mod:`hipdyn.analysis.peaks`) are taken over every accepted solver step, so a
peak between two output samples is not missed.  The event log is stored along the
``event`` dimension.  The physics checks of :mod:`hipdyn.analysis.checks` run before the
dataset is handed out.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..analysis.checks import run_checks
from ..analysis.peaks import PeakAccumulator, alpha_bin_statistics, peaks
from ..analysis.spectra import GAIT_PHASES, dominant_frequencies
from ..engines.base import EVENT_NAMES, Trajectory, blas_core
from ..engines.driver import arithmetic_used
from ..model.dynamics import Model
from .provenance import CONTACT_FLAGS, TIME_ATTRS, global_attributes, iso_duration, set_content_types, sha256

# name -> (units, long_name); SI throughout
VARIABLES = {
    "x": ("m", "ball centre position, anterior"),
    "y": ("m", "ball centre position, superior"),
    "vx": ("m s-1", "ball centre velocity, anterior"),
    "vy": ("m s-1", "ball centre velocity, superior"),
    "r": ("m", "distance of the ball centre from the cup centre"),
    "alpha": ("rad", "contact angle atan2(y, x)"),
    "delta": ("m", "penetration r - c (negative: gap)"),
    "delta_dot": ("m s-1", "penetration rate"),
    "in_contact": ("1", "1 in contact mode, 0 in free flight"),
    "f_n": ("N", "normal contact force (Lankarani-Nikravesh)"),
    "f_t": ("N", "tangential friction force along t"),
    "mu": ("1", "Stribeck friction coefficient mu(v_t)"),
    "v_t": ("m s-1", "relative tangential velocity of the contact point"),
    "f_y": ("N", "ISO 14242-1 axial load"),
    "theta": ("rad", "ball flexion/extension angle"),
    "omega": ("rad s-1", "ball angular velocity"),
    "theta_ddot": ("rad s-2", "ball angular acceleration"),
    "p_max_dyn": ("Pa", "maximum contact pressure, dynamic (F = F_n)"),
    "p_max_qs": ("Pa", "maximum contact pressure, quasi-static (F = ISO load)"),
    "area_dyn": ("m2", "contact area, dynamic"),
    "area_qs": ("m2", "contact area, quasi-static"),
    "sigma_max": ("Pa", "maximum principal stress (Eq. 26)"),
    "dif": ("Pa3", "P_qs^3 - P_dyn^3 (Eqs. 27-28)"),
    "moment": ("N m", "moment at the ball centre (Eq. 29)"),
}

#: the time series of a dataset built with ``series="summary"``: what a study's point
#: summary reads (:func:`hipdyn.analysis.studies.summarize`), computed by
#: :meth:`hipdyn.model.dynamics.Model.peak_quantities` (the values of the full dataset, bit
#: for bit) without the other two dozen quantities
SUMMARY_SERIES = ("in_contact", "f_n", "delta", "alpha", "p_max_dyn", "moment")

#: CF flag attributes of the variables that hold a state rather than a quantity
FLAGS = {"in_contact": CONTACT_FLAGS}
#: ACDD coverage_content_type of the variables that are not simulation results
AUXILIARY = ("n_steps", "n_fev", "alpha_bin_lower", "alpha_bin_upper", "gait_phase_start", "gait_phase_end")


def to_dataset(traj: Trajectory, analysis: dict | None = None, spectra: bool = True,
               rev: str | None = None, peak_steps: PeakAccumulator | None = None,
               series: str = "all") -> xr.Dataset:
    """Build the Dataset of one case from its trajectory.

    Parameters
    ----------
    traj : Trajectory
    analysis : dict, optional
        The ``analysis`` section of the configuration (``alpha_bins_deg``).
    spectra : bool
        Add the dominant vibration frequencies per gait phase (``dominant_frequency_*``);
        a study that keeps only summaries does without them.
    rev : str, optional
        The git revision recorded in the attributes (default: asked of git; a chunk job
        asks once for all its points).
    peak_steps : PeakAccumulator, optional
        The steps the engine handed over while it integrated (``simulate(case,
        on_steps=peak_steps.add)``); ``traj.step_*`` are the steps after them.
    series : {"all", "summary"}
        The time series of :data:`VARIABLES`, or only those of :data:`SUMMARY_SERIES` (for
        a study point whose time series is not kept: its summary is the same, a third of
        the time); the scalars, events and attributes are the same either way.
    """
    case = traj.case
    model = Model(case)
    if series == "all":
        d = model.derived(traj.grid_t, traj.grid_z, traj.grid_contact, traj.grid_vimp)
        names = list(VARIABLES)
    elif series == "summary":
        d = model.peak_quantities(traj.grid_t, traj.grid_z, traj.grid_contact, traj.grid_vimp)
        d["in_contact"] = np.asarray(traj.grid_contact, dtype=bool)
        names = list(SUMMARY_SERIES)
    else:
        raise ValueError(f"to_dataset: series {series!r} is not 'all' or 'summary'")
    coords = {"time": ("time", traj.grid_t, TIME_ATTRS)}
    data_vars = {}
    for name in names:
        units, long_name = VARIABLES[name]
        values = d[name].astype(np.int8) if name == "in_contact" else d[name]
        data_vars[name] = ("time", values, {"units": units, "long_name": long_name, **FLAGS.get(name, {})})

    ev = traj.events
    # the case's name as a scalar coordinate: xr.concat(..., dim="case") and
    # xr.open_mfdataset(..., concat_dim="case") label the cases by it; the event index as
    # a coordinate: their outer join pads the shorter event logs with NaN
    coords["case"] = ((), case.name, {"units": "1", "long_name": "hipdyn case"})
    coords["event"] = ("event", np.arange(len(ev.t), dtype=np.int32),
                       {"units": "1", "long_name": "index of the contact event in the case's event log"})
    data_vars["event_time"] = ("event", np.asarray(ev.t, float), {"units": "s", "long_name": "time of the contact event"})
    data_vars["event_kind"] = (
        "event",
        np.asarray(ev.kind, np.int8),
        {"units": "1", "long_name": "contact event kind", "flag_values": np.array([1, -1], np.int8),
         "flag_meanings": f"{EVENT_NAMES[1]} {EVENT_NAMES[-1]}"},
    )
    data_vars["event_delta_dot"] = ("event", np.asarray(ev.delta_dot, float), {"units": "m s-1", "long_name": "penetration rate at the event"})
    data_vars["event_alpha"] = ("event", np.asarray(ev.alpha, float), {"units": "rad", "long_name": "contact angle at the event"})

    for name, (value, units, long_name) in peaks(traj, model, peak_steps).items():
        data_vars[name] = ((), value, {"units": units, "long_name": long_name})
    data_vars["n_impacts"] = ((), np.int32(ev.n_impacts), {"units": "1", "long_name": "number of impacts (contact entries)"})
    data_vars["n_steps"] = ((), np.int64(traj.n_steps), {"units": "1", "long_name": "accepted solver steps"})
    data_vars["n_fev"] = ((), np.int64(traj.n_fev), {"units": "1", "long_name": "right-hand-side evaluations"})

    edges = (analysis or {}).get("alpha_bins_deg")
    if edges:
        share, mean_p = alpha_bin_statistics(traj.grid_t, d["alpha"], d["in_contact"], d["p_max_dyn"], edges)
        edges = np.asarray(edges, float)
        coords["alpha_bin"] = ("alpha_bin", 0.5 * (edges[:-1] + edges[1:]), {"units": "degree", "long_name": "centre of the alpha sub-interval"})
        data_vars["alpha_bin_lower"] = ("alpha_bin", edges[:-1], {"units": "degree", "long_name": "lower edge of the alpha sub-interval"})
        data_vars["alpha_bin_upper"] = ("alpha_bin", edges[1:], {"units": "degree", "long_name": "upper edge of the alpha sub-interval"})
        data_vars["contact_share"] = ("alpha_bin", share, {"units": "percent", "long_name": "share of the time span in contact within the alpha sub-interval"})
        data_vars["mean_p_max_dyn"] = ("alpha_bin", mean_p, {"units": "Pa", "long_name": "mean dynamic maximum contact pressure within the alpha sub-interval"})

    ds = xr.Dataset(data_vars, coords=coords)
    if spectra:
        _add_dominant_frequencies(ds, case.cycle.period)
    method = (
        f"scipy solve_ivp {case.solver.method} with contact events"
        if case.solver.engine == "solve_ivp"
        else "compiled Dormand-Prince 5(4) twin of scipy RK45 with contact events"
    )
    fingerprint = sha256(case.config_yaml)
    ds.attrs = global_attributes(
        f"hipdyn simulation of case {case.name}",
        "2-D ball-in-cup dynamics of a ceramic-on-ceramic hip implant under the ISO 14242-1 walking cycle",
        f"run {case.name}",
        ident=f"case-{case.name}-{fingerprint[:12]}",
        source_detail=method,
        rev=rev,
    )
    set_content_types(ds, **{name: "auxiliaryInformation" for name in AUXILIARY if name in ds.variables})
    t = traj.grid_t
    ds.attrs.update({
        "time_coverage_duration": iso_duration(t[-1] - t[0] if t.size else 0.0),
        "time_coverage_resolution": iso_duration(case.output_step),
        "case": case.name,
        "case_config_yaml": case.config_yaml,
        "case_config_sha256": fingerprint,
        "engine": case.solver.engine,
        # the sums' arithmetic actually used and the BLAS that scipy's follows
        "arithmetic": arithmetic_used(case.solver),
        "blas_core": blas_core(),
        "wall_time_s": float(traj.wall_time),
        "n_segments": int(traj.n_segments),
    })
    run_checks(ds, traj)  # raises PhysicsCheckError: no dataset with a violated check
    return ds


def _add_dominant_frequencies(ds: xr.Dataset, period: float) -> None:
    """The dominant frequency of the friction-induced vibration of P_max and |M| in each gait
    phase (:func:`hipdyn.analysis.spectra.dominant_frequencies`), on dimension ``gait_phase``."""
    phases = list(GAIT_PHASES)
    ds.coords["gait_phase"] = ("gait_phase", np.array(phases, dtype=object).astype(str),
                               {"units": "1", "long_name": "phase of the walking cycle (hipdyn.analysis.spectra.GAIT_PHASES)"})
    ds["gait_phase_start"] = ("gait_phase", np.array([GAIT_PHASES[p][0] * period for p in phases]),
                              {"units": "s", "long_name": "start of the gait phase in the first cycle"})
    ds["gait_phase_end"] = ("gait_phase", np.array([GAIT_PHASES[p][1] * period for p in phases]),
                            {"units": "s", "long_name": "end of the gait phase in the first cycle"})
    for var, name, what in (("p_max_dyn", "dominant_frequency_p_max", "maximum contact pressure"),
                            ("moment", "dominant_frequency_moment", "|moment|")):
        f = dominant_frequencies(ds, var, period) if ds.sizes.get("time", 0) > 1 else {}
        ds[name] = ("gait_phase", np.array([f.get(p, np.nan) for p in phases]),
                    {"units": "Hz", "long_name": f"dominant frequency of the detrended {what} in contact (Welch)"})
