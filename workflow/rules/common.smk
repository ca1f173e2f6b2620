# Helpers of the hipdyn workflow: which configuration file is used, output path patterns,
# the source files each stage depends on, and the input/param functions of the rules.
# The library (src/hipdyn) knows nothing of Snakemake; the rules call its `hipdyn` CLI.

import copy
import json
import os
import re
import shlex
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError

import hipdyn
from hipdyn import sources
from hipdyn.calibrate import READINGS as CALIBRATE_READINGS
from hipdyn.config import ConfigError, load_config
from hipdyn.config.schema import SCHEMA_PATH
from hipdyn.io.archive import archive_name
from hipdyn.io.chunks import chunk_fingerprint
from hipdyn.io.wear_study_dataset import chunk_fingerprint as wear_study_chunk_fingerprint
from hipdyn.io.worn_cup_dataset import worn_cup_fingerprint
from hipdyn.io.inputs import cycle_sha256
from hipdyn.io.provenance import sha256


def _near(path):
    """``path`` relative to the working directory when below it (readable logs), else absolute."""
    path = Path(path).resolve()
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


# ---------------------------------------------------------------------------------------
# the configuration file
# ---------------------------------------------------------------------------------------
# hipdyn reads one configuration file (every job gets its path), and checks it with the
# function every `hipdyn` command calls (hipdyn.config.load_config), so that both entry
# points refuse the same files with the same line.  Snakemake would deep-merge a
# --configfile onto config/config.yaml (so the small CI config would inherit every case of
# the real one); here a --configfile *replaces* config/config.yaml instead, and the
# Snakefile has no `configfile:` directive: Snakemake's own reading of the default file
# would name neither the file nor the line of a YAML error.
def stop(message, status=2):
    """End the workflow before any job with one line on stderr and ``status`` (2: the
    configuration, as the `hipdyn` commands); a WorkflowError would add the Snakefile's
    line and a traceback frame."""
    print(f"hipdyn: {message}", file=sys.stderr)
    sys.exit(status)


_CLI_CONFIGS = [str(p) for p in workflow.overwrite_configfiles]
if len(_CLI_CONFIGS) > 1:
    stop(
        f"config error: --configfile: give one configuration file, got {len(_CLI_CONFIGS)} ({', '.join(_CLI_CONFIGS)})"
    )
if workflow.config_settings.config:
    stop(
        f"config error: --config: {', '.join(sorted(workflow.config_settings.config))}: command-line overrides are "
        "not supported (every job reads the configuration file); edit a copy and pass --configfile COPY"
    )
CONFIG_PATH = _near(_CLI_CONFIGS[0]) if _CLI_CONFIGS else "config/config.yaml"
try:
    HIPDYN_CONFIG = load_config(CONFIG_PATH)
except ConfigError as _exc:
    stop(f"config error: {_exc}")
config.clear()
config.update(copy.deepcopy(HIPDYN_CONFIG.data))
# The simulation jobs read the file through this variable rather than a param, so that a
# case's dataset depends on the case's configuration (its SHA-256 param), not on the path.
os.environ["HIPDYN_CONFIG"] = CONFIG_PATH
# Jobs run the tools of the environment Snakemake itself runs in (hipdyn, papermill,
# jupyter), also when that environment is not activated.
_TOOLS = os.path.dirname(sys.executable)
_PATH = os.environ["PATH"]
os.environ["PATH"] = os.pathsep.join([_TOOLS, _PATH])


envvars:
    "HIPDYN_CONFIG",
    "PATH",


def schema_error(exc):
    """The one line of a failed schema validation (jsonschema's, through Snakemake), naming the key."""
    # snakemake.utils.validate raises WorkflowError while handling jsonschema's ValidationError
    cause = exc.__cause__ or exc.__context__
    if not hasattr(cause, "absolute_path"):
        return f"config error: {CONFIG_PATH}: {exc}".split("\n")[0]
    where = (
        ".".join(f"[{p}]" if isinstance(p, int) else str(p) for p in cause.absolute_path).replace(".[", "[")
        or "(top level)"
    )
    return f"config error: {CONFIG_PATH}: {where}: {cause.message} (jsonschema)"


# ---------------------------------------------------------------------------------------
# output paths (all below results/)
# ---------------------------------------------------------------------------------------
RESULTS = "results"
INPUTS_NC = "results/inputs/iso14242_1.nc"
CASES_DIR = "results/cases"
CASE_NC = "results/cases/{case}.nc"
TABLE1_CSV = "results/tables/table1.csv"
TABLE2_CSV = "results/tables/table2.csv"
TABLE2_NC = "results/tables/table2.nc"
FIGURE_PNG = "results/figures/{fig}.png"
FIGURE_PDF = "results/figures/{fig}.pdf"
FIGURE_NOTEBOOK = "results/notebooks/{fig}.ipynb"
REPORT_NOTEBOOK = "results/notebooks/report.ipynb"
REPORT_DIR = "results/report"
REPORT_HTML = "results/report/reproduction.html"
ARCHIVE_ZIP = os.path.join(RESULTS, "archive", archive_name(hipdyn.__version__))


# ---------------------------------------------------------------------------------------
# source files the stages depend on
# ---------------------------------------------------------------------------------------
def workflow_source(pattern):
    """A file of this checkout (notebooks/...), also when --directory points elsewhere."""
    return _near(HIPDYN_ROOT / pattern)


# The article's figures are the notebooks notebooks/figNN.ipynb, one each (a new notebook
# there is a new figure, target and part of `all`).  A figure shows the cases the config's
# `figures` map lists for it; one the map does not name (04, 06, 07) shows inputs only.
FIGURES = sorted(p.stem for p in (HIPDYN_ROOT / "notebooks").glob("fig[0-9]*.ipynb"))
if not FIGURES:
    raise WorkflowError(f"no figure notebooks (figNN.ipynb) in {workflow_source('notebooks')}")


def code_of(*entry_modules):
    """The files of the hipdyn package a job that imports ``entry_modules`` runs
    (:func:`hipdyn.sources.code_of`), as paths for the rule's input."""
    return [_near(p) for p in sources.code_of(*entry_modules)]


# The code each job depends on, derived from what it imports (hipdyn.sources; no list of
# modules to keep up to date): a change to any module a job runs, or to the schema, reruns it, and no other
# change does.  A job's code is its function of hipdyn.runs and what that imports: a case runs
# the config loader, the engines, the peaks and physics checks of analysis/ and the
# case-dataset writer of io/ (hipdyn.runs.case); the tables, claims,
# archive, figures, report and CLI code are not among them, so editing those never
# re-simulates a case.
SIMULATION_CODE = code_of("hipdyn.config", "hipdyn.runs.case", "hipdyn.io.netcdf")
INPUTS_CODE = code_of("hipdyn.config", "hipdyn.io.inputs")
TABLES_CODE = code_of("hipdyn.config", "hipdyn.runs.tables")
STUDY_GATHER_CODE = code_of("hipdyn.config", "hipdyn.runs.gather", "hipdyn.io.netcdf")
# the figure notebooks (figNN, study_<name>) import figures/ and the config loader
FIGURE_CODE = code_of("hipdyn.config", "hipdyn.figures.article", "hipdyn.figures.studies")
# notebooks/report.ipynb imports the figure code, the report's HTML pieces, the tables and the
# reader of the wear comparisons' table
REPORT_CODE = code_of(
    "hipdyn.config",
    "hipdyn.figures.article",
    "hipdyn.report",
    "hipdyn.analysis.tables",
    "hipdyn.analysis.readings",
    "hipdyn.figures.readings",
    "hipdyn.figures.worn_cup",
    "hipdyn.io.wear_compare",
)

FIGURE_NOTEBOOK_SOURCE = workflow_source("notebooks/{fig}.ipynb")
REPORT_NOTEBOOK_SOURCE = workflow_source("notebooks/report.ipynb")


# ---------------------------------------------------------------------------------------
# input and param functions
# ---------------------------------------------------------------------------------------
def case_config_sha256(wildcards):
    """SHA-256 of one case's merged configuration: the params trigger of its simulation."""
    return sha256(HIPDYN_CONFIG.case_yaml(wildcards.case))


def case_priority(wildcards):
    """Scheduling priority of a case's simulation: its span in milliseconds (Snakemake
    starts the selectable job of highest priority first)."""
    case = HIPDYN_CONFIG.case(wildcards.case)
    return int(round(1000.0 * (case.t_end - case.t_start)))


def iso14242_sha256():
    return cycle_sha256(HIPDYN_CONFIG)


def figure_cases(fig):
    """The cases a figure shows, in the order of the config's `figures` map (none for a
    figure the map does not name)."""
    return list(HIPDYN_CONFIG.figures.get(fig, []))


def figure_case_files(wildcards):
    return expand(CASE_NC, case=figure_cases(wildcards.fig))


def figure_case_paths_yaml(wildcards):
    """papermill -y parameter: {case_paths: {case: file}} (JSON is YAML)."""
    return json.dumps({"case_paths": dict(zip(figure_cases(wildcards.fig), figure_case_files(wildcards)))})


def table2_case_files():
    return expand(CASE_NC, case=[row["case"] for row in HIPDYN_CONFIG.table2_rows])


def all_case_files():
    return expand(CASE_NC, case=HIPDYN_CONFIG.case_names)


def figure_outputs(fig):
    return expand([FIGURE_PNG, FIGURE_PDF], fig=fig)


def report_parameters_yaml(**extra):
    """papermill -y parameters of the report notebook (and the ``extra`` ones)."""
    return json.dumps(
        {
            "case_paths": dict(zip(HIPDYN_CONFIG.case_names, all_case_files())),
            "figure_paths": dict(zip(FIGURES, expand(FIGURE_PNG, fig=FIGURES))),
            **extra,
        }
    )


def input_cases_dir(wildcards, input):
    """The folder of the case files a job reads (`hipdyn table2 --cases`)."""
    return os.path.dirname(input.cases[0]) if input.cases else CASES_DIR


def input_results_dir(wildcards, input):
    """The results folder (parent of inputs/) a job reads (`hipdyn archive --results`)."""
    return os.path.dirname(os.path.dirname(input.inputs))


# ---------------------------------------------------------------------------------------
# the calibration of v0 and xi on Table 2 (workflow/rules/calibration.smk)
# ---------------------------------------------------------------------------------------
#: the readings the calibration fits (hipdyn.calibrate.READINGS); each also runs as
#: READING_load_linear, under a piecewise-linear load through the ISO control points
CALIBRATION_READINGS = list(CALIBRATE_READINGS)
CALIBRATION_CODE = code_of("hipdyn.calibrate")
CLAIMS_AT_FIT_CODE = code_of("hipdyn.claims_at_fit")
CLAIMS_AT_FIT_NC = "results/calibration/claims_at_fit.nc"


# ---------------------------------------------------------------------------------------
# parameter studies (workflow/rules/studies.smk)
# ---------------------------------------------------------------------------------------
STUDY_CHUNK_JSON = "results/studies/{study}/chunks/{chunk}.json"
STUDY_NC = "results/studies/{study}.nc"
STUDY_PNG = "results/figures/study_{study}.png"
STUDY_PDF = "results/figures/study_{study}.pdf"
STUDY_NOTEBOOK = "results/notebooks/study_{study}.ipynb"


def study_notebook_source(wildcards):
    """notebooks/study_<study>.ipynb, or the generic notebooks/study.ipynb for a study
    without a notebook of its own (hipdyn.figures.studies.study_overview)."""
    own = f"notebooks/study_{wildcards.study}.ipynb"
    return workflow_source(own if (HIPDYN_ROOT / own).is_file() else "notebooks/study.ipynb")


# a chunk job runs hipdyn.io.chunks (simulation, case dataset, summaries) and the config loader
STUDY_CHUNK_CODE = code_of("hipdyn.config", "hipdyn.runs.study")


def study_config(study):
    """The configuration whose cases are the points of ``study`` (built once, with the config check)."""
    return HIPDYN_CONFIG.study_config(study)


def study_chunk_sha256(wildcards):
    """The params trigger of one chunk: its items' configurations (hipdyn.io.chunks)."""
    names = HIPDYN_CONFIG.studies[wildcards.study].chunk_names()
    return chunk_fingerprint(HIPDYN_CONFIG, wildcards.study, names.index(wildcards.chunk))


def study_chunk_files(wildcards):
    return expand(STUDY_CHUNK_JSON, study=wildcards.study, chunk=HIPDYN_CONFIG.studies[wildcards.study].chunk_names())


def input_chunks_dir(wildcards, input):
    """The folder of the chunk files a gather job reads (`hipdyn study --chunks`, `hipdyn
    wear-study --chunks`)."""
    return os.path.dirname(input.chunks[0])


def study_folder(wildcards, output):
    """results/studies/STUDY (the chunk file's grandparent): summaries/ and point datasets."""
    return os.path.dirname(os.path.dirname(output[0]))


def new_target(name, where, what):
    """``name`` for a generated target rule, after checking that no rule defined so far has
    it (``where``: the configuration key that makes it; ``what``: what to rename)."""
    if name in {r.name for r in workflow.rules}:
        raise WorkflowError(
            f"config error in {CONFIG_PATH}: {where}: its target {name} would be a rule the workflow already has; "
            f"rename {what}"
        )
    return name


def figure_target(png):
    """The name of a figure's own target: its PNG's file name without suffix (as fig10 for
    results/figures/fig10.png)."""
    return Path(png).stem


# ---------------------------------------------------------------------------------------
# beyond the article: the spatial model, the wear runs and the wear study
# (workflow/rules/wear.smk, spatial_cases.smk, wear_study.smk; docs/spatial.md)
# ---------------------------------------------------------------------------------------
# The figures are papermill notebooks, like the article's: notebooks/wear.ipynb (a wear run's
# map and volumes), notebooks/spatial.ipynb (a spatial trajectory's path and moment, of a wear
# run or of a spatial case), notebooks/wear_study.ipynb; the executed notebook is the job's log.
# They import the config loader and hipdyn.figures.wear (which checks each dataset).
WEAR_FIGURE_CODE = code_of("hipdyn.config", "hipdyn.figures.wear")
WEAR_NOTEBOOK_SOURCE = workflow_source("notebooks/wear.ipynb")
SPATIAL_NOTEBOOK_SOURCE = workflow_source("notebooks/spatial.ipynb")
WEAR_STUDY_NOTEBOOK_SOURCE = workflow_source("notebooks/wear_study.ipynb")

# The wear runs: the config's `wear` section, case -> bearing couple, head diameter, cycles
# (and a wear factor for a couple without one of checked source, an engine, a gait CSV, cup
# angles); `hipdyn wear` writes both datasets of a run.
WEAR_RUNS = HIPDYN_CONFIG.wear_runs
WEAR_NC = "results/wear/{wcase}.nc"
SPATIAL_NC = "results/spatial/{wcase}.nc"
WEAR_PNG = "results/figures/wear_{wcase}.png"
WEAR_PDF = "results/figures/wear_{wcase}.pdf"
WEAR_NOTEBOOK = "results/notebooks/wear_{wcase}.ipynb"
SPATIAL_PNG = "results/figures/spatial_{wcase}.png"
SPATIAL_PDF = "results/figures/spatial_{wcase}.pdf"
SPATIAL_NOTEBOOK = "results/notebooks/spatial_{wcase}.ipynb"
WEAR_CODE = code_of(
    "hipdyn.config",
    "hipdyn.runs.spatial",
    "hipdyn.analysis.wear",
    "hipdyn.engines.spatial",
    "hipdyn.model.materials",
    "hipdyn.io.netcdf",
    "hipdyn.io.spatial_dataset",
)


def wear_run(wildcards):
    """The configuration's wear run of the job (its entry in the `wear` section)."""
    return WEAR_RUNS[wildcards.wcase]


def wear_run_gait_files(wildcards):
    """The gait CSV file a wear run reads, as an input (none for the ISO 14242-1 motion)."""
    path = HIPDYN_CONFIG.gait_path(wildcards.wcase)
    return [str(path)] if path else []


def wear_run_couple(wildcards):
    return wear_run(wildcards)["couple"]


def wear_run_head(wildcards):
    return wear_run(wildcards)["head_diameter_mm"]


def wear_run_cycles(wildcards):
    return wear_run(wildcards)["cycles"]


def wear_run_factor_option(wildcards):
    """`--wear-factor K` when the run gives its wear factor, else nothing (the couple's)."""
    run = wear_run(wildcards)
    return f"--wear-factor {run['wear_factor_mm3_per_Nm']!r}" if "wear_factor_mm3_per_Nm" in run else ""


def wear_run_engine_option(wildcards):
    run = wear_run(wildcards)
    return f"--engine {run['engine']}" if "engine" in run else ""


def wear_run_gait_option(wildcards):
    path = HIPDYN_CONFIG.gait_path(wildcards.wcase)
    return f"--gait-csv {shlex.quote(str(path))}" if path else ""


def wear_run_cup_options(wildcards):
    """`--cup-inclination-deg A --cup-anteversion-deg B` for the cup angles the run gives."""
    run = wear_run(wildcards)
    return " ".join(
        f"--{key.replace('_', '-')} {run[key]!r}"
        for key in ("cup_inclination_deg", "cup_anteversion_deg")
        if key in run
    )


# Cases run as they are configured in the spatial model under the full ISO 14242-1 motion
# (hipdyn spatial-case): the planar case of the report's spatial-vs-planar comparison, the
# first case of Fig. 8 (fig08a in the article's configuration; part of `all` through the
# report), and every case with `model: spatial` (target `spatial`, with its figure).
SPATIAL_CASE_NC = "results/spatial_cases/{scase}.nc"
SPATIAL_CASE_PNG = "results/figures/spatial_case_{scase}.png"
SPATIAL_CASE_PDF = "results/figures/spatial_case_{scase}.pdf"
SPATIAL_CASE_NOTEBOOK = "results/notebooks/spatial_case_{scase}.ipynb"
SPATIAL_CASE_CODE = code_of("hipdyn.config", "hipdyn.runs.spatial", "hipdyn.io.netcdf", "hipdyn.io.spatial_dataset")
SPATIAL_CASES = list(dict.fromkeys(figure_cases("fig08")[:1] + HIPDYN_CONFIG.spatial_case_names))


def spatial_case_sha256(wildcards):
    """SHA-256 of a spatial case's merged configuration: the params trigger of its run."""
    return sha256(HIPDYN_CONFIG.case_yaml(wildcards.scase))


# The wear study (config `wear_study`): bearing couple x head diameter x radial clearance, its
# points run in chunk jobs (`chunk_size` points each), gathered into one dataset.
WEAR_STUDY = HIPDYN_CONFIG.wear_study
WEAR_STUDY_CHUNK_JSON = "results/wear_study/chunks/{wchunk}.json"
WEAR_STUDY_NC = "results/wear_study.nc"
WEAR_STUDY_PNG = "results/figures/wear_study.png"
WEAR_STUDY_PDF = "results/figures/wear_study.pdf"
WEAR_STUDY_NOTEBOOK = "results/notebooks/wear_study.ipynb"
WEAR_STUDY_CHUNK_CODE = code_of("hipdyn.config", "hipdyn.runs.spatial", "hipdyn.io.wear_study_dataset")
WEAR_STUDY_GATHER_CODE = code_of("hipdyn.config", "hipdyn.runs.gather", "hipdyn.io.netcdf")
WEAR_STUDY_CHUNKS = WEAR_STUDY.chunk_names() if WEAR_STUDY else []


def wear_study_chunk_sha256(wildcards):
    """The params trigger of one chunk of the wear study: its points' settings."""
    return wear_study_chunk_fingerprint(HIPDYN_CONFIG, wildcards.wchunk)


def wear_study_chunk_files(wildcards):
    return expand(WEAR_STUDY_CHUNK_JSON, wchunk=WEAR_STUDY_CHUNKS)


# The like-for-like wear comparisons (config `simulators`; workflow/rules/wear_compare.smk):
# each published hip-simulator test run under its own inputs (`hipdyn wear-compare SIMULATOR`,
# one runs file each), then one comparison table (`hipdyn wear-compare-table`).
SIMULATORS = list(HIPDYN_CONFIG.simulators)
WEAR_COMPARE_RUNS = "results/wear_compare/{sim}/runs.csv"
WEAR_COMPARE_TABLE = "results/wear_compare/table.csv"
# the runs of a simulator run hipdyn.runs.wear_compare (the spatial model, the wear laws and
# the contact models of analysis/) and are written with the CSV writer of hipdyn.io.tables; the
# table job reads them back with hipdyn.io.wear_compare (which the runs module imports)
WEAR_COMPARE_CODE = code_of("hipdyn.config", "hipdyn.runs.wear_compare", "hipdyn.io.tables")


def simulator_entry(wildcards):
    """The configuration's entry of the job's simulator (section `simulators`), as written."""
    return (HIPDYN_CONFIG.data.get("simulators") or {})[wildcards.sim]


def simulator_sha256(wildcards):
    """SHA-256 of one simulator's entry and of its base case's merged configuration: the params
    trigger of its runs (an edit of one simulator reruns its runs alone; an edit of a case, the
    runs of the simulators based on it)."""
    entry = simulator_entry(wildcards)
    return sha256(json.dumps(entry, sort_keys=True, default=str) + HIPDYN_CONFIG.case_yaml(entry["base"]))


def input_runs_dir(wildcards, input):
    """The folder of the simulators' runs files a table job reads (`hipdyn wear-compare-table
    --runs`): the grandparent of SIMULATOR/runs.csv."""
    return os.path.dirname(os.path.dirname(input.runs[0])) if input.runs else os.path.dirname(WEAR_COMPARE_TABLE)


def simulator_gait_files(wildcards):
    """The gait CSV file a simulator's load reads (`load.gait_csv`, relative to the
    configuration file's folder), as an input (none for a waveform given in the entry)."""
    return simulator_gait_paths(wildcards.sim)


def simulator_gait_paths(name):
    """The gait CSV file of simulator ``name`` (:func:`simulator_gait_files`), as a list."""
    g = (HIPDYN_CONFIG.data.get("simulators") or {})[name]["load"].get("gait_csv")
    if g is None:
        return []
    return [str(Path(g) if HIPDYN_CONFIG.root is None else HIPDYN_CONFIG.root / g)]


# Cups that wear (config `worn_cup`; workflow/rules/worn_cup.smk): the steady cycle of a wear
# run or a simulator worn into the cup with the surface updated (`hipdyn worn-cup NAME`, one
# dataset each), and its figure (notebooks/worn_cup.ipynb).
WORN_CUPS = list(HIPDYN_CONFIG.worn_cups)
# the entries with in_report: true, which the report shows and `all` builds
REPORT_WORN_CUPS = [name for name, wc in HIPDYN_CONFIG.worn_cups.items() if wc.in_report]
WORN_CUP_NC = "results/worn_cup/{wcup}.nc"
WORN_CUP_PNG = "results/figures/worn_cup_{wcup}.png"
WORN_CUP_PDF = "results/figures/worn_cup_{wcup}.pdf"
WORN_CUP_NOTEBOOK = "results/notebooks/worn_cup_{wcup}.ipynb"
WORN_CUP_NOTEBOOK_SOURCE = workflow_source("notebooks/worn_cup.ipynb")
# the job runs hipdyn.runs.worn_cup (the source's spatial run, the elastic foundation and the
# wearing cup of analysis/, the dataset's layout of io/) and writes with hipdyn.io.netcdf; the
# figure's notebook imports the config loader and hipdyn.figures.worn_cup (which checks the dataset)
WORN_CUP_CODE = code_of("hipdyn.config", "hipdyn.runs.worn_cup", "hipdyn.io.netcdf")
WORN_CUP_FIGURE_CODE = code_of("hipdyn.config", "hipdyn.figures.worn_cup")


def worn_cup_sha256(wildcards):
    """The params trigger of a worn cup's job: the SHA-256 of its entry, its source's entry (a
    wear run or a simulator) and its base case's merged configuration (an edit of one entry
    reruns its job alone; the dataset records the same fingerprint, which its figure checks)."""
    return worn_cup_fingerprint(HIPDYN_CONFIG, wildcards.wcup)


def worn_cup_priority(wildcards):
    """Scheduling priority of a worn cup's job, on the scale of `case_priority` (a 1 s case,
    1000, takes some 20 s): 400 per update of the surface (some 8 s each for the 10 000 samples
    of a walking cycle on the default grid), so that the longest jobs of `all` start first."""
    return 400 * HIPDYN_CONFIG.worn_cup(wildcards.wcup).updates


def worn_cup_gait_files(wildcards):
    """The gait CSV file the worn cup's source reads (a wear run's `gait_csv`, a simulator's
    `load.gait_csv`, relative to the configuration file's folder), as an input; none for the
    ISO 14242-1 motion or a waveform given in the entry."""
    wc = HIPDYN_CONFIG.worn_cup(wildcards.wcup)
    if wc.source == "wear_run":
        path = HIPDYN_CONFIG.gait_path(wc.source_name)
        return [str(path)] if path else []
    return simulator_gait_paths(wc.source_name)


# What the report's section "Beyond the article" reads (workflow/rules/report.smk): the
# spatial cases, each wear run's dataset and two figures, each worn cup's dataset and figure,
# and the wear study when `wear_study.in_report` is true; and what `all` builds beyond it (the
# wear runs' and worn cups' figures as PDF too, and then the wear study's PDF).
REPORT_WEAR_STUDY = [WEAR_STUDY_NC, WEAR_STUDY_PNG] if WEAR_STUDY and WEAR_STUDY.in_report else []
# the like-for-like comparisons' table, when the configuration has simulators
REPORT_WEAR_COMPARE = [WEAR_COMPARE_TABLE] if SIMULATORS else []
REPORT_BEYOND_PARAMETERS = {
    "spatial_case_paths": {name: SPATIAL_CASE_NC.format(scase=name) for name in SPATIAL_CASES},
    "wear_run_paths": {
        name: {
            "wear": WEAR_NC.format(wcase=name),
            "wear_png": WEAR_PNG.format(wcase=name),
            "spatial_png": SPATIAL_PNG.format(wcase=name),
        }
        for name in WEAR_RUNS
    },
    "wear_study_path": REPORT_WEAR_STUDY[0] if REPORT_WEAR_STUDY else "",
    "wear_study_png": REPORT_WEAR_STUDY[1] if REPORT_WEAR_STUDY else "",
    "wear_compare_path": REPORT_WEAR_COMPARE[0] if REPORT_WEAR_COMPARE else "",
    "worn_cup_paths": {
        name: {"worn_cup": WORN_CUP_NC.format(wcup=name), "png": WORN_CUP_PNG.format(wcup=name)}
        for name in REPORT_WORN_CUPS
    },
}
ALL_BEYOND = (
    expand([WEAR_PDF, SPATIAL_PDF], wcase=list(WEAR_RUNS))
    + expand(WORN_CUP_PDF, wcup=REPORT_WORN_CUPS)
    + ([WEAR_STUDY_PDF] if REPORT_WEAR_STUDY else [])
)
