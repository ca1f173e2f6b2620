# The unstated Stribeck v0 and xi fitted to Table 2's P_dyn/P_qs, per reading of the article's
# printed equations (hipdyn.calibrate, docs/calibration.md), and the twelve claims at each
# reading's fit and along its valley (hipdyn.claims_at_fit).  Not part of `rule all`:
#   snakemake -j2 calibration      every reading (about 1-7 min each on 2 cores) and the claims
# The report shows the claims at the fits when results/calibration/claims_at_fit.nc exists.


wildcard_constraints:
    reading="(?:" + "|".join(re.escape(name) for name in CALIBRATION_READINGS) + ")(?:_load_linear)?",


rule calibration_reading:
    input:
        config=CONFIG_PATH,
        code=CALIBRATION_CODE,
    output:
        "results/calibration/{reading}.nc",
    log:
        "results/logs/calibration/{reading}.log",
    threads: 2
    shell:
        "python -m hipdyn.calibrate {wildcards.reading:q} --config {input.config:q} --out {output:q} "
        "--workers {threads} > {log:q} 2>&1"


rule claims_at_fit:
    input:
        config=CONFIG_PATH,
        calibrations=expand("results/calibration/{reading}.nc", reading=CALIBRATION_READINGS),
        code=CLAIMS_AT_FIT_CODE,
    output:
        CLAIMS_AT_FIT_NC,
    log:
        "results/logs/calibration/claims_at_fit.log",
    threads: 2
    shell:
        "python -m hipdyn.claims_at_fit {input.calibrations:q} --config {input.config:q} --out {output:q} "
        "--workers {threads} > {log:q} 2>&1"


rule calibration:
    input:
        CLAIMS_AT_FIT_NC,
        "results/calibration/default_load_linear.nc",
    localrule: True
