"""Command line: ``hipdyn init DIR`` (a project folder that runs the installed pipeline),
``hipdyn list``, ``hipdyn run CASE``, ``hipdyn table2``, ``hipdyn html NOTEBOOK OUT``,
``hipdyn archive``, ``hipdyn unpack ARCHIVE``, ``hipdyn path [FILE]``, ``hipdyn jit``; and the
workflow steps the Snakefile's rules run: ``chunk STUDY CHUNK``, ``study STUDY``, ``inputs``,
``table1``, ``wear``, ``spatial-case``, ``wear-study-chunk CHUNK``, ``wear-study``,
``wear-study-figure STUDY``, ``wear-figure WEAR``, ``spatial-figure SPATIAL``.

Errors in the configuration, a simulation or an archive are printed as one line on stderr,
with exit status 2 (configuration) or 1 (simulation, missing input, refused archive); no
output file is left behind.  SIGINT, SIGTERM and SIGHUP end a command the same way: one
line, status 128 + the signal's number, no partial or temporary file.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import math
import os
import signal
import sys
import time
from pathlib import Path

from . import __version__
from .config import ConfigError, load_config
from .config.resources import (MAX_OUTPUT_SAMPLES, WEAR_CONTACT_MAX_STEP_S, WEAR_OUTPUT_STEP_S,
                               check_wear_resources)
from .io.atomic import OutputError, check_output, writing
from .io.provenance import ProvenanceError

class _DefaultConfig(str):
    """The ``--config`` default: the same path as a string, told apart from the same path given
    on the command line (argparse keeps a default object as it is)."""


DEFAULT_CONFIG = _DefaultConfig("config/config.yaml")
#: where `hipdyn run` and `hipdyn spatial-case` write without --out: beside, not into, the
#: pipeline's results/cases/, results/studies/ and results/spatial_cases/, whose datasets the
#: workflow's tables and figures read
MANUAL_RESULTS = "results/manual"
CONFIG_HELP = "the configuration file (YAML; default %(default)s)"

#: optional dependencies -> (what needs it, the extra of hipdyn that installs it)
OPTIONAL = {
    "numba": ("the compiled engine (solver.engine: compiled) and hipdyn jit", "compiled"),
    "llvmlite": ("the compiled engine (solver.engine: compiled) and hipdyn jit", "compiled"),
}


class _Progress:
    """A progress bar on a terminal (tqdm), shown once a run has taken two seconds."""

    def __init__(self, t_start, t_end, label, enabled):
        self.t0, self.t1, self.label = t_start, t_end, label
        self.enabled = enabled
        self.start = time.perf_counter()
        self.bar = None

    def __call__(self, t):
        if not self.enabled:
            return
        if self.bar is None:
            if time.perf_counter() - self.start < 2.0:
                return
            from tqdm import tqdm

            self.bar = tqdm(total=round(self.t1 - self.t0, 6), unit="s", desc=self.label,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| t = {n:.4f}/{total:.4f} s [{elapsed}<{remaining}]")
        self.bar.n = round(min(t, self.t1) - self.t0, 6)
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.n = self.bar.total
            self.bar.refresh()
            self.bar.close()


def _cmd_list(args):
    cfg = load_config(args.config)
    if args.study:
        st = cfg.studies.get(args.study)
        cfg = cfg.study_config(args.study)
        print(f"study {args.study}: {len(cfg.case_names)} points over " + ", ".join(f"{k} ({len(v)})" for k, v in st.parameters.items()))
    print(f"{'case':24s} cup radius R_b, radial clearance c, initial ball centre (x, y), friction c_f/c_d, time span")
    for name in cfg.case_names + cfg.spatial_case_names:
        c = cfg.case(name)
        x, y = c.initial_state[:2]
        print(
            f"{name:24s} R_b = {c.geometry.cup_radius * 1e3:g} mm, c = {c.geometry.clearance * 1e6:g} um, "
            f"initial ({x * 1e3:g}, {y * 1e3:g}) mm, c_f/c_d = {c.friction.static:g}/{c.friction.dynamic:g}, "
            f"t = {c.t_start:g}..{c.t_end:g} s" + (", model: spatial" if cfg.case_model(name) == "spatial" else "")
        )
    return 0


def _cmd_run(args):
    from .analysis.checks import PhysicsCheckError
    from .engines import SimulationError, simulate
    from .io.case_dataset import to_dataset
    from .io.netcdf import write_netcdf

    cfg = load_config(args.config)
    if args.study:
        cfg = cfg.study_config(args.study)
    if args.case in cfg.data["cases"] and cfg.case_model(args.case) == "spatial":
        raise ConfigError(f"case: {args.case!r} has model: spatial; run it with hipdyn spatial-case {args.case} "
                          "(or snakemake -j2 spatial)")
    case = cfg.case(args.case)
    out = check_output(Path(args.out or Path(MANUAL_RESULTS, *([args.study] if args.study else []), f"{args.case}.nc")))
    show = sys.stderr.isatty() and not args.quiet
    progress = _Progress(case.t_start, case.t_end, args.case, show)
    try:
        traj = simulate(case, progress=progress)
    except SimulationError as exc:
        progress.close()
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    progress.close()
    try:
        ds = to_dataset(traj, cfg.analysis)
    except PhysicsCheckError as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    with writing(out):
        write_netcdf(ds, out)
    print(
        f"{args.case}: {traj.n_steps} steps, {traj.events.n_impacts} impacts, "
        f"peak P_max {float(ds['peak_p_max_dyn']) * 1e-6:.2f} MPa, "
        f"wall {traj.wall_time:.1f} s -> {out}"
    )
    return 0


def _study_folder(study: str) -> Path:
    """results/studies/STUDY: its chunks/ and summaries/, and the point datasets."""
    return Path("results/studies") / study


def _cmd_chunk(args):
    from .io.chunks import ChunkError, run_chunk

    cfg = load_config(args.config)
    cfg.study_config(args.study)  # ConfigError for an unknown study
    study = cfg.studies[args.study]
    names = study.chunk_names()
    if args.chunk in names:
        index = names.index(args.chunk)
    elif args.chunk.isdigit() and int(args.chunk) < len(names):
        index = int(args.chunk)
    else:
        raise ConfigError(f"chunk: {args.chunk!r} is not a chunk of study {args.study!r} "
                          f"({names[0]} to {names[-1]}, or 0 to {len(names) - 1})")
    base = _study_folder(args.study)
    out = check_output(Path(args.out or base / "chunks" / f"{names[index]}.json"))
    summaries = Path(args.summaries or base / "summaries")
    check_output(summaries / "item.json")  # the summaries' folder exists and is writable
    log = None if args.quiet else (lambda line: print(line, flush=True))
    try:
        with writing(out, summaries):
            res = run_chunk(cfg, args.study, index, summaries, out, cases_dir=Path(args.cases or base), log=log)
    except ChunkError as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    n_points = sum(len(s["points"]) for s in res["items"].values())
    print(f"study {args.study} {names[index]}: {len(res['items'])} items ({n_points} points), "
          f"{res['computed']} computed, {res['reused']} reused from {summaries}; integration "
          f"{res['integration_s']:.2f} s of {res['wall_s']:.2f} s -> {out}")
    return 0


def _cmd_study(args):
    from .io.netcdf import write_netcdf
    from .io.study_dataset import study_dataset

    cfg = load_config(args.config)
    scfg = cfg.study_config(args.study)  # raises ConfigError for an unknown study
    study = cfg.studies[args.study]
    out = check_output(Path(args.out or f"results/studies/{args.study}.nc"))
    probe = float(cfg.analysis.get("table2_time_s", 0.11))
    if args.cases:
        from .analysis.studies import summarize_items
        from .io.cases import checked_case

        folder = Path(args.cases)
        datasets = {}
        for name in scfg.case_names:
            p = folder / f"{name}.nc"
            if not p.exists():
                print(f"hipdyn: error: study {args.study!r}: point {name!r}: {str(p)!r} does not exist "
                      f"(run: hipdyn run {name} --study {args.study} --out {p})", file=sys.stderr)
                return 1
            datasets[name] = checked_case(p, scfg, name)
        summaries = summarize_items(study, datasets, cfg.figures, cfg.table2_rows, probe)
    else:
        from .io.chunks import ChunkError, read_chunks

        folder = Path(args.chunks or _study_folder(args.study) / "chunks")
        try:
            summaries = read_chunks(cfg, args.study, [folder / f"{n}.json" for n in study.chunk_names()])
        except ChunkError as exc:
            print(f"hipdyn: error: {exc} (run: hipdyn chunk {args.study} CHUNK)", file=sys.stderr)
            return 1
    ds = study_dataset(cfg, args.study, summaries)
    with writing(out):
        write_netcdf(ds, out)
    print(f"study {args.study}: {len(scfg.case_names)} points, dims {dict(ds.sizes)} -> {out}")
    return 0


def _cmd_table2(args):
    from .analysis.tables import table2
    from .io.cases import checked_case

    cfg = load_config(args.config)
    outs = [check_output(Path(o)) for o in (args.csv, args.netcdf) if o]
    datasets = {}
    for row in cfg.table2_rows:
        p = Path(args.cases) / f"{row['case']}.nc"
        if p.exists():
            datasets[row["case"]] = checked_case(p, cfg, row["case"])
        elif args.csv or args.netcdf:
            print(f"hipdyn: error: table2 case {row['case']!r}: {str(p)!r} does not exist "
                  f"(run: hipdyn run {row['case']} --out {p})", file=sys.stderr)
            return 1
    if args.csv or args.netcdf:
        from .io.tables import write_table2

        with writing(*outs):
            write_table2(cfg, datasets, csv_path=args.csv, nc_path=args.netcdf)
    print(f"{'R_b':>4} {'c':>4} | {'P dyn':>8} {'pub':>8} {'diff%':>6} | {'P qs':>8} {'pub':>8} {'diff%':>6} | "
          f"{'A dyn':>7} {'pub':>7} {'diff%':>6} | {'A qs':>7} {'pub':>7} {'diff%':>6}")
    for r in table2(cfg, datasets):
        cells = []
        for col in ("p_dyn_MPa", "p_qs_MPa", "area_dyn_mm2", "area_qs_mm2"):
            cells.append(f"{r[col]:8.2f} {r[col + '_published']:8.2f} {100 * r[col + '_rel_diff']:+6.2f}")
        print(f"{r['cup_radius_mm']:4g} {r['radial_clearance_um']:4g} | " + " | ".join(cells))
    return 0


def _cmd_inputs(args):
    from .io.inputs import write_inputs

    cfg = load_config(args.config)
    period = cfg.cycle.period
    if not (math.isfinite(args.step_s) and 0 < args.step_s <= period):
        raise ConfigError(f"--step-s: {args.step_s!r} must be a finite step > 0 and <= the period ({period:g} s)")
    if period / args.step_s > MAX_OUTPUT_SAMPLES:
        raise ConfigError(f"--step-s: {args.step_s!r} s gives {period / args.step_s:.3g} samples over the period, more than "
                          f"the bound of {MAX_OUTPUT_SAMPLES:.3g} samples (hipdyn.config.resources.MAX_OUTPUT_SAMPLES)")
    out = check_output(Path(args.out))
    with writing(out):
        write_inputs(cfg, out, step=args.step_s)
    print(f"ISO 14242-1 inputs (step {args.step_s:g} s) -> {out}")
    return 0


def _cmd_table1(args):
    from .io.tables import write_table1_csv

    cfg = load_config(args.config)
    out = check_output(Path(args.out))
    with writing(out):
        write_table1_csv(cfg, out)
    print(f"Table 1 -> {out}")
    return 0


def _cmd_archive(args):
    from .io.archive import ArchiveError, archive_digits, archive_name, build_archive
    from .io.quantize import max_relative_error
    from .io.provenance import git_revision

    cfg = load_config(args.config)
    out = check_output(Path(args.out or Path(args.results) / "archive" / archive_name()))
    digits, label = args.significant_digits, "--significant-digits"
    if digits is None and archive_digits(cfg) is not None:
        digits, label = archive_digits(cfg), "archive.significant_digits"
    try:
        with writing(out):
            build_archive(cfg, args.config, args.results, out, git_revision=git_revision(),
                          significant_digits=digits, digits_label=label)
    except ArchiveError as exc:
        print(f"hipdyn: archive error: {exc}", file=sys.stderr)
        return 1
    kept = ("lossless" if digits is None else
            f"time series to {digits} significant digits, relative error <= {max_relative_error(digits):.2g}")
    print(f"{len(cfg.case_names)} cases -> {out} ({out.stat().st_size / 1e6:.1f} MB, {kept})")
    return 0


def _cmd_unpack(args):
    from .io.archive import ArchiveError, unpack

    cfg = load_config(args.config) if args.config else None
    try:
        placed = unpack(args.archive, args.dest, cfg=cfg, config_label=args.config or "")
    except ArchiveError as exc:
        print(f"hipdyn: archive refused: {exc}", file=sys.stderr)
        return 1
    print(f"{len(placed)} datasets checked and restored below {args.dest}/ "
          f"(checksums and configuration fingerprints match {args.config})")
    return 0


def _cmd_html(args):
    from .report import notebook_html

    src = Path(args.notebook)
    if not src.is_file():
        print(f"hipdyn: error: notebook: {str(src)!r} does not exist", file=sys.stderr)
        return 1
    out = check_output(Path(args.out))
    try:
        notebook_html(src, out, args.title)
    except ValueError as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    print(f"{src} -> {out} ({out.stat().st_size / 1e6:.1f} MB, self-contained)")
    return 0


def _cmd_init(args):
    from .project import ProjectError, init_project, kernel_installed

    try:
        written = init_project(args.dir)
    except ProjectError as exc:
        print(f"hipdyn: error: init: {exc}", file=sys.stderr)
        return 1
    print(f"{len(written)} files -> {args.dir}/ ({', '.join(str(p.relative_to(args.dir)) for p in written)})")
    here = os.path.abspath(args.dir) == os.path.abspath(os.curdir)
    print(f"next: {'' if here else f'cd {args.dir} && '}snakemake -j2   (README.md there says more)")
    if kernel_installed() is False:
        print("the notebooks need the Jupyter kernel 'hipdyn', not installed here: "
              "python -m ipykernel install --sys-prefix --name hipdyn")
    return 0


def _cmd_jit(args):
    """Compile (or load from numba's cache) the kernels of both engines with a 1 ms run of
    one case per engine (the compiled ones in both arithmetics, ``solver.arithmetic``), so
    that no pipeline job pays the compilation (``make venv`` runs it)."""
    import dataclasses

    import numba
    import numpy as np

    from .engines import simulate

    cfg = load_config(args.config)
    case = cfg.case(args.case or cfg.case_names[0])
    case = dataclasses.replace(case, t_end=case.t_start + 1e-3, output_step=min(case.output_step, 1e-4))
    for engine in ("solve_ivp", "compiled"):
        t = time.perf_counter()
        for arithmetic in ("scipy", "fast") if engine == "compiled" else ("scipy",):
            simulate(dataclasses.replace(case, solver=dataclasses.replace(case.solver, engine=engine,
                                                                          arithmetic=arithmetic)))
        if engine == "compiled":
            from .engines import peak_kernels  # noqa: F401  (compiled, or loaded, at import)
        print(f"{engine:9s} kernels ready in {time.perf_counter() - t:5.2f} s")
    from .engines.spatial import simulate_spatial_with
    from .model.spatial import ISO_MOTION, SpatialCase

    from .analysis.wear import CupGrid, wear_map

    t = time.perf_counter()
    for engine, arithmetic in (("solve_ivp", "scipy"), ("compiled", "scipy"), ("compiled", "fast")):
        base = dataclasses.replace(case, solver=dataclasses.replace(case.solver, arithmetic=arithmetic))
        simulate_spatial_with(SpatialCase(base=base, motion=ISO_MOTION), engine)
    wear_map(CupGrid(0.016, 2, 2), np.array([[0.0], [1.0], [0.0]]), np.ones(1), np.ones(1), 1e-4, 1e-4, 1e-16)
    print(f"{'spatial':9s} kernels ready in {time.perf_counter() - t:5.2f} s (both spatial engines and the wear map)")
    from .engines.kernels import arithmetic_mode, blas_core, rhs_contact_into

    print(f"numba {numba.__version__}, cache {rhs_contact_into.stats.cache_path}, BLAS {blas_core()}, "
          f"solver.arithmetic fast: plain-loops, scipy: dot products: {arithmetic_mode()}")
    return 0


class InputError(RuntimeError):
    """An input file that cannot be read; the message names the path and the reason."""


def _os_error_line(exc: OSError) -> str:
    """One line for an OS error: the path(s) and the reason."""
    paths = " -> ".join(repr(os.fsdecode(f)) for f in (exc.filename, exc.filename2) if f is not None)
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.errno == errno.EFBIG:
        from .io.atomic import file_size_limit

        limit = file_size_limit()
        reason = "the file size limit of this process (ulimit -f" + (f", {limit / 1e6:.3g} MB)" if limit else ")")
        reason += " was reached"
    return f"{paths}: {reason}" if paths else reason


def _no_configuration_here(args) -> bool:
    """A command that reads the default configuration (no ``--config``), run outside a project
    folder: says so in one line (status 2) instead of a missing file's error.  A ``--config``
    given on the command line, even the default's path, gets the missing file's error."""
    if not isinstance(getattr(args, "config", None), _DefaultConfig) or os.path.exists(DEFAULT_CONFIG):
        return False
    print(f"hipdyn: error: no configuration here ({DEFAULT_CONFIG} not in {os.getcwd()}): run in a project "
          "folder (hipdyn init DIR writes one) or give --config FILE", file=sys.stderr)
    return True


def _cmd_path(args):
    from .project import ProjectError, installed_file

    try:
        print(installed_file(args.file))
    except ProjectError as exc:
        print(f"hipdyn: error: path: {exc}", file=sys.stderr)
        return 1
    return 0


def finite_float(text: str) -> float:
    """argparse type of every real-valued option: a finite number (``inf``, ``nan`` and
    ``1e999`` are refused: they would pass the range checks or be printed as results)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:80]!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text[:80]!r} is not a finite number")
    return value


def significant_digits(text: str) -> int:
    """argparse type of ``--significant-digits``: a whole number from 1 to 15 (the lower bound
    a case's solver tolerance sets is checked against the case files)."""
    from .io.quantize import MAX_SIGNIFICANT_DIGITS

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:80]!r} is not a whole number") from None
    if not 1 <= value <= MAX_SIGNIFICANT_DIGITS:
        raise argparse.ArgumentTypeError(f"{value} is not from 1 to {MAX_SIGNIFICANT_DIGITS} "
                                         f"(leave the option out for lossless files)")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse's parser, but a wrong argument is one line (the usage is ``--help``'s)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} ({self.prog} --help shows the usage)\n")


def build_parser():
    p = _Parser(
        prog="hipdyn", description="Dynamics of artificial hip joints (Askari et al. 2014). "
        "Start with 'hipdyn init DIR': a project folder with the article's configuration and a "
        "Snakefile that runs the installed pipeline.")
    p.add_argument("--version", action="version", version=f"hipdyn {__version__}", help="print the version and exit")
    sub = p.add_subparsers(dest="command", required=True)
    pn = sub.add_parser("init", help="write a project folder: the article's config/config.yaml, a Snakefile that "
                                     "runs the installed pipeline, README.md",
                        description="Write a project folder that runs the pipeline installed with hipdyn: "
                                    "config/config.yaml (the article's cases, to edit or extend), a Snakefile "
                                    "using the installed workflow as a Snakemake module, profiles/, README.md. "
                                    "Then: cd DIR && snakemake -j2.")
    pn.add_argument("dir", metavar="DIR", help="the folder to write; it must not exist or be empty "
                                               "(nothing is overwritten)")
    pn.set_defaults(func=_cmd_init)
    pp = sub.add_parser("path", help="print where the installed copy of a file of hipdyn is (docs, schema, ...)",
                        description="Print the path of the installed copy of FILE: docs/model.md, docs/claims.md, "
                                    "docs/spatial.md, benchmarks/RESULTS.md, config.schema.yaml (every key of the "
                                    "configuration), tests/data/config-small.yaml, notebooks/fig10.ipynb, ...; without FILE, "
                                    "the folder of the installed pipeline.")
    pp.add_argument("file", metavar="FILE", nargs="?", default="", help="a file of the installed pipeline folder")
    pp.set_defaults(func=_cmd_path)
    pl = sub.add_parser("list", help="list the cases of a configuration",
                        description="List the cases of the configuration, one line each after a header: its geometry, "
                                    "initial ball-centre position, friction coefficients and time span, in the "
                                    "configuration's units (with --study: the points of a study).")
    pl.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pl.add_argument("--study", help="list the points of this study instead")
    pl.set_defaults(func=_cmd_list)
    pr = sub.add_parser("run", help="simulate one case and write its NetCDF file",
                        description="Simulate one case of the configuration (or a study point) and write its NetCDF "
                                    "dataset: time series, event log, peaks, physics checks and provenance.")
    pr.add_argument("case", help="name of the case to simulate, a key of the configuration's cases "
                                 "(hipdyn list shows them), or a study point with --study")
    pr.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pr.add_argument("--out", help="output NetCDF path (default results/manual/CASE.nc, with --study "
                                  "results/manual/STUDY/CASE.nc: not the workflow's results/cases/)")
    pr.add_argument("--quiet", action="store_true", help="no progress bar")
    pr.add_argument("--study", help="CASE is a point of this study (see hipdyn list --study NAME)")
    pr.set_defaults(func=_cmd_run)
    pc = sub.add_parser("chunk", help="run one chunk of a parameter study's points in this process")
    pc.add_argument("study", help="name of the study (see hipdyn list --study NAME)")
    pc.add_argument("chunk", help="chunk name (chunk-000, ...) or 0-based index")
    pc.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pc.add_argument("--out", help="chunk file (default results/studies/STUDY/chunks/CHUNK.json)")
    pc.add_argument("--summaries", help="folder of the item summaries, kept between runs "
                                        "(default results/studies/STUDY/summaries)")
    pc.add_argument("--cases", help="folder of the point datasets of a study with keep_timeseries "
                                    "(default results/studies/STUDY)")
    pc.add_argument("--quiet", action="store_true", help="no line per item")
    pc.set_defaults(func=_cmd_chunk)
    ps = sub.add_parser("study", help="gather the points of a parameter study into one NetCDF dataset")
    ps.add_argument("study", help="name of the study, a key of the configuration's studies")
    ps.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    ps.add_argument("--chunks", help="folder of the chunk files (default results/studies/STUDY/chunks)")
    ps.add_argument("--cases", help="gather from the full point datasets in this folder instead "
                                    "(hipdyn run POINT --study STUDY, or keep_timeseries)")
    ps.add_argument("--out", help="output path (default results/studies/STUDY.nc)")
    ps.set_defaults(func=_cmd_study)
    pt = sub.add_parser("table2", help="print Table 2, ours beside the published values",
                        description="Print Table 2 of the article (dynamic over quasi-static maximum pressure per cup "
                                    "radius and clearance) from the case datasets, our values beside the published ones.")
    pt.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pt.add_argument("--cases", default="results/cases", help="folder of the case NetCDF files")
    pt.add_argument("--csv", help="also write the table as CSV (every case file must exist)")
    pt.add_argument("--netcdf", help="also write the table as NetCDF (every case file must exist)")
    pt.set_defaults(func=_cmd_table2)
    pi = sub.add_parser("inputs", help="write the ISO 14242-1 load and kinematics over one cycle (NetCDF)")
    pi.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pi.add_argument("--out", default="results/inputs/iso14242_1.nc", help="output NetCDF path (default %(default)s)")
    pi.add_argument("--step-s", type=finite_float, default=1.0e-3, help="sample step [s] (default 0.001)")
    pi.set_defaults(func=_cmd_inputs)
    p1 = sub.add_parser("table1", help="write Table 1 (material and geometric inputs) as CSV")
    p1.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    p1.add_argument("--out", default="results/tables/table1.csv", help="output CSV path (default %(default)s)")
    p1.set_defaults(func=_cmd_table1)
    pa = sub.add_parser("archive", help="pack every NetCDF result, the config and a manifest into a zip")
    pa.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pa.add_argument("--results", default="results", help="results folder (cases/, inputs/, tables/)")
    pa.add_argument("--out", help="zip path (default RESULTS/archive/hipdyn-datasets-VERSION.zip)")
    pa.add_argument("--significant-digits", type=significant_digits, metavar="N",
                    help="quantise the cases' float time series to N significant digits (BitRound; N at least "
                    "ceil(-log10(rtol)) + 1 for the solver rtol of every case; default: the configuration's "
                    "archive.significant_digits, else lossless)")
    pa.set_defaults(func=_cmd_archive)
    pu = sub.add_parser("unpack", help="check a dataset archive and restore its datasets (no simulation needed)")
    pu.add_argument("archive", help="hipdyn-datasets-VERSION.zip")
    pu.add_argument("--dest", default="results", help="results folder to restore into (default results)")
    pu.add_argument("--config", default=DEFAULT_CONFIG,
                    help="configuration the datasets must match (default %(default)s)")
    pu.set_defaults(func=_cmd_unpack)
    ph = sub.add_parser("html", help="write an executed notebook (the report) as a self-contained HTML page")
    ph.add_argument("notebook", help="the executed notebook (.ipynb), for example results/notebooks/report.ipynb")
    ph.add_argument("out", help="the HTML page to write, for example results/report/reproduction.html")
    ph.add_argument("--title", default=f"Reproduction of Askari et al. (2014) with hipdyn {__version__}",
                    help="the page title (default: %(default)s)")
    ph.set_defaults(func=_cmd_html)
    pw = sub.add_parser("wear", help="run a spatial case under the full ISO 14242-1 motion and its Archard wear")
    pw.add_argument("case", help="the case of the configuration to run in 3-D (see hipdyn list)")
    pw.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pw.add_argument("--couple", default="ceramic_on_ceramic", help="bearing couple (hipdyn.model.materials.COUPLES)")
    pw.add_argument("--wear-factor", type=finite_float, default=None, help="k [mm3 N-1 m-1] (default: the couple's)")
    pw.add_argument("--head-diameter-mm", type=finite_float, default=40.0, help="head diameter [mm] (default %(default)s)")
    pw.add_argument("--cycles", type=int, default=3, help="walking cycles to run, the last one is the steady one "
                                                         "(default %(default)s)")
    pw.add_argument("--contact-max-step-s", type=finite_float, default=WEAR_CONTACT_MAX_STEP_S,
                    help="largest solver step in contact [s] (default %(default)s)")
    pw.add_argument("--output-step-s", type=finite_float, default=WEAR_OUTPUT_STEP_S,
                    help="step of the output grid [s] (default %(default)s)")
    pw.add_argument("--results", default="results", help="results folder (spatial/ and wear/ below it)")
    pw.add_argument("--gait-csv", default=None,
                    help="a walking cycle as data (time_s, fe_deg, aa_deg, ie_deg, fx_N, fy_N, fz_N; docs/spatial.md) "
                         "in place of the ISO 14242-1 rotations and load")
    pw.add_argument("--cup-inclination-deg", type=finite_float, default=0.0,
                    help="cup inclination [deg], 0-80: the pole tilts laterally (default %(default)s)")
    pw.add_argument("--cup-anteversion-deg", type=finite_float, default=0.0,
                    help="cup anteversion [deg], -30-60: then posteriorly (default %(default)s)")
    pw.add_argument("--engine", choices=("compiled", "solve_ivp"), default=None,
                    help="spatial engine: the numba twin or scipy's solve_ivp (default: compiled when numba is installed)")
    pw.add_argument("--radial-clearance-um", type=finite_float, default=None,
                    help="radial clearance c [um] (default: the couple's, hipdyn.model.materials.COUPLES)")
    pw.add_argument("--wear-out", default=None, help="the wear dataset to write (default RESULTS/wear/CASE.nc)")
    pw.add_argument("--spatial-out", default=None, help="the trajectory to write (default RESULTS/spatial/CASE.nc)")
    pw.set_defaults(func=_cmd_wear)
    pv = sub.add_parser("spatial-case", help="run a case as configured in the spatial model under the full ISO 14242-1 "
                                             "motion (the planar case in 3-D)")
    pv.add_argument("case", help="the case of the configuration (see hipdyn list)")
    pv.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pv.add_argument("--out", help="the trajectory to write (default results/manual/spatial_cases/CASE.nc: not the "
                                  "workflow's results/spatial_cases/)")
    pv.add_argument("--engine", choices=("compiled", "solve_ivp"), default=None,
                    help="spatial engine (default: compiled when numba is installed)")
    pv.set_defaults(func=_cmd_spatial_case)
    pq = sub.add_parser("wear-study-chunk", help="run one chunk of the wear study's points (config wear_study) in this "
                                                  "process and write their summaries")
    pq.add_argument("chunk", help="chunk name (chunk-000, ...) or 0-based index")
    pq.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pq.add_argument("--out", help="chunk file (default results/wear_study/chunks/CHUNK.json)")
    pq.set_defaults(func=_cmd_wear_study_chunk)
    pg = sub.add_parser("wear-study", help="gather the wear study's chunk files into one NetCDF dataset")
    pg.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pg.add_argument("--chunks", default="results/wear_study/chunks", help="folder of the chunk files (default %(default)s)")
    pg.add_argument("--out", default="results/wear_study.nc", help="output path (default %(default)s)")
    pg.set_defaults(func=_cmd_wear_study)
    pz = sub.add_parser("wear-study-figure", help="draw the wear study (results/wear_study.nc)")
    pz.add_argument("study", help="results/wear_study.nc written by 'hipdyn wear-study'")
    pz.add_argument("--png", required=True, help="the PNG to write")
    pz.add_argument("--pdf", help="also write this PDF")
    pz.set_defaults(func=_cmd_wear_study_figure)
    pf = sub.add_parser("wear-figure", help="draw the wear map and wear volume against cycles of a wear run")
    pf.add_argument("wear", help="results/wear/CASE.nc written by 'hipdyn wear'")
    pf.add_argument("--png", required=True, help="the PNG to write")
    pf.add_argument("--pdf", help="also write this PDF")
    pf.set_defaults(func=_cmd_wear_figure)
    ps = sub.add_parser("spatial-figure", help="draw the head centre's path and the moment of a spatial run's steady cycle")
    ps.add_argument("spatial", help="results/spatial/CASE.nc written by 'hipdyn wear'")
    ps.add_argument("--png", required=True, help="the PNG to write")
    ps.add_argument("--pdf", help="also write this PDF")
    ps.set_defaults(func=_cmd_spatial_figure)
    pj = sub.add_parser("jit", help="compile the numba kernels of both engines into numba's cache (once per install)")
    pj.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pj.add_argument("--case", help="case of the 1 ms warm-up runs (default: the first case)")
    pj.set_defaults(func=_cmd_jit)
    _group_commands(p, sub)
    return p


#: the subcommands a user types; the others are the workflow's steps (the Snakefile's
#: rules call them), listed apart in ``hipdyn --help``
USER_COMMANDS = ("init", "list", "run", "table2", "html", "archive", "unpack", "path", "jit")


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's help, but a description or epilog paragraph whose lines start with two
    spaces is kept as written (the list of workflow steps)."""

    def _fill_text(self, text, width, indent):
        return "\n\n".join(par if par.startswith("  ") else super(_HelpFormatter, self)._fill_text(par, width, indent)
                           for par in text.split("\n\n"))


def _group_commands(p, sub):
    """``hipdyn --help``: the user commands under "commands", the workflow's steps after them
    in a group of their own (each still runs as ``hipdyn STEP``, with its own --help)."""
    steps = [a for a in sub._choices_actions if a.dest not in USER_COMMANDS]
    sub._choices_actions[:] = [a for a in sub._choices_actions if a.dest in USER_COMMANDS]
    sub._choices_actions.sort(key=lambda a: USER_COMMANDS.index(a.dest))
    sub.metavar = "COMMAND"
    sub.help = "one of the commands below (hipdyn COMMAND --help)"
    p._positionals.title = "commands"
    width = max(len(a.dest) for a in steps) + 2
    import textwrap

    p.epilog = ("workflow steps (run by the Snakefile's rules; each has --help):\n\n"
                + "\n".join(textwrap.fill(a.help, 79, initial_indent=f"  {a.dest:{width}s}",
                                           subsequent_indent=" " * (width + 2)) for a in steps))
    p.formatter_class = _HelpFormatter


def _cmd_wear(args):
    """Run a spatial case under the full ISO 14242-1 motion for several cycles; write its
    trajectory (results/spatial/<case>.nc) and its Archard wear (results/wear/<case>.nc)."""
    import dataclasses

    from .analysis.wear import run_wear, wear_case
    from .engines.base import SimulationError, blas_core
    from .engines.driver import arithmetic_used
    from .engines.spatial import default_engine
    from .io.atomic import free_bytes
    from .io.netcdf import write_netcdf
    from .io.spatial_dataset import spatial_dataset, wear_dataset
    from .model.materials import COUPLES

    cfg = load_config(args.config)
    base = cfg.case(args.case)
    if args.couple not in COUPLES:
        raise ConfigError(f"--couple: {args.couple!r} is not one of {', '.join(COUPLES)}")
    cp = COUPLES[args.couple]
    k = args.wear_factor if args.wear_factor is not None else cp.wear_factor_mm3_per_Nm
    if k is None or not k > 0:
        raise ConfigError(f"--wear-factor: {k!r}: couple {args.couple!r} has no checked wear factor; give one > 0 "
                          "[mm3 N-1 m-1]")
    if not args.cycles >= 2:
        raise ConfigError(f"--cycles: {args.cycles!r} must be >= 2 (the last two are compared)")
    for key in ("contact_max_step_s", "output_step_s"):
        if not getattr(args, key) > 0:
            raise ConfigError(f"--{key.replace('_', '-')}: {getattr(args, key)!r} must be > 0")
    check_wear_resources(args.cycles, base.cycle.period, args.output_step_s, args.contact_max_step_s,
                         ("--cycles", "--output-step-s", "--contact-max-step-s"), free_bytes(Path(args.results)))
    if not args.head_diameter_mm > 0:
        raise ConfigError(f"--head-diameter-mm: {args.head_diameter_mm!r} must be > 0")
    if args.radial_clearance_um is not None and not 0 < args.radial_clearance_um <= 1000:
        raise ConfigError(f"--radial-clearance-um: {args.radial_clearance_um!r} must be in (0, 1000] (um)")
    for key, lo, hi in (("cup_inclination_deg", 0.0, 80.0), ("cup_anteversion_deg", -30.0, 60.0)):
        if not lo <= getattr(args, key) <= hi:
            raise ConfigError(f"--{key.replace('_', '-')}: {getattr(args, key)!r} must be in [{lo:g}, {hi:g}] (deg)")
    gait = None
    if args.gait_csv is not None:
        from .config.gait import GaitError, read_gait_csv

        try:
            gait = read_gait_csv(args.gait_csv, base.cycle.period)
        except GaitError as exc:
            raise ConfigError(f"--gait-csv: {exc}") from None
    case, frac = wear_case(
        base, args.couple, args.head_diameter_mm * 1e-3,
        None if args.radial_clearance_um is None else args.radial_clearance_um * 1e-6,
        contact_max_step=args.contact_max_step_s, output_step=args.output_step_s, gait=gait,
        cup_inclination=math.radians(args.cup_inclination_deg), cup_anteversion=math.radians(args.cup_anteversion_deg))
    c = case.base.geometry.clearance
    engine = args.engine or default_engine()
    try:
        r = run_wear(case, args.cycles, k, engine=engine)
    except SimulationError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    d, traj = r["derived"], r["trajectory"]
    attrs = {"case": args.case, "couple": args.couple, "wear_factor_mm3_per_Nm": k, "head_diameter_mm": args.head_diameter_mm,
             "radial_clearance_um": c * 1e6, "max_penetration_fraction": frac, "contact_max_step_s": args.contact_max_step_s,
             "output_step_s": args.output_step_s, "n_steps": traj.n_steps, "rotation_sequence": "R = Rz(FE) Rx(AA) Ry(IE)",
             "frame": "cup frame: x anterior, y superior (pole), z lateral", "wall_time_s": traj.wall_time,
             "engine": engine, "period_s": case.base.cycle.period, "cup_inclination_deg": args.cup_inclination_deg,
             "arithmetic": arithmetic_used(dataclasses.replace(case.base.solver, engine=engine), spatial=True),
             "blas_core": blas_core(),
             "cup_anteversion_deg": args.cup_anteversion_deg,
             "motion": f"gait CSV {args.gait_csv}" if gait is not None else "ISO 14242-1 (config iso14242 and ISO_MOTION)"}
    ds = spatial_dataset(traj, d, attrs, f"case {args.case}, {args.couple}, {args.head_diameter_mm:g} mm head",
                         f"wear {args.case}")
    wear = wear_dataset(r, attrs, f"wear {args.case}")
    out = Path(args.results)
    spatial_out = check_output(Path(args.spatial_out) if args.spatial_out else out / "spatial" / f"{args.case}.nc")
    wear_out = check_output(Path(args.wear_out) if args.wear_out else out / "wear" / f"{args.case}.nc")
    with writing(spatial_out, wear_out):
        write_netcdf(ds, spatial_out)
        write_netcdf(wear, wear_out)
    print(f"{args.case} ({args.couple}): {r['volume_per_million'] * 1e9:.4g} mm3 per million cycles "
          f"(cycle {r['steady_cycle']}, change from the previous cycle {r['settling']:.2%}); wall {traj.wall_time:.1f} s")
    return 0


def _cmd_spatial_case(args):
    """Run a case of the configuration as it is (its geometry, material, initial state, span
    and solver settings) in the spatial model under the full ISO 14242-1 motion; write its
    trajectory (results/spatial_cases/<case>.nc)."""
    import dataclasses

    from .engines.base import SimulationError, blas_core
    from .engines.driver import arithmetic_used
    from .engines.spatial import default_engine, simulate_spatial_with
    from .io.netcdf import write_netcdf
    from .io.spatial_dataset import spatial_dataset
    from .model.spatial import ISO_MOTION, SpatialCase, SpatialModel

    cfg = load_config(args.config)
    base = cfg.case(args.case)
    case = SpatialCase(base=base, motion=ISO_MOTION)
    engine = args.engine or default_engine()
    try:
        traj = simulate_spatial_with(case, engine)
    except SimulationError as exc:
        print(f"hipdyn: {exc}", file=sys.stderr)
        return 1
    d = SpatialModel(case).derived(traj.grid_t, traj.grid_z, traj.grid_contact, traj.grid_vimp)
    attrs = {"case": args.case, "radial_clearance_um": base.geometry.clearance * 1e6,
             "cup_radius_mm": base.geometry.cup_radius * 1e3, "output_step_s": base.output_step,
             "n_steps": traj.n_steps, "rotation_sequence": "R = Rz(FE) Rx(AA) Ry(IE)",
             "frame": "cup frame: x anterior, y superior (pole), z lateral", "wall_time_s": traj.wall_time,
             "engine": engine, "period_s": base.cycle.period, "case_config_yaml": base.config_yaml,
             "arithmetic": arithmetic_used(dataclasses.replace(base.solver, engine=engine), spatial=True),
             "blas_core": blas_core(),
             "motion": "ISO 14242-1 (config iso14242 and ISO_MOTION)"}
    out = check_output(Path(args.out) if args.out else Path(MANUAL_RESULTS) / "spatial_cases" / f"{args.case}.nc")
    with writing(out):
        write_netcdf(spatial_dataset(traj, d, attrs, f"case {args.case} as configured", f"spatial-case {args.case}"), out)
    print(f"{args.case}: spatial, {traj.n_steps} steps, wall {traj.wall_time:.1f} s -> {out}")
    return 0


def _wear_study_of(cfg, name):
    if cfg.wear_study is None:
        raise ConfigError(f"{name}: no wear_study section")
    return cfg.wear_study


def _cmd_wear_study_chunk(args):
    """Run the points of one chunk of the wear study; write their summaries (JSON)."""
    from .analysis.wear_study import run_point
    from .engines.base import SimulationError
    from .io.wear_study_dataset import chunk_fingerprint, write_chunk

    cfg = load_config(args.config)
    ws = _wear_study_of(cfg, args.config)
    points = ws.chunk_points(args.chunk)
    chunk = ws.chunk_names()[int(args.chunk)] if args.chunk.isdigit() else args.chunk
    out = Path(args.out) if args.out else Path("results") / "wear_study" / "chunks" / f"{chunk}.json"
    summaries = []
    for p in points:
        try:
            s = run_point(cfg, p)
        except SimulationError as exc:
            print(f"hipdyn: wear study point {p.name}: {exc}", file=sys.stderr)
            return 1
        summaries.append(s)
        print(f"{p.name}: {s['load_sliding']:.4g} N m per cycle, peak P_max {s['peak_p_max'] * 1e-6:.4g} MPa, "
              f"peak |M| {s['peak_abs_moment']:.3g} N m, {s['volume_per_million'] * 1e9:.4g} mm3 per million cycles; "
              f"wall {s['wall_time']:.1f} s", flush=True)
    write_chunk(summaries, chunk_fingerprint(cfg, chunk), out)
    return 0


def _cmd_wear_study(args):
    """Gather the wear study's chunk files into results/wear_study.nc."""
    from .io.netcdf import write_netcdf
    from .io.wear_study_dataset import read_chunks, wear_study_dataset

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


def _cmd_wear_study_figure(args):
    """Draw the wear study's figure (:func:`hipdyn.figures.wear.plot_wear_study`)."""
    return _draw_dataset_figure("study", args.study, "plot_wear_study", args)


#: what each figure of :func:`_draw_dataset_figure` reads: variables, attributes, the command
#: that writes such a dataset
FIGURE_INPUTS = {
    "plot_wear": (("depth_per_cycle", "polar", "azimuth", "volume_per_cycle", "cycle"),
                  ("steady_cycle", "couple", "volume_per_million_cycles_mm3"), "hipdyn wear"),
    "plot_spatial": (("time", "position", "moment"), (), "hipdyn wear or hipdyn spatial-case"),
    "plot_wear_study": (("head_diameter", "couple", "load_sliding_per_cycle", "wear_volume_per_million_cycles",
                         "peak_p_max", "peak_abs_moment"), (), "hipdyn wear-study"),
}


def _draw_dataset_figure(key: str, name: str, plot: str, args):
    """Draw ``hipdyn.figures.wear.<plot>`` of the dataset ``name`` (given as argument ``key``)
    into ``args.png`` (and ``args.pdf``)."""
    import xarray as xr

    from .figures import wear as figures
    from .figures.style import save_figure

    path = Path(name)
    if not path.is_file():
        raise ConfigError(f"{key}: {name!r}: no such file")
    try:
        ds = xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise InputError(f"{name!r}: not a NetCDF dataset ({(str(exc).splitlines() or [type(exc).__name__])[0][:80]})") from None
    with ds:
        variables, attrs, writer = FIGURE_INPUTS[plot]
        missing = [v for v in variables if v not in ds.variables] + [a for a in attrs if a not in ds.attrs]
        if missing:
            raise InputError(f"{name!r}: not a {key} dataset ({writer} writes one): it lacks {missing[0]!r}"
                             + (f" and {len(missing) - 1} more" if len(missing) > 1 else ""))
        fig = getattr(figures, plot)(ds.load())
    save_figure(fig, args.png, args.pdf)
    return 0


def _cmd_wear_figure(args):
    """Draw the figure of one wear run (:func:`hipdyn.figures.wear.plot_wear`)."""
    return _draw_dataset_figure("wear", args.wear, "plot_wear", args)


def _cmd_spatial_figure(args):
    """Draw the path and moment figure of one spatial run (:func:`hipdyn.figures.wear.plot_spatial`)."""
    return _draw_dataset_figure("spatial", args.spatial, "plot_spatial", args)


class Terminated(BaseException):
    """SIGTERM or SIGHUP (what ``timeout``, ``kill``, SLURM and a closed terminal send), raised
    in the main thread like KeyboardInterrupt for SIGINT, so that the atomic writes remove
    their temporary file and :func:`main` ends with one line."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _terminate(signum, _frame):
    raise Terminated(signum)


#: the signals :func:`main` handles as SIGINT is (when their disposition is the default: a
#: SIGHUP that nohup set to be ignored stays ignored)
TERMINATING = (signal.SIGTERM, signal.SIGHUP)


@contextlib.contextmanager
def _terminating_signals():
    previous = {}
    for sig in TERMINATING:
        try:
            if signal.getsignal(sig) is signal.SIG_DFL:
                previous[sig] = signal.signal(sig, _terminate)
        except ValueError:  # not the main thread: signals cannot be handled here
            pass
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class _Interrupts:
    """SIGINT in the main thread: the first raises KeyboardInterrupt (as Python's own handler
    does), a second while the first is being handled is ignored, so that the one line and
    status 130 cannot be cut short by a repeated Ctrl-C."""

    def __init__(self):
        self.seen = False

    def __call__(self, signum, frame):
        if self.seen:
            return
        self.seen = True
        raise KeyboardInterrupt

    @contextlib.contextmanager
    def installed(self):
        try:
            previous = signal.signal(signal.SIGINT, self)
        except ValueError:  # not the main thread
            yield
            return
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def _held_runtime_warnings(held: list):
    """numpy's RuntimeWarnings (overflow, invalid value, ...) of a command go to ``held``
    instead of stderr; other warnings are shown as usual."""
    import warnings

    show = warnings.showwarning

    def hold(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, RuntimeWarning):
            held.append(f"{message} ({Path(filename).name}:{lineno})")
        else:
            show(message, category, filename, lineno, file, line)

    with warnings.catch_warnings():
        warnings.showwarning = hold
        yield


def main(argv=None):
    """Run one command; returns its exit status (module notes).  A RuntimeWarning raised by a
    command that fails is dropped (the one-line error says what went wrong); one raised by a
    command that succeeds is printed after it, one line each."""
    interrupts = _Interrupts()
    command = "hipdyn"
    held: list[str] = []
    with interrupts.installed():
        try:
            args = build_parser().parse_args(argv)
            command = args.command
            if _no_configuration_here(args):
                return 2
            with _terminating_signals(), _held_runtime_warnings(held):
                rc = _run(args)
        except KeyboardInterrupt:  # outside the command itself (parsing, the handlers' set-up)
            rc = _interrupted(command)
        if rc == 0:
            for line in dict.fromkeys(held):
                print(f"hipdyn: warning: {line}", file=sys.stderr)
    return rc


def _interrupted(command: str) -> int:
    """Ctrl-C: one line and the shell's status for SIGINT; atomic writes leave no partial file."""
    print(f"hipdyn: interrupted ({command})", file=sys.stderr)
    return 130


def _run(args):
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"hipdyn: config error: {exc}", file=sys.stderr)
        return 2
    except (OutputError, InputError, ProvenanceError) as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    except ModuleNotFoundError as exc:
        top = (exc.name or "").partition(".")[0]
        if top not in OPTIONAL:
            raise
        what, extra = OPTIONAL[top]
        print(f"hipdyn: error: {top} is not installed, and {what} need it: "
              f"pip install 'hipdyn[{extra}]', or run with solver.engine: solve_ivp", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return _interrupted(args.command)
    except Terminated as exc:
        # the shell's status for a signal: 128 + its number (143 SIGTERM, 129 SIGHUP)
        print(f"hipdyn: terminated by {signal.Signals(exc.signum).name} ({args.command})", file=sys.stderr)
        return 128 + exc.signum
    except BrokenPipeError:
        # the reader went away (hipdyn list | head): stop quietly, as other command-line tools do
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except OSError as exc:
        # any other file-system failure (no space, permission, a folder where a file belongs,
        # a missing parent): the path and the reason
        print(f"hipdyn: error: {_os_error_line(exc)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
