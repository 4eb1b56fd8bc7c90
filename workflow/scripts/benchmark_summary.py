"""Snakemake: the trade-off table, Pareto plot, recommended settings and learning curve."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import benchmark_summary

benchmark_summary(snakemake.input.runs, snakemake.input.training, snakemake.input.verification,
                  snakemake.params.benchmark, snakemake.params.loading, dict(snakemake.output.items()))
