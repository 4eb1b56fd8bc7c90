"""Snakemake: concatenate the runs of one split into a dataset."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import build_dataset

build_dataset(snakemake.input, snakemake.output[0])
