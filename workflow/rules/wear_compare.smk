# Like-for-like wear comparisons (beyond the article, docs/spatial.md): each published hip-simulator
# test of the config's `simulators` section run under its own inputs, for each wear law and
# contact model (hipdyn wear-compare SIMULATOR), then one comparison table (hipdyn
# wear-compare-table); paths and param functions in common.smk:
#   snakemake -j2 wear_compare    results/wear_compare/<simulator>/runs.csv, and
#                                 results/wear_compare/table.csv (ours, published, ratio, what differs)
# The table is an input of the report, so `snakemake -j2` (rule all) builds it too.
# A simulator's runs rerun when its entry, its base case's configuration, its gait CSV or the
# code they run changes; editing one simulator reruns only its runs (and the table).


wildcard_constraints:
    sim="|".join(re.escape(name) for name in SIMULATORS) or "(?!)",


rule wear_compare_run:
    input:
        code=WEAR_COMPARE_CODE,
        gait=simulator_gait_files,
    output:
        runs=WEAR_COMPARE_RUNS,
    log:
        "results/logs/wear_compare/{sim}.log",
    threads: 1
    params:
        simulator_sha256=simulator_sha256,
    shell:
        'hipdyn wear-compare {wildcards.sim:q} --config "$HIPDYN_CONFIG" --out {output.runs:q} > {log:q} 2>&1'


rule wear_compare_table:
    input:
        runs=expand(WEAR_COMPARE_RUNS, sim=SIMULATORS),
        code=WEAR_COMPARE_CODE,
    output:
        table=WEAR_COMPARE_TABLE,
    log:
        "results/logs/wear_compare/table.log",
    params:
        runs_dir=input_runs_dir,
    shell:
        'hipdyn wear-compare-table --config "$HIPDYN_CONFIG" --runs {params.runs_dir:q} --out {output.table:q} '
        "> {log:q} 2>&1"


rule wear_compare:
    input:
        WEAR_COMPARE_TABLE,
