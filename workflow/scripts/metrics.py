"""Snakemake: the test-set metrics of every model, and its cross-validation scores apart."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables

models = learning.load_models(snakemake.input.models)
repeats = models[0].settings.repeats
tables.write_table(
    learning.metrics_table(models),
    snakemake.output.table,
    snakemake.output.csv,
    f"Test-set metrics: mean ± std (ddof 1) over {repeats} seeded 80/20 splits, "
    "paper's random split vs split by run",
)
tables.write_table(
    learning.cross_validation_table(models),
    snakemake.output.cv_table,
    snakemake.output.cv_csv,
    "Cross-validation scores of the best parameters (not test-set scores): "
    "K-fold shuffled, unshuffled, and grouped by run",
)
