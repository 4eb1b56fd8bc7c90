"""Snakemake: the trained models' predictions of the verification runs, and their scores."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning, tables
from failcast.atomic import write_parquet
from failcast.outputs import read_parquet

models = learning.load_models(snakemake.input.models)
verification = read_parquet(snakemake.input.dataset)
write_parquet(learning.add_predictions(models, verification), snakemake.output.predictions)
tables.write_table(
    learning.verify(models, verification),
    snakemake.output.table,
    snakemake.output.csv,
    "Verification runs: models trained on the 40 training runs",
)
