# `snakemake --cores 2 tradeoff`: run time against error of the settings that
# trade speed for accuracy, and how R² moves with the number of runs and
# checkpoints. Not part of the study (rule all).


rule tradeoff_run:
    input:
        unpack(sweep_inputs),
    output:
        table="results/benchmark/runs/{point}/seed{seed}/checkpoints.parquet",
        summary="results/benchmark/runs/{point}/seed{seed}/macro.json",
    log:
        "logs/tradeoff/{point}_seed{seed}.log",
    benchmark:
        "benchmarks/tradeoff/{point}_seed{seed}.tsv"
    params:
        benchmark=sweep_run_settings,
        rock=sweep_rock,
        loading=loading_settings(),
        sample=sample_settings(),
    script:
        "../scripts/tradeoff_run.py"


rule tradeoff:
    input:
        runs=sweep_summaries,
        tables=sweep_tables,
        training=dataset_of("training", design="paper"),
        verification=dataset_of("verification", design="paper"),
    output:
        table="results/benchmark/tradeoff.md",
        csv="results/benchmark/tradeoff.csv",
        pareto="results/benchmark/pareto.png",
        recommended="results/benchmark/recommended.json",
        round_off="results/benchmark/round_off.md",
        round_off_csv="results/benchmark/round_off.csv",
        curve="results/benchmark/learning_curve.md",
        curve_csv="results/benchmark/learning_curve.csv",
    log:
        "logs/tradeoff/summary.log",
    params:
        benchmark=benchmark_settings(),
        loading=loading_settings(),
    script:
        "../scripts/tradeoff.py"
