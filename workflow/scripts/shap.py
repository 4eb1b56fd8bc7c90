"""Snakemake: SHAP values of one target's model on the training checkpoints."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import explain_model

explain_model(snakemake.input.model, snakemake.input.dataset, snakemake.output[0])
