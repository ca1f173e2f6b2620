"""The commands of the spatial model: ``wear``, ``spatial-case``, ``wear-study-chunk`` and
``wear-study``, calls of :mod:`hipdyn.runs.spatial` and :mod:`hipdyn.runs.gather`;
``wear-compare`` and ``wear-compare-table``, calls of :mod:`hipdyn.runs.wear_compare`;
``worn-cup``, a call of :mod:`hipdyn.runs.worn_cup`.  Their figures are drawn by the notebooks
``notebooks/wear.ipynb``, ``spatial.ipynb``, ``wear_study.ipynb`` and ``worn_cup.ipynb`` (the
workflow's figure rules); the comparison table is shown by the report."""

from __future__ import annotations

import sys
from pathlib import Path

from ..config import ConfigError, load_config
from ..config.resources import check_wear_resources
from ..config.schema import SCHEMA, check
from ..io.atomic import check_output, writing
from .errors import InputError
from .parser import MANUAL_RESULTS

#: the schema of a configured wear run's keys (``wear.NAME``), which the options of ``hipdyn wear``
#: that set the same quantity are checked against
WEAR_RUN = SCHEMA["properties"]["wear"]["additionalProperties"]["properties"]
#: the schema of one radial clearance of the wear study, which ``--radial-clearance-um`` is checked against
CLEARANCE_UM = SCHEMA["properties"]["wear_study"]["properties"]["couples"]["additionalProperties"]["properties"][
    "radial_clearances_um"]["items"]


POSITIVE = {"$ref": "#/$defs/positive"}


def _checked(args, key: str, node: dict):
    """``args.<key>``, checked against the schema ``node`` (:func:`hipdyn.config.schema.check`):
    a ConfigError names the option (``--key``) and the value."""
    value = getattr(args, key)
    check(value, node, f"--{key.replace('_', '-')}")
    return value


def _cmd_wear(args):
    """Run a spatial case under the full ISO 14242-1 motion for several cycles; write its
    trajectory (results/spatial/<case>.nc) and its Archard wear (results/wear/<case>.nc)."""
    from ..engines.base import SimulationError
    from ..io.atomic import free_bytes
    from ..io.netcdf import write_netcdf
    from ..model.materials import COUPLES
    from ..runs.spatial import WearRun, run_wear

    cfg = load_config(args.config)
    base = cfg.case(args.case)
    _checked(args, "couple", WEAR_RUN["couple"])
    if args.wear_factor is not None:
        _checked(args, "wear_factor", WEAR_RUN["wear_factor_mm3_per_Nm"])
    elif COUPLES[args.couple].wear_factor_mm3_per_Nm is None:
        raise ConfigError(f"--wear-factor: None: couple {args.couple!r} has no checked wear factor; give one > 0 "
                          "[mm3 N-1 m-1]")
    _checked(args, "cycles", WEAR_RUN["cycles"])
    for key in ("contact_max_step_s", "output_step_s"):
        _checked(args, key, POSITIVE)
    check_wear_resources(args.cycles, base.cycle.period, args.output_step_s, args.contact_max_step_s,
                         ("--cycles", "--output-step-s", "--contact-max-step-s"), free_bytes(Path(args.results)))
    _checked(args, "head_diameter_mm", WEAR_RUN["head_diameter_mm"])
    if args.radial_clearance_um is not None:
        _checked(args, "radial_clearance_um", CLEARANCE_UM)
    _checked(args, "cup_inclination_deg", WEAR_RUN["cup_inclination_deg"])
    _checked(args, "cup_anteversion_deg", WEAR_RUN["cup_anteversion_deg"])
    gait = None
    if args.gait_csv is not None:
        from ..config.gait import GaitError, read_gait_csv

        try:
            gait = read_gait_csv(args.gait_csv, base.cycle.period)
        except GaitError as exc:
            raise ConfigError(f"--gait-csv: {exc}") from None
    run = WearRun(couple=args.couple, wear_factor_mm3_per_Nm=args.wear_factor, head_diameter_mm=args.head_diameter_mm,
                  cycles=args.cycles, contact_max_step_s=args.contact_max_step_s, output_step_s=args.output_step_s,
                  cup_inclination_deg=args.cup_inclination_deg, cup_anteversion_deg=args.cup_anteversion_deg,
                  radial_clearance_um=args.radial_clearance_um, engine=args.engine, gait=gait, gait_label=args.gait_csv or "")
    try:
        ds, wear, r = run_wear(cfg, args.case, run)
    except SimulationError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    out = Path(args.results)
    spatial_out = check_output(Path(args.spatial_out) if args.spatial_out else out / "spatial" / f"{args.case}.nc")
    wear_out = check_output(Path(args.wear_out) if args.wear_out else out / "wear" / f"{args.case}.nc")
    with writing(spatial_out, wear_out):
        write_netcdf(ds, spatial_out)
        write_netcdf(wear, wear_out)
    print(f"{args.case} ({args.couple}): {r['volume_per_million'] * 1e9:.4g} mm3 per million cycles "
          f"(cycle {r['steady_cycle']}, change from the previous cycle {r['settling']:.2%}); "
          f"wall {r['trajectory'].wall_time:.1f} s")
    return 0


def _cmd_spatial_case(args):
    """Run a case of the configuration as it is in the spatial model under the full ISO
    14242-1 motion (:func:`hipdyn.runs.spatial.run_spatial_case`); write its trajectory
    (results/spatial_cases/<case>.nc)."""
    from ..engines.base import SimulationError
    from ..io.netcdf import write_netcdf
    from ..runs.spatial import run_spatial_case

    cfg = load_config(args.config)
    try:
        ds, traj = run_spatial_case(cfg, args.case, args.engine)
    except SimulationError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    out = check_output(Path(args.out) if args.out else Path(MANUAL_RESULTS) / "spatial_cases" / f"{args.case}.nc")
    with writing(out):
        write_netcdf(ds, out)
    print(f"{args.case}: spatial, {traj.n_steps} steps, wall {traj.wall_time:.1f} s -> {out}")
    return 0


def _wear_study_of(cfg, name):
    if cfg.wear_study is None:
        raise ConfigError(f"{name}: no wear_study section")
    return cfg.wear_study


def _cmd_wear_study_chunk(args):
    """Run the points of one chunk of the wear study (:func:`hipdyn.runs.spatial.run_wear_study_chunk`);
    write their summaries (JSON)."""
    from ..io.wear_study_dataset import write_chunk
    from ..runs.spatial import WearPointError, run_wear_study_chunk

    cfg = load_config(args.config)
    ws = _wear_study_of(cfg, args.config)
    ws.chunk_points(args.chunk)  # ConfigError for an unknown chunk
    chunk = ws.chunk_names()[int(args.chunk)] if args.chunk.isdigit() else args.chunk
    out = Path(args.out) if args.out else Path("results") / "wear_study" / "chunks" / f"{chunk}.json"

    def log(s):
        print(f"{s['point']}: {s['load_sliding']:.4g} N m per cycle, peak P_max {s['peak_p_max'] * 1e-6:.4g} MPa, "
              f"peak |M| {s['peak_abs_moment']:.3g} N m, {s['volume_per_million'] * 1e9:.4g} mm3 per million cycles; "
              f"wall {s['wall_time']:.1f} s", flush=True)

    try:
        summaries, fingerprint = run_wear_study_chunk(cfg, args.chunk, log=log)
    except WearPointError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    write_chunk(summaries, fingerprint, out)
    return 0


def _cmd_wear_study(args):
    """Gather the wear study's chunk files into results/wear_study.nc."""
    from ..io.netcdf import write_netcdf
    from ..io.wear_study_dataset import read_chunks
    from ..runs.gather import wear_study_dataset

    cfg = load_config(args.config)
    ws = _wear_study_of(cfg, args.config)
    files = {c: Path(args.chunks) / f"{c}.json" for c in ws.chunk_names()}
    absent = [str(f) for f in files.values() if not f.is_file()]
    if absent:
        raise InputError(f"{absent[0]!r}: no such chunk file ({len(absent)} of {len(files)} missing; "
                         "run hipdyn wear-study-chunk CHUNK)")
    try:
        ds = wear_study_dataset(cfg, read_chunks(cfg, files))
    except ValueError as exc:
        raise InputError(f"{args.chunks}: {exc}") from None
    out = check_output(Path(args.out))
    with writing(out):
        write_netcdf(ds, out)
    print(f"wear study: {len(ws.points)} points -> {args.out}")
    return 0


#: where ``hipdyn wear-compare`` writes each simulator's runs (SIMULATOR/runs.csv) and
#: ``hipdyn wear-compare-table`` reads them and writes table.csv
WEAR_COMPARE_RESULTS = Path("results") / "wear_compare"


def _cmd_wear_compare(args):
    """Run one hip simulator of the configuration under its own inputs
    (:func:`hipdyn.runs.wear_compare.simulator_runs`); write its runs
    (results/wear_compare/<simulator>/runs.csv)."""
    from ..analysis.wear_compare import RUN_FIELDS
    from ..engines.base import SimulationError
    from ..io.tables import write_csv
    from ..runs.wear_compare import simulator_runs

    cfg = load_config(args.config)
    cfg.simulator(args.simulator)  # ConfigError naming an unknown simulator, before the output is checked
    out = check_output(Path(args.out) if args.out else WEAR_COMPARE_RESULTS / args.simulator / "runs.csv")

    def log(r):
        print(f"{r['simulator']} {r['head_diameter_mm']:g} mm {r['contact_model']}: run {r['wall_time_s']:.1f} s, "
              f"integrals {r['integrals_time_s']:.1f} s", flush=True)

    try:
        rows = simulator_runs(cfg, args.simulator, args.engine, log=log)
    except SimulationError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    with writing(out):
        write_csv(rows, RUN_FIELDS, out)
    print(f"{args.simulator}: {len(rows)} runs -> {out}")
    return 0


def _cmd_wear_compare_table(args):
    """Gather the runs of every simulator of the configuration into the comparison table
    (:func:`hipdyn.runs.wear_compare.wear_compare_table`; results/wear_compare/table.csv)."""
    from ..analysis.wear_compare import TABLE_FIELDS
    from ..io.tables import write_csv
    from ..runs.wear_compare import wear_compare_table

    cfg = load_config(args.config)
    files = {name: Path(args.runs) / name / "runs.csv" for name in cfg.simulators}
    absent = [str(f) for f in files.values() if not f.is_file()]
    if absent:
        raise InputError(f"{absent[0]!r}: no such runs file ({len(absent)} of {len(files)} missing; "
                         "run hipdyn wear-compare SIMULATOR)")
    try:
        table = wear_compare_table(cfg, files)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    out = check_output(Path(args.out) if args.out else Path(args.runs) / "table.csv")
    with writing(out):
        write_csv(table, TABLE_FIELDS, out)
    print(f"wear comparisons: {len(cfg.simulators)} simulators, {len(table)} rows -> {out}")
    return 0


#: where ``hipdyn worn-cup NAME`` writes its dataset (NAME.nc) without --out
WORN_CUP_RESULTS = Path("results") / "worn_cup"


def _cmd_worn_cup(args):
    """Wear the cup of one entry of the configuration's ``worn_cup`` section
    (:func:`hipdyn.runs.worn_cup.run_worn_cup`); write its dataset (results/worn_cup/<name>.nc)."""
    import time

    from ..analysis.worn_cup import WornThroughError
    from ..config.worn_cup import LINEAR_TOLERANCE
    from ..engines.base import SimulationError
    from ..io.netcdf import write_netcdf
    from ..runs.worn_cup import run_worn_cup

    cfg = load_config(args.config)
    wc = cfg.worn_cup(args.name)  # ConfigError naming an unknown entry, before the output is checked
    out = check_output(Path(args.out) if args.out else WORN_CUP_RESULTS / f"{args.name}.nc")
    t0 = time.perf_counter()

    def log(done, total):
        print(f"{args.name}: {done / 1e6:g} of {total / 1e6:g} million cycles worn, {time.perf_counter() - t0:.1f} s",
              flush=True)

    try:
        ds, h = run_worn_cup(cfg, args.name, args.engine, log=log)
    except (SimulationError, WornThroughError) as exc:
        print(f"hipdyn: worn-cup {args.name}: {exc}", file=sys.stderr)
        return 1
    with writing(out):
        write_netcdf(ds, out)

    def until(key):
        v = float(ds.attrs[key])
        return f"{v / 1e6:.3g} million cycles" if v == v else f"beyond {wc.million_cycles:g} million cycles"

    print(f"{args.name} ({wc.source_label}): {h.volume[-1] * 1e9:.4g} mm3 after {wc.million_cycles:g} million cycles "
          f"({h.volume_linear[-1] * 1e9:.4g} linear), deepest {h.max_depth[-1] * 1e6:.3g} um "
          f"({h.max_depth_linear[-1] * 1e6:.3g} linear); linear within {LINEAR_TOLERANCE:.0%} until "
          f"{until('linear_holds_until_volume')} (volume), {until('linear_holds_until_max_depth')} (deepest point); "
          f"wall {time.perf_counter() - t0:.1f} s -> {out}")
    return 0
