"""Snakemake: stress-strain curves of one rock's training runs (the paper's Figs. 2, 4, 6, 8)."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import stress_strain

stress_strain(snakemake.input, snakemake.output[0], f"Stress-strain curves, {snakemake.wildcards.rock}")
