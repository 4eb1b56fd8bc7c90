"""Snakemake: the moving time window (Fig. 9) drawn from a real run."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast import figures
from failcast.dataset import labelled
from failcast.outputs import log_written, read_parquet

figures.moving_window_figure(
    labelled(read_parquet(snakemake.input.table), snakemake.config["learning"]["failure"]),
    Path(snakemake.input.table).parent.name,
    snakemake.output.figure,
)
log_written(snakemake.output)
