"""Snakemake: the crack map of a rock's first training run."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.figures.events import crack_map_figure
from failcast.outputs import log_written, read_json, read_parquet

summary = read_json(snakemake.input.summary)
crack_map_figure(
    read_parquet(snakemake.input.breaks),
    summary["sample"]["radius"],
    summary["sample"]["height"],
    summary["failure_time"],
    snakemake.output.figure,
    f"{snakemake.wildcards.rock}: broken bonds of {summary['run']}",
)
log_written(snakemake.output)
