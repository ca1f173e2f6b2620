# hipdyn: reproduction of Askari et al., Tribology International 69 (2014),
# doi 10.1016/j.triboint.2013.09.006.
#
#   snakemake -j2                 everything: inputs, cases, tables, figures, the wear runs, report
#   snakemake -j2 fig10           one figure (and only the cases it needs)
#   snakemake -j2 archive         results/archive/hipdyn-datasets-<version>.zip
#   hipdyn unpack ARCHIVE.zip     reuse archived datasets instead of simulating
#
# --configfile FILE replaces config/config.yaml (the schema hipdyn/config/config.schema.yaml describes every key).

from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("8.0")

# The folder of this Snakefile (the checkout): the notebooks are found here also when the
# workflow is used as a module of another workflow, whose basedir is elsewhere.
HIPDYN_ROOT = Path(workflow.current_basedir)


# The configuration file (config/config.yaml, or the one --configfile names) is read and
# checked in common.smk by hipdyn.config.load_config, the check of every `hipdyn` command:
# a wrong key, type, range, name or resource estimate stops the run there, before any job,
# with the same one line as `hipdyn run` (no `configfile:` directive: see common.smk).
include: "workflow/rules/common.smk"
include: "workflow/rules/warm.smk"


# jsonschema (Snakemake's validator) on the same schema file, the package's own
# (hipdyn/config/config.schema.yaml): the library's reading of the schema and the reference
# implementation must agree on the file just accepted
try:
    validate(config, str(SCHEMA_PATH), set_default=False)
except WorkflowError as exc:
    stop(schema_error(exc))


wildcard_constraints:
    case="|".join(re.escape(name) for name in HIPDYN_CONFIG.case_names),
    fig="|".join(FIGURES),


report: "workflow/report/workflow.rst"


include: "workflow/rules/inputs.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
# beyond the article: the spatial cases and the wear study before the wear runs, whose
# generated targets (wear_<case>, spatial_<case>) are checked against the rules defined so far
include: "workflow/rules/spatial_cases.smk"
include: "workflow/rules/wear_study.smk"
include: "workflow/rules/wear.smk"
include: "workflow/rules/wear_compare.smk"
include: "workflow/rules/worn_cup.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/archive.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/calibration.smk"


# (the per-figure and per-study target rules are local too: `localrule: True` where they
# are generated)
localrules:
    all,
    table1,


rule all:
    default_target: True
    input:
        TABLE1_CSV,
        TABLE2_CSV,
        TABLE2_NC,
        expand([FIGURE_PNG, FIGURE_PDF], fig=FIGURES),
        REPORT_HTML,
        ALL_BEYOND,
