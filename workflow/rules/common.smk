# Helpers of the hipdyn workflow: which configuration file is used, output path patterns,
# the source files each stage depends on, and the input/param functions of the rules.
# The library (src/hipdyn) knows nothing of Snakemake; the rules call its `hipdyn` CLI.

import copy
import json
import os
import re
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
# change does.  A case runs the config loader, the engines, the case-dataset writer and what
# they import (the model, the peaks and physics checks of analysis/); the tables, claims,
# archive, figures, report and CLI code are not among them, so editing those never
# re-simulates a case.
SIMULATION_CODE = code_of("hipdyn.config", "hipdyn.engines.driver", "hipdyn.io.case_dataset", "hipdyn.io.netcdf")
INPUTS_CODE = code_of("hipdyn.config", "hipdyn.io.inputs")
TABLES_CODE = code_of("hipdyn.config", "hipdyn.io.tables")
STUDY_GATHER_CODE = code_of("hipdyn.config", "hipdyn.io.study_dataset", "hipdyn.io.chunks", "hipdyn.io.netcdf")
# the figure notebooks (figNN, study_<name>) import figures/ and the config loader
FIGURE_CODE = code_of("hipdyn.config", "hipdyn.figures.article", "hipdyn.figures.studies")
# notebooks/report.ipynb imports the figure code, the report's HTML pieces and the tables
REPORT_CODE = code_of(
    "hipdyn.config",
    "hipdyn.figures.article",
    "hipdyn.report",
    "hipdyn.analysis.tables",
    "hipdyn.analysis.readings",
    "hipdyn.figures.readings",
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
STUDY_CHUNK_CODE = code_of("hipdyn.config", "hipdyn.io.chunks")


def study_config(study):
    """The configuration whose cases are the points of ``study`` (built once, with the config check)."""
    return HIPDYN_CONFIG.study_config(study)


def study_chunk_sha256(wildcards):
    """The params trigger of one chunk: its items' configurations (hipdyn.io.chunks)."""
    names = HIPDYN_CONFIG.studies[wildcards.study].chunk_names()
    return chunk_fingerprint(HIPDYN_CONFIG, wildcards.study, names.index(wildcards.chunk))


def study_chunk_files(wildcards):
    return expand(STUDY_CHUNK_JSON, study=wildcards.study, chunk=HIPDYN_CONFIG.studies[wildcards.study].chunk_names())


def study_chunks_dir(wildcards, input):
    return os.path.dirname(input.chunks[0])


def study_folder(wildcards, output):
    """results/studies/STUDY (the chunk file's grandparent): summaries/ and point datasets."""
    return os.path.dirname(os.path.dirname(output[0]))
