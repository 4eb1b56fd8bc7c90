"""Snakemake: pack and bond one rock's cylinder for one packing seed."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.outputs import log_written
from failcast.parameters import sample_of
from failcast.simulation import pack_sample

sample = sample_of(
    snakemake.params.geometry, snakemake.params.sample, int(snakemake.wildcards.seed)
)
pack_sample(sample, snakemake.output.data, progress=sys.stderr)
log_written(snakemake.output)
