"""The learning stage on synthetic checkpoint tables whose answer is known."""

from __future__ import annotations

import copy
import dataclasses
import os

import numpy as np
import pandas as pd
import pytest

from failcast import learning
from failcast.learning import LearningSettings
from failcast.quantities import FEATURES

TINY = LearningSettings(
    folds=3,
    grid={"n_estimators": [20], "max_depth": [None, 5], "min_samples_leaf": [1]},
    seed=0,
    shap_samples=300,
    n_jobs=1,
    repeats=3,
    rows="all",
)
STEP_TIME = 1e-8  # s per time step
RUN_NAMES = {"training": "train", "verification": "test"}


def synthetic_runs(
    n_runs: int = 12,
    n_checkpoints: int = 60,
    seed: int = 0,
    split: str = "training",
    kind: str = "feature",
) -> pd.DataFrame:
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
        frames.append(
            pd.DataFrame(
                {
                    "run": f"{rock}_{RUN_NAMES[split]}{r:02d}",
                    "rock": rock,
                    "split": split,
                    "step": step,
                    "time": time,
                    "strain": strain,
                    "stress": stress,
                    **columns,
                    "failure_time": failure_time,
                    "time_to_failure": failure_time - time,
                    "rock_ucs": 100e6 * (r % 4 + 1),  # known before the test
                }
            )
        )
    return learning.add_targets(pd.concat(frames, ignore_index=True), learning.TARGETS)


def every_model(data: pd.DataFrame, settings: LearningSettings) -> list:
    """Both protocols' models of every target, as the train rule makes them."""
    return [
        model
        for target in learning.TARGETS
        for model in learning.train_protocols(data, target, learning.PROTOCOLS, settings).values()
    ]


def runs_at(df: pd.DataFrame, positions) -> set:
    return set(df["run"].to_numpy()[positions])


@pytest.fixture(scope="module")
def data():
    return synthetic_runs()


@pytest.fixture(scope="module")
def models(data):
    return {
        target: {
            protocol: learning.train_and_score(data, target, protocol, TINY)
            for protocol in learning.PROTOCOLS
        }
        for target in learning.TARGETS
    }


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
    with_targets = learning.add_targets(raw, learning.TARGETS)
    np.testing.assert_allclose(with_targets["axial_stress"], raw["stress"] / 1e6)
    np.testing.assert_allclose(with_targets["time_to_failure_ms"], raw["time_to_failure"] * 1e3)
    assert "axial_stress" not in raw  # a copy, the input is left alone


# ---------------------------------------------------------------- the known answer


@pytest.mark.parametrize("protocol", learning.PROTOCOLS)
def test_a_feature_that_sets_the_target_is_learnt(models, protocol):
    model = models["axial_stress"][protocol]
    assert model.test_metrics["r2"][0] > 0.9
    assert model.cv_metrics("group_kfold")["r2"][0] > 0.9
    assert set(model.best_params) == {"n_estimators", "max_depth", "min_samples_leaf"}
    assert len(model.test_scores) == TINY.repeats
    assert all(len(model.cv_scores[kind]["r2"]) == TINY.folds for kind in learning.CV_KINDS)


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


def test_shap_values_shared_out_over_processes_are_those_of_one(models, data):
    model = models["axial_stress"]["random"]
    alone, used = learning.shap_values(model, data, TINY)
    shared, used_shared = learning.shap_values(model, data, TINY, n_jobs=3)
    np.testing.assert_array_equal(shared, alone)
    pd.testing.assert_frame_equal(used_shared, used)


# ---------------------------------------------------------------- scores


def test_repeated_split_scores_match_a_hand_computation(data, models):
    from sklearn.ensemble import RandomForestRegressor
    from sklearn.model_selection import train_test_split

    model = models["axial_stress"]["random"]
    by_hand = []
    for repeat in range(TINY.repeats):
        train, test = train_test_split(
            np.arange(len(data)), test_size=0.2, random_state=repeat, shuffle=True
        )
        train = np.sort(train)  # the split keeps rows in their order
        forest = RandomForestRegressor(**model.best_params, random_state=TINY.seed, n_jobs=1)
        forest.fit(data.iloc[train][FEATURES], data.iloc[train]["axial_stress"])
        actual = data.iloc[test]["axial_stress"].to_numpy()
        residual = actual - forest.predict(data.iloc[test][FEATURES])
        by_hand.append(1 - np.sum(residual**2) / np.sum((actual - actual.mean()) ** 2))
    row = learning.metrics_table(model).iloc[0]
    assert row.test_r2_mean == pytest.approx(sum(by_hand) / len(by_hand))
    mean = sum(by_hand) / len(by_hand)
    assert row.test_r2_std == pytest.approx(
        (sum((r - mean) ** 2 for r in by_hand) / (len(by_hand) - 1)) ** 0.5
    )
    assert row.repeats == TINY.repeats


def test_cross_validation_is_reported_apart_shuffled_unshuffled_and_grouped(data, models):
    table = learning.cross_validation_table(models)
    assert set(table["cross validation"]) == set(learning.CV_KINDS)
    assert len(table) == len(learning.TARGETS) * len(learning.PROTOCOLS) * len(learning.CV_KINDS)
    unshuffled = learning.cv_folds(data, "kfold_unshuffled", TINY)
    for _, validate in unshuffled:  # contiguous blocks of rows, as scikit-learn's default
        assert (np.diff(validate) == 1).all()
    shuffled = learning.cv_folds(data, "kfold_shuffled", TINY)
    assert not (np.diff(shuffled[0][1]) == 1).all()
    assert not set(learning.metrics_table(models).columns) & set(table.columns) - {
        "features",
        "target",
        "protocol",
    }


def test_grouped_split_keeps_runs_whole(data, models):
    train, holdout = learning.holdout_split(data, "grouped", TINY)
    assert len(train) + len(holdout) == len(data)
    assert not runs_at(data, train) & runs_at(data, holdout)
    assert len(runs_at(data, holdout)) == 3  # ceil(0.2 * 12) runs
    folds = learning.cv_folds(data, "group_kfold", TINY)
    assert len(folds) == TINY.folds
    validated = np.concatenate([val for _, val in folds])
    assert sorted(validated) == list(range(len(data)))
    for fit, val in folds:
        assert not runs_at(data, fit) & runs_at(data, val)
    for target in learning.TARGETS:
        assert (models[target]["grouped"].test_scores.shared_runs == 0).all()


def test_random_split_mixes_runs(data, models):
    train, holdout = learning.holdout_split(data, "random", TINY)
    assert len(runs_at(data, train) & runs_at(data, holdout)) == data["run"].nunique()
    assert len(holdout) == int(np.ceil(0.2 * len(data)))
    assert (models["axial_stress"]["random"].test_scores.shared_runs > 0).all()


def test_random_split_flatters_a_per_run_offset():
    """Leakage: the target is a run constant that only the run's fingerprint reveals."""
    data = synthetic_runs(kind="offset", seed=3)
    random = learning.train_and_score(data, "axial_stress", "random", TINY)
    grouped = learning.train_and_score(data, "axial_stress", "grouped", TINY)
    assert random.test_metrics["r2"][0] > 0.9
    assert grouped.test_metrics["r2"][0] < 0.3
    assert grouped.cv_metrics("group_kfold")["r2"][0] < 0.3
    assert random.cv_metrics("kfold_shuffled")["r2"][0] > 0.9
    table = learning.metrics_table([random, grouped]).set_index("protocol")
    assert table.loc["random", "test_r2_mean"] - table.loc["grouped", "test_r2_mean"] > 0.6
    assert table.loc["random", "shared_runs"] > 0 and table.loc["grouped", "shared_runs"] == 0


def test_only_rows_until_failure_are_learnt_unless_asked(data):
    settings = LearningSettings(**{**TINY.__dict__, "rows": "until_failure"})
    model = learning.train_and_score(data, "time_to_failure_ms", "grouped", settings)
    assert model.train_rows == int((data.time_to_failure >= 0).sum()) < len(data)
    assert (model.holdout.actual >= 0).all()


# ---------------------------------------------------------------- determinism and the refit


def test_training_twice_gives_identical_models(data, models):
    again = learning.train_and_score(data, "time_to_failure_ms", "grouped", TINY)
    first = models["time_to_failure_ms"]["grouped"]
    pd.testing.assert_frame_equal(again.test_scores, first.test_scores)
    np.testing.assert_array_equal(
        again.estimator.predict(data[FEATURES]), first.estimator.predict(data[FEATURES])
    )
    assert again.best_params == first.best_params
    assert again.interval_halfwidth == first.interval_halfwidth


def test_both_protocols_take_the_point_and_grouped_folds_of_one_search(data, models):
    """One search per target, under folds grouped by run, serves both protocols.  Its
    out-of-fold predictions of the best point, grown by warm start, are those of
    forests fitted afresh, so the models that take them score as the models would
    that fitted their grouped folds themselves."""
    growing = dataclasses.replace(TINY, grid={**TINY.grid, "n_estimators": [20, 10]})
    for target in learning.TARGETS:
        rows = learning.learning_rows(data, target, FEATURES, TINY.rows)
        folds = learning.cv_folds(rows, "group_kfold", TINY)
        grown = learning.search_model(data, target, growing).result
        fresh = learning.out_of_fold(rows, target, grown.best_params, FEATURES, folds, TINY)
        np.testing.assert_array_equal(grown.best_out_of_fold, fresh)
        search = learning.search_model(data, target, TINY)
        params = search.result.best_params
        for protocol in learning.PROTOCOLS:
            model = models[target][protocol]
            assert model.best_params == params
            given = learning.train_and_score(
                data, target, protocol, dataclasses.replace(TINY, n_jobs=2), search=search
            )
            pd.testing.assert_frame_equal(given.test_scores, model.test_scores)
            for kind in learning.CV_KINDS:
                np.testing.assert_array_equal(
                    given.cv_scores[kind]["r2"], model.cv_scores[kind]["r2"]
                )
            assert given.interval_halfwidth == model.interval_halfwidth


def test_one_job_s_two_protocols_equal_two_jobs_to_the_bit(data, models):
    """The train rule makes both protocols' models in one job, sharing the refit, the
    cross validation and the intervals; each equals the model made alone."""
    for target in learning.TARGETS:
        together = learning.train_protocols(data, target, learning.PROTOCOLS, TINY)
        assert list(together) == list(learning.PROTOCOLS)
        for protocol, model in together.items():
            alone = models[target][protocol]
            assert model.protocol == protocol and model.best_params == alone.best_params
            pd.testing.assert_frame_equal(model.test_scores, alone.test_scores, check_exact=True)
            pd.testing.assert_frame_equal(model.holdout, alone.holdout, check_exact=True)
            for kind in learning.CV_KINDS:
                for metric in learning.METRICS:
                    np.testing.assert_array_equal(
                        model.cv_scores[kind][metric], alone.cv_scores[kind][metric]
                    )
            np.testing.assert_array_equal(
                model.estimator.predict(data[FEATURES]), alone.estimator.predict(data[FEATURES])
            )
            assert (model.interval_halfwidth, model.scaled_interval_halfwidth) == (
                alone.interval_halfwidth,
                alone.scaled_interval_halfwidth,
            )
        random, grouped = together.values()
        assert not random.test_scores.equals(grouped.test_scores)  # the splits differ


def test_a_search_of_another_target_rows_or_settings_is_refused(data):
    """Its out-of-fold predictions are by row: rows of the same count but other
    values are refused as well as another target or grid."""
    search = learning.search_model(data, "axial_stress", TINY)
    with pytest.raises(ValueError, match="time_to_failure_ms model; rerun the search"):
        learning.train_and_score(data, "time_to_failure_ms", "grouped", TINY, search=search)
    other_grid = dataclasses.replace(TINY, grid={**TINY.grid, "max_depth": [None, 4]})
    with pytest.raises(ValueError, match="other search settings; rerun the search"):
        learning.train_and_score(data, "axial_stress", "random", other_grid, search=search)
    shifted = data.assign(vx_std=data["vx_std"] + 1.0)
    with pytest.raises(ValueError, match=f"other rows \\({len(data)}\\); rerun the search"):
        learning.train_and_score(shifted, "axial_stress", "random", TINY, search=search)
    other_repeats = dataclasses.replace(TINY, repeats=2)  # not a setting of the search
    assert learning.train_and_score(data, "axial_stress", "grouped", other_repeats, search=search)


def test_the_grid_search_selects_and_scores_as_scikit_learns_to_the_bit(data):
    """Forests that differ only in their tree count share one growing forest per fold;
    scikit-learn's GridSearchCV fits each afresh.  Their choice and scores agree."""
    from sklearn.model_selection import GridSearchCV

    rows = learning.add_targets(data, ["axial_stress"])
    settings = LearningSettings(
        folds=3,
        seed=4,
        n_jobs=2,
        grid={"n_estimators": [30, 10], "max_depth": [None, 3], "min_samples_leaf": [1, 4]},
    )
    for kind in ("kfold_shuffled", "group_kfold"):
        folds = learning.cv_folds(rows, kind, settings)
        ours = learning.grid_search(rows, "axial_stress", FEATURES, folds, settings)
        theirs = GridSearchCV(
            learning.forest({}, settings.seed),
            settings.grid,
            cv=folds,
            scoring={"r2": "r2", "mae": "neg_mean_absolute_error"},
            refit="r2",
        )
        theirs.fit(rows[FEATURES], rows["axial_stress"].to_numpy())
        assert ours.candidates == theirs.cv_results_["params"]
        np.testing.assert_array_equal(ours.mean_r2, theirs.cv_results_["mean_test_r2"])
        assert ours.best_params == theirs.best_params_
        scores = learning.fold_scores(rows["axial_stress"], ours.best_out_of_fold, folds)
        for fold in range(len(folds)):
            best = theirs.best_index_
            assert scores["r2"][fold] == theirs.cv_results_[f"split{fold}_test_r2"][best]
            assert scores["mae"][fold] == -theirs.cv_results_[f"split{fold}_test_mae"][best]


def test_a_forest_fitted_on_two_threads_predicts_bitwise_as_one_fitted_on_one(data):
    rows = learning.add_targets(data, ["axial_stress"])
    params = {"n_estimators": 200, "max_depth": None, "min_samples_leaf": 1}
    alone = learning.fitted(params, rows, FEATURES, "axial_stress", seed=0, n_jobs=1)
    threaded = learning.fitted(params, rows, FEATURES, "axial_stress", seed=0, n_jobs=2)
    for _ in range(3):  # threads finishing in another order would show in the last bits
        np.testing.assert_array_equal(
            threaded.predict(rows[FEATURES]), alone.predict(rows[FEATURES])
        )


def test_the_verification_model_is_refitted_on_every_training_row(data, models):
    from sklearn.ensemble import RandomForestRegressor

    for protocol in learning.PROTOCOLS:
        model = models["axial_stress"][protocol]
        assert model.train_rows == len(data) and len(model.train_runs) == data.run.nunique()
        refit = RandomForestRegressor(**model.best_params, random_state=TINY.seed, n_jobs=1)
        refit.fit(data[FEATURES], data["axial_stress"])
        np.testing.assert_array_equal(refit.predict(data[FEATURES]), model.predict(data))


# ---------------------------------------------------------------- verification and intervals


def test_verification_is_per_run_over_both_spans(models):
    verification = synthetic_runs(n_runs=8, seed=11, split="verification")
    predicted = learning.predictions(models, verification)
    table = learning.verify(predicted)
    expected = {
        (run, t, p, s)
        for run in verification["run"].unique()
        for t in learning.TARGETS
        for p in learning.PROTOCOLS
        for s in learning.SPANS
    }
    assert set(zip(table.run, table.target, table.protocol, table.span)) == expected
    whole = table[table.span == "whole curve"]
    assert (whole.checkpoints == 60).all()
    until = table[table.span == "until failure"]
    per_run = (verification.time_to_failure >= 0).groupby(verification.run).sum()
    assert (until.set_index("run").checkpoints.groupby(level=0).first() == per_run).all()
    assert (table[table.target == "axial_stress"].r2 > 0.8).all()
    summary = learning.verification_summary(table)
    row = summary[
        (summary.target == "axial_stress")
        & (summary.protocol == "random")
        & (summary.span == "whole curve")
    ].iloc[0]
    runs = whole[(whole.target == "axial_stress") & (whole.protocol == "random")]
    assert row.median_r2 == pytest.approx(runs.r2.median()) and row.runs == 8
    assert row.min_r2 == pytest.approx(runs.r2.min())


def test_conformal_intervals_reach_their_coverage_on_exchangeable_groups():
    """Each group (run) has its own offset, and a fingerprint feature (as neighbouring
    checkpoints of one run share their state): residuals of rows of seen runs
    understate the error on a new run; run-grouped folds do not."""
    from sklearn.model_selection import KFold, cross_val_predict

    rng = np.random.default_rng(5)

    def groups(count, start):
        frames = []
        for g in range(count):
            x = rng.uniform(0, 10, 30)
            frames.append(
                pd.DataFrame(
                    {
                        "run": f"g{start + g}",
                        "x": x,
                        "fingerprint": rng.uniform(0, 1) + rng.normal(0, 1e-3, 30),
                        "y": np.sin(x) * 5 + rng.normal(0, 3.0) + rng.normal(0, 0.3, 30),
                    }
                )
            )
        return pd.concat(frames, ignore_index=True)

    features = ["x", "fingerprint"]
    train, new = groups(40, 0), groups(300, 1000)
    settings = LearningSettings(folds=5, seed=0, coverage=0.9)
    params = {"n_estimators": 50, "min_samples_leaf": 5}
    width = learning.conformal_halfwidth(
        train.y,
        learning.out_of_fold(
            train,
            "y",
            params,
            features,
            learning.cv_folds(train, "group_kfold", settings),
            settings,
        ),
        settings.coverage,
    )
    model = learning.fitted(params, train, features, "y", 0)
    error = np.abs(new.y - model.predict(new[features]))
    assert 0.86 <= (error <= width).mean() <= 0.95
    # the same recipe on row-wise folds covers far less of a new run
    out_of_fold = cross_val_predict(
        learning.forest(params, 0),
        train[features],
        train.y,
        cv=KFold(5, shuffle=True, random_state=0),
    )
    rowwise = np.quantile(np.abs(train.y - out_of_fold), 0.9)
    assert (error <= rowwise).mean() < 0.8


def test_coverage_table_weighs_runs_by_their_rows(models):
    verification = synthetic_runs(n_runs=8, seed=11, split="verification")
    table = learning.verify(learning.predictions(models, verification))
    coverage = learning.coverage_table(models, table)
    assert set(coverage.nominal) == {TINY.coverage}
    assert ((coverage.coverage >= coverage.worst_run) & (coverage.coverage <= 1)).all()
    width = models["axial_stress"]["grouped"].interval_halfwidth
    assert width > 0
    assert set(coverage[coverage.target == "axial_stress"].half_width) >= {width}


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
    assert loaded.train_runs == model.train_runs


def test_a_model_saved_without_a_field_of_today_s_is_refused_in_one_line(tmp_path, models):
    older = copy.copy(models["axial_stress"]["grouped"])
    del older.__dict__["rows_digest"]  # as pickled before models kept their rows' digest
    path = learning.save_model(older, tmp_path / "older.joblib")
    with pytest.raises(TypeError, match=r"older failcast \(no rows_digest\); make it again"):
        learning.load_model(path)


# ---------------------------------------------------------------- errors


def test_missing_feature_column_is_named(data):
    with pytest.raises(ValueError, match="vz_std"):
        learning.train_and_score(data.drop(columns=["vz_std"]), "axial_stress", "random", TINY)


def test_missing_target_column_is_named(data):
    with pytest.raises(ValueError, match="time_to_failure"):
        learning.train_and_score(
            data.drop(columns=["time_to_failure_ms", "time_to_failure"]),
            "time_to_failure_ms",
            "grouped",
            TINY,
        )
    with pytest.raises(ValueError, match="stress"):
        learning.add_targets(data.drop(columns=["stress"]))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_feature_is_named(data, models, bad):
    broken = data.copy()
    broken.loc[17, "vy_mean"] = bad
    with pytest.raises(ValueError, match="vy_mean"):
        learning.train_and_score(broken, "axial_stress", "random", TINY)
    with pytest.raises(ValueError, match="vy_mean"):
        learning.predictions(models, broken)
    with pytest.raises(ValueError, match="vy_mean"):
        learning.shap_values(models["axial_stress"]["random"], broken)


def test_too_few_runs_for_the_grouped_protocol(data):
    two_runs = data[data["run"].isin(sorted(data["run"].unique())[:2])]
    with pytest.raises(ValueError, match="runs"):
        learning.train_and_score(two_runs, "axial_stress", "grouped", TINY)
    one_run = data[data["run"] == data["run"].iloc[0]]
    with pytest.raises(ValueError, match="runs"):
        learning.holdout_split(one_run, "grouped", TINY)


def test_unknown_names_are_refused(data):
    with pytest.raises(ValueError, match="protocol"):
        learning.train_and_score(data, "axial_stress", "stratified", TINY)
    with pytest.raises(ValueError, match="target"):
        learning.train_and_score(data, "strain", "random", TINY)
    with pytest.raises(ValueError, match="feature set"):
        learning.train_and_score(data, "axial_stress", "random", TINY, feature_set="sound")
    with pytest.raises(ValueError, match="folds"):
        LearningSettings(folds=1)
    with pytest.raises(ValueError, match="failure"):
        LearningSettings(failure="main_crack")
