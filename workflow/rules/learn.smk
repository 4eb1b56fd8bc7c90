# Random Forests per feature set, target and protocol (the paper's random split,
# and a split grouped by run); SHAP; the verification runs; the tables that
# compare failure definitions, feature sets and cross-rock transfer.


rule train:
    input:
        dataset=dataset_of("training"),
    output:
        model="results/models/{features}/{target}_{protocol}.joblib",
    log:
        "logs/train/{features}/{target}_{protocol}.log",
    benchmark:
        "benchmarks/train/{features}/{target}_{protocol}.tsv"
    threads: 2
    params:
        learning=config["learning"],
    script:
        "../scripts/train.py"


rule shap:
    input:
        model=explained_model,
        dataset=dataset_of("training"),
    output:
        values="results/shap/{features}/{target}.joblib",
    log:
        "logs/shap/{features}/{target}.log",
    benchmark:
        "benchmarks/shap/{features}/{target}.tsv"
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
        summary="results/tables/verification_summary.md",
        summary_csv="results/tables/verification_summary.csv",
        intervals="results/tables/intervals.md",
        intervals_csv="results/tables/intervals.csv",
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
        cv_table="results/tables/cross_validation.md",
        cv_csv="results/tables/cross_validation.csv",
    log:
        "logs/metrics/metrics.log",
    script:
        "../scripts/metrics.py"


rule failure_definitions:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/tables/failure_definitions.md",
        csv="results/tables/failure_definitions.csv",
    log:
        "logs/tables/failure_definitions.log",
    benchmark:
        "benchmarks/tables/failure_definitions.tsv"
    threads: 2
    params:
        learning=config["learning"],
    script:
        "../scripts/failure_definitions.py"


rule feature_sets:
    input:
        metrics=rules.metrics.output.csv,
        summary=rules.verify.output.summary_csv,
        shap=all_explanations,
    output:
        table="results/tables/feature_sets.md",
        csv="results/tables/feature_sets.csv",
        shap_table="results/tables/shap.md",
        shap_csv="results/tables/shap.csv",
    log:
        "logs/tables/feature_sets.log",
    script:
        "../scripts/feature_sets.py"


rule transfer:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/tables/transfer.md",
        csv="results/tables/transfer.csv",
    log:
        "logs/tables/transfer.log",
    benchmark:
        "benchmarks/tables/transfer.tsv"
    threads: 2
    params:
        learning=config["learning"],
    script:
        "../scripts/transfer.py"
