"""What a smaller grid and one search for both protocols change, and what they save.

``failcast-bench grid`` reads a training data set (the study's
``results/<design>/dataset/training.parquet``) and, for every feature set and
target, runs the grid search under the folds of each protocol (shuffled
K-fold for the random split, K-fold grouped by run for the grouped one): on
the config's grid and on a candidate grid, timed in the same invocation.  It
reports the point each search selects, and, where the two folds' searches
select different points, the random protocol's test-set R² under each point:
what the study's one search under folds grouped by run
(``learning.SEARCH_FOLDS``) changes for the paper's protocol.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import pandas as pd
from sklearn.ensemble import RandomForestRegressor

from failcast.atomic import write_text
from failcast.learning.forests import mean_std, repeated_split_scores
from failcast.learning.rows import cv_folds, feature_list, learning_rows
from failcast.learning.search import grid_search
from failcast.learning.settings import LearningSettings
from failcast.outputs import read_parquet
from failcast.quantities import FEATURE_SETS, TARGETS

# the folds each protocol's search would run under if the two were searched apart
PROTOCOL_FOLDS = {"random": "kfold_shuffled", "grouped": "group_kfold"}


def _point(params: dict) -> str:
    return ", ".join(f"{key} {value}" for key, value in sorted(params.items()))


def _same(params: dict, other: dict) -> bool:
    """Whether two grid points make the same forest (a parameter left out takes
    scikit-learn's default)."""
    defaults = RandomForestRegressor().get_params()
    return {**defaults, **params} == {**defaults, **other}


def _timed_search(df, target, features, folds, settings):
    start = time.perf_counter()
    search = grid_search(df, target, features, folds, settings)
    return search, time.perf_counter() - start


def grid_benchmark(
    folder: Path,
    dataset: Path,
    settings: LearningSettings,
    candidate_grid: dict,
    feature_sets: tuple = tuple(FEATURE_SETS),
) -> dict:
    """The searches of every (feature set, target, protocol) on ``settings.grid`` and on
    ``candidate_grid``; writes their tables, ``searches.md`` and ``protocols.md``."""
    candidate = dataclasses.replace(settings, grid=candidate_grid)
    training = read_parquet(dataset)
    searches, protocols = [], []
    for feature_set in feature_sets:
        features = feature_list(feature_set)
        for target in TARGETS:
            df = learning_rows(training, target, features, settings.rows)
            chosen = {}
            for protocol, kind in PROTOCOL_FOLDS.items():
                folds = cv_folds(df, kind, settings)
                full, full_s = _timed_search(df, target, features, folds, settings)
                small, small_s = _timed_search(df, target, features, folds, candidate)
                chosen[protocol] = full.best_params
                print(
                    f"{feature_set}/{target} under {kind}: {full_s:.0f} s on the config's "
                    f"grid, {small_s:.0f} s on the candidate",
                    file=sys.stderr,
                    flush=True,
                )
                searches.append(
                    {
                        "features": feature_set,
                        "target": target,
                        "search folds": kind,
                        "rows": len(df),
                        "config grid's point": _point(full.best_params),
                        "candidate's point": _point(small.best_params),
                        "same point": _same(full.best_params, small.best_params),
                        "config grid CV R²": float(full.mean_r2[full.best]),
                        "candidate CV R²": float(small.mean_r2[small.best]),
                        "config grid s": full_s,
                        "candidate s": small_s,
                        "time ratio": small_s / full_s,
                    }
                )
            row = {
                "features": feature_set,
                "target": target,
                "random search's point": _point(chosen["random"]),
                "grouped search's point": _point(chosen["grouped"]),
                "same point": _same(chosen["random"], chosen["grouped"]),
            }
            if not row["same point"]:
                # what the paper's protocol scores with the grouped search's choice
                for protocol, params in chosen.items():
                    scores, _ = repeated_split_scores(
                        df, target, "random", params, features, settings
                    )
                    mean, std = mean_std(scores["r2"])
                    row[f"random test R² with the {protocol} search's point"] = (
                        f"{mean:.4f} ± {std:.4f}"
                    )
            protocols.append(row)
    folder.mkdir(parents=True, exist_ok=True)
    search_md = pd.DataFrame(searches).to_markdown(index=False, floatfmt=".4g")
    protocol_md = pd.DataFrame(protocols).fillna("").to_markdown(index=False)
    write_text(folder / "searches.md", search_md + "\n")
    write_text(folder / "protocols.md", protocol_md + "\n")
    return {
        "dataset": str(dataset),
        "config_grid": settings.grid,
        "candidate_grid": candidate_grid,
        "searches": searches,
        "protocols": protocols,
        "markdown": f"{search_md}\n\n{protocol_md}",
    }
