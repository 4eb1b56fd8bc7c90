"""Snakemake: one rock's table of geometry, micro- and macro-parameters (Tables 1-4)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from failcast import tables

rock = snakemake.params.rock
summaries = [json.loads(Path(s).read_text()) for s in snakemake.input.summaries]
tables.write_table(
    tables.rock_table(rock, summaries), snakemake.output.table, snakemake.output.csv, rock["name"]
)
