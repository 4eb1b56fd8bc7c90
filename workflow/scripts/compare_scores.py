"""Snakemake: every feature set's test-set metrics, cross-validation scores and
verification summary, side by side (`snakemake compare`)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables
from failcast.outputs import log_written, read_parquet

models = learning.load_models(snakemake.input.models)
repeats = models[0].settings.repeats
tables.write_table(
    learning.metrics_table(models),
    snakemake.output.table,
    snakemake.output.csv,
    f"Test-set metrics of every feature set: mean ± std (ddof 1) over {repeats} seeded "
    "80/20 splits, paper's random split vs split by run",
)
tables.write_table(
    learning.cross_validation_table(models),
    snakemake.output.cv_table,
    snakemake.output.cv_csv,
    "Cross-validation scores of the best parameters (not test-set scores): "
    "K-fold shuffled, unshuffled, and grouped by run",
)
per_run = learning.verify(learning.predictions(models, read_parquet(snakemake.input.dataset)))
tables.write_table(
    learning.verification_summary(per_run),
    snakemake.output.summary,
    snakemake.output.summary_csv,
    f"Verification of every feature set: median and range of the per-run R², forests "
    f"refitted on all {len(models[0].train_runs)} training runs",
)
log_written(snakemake.output)
