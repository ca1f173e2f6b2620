"""Like-for-like wear comparisons (``docs/spatial.md``, section on wear laws): each published
hip-simulator test run under its own simulator's inputs (configuration section ``simulators``,
:mod:`hipdyn.config.simulators`), for each wear law of :mod:`hipdyn.analysis.wear_laws` and each
contact model, beside the published numbers.

Per simulator and head, one spatial run of the simulator's ``cycles`` cycles
(:func:`hipdyn.analysis.wear.run_wear`, without its map); over the steady (last) cycle:

- ``load_sliding`` = sum F_n |v_t| dt [N m]: Archard's volume law over k;
- per contact model, the cup-cell integrals of :func:`hipdyn.analysis.wear_laws.cell_integrals`
  summed over the cells with their areas: ``work_volume`` = sum W A [N m] (the Archard map over
  k), ``cs_work_volume`` = sum CS W A [N m] (the cross-shear term's map over k_cs),
  ``area_sliding`` = sum S A [m3] (the area law's map over C), and the work-weighted mean
  cross-shear ``cs_mean`` = sum CS W A / sum W A [-].

A law with coefficients that no source gives is compared by ratios between heads, which do
not depend on its coefficient: V(28) / V(22) of the head-size series.  Saikko's test comes with
its own k, so its volume is compared directly.

:func:`run_simulator` makes the rows of one simulator (one per head and contact model; the
job of ``hipdyn wear-compare``, through :func:`hipdyn.runs.wear_compare.simulator_runs`),
:func:`comparison_table` the table from the rows of every simulator (``hipdyn
wear-compare-table``); both are written as CSV by :func:`hipdyn.io.tables.write_csv` and read
back by :mod:`hipdyn.io.wear_compare`.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

#: UHMWPE density [mg mm-3] that turns Saikko's mass into volume (hipdyn.model.materials)
UHMWPE_DENSITY_MG_PER_MM3 = 0.935

#: what still differs between each published test and our model, whatever the law
DIFFERS = {
    "saikko_1994": (
        "flexion-extension amplitude, load waveform and frequency are our choice (not in the abstracts); "
        "distilled water is not modelled (constant Stribeck friction of the base case); his k comes from his own "
        "load and sliding distance; the cup's surface is not updated over his five million cycles here (the "
        "worn_cup stage shows what the update changes)"),
    "head_size_series": (
        "the motion is not in the abstract (flexion-extension alone here); minimum load, phase and frequency our "
        "choice; bovine serum not modelled; zirconia heads stand for 'ceramic'; clearance our choice; "
        "the published precision is 9 %"),
    "head_size_series_iso_motion": (
        "as head_size_series, with the ISO 14242-1 rotations as assumed in docs/spatial.md, section 1, "
        "in place of the motion the abstract does not state"),
    "head_size_series_open_paths": (
        "as head_size_series_iso_motion, with abduction-adduction and internal-external rotation a quarter cycle "
        "behind flexion-extension (our choice, not a published motion) so that the sliding paths open into loops"),
}

#: what differs between each contact model's field and the test's liner, whatever the test
CONTACT_DIFFERS = {
    "hertz": "Hertz's half-space field on a conforming liner (its contact radius near the cup's: outside its assumptions)",
    "elastic_foundation": (
        "the liner as independent springs of the couple's thickness (the test's is not stated), linear, without "
        "creep, on a rigid shell under a rigid head"),
}

RUN_FIELDS = ("simulator", "head_diameter_mm", "contact_model", "cycles", "settling", "load_sliding_Nm",
              "work_volume_Nm", "cs_work_volume_Nm", "area_sliding_m3", "cs_mean", "peak_load_N",
              "n_steps", "wall_time_s", "integrals_time_s")
TABLE_FIELDS = ("test", "contact_model", "quantity", "ours", "published", "ratio", "what_differs")


def simulator_case(cfg, sim, head_diameter: float):
    """The spatial case of simulator ``sim`` (:class:`hipdyn.config.simulators.Simulator`) with a
    head of ``head_diameter`` [m]: the base case's friction, contact law and solver, the couple,
    the simulator's cycle (period, flexion, load), its other rotations and load axis.  Returns
    (SpatialCase, penetration bound as a fraction of c) as :func:`hipdyn.analysis.wear.wear_case`."""
    from .wear import wear_case

    base = cfg.case(sim.base)
    base = dataclasses.replace(base, cycle=sim.cycle(base.cycle))
    case, frac = wear_case(base, sim.couple, head_diameter, sim.clearance, gait=sim.gait)
    return dataclasses.replace(case, motion=sim.motion(), load_direction=sim.load_direction), frac


def contact_models(case, couple: str, thickness: float | None = None) -> dict:
    """name -> contact model (``pressure(grid, n, f_n, depth=None)``) of a case of ``couple``:
    ``hertz``, Hertz's field with the case's K_a (:class:`hipdyn.analysis.cup_contact.HertzPatch`),
    and, for a couple with a polyethylene liner, ``elastic_foundation``, the liner's
    (:meth:`hipdyn.analysis.cup_contact.ElasticFoundation.for_couple`) of ``thickness`` h [m]
    (None: the couple's, 5 mm)."""
    from ..model.materials import COUPLES
    from .cup_contact import ElasticFoundation, HertzPatch

    models = {"hertz": HertzPatch(case.base.contact_radius_coefficient)}
    if COUPLES[couple].liner_thickness is not None:
        models["elastic_foundation"] = ElasticFoundation.for_couple(couple, case.base.ball_radius, thickness=thickness)
    return models


def run_simulator(cfg, name: str, engine: str | None = None, grid_cells=(90, 180), progress=None) -> list[dict]:
    """Run every head of simulator ``name`` and summarize it (module notes): one dict per head
    and contact model, SI, keys :data:`RUN_FIELDS` (``wall_time_s``: the run's simulation,
    ``integrals_time_s``: its cell integrals with that contact model)."""
    from .wear import CupGrid, run_wear
    from .wear_laws import cell_integrals, cross_shear
    from ..model.spatial import SpatialModel

    sim = cfg.simulator(name)
    rows = []
    for d_head in sim.head_diameters:
        case, _ = simulator_case(cfg, sim, d_head)
        t0 = time.perf_counter()
        r = run_wear(case, sim.cycles, None, engine=engine, with_map=False)
        wall = time.perf_counter() - t0
        d, sel = r["derived"], r["steady"]
        grid = CupGrid(case.base.geometry.cup_radius, *grid_cells)
        area = grid.area.ravel()
        peak = float(np.max(SpatialModel(case).load_magnitude_array(np.linspace(0.0, sim.period, 4001))))
        for cm_name, cm in contact_models(case, sim.couple, sim.liner_thickness).items():
            t1 = time.perf_counter()
            ints = cell_integrals(grid, cm, d["n"][:, sel], d["f_n"][sel], d["omega"][:, sel], case.base.output_step,
                                  case.base.ball_radius)
            t_int = time.perf_counter() - t1
            cs = cross_shear(ints)
            wv = float(np.sum(ints["work"] * area))
            csw = float(np.sum(cs * ints["work"] * area))
            rows.append({
                "simulator": name, "head_diameter_mm": round(d_head * 1e3, 6), "contact_model": cm_name,
                "cycles": sim.cycles, "settling": float(r["settling"]),
                "load_sliding_Nm": float(r["load_sliding_per_cycle"][-1]), "work_volume_Nm": wv,
                "cs_work_volume_Nm": csw, "area_sliding_m3": float(np.sum(ints["sliding_in_contact"] * area)),
                "cs_mean": csw / wv if wv > 0 else math.nan, "peak_load_N": peak,
                "n_steps": int(r["trajectory"].n_steps), "wall_time_s": wall, "integrals_time_s": t_int,
            })
            if progress:
                progress(rows[-1])
    return rows


def _ratio(a, b):
    return a / b if b and math.isfinite(a) and math.isfinite(b) and b != 0 else math.nan


def comparison_table(runs: list[dict]) -> list[dict]:
    """The comparison table (keys :data:`TABLE_FIELDS`) from :func:`run_simulator` rows: Saikko's
    mass per million cycles with his k, and the head-size ratio V(28) / V(22) of each law."""
    from .wear_study import HEAD_SIZE_SIMULATOR, SAIKKO_1994

    out = []
    by = {}
    for r in runs:
        by.setdefault((r["simulator"], r["contact_model"]), {})[r["head_diameter_mm"]] = r
    for (simname, cm), heads in by.items():
        differs = "; ".join(t for t in (DIFFERS.get(simname, ""), CONTACT_DIFFERS.get(cm, "")) if t)
        if simname == "saikko_1994" and 32.0 in heads:
            r = heads[32.0]
            k = SAIKKO_1994["wear_factor_mm3_per_Nm"]
            for quantity, integral in (("Archard volume law, mg per 10^6 cycles", r["load_sliding_Nm"]),
                                       ("Archard map, mg per 10^6 cycles", r["work_volume_Nm"])):
                ours = k * integral * 1e6 * UHMWPE_DENSITY_MG_PER_MM3
                pub = SAIKKO_1994["mass_per_million_mg"]
                out.append({"test": simname, "contact_model": cm, "quantity": quantity, "ours": ours,
                            "published": pub, "ratio": ours / pub, "what_differs": differs})
            out.append({"test": simname, "contact_model": cm, "quantity": "work-weighted mean cross-shear CS",
                        "ours": r["cs_mean"], "published": math.nan, "ratio": math.nan, "what_differs": differs})
        if 22.0 in heads and 28.0 in heads:
            pub = HEAD_SIZE_SIMULATOR["volume_per_million_mm3"][28.0] / HEAD_SIZE_SIMULATOR["volume_per_million_mm3"][22.0]
            a, b = heads[28.0], heads[22.0]
            for quantity, key in (("V(28)/V(22), Archard volume law (any k)", "load_sliding_Nm"),
                                  ("V(28)/V(22), Archard map (any k)", "work_volume_Nm"),
                                  ("V(28)/V(22), wear factor k_cs CS (any k_cs)", "cs_work_volume_Nm"),
                                  ("V(28)/V(22), area law V = C A S (any C)", "area_sliding_m3")):
                ours = _ratio(a[key], b[key])
                out.append({"test": simname, "contact_model": cm, "quantity": quantity, "ours": ours,
                            "published": pub, "ratio": _ratio(ours, pub), "what_differs": differs})
            out.append({"test": simname, "contact_model": cm, "quantity": "mean CS at 22 / 28 mm",
                        "ours": f"{b['cs_mean']:.4f} / {a['cs_mean']:.4f}", "published": math.nan,
                        "ratio": math.nan, "what_differs": differs})
    return out
