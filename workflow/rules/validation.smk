# `snakemake --cores 2 esys_validation`: each sample of config section
# `validation` compressed by failcast's LIGGGHTS at the study's settings and by
# ESyS-Particle 2.3.5 (installed with apt-get if missing), side by side;
# `snakemake --cores 2 esys_switches`: the former study's physics turned into
# ESyS-Particle's one switch at a time on the first sample. Not part of the
# study (rule all) and not run in CI.


rule esys_validation_sample:
    input:
        unpack(validation_inputs),
    output:
        table="results/validation/esys/{sample}/table.md",
        csv="results/validation/esys/{sample}/table.csv",
        figure="results/validation/esys/{sample}/figure.png",
        checkpoints="results/validation/esys/{sample}/checkpoints.parquet",
        summary="results/validation/esys/{sample}/summary.json",
    log:
        "logs/validation/esys/{sample}.log",
    benchmark:
        "benchmarks/validation/esys/{sample}.tsv"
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


rule esys_validation:
    input:
        validation_tables,


rule esys_switches:
    input:
        unpack(switches_inputs),
    output:
        table="results/validation/esys/switches.md",
        csv="results/validation/esys/switches.csv",
        figure="results/validation/esys/switches.png",
    log:
        "logs/validation/esys_switches.log",
    benchmark:
        "benchmarks/validation/esys_switches.tsv"
    threads: VALIDATION["ranks"]
    params:
        ranks=VALIDATION["ranks"],
    script:
        "../scripts/esys_switches.py"
