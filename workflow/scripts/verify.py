"""Snakemake: predict the verification runs and score them per run and target."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import verify_models

verify_models(snakemake.input.models, snakemake.input.dataset, snakemake.output.predictions,
              snakemake.output.table, snakemake.output.csv)
