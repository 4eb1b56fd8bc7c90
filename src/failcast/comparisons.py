"""Tables that compare choices of the learning stage, each over a training and a
verification table (one study design), plus ``across_designs`` to set several
designs' tables side by side.

- ``failure_definitions``: how the time-to-failure scores move with the
  definition of failure, and whether each definition moves when a run stops
  earlier; ``chosen_failure_definition`` applies the stated rule to it.
- ``feature_set_table`` and ``shap_table``: the feature sets under both
  protocols, with SHAP importances (axial and lateral named, with the
  paper's names beside ours).
- ``transfer``: pooled forests, pooled with rock descriptors, per-rock
  forests; absolute and dimensionless targets; random and grouped splits,
  leave one rock out, and the verification runs.

The comparison forests take the grid search's best parameters of the main
model (see each function) and are not searched again: the comparison is
about the data, and the search's cost stays once per model.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast import learning, paper
from failcast.dataset import ROCK_DESCRIPTORS
from failcast.learning import LearningSettings, metrics_of
from failcast.macro import FAILURE_DEFINITIONS
from failcast.quantities import FEATURES, PAPER_NAME, TARGETS, axis_role

TTF = "time_to_failure_ms"
EARLIER_STOP = 0.7  # of the peak: where a run is cut to see whether its failure time moves


def across_designs(tables: dict) -> pd.DataFrame:
    """Several designs' tables of one kind, one under the other, with a ``design`` column."""
    return pd.concat(
        [
            table.assign(design=design)[["design", *table.columns]]
            for design, table in tables.items()
        ],
        ignore_index=True,
    )


def _mean_std_text(values) -> str:
    return learning.formatted_mean_std(*learning.mean_std(values))


def _per_run_r2(rows: pd.DataFrame, predicted, target: str) -> pd.Series:
    frame = pd.DataFrame(
        {
            "run": rows["run"].to_numpy(),
            "actual": rows[target].to_numpy(dtype=float),
            "predicted": np.asarray(predicted, dtype=float),
        }
    )
    return frame.groupby("run").apply(
        lambda r: metrics_of(r.actual, r.predicted)["r2"], include_groups=False
    )


# ---------------------------------------------------------------- failure definitions


def relabelled(df: pd.DataFrame, definition: str) -> pd.DataFrame:
    """``df`` with ``time_to_failure`` under ``definition``; runs that never reach the
    event dropped."""
    column = f"failure_time_{definition}"
    learning.check_columns(df, [column, "time"], "failure-time")
    kept = df[np.isfinite(df[column].to_numpy(dtype=float))]
    return learning.add_targets(
        kept.assign(failure_time=kept[column], time_to_failure=kept[column] - kept["time"])
    )


def stop_dependence(df: pd.DataFrame, definition: str, stop: float = EARLIER_STOP) -> dict:
    """How ``definition`` moves when each run is cut at its first checkpoint after the
    peak below ``stop`` x peak (earlier than the study's stop): the share of runs
    whose failure time changes, the mean change in checkpoint intervals, and the
    share whose failure falls on the run's last checkpoint."""
    from failcast.macro import MacroError, failure_time

    moved, shifts, at_last = 0, [], 0
    runs = list(df.groupby("run", sort=True))
    for _, run in runs:
        run = run.sort_values("step")
        stress = run["stress"].to_numpy(dtype=float)
        peak = int(np.argmax(stress))
        interval = float(np.median(np.diff(run["time"].to_numpy(dtype=float))))
        whole = float(run[f"failure_time_{definition}"].iloc[0])
        at_last += bool(np.isclose(whole, run["time"].iloc[-1], rtol=1e-12))
        below = np.flatnonzero(stress[peak:] < stop * stress[peak])
        cut = run.iloc[: peak + int(below[0]) + 1] if len(below) else run
        try:
            earlier = failure_time(cut, definition)
        except MacroError:
            earlier = float("nan")
        if not (
            np.isfinite(whole) and np.isfinite(earlier) and np.isclose(whole, earlier, rtol=1e-12)
        ):
            moved += 1
            if np.isfinite(whole) and np.isfinite(earlier):
                shifts.append(abs(whole - earlier) / interval)
    return {
        "runs_moved_by_earlier_stop": moved / len(runs),
        "mean_move_intervals": float(np.mean(shifts)) if shifts else 0.0,
        "failure_at_last_checkpoint": at_last / len(runs),
    }


def failure_definitions(
    training: pd.DataFrame, verification: pd.DataFrame, models, settings: LearningSettings
) -> pd.DataFrame:
    """Time-to-failure scores under every failure definition and both row choices.

    Per definition: test-set R² (mean ± std over the repeated splits, random and
    grouped), the median and smallest per-run verification R² until failure
    (a forest refitted on all training rows), and ``stop_dependence``.  The
    forests take the best parameters of the ``paper`` time-to-failure search.
    """
    params = learning.best_params(models, TTF)
    rows = []
    for definition, meaning in FAILURE_DEFINITIONS.items():
        train_all, verify_all = (
            relabelled(training, definition),
            relabelled(verification, definition),
        )
        stops = stop_dependence(pd.concat([training, verification]), definition)
        for rows_choice in learning.ROWS:
            row = {
                "definition": definition,
                "rows": rows_choice,
                "runs_with_event": f"{train_all.run.nunique() + verify_all.run.nunique()} of "
                f"{training.run.nunique() + verification.run.nunique()}",
            }
            train = learning.learning_rows(train_all, TTF, FEATURES, rows_choice)
            # under the study's own definition and rows the paper models are these forests
            own = _own_models(models, train, TTF, FEATURES, params, settings)
            for protocol, model in own.items():
                if model is None:
                    scores, _ = learning.repeated_split_scores(
                        train, TTF, protocol, params, FEATURES, settings
                    )
                else:
                    scores = model.test_scores
                row[f"test R² ({protocol})"] = _mean_std_text(scores.r2)
                row[f"test_r2_{protocol}_mean"] = float(scores.r2.mean())
            refitted = _refitted(own)
            if refitted is None:
                forest = learning.fitted(
                    params, train, FEATURES, TTF, settings.seed, settings.n_jobs
                )
            else:
                forest = refitted.estimator
            checked = verify_all[learning.until_failure(verify_all)]
            per_run = _per_run_r2(checked, forest.predict(checked[FEATURES]), TTF)
            row.update(
                {
                    "verification median R² (until failure)": float(per_run.median()),
                    "verification min R²": float(per_run.min()),
                    **stops,
                    "meaning": meaning,
                }
            )
            rows.append(row)
    return pd.DataFrame(rows)


def _own_models(models, train: pd.DataFrame, target: str, features, params, settings) -> dict:
    """Protocol -> the trained model that is this forest on ``train`` (or None)."""
    return {
        protocol: learning.model_fitted_on(
            models, train, target, features, params, settings, protocol
        )
        for protocol in learning.PROTOCOLS
    }


def _refitted(own: dict):
    """A model of ``own`` (each holds the same forest refitted on every row), or None."""
    return next((model for model in own.values() if model is not None), None)


def chosen_failure_definition(table: pd.DataFrame) -> str:
    """The rule docs/learning.md states: among the definitions that place the main crack
    after the peak, are reached by every run, never move when a run stops earlier
    and never fall on a run's last checkpoint (where the stop rule ended it), the
    one with the highest grouped test-set R² (rows until failure)."""
    rows = table[
        (table.rows == "until_failure")
        & (table.definition != "peak")
        & (table.runs_moved_by_earlier_stop == 0.0)
        & (table.failure_at_last_checkpoint == 0.0)
    ]
    rows = rows[
        rows.runs_with_event.map(lambda text: text.split(" of ")[0] == text.split(" of ")[1])
    ]
    if not len(rows):
        raise ValueError(
            "no failure definition is reached by every run and independent of the stop"
        )
    return str(rows.sort_values("test_r2_grouped_mean", ascending=False).definition.iloc[0])


# ---------------------------------------------------------------- feature sets and SHAP


def shap_table(explanations: dict) -> pd.DataFrame:
    """Per feature set and target, each feature's mean |SHAP| and rank, with its role
    (axial along z here) and the paper's name for it (its axial axis being y)."""
    rows = []
    for (features, target), (values, used) in explanations.items():
        importance = learning.shap_importance(values, used.columns)
        ranks = paper.SHAP_RANKS.get(target, {})
        for rank, (feature, value) in enumerate(importance.items(), start=1):
            name = PAPER_NAME.get(feature, "")
            rows.append(
                {
                    "features": features,
                    "target": target,
                    "rank": rank,
                    "feature": feature,
                    "axis": axis_role(feature),
                    "paper's name (y axial)": name,
                    "mean abs SHAP": float(value),  # no pipes: they would split a Markdown cell
                    "paper's rank": ranks.get(name, ""),
                }
            )
    return pd.DataFrame(rows)


def feature_set_table(
    metrics: pd.DataFrame, summary: pd.DataFrame, shap: pd.DataFrame
) -> pd.DataFrame:
    """The feature sets side by side: test-set R² of both protocols, the median
    per-run verification R² until failure, and the three largest SHAP features."""
    rows = []
    for _, m in metrics.iterrows():
        found = summary[
            (summary.features == m.features)
            & (summary.target == m.target)
            & (summary.protocol == m.protocol)
            & (summary.span == "until failure")
        ]
        ranked = shap[(shap.features == m.features) & (shap.target == m.target)]
        rows.append(
            {
                "features": m.features,
                "target": m.target,
                "protocol": m.protocol,
                "test R²": m["test R2"],
                "verification median R² (until failure)": float(found.median_r2.iloc[0])
                if len(found)
                else float("nan"),
                "verification min R²": float(found.min_r2.iloc[0]) if len(found) else float("nan"),
                "largest SHAP (axis)": ", ".join(
                    f"{r.feature} ({r.axis})" for r in ranked.head(3).itertuples()
                ),
            }
        )
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- transfer

TRANSFER_VARIANTS = {
    "pooled": FEATURES,
    "pooled + rock descriptors": [*FEATURES, *ROCK_DESCRIPTORS],
    "per rock": FEATURES,
}
TARGET_KINDS = {
    "absolute": list(TARGETS),
    "dimensionless": ["stress_over_ucs", "time_over_failure_time"],
}
ABSOLUTE_OF = {"stress_over_ucs": "axial_stress", "time_over_failure_time": TTF}


def absolute(target: str, predicted, rows: pd.DataFrame) -> np.ndarray:
    """A dimensionless prediction in the absolute target's unit, from what is known
    at the checkpoint: σ = (σ/UCS) x the rock's laboratory UCS; TtF = t (1/(t/t_f) - 1)."""
    predicted = np.asarray(predicted, dtype=float)
    if target == "stress_over_ucs":
        return predicted * rows["rock_ucs"].to_numpy(dtype=float) * TARGETS["axial_stress"].scale
    if target == "time_over_failure_time":
        time = rows["time"].to_numpy(dtype=float)
        return time * (1.0 / np.maximum(predicted, 1e-6) - 1.0) * TARGETS[TTF].scale
    return predicted


def held_out_predictions(
    variant: str,
    df: pd.DataFrame,
    target: str,
    params: dict,
    splits: list,
    settings: LearningSettings,
) -> list:
    """For each (fit, predict) position pair into ``df``, the predictions of the
    ``predict`` rows by the variant's forest(s) fitted on the ``fit`` rows; per
    rock, each rock's rows by a forest of that rock's ``fit`` rows alone."""
    rocks = df["rock"].astype(str).to_numpy()
    pairs, owners = [], []  # one forest per pair; its split's index
    for index, (fit, predict) in enumerate(splits):
        parts = (
            [(fit, predict)]
            if variant != "per rock"
            else [
                (fit[rocks[fit] == rock], predict[rocks[predict] == rock])
                for rock in sorted(set(rocks[predict]))
            ]
        )
        for own_fit, own_predict in parts:
            if not len(own_fit):
                raise ValueError(f"per-rock forest: no training row of {rocks[own_predict[0]]}")
            pairs.append((own_fit, own_predict))
            owners.append(index)
    # the splits' predict rows may overlap: each split fills its own copy
    predicted = [np.full(len(df), np.nan) for _ in splits]
    for index, (_, part), values in zip(
        owners,
        pairs,
        learning.split_predictions(df, target, params, TRANSFER_VARIANTS[variant], pairs, settings),
    ):
        predicted[index][part] = values
    return [whole[predict] for whole, (_, predict) in zip(predicted, splits)]


def leave_one_rock_out(df: pd.DataFrame) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(held-out rock, training positions, test positions): train on the other rocks."""
    rocks = df["rock"].astype(str).to_numpy()
    if len(set(rocks)) < 2:
        raise ValueError("leaving one rock out needs at least two rocks")
    return [
        (rock, np.flatnonzero(rocks != rock), np.flatnonzero(rocks == rock))
        for rock in sorted(set(rocks))
    ]


def transfer(
    training: pd.DataFrame, verification: pd.DataFrame, models, settings: LearningSettings
) -> pd.DataFrame:
    """Test-set, leave-one-rock-out and verification R² of each transfer variant and
    target, dimensionless targets also in absolute units.  Every forest takes the
    best parameters of the search of the absolute target's ``paper`` models."""
    rows = []
    for kind, targets in TARGET_KINDS.items():
        for target in targets:
            absolute_target = ABSOLUTE_OF.get(target, target)
            params = learning.best_params(models, absolute_target)
            train = learning.learning_rows(
                learning.add_targets(training),
                target,
                [*FEATURES, *ROCK_DESCRIPTORS],
                settings.rows,
            )
            train = learning.add_targets(train, [absolute_target])
            checked = learning.add_targets(verification)
            checked = checked[learning.until_failure(checked)].reset_index(drop=True)
            # the verification rows after the training rows: one frame for every forest
            both = pd.concat([train, checked], ignore_index=True)
            onto_checked = (np.arange(len(train)), len(train) + np.arange(len(checked)))
            for variant, features in TRANSFER_VARIANTS.items():
                row = {"targets": kind, "target": target, "variant": variant}
                # the pooled forest of an absolute target is the paper model
                own = (
                    dict.fromkeys(learning.PROTOCOLS)
                    if variant == "per rock"
                    else _own_models(models, train, target, features, params, settings)
                )
                for protocol, model in own.items():
                    if model is not None:
                        row[f"test R² ({protocol})"] = _mean_std_text(model.test_scores.r2)
                        continue
                    splits = [
                        learning.holdout_split(
                            train, protocol, settings, seed=settings.seed + repeat
                        )
                        for repeat in range(settings.repeats)
                    ]
                    predicted = held_out_predictions(
                        variant, train, target, params, splits, settings
                    )
                    scores = [
                        metrics_of(train[target].iloc[test], values)["r2"]
                        for (_, test), values in zip(splits, predicted)
                    ]
                    row[f"test R² ({protocol})"] = _mean_std_text(scores)
                if variant != "per rock":
                    held_out = leave_one_rock_out(train)
                    predicted = held_out_predictions(
                        variant,
                        train,
                        target,
                        params,
                        [(fit, test) for _, fit, test in held_out],
                        settings,
                    )
                    r2 = {
                        rock: metrics_of(train[target].iloc[test], values)["r2"]
                        for (rock, _, test), values in zip(held_out, predicted)
                    }
                    row["leave one rock out R² (mean)"] = float(np.mean(list(r2.values())))
                    row["leave one rock out R² per rock"] = ", ".join(
                        f"{rock} {value:.2f}" for rock, value in r2.items()
                    )
                refitted = _refitted(own)
                if refitted is None:
                    (predicted,) = held_out_predictions(
                        variant, both, target, params, [onto_checked], settings
                    )
                else:
                    predicted = refitted.predict(checked)
                row["verification median R² (until failure)"] = float(
                    _per_run_r2(checked, predicted, target).median()
                )
                if kind == "dimensionless":
                    row[f"verification median R² of {absolute_target}"] = float(
                        _per_run_r2(
                            checked, absolute(target, predicted, checked), absolute_target
                        ).median()
                    )
                rows.append(row)
    return pd.DataFrame(rows)
