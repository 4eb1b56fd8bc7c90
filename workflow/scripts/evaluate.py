"""Snakemake: every score beside the baselines without pseudo-AE, run by run."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import evaluation, learning
from failcast.outputs import log_written, read_parquet

evaluation.evaluate(
    models=learning.load_models(snakemake.input.models),
    training=read_parquet(snakemake.input.training),
    verification=read_parquet(snakemake.input.verification),
    settings=learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
    feature_sets=list(snakemake.params.feature_sets),
    protocols=list(snakemake.params.protocols),
    outputs=dict(snakemake.output.items()),
)
log_written(snakemake.output)
