"""Snakemake: build (or find) the engine and record which binary the study uses."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.engine.builder import write_record
from failcast.outputs import log_written

write_record(snakemake.output.record, jobs=snakemake.threads)
log_written(snakemake.output)
