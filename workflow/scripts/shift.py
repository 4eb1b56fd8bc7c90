"""Snakemake: forests and baselines against a graded shift of one micro-parameter."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import evaluation, learning
from failcast.outputs import log_written, read_parquet

evaluation.shift(
    models=learning.load_models(snakemake.input.models),
    training=read_parquet(snakemake.input.training),
    shifted=read_parquet(snakemake.input.shifted),
    settings=learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
    feature_sets=list(snakemake.params.feature_sets),
    outputs=dict(snakemake.output.items()),
)
log_written(snakemake.output)
