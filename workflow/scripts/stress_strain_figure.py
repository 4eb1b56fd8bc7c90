"""Snakemake: one rock's stress-strain curves with its laboratory ranges (Figs. 2, 4, 6, 8)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast import figures
from failcast.outputs import log_written, read_parquet

rock = snakemake.params.rock
figures.stress_strain_figure(
    {Path(table).parent.name: read_parquet(table) for table in snakemake.input.tables},
    snakemake.output.figure,
    f"{rock['name']}: training runs",
    laboratory=rock["laboratory"],
)
log_written(snakemake.output)
