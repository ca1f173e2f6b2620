"""The jobs of the spatial model under the full ISO 14242-1 motion: a case as configured
(``hipdyn spatial-case``), a wear run (``hipdyn wear``), a chunk of the wear study
(``hipdyn wear-study-chunk``; :func:`hipdyn.runs.gather.wear_study_dataset` gathers them).

The trajectory is integrated by :func:`hipdyn.engines.spatial.simulate_spatial_with` (through
:func:`hipdyn.analysis.wear.run_wear` for a wear run), its quantities derived by
:meth:`hipdyn.model.spatial.SpatialModel.derived`, and laid out by
:mod:`hipdyn.io.spatial_dataset`; every run's attributes are those of :func:`run_attributes`.
"""

from __future__ import annotations

import dataclasses
import math

import xarray as xr

from ..analysis.wear import run_wear as run_archard, wear_case
from ..analysis.wear_study import run_point
from ..config import Config, ConfigError
from ..engines.base import SimulationError, Trajectory, blas_core
from ..engines.driver import arithmetic_used
from ..engines.spatial import default_engine, simulate_spatial_with
from ..io.spatial_dataset import spatial_dataset, wear_dataset
from ..io.wear_study_dataset import chunk_fingerprint
from ..model.materials import COUPLES
from ..model.spatial import ISO_MOTION, SpatialCase, SpatialModel

#: the ``motion`` attribute of a run under the ISO 14242-1 rotations and load
ISO_MOTION_TEXT = "ISO 14242-1 (config iso14242 and ISO_MOTION)"


def run_attributes(name: str, case: SpatialCase, traj: Trajectory, engine: str, output_step: float, motion: str,
                   **extra) -> dict:
    """The attributes every spatial run's datasets carry: the case ``name``, the radial
    clearance [um], the output step [s], the steps and wall time [s] of ``traj``, the engine
    and the arithmetic it used, the period [s], the rotation sequence, the frame and the
    ``motion``; then ``extra``."""
    base = case.base
    return {"case": name, "radial_clearance_um": base.geometry.clearance * 1e6, "output_step_s": output_step,
            "n_steps": traj.n_steps, "rotation_sequence": "R = Rz(FE) Rx(AA) Ry(IE)",
            "frame": "cup frame: x anterior, y superior (pole), z lateral", "wall_time_s": traj.wall_time,
            "engine": engine, "period_s": base.cycle.period,
            "arithmetic": arithmetic_used(dataclasses.replace(base.solver, engine=engine), spatial=True),
            "blas_core": blas_core(), "motion": motion, **extra}


def run_spatial_case(cfg: Config, name: str, engine: str | None = None) -> tuple[xr.Dataset, Trajectory]:
    """Run case ``name`` as configured (its geometry, material, initial state, span and solver
    settings) in the spatial model under the full ISO 14242-1 motion.

    Parameters
    ----------
    engine : {"compiled", "solve_ivp"} or None
        The spatial engine (None: :func:`hipdyn.engines.spatial.default_engine`).

    Returns
    -------
    (the trajectory's dataset, the trajectory)

    Raises
    ------
    ConfigError, hipdyn.engines.SimulationError
    """
    base = cfg.case(name)
    case = SpatialCase(base=base, motion=ISO_MOTION)
    engine = engine or default_engine()
    traj = simulate_spatial_with(case, engine)
    d = SpatialModel(case).derived(traj.grid_t, traj.grid_z, traj.grid_contact, traj.grid_vimp)
    attrs = run_attributes(name, case, traj, engine, base.output_step, ISO_MOTION_TEXT,
                           cup_radius_mm=base.geometry.cup_radius * 1e3, case_config_yaml=base.config_yaml)
    return spatial_dataset(traj, d, attrs, f"case {name} as configured", f"spatial-case {name}"), traj


@dataclasses.dataclass(frozen=True)
class WearRun:
    """The settings of one wear run (``hipdyn wear``'s options): SI inside, the units of the
    field names otherwise.  ``wear_factor_mm3_per_Nm`` None: the couple's;
    ``radial_clearance_um`` None: the couple's; ``gait`` a :class:`hipdyn.model.gait.Gait` in
    place of the ISO 14242-1 rotations and load, ``gait_label`` its file; ``engine`` None:
    :func:`hipdyn.engines.spatial.default_engine`."""

    couple: str = "ceramic_on_ceramic"
    wear_factor_mm3_per_Nm: float | None = None
    head_diameter_mm: float = 40.0
    cycles: int = 3
    contact_max_step_s: float = 1e-5
    output_step_s: float = 1e-4
    cup_inclination_deg: float = 0.0
    cup_anteversion_deg: float = 0.0
    radial_clearance_um: float | None = None
    engine: str | None = None
    gait: object = None
    gait_label: str = ""

    @property
    def wear_factor(self) -> float | None:
        """k [mm3 N-1 m-1]: the run's, else its couple's (None for a couple without one)."""
        if self.wear_factor_mm3_per_Nm is not None:
            return self.wear_factor_mm3_per_Nm
        return COUPLES[self.couple].wear_factor_mm3_per_Nm


def run_wear(cfg: Config, name: str, run: WearRun) -> tuple[xr.Dataset, xr.Dataset, dict]:
    """Run case ``name`` in the spatial model with the couple, head and clearance of ``run``
    for ``run.cycles`` walking cycles and compute its Archard wear
    (:func:`hipdyn.analysis.wear.run_wear`).

    Returns
    -------
    (the trajectory's dataset, the wear dataset, the result of :func:`hipdyn.analysis.wear.run_wear`)

    Raises
    ------
    ConfigError, hipdyn.engines.SimulationError
    """
    case, frac = wear_run_case(cfg, name, run)
    engine = run.engine or default_engine()
    k = run.wear_factor
    r = run_archard(case, run.cycles, k, engine=engine)
    traj = r["trajectory"]
    attrs = run_attributes(name, case, traj, engine, run.output_step_s, wear_run_motion(run),
                           couple=run.couple, wear_factor_mm3_per_Nm=k, head_diameter_mm=run.head_diameter_mm,
                           max_penetration_fraction=frac, contact_max_step_s=run.contact_max_step_s,
                           cup_inclination_deg=run.cup_inclination_deg, cup_anteversion_deg=run.cup_anteversion_deg)
    ds = spatial_dataset(traj, r["derived"], attrs, f"case {name}, {run.couple}, {run.head_diameter_mm:g} mm head",
                         f"wear {name}")
    return ds, wear_dataset(r, attrs, f"wear {name}"), r


def wear_run_case(cfg: Config, name: str, run: WearRun) -> tuple[SpatialCase, float]:
    """The spatial case of a wear run of case ``name`` with the settings ``run``
    (:func:`hipdyn.analysis.wear.wear_case`): (the case, its penetration bound as a fraction
    of the clearance)."""
    return wear_case(
        cfg.case(name), run.couple, run.head_diameter_mm * 1e-3,
        None if run.radial_clearance_um is None else run.radial_clearance_um * 1e-6,
        contact_max_step=run.contact_max_step_s, output_step=run.output_step_s, gait=run.gait,
        cup_inclination=math.radians(run.cup_inclination_deg), cup_anteversion=math.radians(run.cup_anteversion_deg))


def wear_run_motion(run: WearRun) -> str:
    """The ``motion`` attribute of a wear run: its gait CSV, or the ISO 14242-1 motion."""
    return f"gait CSV {run.gait_label}" if run.gait is not None else ISO_MOTION_TEXT


def configured_wear_run(cfg: Config, name: str) -> WearRun:
    """The settings of the configuration's wear run ``name`` (section ``wear``) as the
    workflow's rule passes them to ``hipdyn wear``: its couple, wear factor, head, cycles,
    engine, cup angles and gait CSV (read from the configuration's folder), the default steps.

    Raises
    ------
    ConfigError
        For a run the configuration does not have, or a gait CSV that cannot be read.
    """
    spec = cfg.wear_runs.get(name)
    if spec is None:
        raise ConfigError(f"wear: {name!r} is not a wear run (known: {', '.join(cfg.wear_runs) or 'none'})")
    gait, path = None, cfg.gait_path(name)
    if path is not None:
        from ..config.gait import GaitError, read_gait_csv

        try:
            gait = read_gait_csv(path, cfg.case(name).cycle.period)
        except GaitError as exc:
            raise ConfigError(f"wear.{name}.gait_csv: {exc}") from None
    return WearRun(couple=spec["couple"], wear_factor_mm3_per_Nm=spec.get("wear_factor_mm3_per_Nm"),
                   head_diameter_mm=float(spec["head_diameter_mm"]), cycles=int(spec["cycles"]),
                   cup_inclination_deg=float(spec.get("cup_inclination_deg", 0.0)),
                   cup_anteversion_deg=float(spec.get("cup_anteversion_deg", 0.0)), engine=spec.get("engine"),
                   gait=gait, gait_label="" if path is None else str(path))


class WearPointError(RuntimeError):
    """A point of the wear study whose simulation failed; the message names the point."""


def run_wear_study_chunk(cfg: Config, chunk: str, log=None) -> tuple[list[dict], str]:
    """Run the points of chunk ``chunk`` (a name, ``chunk-000``, or a 0-based index as text) of
    the configuration's wear study one after another (:func:`hipdyn.analysis.wear_study.run_point`).

    Parameters
    ----------
    log : callable, optional
        Called with each point's summary as it is done.

    Returns
    -------
    (the points' summaries, the chunk's fingerprint :func:`hipdyn.io.wear_study_dataset.chunk_fingerprint`)

    Raises
    ------
    ConfigError
        For an unknown chunk.
    WearPointError
        For a point whose simulation fails; no summary is handed out.
    """
    ws = cfg.wear_study
    points = ws.chunk_points(chunk)
    name = ws.chunk_names()[int(chunk)] if chunk.isdigit() else chunk
    summaries = []
    for p in points:
        try:
            s = run_point(cfg, p)
        except SimulationError as exc:
            raise WearPointError(f"wear study point {p.name}: {exc}") from exc
        summaries.append(s)
        if log is not None:
            log(s)
    return summaries, chunk_fingerprint(cfg, name)

