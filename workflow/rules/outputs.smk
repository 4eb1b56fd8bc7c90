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
    params:
        rock=rock_config,
    script:
        "../scripts/stress_strain_figure.py"


rule feature_curves_figure:
    input:
        tables=rock_run_tables,
    output:
        figure=report(
            "results/{design}/figures/features_{rock}.png",
            caption="../report/feature_curves.rst",
            category="Numerical sandstones ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/features_{rock}.log",
    params:
        rock=rock_config,
        failure=config["learning"]["failure"],
    script:
        "../scripts/feature_curves_figure.py"


rule sample_figure:
    input:
        final_state=first_training_final_state,
    output:
        figure=report(
            "results/{design}/figures/sample_{rock}.png",
            caption="../report/sample.rst",
            category="Numerical sandstones ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/sample_{rock}.log",
    params:
        name=rock_name,
    script:
        "../scripts/sample_figure.py"


rule rock_table:
    input:
        summaries=rock_training_summaries,
    output:
        table="results/{design}/tables/table_{rock}.md",
        csv="results/{design}/tables/table_{rock}.csv",
        html=report(
            "results/{design}/tables/table_{rock}.html",
            caption="../report/rock_table.rst",
            category="Numerical sandstones ({design} design)",
            subcategory="{rock}",
        ),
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
            category="Learning ({design} design)",
        ),
    log:
        "logs/figures/{design}/moving_window.log",
    script:
        "../scripts/moving_window_figure.py"


rule learning_figures:
    input:
        models=all_models,
        shap=explanations_of(STUDY_SETS),
    output:
        predicted=report(
            "results/{design}/figures/predicted_vs_actual.png",
            caption="../report/predicted_vs_actual.rst",
            category="Learning ({design} design)",
        ),
        shap=report(
            expand("results/{{design}}/figures/shap_{features}.png", features=STUDY_SETS),
            caption="../report/shap.rst",
            category="Learning ({design} design)",
        ),
    log:
        "logs/figures/{design}/learning.log",
    params:
        feature_sets=STUDY_SETS,
        rock_names=rock_names(),
    script:
        "../scripts/learning_figures.py"


rule verification_figures:
    input:
        predictions=rules.verify.output.predictions,
    output:
        axial_stress=report(
            "results/{design}/figures/verification_axial_stress_{rock}.png",
            caption="../report/verification.rst",
            category="Verification ({design} design)",
            subcategory="{rock}",
        ),
        time_to_failure_ms=report(
            "results/{design}/figures/verification_time_to_failure_ms_{rock}.png",
            caption="../report/verification.rst",
            category="Verification ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/verification_{rock}.log",
    params:
        rock=rock_config,
        training_runs=training_run_count,
        coverage=config["learning"]["coverage"],
    script:
        "../scripts/verification_figures.py"


rule paper_vs_failcast:
    input:
        metrics=rules.metrics.output.csv,
        verification=rules.verify.output.csv,
        summaries=training_summaries,
    output:
        table="results/{design}/tables/paper_vs_failcast.md",
        csv="results/{design}/tables/paper_vs_failcast.csv",
        html=report(
            "results/{design}/tables/paper_vs_failcast.html",
            caption="../report/paper_vs_failcast.rst",
            category="Tables ({design} design)",
        ),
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


rule environment:
    input:
        engine=rules.engine.output.record,
    output:
        record="results/{design}/environment.json",
    log:
        "logs/environment/{design}.log",
    script:
        "../scripts/environment.py"


# what a user reads first: `rule all` makes it
rule summary:
    input:
        unpack(summary_inputs),
    output:
        summary="results/SUMMARY.md",
    log:
        "logs/summary.log",
    params:
        rocks=summarised_rocks(),
    script:
        "../scripts/summary.py"
