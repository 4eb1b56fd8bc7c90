"""Snakemake: predicted vs actual, SHAP, and verification figures (Figs. 10-13)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast import figures, learning

figures.predicted_vs_actual_figure(
    learning.load_models(snakemake.input.models), snakemake.output.predicted
)
figures.shap_figure(learning.load_explanations(snakemake.input.shap), snakemake.output.shap)
predicted = pd.read_parquet(snakemake.input.predictions)
figures.verification_figure(predicted, "axial_stress", snakemake.output.verification_as)
figures.verification_figure(predicted, "time_to_failure_ms", snakemake.output.verification_ttf)
