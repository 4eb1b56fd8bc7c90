"""Snakemake: the Section 3.3 metrics of every model, both protocols side by side."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables

tables.write_table(
    learning.metrics_table(learning.load_models(snakemake.input.models)),
    snakemake.output.table,
    snakemake.output.csv,
    "Test metrics: paper's random split vs split by run",
)
