"""Snakemake: one sample before and after failure, with its bonds (Figs. 1, 3, 5, 7)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from failcast.views import sample_views

folder = Path(snakemake.input.summary).parent
sample_views(
    folder / "sample.data",
    folder / "final.data",
    Path(snakemake.output.figure),
    f"{snakemake.wildcards.rock}: sample and bonds",
)
