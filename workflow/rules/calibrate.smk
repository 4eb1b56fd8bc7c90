# Each rock's micro-parameters calibrated to its laboratory E, UCS and Poisson's ratio.


rule calibrate:
    input:
        unpack(calibration_inputs),
    output:
        report=CALIBRATION_REPORT,
    log:
        "logs/calibrate/{rock}.log",
    benchmark:
        "benchmarks/calibrate/{rock}.tsv"
    priority: longest_first
    params:
        rock=calibrated_rock,
        calibration=calibration_settings(),
        loading=loading_settings(),
        sample=sample_settings(),
        deck=digests.deck_digest(),
    script:
        "../scripts/calibrate.py"
