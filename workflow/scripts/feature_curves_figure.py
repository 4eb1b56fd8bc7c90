"""Snakemake: one rock's seven pseudo-AE features against strain and time to failure."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast import figures
from failcast.dataset import labelled
from failcast.outputs import log_written, read_json, read_parquet
from failcast.study import paper_test_name

rock, rock_id = snakemake.params.rock, snakemake.wildcards.rock
runs, groups = {}, {}
for table in snakemake.input.tables:
    run = Path(table).parent.name
    runs[run] = labelled(read_parquet(table), snakemake.params.failure)
    kind = read_json(Path(table).parent / "macro.json")["kind"]
    test = paper_test_name({rock_id: rock}, run) or run
    groups[run] = "training" if kind == "training" else f"{test}, {kind}"
figures.feature_curves_figure(
    runs,
    groups,
    snakemake.output.figure,
    f"{rock['name']}\npseudo-AE features; failure: {snakemake.params.failure}",
)
log_written(snakemake.output)
