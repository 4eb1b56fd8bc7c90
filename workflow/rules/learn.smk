# Random Forests per target under the paper's random split and a split grouped
# by run; SHAP; predictions of the verification runs.


rule train:
    input:
        dataset=dataset_of("training"),
    output:
        model="results/models/{target}_{protocol}.joblib",
    log:
        "logs/train/{target}_{protocol}.log",
    benchmark:
        "benchmarks/train/{target}_{protocol}.tsv"
    threads: 2
    params:
        learning=learning_settings(),
    script:
        "../scripts/train.py"


rule shap:
    input:
        model=explained_model,
        dataset=dataset_of("training"),
    output:
        values="results/shap/{target}.joblib",
    log:
        "logs/shap/{target}.log",
    benchmark:
        "benchmarks/shap/{target}.tsv"
    script:
        "../scripts/shap.py"


rule verify:
    input:
        models=all_models,
        dataset=dataset_of("verification"),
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
        models=all_models,
    output:
        table="results/tables/metrics.md",
        csv="results/tables/metrics.csv",
    log:
        "logs/metrics/metrics.log",
    script:
        "../scripts/metrics.py"
