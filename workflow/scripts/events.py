"""Snakemake: one run's AE events and per-checkpoint statistics from its break catalogue."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.events import EventSettings
from failcast.outputs import log_written
from failcast.seismicity import write_run_events

write_run_events(
    snakemake.input.breaks,
    snakemake.input.checkpoints,
    snakemake.input.summary,
    snakemake.input.sample,
    EventSettings(**snakemake.params.events),
    snakemake.params.youngs_modulus,
    snakemake.output.events,
    snakemake.output.intervals,
)
log_written(snakemake.output)
