"""Snakemake: predicted vs actual, SHAP, and verification figures (Figs. 10-13)."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import learning_figures

learning_figures(snakemake.input.models, snakemake.input.shap, snakemake.input.predictions,
                 dict(snakemake.output.items()))
