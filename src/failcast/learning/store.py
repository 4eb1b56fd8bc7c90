"""Trained models and grid searches written, read back and found among others."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import joblib
import pandas as pd

from failcast.atomic import staged
from failcast.learning.model import TrainedModel
from failcast.learning.report import model_list
from failcast.learning.search import ModelSearch, rows_digest
from failcast.quantities import DEFAULT_FEATURE_SET


def _save(value, path) -> Path:
    """Write ``value`` with joblib so that ``path`` is absent, old or complete."""
    with staged(path) as scratch:
        joblib.dump(value, scratch, compress=3)
    return Path(path)


def _load(path, kind: type):
    value = joblib.load(Path(path))
    if not isinstance(value, kind):
        raise TypeError(f"{path} holds a {type(value).__name__}, not a {kind.__name__}")
    missing = [field.name for field in dataclasses.fields(kind) if not hasattr(value, field.name)]
    if missing:
        raise TypeError(
            f"{path} was written by an older failcast (no {', '.join(missing)}); make it "
            "again (snakemake --forcerun train search)"
        )
    return value


def save_model(model: TrainedModel, path) -> Path:
    """Write a trained model atomically."""
    return _save(model, path)


def load_model(path) -> TrainedModel:
    """A trained model; anything else at ``path`` is refused."""
    return _load(path, TrainedModel)


def save_search(search: ModelSearch, path) -> Path:
    """Write a grid search atomically."""
    return _save(search, path)


def load_search(path) -> ModelSearch:
    """A grid search; anything else at ``path`` is refused."""
    return _load(path, ModelSearch)


def load_models(paths) -> list:
    """The models saved at ``paths``, in model_list order."""
    return model_list([load_model(path) for path in paths])


def best_params(models, target: str, feature_set: str = DEFAULT_FEATURE_SET) -> dict:
    """The best parameters of the search of (``feature_set``, ``target``), which the
    models of both protocols among ``models`` take."""
    for model in model_list(models):
        if (model.target, model.feature_set) == (target, feature_set):
            return dict(model.best_params)
    raise ValueError(f"no {feature_set!r} model of {target!r} among those given")


def model_fitted_on(
    models, df: pd.DataFrame, target: str, features, params: dict, settings, protocol=None
) -> TrainedModel | None:
    """The model among ``models`` that is a forest of ``params`` learning ``target``
    from ``features`` of exactly the rows ``df`` (by digest), split by the seeds of
    ``settings`` (under ``protocol`` when one is named), or None.  Its refitted
    forest and its test-set scores are then what fitting again would give, to the
    bit, so the tables that score such a forest take them instead."""
    digest = rows_digest(df, list(features), target)
    same_splits = ("seed", "repeats", "test_fraction")
    for model in model_list(models):
        if (
            (model.target, model.features) == (target, tuple(features))
            and protocol in (None, model.protocol)
            and _same_params(model.best_params, params)
            and model.rows_digest == digest
            and all(getattr(model.settings, k) == getattr(settings, k) for k in same_splits)
        ):
            return model
    return None


def _same_params(ours: dict, theirs: dict) -> bool:
    """Equal values of equal types: scikit-learn reads ``max_features=1`` as one
    feature and ``1.0`` as all of them."""
    return ours.keys() == theirs.keys() and all(
        type(ours[key]) is type(theirs[key]) and ours[key] == theirs[key] for key in ours
    )
