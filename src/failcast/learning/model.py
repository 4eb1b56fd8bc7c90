"""One trained model (a target, a feature set, a protocol) and how it is made."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from sklearn.ensemble import RandomForestRegressor

from failcast.learning.forests import (
    conformal_halfwidth,
    fitted,
    fold_scores,
    mean_std,
    out_of_fold,
    repeated_split_scores,
)
from failcast.learning.intervals import rock_scales, scales_of
from failcast.learning.rows import (
    check_columns,
    check_finite,
    check_protocol,
    cv_folds,
    feature_list,
    learning_rows,
)
from failcast.learning.search import ModelSearch, search_model
from failcast.learning.settings import CV_KINDS, METRICS, SEARCH_FOLDS, LearningSettings
from failcast.quantities import DEFAULT_FEATURE_SET


@dataclass(frozen=True)
class TrainedModel:
    """One target's Random Forest for one feature set under one protocol, with its scores."""

    target: str
    protocol: str
    feature_set: str
    features: tuple
    estimator: RandomForestRegressor  # best parameters, refitted on every training row
    best_params: dict
    grid_r2_spread: float  # best minus median CV R² over the grid points
    test_scores: pd.DataFrame  # one row per repeated split: repeat, r2, mae, mse
    cv_scores: dict  # CV kind -> metric -> per-fold scores of the best parameters
    holdout: pd.DataFrame  # first split's test rows: run, rock, step, actual, predicted
    interval_halfwidth: (
        float  # cross-validation residual half-width (target unit), run-grouped folds
    )
    scaled_interval_halfwidth: float  # the same of residuals over their rock's scale (-)
    interval_scales: dict  # rock -> scale of its residuals (target unit); see learning.intervals
    train_rows: int
    train_runs: tuple
    rows_digest: str  # of the rows learnt from (``learning.search.rows_digest``)
    settings: LearningSettings

    @property
    def test_metrics(self) -> dict:
        """metric -> (mean, standard deviation with ddof 1) over the repeated splits."""
        return {name: mean_std(self.test_scores[name]) for name in METRICS}

    def cv_metrics(self, kind: str) -> dict:
        """metric -> (mean, standard deviation with ddof 1) over the folds of ``kind``."""
        return {name: mean_std(scores) for name, scores in self.cv_scores[kind].items()}

    def predict(self, df: pd.DataFrame) -> np.ndarray:
        check_columns(df, self.features, "feature")
        check_finite(df, self.features)
        return self.estimator.predict(df[list(self.features)])


def train_and_score(
    train_df: pd.DataFrame,
    target: str,
    protocol: str,
    settings: LearningSettings | None = None,
    feature_set: str = DEFAULT_FEATURE_SET,
    search: ModelSearch | None = None,
) -> TrainedModel:
    """The model of one ``protocol``: ``train_protocols`` of that protocol alone."""
    return train_protocols(train_df, target, (protocol,), settings, feature_set, search)[protocol]


def train_protocols(
    train_df: pd.DataFrame,
    target: str,
    protocols: tuple[str, ...],
    settings: LearningSettings | None = None,
    feature_set: str = DEFAULT_FEATURE_SET,
    search: ModelSearch | None = None,
) -> dict[str, TrainedModel]:
    """Score and refit a Random Forest for ``target`` under each of ``protocols`` at
    the best point of the grid search of (``feature_set``, ``target``).  Only the
    test-set splits depend on the protocol: the refit on every row, the cross
    validation and the intervals are made once and shared.

    Parameters
    ----------
    train_df : DataFrame
        Checkpoint rows of the training runs: ``run``, the features, the target
        column (or its source, see ``add_targets``) and ``time_to_failure`` (s)
        when only the rows until failure are learnt.
    target : str
        A key of ``quantities.ALL_TARGETS``.
    protocols : tuple of str
        ``"random"`` (the paper's row-wise split) and/or ``"grouped"`` (runs kept whole).
    settings : LearningSettings, optional
        Hold-out share, folds, grid, seed, repeats, rows, interval coverage.
    feature_set : str
        A key of ``quantities.FEATURE_SETS``.
    search : ModelSearch, optional
        The grid search of (``feature_set``, ``target``) on the same rows and
        settings (``search_model``); made here if not given.

    Returns
    -------
    dict
        protocol -> TrainedModel: the best forest refitted on every training row;
        the protocol's test-set scores over the repeated splits, the
        cross-validation scores (R² as a fraction, MAE and MSE in the target's
        unit and its square) and the interval half-widths, plain and scaled by
        the rock (``learning.intervals``).
    """
    settings = settings or LearningSettings()
    for protocol in protocols:
        check_protocol(protocol)
    features = feature_list(feature_set)
    df = learning_rows(train_df, target, features, settings.rows)
    if search is None:
        search = search_model(train_df, target, settings, feature_set)
    search.check_serves(df, target, feature_set, settings)
    grid = search.result
    params = grid.best_params
    folds = {kind: cv_folds(df, kind, settings) for kind in CV_KINDS}
    # the search has already predicted its own folds with the best parameters
    predicted = {SEARCH_FOLDS: grid.best_out_of_fold}
    for kind in CV_KINDS:
        if kind not in predicted:
            predicted[kind] = out_of_fold(df, target, params, features, folds[kind], settings)
    actual = df[target].to_numpy(dtype=float)
    scales = rock_scales(df, target)
    scale = scales_of(df, scales)
    shared = dict(
        target=target,
        feature_set=feature_set,
        features=tuple(features),
        estimator=fitted(params, df, features, target, settings.seed, settings.n_jobs),
        best_params=params,
        grid_r2_spread=float(np.max(grid.mean_r2) - np.median(grid.mean_r2)),
        cv_scores={kind: fold_scores(actual, predicted[kind], folds[kind]) for kind in CV_KINDS},
        interval_halfwidth=conformal_halfwidth(actual, predicted["group_kfold"], settings.coverage),
        scaled_interval_halfwidth=conformal_halfwidth(
            actual / scale, predicted["group_kfold"] / scale, settings.coverage
        ),
        interval_scales=scales,
        train_rows=len(df),
        train_runs=tuple(sorted(df["run"].astype(str).unique())),
        rows_digest=search.rows_digest,  # the rows' own: check_serves compared them
        settings=settings,
    )
    models = {}
    for protocol in protocols:
        test_scores, holdout = repeated_split_scores(
            df, target, protocol, params, features, settings
        )
        models[protocol] = TrainedModel(
            protocol=protocol, test_scores=test_scores, holdout=holdout, **shared
        )
    return models
