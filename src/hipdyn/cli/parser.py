"""The parser of the command line: every subcommand, its arguments and its help
(``hipdyn --help`` lists the user commands and the workflow's steps apart).  Each subcommand
names its handler (``handler``), a function of :mod:`hipdyn.cli` that :func:`hipdyn.cli.main` calls."""

from __future__ import annotations

import argparse
import math
import textwrap

from .. import __version__
from ..config.resources import WEAR_CONTACT_MAX_STEP_S, WEAR_OUTPUT_STEP_S


class _DefaultConfig(str):
    """The ``--config`` default: the same path as a string, told apart from the same path given
    on the command line (argparse keeps a default object as it is)."""


DEFAULT_CONFIG = _DefaultConfig("config/config.yaml")

#: where `hipdyn run` and `hipdyn spatial-case` write without --out: beside, not into, the
#: pipeline's results/cases/, results/studies/ and results/spatial_cases/, whose datasets the
#: workflow's tables and figures read
MANUAL_RESULTS = "results/manual"

CONFIG_HELP = "the configuration file (YAML; default %(default)s)"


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
    from ..io.quantize import MAX_SIGNIFICANT_DIGITS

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
    pn.set_defaults(handler="_cmd_init")
    pp = sub.add_parser("path", help="print where the installed copy of a file of hipdyn is (docs, schema, ...)",
                        description="Print the path of the installed copy of FILE: docs/model.md, docs/claims.md, "
                                    "docs/spatial.md, benchmarks/RESULTS.md, config.schema.yaml (every key of the "
                                    "configuration), tests/data/config-small.yaml, notebooks/fig10.ipynb, ...; without FILE, "
                                    "the folder of the installed pipeline.")
    pp.add_argument("file", metavar="FILE", nargs="?", default="", help="a file of the installed pipeline folder")
    pp.set_defaults(handler="_cmd_path")
    pl = sub.add_parser("list", help="list the cases of a configuration",
                        description="List the cases of the configuration, one line each after a header: its geometry, "
                                    "initial ball-centre position, friction coefficients and time span, in the "
                                    "configuration's units (with --study: the points of a study).")
    pl.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pl.add_argument("--study", help="list the points of this study instead")
    pl.set_defaults(handler="_cmd_list")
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
    pr.set_defaults(handler="_cmd_run")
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
    pc.set_defaults(handler="_cmd_chunk")
    ps = sub.add_parser("study", help="gather the points of a parameter study into one NetCDF dataset")
    ps.add_argument("study", help="name of the study, a key of the configuration's studies")
    ps.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    ps.add_argument("--chunks", help="folder of the chunk files (default results/studies/STUDY/chunks)")
    ps.add_argument("--cases", help="gather from the full point datasets in this folder instead "
                                    "(hipdyn run POINT --study STUDY, or keep_timeseries)")
    ps.add_argument("--out", help="output path (default results/studies/STUDY.nc)")
    ps.set_defaults(handler="_cmd_study")
    pt = sub.add_parser("table2", help="print Table 2, ours beside the published values",
                        description="Print Table 2 of the article (dynamic over quasi-static maximum pressure per cup "
                                    "radius and clearance) from the case datasets, our values beside the published ones.")
    pt.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pt.add_argument("--cases", default="results/cases", help="folder of the case NetCDF files")
    pt.add_argument("--csv", help="also write the table as CSV (every case file must exist)")
    pt.add_argument("--netcdf", help="also write the table as NetCDF (every case file must exist)")
    pt.set_defaults(handler="_cmd_table2")
    pi = sub.add_parser("inputs", help="write the ISO 14242-1 load and kinematics over one cycle (NetCDF)")
    pi.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pi.add_argument("--out", default="results/inputs/iso14242_1.nc", help="output NetCDF path (default %(default)s)")
    pi.add_argument("--step-s", type=finite_float, default=1.0e-3, help="sample step [s] (default 0.001)")
    pi.set_defaults(handler="_cmd_inputs")
    p1 = sub.add_parser("table1", help="write Table 1 (material and geometric inputs) as CSV")
    p1.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    p1.add_argument("--out", default="results/tables/table1.csv", help="output CSV path (default %(default)s)")
    p1.set_defaults(handler="_cmd_table1")
    pa = sub.add_parser("archive", help="pack every NetCDF result, the config and a manifest into a zip")
    pa.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pa.add_argument("--results", default="results", help="results folder (cases/, inputs/, tables/)")
    pa.add_argument("--out", help="zip path (default RESULTS/archive/hipdyn-datasets-VERSION.zip)")
    pa.add_argument("--significant-digits", type=significant_digits, metavar="N",
                    help="quantise the cases' float time series to N significant digits (BitRound; N at least "
                    "ceil(-log10(rtol)) + 1 for the solver rtol of every case; default: the configuration's "
                    "archive.significant_digits, else lossless)")
    pa.set_defaults(handler="_cmd_archive")
    pu = sub.add_parser("unpack", help="check a dataset archive and restore its datasets (no simulation needed)")
    pu.add_argument("archive", help="hipdyn-datasets-VERSION.zip")
    pu.add_argument("--dest", default="results", help="results folder to restore into (default results)")
    pu.add_argument("--config", default=DEFAULT_CONFIG,
                    help="configuration the datasets must match (default %(default)s)")
    pu.set_defaults(handler="_cmd_unpack")
    ph = sub.add_parser("html", help="write an executed notebook (the report) as a self-contained HTML page")
    ph.add_argument("notebook", help="the executed notebook (.ipynb), for example results/notebooks/report.ipynb")
    ph.add_argument("out", help="the HTML page to write, for example results/report/reproduction.html")
    ph.add_argument("--title", default=f"Reproduction of Askari et al. (2014) with hipdyn {__version__}",
                    help="the page title (default: %(default)s)")
    ph.set_defaults(handler="_cmd_html")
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
    pw.set_defaults(handler="_cmd_wear")
    pv = sub.add_parser("spatial-case", help="run a case as configured in the spatial model under the full ISO 14242-1 "
                                             "motion (the planar case in 3-D)")
    pv.add_argument("case", help="the case of the configuration (see hipdyn list)")
    pv.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pv.add_argument("--out", help="the trajectory to write (default results/manual/spatial_cases/CASE.nc: not the "
                                  "workflow's results/spatial_cases/)")
    pv.add_argument("--engine", choices=("compiled", "solve_ivp"), default=None,
                    help="spatial engine (default: compiled when numba is installed)")
    pv.set_defaults(handler="_cmd_spatial_case")
    pq = sub.add_parser("wear-study-chunk", help="run one chunk of the wear study's points (config wear_study) in this "
                                                  "process and write their summaries")
    pq.add_argument("chunk", help="chunk name (chunk-000, ...) or 0-based index")
    pq.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pq.add_argument("--out", help="chunk file (default results/wear_study/chunks/CHUNK.json)")
    pq.set_defaults(handler="_cmd_wear_study_chunk")
    pg = sub.add_parser("wear-study", help="gather the wear study's chunk files into one NetCDF dataset")
    pg.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pg.add_argument("--chunks", default="results/wear_study/chunks", help="folder of the chunk files (default %(default)s)")
    pg.add_argument("--out", default="results/wear_study.nc", help="output path (default %(default)s)")
    pg.set_defaults(handler="_cmd_wear_study")
    pm = sub.add_parser("wear-compare", help="run one hip simulator of the configuration (config simulators) under "
                                             "its own inputs and write its runs (CSV)",
                        description="Run each head of one hip simulator of the configuration's simulators section in "
                                    "the spatial model under the simulator's own couple, motion and load, and write a "
                                    "row per head and contact model: the load-sliding integral and the cup-cell "
                                    "integrals of each wear law over the steady cycle (docs/spatial.md).")
    pm.add_argument("simulator", help="the simulator, a key of the configuration's simulators")
    pm.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pm.add_argument("--out", help="the runs file to write (default results/wear_compare/SIMULATOR/runs.csv)")
    pm.add_argument("--engine", choices=("compiled", "solve_ivp"), default=None,
                    help="spatial engine (default: compiled when numba is installed)")
    pm.set_defaults(handler="_cmd_wear_compare")
    pk = sub.add_parser("wear-compare-table", help="gather the runs of every hip simulator into the comparison table "
                                                   "(CSV)",
                        description="Gather the runs file of every simulator of the configuration (hipdyn wear-compare "
                                    "SIMULATOR) into the comparison table: ours beside the published value, their "
                                    "ratio and what still differs.")
    pk.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pk.add_argument("--runs", default="results/wear_compare",
                    help="folder of the runs files, SIMULATOR/runs.csv (default %(default)s)")
    pk.add_argument("--out", help="the table to write (default RUNS/table.csv)")
    pk.set_defaults(handler="_cmd_wear_compare_table")
    pc2 = sub.add_parser("worn-cup", help="wear the cup of one entry of the configuration (config worn_cup): the "
                                          "surface updated with the wear map, against the linear extrapolation",
                         description="Run the steady cycle of the entry's wear run or hip simulator in the spatial "
                                     "model, then wear the cup for million_cycles with its surface updated every "
                                     "update_every_million_cycles by the elastic-foundation wear map, and write the "
                                     "volume and deepest point at each update beside their linear extrapolation, the "
                                     "final recession map and the cycle counts until which the extrapolation holds "
                                     "within 5 % (docs/spatial.md, section 14).")
    pc2.add_argument("name", help="the entry, a key of the configuration's worn_cup section")
    pc2.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pc2.add_argument("--out", help="the dataset to write (default results/worn_cup/NAME.nc)")
    pc2.add_argument("--engine", choices=("compiled", "solve_ivp"), default=None,
                     help="spatial engine (default: the wear run's, else compiled when numba is installed)")
    pc2.set_defaults(handler="_cmd_worn_cup")
    pj = sub.add_parser("jit", help="compile the numba kernels of both engines into numba's cache (once per install)")
    pj.add_argument("--config", default=DEFAULT_CONFIG, help=CONFIG_HELP)
    pj.add_argument("--case", help="case of the 1 ms warm-up runs (default: the first case)")
    pj.set_defaults(handler="_cmd_jit")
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
    p.epilog = ("workflow steps (run by the Snakefile's rules; each has --help):\n\n"
                + "\n".join(textwrap.fill(a.help, 79, initial_indent=f"  {a.dest:{width}s}",
                                           subsequent_indent=" " * (width + 2)) for a in steps))
    p.formatter_class = _HelpFormatter
