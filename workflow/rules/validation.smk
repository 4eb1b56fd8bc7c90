# `snakemake --cores 2 esys_validation`: one sample compressed by failcast's
# LIGGGHTS and by ESyS-Particle 2.3.5 (installed with apt-get if missing), side
# by side. Not part of the study (rule all) and not run in CI.


rule esys_validation:
    input:
        unpack(validation_inputs),
    output:
        table="results/validation/esys/table.md",
        csv="results/validation/esys/table.csv",
        figure="results/validation/esys/figure.png",
        checkpoints="results/validation/esys/checkpoints.parquet",
        summary="results/validation/esys/summary.json",
    log:
        "logs/validation/esys.log",
    benchmark:
        "benchmarks/validation/esys.tsv"
    # ESyS's master rank and its workers (the master mostly waits)
    threads: VALIDATION["ranks"] + 1
    params:
        rock_id=VALIDATION["rock"],
        rock=simulated_rock(VALIDATION["rock"]),
        validation=validation_settings(),
        sample=sample_settings(),
        loading=loading_settings(),
    script:
        "../scripts/esys_validation.py"
