"""Snakemake: one compression of the size-effect target, with progress in its log."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.calibration import rock_micro
from failcast.engine import binary_from_record
from failcast.outputs import log_written
from failcast.parameters import run_parameters
from failcast.simulation import run_compression
from failcast.validation.size_effect import scaled_geometry, scaled_loading

scale, seed, rock = (
    float(snakemake.wildcards.scale),
    int(snakemake.wildcards.seed),
    snakemake.params.rock,
)
sample, micro, loading = run_parameters(
    scaled_geometry(rock["geometry"], scale),
    snakemake.params.sample,
    scaled_loading(snakemake.params.loading, scale),
    rock_micro(rock, snakemake.input.get("calibration")),
    seed,
)
run_compression(
    Path(snakemake.output.table).parent,
    sample,
    micro,
    loading,
    sample_file=snakemake.input.sample,
    ranks=snakemake.resources.tasks,
    launcher=snakemake.resources.mpi,
    binary=binary_from_record(snakemake.input.engine),
    labels={"run": f"scale{snakemake.wildcards.scale}_seed{seed}", "scale": scale},
    progress=sys.stderr,
)
log_written(snakemake.output)
