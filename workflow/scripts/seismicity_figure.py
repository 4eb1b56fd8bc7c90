"""Snakemake: b-value and event rate against stress and time to failure, one rock."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.figures.events import seismicity_figure
from failcast.outputs import log_written, read_parquet

seismicity_figure(
    {
        Path(intervals).parent.name: (read_parquet(intervals), read_parquet(table))
        for intervals, table in zip(snakemake.input.intervals, snakemake.input.tables)
    },
    snakemake.output.figure,
    f"{snakemake.wildcards.rock}: b-value and event rate, training runs",
)
log_written(snakemake.output)
