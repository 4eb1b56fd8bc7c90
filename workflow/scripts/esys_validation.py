"""Snakemake: failcast's LIGGGHTS and ESyS-Particle on one sample, side by side."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.esys_validation import validation_target

validation_target(
    dict(snakemake.output),
    engine_record=snakemake.input.engine,
    calibration=snakemake.input.get("calibration"),
    rock_id=snakemake.params.rock_id,
    rock=snakemake.params.rock,
    validation=snakemake.params.validation,
    sample_settings=snakemake.params.sample,
    loading_settings=snakemake.params.loading,
)
