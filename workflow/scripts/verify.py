"""Snakemake: every model's predictions of the verification runs, scored run by run."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables
from failcast.atomic import write_parquet
from failcast.outputs import log_written, read_parquet

models = learning.load_models(snakemake.input.models)
predicted = learning.predictions(models, read_parquet(snakemake.input.dataset))
write_parquet(predicted, snakemake.output.predictions)
per_run = learning.verify(predicted)
trained_on = f"forests refitted on all {len(models[0].train_runs)} training runs"
tables.write_table(
    per_run,
    snakemake.output.table,
    snakemake.output.csv,
    f"Verification runs, run by run: {trained_on} (the grid search's best parameters)",
    snakemake.output.html,
)
tables.write_table(
    learning.verification_summary(per_run),
    snakemake.output.summary,
    snakemake.output.summary_csv,
    f"Verification: median and range of the per-run R², {trained_on}",
    snakemake.output.summary_html,
)
tables.write_table(
    learning.coverage_table(models, per_run),
    snakemake.output.intervals,
    snakemake.output.intervals_csv,
    "Prediction intervals (cross-validation residuals of folds grouped by run, not CV+; "
    "plain, and scaled by the rock): coverage of the "
    "verification runs' rows",
    snakemake.output.intervals_html,
)
log_written(snakemake.output)
