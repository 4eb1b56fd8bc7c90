"""Snakemake: pooled, rock-described and per-rock forests; leave one rock out."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import comparisons, learning, tables
from failcast.outputs import log_written, read_parquet

settings = learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads)
tables.write_table(
    comparisons.transfer(
        read_parquet(snakemake.input.training),
        read_parquet(snakemake.input.verification),
        learning.load_models(snakemake.input.models),
        settings,
    ),
    snakemake.output.table,
    snakemake.output.csv,
    f"Transfer across rocks ({settings.repeats} splits; rows {settings.rows})",
)
log_written(snakemake.output)
