"""Random Forest regression of axial stress and time to failure from the seven features.

One model per target, as in the paper: an 80/20 hold-out split, K-fold cross
validation on the 80 % inside a grid search over ``n_estimators``,
``max_depth`` and ``min_samples_leaf``, scored by R², MAE and MSE (mean and
standard deviation over the folds of the best parameters); SHAP values from
``shap.TreeExplainer``; the trained models then predict the verification runs.

Two protocols score the same kind of model side by side:

- ``"random"`` (the paper's): rows are split and folded at random.  Neighbouring
  checkpoints of one run fall on both sides, so the score is flattered by
  interpolation inside runs the model has already seen.
- ``"grouped"``: runs are kept whole.  The hold-out is a ``GroupShuffleSplit``
  by run, the folds a ``GroupKFold`` by run, so every score is on runs the model
  never saw.

Targets are in the paper's units: axial stress in MPa, time to failure in ms.
R² is reported as a fraction (the paper prints per cent).  Everything is
seeded by ``LearningSettings.seed``: the same data in the same row order and
the same settings give identical models and metrics, whatever ``n_jobs``.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import joblib
import numpy as np
import pandas as pd
from sklearn.ensemble import RandomForestRegressor
from sklearn.metrics import mean_absolute_error, mean_squared_error, r2_score
from sklearn.model_selection import (
    GridSearchCV,
    GroupKFold,
    GroupShuffleSplit,
    KFold,
    train_test_split,
)

from failcast.atomic import staged
from failcast.quantities import FEATURES, PROTOCOLS, TARGETS
from failcast.schema import default

METRICS = ("r2", "mae", "mse")
_SCORING = {"r2": "r2", "mae": "neg_mean_absolute_error", "mse": "neg_mean_squared_error"}
_SIGN = {"r2": 1.0, "mae": -1.0, "mse": -1.0}  # sklearn maximises, so errors come negated


def _learning_default(key: str):
    return default("learning", key)


@dataclass(frozen=True)
class LearningSettings:
    """The config's ``learning`` keys, and how many grid-search fits run at once."""

    test_fraction: float = _learning_default("test_fraction")
    folds: int = _learning_default("folds")
    grid: dict = field(default_factory=lambda: copy.deepcopy(_learning_default("grid")))
    seed: int = _learning_default("seed")
    shap_samples: int = _learning_default("shap_samples")  # rows explained (a seeded subsample)
    n_jobs: int = 1  # parallel fits of the grid search

    def __post_init__(self):
        if not 0.0 < self.test_fraction < 1.0:
            raise ValueError(f"test_fraction must lie strictly between 0 and 1, not {self.test_fraction}")
        if self.folds < 2:
            raise ValueError(f"folds must be at least 2, not {self.folds}")
        if self.shap_samples < 1:
            raise ValueError(f"shap_samples must be positive, not {self.shap_samples}")
        unknown = sorted(set(self.grid) - {"n_estimators", "max_depth", "min_samples_leaf",
                                            "max_features", "min_samples_split"})
        if unknown:
            raise ValueError(f"grid names parameters a random forest search does not take: {unknown}")


@dataclass(frozen=True)
class TrainedModel:
    """One target's Random Forest under one protocol, with its scores."""

    target: str
    protocol: str
    estimator: RandomForestRegressor  # best parameters, refitted on the whole training part
    best_params: dict
    cv_scores: dict  # metric -> per-fold scores of the best parameters (np.ndarray)
    holdout_metrics: dict  # metric -> score on the hold-out
    holdout: pd.DataFrame  # hold-out rows: run, rock, step, actual, predicted
    train_rows: int
    train_runs: tuple
    holdout_runs: tuple
    features: tuple
    settings: LearningSettings

    @property
    def cv_metrics(self) -> dict:
        """metric -> (mean, standard deviation) over the folds."""
        return {name: (float(np.mean(s)), float(np.std(s))) for name, s in self.cv_scores.items()}

    def predict(self, df: pd.DataFrame) -> np.ndarray:
        _check_columns(df, self.features, "feature")
        _check_finite(df, self.features)
        return self.estimator.predict(df[list(self.features)])


# ---------------------------------------------------------------- checks

def _check_columns(df: pd.DataFrame, columns: Iterable[str], kind: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"missing {kind} column(s): {', '.join(missing)}")


def _check_finite(df: pd.DataFrame, columns: Iterable[str]) -> None:
    for column in columns:
        values = pd.to_numeric(df[column], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            where = ""
            if "run" in df.columns:
                runs = sorted(set(df["run"].to_numpy()[bad].astype(str)))
                where = f" (runs: {', '.join(runs[:5])}{', ...' if len(runs) > 5 else ''})"
            raise ValueError(f"column {column!r} has {int(bad.sum())} NaN/inf value(s){where}")


def _check_target(target: str) -> None:
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {list(TARGETS)}")


def _check_protocol(protocol: str) -> None:
    if protocol not in PROTOCOLS:
        raise ValueError(f"unknown protocol {protocol!r}; choose one of {list(PROTOCOLS)}")


def _learning_frame(df: pd.DataFrame, target: str) -> pd.DataFrame:
    _check_target(target)
    _check_columns(df, ["run"], "run")
    _check_columns(df, FEATURES, "feature")
    if target not in df.columns:
        raise ValueError(f"missing target column: {target} (add it with add_targets)")
    _check_finite(df, [*FEATURES, target])
    return df.reset_index(drop=True)


# ---------------------------------------------------------------- targets

def add_targets(df: pd.DataFrame) -> pd.DataFrame:
    """A copy of ``df`` with ``axial_stress`` (MPa) and ``time_to_failure_ms`` (ms)."""
    _check_columns(df, [t.source for t in TARGETS.values()], "source")
    return df.assign(**{name: df[t.source] * t.scale for name, t in TARGETS.items()})


def _with_targets(df: pd.DataFrame, targets: Iterable[str]) -> pd.DataFrame:
    return df if all(t in df.columns for t in targets) else add_targets(df)


# ---------------------------------------------------------------- splits

def holdout_split(df: pd.DataFrame, protocol: str, settings: LearningSettings) -> tuple[np.ndarray, np.ndarray]:
    """Positions (into ``df``) of the training part and of the hold-out."""
    _check_protocol(protocol)
    _check_columns(df, ["run"], "run")
    positions = np.arange(len(df))
    if protocol == "random":
        if len(df) < settings.folds + 1:
            raise ValueError(f"{len(df)} rows are too few for a hold-out and {settings.folds} folds")
        train, test = train_test_split(positions, test_size=settings.test_fraction,
                                       random_state=settings.seed, shuffle=True)
        train, test = np.sort(train), np.sort(test)
        if len(train) < settings.folds:
            raise ValueError(f"the random split leaves {len(train)} training rows for "
                             f"{settings.folds} folds")
        return train, test
    runs = df["run"].astype(str).to_numpy()
    n_runs = len(np.unique(runs))
    if n_runs < 2:
        raise ValueError(f"the grouped split needs at least 2 runs, the data hold {n_runs}")
    splitter = GroupShuffleSplit(n_splits=1, test_size=settings.test_fraction, random_state=settings.seed)
    train, test = next(splitter.split(positions, groups=runs))
    train_runs = len(np.unique(runs[train]))
    if train_runs < settings.folds:
        raise ValueError(f"the grouped split leaves {train_runs} training runs of {n_runs} for "
                         f"{settings.folds} GroupKFold folds: need more runs or fewer folds")
    return np.sort(train), np.sort(test)


def cv_folds(train_df: pd.DataFrame, protocol: str, settings: LearningSettings) -> list:
    """(fit, validate) position pairs into ``train_df`` for the cross validation."""
    _check_protocol(protocol)
    positions = np.arange(len(train_df))
    if protocol == "random":
        if len(train_df) < settings.folds:
            raise ValueError(f"{len(train_df)} training rows are too few for {settings.folds} folds")
        splitter = KFold(n_splits=settings.folds, shuffle=True, random_state=settings.seed)
        return [(fit, val) for fit, val in splitter.split(positions)]
    _check_columns(train_df, ["run"], "run")
    runs = train_df["run"].astype(str).to_numpy()
    n_runs = len(np.unique(runs))
    if n_runs < settings.folds:
        raise ValueError(f"GroupKFold needs at least {settings.folds} runs for {settings.folds} folds, "
                         f"the training part holds {n_runs}")
    return [(fit, val) for fit, val in GroupKFold(n_splits=settings.folds).split(positions, groups=runs)]


# ---------------------------------------------------------------- training

def _metrics(actual, predicted) -> dict:
    return {"r2": float(r2_score(actual, predicted)),
            "mae": float(mean_absolute_error(actual, predicted)),
            "mse": float(mean_squared_error(actual, predicted))}


def train_and_score(train_df: pd.DataFrame, target: str, protocol: str,
                    settings: LearningSettings | None = None) -> TrainedModel:
    """Grid-search a Random Forest for ``target`` under ``protocol`` and score it.

    Parameters
    ----------
    train_df : DataFrame
        Checkpoint rows of the training runs: ``run``, the seven features and
        the target column (``axial_stress`` in MPa, ``time_to_failure_ms`` in
        ms; see ``add_targets``).
    target : str
        A key of ``TARGETS``.
    protocol : str
        ``"random"`` (the paper's row-wise split) or ``"grouped"`` (runs kept whole).
    settings : LearningSettings, optional
        Hold-out share, folds, grid, seed.

    Returns
    -------
    TrainedModel
        The best forest refitted on the training part, its cross-validation
        scores (R² as a fraction, MAE and MSE in the target's unit and its
        square) and its hold-out predictions and scores.  The hold-out is
        never seen by the search.
    """
    settings = settings or LearningSettings()
    _check_protocol(protocol)
    df = _learning_frame(train_df, target)
    train_pos, test_pos = holdout_split(df, protocol, settings)
    train, test = df.iloc[train_pos].reset_index(drop=True), df.iloc[test_pos]
    folds = cv_folds(train, protocol, settings)

    search = GridSearchCV(RandomForestRegressor(random_state=settings.seed, n_jobs=1),
                          param_grid=settings.grid, scoring=_SCORING, refit="r2", cv=folds,
                          n_jobs=settings.n_jobs, error_score="raise")
    search.fit(train[FEATURES], train[target].to_numpy(dtype=float))

    results, best = search.cv_results_, search.best_index_
    cv_scores = {name: _SIGN[name] * np.array([results[f"split{k}_test_{name}"][best]
                                               for k in range(len(folds))])
                 for name in METRICS}
    predicted = search.best_estimator_.predict(test[FEATURES])
    actual = test[target].to_numpy(dtype=float)
    holdout = pd.DataFrame({"run": test["run"].astype(str).to_numpy()}, index=test.index)
    for column in ("rock", "step", "strain"):
        if column in test.columns:
            holdout[column] = test[column].to_numpy()
    holdout["actual"] = actual
    holdout["predicted"] = predicted

    return TrainedModel(
        target=target, protocol=protocol, estimator=search.best_estimator_,
        best_params=dict(search.best_params_), cv_scores=cv_scores,
        holdout_metrics=_metrics(actual, predicted), holdout=holdout,
        train_rows=len(train), train_runs=tuple(sorted(train["run"].astype(str).unique())),
        holdout_runs=tuple(sorted(holdout["run"].unique())),
        features=tuple(FEATURES), settings=settings)


def metrics_table(models) -> pd.DataFrame:
    """One row per (target, protocol): CV mean and std of R², MAE, MSE and the hold-out values."""
    rows = []
    for model in model_list(models):
        row = {"target": model.target, "protocol": model.protocol}
        for name, (mean, std) in model.cv_metrics.items():
            row[f"cv_{name}_mean"], row[f"cv_{name}_std"] = mean, std
        for name, value in model.holdout_metrics.items():
            row[f"holdout_{name}"] = value
        row["train_rows"] = model.train_rows
        row["holdout_rows"] = len(model.holdout)
        row["holdout_runs"] = len(model.holdout_runs)
        row["shared_runs"] = len(set(model.train_runs) & set(model.holdout_runs))
        row["best_params"] = ", ".join(f"{k}={v}" for k, v in sorted(model.best_params.items()))
        rows.append(row)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- model collections

def _flatten(models) -> list:
    """TrainedModels from a model, an iterable of them, or (nested) mappings of them."""
    if isinstance(models, TrainedModel):
        return [models]
    if isinstance(models, Mapping):
        models = list(models.values())
    flat = []
    for item in models:
        flat.extend(_flatten(item))
    return flat


def model_list(models) -> list:
    """The TrainedModels in ``models`` (a model, a collection, or nested mappings of them),
    ordered by target then protocol."""
    targets, protocols = list(TARGETS), list(PROTOCOLS)
    return sorted(_flatten(models), key=lambda m: (targets.index(m.target), protocols.index(m.protocol)))


def add_predictions(models, df: pd.DataFrame, protocol: str = "random") -> pd.DataFrame:
    """A copy of ``df`` with ``predicted_<target>`` columns from the ``protocol`` models.

    ``models``: a mapping target -> TrainedModel, or any collection of
    TrainedModels (those of ``protocol`` are used, one per target).
    """
    _check_protocol(protocol)
    chosen = {}
    for model in _flatten(models):
        if model.protocol != protocol:
            continue
        if model.target in chosen:
            raise ValueError(f"two {protocol!r} models for target {model.target!r}")
        chosen[model.target] = model
    if not chosen:
        raise ValueError(f"no {protocol!r} model among those given (choose another with protocol=...)")
    _check_columns(df, FEATURES, "feature")
    _check_finite(df, FEATURES)
    return df.assign(**{f"predicted_{t}": chosen[t].predict(df) for t in _ordered_targets(chosen)})


def _ordered_targets(names) -> list:
    return [t for t in TARGETS if t in names]


def verify(models, verification_df: pd.DataFrame) -> pd.DataFrame:
    """Per verification run, target and protocol: R², MAE, MSE of the trained models.

    ``models``: a mapping target -> {protocol -> TrainedModel} or any
    collection of TrainedModels.  Target columns are added when missing.
    """
    models = model_list(models)
    if not models:
        raise ValueError("no trained model given")
    _check_columns(verification_df, ["run"], "run")
    _check_columns(verification_df, FEATURES, "feature")
    _check_finite(verification_df, FEATURES)
    targets = _ordered_targets({m.target for m in models})
    df = _with_targets(verification_df, targets)
    _check_finite(df, targets)
    rows = []
    for model in models:
        predicted = model.predict(df)
        for run in sorted(df["run"].astype(str).unique()):
            mask = (df["run"].astype(str) == run).to_numpy()
            actual = df[model.target].to_numpy(dtype=float)[mask]
            row = {"run": run}
            if "rock" in df.columns:
                row["rock"] = str(df["rock"].to_numpy()[mask][0])
            row.update(target=model.target, protocol=model.protocol, checkpoints=int(mask.sum()))
            row.update(_metrics(actual, predicted[mask]) if mask.sum() >= 2 else
                       dict.fromkeys(METRICS, float("nan")))
            rows.append(row)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- SHAP

def shap_values(model, X: pd.DataFrame, settings: LearningSettings | None = None):
    """SHAP values of ``model`` (TrainedModel or fitted forest) on ``X``.

    At most ``settings.shap_samples`` rows are explained, a seeded subsample
    kept in the original row order.  Returns ``(values, X_used)`` with
    ``values`` of shape (rows, features) in the target's unit.
    """
    import shap  # heavy import, only when needed

    if isinstance(model, TrainedModel):
        estimator, features = model.estimator, list(model.features)
        settings = settings or model.settings
    else:
        estimator, features = model, list(getattr(model, "feature_names_in_", FEATURES))
        settings = settings or LearningSettings()
    _check_columns(X, features, "feature")
    _check_finite(X, features)
    X_used = X[features]
    if len(X_used) > settings.shap_samples:
        rng = np.random.default_rng(settings.seed)
        X_used = X_used.iloc[np.sort(rng.choice(len(X_used), settings.shap_samples, replace=False))]
    values = shap.TreeExplainer(estimator).shap_values(X_used)
    return np.asarray(values, dtype=float), X_used


def save_explanation(model: TrainedModel, values: np.ndarray, rows: pd.DataFrame, path) -> Path:
    """Write one model's SHAP values and the rows they explain, atomically."""
    with staged(path) as scratch:
        joblib.dump({"target": model.target, "values": values, "rows": rows}, scratch)
    return Path(path)


def load_explanations(paths) -> dict:
    """target -> (SHAP values, rows explained), from files of ``save_explanation``."""
    return {d["target"]: (d["values"], d["rows"]) for d in map(joblib.load, paths)}


def shap_importance(values: np.ndarray, feature_names) -> pd.Series:
    """Mean |SHAP| per feature, largest first."""
    values = np.asarray(values, dtype=float)
    names = list(feature_names)
    if values.ndim != 2 or values.shape[1] != len(names):
        raise ValueError(f"SHAP values of shape {values.shape} do not match {len(names)} features")
    importance = pd.Series(np.abs(values).mean(axis=0), index=names, name="mean_abs_shap")
    return importance.sort_values(ascending=False, kind="stable")


# ---------------------------------------------------------------- persistence

def save_model(model: TrainedModel, path) -> Path:
    """Write ``model`` with joblib so that ``path`` is absent, old or complete."""
    with staged(path) as scratch:
        joblib.dump(model, scratch, compress=3)
    return Path(path)


def load_model(path) -> TrainedModel:
    model = joblib.load(Path(path))
    if not isinstance(model, TrainedModel):
        raise TypeError(f"{path} holds a {type(model).__name__}, not a TrainedModel")
    return model


def load_models(paths) -> dict:
    """The models saved at ``paths``, as target -> protocol -> TrainedModel."""
    models: dict = {}
    for path in paths:
        model = load_model(path)
        models.setdefault(model.target, {})[model.protocol] = model
    return models
