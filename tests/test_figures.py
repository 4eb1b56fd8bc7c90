"""Every figure is written as a complete PNG, atomically, without a display."""

from __future__ import annotations

import os

import pytest

from failcast import figures, learning
from test_learning import TINY, synthetic_runs

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def training():
    return synthetic_runs(n_runs=10, n_checkpoints=40, seed=5)


@pytest.fixture(scope="module")
def models(training):
    return [learning.train_and_score(training, target, protocol, TINY)
            for target in learning.TARGETS for protocol in learning.PROTOCOLS]


def assert_single_png(path, folder):
    assert path.exists() and path.stat().st_size > 1000
    assert path.read_bytes()[:8] == PNG_SIGNATURE
    assert sorted(p.name for p in folder.iterdir()) == [path.name]  # no temporary file left
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask  # not mkstemp's private 0600


def test_stress_strain_figure(tmp_path, training):
    rock1 = training[training["rock"] == "rock1"]
    runs = {run: rows for run, rows in rock1.groupby("run")}
    target = tmp_path / "stress_strain_rock1.png"
    path = figures.stress_strain_figure(runs, target, "rock1: training runs")
    assert path == target
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="stress"):
        figures.stress_strain_figure({"r": rock1.drop(columns=["stress"])}, tmp_path / "x.png", "x")


def test_curves_figure(tmp_path, training):
    two = dict(list(training.groupby("run"))[:2])
    path = figures.curves_figure(two, tmp_path / "engines.png", "one sample, two engines")
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="vy_std"):
        figures.curves_figure({"e": next(iter(two.values())).drop(columns=["vy_std"])},
                             tmp_path / "x.png", "x")


def test_predicted_vs_actual_figure(tmp_path, models):
    path = figures.predicted_vs_actual_figure(models, tmp_path / "predicted_vs_actual.png")
    assert_single_png(path, tmp_path)


def test_shap_figure(tmp_path, models, training):
    """Features carry their role: ours compress along z."""
    shap_by_target = {m.target: learning.shap_values(m, training, TINY)
                      for m in models if m.protocol == "random"}
    path = figures.shap_figure(shap_by_target, tmp_path / "shap.png")
    assert_single_png(path, tmp_path)


@pytest.mark.parametrize("target", list(learning.TARGETS))
def test_verification_figure(tmp_path, models, target):
    verification = synthetic_runs(n_runs=8, n_checkpoints=40, seed=7, split="verification")
    predicted = learning.predictions([m for m in models if m.protocol == "random"], verification)
    path = figures.verification_figure(predicted, target, tmp_path / f"verification_{target}.png",
                                       "trained on 10 synthetic runs")
    assert_single_png(path, tmp_path)
    first = path.read_bytes()
    figures.verification_figure(predicted, target, path, "trained on 10 synthetic runs")
    assert_single_png(path, tmp_path)
    assert path.read_bytes() == first  # same input, same picture
    with pytest.raises(ValueError, match="lower"):
        figures.verification_figure(predicted.drop(columns=["lower"]), target,
                                    tmp_path / "missing.png", "x")
    with pytest.raises(ValueError, match="several models"):
        figures.verification_figure(learning.predictions(models, verification), target,
                                    tmp_path / "mixed.png", "x")


def test_moving_window_figure(tmp_path, training):
    run = training[training.run == training.run.iloc[0]]
    window = run.assign(vz_std_window=run.vz_std.rolling(2, min_periods=1).mean())
    path = figures.moving_window_figure(window, "rock1_train00", tmp_path / "moving_window.png")
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="vz_std_window"):
        figures.moving_window_figure(run, "rock1_train00", tmp_path / "x.png")
