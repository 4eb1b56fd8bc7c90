"""Snakemake: the size-effect table, per-run table and figure."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.outputs import log_written
from failcast.validation.size_effect import size_effect_target

size_effect_target(
    dict(snakemake.output),
    summaries=list(snakemake.input.summaries),
    tables=list(snakemake.input.tables),
    rock_id=snakemake.params.rock_id,
)
log_written(snakemake.output)
