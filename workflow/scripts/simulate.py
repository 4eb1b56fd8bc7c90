"""Snakemake: one compression run of the study."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import simulate_run

simulate_run(snakemake.input.engine, snakemake.input.get("calibration"), snakemake.params.spec, snakemake.params.rock, snakemake.params.sample,
             snakemake.params.loading, snakemake.output.table, ranks=snakemake.resources.tasks,
             launcher=snakemake.resources.mpi)
