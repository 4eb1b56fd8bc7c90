"""Snakemake: the test-set metrics of the study's models (the paper's Section 3.3)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables
from failcast.outputs import log_written

models = learning.load_models(snakemake.input.models)
repeats = models[0].settings.repeats
tables.write_table(
    learning.metrics_table(models),
    snakemake.output.table,
    snakemake.output.csv,
    html=snakemake.output.html,
    title=f"Test-set metrics: mean ± std (ddof 1) over {repeats} seeded 80/20 splits, "
    "paper's random split vs split by run",
)
log_written(snakemake.output)
