"""Snakemake: the paper's design beside the generalisation design."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast import tables
from failcast.outputs import log_written, read_json
from failcast.study import DESIGNS

summaries = {design: [] for design in DESIGNS}
for path in snakemake.input.summaries:
    summary = read_json(path)
    summaries[summary["design"]].append(summary)
tables.write_table(
    tables.design_comparison(
        dict(zip(DESIGNS, map(pd.read_csv, snakemake.input.metrics))),
        dict(zip(DESIGNS, map(pd.read_csv, snakemake.input.verification))),
        summaries,
        snakemake.config,
    ),
    snakemake.output.table,
    snakemake.output.csv,
    "The paper's design (one packing per rock) beside the generalisation design (a packing per run)",
)
log_written(snakemake.output)
