"""Snakemake: grid-search and score one target's Random Forest under one protocol."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import read_parquet

model = learning.train_and_score(
    learning.add_targets(read_parquet(snakemake.input.dataset)),
    snakemake.wildcards.target,
    snakemake.wildcards.protocol,
    learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
)
learning.save_model(model, snakemake.output.model)
