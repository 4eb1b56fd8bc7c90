"""The learning stage on synthetic checkpoint tables whose answer is known."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pytest

from failcast import learning
from failcast.learning import LearningSettings
from failcast.quantities import FEATURES

TINY = LearningSettings(folds=3, grid={"n_estimators": [20], "max_depth": [None, 5],
                                       "min_samples_leaf": [1]}, seed=0, shap_samples=300, n_jobs=1)
STEP_TIME = 1e-8  # s per time step
RUN_NAMES = {"training": "train", "verification": "test"}


def synthetic_runs(n_runs: int = 12, n_checkpoints: int = 60, seed: int = 0,
                   split: str = "training", kind: str = "feature") -> pd.DataFrame:
    """Checkpoint tables of ``n_runs`` runs spread over four rocks.

    ``kind="feature"``: ``vx_std`` follows a stress-strain-like hump and the
    stress is 3 MPa per unit of ``vx_std`` plus small noise; the other six
    features are noise.  ``kind="offset"``: the stress is a constant per run
    (random, unrelated to anything) and ``vx_mean``/``vy_mean`` carry a run
    fingerprint, so only a model that has seen the run can predict it.
    """
    rng = np.random.default_rng(seed)
    frames = []
    for r in range(n_runs):
        rock = f"rock{r % 4 + 1}"
        step = np.arange(n_checkpoints) * 1000
        time = step * STEP_TIME
        strain = np.linspace(0.0, 0.008, n_checkpoints)
        peak_strain = rng.uniform(0.004, 0.006)
        hump = (strain / peak_strain) * np.exp(1.0 - strain / peak_strain)
        columns = {name: rng.normal(0.0, 1.0, n_checkpoints) for name in FEATURES}
        columns["bonds"] = rng.uniform(0.0, 1.0, n_checkpoints)
        if kind == "feature":
            columns["vx_std"] = rng.uniform(20.0, 40.0) * hump + rng.normal(0, 0.3, n_checkpoints)
            stress = 3e6 * columns["vx_std"] + rng.normal(0.0, 0.5e6, n_checkpoints)
        elif kind == "offset":
            columns["vx_mean"] = rng.uniform(-5, 5) + rng.normal(0, 0.01, n_checkpoints)
            columns["vy_mean"] = rng.uniform(-5, 5) + rng.normal(0, 0.01, n_checkpoints)
            stress = rng.normal(100e6, 30e6) + rng.normal(0.0, 1e6, n_checkpoints)
        else:
            raise ValueError(kind)
        failure_time = time[int(np.argmax(hump))] + STEP_TIME * 1000
        frames.append(pd.DataFrame({
            "run": f"{rock}_{RUN_NAMES[split]}{r:02d}", "rock": rock, "split": split,
            "step": step, "time": time, "strain": strain, "stress": stress, **columns,
            "time_to_failure": failure_time - time}))
    return learning.add_targets(pd.concat(frames, ignore_index=True))


def runs_at(df: pd.DataFrame, positions) -> set:
    return set(df["run"].to_numpy()[positions])


@pytest.fixture(scope="module")
def data():
    return synthetic_runs()


@pytest.fixture(scope="module")
def models(data):
    return {target: {protocol: learning.train_and_score(data, target, protocol, TINY)
                     for protocol in learning.PROTOCOLS}
            for target in learning.TARGETS}


# ---------------------------------------------------------------- targets and schema

def test_the_deck_prints_the_checkpoint_columns_the_features_come_from():
    from failcast.deck import TEMPLATE_DIR
    from failcast.quantities import CHECKPOINT_COLUMNS

    deck = (TEMPLATE_DIR / "compression.in").read_text()
    printed = deck.split('title "', 1)[1].split('"', 1)[0].split()
    assert printed == CHECKPOINT_COLUMNS
    assert set(FEATURES) <= set(printed)


def test_targets_are_in_the_papers_units(data):
    raw = data.drop(columns=list(learning.TARGETS))
    with_targets = learning.add_targets(raw)
    np.testing.assert_allclose(with_targets["axial_stress"], raw["stress"] / 1e6)
    np.testing.assert_allclose(with_targets["time_to_failure_ms"], raw["time_to_failure"] * 1e3)
    assert "axial_stress" not in raw  # a copy, the input is left alone


# ---------------------------------------------------------------- the known answer

@pytest.mark.parametrize("protocol", learning.PROTOCOLS)
def test_a_feature_that_sets_the_target_is_learnt(models, protocol):
    model = models["axial_stress"][protocol]
    assert model.holdout_metrics["r2"] > 0.9
    assert model.cv_metrics["r2"][0] > 0.9
    assert set(model.best_params) == {"n_estimators", "max_depth", "min_samples_leaf"}
    assert len(model.cv_scores["r2"]) == TINY.folds


def test_shap_puts_the_determining_feature_first(models, data):
    model = models["axial_stress"]["random"]
    values, used = learning.shap_values(model, data, TINY)
    assert values.shape == (TINY.shap_samples, len(FEATURES))
    assert list(used.columns) == FEATURES
    assert used.index.is_monotonic_increasing
    # SHAP values add up to the prediction
    base = model.estimator.predict(used).mean() - values.sum(axis=1).mean()
    np.testing.assert_allclose(values.sum(axis=1) + base, model.estimator.predict(used), atol=1e-6)
    importance = learning.shap_importance(values, used.columns)
    assert importance.index[0] == "vx_std"
    assert importance.iloc[0] > 5 * importance.iloc[1]
    assert importance.is_monotonic_decreasing


# ---------------------------------------------------------------- the splits

def test_grouped_split_keeps_runs_whole(data, models):
    train, holdout = learning.holdout_split(data, "grouped", TINY)
    assert len(train) + len(holdout) == len(data)
    assert not runs_at(data, train) & runs_at(data, holdout)
    assert len(runs_at(data, holdout)) == 3  # ceil(0.2 * 12) runs
    training_part = data.iloc[train].reset_index(drop=True)
    folds = learning.cv_folds(training_part, "grouped", TINY)
    assert len(folds) == TINY.folds
    validated = np.concatenate([val for _, val in folds])
    assert sorted(validated) == list(range(len(training_part)))
    for fit, val in folds:
        assert not runs_at(training_part, fit) & runs_at(training_part, val)
    for target in learning.TARGETS:
        model = models[target]["grouped"]
        assert not set(model.train_runs) & set(model.holdout_runs)
        assert set(model.holdout["run"]) == set(model.holdout_runs)


def test_random_split_mixes_runs(data, models):
    train, holdout = learning.holdout_split(data, "random", TINY)
    assert len(runs_at(data, train) & runs_at(data, holdout)) == data["run"].nunique()
    assert len(holdout) == int(np.ceil(0.2 * len(data)))
    training_part = data.iloc[train].reset_index(drop=True)
    for fit, val in learning.cv_folds(training_part, "random", TINY):
        assert runs_at(training_part, fit) & runs_at(training_part, val)
    model = models["axial_stress"]["random"]
    assert set(model.train_runs) & set(model.holdout_runs)


def test_random_split_flatters_a_per_run_offset():
    """Leakage: the target is a run constant that only the run's fingerprint reveals."""
    data = synthetic_runs(kind="offset", seed=3)
    random = learning.train_and_score(data, "axial_stress", "random", TINY)
    grouped = learning.train_and_score(data, "axial_stress", "grouped", TINY)
    assert random.holdout_metrics["r2"] > 0.9
    assert random.cv_metrics["r2"][0] > 0.9
    assert grouped.holdout_metrics["r2"] < 0.3
    assert grouped.cv_metrics["r2"][0] < 0.3
    table = learning.metrics_table([random, grouped]).set_index("protocol")
    assert table.loc["random", "cv_r2_mean"] - table.loc["grouped", "cv_r2_mean"] > 0.6
    assert table.loc["random", "shared_runs"] > 0 and table.loc["grouped", "shared_runs"] == 0


# ---------------------------------------------------------------- determinism and tables

def test_training_twice_gives_identical_models(data, models):
    again = learning.train_and_score(data, "time_to_failure_ms", "grouped", TINY)
    first = models["time_to_failure_ms"]["grouped"]
    np.testing.assert_array_equal(again.holdout["predicted"], first.holdout["predicted"])
    np.testing.assert_array_equal(again.estimator.predict(data[FEATURES]),
                                  first.estimator.predict(data[FEATURES]))
    for name in learning.METRICS:
        np.testing.assert_array_equal(again.cv_scores[name], first.cv_scores[name])
    assert again.best_params == first.best_params
    assert again.holdout_runs == first.holdout_runs


def test_cv_scores_are_those_of_the_folds(data, models):
    from sklearn.base import clone
    from sklearn.metrics import mean_absolute_error, r2_score

    model = models["axial_stress"]["grouped"]
    train, _ = learning.holdout_split(data, "grouped", TINY)
    part = data.iloc[train].reset_index(drop=True)
    fit, val = learning.cv_folds(part, "grouped", TINY)[0]
    forest = clone(model.estimator).fit(part.loc[fit, FEATURES], part.loc[fit, "axial_stress"])
    predicted = forest.predict(part.loc[val, FEATURES])
    assert model.cv_scores["r2"][0] == pytest.approx(r2_score(part.loc[val, "axial_stress"], predicted))
    assert model.cv_scores["mae"][0] == pytest.approx(
        mean_absolute_error(part.loc[val, "axial_stress"], predicted))
    assert (model.cv_scores["mae"] > 0).all() and (model.cv_scores["mse"] > 0).all()


def test_metrics_table_has_a_row_per_target_and_protocol(models):
    table = learning.metrics_table(models)
    assert list(zip(table.target, table.protocol)) == [
        (t, p) for t in learning.TARGETS for p in learning.PROTOCOLS]
    numeric = [f"{kind}_{m}" for m in learning.METRICS for kind in ("holdout",)]
    numeric += [f"cv_{m}_{s}" for m in learning.METRICS for s in ("mean", "std")]
    assert np.isfinite(table[numeric].to_numpy(dtype=float)).all()
    model = models["axial_stress"]["random"]
    row = table.iloc[0]
    assert row.cv_r2_mean == pytest.approx(np.mean(model.cv_scores["r2"]))
    assert row.cv_mse_std == pytest.approx(np.std(model.cv_scores["mse"]))
    assert row.holdout_mae == pytest.approx(model.holdout_metrics["mae"])


# ---------------------------------------------------------------- verification

def test_verify_covers_every_run_target_and_protocol(models):
    verification = synthetic_runs(n_runs=8, seed=11, split="verification")
    table = learning.verify(models, verification)
    expected = {(run, t, p) for run in verification["run"].unique()
                for t in learning.TARGETS for p in learning.PROTOCOLS}
    assert set(zip(table.run, table.target, table.protocol)) == expected
    assert len(table) == len(expected)
    assert np.isfinite(table[list(learning.METRICS)].to_numpy(dtype=float)).all()
    stress = table[table.target == "axial_stress"]
    assert (stress.r2 > 0.8).all()  # the mapping from vx_std is the same in every run
    assert (table.checkpoints == 60).all()
    assert set(table.rock) == {"rock1", "rock2", "rock3", "rock4"}


def test_add_predictions_uses_the_chosen_protocol(models):
    verification = synthetic_runs(n_runs=8, seed=11, split="verification")
    for protocol in learning.PROTOCOLS:
        predicted = learning.add_predictions(models, verification, protocol=protocol)
        for target in learning.TARGETS:
            np.testing.assert_array_equal(predicted[f"predicted_{target}"],
                                          models[target][protocol].predict(verification))
    flat = learning.add_predictions({t: models[t]["random"] for t in learning.TARGETS}, verification)
    assert {"predicted_axial_stress", "predicted_time_to_failure_ms"} <= set(flat.columns)
    assert "predicted_axial_stress" not in verification


# ---------------------------------------------------------------- persistence

def test_saved_model_loads_and_predicts_the_same(tmp_path, models, data):
    model = models["axial_stress"]["grouped"]
    path = learning.save_model(model, tmp_path / "models" / "axial_stress.joblib")
    learning.save_model(model, path)  # overwriting works too
    assert [p.name for p in path.parent.iterdir()] == ["axial_stress.joblib"]
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    loaded = learning.load_model(path)
    np.testing.assert_array_equal(loaded.predict(data), model.predict(data))
    assert loaded.holdout_runs == model.holdout_runs


# ---------------------------------------------------------------- errors

def test_missing_feature_column_is_named(data):
    with pytest.raises(ValueError, match="vz_std"):
        learning.train_and_score(data.drop(columns=["vz_std"]), "axial_stress", "random", TINY)


def test_missing_target_column_is_named(data):
    with pytest.raises(ValueError, match="time_to_failure_ms"):
        learning.train_and_score(data.drop(columns=["time_to_failure_ms"]), "time_to_failure_ms",
                                 "grouped", TINY)
    with pytest.raises(ValueError, match="stress"):
        learning.add_targets(data.drop(columns=["stress"]))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_feature_is_named(data, models, bad):
    broken = data.copy()
    broken.loc[17, "vy_mean"] = bad
    with pytest.raises(ValueError, match="vy_mean"):
        learning.train_and_score(broken, "axial_stress", "random", TINY)
    with pytest.raises(ValueError, match="vy_mean"):
        learning.verify(models, broken)
    with pytest.raises(ValueError, match="vy_mean"):
        learning.shap_values(models["axial_stress"]["random"], broken)


def test_too_few_runs_for_the_grouped_protocol(data):
    three_runs = data[data["run"].isin(sorted(data["run"].unique())[:3])]
    with pytest.raises(ValueError, match="runs"):
        learning.train_and_score(three_runs, "axial_stress", "grouped", TINY)
    with pytest.raises(ValueError, match="runs"):
        learning.cv_folds(three_runs.iloc[:100], "grouped", TINY)  # two runs, three folds
    one_run = data[data["run"] == data["run"].iloc[0]]
    with pytest.raises(ValueError, match="runs"):
        learning.holdout_split(one_run, "grouped", TINY)


def test_unknown_names_are_refused(data):
    with pytest.raises(ValueError, match="protocol"):
        learning.train_and_score(data, "axial_stress", "stratified", TINY)
    with pytest.raises(ValueError, match="target"):
        learning.train_and_score(data, "strain", "random", TINY)
    with pytest.raises(ValueError, match="folds"):
        LearningSettings(folds=1)
