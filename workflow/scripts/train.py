"""Snakemake: grid-search and score one target's Random Forest under one protocol."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import train_model

train_model(snakemake.input[0], snakemake.wildcards.target, snakemake.wildcards.protocol,
            snakemake.params.learning, snakemake.threads, snakemake.output[0])
