"""The learning stage's settings and the names its tables use."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

from failcast.macro import FAILURE_DEFINITIONS
from failcast.schema import default

METRICS = ("r2", "mae", "mse")
ROWS = ("until_failure", "all")
SPANS = ("whole curve", "until failure")
CV_KINDS = ("kfold_shuffled", "kfold_unshuffled", "group_kfold")
# the cross validation of the one grid search that serves both protocols: folds
# grouped by run, as the verification runs are runs the forest has never seen
SEARCH_FOLDS = "group_kfold"
# the config's learning keys a grid search depends on besides its rows
SEARCH_KEYS = ("folds", "seed", "rows", "grid")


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
            raise ValueError(
                f"test_fraction must lie strictly between 0 and 1, not {self.test_fraction}"
            )
        if self.folds < 2:
            raise ValueError(f"folds must be at least 2, not {self.folds}")
        if self.repeats < 2:
            raise ValueError(
                f"repeats must be at least 2 (a standard deviation), not {self.repeats}"
            )
        if self.shap_samples < 1:
            raise ValueError(f"shap_samples must be positive, not {self.shap_samples}")
        if not 0.0 < self.coverage < 1.0:
            raise ValueError(f"coverage must lie strictly between 0 and 1, not {self.coverage}")
        if self.failure not in FAILURE_DEFINITIONS:
            raise ValueError(
                f"unknown failure definition {self.failure!r}; choose one of "
                f"{list(FAILURE_DEFINITIONS)}"
            )
        if self.rows not in ROWS:
            raise ValueError(f"rows must be one of {list(ROWS)}, not {self.rows!r}")
        unknown = sorted(
            set(self.grid)
            - {"n_estimators", "max_depth", "min_samples_leaf", "max_features", "min_samples_split"}
        )
        if unknown:
            raise ValueError(
                f"grid names parameters a random forest search does not take: {unknown}"
            )
