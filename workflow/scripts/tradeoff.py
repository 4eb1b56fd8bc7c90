"""Snakemake: the trade-off table, Pareto plot, recommended settings and learning curve."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from failcast import tables
from failcast.atomic import write_text
from failcast.outputs import log_written, read_json, read_parquet
from failcast.parameters import loading_of
from failcast.validation import tradeoff
from failcast.validation.learning_curve import learning_curve

# results/tradeoff/runs/<point>/seed<N>/macro.json
runs = {}
for summary, table in zip(map(Path, snakemake.input.runs), snakemake.input.tables):
    runs.setdefault(summary.parent.parent.name, {})[summary.parent.name] = (
        read_json(summary),
        read_parquet(table),
    )
settings = snakemake.params.sweep
sweep = tradeoff.summarise(runs, settings, loading_of(snakemake.params.loading))
tables.write_table(sweep.table, snakemake.output.table, snakemake.output.csv, sweep.title)
tradeoff.pareto_figure(sweep.table, snakemake.output.pareto, settings["tolerance"])
tables.write_table(
    sweep.round_off,
    snakemake.output.round_off,
    snakemake.output.round_off_csv,
    "Round-off twins against the study's settings on the same packing: per feature, the RMS "
    "curve difference in spreads of the study's curve",
)
write_text(
    snakemake.output.recommended, json.dumps(sweep.recommendation, indent=2, default=float) + "\n"
)
curve = learning_curve(
    read_parquet(snakemake.input.training),
    read_parquet(snakemake.input.verification),
    settings["runs_per_rock"],
    settings["checkpoint_strides"],
)
tables.write_table(
    curve,
    snakemake.output.curve,
    snakemake.output.curve_csv,
    "Verification R² against training runs per rock and checkpoint stride",
)
log_written(snakemake.output)
