"""Prediction intervals from cross-validation residuals, plain and scaled by the rock.

The method: the absolute residuals of out-of-fold predictions under K folds of
whole runs (``GroupKFold``) give the half-width, their ``ceil((n + 1) c) / n``
quantile for a nominal coverage c, around the forest refitted on every
training run.  This is the K-fold cross-validation residual interval, the
naive form of cross-conformal prediction, not CV+ (which would take each fold's
own forest around a new point): it covers c of a new run's rows when runs are
exchangeable, and promises nothing for a run unlike the training runs.

The scaled interval divides every residual by a scale of its row's rock that is
known before the test (the laboratory UCS for stress; the mean failure time of
the rock's training runs for time to failure), so its half-width grows with
the rock: a strong rock's stresses are not held to a weak rock's band.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast.learning.rows import check_columns
from failcast.quantities import ALL_TARGETS, TARGETS

POOLED = "*"  # the scale of a rock the training did not see


def rock_scales(training: pd.DataFrame, target: str) -> dict:
    """Rock -> the scale of ``target``'s residuals on its rows (target unit), and the
    mean over the training's rocks for any other (``POOLED``)."""
    if target not in TARGETS:
        return {POOLED: 1.0}  # a dimensionless target is scaled already
    if target == "axial_stress":
        check_columns(training, ["rock", "rock_ucs"], "rock descriptor")
        scale = training.groupby("rock").rock_ucs.first() * TARGETS[target].scale
    else:
        check_columns(training, ["rock", "run", "failure_time"], "failure-time")
        per_run = training.groupby(["rock", "run"]).failure_time.first()
        scale = per_run.groupby("rock").mean() * TARGETS[target].scale
    scales = {str(rock): float(value) for rock, value in scale.items()}
    return {**scales, POOLED: float(np.mean(list(scales.values())))}


def scales_of(rows: pd.DataFrame, scales: dict) -> np.ndarray:
    """Each row's scale, by its rock (the pooled one for an unseen rock)."""
    if "rock" not in rows.columns:
        return np.full(len(rows), scales[POOLED])
    return rows["rock"].astype(str).map(lambda rock: scales.get(rock, scales[POOLED])).to_numpy()


def unit_of(target: str) -> str:
    return ALL_TARGETS[target].unit
