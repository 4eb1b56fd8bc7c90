"""Snakemake: the Section 3.3 metrics of every model, both protocols side by side."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import metrics_tables

metrics_tables(snakemake.input, snakemake.output.table, snakemake.output.csv)
