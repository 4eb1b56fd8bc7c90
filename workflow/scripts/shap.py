"""Snakemake: SHAP values of one model on the training checkpoints it learnt from."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast import learning

model = learning.load_model(snakemake.input.model)
rows = learning.learning_rows(
    pd.read_parquet(snakemake.input.dataset),
    model.target,
    model.features,
    model.settings.rows,
)
values, explained = learning.shap_values(model, rows)
learning.save_explanation(model, values, explained, snakemake.output.values)
