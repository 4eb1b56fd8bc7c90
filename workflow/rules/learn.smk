# Random Forests per feature set, target and protocol (the paper's random split,
# and a split grouped by run), both protocols at the point of one grid search;
# SHAP; the verification runs; every score beside the baselines without pseudo-AE;
# and, for `snakemake compare`, the tables that compare feature sets, failure
# definitions, cross-rock transfer and kinds of cross validation.


rule search:
    input:
        dataset=dataset_of("training"),
    output:
        search="results/{design}/models/{features}/{target}_search.joblib",
    log:
        "logs/search/{design}/{features}/{target}.log",
    benchmark:
        "benchmarks/search/{design}/{features}/{target}.tsv"
    threads: 2
    params:
        search=search_settings(),
    script:
        "../scripts/search.py"


rule train:
    input:
        dataset=dataset_of("training"),
        search=rules.search.output.search,
    output:
        **protocol_models(),
    log:
        "logs/train/{design}/{features}/{target}.log",
    benchmark:
        "benchmarks/train/{design}/{features}/{target}.tsv"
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
        html=report(
            "results/{design}/tables/verification.html",
            caption="../report/verification_table.rst",
            category="Tables ({design} design)",
        ),
        summary="results/{design}/tables/verification_summary.md",
        summary_csv="results/{design}/tables/verification_summary.csv",
        summary_html=report(
            "results/{design}/tables/verification_summary.html",
            caption="../report/verification_summary.rst",
            category="Tables ({design} design)",
        ),
        intervals="results/{design}/tables/intervals.md",
        intervals_csv="results/{design}/tables/intervals.csv",
        intervals_html=report(
            "results/{design}/tables/intervals.html",
            caption="../report/intervals.rst",
            category="Tables ({design} design)",
        ),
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
        html=report(
            "results/{design}/tables/metrics.html",
            caption="../report/metrics.rst",
            category="Tables ({design} design)",
        ),
    log:
        "logs/metrics/{design}.log",
    script:
        "../scripts/metrics.py"


rule compare_scores:
    input:
        models=compared_models,
        dataset=dataset_of("verification"),
    output:
        table="results/{design}/compare/metrics.md",
        csv="results/{design}/compare/metrics.csv",
        cv_table="results/{design}/compare/cross_validation.md",
        cv_csv="results/{design}/compare/cross_validation.csv",
        summary="results/{design}/compare/verification_summary.md",
        summary_csv="results/{design}/compare/verification_summary.csv",
    log:
        "logs/compare/{design}/scores.log",
    script:
        "../scripts/compare_scores.py"


rule failure_definitions:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/{design}/compare/failure_definitions.md",
        csv="results/{design}/compare/failure_definitions.csv",
    log:
        "logs/compare/{design}/failure_definitions.log",
    benchmark:
        "benchmarks/compare/{design}/failure_definitions.tsv"
    threads: 2
    params:
        learning=learning_settings(),
    script:
        "../scripts/failure_definitions.py"


rule feature_sets:
    input:
        metrics=rules.compare_scores.output.csv,
        summary=rules.compare_scores.output.summary_csv,
        shap=explanations_of(COMPARED_SETS),
    output:
        table="results/{design}/compare/feature_sets.md",
        csv="results/{design}/compare/feature_sets.csv",
        shap_table="results/{design}/compare/shap.md",
        shap_csv="results/{design}/compare/shap.csv",
    log:
        "logs/compare/{design}/feature_sets.log",
    script:
        "../scripts/feature_sets.py"


rule transfer:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        table="results/{design}/compare/transfer.md",
        csv="results/{design}/compare/transfer.csv",
    log:
        "logs/compare/{design}/transfer.log",
    benchmark:
        "benchmarks/compare/{design}/transfer.tsv"
    threads: 2
    params:
        learning=learning_settings(),
    script:
        "../scripts/transfer.py"


rule evaluate:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        predictions="results/{design}/evaluation/predictions.parquet",
        skill="results/{design}/tables/skill.md",
        skill_csv="results/{design}/tables/skill.csv",
        runs="results/{design}/tables/skill_runs.md",
        runs_csv="results/{design}/tables/skill_runs.csv",
        horizons="results/{design}/tables/horizons.md",
        horizons_csv="results/{design}/tables/horizons.csv",
        test_set="results/{design}/tables/test_set.md",
        test_set_csv="results/{design}/tables/test_set.csv",
    log:
        "logs/evaluate/{design}.log",
    benchmark:
        "benchmarks/evaluate/{design}.tsv"
    threads: 2
    params:
        learning=learning_settings(),
        protocols=evaluation_protocols,
        feature_sets=["paper"],
    script:
        "../scripts/evaluate.py"


rule shift:
    input:
        models=models_of("generalise", STUDY_SETS),
        training=dataset_of("training", design="generalise"),
        shifted=dataset_of(study.SHIFT, design="generalise"),
    output:
        predictions="results/generalise/shift/predictions.parquet",
        table="results/generalise/tables/shift.md",
        csv="results/generalise/tables/shift.csv",
        runs="results/generalise/tables/shift_runs.md",
        runs_csv="results/generalise/tables/shift_runs.csv",
        figure=report(
            "results/generalise/figures/shift.png",
            caption="../report/shift.rst",
            category="Learning (generalise design)",
        ),
    log:
        "logs/shift/shift.log",
    benchmark:
        "benchmarks/shift/shift.tsv"
    threads: 2
    params:
        learning=learning_settings(),
        feature_sets=["paper"],
    script:
        "../scripts/shift.py"


rule compare_evaluate:
    input:
        models=all_models,
        training=dataset_of("training"),
        verification=dataset_of("verification"),
    output:
        predictions="results/{design}/compare/evaluation.parquet",
        skill="results/{design}/compare/skill.md",
        skill_csv="results/{design}/compare/skill.csv",
        runs="results/{design}/compare/skill_runs.md",
        runs_csv="results/{design}/compare/skill_runs.csv",
        horizons="results/{design}/compare/horizons.md",
        horizons_csv="results/{design}/compare/horizons.csv",
        test_set="results/{design}/compare/test_set.md",
        test_set_csv="results/{design}/compare/test_set.csv",
    log:
        "logs/compare/{design}/evaluate.log",
    benchmark:
        "benchmarks/compare/{design}/evaluate.tsv"
    threads: 2
    params:
        learning=learning_settings(),
        protocols=evaluation_protocols,
        feature_sets=COMPARED_SETS,
    script:
        "../scripts/evaluate.py"
