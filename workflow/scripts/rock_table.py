"""Snakemake: one rock's table of geometry, micro- and macro-parameters (Tables 1-4)."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import rock_table

rock_table(snakemake.input, snakemake.params.rock, snakemake.output.table, snakemake.output.csv)
