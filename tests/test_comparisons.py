"""The comparison tables' pieces on synthetic data whose answer is known."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from failcast import comparisons, learning, tables
from failcast.dataset import ROCK_DESCRIPTORS
from failcast.learning import LearningSettings
from failcast.macro import DEFAULT_FAILURE, FAILURE_DEFINITIONS
from failcast.quantities import FEATURES
from test_learning import TINY, every_model, synthetic_runs

SETTINGS = LearningSettings(seed=0, n_jobs=2)


@pytest.fixture(scope="module")
def data():
    return synthetic_runs(n_runs=12, n_checkpoints=30, seed=2)


def test_leaving_one_rock_out_never_trains_on_the_held_out_rock(data):
    folds = comparisons.leave_one_rock_out(data)
    assert [rock for rock, _, _ in folds] == ["rock1", "rock2", "rock3", "rock4"]
    for rock, train, test in folds:
        assert rock not in set(data.rock.iloc[train])
        assert set(data.rock.iloc[test]) == {rock}
        assert len(train) + len(test) == len(data)
    with pytest.raises(ValueError, match="two rocks"):
        comparisons.leave_one_rock_out(data[data.rock == "rock1"])


def test_a_rock_the_forest_never_saw_is_not_predicted_from_its_own_rows():
    """The target is a rock constant that only the rock's own rows reveal (a
    fingerprint feature): leave-one-rock-out must fail where a pooled split succeeds."""
    rng = np.random.default_rng(0)
    frames = []
    for index, rock in enumerate(["rock1", "rock2", "rock3", "rock4"]):
        for run in range(3):
            frames.append(
                pd.DataFrame(
                    {
                        "run": f"{rock}_train{run}",
                        "rock": rock,
                        **{name: rng.normal(0, 1, 20) for name in comparisons.FEATURES},
                        "axial_stress": 100.0 * index + rng.normal(0, 1, 20),
                    }
                )
            )
    df = pd.concat(frames, ignore_index=True)
    df["vx_mean"] = df.rock.str[-1].astype(float) + rng.normal(0, 0.01, len(df))
    params = {"n_estimators": 20}
    halves = (np.arange(0, len(df), 2), np.arange(1, len(df), 2))
    (pooled,) = comparisons.held_out_predictions(
        "pooled", df, "axial_stress", params, [halves], SETTINGS
    )
    assert np.corrcoef(pooled, df.axial_stress.iloc[1::2])[0, 1] > 0.99
    held_out = comparisons.leave_one_rock_out(df)
    for (rock, _, test), predicted in zip(
        held_out,
        comparisons.held_out_predictions(
            "pooled",
            df,
            "axial_stress",
            params,
            [(fit, test) for _, fit, test in held_out],
            SETTINGS,
        ),
    ):
        truth = df.axial_stress.iloc[test].mean()
        if rock in ("rock1", "rock4"):  # outside the range seen: no forest extrapolates
            assert abs(predicted.mean() - truth) > 50


def test_per_rock_forests_see_only_their_rock(data):
    fit, test = np.arange(0, len(data), 2), np.arange(1, len(data), 2)
    params = {"n_estimators": 10}
    (predicted,) = comparisons.held_out_predictions(
        "per rock", data, "axial_stress", params, [(fit, test)], SETTINGS
    )
    rocks = data.rock.to_numpy()
    for rock in set(rocks):
        own = learning.fitted(
            params,
            data.iloc[fit[rocks[fit] == rock]],
            comparisons.FEATURES,
            "axial_stress",
            SETTINGS.seed,
        )
        np.testing.assert_array_equal(
            predicted[rocks[test] == rock],
            own.predict(data.iloc[test[rocks[test] == rock]][comparisons.FEATURES]),
        )
    without_rock4 = fit[rocks[fit] != "rock4"]
    with pytest.raises(ValueError, match="rock4"):
        comparisons.held_out_predictions(
            "per rock", data, "axial_stress", params, [(without_rock4, test)], SETTINGS
        )


def test_splits_whose_held_out_rows_overlap_are_each_predicted_by_their_own_forest(data):
    """Repeated splits share test rows; each split's predictions are its own forest's."""
    params = {"n_estimators": 10}
    splits = [learning.holdout_split(data, "random", SETTINGS, seed=seed) for seed in (0, 1, 2)]
    assert set(splits[0][1]) & set(splits[1][1])
    for variant in ("pooled", "per rock"):
        predicted = comparisons.held_out_predictions(
            variant, data, "axial_stress", params, splits, SETTINGS
        )
        for (fit, test), values in zip(splits, predicted):
            (alone,) = comparisons.held_out_predictions(
                variant, data, "axial_stress", params, [(fit, test)], SETTINGS
            )
            np.testing.assert_array_equal(values, alone)
        if variant == "pooled":
            fit, test = splits[1]
            direct = learning.fitted(
                params, data.iloc[fit], comparisons.FEATURES, "axial_stress", SETTINGS.seed
            )
            np.testing.assert_array_equal(
                predicted[1], direct.predict(data.iloc[test][comparisons.FEATURES])
            )


def test_dimensionless_predictions_convert_back_from_what_is_known():
    rows = pd.DataFrame({"rock_ucs": [100e6, 50e6], "time": [1e-3, 2e-3]})
    np.testing.assert_allclose(comparisons.absolute("stress_over_ucs", [0.5, 1.0], rows), [50, 50])
    # t / t_f = 0.5 at t = 1 ms: t_f = 2 ms, 1 ms to go
    np.testing.assert_allclose(
        comparisons.absolute("time_over_failure_time", [0.5, 0.8], rows), [1.0, 0.5]
    )


def test_a_failure_on_the_last_checkpoint_is_counted_and_an_earlier_stop_is_seen():
    time = np.arange(1, 21) * 1e-5
    stress = np.where(np.arange(20) <= 10, np.arange(20), 20 - 1.5 * (np.arange(20) - 10)) * 1e6
    run = pd.DataFrame(
        {
            "run": "r",
            "step": np.arange(1, 21) * 1000,
            "time": time,
            "stress": stress,
            "broken_bonds": np.r_[np.zeros(19), 100.0],
        }
    )
    from failcast.dataset import labelled

    table = labelled(run, "stress_below_80")
    legacy = comparisons.stop_dependence(table, "most_breaks")
    assert legacy["failure_at_last_checkpoint"] == 1.0
    assert legacy["runs_moved_by_earlier_stop"] == 1.0  # cut at 0.7 x peak, the burst is gone
    robust = comparisons.stop_dependence(table, "stress_below_80")
    assert robust == {
        "runs_moved_by_earlier_stop": 0.0,
        "mean_move_intervals": 0.0,
        "failure_at_last_checkpoint": 0.0,
    }


def test_tables_of_several_designs_stand_one_under_the_other():
    table = pd.DataFrame({"target": ["a"], "r2": [0.5]})
    both = comparisons.across_designs({"paper": table, "generalise": table.assign(r2=0.4)})
    assert list(both.columns) == ["design", "target", "r2"]
    assert list(both.design) == ["paper", "generalise"]


def test_the_shap_table_is_a_well_formed_markdown_table(tmp_path):
    rng = np.random.default_rng(0)
    used = pd.DataFrame(rng.normal(size=(20, len(FEATURES))), columns=FEATURES)
    explanations = {("paper", "axial_stress"): (rng.normal(size=(20, len(FEATURES))), used)}
    tables.write_table(
        comparisons.shap_table(explanations), tmp_path / "shap.md", tmp_path / "shap.csv"
    )
    rows = (tmp_path / "shap.md").read_text().splitlines()
    assert len(rows) == 2 + len(FEATURES)
    assert len({row.count("|") for row in rows}) == 1  # no cell splits in two


def study_like(n_runs: int, seed: int, split: str) -> pd.DataFrame:
    """Synthetic runs with every failure definition's time (the study's is the one
    their time to failure counts down to) and rock descriptors."""
    frame = synthetic_runs(n_runs=n_runs, n_checkpoints=30, seed=seed, split=split)
    times = {
        f"failure_time_{name}": frame.failure_time
        + (0.0 if name == DEFAULT_FAILURE else 1e-6 * (i + 1))
        for i, name in enumerate(FAILURE_DEFINITIONS)
    }
    descriptors = {name: frame.rock_ucs * (i + 1) for i, name in enumerate(ROCK_DESCRIPTORS)}
    descriptors.pop("rock_ucs")
    broken = frame.groupby("run").bonds.cumsum()  # for the definitions that count breaks
    return frame.assign(kind=split, broken_bonds=broken, **times, **descriptors)


def test_the_comparison_tables_take_the_paper_models_own_fits_to_the_bit(monkeypatch):
    """Under the study's own failure definition, and for the pooled forest of an
    absolute target, the tables score the paper models' forests: they take the
    models' scores and refits, and equal tables that fit them again."""
    settings = dataclasses.replace(TINY, rows="until_failure")
    training, verification = study_like(12, 2, "training"), study_like(4, 5, "verification")
    models = every_model(training, settings)
    strangers = [dataclasses.replace(m, rows_digest="another study's rows") for m in models]
    found = []
    lookup = learning.model_fitted_on

    def counted(*args, **kwargs):
        model = lookup(*args, **kwargs)
        found.append(model is not None)
        return model

    monkeypatch.setattr(learning, "model_fitted_on", counted)
    # taken: the study's definition's 2 protocols; each absolute target's pooled forest's 2
    for table, taken in ((comparisons.failure_definitions, 2), (comparisons.transfer, 4)):
        found.clear()
        reused = table(training, verification, models, settings)
        assert sum(found) == taken
        found.clear()
        refitted = table(training, verification, strangers, settings)
        assert found and not any(found)
        pd.testing.assert_frame_equal(reused, refitted, check_exact=True)
    ttf = "time_to_failure_ms"
    rows = learning.learning_rows(
        comparisons.relabelled(training, DEFAULT_FAILURE), ttf, FEATURES, settings.rows
    )
    params = learning.best_params(models, ttf)
    model = learning.model_fitted_on(models, rows, ttf, FEATURES, params, settings, "grouped")
    assert model is not None and (model.target, model.protocol) == (ttf, "grouped")
    assert learning.model_fitted_on(strangers, rows, ttf, FEATURES, params, settings) is None
