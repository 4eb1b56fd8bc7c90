"""Snakemake: one compression run of the study, with its progress in the log."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.calibration import expected_failure_strain, rock_micro
from failcast.engine import binary_from_record
from failcast.outputs import log_written
from failcast.parameters import run_parameters
from failcast.simulation import run_compression
from failcast.study import RunSpec

spec, rock = RunSpec(**snakemake.params.spec), snakemake.params.rock
calibration = snakemake.input.get("calibration")
sample, micro, loading = run_parameters(
    rock["geometry"],
    snakemake.params.sample,
    snakemake.params.loading,
    spec.micro(rock_micro(rock, calibration)),
    spec.seed,
    particle_dumps=spec.particle_dumps,
)
print(f"{spec.run_id} ({spec.kind}): {micro.describe()}", file=sys.stderr)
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
    progress=sys.stderr,
    # for the log's time left only: the laboratory's is read from the config, so
    # that it reruns nothing
    failure_strain=expected_failure_strain(snakemake.config["rocks"][spec.rock], calibration),
)
log_written(snakemake.output)
