# Random Forests per feature set, target and protocol (the paper's random split,
# and a split grouped by run); SHAP; the verification runs; the tables that
# compare failure definitions, feature sets and cross-rock transfer.


rule train:
    input:
        dataset=dataset_of("training"),
    output:
        model="results/{design}/models/{features}/{target}_{protocol}.joblib",
    log:
        "logs/train/{design}/{features}/{target}_{protocol}.log",
    benchmark:
        "benchmarks/train/{design}/{features}/{target}_{protocol}.tsv"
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
        values="results/{design}/shap/{features}/{target}.joblib",
    log:
        "logs/shap/{design}/{features}/{target}.log",
    benchmark:
        "benchmarks/shap/{design}/{features}/{target}.tsv"
    threads: 2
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
        summary="results/{design}/tables/verification_summary.md",
        summary_csv="results/{design}/tables/verification_summary.csv",
        intervals="results/{design}/tables/intervals.md",
        intervals_csv="results/{design}/tables/intervals.csv",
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
        cv_table="results/{design}/tables/cross_validation.md",
        cv_csv="results/{design}/tables/cross_validation.csv",
    log:
        "logs/metrics/{design}.log",
    script:
        "../scripts/metrics.py"


rule failure_definitions:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/{design}/tables/failure_definitions.md",
        csv="results/{design}/tables/failure_definitions.csv",
    log:
        "logs/tables/{design}/failure_definitions.log",
    benchmark:
        "benchmarks/tables/{design}/failure_definitions.tsv"
    threads: 2
    params:
        learning=learning_settings(),
    script:
        "../scripts/failure_definitions.py"


rule feature_sets:
    input:
        metrics=rules.metrics.output.csv,
        summary=rules.verify.output.summary_csv,
        shap=all_explanations,
    output:
        table="results/{design}/tables/feature_sets.md",
        csv="results/{design}/tables/feature_sets.csv",
        shap_table="results/{design}/tables/shap.md",
        shap_csv="results/{design}/tables/shap.csv",
    log:
        "logs/tables/{design}/feature_sets.log",
    script:
        "../scripts/feature_sets.py"


rule transfer:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/{design}/tables/transfer.md",
        csv="results/{design}/tables/transfer.csv",
    log:
        "logs/tables/{design}/transfer.log",
    benchmark:
        "benchmarks/tables/{design}/transfer.tsv"
    threads: 2
    params:
        learning=learning_settings(),
    script:
        "../scripts/transfer.py"
