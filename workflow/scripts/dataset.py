"""Snakemake: the checkpoints of all runs of a split in one table, labelled."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.atomic import write_parquet
from failcast.dataset import assemble
from failcast.outputs import log_written

write_parquet(
    assemble(
        snakemake.input.tables,
        snakemake.params.rocks,
        snakemake.params.failure,
        intervals=snakemake.input.intervals,
    ),
    snakemake.output.table,
)
log_written(snakemake.output)
