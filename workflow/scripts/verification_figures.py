"""Snakemake: one rock's verification runs predicted, per target (Figs. 12, 13)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast import figures
from failcast.outputs import log_written, read_parquet
from failcast.quantities import DEFAULT_FEATURE_SET, TARGETS
from failcast.study import paper_test_name

rock, rock_id = snakemake.params.rock, snakemake.wildcards.rock
predicted = read_parquet(snakemake.input.predictions)
shown = predicted[
    (predicted.features == DEFAULT_FEATURE_SET)
    & (predicted.protocol == "random")
    & (predicted.rock == rock_id)
]
names = {run: paper_test_name({rock_id: rock}, run) for run in shown.run.unique()}
for target in TARGETS:
    figures.verification_figure(
        shown,
        target,
        snakemake.output[target],
        f"{rock['name']}: {TARGETS[target].label}\n{DEFAULT_FEATURE_SET} features; forest "
        f"of the random-split search, refitted on all {snakemake.params.training_runs} "
        f"training runs\nband: {snakemake.params.coverage:.0%} interval from run-grouped CV residuals",
        test_names=names,
    )
log_written(snakemake.output)
