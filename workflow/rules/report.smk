# The reproduction report: notebooks/report.ipynb executed by papermill (kept as
# results/notebooks/report.ipynb, the job's log), converted by `hipdyn html` to one HTML page
# without code cells that needs no network (figures inlined, no require.js nor MathJax).
# Its section "Beyond the article" reads the spatial run of the first Fig. 8 case, the wear
# runs of the config's `wear` section, the worn cups of its `worn_cup` section with `in_report: true`, the comparison
# table of its `simulators` and, with `wear_study.in_report: true`, the wear study.


rule report:
    input:
        notebook=REPORT_NOTEBOOK_SOURCE,
        config=CONFIG_PATH,
        inputs=INPUTS_NC,
        cases=all_case_files(),
        table1=TABLE1_CSV,
        table2=TABLE2_CSV,
        figures=expand(FIGURE_PNG, fig=FIGURES),
        # beyond the article (wear.smk, spatial_cases.smk, wear_study.smk, worn_cup.smk, wear_compare.smk): fixed by the
        # configuration
        spatial_cases=expand(SPATIAL_CASE_NC, scase=SPATIAL_CASES),
        wear=expand([WEAR_NC, WEAR_PNG, SPATIAL_PNG], wcase=list(WEAR_RUNS)),
        wear_study=REPORT_WEAR_STUDY,
        worn_cup=expand([WORN_CUP_NC, WORN_CUP_PNG], wcup=REPORT_WORN_CUPS),
        wear_compare=REPORT_WEAR_COMPARE,
        code=REPORT_CODE,
    output:
        report(REPORT_HTML, caption="../report/reproduction.rst", category="Report"),
    log:
        notebook=REPORT_NOTEBOOK,
        stderr="results/logs/report.log",
    params:
        paths=report_parameters_yaml(**REPORT_BEYOND_PARAMETERS),
    shell:
        "(python -m hipdyn.warm papermill {input.notebook:q} {log.notebook:q} -k hipdyn --engine hipdyn --no-progress-bar "
        "-r config_path {input.config:q} -r inputs_path {input.inputs:q} "
        "-r table1_csv {input.table1:q} -r table2_csv {input.table2:q} -y {params.paths:q} "
        "&& hipdyn html {log.notebook:q} {output:q}) > {log.stderr:q} 2>&1"
