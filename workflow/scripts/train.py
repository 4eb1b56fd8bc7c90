"""Snakemake: grid-search, score and refit one model (feature set, target, protocol)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import read_parquet

model = learning.train_and_score(
    read_parquet(snakemake.input.dataset),
    snakemake.wildcards.target,
    snakemake.wildcards.protocol,
    learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
    feature_set=snakemake.wildcards.features,
)
learning.save_model(model, snakemake.output.model)
