"""How the verification scores move with fewer training runs or sparser checkpoints.

Part of ``snakemake tradeoff``: what the study's size buys, beside what its
numerical settings cost.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast.learning import add_targets, fitted, metrics_of, until_failure
from failcast.quantities import FEATURES, TARGETS


def learning_curve(
    training: pd.DataFrame,
    verification: pd.DataFrame,
    runs_per_rock: list[int],
    strides: list[int],
    seed: int = 0,
) -> pd.DataFrame:
    """Per-run verification R² (median, smallest, largest) of forests trained on fewer
    runs or sparser checkpoints, rows until failure, as the paper verifies run by run.

    A fixed forest (no grid search) keeps the comparison about the data alone.
    """
    training, verification = add_targets(training, TARGETS), add_targets(verification, TARGETS)
    training = training[until_failure(training)]
    verification = verification[until_failure(verification)]
    rows = []
    for count in runs_per_rock:
        kept_runs = [
            run for _, runs in training.groupby("rock").run for run in sorted(runs.unique())[:count]
        ]
        for stride in strides:
            subset = training[training.run.isin(kept_runs)]
            subset = subset[subset.groupby("run").cumcount() % stride == 0]
            row = {"runs_per_rock": count, "checkpoint_stride": stride, "rows": len(subset)}
            for target in TARGETS:
                forest = fitted(
                    {"n_estimators": 100, "min_samples_leaf": 2}, subset, FEATURES, target, seed
                )
                per_run = [
                    metrics_of(run[target], forest.predict(run[FEATURES]))["r2"]
                    for _, run in verification.groupby("run")
                ]
                row.update(
                    {
                        f"{target}_median_r2": float(np.median(per_run)),
                        f"{target}_min_r2": float(np.min(per_run)),
                        f"{target}_max_r2": float(np.max(per_run)),
                    }
                )
            rows.append(row)
    return pd.DataFrame(rows)
