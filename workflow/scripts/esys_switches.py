"""Snakemake: the former study's physics turned into ESyS-Particle's one switch at a time."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.outputs import log_written
from failcast.validation.esys_report import switches_target

switches_target(
    dict(snakemake.output),
    validated=snakemake.input.validated,
    engine_record=snakemake.input.engine,
    ranks=snakemake.params.ranks,
)
log_written(snakemake.output)
