"""Snakemake: SHAP values of one target's model on the training checkpoints."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import read_parquet

model = learning.load_model(snakemake.input.model)
values, rows = learning.shap_values(model, read_parquet(snakemake.input.dataset))
learning.save_explanation(model, values, rows, snakemake.output.values)
