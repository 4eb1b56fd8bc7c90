"""SHAP values of a forest, stored beside the rows they explain."""

from __future__ import annotations

from pathlib import Path

import joblib
import numpy as np
import pandas as pd

from failcast.atomic import staged
from failcast.learning.model import TrainedModel
from failcast.learning.rows import check_columns, check_finite
from failcast.learning.settings import LearningSettings
from failcast.quantities import FEATURES


def _tree_shap(estimator, X: pd.DataFrame) -> np.ndarray:
    import shap  # heavy import, only when needed

    return np.asarray(shap.TreeExplainer(estimator).shap_values(X), dtype=float)


def shap_values(model, X: pd.DataFrame, settings: LearningSettings | None = None, n_jobs: int = 1):
    """SHAP values of ``model`` (TrainedModel or fitted forest) on ``X``.

    At most ``settings.shap_samples`` rows are explained, a seeded subsample
    kept in the original row order.  Returns ``(values, X_used)`` with
    ``values`` of shape (rows, features) in the target's unit.  A row's
    values do not depend on the other rows, so ``n_jobs`` processes explain
    a share of the rows each.
    """
    if isinstance(model, TrainedModel):
        estimator, features = model.estimator, list(model.features)
        settings = settings or model.settings
    else:
        estimator, features = model, list(getattr(model, "feature_names_in_", FEATURES))
        settings = settings or LearningSettings()
    check_columns(X, features, "feature")
    check_finite(X, features)
    X_used = X[features]
    if len(X_used) > settings.shap_samples:
        rng = np.random.default_rng(settings.seed)
        X_used = X_used.iloc[np.sort(rng.choice(len(X_used), settings.shap_samples, replace=False))]
    shares = np.array_split(np.arange(len(X_used)), max(1, min(n_jobs, len(X_used))))
    values = joblib.Parallel(n_jobs=n_jobs)(
        joblib.delayed(_tree_shap)(estimator, X_used.iloc[rows]) for rows in shares
    )
    return np.concatenate(values), X_used


def save_explanation(model: TrainedModel, values: np.ndarray, rows: pd.DataFrame, path) -> Path:
    """Write one model's SHAP values and the rows they explain, atomically."""
    with staged(path) as scratch:
        joblib.dump(
            {"target": model.target, "features": model.feature_set, "values": values, "rows": rows},
            scratch,
        )
    return Path(path)


def load_explanations(paths) -> dict:
    """(feature set, target) -> (SHAP values, rows explained), from ``save_explanation`` files."""
    return {(d["features"], d["target"]): (d["values"], d["rows"]) for d in map(joblib.load, paths)}


def shap_importance(values: np.ndarray, feature_names) -> pd.Series:
    """Mean |SHAP| per feature, largest first."""
    values = np.asarray(values, dtype=float)
    names = list(feature_names)
    if values.ndim != 2 or values.shape[1] != len(names):
        raise ValueError(f"SHAP values of shape {values.shape} do not match {len(names)} features")
    importance = pd.Series(np.abs(values).mean(axis=0), index=names, name="mean_abs_shap")
    return importance.sort_values(ascending=False, kind="stable")
