"""Snakemake: how the time-to-failure scores move with the definition of failure."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import comparisons, learning, tables
from failcast.outputs import log_written, read_parquet

settings = learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads)
table = comparisons.failure_definitions(
    read_parquet(snakemake.input.training),
    read_parquet(snakemake.input.verification),
    learning.load_models(snakemake.input.models),
    settings,
)
tables.write_table(
    table,
    snakemake.output.table,
    snakemake.output.csv,
    f"Time to failure under each failure definition ({settings.repeats} splits); "
    f"the stated rule chooses {comparisons.chosen_failure_definition(table)}, "
    f"the study uses {settings.failure}",
)
log_written(snakemake.output)
