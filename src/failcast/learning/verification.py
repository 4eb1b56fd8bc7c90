"""The verification runs predicted and scored run by run, with the intervals' coverage."""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast.learning.forests import metrics_of
from failcast.learning.intervals import scales_of
from failcast.learning.report import model_list, ordered_targets
from failcast.learning.rows import check_columns, until_failure, with_targets
from failcast.learning.settings import SPANS
from failcast.quantities import ALL_TARGETS


def predictions(models, df: pd.DataFrame) -> pd.DataFrame:
    """Long table of every model's predictions of ``df``'s rows: run, rock, kind, step,
    strain, features, target, protocol, actual, predicted, lower, upper (the
    interval), lower_scaled, upper_scaled (the interval scaled by the rock) and
    ``until_failure`` (the row is at or before failure)."""
    models = model_list(models)
    if not models:
        raise ValueError("no trained model given")
    check_columns(df, ["run", "time_to_failure"], "run")
    df = with_targets(df, ordered_targets({m.target for m in models}))
    parts = []
    for model in models:
        predicted = model.predict(df)
        part = pd.DataFrame({"run": df["run"].astype(str).to_numpy()})
        for column in ("rock", "kind", "step", "strain"):
            if column in df.columns:
                part[column] = df[column].to_numpy()
        scaled = model.scaled_interval_halfwidth * scales_of(df, model.interval_scales)
        part = part.assign(
            features=model.feature_set,
            target=model.target,
            protocol=model.protocol,
            actual=df[model.target].to_numpy(dtype=float),
            predicted=predicted,
            lower=predicted - model.interval_halfwidth,
            upper=predicted + model.interval_halfwidth,
            lower_scaled=predicted - scaled,
            upper_scaled=predicted + scaled,
            until_failure=until_failure(df),
        )
        parts.append(part)
    return pd.concat(parts, ignore_index=True)


def verify(predicted: pd.DataFrame) -> pd.DataFrame:
    """Per verification run, feature set, target, protocol and span (whole curve, until
    failure): R², MAE, MSE and the share of rows inside the interval, as the paper
    reports verification, run by run."""
    rows = []
    keys = ["features", "target", "protocol", "run"]
    for (features, target, protocol, run), part in predicted.groupby(keys, sort=False):
        for span in SPANS:
            chosen = part if span == "whole curve" else part[part.until_failure]
            row = {
                "run": run,
                "rock": str(part["rock"].iloc[0]) if "rock" in part else "",
                "kind": str(part["kind"].iloc[0]) if "kind" in part else "",
                "features": features,
                "target": target,
                "protocol": protocol,
                "span": span,
                "checkpoints": len(chosen),
                **metrics_of(chosen.actual, chosen.predicted),
                "coverage": _inside(chosen, "lower", "upper"),
                "coverage_scaled": _inside(chosen, "lower_scaled", "upper_scaled"),
            }
            rows.append(row)
    return pd.DataFrame(rows)


def _inside(rows: pd.DataFrame, lower: str, upper: str) -> float:
    """The share of ``rows`` whose actual value lies in the band [lower, upper]."""
    if not len(rows):
        return float("nan")
    return float(((rows.actual >= rows[lower]) & (rows.actual <= rows[upper])).mean())


def verification_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Median and range of the per-run R² (never a pooled R²), per feature set,
    target, protocol and span."""
    grouped = table.groupby(["features", "target", "protocol", "span"], sort=False).r2
    return grouped.agg(runs="count", median_r2="median", min_r2="min", max_r2="max").reset_index()


def coverage_table(models, table: pd.DataFrame) -> pd.DataFrame:
    """Nominal against achieved coverage of the intervals (plain and scaled by the rock,
    ``learning.intervals``) on the verification runs: the share of rows inside over
    all runs, over each kind of run (slightly, significantly modified) and each rock,
    and for the worst run of each."""
    widths = {
        (m.feature_set, m.target, m.protocol): (
            m.interval_halfwidth,
            m.scaled_interval_halfwidth,
            m.settings.coverage,
        )
        for m in model_list(models)
    }
    parts = [table.assign(population="all runs")]
    for column in ("kind", "rock"):
        if column in table.columns and table[column].nunique() > 1:
            parts.append(table.assign(population=table[column]))
    frame = pd.concat(parts, ignore_index=True)
    rows = []
    keys = ["features", "target", "protocol", "span", "population"]
    for (features, target, protocol, span, population), part in frame.groupby(keys, sort=False):
        width, scaled, nominal = widths[(features, target, protocol)]
        weights = part.checkpoints.to_numpy(dtype=float)
        rows.append(
            {
                "features": features,
                "target": target,
                "protocol": protocol,
                "span": span,
                "population": population,
                "runs": len(part),
                "nominal": nominal,
                "half_width": width,
                "unit": ALL_TARGETS[target].unit,
                "coverage": float(np.average(part.coverage, weights=weights)),
                "worst_run": float(part.coverage.min()),
                "scaled_half_width": scaled,
                "coverage_scaled": float(np.average(part.coverage_scaled, weights=weights)),
                "worst_run_scaled": float(part.coverage_scaled.min()),
            }
        )
    return pd.DataFrame(rows)
