"""Snakemake: calibrate one rock's micro-parameters to its laboratory ranges."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from failcast.atomic import write_text
from failcast.calibration import calibrate_rock
from failcast.engine import binary_from_record

report = calibrate_rock(
    Path(snakemake.output.report).with_suffix(""),  # the iterations' runs go beside the report
    snakemake.params.rock,
    # max_runs is left out of the params: raising it must not rerun a finished calibration
    {**snakemake.params.calibration, "max_runs": snakemake.config["calibration"]["max_runs"]},
    snakemake.params.sample,
    snakemake.params.loading,
    sample_file=snakemake.input.sample,
    binary=binary_from_record(snakemake.input.engine),
)
write_text(snakemake.output.report, json.dumps(report, indent=2) + "\n")
