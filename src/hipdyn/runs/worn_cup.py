"""The job of a cup that wears (``hipdyn worn-cup NAME``; configuration section ``worn_cup``,
``docs/spatial.md``, section 14): the steady cycle of a wear run or of a hip simulator, worn
into the cup with the surface updated every ``update_every_million_cycles``.

The source is run as its own job runs it: a wear run as ``hipdyn wear`` does
(:func:`hipdyn.runs.spatial.configured_wear_run`, :func:`~hipdyn.runs.spatial.wear_run_case`),
a simulator as ``hipdyn wear-compare`` does (:func:`hipdyn.analysis.wear_compare.simulator_case`);
its ``cycles`` cycles are simulated without the wear map (:func:`hipdyn.analysis.wear.run_wear`)
and the last is the steady one (:func:`hipdyn.analysis.worn_cup.steady_cycle`).  The cup is the
elastic foundation of the couple's polyethylene liner
(:meth:`hipdyn.analysis.cup_contact.ElasticFoundation.for_couple`, the entry's thickness) on
the cup grid, worn with the couple's wear factor (:func:`hipdyn.analysis.worn_cup.wear_cup`);
:mod:`hipdyn.io.worn_cup_dataset` lays the history out.
"""

from __future__ import annotations

import time

import xarray as xr

from ..analysis.cup_contact import ElasticFoundation
from ..analysis.wear import MM3_PER_NM, CupGrid, run_wear
from ..analysis.wear_compare import simulator_case
from ..analysis.worn_cup import WearHistory, steady_cycle, wear_cup
from ..config import Config
from ..config.worn_cup import LINEAR_TOLERANCE
from ..engines.spatial import default_engine
from ..io.worn_cup_dataset import worn_cup_dataset, worn_cup_fingerprint, worn_cup_settings
from ..model.materials import COUPLES
from .spatial import configured_wear_run, run_attributes, wear_run_case, wear_run_motion


def worn_cup_source(cfg: Config, name: str):
    """The spatial run behind the configuration's worn cup ``name``: (its case, penetration
    bound as a fraction of c, cycles to run, engine or None, ``motion`` attribute, attributes of
    the source's own settings)."""
    wc = cfg.worn_cup(name)
    if wc.source == "wear_run":
        run = configured_wear_run(cfg, wc.source_name)
        case, frac = wear_run_case(cfg, wc.source_name, run)
        extra = {"contact_max_step_s": run.contact_max_step_s, "cup_inclination_deg": run.cup_inclination_deg,
                 "cup_anteversion_deg": run.cup_anteversion_deg}
        return case, frac, run.cycles, run.engine, wear_run_motion(run), extra
    sim = cfg.simulator(wc.source_name)
    case, frac = simulator_case(cfg, sim, wc.head_diameter)
    motion = f"simulator {sim.name}: " + ("the gait CSV of its load" if sim.gait is not None else
                                          "its rotations and load (config simulators)")
    return case, frac, sim.cycles, None, motion, {"contact_max_step_s": case.base.solver.contact.max_step}


def run_worn_cup(cfg: Config, name: str, engine: str | None = None, log=None) -> tuple[xr.Dataset, WearHistory]:
    """Wear the cup of the configuration's entry ``name`` (module notes).

    Parameters
    ----------
    engine : {"compiled", "solve_ivp"} or None
        The spatial engine (None: the wear run's, else
        :func:`hipdyn.engines.spatial.default_engine`).
    log : callable, optional
        Called with (cycles done, cycles) after each update of the surface.

    Returns
    -------
    (the dataset, :class:`hipdyn.analysis.worn_cup.WearHistory`)

    Raises
    ------
    ConfigError
        For a name the configuration's ``worn_cup`` section does not have (naming it).
    hipdyn.engines.SimulationError
        When the source's simulation fails.
    hipdyn.analysis.worn_cup.WornThroughError
        When the recession reaches the liner's thickness.
    """
    wc = cfg.worn_cup(name)
    case, frac, cycles, run_engine, motion, extra = worn_cup_source(cfg, name)
    engine = engine or run_engine or default_engine()
    r = run_wear(case, cycles, None, engine=engine, with_map=False)
    n, f_n, slip, dt = steady_cycle(r)
    base = r["case"].base
    grid = CupGrid(base.geometry.cup_radius, *wc.grid_cells)
    ef = ElasticFoundation.for_couple(wc.couple, base.ball_radius, thickness=wc.liner_thickness)
    k = wc.wear_factor_mm3_per_Nm * MM3_PER_NM
    t0 = time.perf_counter()
    history = wear_cup(grid, ef, n, f_n, slip, dt, k, wc.cycles, wc.update_every, progress=log)
    wall = time.perf_counter() - t0
    attrs = run_attributes(wc.case, r["case"], r["trajectory"], engine, base.output_step, motion, couple=wc.couple,
                           max_penetration_fraction=frac, **extra)
    attrs.update(worn_cup_settings(cfg, name))  # what the figure's loader checks against the entry
    attrs.update({
        "worn_cup": name, "worn_cup_source_label": wc.source_label, "worn_cup_sha256": worn_cup_fingerprint(cfg, name),
        "updates": len(history.volume_per_cycle), "run_cycles": cycles, "steady_cycle": int(r["steady_cycle"]),
        "settling": float(r["settling"]), "load_sliding_per_cycle_Nm": float(r["load_sliding_per_cycle"][-1]),
        "steady_cycle_samples": int(f_n.size),
        "wear_factor_mm3_per_Nm": wc.wear_factor_mm3_per_Nm, "wear_factor_source": COUPLES[wc.couple].source,
        "liner_thickness_origin": wc.liner_thickness_origin,
        "liner_youngs_modulus_Pa": ef.youngs_modulus, "liner_poisson_ratio": ef.poisson_ratio,
        "foundation_modulus_Pa": ef.modulus, "cup_radius_mm": grid.cup_radius * 1e3,
        "contact_model": "elastic foundation (Bei and Fregly 2004), p = K delta / h",
        "linear_tolerance": LINEAR_TOLERANCE,
        "linear_holds_until_volume": history.linear_holds_until(LINEAR_TOLERANCE, "volume"),
        "linear_holds_until_max_depth": history.linear_holds_until(LINEAR_TOLERANCE, "max_depth"),
        "wear_cup_wall_time_s": wall,
    })
    return worn_cup_dataset(history, grid, attrs, f"worn-cup {name}"), history
