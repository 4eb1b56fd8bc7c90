"""Snakemake: failcast's LIGGGHTS and ESyS-Particle on one validation sample, side by side."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.outputs import log_written
from failcast.validation.esys_report import validation_target

validation_target(
    dict(snakemake.output),
    sample_name=snakemake.wildcards.sample,
    engine_record=snakemake.input.engine,
    calibration=snakemake.input.get("calibration"),
    rock_id=snakemake.params.rock_id,
    rock=snakemake.params.rock,
    validation=snakemake.params.validation,
    sample_settings=snakemake.params.sample,
    loading_settings=snakemake.params.loading,
)
log_written(snakemake.output)
