# Figures and tables matching the paper's, and the side-by-side comparison.


rule stress_strain_figure:
    input:
        tables=rock_training_tables,
    output:
        figure=report(
            "results/{design}/figures/stress_strain_{rock}.png",
            caption="../report/stress_strain.rst",
            category="Numerical sandstones ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/stress_strain_{rock}.log",
    script:
        "../scripts/stress_strain_figure.py"


rule sample_figure:
    input:
        summary=first_training_summary,
    output:
        figure=report(
            "results/{design}/figures/sample_{rock}.png",
            caption="../report/sample.rst",
            category="Numerical sandstones ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/sample_{rock}.log",
    script:
        "../scripts/sample_figure.py"


rule rock_table:
    input:
        summaries=rock_training_summaries,
    output:
        table="results/{design}/tables/table_{rock}.md",
        csv="results/{design}/tables/table_{rock}.csv",
    log:
        "logs/tables/{design}/table_{rock}.log",
    params:
        rock=rock_config,
    script:
        "../scripts/rock_table.py"


rule moving_window_figure:
    input:
        table=moving_window_table,
    output:
        figure=report(
            "results/{design}/figures/moving_window.png",
            caption="../report/moving_window.rst",
            category="Learning",
        ),
    log:
        "logs/figures/{design}/moving_window.log",
    script:
        "../scripts/moving_window_figure.py"


rule learning_figures:
    input:
        models=all_models,
        shap=all_explanations,
        predictions=rules.verify.output.predictions,
    output:
        predicted=report(
            "results/{design}/figures/predicted_vs_actual.png",
            caption="../report/predicted_vs_actual.rst",
            category="Learning ({design} design)",
        ),
        shap=report(
            expand("results/{{design}}/figures/shap_{features}.png", features=FEATURE_SETS),
            caption="../report/shap.rst",
            category="Learning ({design} design)",
        ),
        verification_as=report(
            "results/{design}/figures/verification_axial_stress.png",
            caption="../report/verification.rst",
            category="Verification ({design} design)",
        ),
        verification_ttf=report(
            "results/{design}/figures/verification_time_to_failure_ms.png",
            caption="../report/verification.rst",
            category="Verification ({design} design)",
        ),
    log:
        "logs/figures/{design}/learning.log",
    script:
        "../scripts/learning_figures.py"


rule paper_vs_failcast:
    input:
        metrics=rules.metrics.output.csv,
        verification=rules.verify.output.csv,
        summaries=training_summaries,
    output:
        table=report(
            "results/{design}/tables/paper_vs_failcast.md",
            caption="../report/paper_vs_failcast.rst",
            category="Tables ({design} design)",
        ),
        csv="results/{design}/tables/paper_vs_failcast.csv",
    log:
        "logs/tables/{design}/paper_vs_failcast.log",
    script:
        "../scripts/paper_vs_failcast.py"


rule design_comparison:
    input:
        unpack(design_comparison_inputs),
    output:
        table=report(
            "results/tables/designs.md",
            caption="../report/designs.rst",
            category="Study designs",
        ),
        csv="results/tables/designs.csv",
    log:
        "logs/tables/designs.log",
    script:
        "../scripts/design_comparison.py"
