"""Snakemake: the packages, engine build and machine a design's results came from."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.environment import write_environment
from failcast.outputs import log_written

write_environment(snakemake.input.engine, snakemake.output.record)
log_written(snakemake.output)
