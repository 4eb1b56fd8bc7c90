# `snakemake --cores 2 benchmark`: run time against error of the settings that
# trade speed for accuracy, and how R² moves with the number of runs and
# checkpoints. Not part of the study (rule all).

BENCHMARK = config["benchmark"]
BENCHMARK_POINTS = ["reference", "study"] + [
    f"{knob}__{value}" for knob, values in BENCHMARK["knobs"].items() for value in values
]
# every point on each packing seed, against that seed's reference
BENCHMARK_RUNS = expand(
    "results/benchmark/runs/{point}/seed{seed}/macro.json",
    point=BENCHMARK_POINTS,
    seed=BENCHMARK["seeds"],
)


rule benchmark_run:
    input:
        unpack(benchmark_inputs),
    output:
        table="results/benchmark/runs/{point}/seed{seed}/checkpoints.parquet",
        summary="results/benchmark/runs/{point}/seed{seed}/macro.json",
    wildcard_constraints:
        point="|".join(BENCHMARK_POINTS),
        seed=r"\d+",
    params:
        benchmark=BENCHMARK,
        rock=benchmark_rock,
        loading=config["loading"],
        sample=config["sample"],
    log:
        "logs/benchmark/{point}_seed{seed}.log",
    benchmark:
        "benchmarks/benchmark/{point}_seed{seed}.tsv"
    script:
        "../scripts/benchmark_run.py"


rule benchmark:
    input:
        runs=BENCHMARK_RUNS,
        training="results/dataset/training.parquet",
        verification="results/dataset/verification.parquet",
    output:
        table="results/benchmark/tradeoff.md",
        csv="results/benchmark/tradeoff.csv",
        pareto="results/benchmark/pareto.png",
        recommended="results/benchmark/recommended.json",
        curve="results/benchmark/learning_curve.md",
        curve_csv="results/benchmark/learning_curve.csv",
    params:
        benchmark=BENCHMARK,
        loading=config["loading"],
    log:
        "logs/benchmark/summary.log",
    script:
        "../scripts/benchmark_summary.py"
