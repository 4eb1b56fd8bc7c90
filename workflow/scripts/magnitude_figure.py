"""Snakemake: the magnitude-frequency distribution of one rock's training runs."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast.figures.events import magnitude_figure
from failcast.outputs import log_written, read_parquet

magnitude_figure(
    pd.concat([read_parquet(events) for events in snakemake.input.events], ignore_index=True),
    snakemake.output.figure,
    f"{snakemake.wildcards.rock}: training runs",
    snakemake.params.min_events,
)
log_written(snakemake.output)
