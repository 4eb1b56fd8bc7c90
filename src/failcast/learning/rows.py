"""The rows a forest learns from: checks, targets, hold-out splits and folds."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pandas as pd
from sklearn.model_selection import GroupKFold, GroupShuffleSplit, KFold, train_test_split

from failcast.learning.settings import CV_KINDS, ROWS, LearningSettings
from failcast.quantities import ALL_TARGETS, FEATURE_SETS, PROTOCOLS


def check_columns(df: pd.DataFrame, columns: Iterable[str], kind: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"missing {kind} column(s): {', '.join(missing)}")


def check_finite(df: pd.DataFrame, columns: Iterable[str]) -> None:
    for column in columns:
        values = pd.to_numeric(df[column], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            where = ""
            if "run" in df.columns:
                runs = sorted(set(df["run"].to_numpy()[bad].astype(str)))
                where = f" (runs: {', '.join(runs[:5])}{', ...' if len(runs) > 5 else ''})"
            raise ValueError(f"column {column!r} has {int(bad.sum())} NaN/inf value(s){where}")


def check_target(target: str) -> None:
    if target not in ALL_TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {list(ALL_TARGETS)}")


def check_protocol(protocol: str) -> None:
    if protocol not in PROTOCOLS:
        raise ValueError(f"unknown protocol {protocol!r}; choose one of {list(PROTOCOLS)}")


def feature_list(feature_set: str) -> list[str]:
    """The columns of a named feature set."""
    if feature_set not in FEATURE_SETS:
        raise ValueError(f"unknown feature set {feature_set!r}; choose one of {list(FEATURE_SETS)}")
    return list(FEATURE_SETS[feature_set])


def learning_rows(df: pd.DataFrame, target: str, features, rows: str = "all") -> pd.DataFrame:
    """The rows a forest learns from: checked, with the target, ``rows`` kept."""
    check_target(target)
    check_columns(df, ["run"], "run")
    check_columns(df, features, "feature")
    df = with_targets(df, [target])
    if target not in df.columns:
        raise ValueError(f"missing target column: {target} (add it with add_targets)")
    if rows == "until_failure":
        df = df[until_failure(df)]
    elif rows != "all":
        raise ValueError(f"rows must be one of {list(ROWS)}, not {rows!r}")
    check_finite(df, [*features, target])
    return df.reset_index(drop=True)


def until_failure(df: pd.DataFrame) -> np.ndarray:
    """Which rows are at or before their run's failure (time to failure >= 0)."""
    check_columns(df, ["time_to_failure"], "time-to-failure")
    return df["time_to_failure"].to_numpy(dtype=float) >= 0.0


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


def with_targets(df: pd.DataFrame, targets: Iterable[str]) -> pd.DataFrame:
    return df if all(t in df.columns for t in targets) else add_targets(df, targets)


def holdout_split(
    df: pd.DataFrame, protocol: str, settings: LearningSettings, seed: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (into ``df``) of the training part and of the hold-out of one split."""
    check_protocol(protocol)
    check_columns(df, ["run"], "run")
    seed = settings.seed if seed is None else seed
    positions = np.arange(len(df))
    if protocol == "random":
        if len(df) < 2 * settings.folds:
            raise ValueError(
                f"{len(df)} rows are too few for a hold-out and {settings.folds} folds"
            )
        train, test = train_test_split(
            positions, test_size=settings.test_fraction, random_state=seed, shuffle=True
        )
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
    (a key of CV_KINDS)."""
    if kind not in CV_KINDS:
        raise ValueError(f"unknown cross validation {kind!r}; choose one of {list(CV_KINDS)}")
    positions = np.arange(len(df))
    if kind != "group_kfold":
        if len(df) < settings.folds:
            raise ValueError(f"{len(df)} training rows are too few for {settings.folds} folds")
        shuffled = kind == "kfold_shuffled"
        splitter = KFold(
            n_splits=settings.folds,
            shuffle=shuffled,
            random_state=settings.seed if shuffled else None,
        )
        return list(splitter.split(positions))
    check_columns(df, ["run"], "run")
    runs = df["run"].astype(str).to_numpy()
    n_runs = len(np.unique(runs))
    if n_runs < settings.folds:
        raise ValueError(
            f"GroupKFold needs at least {settings.folds} runs for {settings.folds} "
            f"folds, the training rows hold {n_runs}"
        )
    return list(GroupKFold(n_splits=settings.folds).split(positions, groups=runs))
