"""Snakemake: build (or find) the engine and record which binary the study uses."""
import sys

sys.stderr = open(snakemake.log[0], "w")

from failcast.workflow_steps import record_engine

record_engine(snakemake.output[0], snakemake.threads)
