"""Snakemake: calibrate one rock's micro-parameters to its laboratory ranges."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import calibrate_rock

calibrate_rock(snakemake.input.engine, snakemake.wildcards.rock, snakemake.params.rock,
               snakemake.params.calibration, snakemake.params.sample, snakemake.params.loading,
               snakemake.output[0])
