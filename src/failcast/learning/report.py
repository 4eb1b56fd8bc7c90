"""Tables of the models' scores, and the models of a collection in table order."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from failcast.learning.model import TrainedModel
from failcast.learning.settings import CV_KINDS
from failcast.quantities import ALL_TARGETS, FEATURE_SETS, PROTOCOLS


def formatted_mean_std(mean: float, std: float) -> str:
    """``mean ± std`` as the tables print it."""
    return f"{mean:.3g} ± {std:.2g}"


def metrics_table(models) -> pd.DataFrame:
    """The paper's Section 3.3 table: per feature set, target and protocol, test-set
    R², MAE, MSE as mean ± std (ddof 1) over the repeated 80/20 splits."""
    rows = []
    for model in model_list(models):
        row = {
            "features": model.feature_set,
            "target": model.target,
            "protocol": model.protocol,
            "repeats": len(model.test_scores),
        }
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
            row = {
                "features": model.feature_set,
                "target": model.target,
                "protocol": model.protocol,
                "cross validation": kind,
                "folds": len(model.cv_scores[kind]["r2"]),
            }
            for name, (mean, std) in model.cv_metrics(kind).items():
                row[f"cv_{name}_mean"], row[f"cv_{name}_std"] = mean, std
                row[f"CV {name.upper()}"] = formatted_mean_std(mean, std)
            rows.append(row)
    return pd.DataFrame(rows)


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
    return sorted(
        _flatten(models),
        key=lambda m: (
            sets.index(m.feature_set),
            targets.index(m.target),
            protocols.index(m.protocol),
        ),
    )


def ordered_targets(names) -> list:
    return [t for t in ALL_TARGETS if t in names]
