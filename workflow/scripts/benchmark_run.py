"""Snakemake: one point of the run-time-versus-error sweep (or the reference) on one packing."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import benchmark_point

benchmark_point(snakemake.input.engine, snakemake.input.get("calibration"),
                snakemake.wildcards.point, int(snakemake.wildcards.seed),
                snakemake.params.benchmark, snakemake.params.rock, snakemake.params.sample,
                snakemake.params.loading, snakemake.output.table)
