"""Snakemake: the paper's reported numbers beside this study's."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import paper_vs_failcast

paper_vs_failcast(snakemake.input.metrics, snakemake.input.verification, snakemake.input.summaries,
                  snakemake.config, snakemake.output.table, snakemake.output.csv)
