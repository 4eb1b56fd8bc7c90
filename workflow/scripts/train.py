"""Snakemake: score and refit one feature set's and target's models, every
protocol's, at its search's point."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import log_written, read_parquet

models = learning.train_protocols(
    read_parquet(snakemake.input.dataset),
    snakemake.wildcards.target,
    learning.PROTOCOLS,
    learning.LearningSettings(**snakemake.params.learning, n_jobs=snakemake.threads),
    feature_set=snakemake.wildcards.features,
    search=learning.load_search(snakemake.input.search),
)
for protocol, model in models.items():
    learning.save_model(model, getattr(snakemake.output, protocol))
    mean, std = model.test_metrics["r2"]
    print(
        f"{protocol}: {model.train_rows} rows of {len(model.train_runs)} runs; best of the "
        f"grid: {model.best_params}; test-set R² {mean:.3f} ± {std:.3f} over "
        f"{len(model.test_scores)} splits",
        file=sys.stderr,
    )
log_written(snakemake.output)
