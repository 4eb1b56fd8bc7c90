"""Snakemake: one sample before and after failure (the paper's Figs. 1, 3, 5, 7)."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import sample_figure

sample_figure(snakemake.input[0], snakemake.output[0], f"{snakemake.wildcards.rock}: sample and bonds")
