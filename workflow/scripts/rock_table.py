"""Snakemake: one rock's table of geometry, micro- and macro-parameters (Tables 1-4)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import tables
from failcast.outputs import log_written, read_json

rock = snakemake.params.rock
summaries = [read_json(s) for s in snakemake.input.summaries]
tables.write_table(
    tables.rock_table(rock, summaries),
    snakemake.output.table,
    snakemake.output.csv,
    rock["name"],
    snakemake.output.html,
)
log_written(snakemake.output)
