"""Snakemake: results/SUMMARY.md, what a user reads first."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

import pandas as pd

from failcast.outputs import log_written, read_json
from failcast.summary import SummaryInputs, write_summary

results = Path(snakemake.output.summary).parent
write_summary(
    SummaryInputs(
        metrics=pd.read_csv(snakemake.input.metrics),
        verification=pd.read_csv(snakemake.input.verification),
        rock_tables={
            rock: pd.read_csv(table)
            for rock, table in zip(snakemake.params.rocks, snakemake.input.rock_tables)
        },
        environment=read_json(snakemake.input.environment),
        rocks=snakemake.params.rocks,
        outputs=[Path(path).relative_to(results) for path in snakemake.input.outputs],
        skill=pd.read_csv(snakemake.input.skill),
    ),
    snakemake.output.summary,
)
log_written(snakemake.output)
