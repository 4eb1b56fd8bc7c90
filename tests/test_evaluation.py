"""The baselines without pseudo-AE and the scores beside them, on runs whose answers are known."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from failcast import evaluation, learning
from failcast.learning.baselines import RockClock
from failcast.learning.conversion import causal_failure_times, in_paper_units


def run_rows(run: str, rock: str, stress, failure_time: float, packing: int = 1, kind="training"):
    """A run's checkpoints every 1000 steps (1 µs apart), with the given stresses (Pa)."""
    steps = 1000 * np.arange(1, len(stress) + 1)
    time = steps * 1e-9
    return pd.DataFrame(
        {
            "run": run,
            "rock": rock,
            "kind": kind,
            "packing": packing,
            "step": steps,
            "time": time,
            "strain": steps * 1e-7,
            "stress": np.asarray(stress, dtype=float),
            "failure_time": failure_time,
            "time_to_failure": failure_time - time,
            "rock_ucs": 100e6,
        }
    )


def test_the_rock_clock_is_the_mean_curve_of_the_rock_at_each_step():
    rows = pd.concat(
        [
            run_rows("a1", "a", [10e6, 20e6, 30e6], 3e-6),
            run_rows("a2", "a", [14e6, 26e6], 2e-6),
            run_rows("b1", "b", [50e6, 60e6, 70e6, 80e6], 4e-6),
        ]
    )
    rows = learning.add_targets(rows)
    clock = RockClock().fit(rows, "axial_stress")
    asked = pd.DataFrame(
        {"rock": ["a", "a", "a", "a", "b", "c"], "step": [1000, 2000, 3000, 5000, 2000, 2000]}
    )
    # by hand: rock a at step 1000 (10 + 14) / 2, 2000 (20 + 26) / 2, 3000 only a1: 30,
    # 5000 beyond a's last step: held at 30; rock b 60; rock c unseen: the mean of
    # both rocks' curves at 2000, (23 + 60) / 2
    assert clock.predict_rows(asked) == pytest.approx([12, 23, 30, 30, 60, 41.5])


def test_the_causal_failure_time_uses_no_later_checkpoint():
    rows = run_rows("a1", "a", [1e6] * 6, 6e-6)
    share = np.array([0.2, 0.35, 0.5, 0.66, 0.8, 0.95])
    before = causal_failure_times(rows, share)
    later_changed = share.copy()
    later_changed[3:] = 0.1  # the last three checkpoints say far more time is left
    after = causal_failure_times(rows, later_changed)
    np.testing.assert_array_equal(before[:3], after[:3])
    assert after[-1] > 1.5 * before[-1]
    # by hand: t / p at the first three checkpoints are 5, 5.714 and 6 µs; their median
    assert before[2] == pytest.approx(np.median([1e-6 / 0.2, 2e-6 / 0.35, 3e-6 / 0.5]))


def test_a_time_share_prediction_is_scored_as_time_to_failure_in_ms():
    rows = run_rows("a1", "a", [1e6] * 4, 5e-6)
    exact = rows["time"].to_numpy() / 5e-6
    assert in_paper_units("time_over_failure_time", exact, rows) == pytest.approx(
        1e3 * rows["time_to_failure"].to_numpy()
    )
    assert in_paper_units("stress_over_ucs", [0.5], rows.iloc[:1]) == pytest.approx([50.0])


def test_held_out_packings_never_train_on_the_packing_they_predict():
    rows = pd.concat(
        [
            run_rows(f"r{i}", "a" if i < 4 else "b", [1e6, 2e6], 2e-6, packing=i % 3)
            for i in range(8)
        ]
    ).reset_index(drop=True)
    splits = evaluation.protocol_splits("held-out packings", rows, folds=5)
    assert len(splits) == len(rows[["rock", "packing"]].drop_duplicates())
    for fit, test in splits:
        predicted = set(map(tuple, rows.iloc[test][["rock", "packing"]].to_numpy()))
        learnt = set(map(tuple, rows.iloc[fit][["rock", "packing"]].to_numpy()))
        assert len(predicted) == 1 and not predicted & learnt


def test_skill_is_zero_for_the_clock_and_one_for_a_perfect_prediction():
    frame = pd.concat([run_rows("t", "a", [10e6, 30e6, 20e6], 3e-6, kind="significantly modified")])
    frame = learning.add_targets(frame)
    base = {"protocol": "verification", "target": "axial_stress", "scored_as": "axial_stress"}
    common = {**base, "run": "t", "rock": "a", "kind": "significantly modified"}
    actual = frame.axial_stress.to_numpy()
    predicted = pd.concat(
        [
            pd.DataFrame(
                {**common, "learner": evaluation.CLOCK, "actual": actual, "predicted": actual + 5}
            ),
            pd.DataFrame({**common, "learner": "perfect", "actual": actual, "predicted": actual}),
            pd.DataFrame(
                {**common, "learner": "worse", "actual": actual, "predicted": actual + 10}
            ),
        ]
    )
    scores = evaluation.per_run_scores(predicted).set_index("learner").skill
    assert scores[evaluation.CLOCK] == 0.0
    assert scores["perfect"] == 1.0
    assert scores["worse"] == pytest.approx(1 - 100 / 25)
    summary = evaluation.skill_summary(evaluation.per_run_scores(predicted)).set_index("learner")
    assert summary.beats_clock.to_dict() == {evaluation.CLOCK: 0, "perfect": 1, "worse": 0}


def test_the_time_to_failure_error_is_taken_by_quarter_of_the_run_s_life():
    rows = run_rows("t", "a", [1e6] * 8, 8e-6)
    actual = 1e3 * rows.time_to_failure.to_numpy()
    # off by 1 µs (0.001 ms) in the first half of the life, exact in the second
    predicted = actual + np.where(rows.time.to_numpy() < 4e-6, 1e-3, 0.0)
    frame = rows.assign(
        protocol="verification",
        learner="forest",
        target="time_to_failure_ms",
        scored_as="time_to_failure_ms",
        actual=actual,
        predicted=predicted,
    )
    table = evaluation.horizons(frame).iloc[0]
    # 1 µs of an 8 µs life is 0.125 of t_f: t / t_f = 1/8 falls in the first quarter,
    # 2/8 and 3/8 in the second (both off), 4/8 and 5/8 in the third (both exact)
    assert table["0-25 % mean"] == pytest.approx(0.125)
    assert table["25-50 % mean"] == pytest.approx(0.125)
    assert table["50-75 % mean"] == pytest.approx(0.0)


def test_the_evaluation_takes_the_models_own_forests_and_scores_to_the_bit():
    """The paper forest under a model's protocol is that model: its test-set scores
    and its refitted forest are taken, not fitted again, and equal a fresh fit."""
    from test_learning import TINY, every_model, synthetic_runs

    training = synthetic_runs().assign(kind="training")
    verification = synthetic_runs(4, seed=1, split="verification").assign(kind="verification")
    settings = dataclasses.replace(TINY, rows="until_failure")
    models = every_model(training, settings)
    params = {target: learning.best_params(models, target) for target in learning.TARGETS}
    chosen = evaluation.learners(["paper"], params)
    by_protocol = {protocol: chosen for protocol in learning.PROTOCOLS}
    pd.testing.assert_frame_equal(
        evaluation.test_set_scores(training, by_protocol, settings, models),
        evaluation.test_set_scores(training, by_protocol, settings),
        check_exact=True,
    )
    pd.testing.assert_frame_equal(
        evaluation.predictions(training, verification, chosen, ["verification"], settings, models),
        evaluation.predictions(training, verification, chosen, ["verification"], settings),
        check_exact=True,
    )
    train = evaluation.evaluation_rows(training)
    paper = [learner for learner in chosen if learner.name == "paper forest"]
    found = [evaluation.own_model(models, p, train, settings, "grouped") for p in paper]
    grouped = [m for m in models if m.protocol == "grouped"]
    assert len(found) == len(grouped) == 2 and all(f is g for f, g in zip(found, grouped))
    baseline = next(learner for learner in chosen if learner.name == "strain forest")
    assert evaluation.own_model(models, baseline, train, settings) is None
    for other in ({"seed": 1}, {"repeats": 2}, {"test_fraction": 0.3}):
        changed = dataclasses.replace(settings, **other)
        assert evaluation.own_model(models, paper[0], train, changed) is None
    assert evaluation.own_model(models, paper[0], train.iloc[:-1], settings) is None
    # the same runs and row count, another target: a failure defined elsewhere
    relabelled = train.assign(time_to_failure_ms=train.time_to_failure_ms + 1.0)
    assert evaluation.own_model(models, paper[1], relabelled, settings) is None


def test_the_evaluation_s_forests_grown_in_two_processes_predict_as_in_one():
    """The evaluation grows all its forests together, one per process: under every
    protocol and in the test-set scores, two processes give every bit one gives."""
    from test_learning import TINY, synthetic_runs

    training = synthetic_runs().assign(kind="training")
    verification = synthetic_runs(4, seed=1, split="verification").assign(kind="verification")
    alone = dataclasses.replace(TINY, rows="until_failure")
    two = dataclasses.replace(alone, n_jobs=2)
    params = {target: {"n_estimators": 12, "min_samples_leaf": 2} for target in learning.TARGETS}
    chosen = evaluation.learners(["paper"], params)
    protocols = ["verification", "held-out runs", "leave one rock out"]
    predicted = evaluation.predictions(training, verification, chosen, protocols, two)
    assert set(predicted.protocol) == set(protocols)
    pd.testing.assert_frame_equal(
        predicted,
        evaluation.predictions(training, verification, chosen, protocols, alone),
        check_exact=True,
    )
    by_protocol = {protocol: chosen for protocol in learning.PROTOCOLS}
    pd.testing.assert_frame_equal(
        evaluation.test_set_scores(training, by_protocol, two),
        evaluation.test_set_scores(training, by_protocol, alone),
        check_exact=True,
    )
