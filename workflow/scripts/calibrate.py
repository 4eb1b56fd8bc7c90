"""Snakemake: calibrate one rock's micro-parameters to its laboratory ranges."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from failcast.atomic import write_text
from failcast.calibration import calibrate_rock, expected_failure_strain
from failcast.engine import binary_from_record
from failcast.outputs import log_written

report = calibrate_rock(
    Path(snakemake.output.report).with_suffix(""),  # the iterations' runs go beside the report
    snakemake.params.rock,
    # max_runs is left out of the params: raising it must not rerun a finished calibration
    {**snakemake.params.calibration, "max_runs": snakemake.config["calibration"]["max_runs"]},
    snakemake.params.sample,
    snakemake.params.loading,
    sample_file=snakemake.input.sample,
    binary=binary_from_record(snakemake.input.engine),
    progress=sys.stderr,
    # for the log's time left only: read from the config, so that it reruns nothing
    failure_strain=expected_failure_strain(snakemake.config["rocks"][snakemake.wildcards.rock]),
)
write_text(snakemake.output.report, json.dumps(report, indent=2) + "\n")
log_written(snakemake.output)
