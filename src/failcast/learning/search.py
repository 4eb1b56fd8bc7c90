"""The grid search of a forest's parameters by cross validation, and the one search
of a (feature set, target) that both protocols' models take."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import joblib
import numpy as np
import pandas as pd
from sklearn.model_selection import ParameterGrid

from failcast.learning.forests import fold_scores, predictions_as_forest_grows, tree_count
from failcast.learning.rows import cv_folds, feature_list, learning_rows
from failcast.learning.settings import SEARCH_FOLDS, SEARCH_KEYS, LearningSettings
from failcast.quantities import DEFAULT_FEATURE_SET


@dataclass(frozen=True)
class GridSearch:
    """The grid points in ``ParameterGrid`` order, their mean cross-validation R²,
    and the best point's out-of-fold predictions."""

    candidates: list
    mean_r2: np.ndarray
    best: int  # the first point of the highest mean R², as GridSearchCV picks it
    best_out_of_fold: np.ndarray

    @property
    def best_params(self) -> dict:
        return dict(self.candidates[self.best])


def grid_search(
    df: pd.DataFrame, target: str, features, folds: list, settings: LearningSettings
) -> GridSearch:
    """Every point of ``settings.grid`` scored by cross validation on ``folds``, which
    must partition the rows.  What GridSearchCV selects, to the bit, for less work:
    the points that differ only in ``n_estimators`` share one growing forest per fold."""
    candidates = list(ParameterGrid(settings.grid))
    groups: dict = {}  # the parameters besides n_estimators -> [(size, candidate index)]
    for index, params in enumerate(candidates):
        others = tuple(sorted((k, v) for k, v in params.items() if k != "n_estimators"))
        groups.setdefault(others, []).append((tree_count(params), index))
    X, y = df[list(features)], df[target].to_numpy(dtype=float)
    tasks = [
        (others, sorted({size for size, _ in members}), fit, validate)
        for others, members in groups.items()
        for fit, validate in folds
    ]
    results = joblib.Parallel(n_jobs=settings.n_jobs)(
        joblib.delayed(predictions_as_forest_grows)(
            dict(others), sizes, settings.seed, X.iloc[fit], y[fit], X.iloc[validate]
        )
        for others, sizes, fit, validate in tasks
    )
    predicted = np.full((len(candidates), len(df)), np.nan)
    for (others, sizes, _, validate), per_size in zip(tasks, results):
        for size, index in groups[others]:
            predicted[index, validate] = per_size[sizes.index(size)]
    if np.isnan(predicted).any():
        raise ValueError("the search's folds must predict every row exactly once")
    r2 = np.array([fold_scores(y, row, folds)["r2"] for row in predicted])
    mean_r2 = np.average(r2, axis=1)
    best = int(np.argmax(mean_r2))
    return GridSearch(
        candidates=candidates, mean_r2=mean_r2, best=best, best_out_of_fold=predicted[best]
    )


@dataclass(frozen=True)
class ModelSearch:
    """The grid search of one (feature set, target) on its learning rows, under
    folds grouped by run (``SEARCH_FOLDS``): both protocols' models take its
    best point, and its out-of-fold predictions as their grouped cross validation."""

    target: str
    feature_set: str
    made_with: dict  # the settings a search depends on (``search_settings``)
    rows: int
    rows_digest: str  # of the rows' runs, features and target, in order
    result: GridSearch

    def check_serves(self, df: pd.DataFrame, target: str, feature_set: str, settings):
        """Refuse, in one line, a model whose learning rows ``df`` or whose search
        settings are not the search's own: its out-of-fold predictions are by row."""
        if (target, feature_set) != (self.target, self.feature_set):
            problem = f"the {feature_set}/{target} model"
        elif search_settings(settings) != self.made_with:
            problem = "other search settings"
        elif (len(df), rows_digest(df, feature_list(feature_set), target)) != (
            self.rows,
            self.rows_digest,
        ):
            problem = f"other rows ({len(df)})"
        else:
            return
        raise ValueError(
            f"the grid search of {self.feature_set}/{self.target} ({self.rows} rows) does "
            f"not serve {problem}; rerun the search"
        )


def search_settings(settings: LearningSettings) -> dict:
    """What a search depends on besides its rows (``SEARCH_KEYS``), the grid as its points."""
    chosen = {key: getattr(settings, key) for key in SEARCH_KEYS}
    return {**chosen, "grid": list(ParameterGrid(settings.grid))}


def rows_digest(df: pd.DataFrame, features, target: str) -> str:
    """SHA-256 of the rows' runs, features and target, in their order."""
    columns = df[["run", *features, target]]
    return hashlib.sha256(pd.util.hash_pandas_object(columns, index=False).to_numpy()).hexdigest()


def search_model(
    train_df: pd.DataFrame,
    target: str,
    settings: LearningSettings | None = None,
    feature_set: str = DEFAULT_FEATURE_SET,
) -> ModelSearch:
    """The grid search of ``target`` from ``feature_set`` on ``train_df``'s learning rows."""
    settings = settings or LearningSettings()
    features = feature_list(feature_set)
    df = learning_rows(train_df, target, features, settings.rows)
    folds = cv_folds(df, SEARCH_FOLDS, settings)
    return ModelSearch(
        target=target,
        feature_set=feature_set,
        made_with=search_settings(settings),
        rows=len(df),
        rows_digest=rows_digest(df, features, target),
        result=grid_search(df, target, features, folds, settings),
    )
