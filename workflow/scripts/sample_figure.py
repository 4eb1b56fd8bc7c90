"""Snakemake: one sample before and after failure, with its bonds (Figs. 1, 3, 5, 7)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.outputs import log_written
from failcast.views import sample_views

final_state = Path(snakemake.input.final_state)
sample_views(
    final_state.with_name("sample.data"),
    final_state,
    final_state.with_name("breaks.parquet"),
    Path(snakemake.output.figure),
    f"{snakemake.params.name}: sample and bonds",
)
log_written(snakemake.output)
