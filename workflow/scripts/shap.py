"""Snakemake: SHAP values of one model on the training checkpoints it learnt from."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import log_written, read_parquet

model = learning.load_model(snakemake.input.model)
rows = learning.learning_rows(
    read_parquet(snakemake.input.dataset),
    model.target,
    model.features,
    model.settings.rows,
)
values, explained = learning.shap_values(model, rows, n_jobs=snakemake.threads)
learning.save_explanation(model, values, explained, snakemake.output.values)
log_written(snakemake.output)
