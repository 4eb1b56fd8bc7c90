"""Snakemake: the grid search of one (feature set, target), which both protocols take."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import learning
from failcast.outputs import log_written, read_parquet

search = learning.search_model(
    read_parquet(snakemake.input.dataset),
    snakemake.wildcards.target,
    learning.LearningSettings(**snakemake.params.search, n_jobs=snakemake.threads),
    feature_set=snakemake.wildcards.features,
)
learning.save_search(search, snakemake.output.search)
grid = search.result
print(
    f"{search.rows} rows; best of {len(grid.candidates)} grid points under folds grouped "
    f"by run: {grid.best_params} (mean R² {grid.mean_r2[grid.best]:.4f})",
    file=sys.stderr,
)
log_written(snakemake.output)
