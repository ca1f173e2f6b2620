# Cups that wear (beyond the article, docs/spatial.md, section 14): each entry of the config's
# `worn_cup` section, the steady cycle of a wear run or a hip simulator worn into the cup with
# the surface updated by the elastic-foundation wear map (hipdyn worn-cup NAME), and its figure
# (notebooks/worn_cup.ipynb); paths and param functions in common.smk.  An entry with
# `in_report: true` is part of `rule all`, through the report and ALL_BEYOND:
#   snakemake -j2 worn_cup          results/worn_cup/<name>.nc and results/figures/worn_cup_<name>.png/.pdf
#   snakemake -j2 worn_cup_fig08a   one entry's figure (and its dataset)
# An entry's job reruns when its entry, its source's entry, its base case's configuration, its
# gait CSV or the code it runs changes; editing one entry reruns only its job and figure.


wildcard_constraints:
    wcup="|".join(re.escape(name) for name in WORN_CUPS) or "(?!)",


rule worn_cup_run:
    input:
        code=WORN_CUP_CODE,
        gait=worn_cup_gait_files,
    output:
        worn_cup=WORN_CUP_NC,
    log:
        "results/logs/worn_cup/{wcup}.log",
    priority: worn_cup_priority
    threads: 1
    params:
        worn_cup_sha256=worn_cup_sha256,
    shell:
        'hipdyn worn-cup {wildcards.wcup:q} --config "$HIPDYN_CONFIG" --out {output.worn_cup:q} > {log:q} 2>&1'


# The volume and the deepest point against cycles, updated and linear, and the final recession.
rule worn_cup_figure:
    input:
        notebook=WORN_CUP_NOTEBOOK_SOURCE,
        config=CONFIG_PATH,
        worn_cup=WORN_CUP_NC,
        code=WORN_CUP_FIGURE_CODE,
    output:
        png=report(
            WORN_CUP_PNG,
            caption="../report/worn_cup.rst",
            category="Beyond the article",
            subcategory="Worn cups",
            labels={"entry": "{wcup}", "figure": "volume, deepest point and recession"},
        ),
        pdf=WORN_CUP_PDF,
    log:
        notebook=WORN_CUP_NOTEBOOK,
        stderr="results/logs/worn_cup/figure_{wcup}.log",
    threads: 1
    shell:
        "python -m hipdyn.warm papermill {input.notebook:q} {log.notebook:q} -k hipdyn --engine hipdyn --no-progress-bar "
        "-r config_path {input.config:q} -r name {wildcards.wcup:q} -r worn_cup_path {input.worn_cup:q} "
        "-r png_path {output.png:q} -r pdf_path {output.pdf:q} > {log.stderr:q} 2>&1"


rule worn_cup:
    input:
        expand([WORN_CUP_NC, WORN_CUP_PNG, WORN_CUP_PDF], wcup=WORN_CUPS),
    localrule: True


# One named target per entry's figure, named after the figure's file: `snakemake -j2
# worn_cup_fig08a` builds results/figures/worn_cup_fig08a.png and .pdf (and the dataset).
for _wcup in WORN_CUPS:

    rule:
        name:
            new_target(figure_target(WORN_CUP_PNG.format(wcup=_wcup)), f"worn_cup.{_wcup}", "the entry")
        input:
            expand([WORN_CUP_PNG, WORN_CUP_PDF], wcup=_wcup),
        localrule: True
