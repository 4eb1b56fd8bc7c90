"""Snakemake: one point of the run-time-versus-error sweep (or the reference) on one packing."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.calibration import rock_micro
from failcast.engine import binary_from_record
from failcast.outputs import log_written
from failcast.parameters import run_parameters
from failcast.simulation import run_compression
from failcast.validation import tradeoff

sweep, rock = snakemake.params.sweep, snakemake.params.rock
point, seed = snakemake.wildcards.point, int(snakemake.wildcards.seed)
sample, micro, loading = run_parameters(
    rock["geometry"],
    snakemake.params.sample,
    snakemake.params.loading,
    rock_micro(rock, snakemake.input.get("calibration")),
    seed,
)
sample, loading = tradeoff.point_run_settings(point, sample, loading, sweep["reference"])
run_compression(
    Path(snakemake.output.table).parent,
    sample,
    micro,
    loading,
    binary=binary_from_record(snakemake.input.engine),
    labels={"run": f"{point}_seed{seed}", "rock": sweep["rock"]},
)
log_written(snakemake.output)
