# Figures and tables matching the paper's, and the side-by-side comparison.


rule stress_strain_figure:
    input:
        tables=rock_training_tables,
    output:
        figure=report(
            "results/figures/stress_strain_{rock}.png",
            caption="../report/stress_strain.rst",
            category="Numerical sandstones",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/stress_strain_{rock}.log",
    script:
        "../scripts/stress_strain_figure.py"


rule sample_figure:
    input:
        summary=first_training_summary,
    output:
        figure=report(
            "results/figures/sample_{rock}.png",
            caption="../report/sample.rst",
            category="Numerical sandstones",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/sample_{rock}.log",
    script:
        "../scripts/sample_figure.py"


rule rock_table:
    input:
        summaries=rock_training_summaries,
    output:
        table="results/tables/table_{rock}.md",
        csv="results/tables/table_{rock}.csv",
    log:
        "logs/tables/table_{rock}.log",
    params:
        rock=rock_config,
    script:
        "../scripts/rock_table.py"


rule moving_window_figure:
    input:
        table=moving_window_table,
    output:
        figure=report(
            "results/figures/moving_window.png",
            caption="../report/moving_window.rst",
            category="Learning",
        ),
    log:
        "logs/figures/moving_window.log",
    script:
        "../scripts/moving_window_figure.py"


rule learning_figures:
    input:
        models=all_models,
        shap=all_explanations,
        predictions=rules.verify.output.predictions,
    output:
        predicted=report(
            "results/figures/predicted_vs_actual.png",
            caption="../report/predicted_vs_actual.rst",
            category="Learning",
        ),
        shap=report(
            expand("results/figures/shap_{features}.png", features=FEATURE_SETS),
            caption="../report/shap.rst",
            category="Learning",
        ),
        verification_as=report(
            "results/figures/verification_axial_stress.png",
            caption="../report/verification.rst",
            category="Verification",
        ),
        verification_ttf=report(
            "results/figures/verification_time_to_failure_ms.png",
            caption="../report/verification.rst",
            category="Verification",
        ),
    log:
        "logs/figures/learning.log",
    script:
        "../scripts/learning_figures.py"


rule paper_vs_failcast:
    input:
        metrics=rules.metrics.output.csv,
        verification=rules.verify.output.csv,
        summaries=training_summaries,
    output:
        table=report(
            "results/tables/paper_vs_failcast.md",
            caption="../report/paper_vs_failcast.rst",
            category="Tables",
        ),
        csv="results/tables/paper_vs_failcast.csv",
    log:
        "logs/tables/paper_vs_failcast.log",
    script:
        "../scripts/paper_vs_failcast.py"
