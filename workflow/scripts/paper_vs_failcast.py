"""Snakemake: the paper's reported numbers beside this study's."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

import pandas as pd

from failcast import tables

tables.write_table(
    tables.paper_vs_failcast(
        pd.read_csv(snakemake.input.metrics),
        pd.read_csv(snakemake.input.verification),
        [json.loads(Path(s).read_text()) for s in snakemake.input.summaries],
        snakemake.config,
    ),
    snakemake.output.table,
    snakemake.output.csv,
    "The paper's numbers beside failcast's",
)
