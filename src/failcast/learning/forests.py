"""Seeded forests, their predictions on splits and folds, and the scores of those."""

from __future__ import annotations

import math

import joblib
import numpy as np
import pandas as pd
from sklearn.ensemble import RandomForestRegressor
from sklearn.metrics import mean_absolute_error, mean_squared_error, r2_score

from failcast.learning.rows import holdout_split
from failcast.learning.settings import METRICS, LearningSettings


def mean_std(values) -> tuple[float, float]:
    """Mean and standard deviation (ddof 1; NaN for a single value)."""
    values = np.asarray(values, dtype=float)
    return float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else float(
        "nan"
    )


def metrics_of(actual, predicted) -> dict:
    """R² (a fraction), MAE and MSE (the target's unit and its square)."""
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    if len(actual) < 2:
        return dict.fromkeys(METRICS, float("nan"))
    return {
        "r2": float(r2_score(actual, predicted)),
        "mae": float(mean_absolute_error(actual, predicted)),
        "mse": float(mean_squared_error(actual, predicted)),
    }


def tree_count(params: dict) -> int:
    """The trees of a forest of ``params``: its ``n_estimators``, or scikit-learn's default."""
    return params.get("n_estimators", RandomForestRegressor().n_estimators)


def forest(params: dict, seed: int, n_jobs: int = 1) -> RandomForestRegressor:
    """A seeded forest; its trees do not depend on ``n_jobs``."""
    return RandomForestRegressor(**params, random_state=seed, n_jobs=n_jobs)


def fitted(params: dict, df: pd.DataFrame, features, target: str, seed: int, n_jobs: int = 1):
    """A forest fitted on ``n_jobs`` threads that predicts on one: threads add the
    trees' predictions in the order they finish, which moves the last bits of
    the mean from one run to the next."""
    model = forest(params, seed, n_jobs).fit(df[list(features)], df[target].to_numpy(dtype=float))
    return model.set_params(n_jobs=1)


def predictions_as_forest_grows(
    params: dict, sizes: list, seed: int, X_fit, y_fit, X_validate
) -> list:
    """Predictions of ``X_validate`` by the forest of ``params`` at each of ``sizes``
    (ascending tree counts).  Warm start adds trees to the smaller forest, and a
    seeded forest's first trees are those of the same forest with fewer trees, so
    each forest is the one a fresh fit at its size makes."""
    model = forest({**params, "n_estimators": sizes[0]}, seed).set_params(warm_start=True)
    predicted = []
    for size in sizes:
        predicted.append(model.set_params(n_estimators=size).fit(X_fit, y_fit).predict(X_validate))
    return predicted


def forest_predictions(tasks: list, seed: int, n_jobs: int) -> list:
    """For each ``(params, X_fit, y_fit, X_predict)`` task, the predictions of
    ``X_predict`` by a seeded forest of ``params`` fitted on ``X_fit, y_fit``.  The
    forests grow one per process, ``n_jobs`` at a time: many small forests keep two
    processes busier than two threads share one forest.  Each predicts on one
    thread, so its predictions are those of ``fitted``'s forest."""
    grown = joblib.Parallel(n_jobs=n_jobs)(
        joblib.delayed(predictions_as_forest_grows)(
            params, [tree_count(params)], seed, X_fit, y_fit, X_predict
        )
        for params, X_fit, y_fit, X_predict in tasks
    )
    return [per_size[0] for per_size in grown]


def split_predictions(
    df: pd.DataFrame, target: str, params: dict, features, splits: list, settings: LearningSettings
) -> list:
    """For each (fit, predict) position pair, the predictions of the ``predict`` rows
    by a forest of ``params`` fitted on the ``fit`` rows (``forest_predictions``)."""
    X, y = df[list(features)], df[target].to_numpy(dtype=float)
    tasks = [(params, X.iloc[fit], y[fit], X.iloc[predict]) for fit, predict in splits]
    return forest_predictions(tasks, settings.seed, settings.n_jobs)


def repeated_split_scores(
    df: pd.DataFrame, target: str, protocol: str, params: dict, features, settings: LearningSettings
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Test-set R², MAE, MSE of ``settings.repeats`` seeded 80/20 splits (seeds
    ``seed``, ``seed + 1`` ...): a forest of ``params`` fitted on each 80 % and
    scored on its 20 %.  Returns the scores (one row per repeat) and the first
    split's test rows with their predictions."""
    splits = [
        holdout_split(df, protocol, settings, seed=settings.seed + repeat)
        for repeat in range(settings.repeats)
    ]
    actual = df[target].to_numpy(dtype=float)
    scores = []
    for repeat, ((train, test), predicted) in enumerate(
        zip(splits, split_predictions(df, target, params, features, splits, settings))
    ):
        scores.append(
            {
                "repeat": repeat,
                "test_rows": len(test),
                "test_runs": df["run"].iloc[test].nunique(),
                "shared_runs": len(set(df["run"].iloc[train]) & set(df["run"].iloc[test])),
                **metrics_of(actual[test], predicted),
            }
        )
        if repeat == 0:
            first = _rows_with(df.iloc[test], actual[test], predicted)
    return pd.DataFrame(scores), first


def _rows_with(rows: pd.DataFrame, actual, predicted) -> pd.DataFrame:
    out = pd.DataFrame({"run": rows["run"].astype(str).to_numpy()})
    for column in ("rock", "step", "strain"):
        if column in rows.columns:
            out[column] = rows[column].to_numpy()
    out["actual"], out["predicted"] = actual, predicted
    return out


def out_of_fold(
    df: pd.DataFrame, target: str, params: dict, features, folds: list, settings: LearningSettings
) -> np.ndarray:
    """Each row predicted by a forest of ``params`` fitted on the other ``folds``
    (a partition of the rows, as ``cv_folds`` makes)."""
    predicted = np.empty(len(df))
    for (_, validate), part in zip(
        folds, split_predictions(df, target, params, features, folds, settings)
    ):
        predicted[validate] = part
    return predicted


def fold_scores(actual, predicted, folds) -> dict:
    """metric -> per-fold scores of out-of-fold predictions."""
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    per_fold = [metrics_of(actual[validate], predicted[validate]) for _, validate in folds]
    return {name: np.array([fold[name] for fold in per_fold]) for name in METRICS}


def conformal_halfwidth(actual, out_of_fold_predicted, coverage: float) -> float:
    """Split-conformal half-width: the ``ceil((n + 1) coverage) / n`` quantile of the
    absolute out-of-fold residuals.  From folds grouped by run, ``prediction ±
    half-width`` covers ``coverage`` of a new run's rows when runs are exchangeable."""
    residuals = np.abs(np.asarray(actual, dtype=float) - out_of_fold_predicted)
    n = len(residuals)
    level = min(1.0, math.ceil((n + 1) * coverage) / n)
    return float(np.quantile(residuals, level, method="higher"))
