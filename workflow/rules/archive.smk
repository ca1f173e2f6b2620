# results/archive/hipdyn-datasets-<version>.zip: every NetCDF file of the run, the config,
# SHA256SUMS and README/metadata for a data repository.  Reuse: hipdyn unpack ARCHIVE.zip.
# The case files are packed lossless unless the config sets archive.significant_digits.


rule archive:
    input:
        config=CONFIG_PATH,
        inputs=INPUTS_NC,
        cases=all_case_files(),
        table2=TABLE2_NC,
    output:
        ARCHIVE_ZIP,
    log:
        "results/logs/archive.log",
    params:
        results=input_results_dir,
    shell:
        "hipdyn archive --config {input.config:q} --results {params.results:q} --out {output:q} > {log:q} 2>&1"
