# Each rock's micro-parameters calibrated to its laboratory E, UCS and Poisson's ratio.


rule calibrate:
    input:
        unpack(calibration_inputs),
    output:
        report="results/calibration/{rock}.json",
    log:
        "logs/calibrate/{rock}.log",
    benchmark:
        "benchmarks/calibrate/{rock}.tsv"
    params:
        rock=rock_config,  # a changed laboratory target re-calibrates this rock only
        calibration=config["calibration"],
        loading=config["loading"],
        sample=config["sample"],
    script:
        "../scripts/calibrate.py"
