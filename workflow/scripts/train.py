"""Snakemake: score and refit one model (feature set, target, protocol) at its search's point."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import log_written, read_parquet

model = learning.train_and_score(
    read_parquet(snakemake.input.dataset),
    snakemake.wildcards.target,
    snakemake.wildcards.protocol,
    learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
    feature_set=snakemake.wildcards.features,
    search=learning.load_search(snakemake.input.search),
)
learning.save_model(model, snakemake.output.model)
mean, std = model.test_metrics["r2"]
print(
    f"{model.train_rows} rows of {len(model.train_runs)} runs; best of the grid: "
    f"{model.best_params}; test-set R² {mean:.3f} ± {std:.3f} over {len(model.test_scores)} splits",
    file=sys.stderr,
)
log_written(snakemake.output)
