"""Random Forest regression of axial stress and time to failure from pseudo acoustic emission.

One model per target, feature set and protocol.  What is scored, and how:

- **test-set scores** (the paper's Section 3.3): R², MAE and MSE on the 20 %
  hold-out of ``repeats`` seeded 80/20 splits, as mean and standard
  deviation (ddof 1) over the repeats.  Each split refits the search's best
  parameters on its 80 % and scores its 20 %.  The parameters are selected
  once, by the grid search over all training rows, so the selection has seen
  every split's test rows: the spread of the grid's cross-validation R²
  (``grid_r2_spread``) bounds that optimism.
- **cross-validation scores**, reported apart and labelled as such: the best
  parameters' K folds, shuffled (``KFold(shuffle=True)``) and unshuffled
  (scikit-learn's default, contiguous blocks of rows), and grouped by run.
- **the verification model**: the best forest refitted on every training row
  (all training runs), which predicts the verification runs.
- **prediction intervals**: split conformal on run groups.  The absolute
  residuals of out-of-fold predictions under ``GroupKFold`` by run give the
  half-width that covers ``coverage`` of the rows of a run never seen.

Two protocols:

- ``"random"`` (the paper's): rows are split and folded at random.  Neighbouring
  checkpoints of one run fall on both sides, so the score is flattered by
  interpolation inside runs the model has already seen.
- ``"grouped"``: runs are kept whole (``GroupShuffleSplit``, ``GroupKFold``).

Rows: with ``rows="until_failure"`` (the paper predicts "until failure") only
the checkpoints up to the run's failure time enter training and scoring;
verification is scored over both spans.

Targets are in the paper's units (axial stress in MPa, time to failure in
ms) or dimensionless (``quantities.DIMENSIONLESS_TARGETS``).  R² is a
fraction.  Everything is seeded by ``LearningSettings.seed``.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import joblib
import numpy as np
import pandas as pd
from sklearn.ensemble import RandomForestRegressor
from sklearn.metrics import mean_absolute_error, mean_squared_error, r2_score
from sklearn.model_selection import (
    GroupKFold,
    GroupShuffleSplit,
    KFold,
    ParameterGrid,
    train_test_split,
)

from failcast.atomic import staged
from failcast.macro import FAILURE_DEFINITIONS
from failcast.quantities import (
    ALL_TARGETS,
    DEFAULT_FEATURE_SET,
    FEATURE_SETS,
    FEATURES,
    PROTOCOLS,
    TARGETS,  # noqa: F401 (callers take the target names from here)
)
from failcast.schema import default

METRICS = ("r2", "mae", "mse")
ROWS = ("until_failure", "all")
SPANS = ("whole curve", "until failure")
CV_KINDS = ("kfold_shuffled", "kfold_unshuffled", "group_kfold")
_SEARCH_FOLDS = {"random": "kfold_shuffled", "grouped": "group_kfold"}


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
    repeats: int = _learning_default("repeats")  # seeded 80/20 splits of the test-set scores
    failure: str = _learning_default("failure")  # a key of macro.FAILURE_DEFINITIONS
    rows: str = _learning_default("rows")  # "until_failure" or "all"
    coverage: float = _learning_default("coverage")  # nominal coverage of the intervals
    n_jobs: int = 1  # processes fitting forests at once (threads, for a single forest)

    def __post_init__(self):
        if not 0.0 < self.test_fraction < 1.0:
            raise ValueError(f"test_fraction must lie strictly between 0 and 1, not {self.test_fraction}")
        if self.folds < 2:
            raise ValueError(f"folds must be at least 2, not {self.folds}")
        if self.repeats < 2:
            raise ValueError(f"repeats must be at least 2 (a standard deviation), not {self.repeats}")
        if self.shap_samples < 1:
            raise ValueError(f"shap_samples must be positive, not {self.shap_samples}")
        if not 0.0 < self.coverage < 1.0:
            raise ValueError(f"coverage must lie strictly between 0 and 1, not {self.coverage}")
        if self.failure not in FAILURE_DEFINITIONS:
            raise ValueError(f"unknown failure definition {self.failure!r}; choose one of "
                             f"{list(FAILURE_DEFINITIONS)}")
        if self.rows not in ROWS:
            raise ValueError(f"rows must be one of {list(ROWS)}, not {self.rows!r}")
        unknown = sorted(set(self.grid) - {"n_estimators", "max_depth", "min_samples_leaf",
                                            "max_features", "min_samples_split"})
        if unknown:
            raise ValueError(f"grid names parameters a random forest search does not take: {unknown}")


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
    interval_halfwidth: float  # split-conformal half-width (target unit), run-grouped folds
    train_rows: int
    train_runs: tuple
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
        _check_finite(df, self.features)
        return self.estimator.predict(df[list(self.features)])


def mean_std(values) -> tuple[float, float]:
    """Mean and standard deviation (ddof 1; NaN for a single value)."""
    values = np.asarray(values, dtype=float)
    return float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else float("nan")


# ---------------------------------------------------------------- checks

def check_columns(df: pd.DataFrame, columns: Iterable[str], kind: str) -> None:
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
    if target not in ALL_TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {list(ALL_TARGETS)}")


def _check_protocol(protocol: str) -> None:
    if protocol not in PROTOCOLS:
        raise ValueError(f"unknown protocol {protocol!r}; choose one of {list(PROTOCOLS)}")


def feature_list(feature_set: str) -> list[str]:
    """The columns of a named feature set."""
    if feature_set not in FEATURE_SETS:
        raise ValueError(f"unknown feature set {feature_set!r}; choose one of {list(FEATURE_SETS)}")
    return list(FEATURE_SETS[feature_set])


def learning_rows(df: pd.DataFrame, target: str, features, rows: str = "all") -> pd.DataFrame:
    """The rows a forest learns from: checked, with the target, ``rows`` kept."""
    _check_target(target)
    check_columns(df, ["run"], "run")
    check_columns(df, features, "feature")
    df = _with_targets(df, [target])
    if target not in df.columns:
        raise ValueError(f"missing target column: {target} (add it with add_targets)")
    if rows == "until_failure":
        df = df[until_failure(df)]
    elif rows != "all":
        raise ValueError(f"rows must be one of {list(ROWS)}, not {rows!r}")
    _check_finite(df, [*features, target])
    return df.reset_index(drop=True)


def until_failure(df: pd.DataFrame) -> np.ndarray:
    """Which rows are at or before their run's failure (time to failure >= 0)."""
    check_columns(df, ["time_to_failure"], "time-to-failure")
    return df["time_to_failure"].to_numpy(dtype=float) >= 0.0


# ---------------------------------------------------------------- targets

def add_targets(df: pd.DataFrame, targets: Iterable[str] = ALL_TARGETS) -> pd.DataFrame:
    """A copy of ``df`` with target columns: ``axial_stress`` (MPa), ``time_to_failure_ms``
    (ms), and the dimensionless ones whose scale columns (``rock_ucs``, ``failure_time``)
    the table holds."""
    chosen = {name: ALL_TARGETS[name] for name in targets}
    check_columns(df, sorted({t.source for t in chosen.values() if not t.per}), "source")
    columns = {}
    for name, target in chosen.items():
        if not target.per:
            columns[name] = df[target.source] * target.scale
        elif target.per in df.columns and target.source in df.columns:
            columns[name] = df[target.source] / df[target.per]
    return df.assign(**columns)


def _with_targets(df: pd.DataFrame, targets: Iterable[str]) -> pd.DataFrame:
    return df if all(t in df.columns for t in targets) else add_targets(df, targets)


# ---------------------------------------------------------------- splits

def holdout_split(df: pd.DataFrame, protocol: str, settings: LearningSettings,
                  seed: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Positions (into ``df``) of the training part and of the hold-out of one split."""
    _check_protocol(protocol)
    check_columns(df, ["run"], "run")
    seed = settings.seed if seed is None else seed
    positions = np.arange(len(df))
    if protocol == "random":
        if len(df) < 2 * settings.folds:
            raise ValueError(f"{len(df)} rows are too few for a hold-out and {settings.folds} folds")
        train, test = train_test_split(positions, test_size=settings.test_fraction,
                                       random_state=seed, shuffle=True)
        return np.sort(train), np.sort(test)
    runs = df["run"].astype(str).to_numpy()
    n_runs = len(np.unique(runs))
    if n_runs < 2:
        raise ValueError(f"the grouped split needs at least 2 runs, the data hold {n_runs}")
    splitter = GroupShuffleSplit(n_splits=1, test_size=settings.test_fraction, random_state=seed)
    train, test = next(splitter.split(positions, groups=runs))
    return np.sort(train), np.sort(test)


def cv_folds(df: pd.DataFrame, kind: str, settings: LearningSettings) -> list:
    """(fit, validate) position pairs into ``df`` for one kind of cross validation
    (a key of CV_KINDS, or a protocol: the search's folds under it)."""
    kind = _SEARCH_FOLDS.get(kind, kind)
    if kind not in CV_KINDS:
        raise ValueError(f"unknown cross validation {kind!r}; choose one of {list(CV_KINDS)}")
    positions = np.arange(len(df))
    if kind != "group_kfold":
        if len(df) < settings.folds:
            raise ValueError(f"{len(df)} training rows are too few for {settings.folds} folds")
        shuffled = kind == "kfold_shuffled"
        splitter = KFold(n_splits=settings.folds, shuffle=shuffled,
                         random_state=settings.seed if shuffled else None)
        return list(splitter.split(positions))
    check_columns(df, ["run"], "run")
    runs = df["run"].astype(str).to_numpy()
    n_runs = len(np.unique(runs))
    if n_runs < settings.folds:
        raise ValueError(f"GroupKFold needs at least {settings.folds} runs for {settings.folds} "
                         f"folds, the training rows hold {n_runs}")
    return list(GroupKFold(n_splits=settings.folds).split(positions, groups=runs))


# ---------------------------------------------------------------- fitting and scoring

def metrics_of(actual, predicted) -> dict:
    """R² (a fraction), MAE and MSE (the target's unit and its square)."""
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    if len(actual) < 2:
        return dict.fromkeys(METRICS, float("nan"))
    return {"r2": float(r2_score(actual, predicted)),
            "mae": float(mean_absolute_error(actual, predicted)),
            "mse": float(mean_squared_error(actual, predicted))}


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


def split_predictions(df: pd.DataFrame, target: str, params: dict, features, splits: list,
                      settings: LearningSettings) -> list:
    """For each (fit, predict) position pair, the predictions of the ``predict`` rows
    by a forest of ``params`` fitted on the ``fit`` rows.  The forests grow one
    per process, ``settings.n_jobs`` at a time: many small forests keep two
    processes busier than two threads share one forest."""
    X, y = df[list(features)], df[target].to_numpy(dtype=float)
    grown = joblib.Parallel(n_jobs=settings.n_jobs)(
        joblib.delayed(_predictions_as_forest_grows)(params, [tree_count(params)], settings.seed,
                                                     X.iloc[fit], y[fit], X.iloc[predict])
        for fit, predict in splits)
    return [per_size[0] for per_size in grown]


def repeated_split_scores(df: pd.DataFrame, target: str, protocol: str, params: dict, features,
                          settings: LearningSettings) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Test-set R², MAE, MSE of ``settings.repeats`` seeded 80/20 splits (seeds
    ``seed``, ``seed + 1`` ...): a forest of ``params`` fitted on each 80 % and
    scored on its 20 %.  Returns the scores (one row per repeat) and the first
    split's test rows with their predictions."""
    splits = [holdout_split(df, protocol, settings, seed=settings.seed + repeat)
              for repeat in range(settings.repeats)]
    actual = df[target].to_numpy(dtype=float)
    scores = []
    for repeat, ((train, test), predicted) in enumerate(
            zip(splits, split_predictions(df, target, params, features, splits, settings))):
        scores.append({"repeat": repeat, "test_rows": len(test),
                       "test_runs": df["run"].iloc[test].nunique(),
                       "shared_runs": len(set(df["run"].iloc[train]) & set(df["run"].iloc[test])),
                       **metrics_of(actual[test], predicted)})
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


def out_of_fold(df: pd.DataFrame, target: str, params: dict, features, folds: list,
                settings: LearningSettings) -> np.ndarray:
    """Each row predicted by a forest of ``params`` fitted on the other ``folds``
    (a partition of the rows, as ``cv_folds`` makes)."""
    predicted = np.empty(len(df))
    for (_, validate), part in zip(folds, split_predictions(df, target, params, features, folds,
                                                            settings)):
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


def _predictions_as_forest_grows(params: dict, sizes: list, seed: int, X_fit, y_fit, X_validate) -> list:
    """Predictions of ``X_validate`` by the forest of ``params`` at each of ``sizes``
    (ascending tree counts).  Warm start adds trees to the smaller forest, and a
    seeded forest's first trees are those of the same forest with fewer trees, so
    each forest is the one a fresh fit at its size makes."""
    model = forest({**params, "n_estimators": sizes[0]}, seed).set_params(warm_start=True)
    predicted = []
    for size in sizes:
        predicted.append(model.set_params(n_estimators=size).fit(X_fit, y_fit).predict(X_validate))
    return predicted


def grid_search(df: pd.DataFrame, target: str, features, folds: list,
                settings: LearningSettings) -> GridSearch:
    """Every point of ``settings.grid`` scored by cross validation on ``folds``, which
    must partition the rows.  What GridSearchCV selects, to the bit, for less work:
    the points that differ only in ``n_estimators`` share one growing forest per fold."""
    candidates = list(ParameterGrid(settings.grid))
    groups: dict = {}  # the parameters besides n_estimators -> [(size, candidate index)]
    for index, params in enumerate(candidates):
        others = tuple(sorted((k, v) for k, v in params.items() if k != "n_estimators"))
        groups.setdefault(others, []).append((tree_count(params), index))
    X, y = df[list(features)], df[target].to_numpy(dtype=float)
    tasks = [(others, sorted({size for size, _ in members}), fit, validate)
             for others, members in groups.items() for fit, validate in folds]
    results = joblib.Parallel(n_jobs=settings.n_jobs)(
        joblib.delayed(_predictions_as_forest_grows)(
            dict(others), sizes, settings.seed, X.iloc[fit], y[fit], X.iloc[validate])
        for others, sizes, fit, validate in tasks)
    predicted = np.full((len(candidates), len(df)), np.nan)
    for (others, sizes, _, validate), per_size in zip(tasks, results):
        for size, index in groups[others]:
            predicted[index, validate] = per_size[sizes.index(size)]
    if np.isnan(predicted).any():
        raise ValueError("the search's folds must predict every row exactly once")
    r2 = np.array([fold_scores(y, row, folds)["r2"] for row in predicted])
    mean_r2 = np.average(r2, axis=1)
    best = int(np.argmax(mean_r2))
    return GridSearch(candidates=candidates, mean_r2=mean_r2, best=best,
                      best_out_of_fold=predicted[best])


def train_and_score(train_df: pd.DataFrame, target: str, protocol: str,
                    settings: LearningSettings | None = None,
                    feature_set: str = DEFAULT_FEATURE_SET) -> TrainedModel:
    """Grid-search, score and refit a Random Forest for ``target`` under ``protocol``.

    Parameters
    ----------
    train_df : DataFrame
        Checkpoint rows of the training runs: ``run``, the features, the target
        column (or its source, see ``add_targets``) and ``time_to_failure`` (s)
        when only the rows until failure are learnt.
    target : str
        A key of ``quantities.ALL_TARGETS``.
    protocol : str
        ``"random"`` (the paper's row-wise split) or ``"grouped"`` (runs kept whole).
    settings : LearningSettings, optional
        Hold-out share, folds, grid, seed, repeats, rows, interval coverage.
    feature_set : str
        A key of ``quantities.FEATURE_SETS``.

    Returns
    -------
    TrainedModel
        The best forest refitted on every training row; its test-set scores
        over the repeated splits, its cross-validation scores (R² as a
        fraction, MAE and MSE in the target's unit and its square) and its
        split-conformal half-width.
    """
    settings = settings or LearningSettings()
    _check_protocol(protocol)
    features = feature_list(feature_set)
    df = learning_rows(train_df, target, features, settings.rows)
    folds = {kind: cv_folds(df, kind, settings) for kind in CV_KINDS}
    search = grid_search(df, target, features, folds[_SEARCH_FOLDS[protocol]], settings)
    params = search.best_params
    test_scores, holdout = repeated_split_scores(df, target, protocol, params, features, settings)
    # the search has already predicted its own folds with the best parameters
    predicted = {_SEARCH_FOLDS[protocol]: search.best_out_of_fold}
    for kind in CV_KINDS:
        if kind not in predicted:
            predicted[kind] = out_of_fold(df, target, params, features, folds[kind], settings)
    actual = df[target].to_numpy(dtype=float)
    return TrainedModel(
        target=target, protocol=protocol, feature_set=feature_set, features=tuple(features),
        estimator=fitted(params, df, features, target, settings.seed, settings.n_jobs),
        best_params=params,
        grid_r2_spread=float(np.max(search.mean_r2) - np.median(search.mean_r2)),
        test_scores=test_scores,
        cv_scores={kind: fold_scores(actual, predicted[kind], folds[kind]) for kind in CV_KINDS},
        holdout=holdout,
        interval_halfwidth=conformal_halfwidth(actual, predicted["group_kfold"], settings.coverage),
        train_rows=len(df), train_runs=tuple(sorted(df["run"].astype(str).unique())),
        settings=settings)


# ---------------------------------------------------------------- tables of scores

def formatted_mean_std(mean: float, std: float) -> str:
    """``mean ± std`` as the tables print it."""
    return f"{mean:.3g} ± {std:.2g}"


def metrics_table(models) -> pd.DataFrame:
    """The paper's Section 3.3 table: per feature set, target and protocol, test-set
    R², MAE, MSE as mean ± std (ddof 1) over the repeated 80/20 splits."""
    rows = []
    for model in model_list(models):
        row = {"features": model.feature_set, "target": model.target, "protocol": model.protocol,
               "repeats": len(model.test_scores)}
        for name, (mean, std) in model.test_metrics.items():
            row[f"test_{name}_mean"], row[f"test_{name}_std"] = mean, std
            row[f"test {name.upper()}"] = formatted_mean_std(mean, std)
        row["train_rows"] = model.train_rows
        row["train_runs"] = len(model.train_runs)
        row["test_rows"] = int(model.test_scores.test_rows.mean())
        row["shared_runs"] = int(model.test_scores.shared_runs.max())
        row["grid_r2_spread"] = model.grid_r2_spread
        row["best_params"] = ", ".join(f"{k}={v}" for k, v in sorted(model.best_params.items()))
        rows.append(row)
    return pd.DataFrame(rows)


def cross_validation_table(models) -> pd.DataFrame:
    """Cross-validation scores of the best parameters (not the test-set scores):
    K-fold shuffled, unshuffled (scikit-learn's default) and grouped by run."""
    rows = []
    for model in model_list(models):
        for kind in CV_KINDS:
            row = {"features": model.feature_set, "target": model.target,
                   "protocol": model.protocol, "cross validation": kind,
                   "folds": len(model.cv_scores[kind]["r2"])}
            for name, (mean, std) in model.cv_metrics(kind).items():
                row[f"cv_{name}_mean"], row[f"cv_{name}_std"] = mean, std
                row[f"CV {name.upper()}"] = formatted_mean_std(mean, std)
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
    ordered by feature set, target, then protocol."""
    sets, targets, protocols = list(FEATURE_SETS), list(ALL_TARGETS), list(PROTOCOLS)
    return sorted(_flatten(models), key=lambda m: (sets.index(m.feature_set),
                                                   targets.index(m.target),
                                                   protocols.index(m.protocol)))


def _ordered_targets(names) -> list:
    return [t for t in ALL_TARGETS if t in names]


def predictions(models, df: pd.DataFrame) -> pd.DataFrame:
    """Long table of every model's predictions of ``df``'s rows: run, rock, step,
    strain, features, target, protocol, actual, predicted, lower, upper (the
    conformal band) and ``until_failure`` (the row is at or before failure)."""
    models = model_list(models)
    if not models:
        raise ValueError("no trained model given")
    check_columns(df, ["run", "time_to_failure"], "run")
    df = _with_targets(df, _ordered_targets({m.target for m in models}))
    parts = []
    for model in models:
        predicted = model.predict(df)
        part = pd.DataFrame({"run": df["run"].astype(str).to_numpy()})
        for column in ("rock", "step", "strain"):
            if column in df.columns:
                part[column] = df[column].to_numpy()
        part = part.assign(features=model.feature_set, target=model.target,
                           protocol=model.protocol, actual=df[model.target].to_numpy(dtype=float),
                           predicted=predicted, lower=predicted - model.interval_halfwidth,
                           upper=predicted + model.interval_halfwidth,
                           until_failure=until_failure(df))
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
            row = {"run": run, "rock": str(part["rock"].iloc[0]) if "rock" in part else "",
                   "features": features, "target": target, "protocol": protocol, "span": span,
                   "checkpoints": len(chosen), **metrics_of(chosen.actual, chosen.predicted),
                   "coverage": float(((chosen.actual >= chosen.lower)
                                      & (chosen.actual <= chosen.upper)).mean())
                   if len(chosen) else float("nan")}
            rows.append(row)
    return pd.DataFrame(rows)


def verification_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Median and range of the per-run R² (never a pooled R²), per feature set,
    target, protocol and span."""
    grouped = table.groupby(["features", "target", "protocol", "span"], sort=False).r2
    return grouped.agg(runs="count", median_r2="median", min_r2="min", max_r2="max").reset_index()


def coverage_table(models, table: pd.DataFrame) -> pd.DataFrame:
    """Nominal against achieved coverage of the conformal intervals on the verification
    runs: the share of rows inside, over all runs and for the worst run."""
    halfwidth = {(m.feature_set, m.target, m.protocol): (m.interval_halfwidth, m.settings.coverage)
                 for m in model_list(models)}
    rows = []
    for (features, target, protocol, span), part in table.groupby(
            ["features", "target", "protocol", "span"], sort=False):
        width, nominal = halfwidth[(features, target, protocol)]
        weights = part.checkpoints.to_numpy(dtype=float)
        rows.append({"features": features, "target": target, "protocol": protocol, "span": span,
                     "nominal": nominal, "half_width": width,
                     "unit": ALL_TARGETS[target].unit,
                     "coverage": float(np.average(part.coverage, weights=weights)),
                     "worst_run": float(part.coverage.min())})
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- SHAP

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
    _check_finite(X, features)
    X_used = X[features]
    if len(X_used) > settings.shap_samples:
        rng = np.random.default_rng(settings.seed)
        X_used = X_used.iloc[np.sort(rng.choice(len(X_used), settings.shap_samples, replace=False))]
    shares = np.array_split(np.arange(len(X_used)), max(1, min(n_jobs, len(X_used))))
    values = joblib.Parallel(n_jobs=n_jobs)(joblib.delayed(_tree_shap)(estimator, X_used.iloc[rows])
                                            for rows in shares)
    return np.concatenate(values), X_used


def save_explanation(model: TrainedModel, values: np.ndarray, rows: pd.DataFrame, path) -> Path:
    """Write one model's SHAP values and the rows they explain, atomically."""
    with staged(path) as scratch:
        joblib.dump({"target": model.target, "features": model.feature_set, "values": values,
                     "rows": rows}, scratch)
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


def load_models(paths) -> list:
    """The models saved at ``paths``, in model_list order."""
    return model_list([load_model(path) for path in paths])


def best_params(models, target: str, protocol: str, feature_set: str = DEFAULT_FEATURE_SET) -> dict:
    """The search's best parameters of one model among ``models``."""
    for model in model_list(models):
        if (model.target, model.protocol, model.feature_set) == (target, protocol, feature_set):
            return dict(model.best_params)
    raise ValueError(f"no {feature_set!r} model of {target!r} under {protocol!r} among those given")

