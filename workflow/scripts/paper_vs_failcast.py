"""Snakemake: the paper's reported numbers beside this study's."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast import tables
from failcast.outputs import log_written, read_json

tables.write_table(
    tables.paper_vs_failcast(
        pd.read_csv(snakemake.input.metrics),
        pd.read_csv(snakemake.input.verification),
        [read_json(s) for s in snakemake.input.summaries],
        snakemake.config,
    ),
    snakemake.output.table,
    snakemake.output.csv,
    "The paper's numbers beside failcast's",
    snakemake.output.html,
)
log_written(snakemake.output)
