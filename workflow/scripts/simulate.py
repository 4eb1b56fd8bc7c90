"""Snakemake: one compression run of the study."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.calibration import rock_micro
from failcast.engine import binary_from_record
from failcast.parameters import run_parameters
from failcast.simulation import run_compression
from failcast.study import RunSpec

spec, rock = RunSpec(**snakemake.params.spec), snakemake.params.rock
sample, micro, loading = run_parameters(
    rock["geometry"],
    snakemake.params.sample,
    snakemake.params.loading,
    spec.micro(rock_micro(rock, snakemake.input.get("calibration"))),
    spec.seed,
    particle_dumps=spec.particle_dumps,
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
    labels=spec.labels(),
)
