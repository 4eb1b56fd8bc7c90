# `snakemake --cores 2 tradeoff`: run time against error of the settings that
# trade speed for accuracy, and how R² moves with the number of runs and
# checkpoints. Not part of the study (rule all).


rule tradeoff_run:
    input:
        unpack(sweep_inputs),
    output:
        table="results/tradeoff/runs/{point}/seed{seed}/checkpoints.parquet",
        summary="results/tradeoff/runs/{point}/seed{seed}/macro.json",
    log:
        "logs/tradeoff/{point}_seed{seed}.log",
    benchmark:
        "benchmarks/tradeoff/{point}_seed{seed}.tsv"
    params:
        sweep=sweep_run_settings,
        rock=sweep_rock,
        loading=loading_settings(),
        sample=sample_settings(),
        deck=digests.deck_digest(),
        packer=digests.packer_digest(),  # it packs its own samples
    script:
        "../scripts/tradeoff_run.py"


rule tradeoff:
    input:
        runs=sweep_summaries,
        tables=sweep_tables,
        training=dataset_of("training", design="paper"),
        verification=dataset_of("verification", design="paper"),
    output:
        table="results/tradeoff/tradeoff.md",
        csv="results/tradeoff/tradeoff.csv",
        pareto="results/tradeoff/pareto.png",
        recommended="results/tradeoff/recommended.json",
        round_off="results/tradeoff/round_off.md",
        round_off_csv="results/tradeoff/round_off.csv",
        curve="results/tradeoff/learning_curve.md",
        curve_csv="results/tradeoff/learning_curve.csv",
    log:
        "logs/tradeoff/summary.log",
    params:
        sweep=tradeoff_settings(),
        loading=loading_settings(),
    script:
        "../scripts/tradeoff.py"
