# Figures and tables matching the paper's, and the side-by-side comparison.


def rock_training_summaries(wildcards):
    return expand("results/runs/{run}/macro.json", run=runs_of("training", wildcards.rock))


def rock_training_tables(wildcards):
    return run_outputs(runs_of("training", wildcards.rock))


def first_training_run(wildcards):
    return f"results/runs/{runs_of('training', wildcards.rock)[0]}/macro.json"


rule stress_strain_figure:
    input:
        rock_training_tables,
    output:
        report("results/figures/stress_strain_{rock}.png", caption="../report/stress_strain.rst",
               category="Numerical sandstones", subcategory="{rock}"),
    log:
        "logs/figures/stress_strain_{rock}.log",
    script:
        "../scripts/stress_strain_figure.py"


rule sample_figure:
    input:
        first_training_run,
    output:
        report("results/figures/sample_{rock}.png", caption="../report/sample.rst",
               category="Numerical sandstones", subcategory="{rock}"),
    log:
        "logs/figures/sample_{rock}.log",
    script:
        "../scripts/sample_figure.py"


rule rock_table:
    input:
        rock_training_summaries,
    output:
        table="results/tables/table_{rock}.md",
        csv="results/tables/table_{rock}.csv",
    params:
        rock=rock_config,
    log:
        "logs/tables/table_{rock}.log",
    script:
        "../scripts/rock_table.py"


rule learning_figures:
    input:
        models=expand("results/models/{target}_{protocol}.joblib", target=TARGETS,
                      protocol=PROTOCOLS),
        shap=expand("results/shap/{target}.joblib", target=TARGETS),
        predictions="results/verification/predictions.parquet",
    output:
        predicted=report("results/figures/predicted_vs_actual.png",
                         caption="../report/predicted_vs_actual.rst", category="Learning"),
        shap=report("results/figures/shap.png", caption="../report/shap.rst", category="Learning"),
        verification_as=report("results/figures/verification_axial_stress.png",
                               caption="../report/verification.rst", category="Verification"),
        verification_ttf=report("results/figures/verification_time_to_failure_ms.png",
                                caption="../report/verification.rst", category="Verification"),
    log:
        "logs/figures/learning.log",
    script:
        "../scripts/learning_figures.py"


rule paper_vs_failcast:
    input:
        metrics="results/tables/metrics.csv",
        verification="results/tables/verification.csv",
        summaries=expand("results/runs/{run}/macro.json", run=runs_of("training")),
    output:
        table=report("results/tables/paper_vs_failcast.md",
                     caption="../report/paper_vs_failcast.rst", category="Tables"),
        csv="results/tables/paper_vs_failcast.csv",
    log:
        "logs/tables/paper_vs_failcast.log",
    script:
        "../scripts/paper_vs_failcast.py"
