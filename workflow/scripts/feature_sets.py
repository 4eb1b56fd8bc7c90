"""Snakemake: the feature sets side by side, and their SHAP importances."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from failcast import comparisons, learning, tables
from failcast.outputs import log_written

shap = comparisons.shap_table(learning.load_explanations(snakemake.input.shap))
tables.write_table(
    comparisons.feature_set_table(
        pd.read_csv(snakemake.input.metrics), pd.read_csv(snakemake.input.summary), shap
    ),
    snakemake.output.table,
    snakemake.output.csv,
    "Feature sets under both protocols (axial: along z here, y in the paper)",
)
tables.write_table(
    shap,
    snakemake.output.shap_table,
    snakemake.output.shap_csv,
    "Mean absolute SHAP value per feature; our vz_* are axial, the paper's axial ones most likely vy_*",
)
log_written(snakemake.output)
