"""Snakemake: the moving time window (Fig. 9) drawn from a real run."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

import pandas as pd

from failcast import figures
from failcast.dataset import labelled

figures.moving_window_figure(
    labelled(pd.read_parquet(snakemake.input.table), snakemake.config["learning"]["failure"]),
    Path(snakemake.input.table).parent.name,
    snakemake.output.figure,
)
