# Each rock's micro-parameters calibrated to its laboratory E, UCS and Poisson's ratio.


rule calibrate:
    input:
        engine="results/engine/liggghts.json",
    output:
        "results/calibration/{rock}.json",
    params:
        rock=rock_config,  # a changed laboratory target re-calibrates this rock only
        calibration=config["calibration"],
        loading=config["loading"],
        sample=config["sample"],
    log:
        "logs/calibrate/{rock}.log",
    benchmark:
        "benchmarks/calibrate/{rock}.tsv"
    script:
        "../scripts/calibrate.py"
