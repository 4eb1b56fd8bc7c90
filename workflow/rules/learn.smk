# Random Forests per target under the paper's random split and a split grouped
# by run; SHAP; predictions of the verification runs.


rule train:
    input:
        dataset=dataset_of("training"),
    output:
        model="results/{design}/models/{target}_{protocol}.joblib",
    log:
        "logs/train/{design}/{target}_{protocol}.log",
    benchmark:
        "benchmarks/train/{design}/{target}_{protocol}.tsv"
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
        values="results/{design}/shap/{target}.joblib",
    log:
        "logs/shap/{design}/{target}.log",
    benchmark:
        "benchmarks/shap/{design}/{target}.tsv"
    script:
        "../scripts/shap.py"


rule verify:
    input:
        models=all_models,
        dataset=dataset_of("verification"),
    output:
        predictions="results/{design}/verification/predictions.parquet",
        table="results/{design}/tables/verification.md",
        csv="results/{design}/tables/verification.csv",
    log:
        "logs/verify/{design}.log",
    script:
        "../scripts/verify.py"


rule metrics:
    input:
        models=all_models,
    output:
        table="results/{design}/tables/metrics.md",
        csv="results/{design}/tables/metrics.csv",
    log:
        "logs/metrics/{design}.log",
    script:
        "../scripts/metrics.py"
