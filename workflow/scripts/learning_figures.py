"""Snakemake: predicted vs actual, SHAP, and verification figures (Figs. 10-13)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import figures, learning
from failcast.outputs import read_parquet
from failcast.quantities import DEFAULT_FEATURE_SET, FEATURE_SETS

models = learning.load_models(snakemake.input.models)
paper_set = [m for m in models if m.feature_set == DEFAULT_FEATURE_SET]
figures.predicted_vs_actual_figure(paper_set, snakemake.output.predicted)
explanations = learning.load_explanations(snakemake.input.shap)
for feature_set, path in zip(FEATURE_SETS, snakemake.output.shap):
    figures.shap_figure(
        {t: v for (s, t), v in explanations.items() if s == feature_set}, path
    )
predicted = read_parquet(snakemake.input.predictions)
shown = predicted[
    (predicted.features == DEFAULT_FEATURE_SET) & (predicted.protocol == "random")
]
runs = len(paper_set[0].train_runs)
coverage = paper_set[0].settings.coverage
title = (
    f"{DEFAULT_FEATURE_SET} features; forest of the random-split search refitted on all "
    f"{runs} training runs; band: {coverage:.0%} split-conformal interval (run-grouped folds)"
)
for target, path in (
    ("axial_stress", snakemake.output.verification_as),
    ("time_to_failure_ms", snakemake.output.verification_ttf),
):
    figures.verification_figure(shown, target, path, title)
