"""Snakemake: predicted vs actual, and SHAP figures (Figs. 10, 11)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import figures, learning
from failcast.outputs import log_written
from failcast.quantities import DEFAULT_FEATURE_SET

models = learning.load_models(snakemake.input.models)
paper_set = [m for m in models if m.feature_set == DEFAULT_FEATURE_SET]
figures.predicted_vs_actual_figure(
    paper_set, snakemake.output.predicted, rock_names=snakemake.params.rock_names
)
explanations = learning.load_explanations(snakemake.input.shap)
for feature_set, path in zip(snakemake.params.feature_sets, snakemake.output.shap):
    figures.shap_figure({t: v for (s, t), v in explanations.items() if s == feature_set}, path)
log_written(snakemake.output)
