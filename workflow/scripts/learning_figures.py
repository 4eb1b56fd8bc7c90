"""Snakemake: predicted vs actual, SHAP, and verification figures (Figs. 10-13)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import figures, learning
from failcast.outputs import read_parquet

figures.predicted_vs_actual_figure(
    learning.load_models(snakemake.input.models), snakemake.output.predicted
)
figures.shap_figure(learning.load_explanations(snakemake.input.shap), snakemake.output.shap)
predicted = read_parquet(snakemake.input.predictions)
figures.verification_figure(predicted, "axial_stress", snakemake.output.verification_as)
figures.verification_figure(predicted, "time_to_failure_ms", snakemake.output.verification_ttf)
