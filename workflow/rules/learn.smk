# Random Forests per target under the paper's random split and a split grouped
# by run; SHAP; predictions of the verification runs.


rule train:
    input:
        "results/dataset/training.parquet",
    output:
        "results/models/{target}_{protocol}.joblib",
    params:
        learning=config["learning"],
    log:
        "logs/train/{target}_{protocol}.log",
    benchmark:
        "benchmarks/train/{target}_{protocol}.tsv"
    threads: 2
    script:
        "../scripts/train.py"


rule shap:
    input:
        model="results/models/{target}_random.joblib",
        dataset="results/dataset/training.parquet",
    output:
        "results/shap/{target}.joblib",
    log:
        "logs/shap/{target}.log",
    benchmark:
        "benchmarks/shap/{target}.tsv"
    script:
        "../scripts/shap.py"


rule verify:
    input:
        models=expand("results/models/{target}_{protocol}.joblib", target=TARGETS,
                      protocol=PROTOCOLS),
        dataset="results/dataset/verification.parquet",
    output:
        predictions="results/verification/predictions.parquet",
        table="results/tables/verification.md",
        csv="results/tables/verification.csv",
    log:
        "logs/verify/verify.log",
    script:
        "../scripts/verify.py"


rule metrics:
    input:
        expand("results/models/{target}_{protocol}.joblib", target=TARGETS, protocol=PROTOCOLS),
    output:
        table="results/tables/metrics.md",
        csv="results/tables/metrics.csv",
    log:
        "logs/metrics/metrics.log",
    script:
        "../scripts/metrics.py"
