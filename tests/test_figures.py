"""Every figure is written as a complete PNG, atomically, without a display, at its
print size with no text too small to read or cut off."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure
from matplotlib.text import Text

from failcast import figures, learning
from failcast.datafile import read_data_file
from failcast.figures.common import MIN_FONT_SIZE, PRINT_WIDTH
from failcast.simulation import pack_sample
from failcast.views import sample_views
from small_rock import SMALL_CYLINDER
from test_learning import TINY, synthetic_runs

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def training():
    return synthetic_runs(n_runs=10, n_checkpoints=40, seed=5)


@pytest.fixture(scope="module")
def models(training):
    return [
        learning.train_and_score(training, target, protocol, TINY)
        for target in learning.TARGETS
        for protocol in learning.PROTOCOLS
    ]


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
    laboratory = {"youngs_modulus": [20e9, 22e9], "ucs": [99e6, 107e6]}
    path = figures.stress_strain_figure(runs, target, "rock1: training runs", laboratory)
    assert path == target
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="stress"):
        figures.stress_strain_figure({"r": rock1.drop(columns=["stress"])}, tmp_path / "x.png", "x")


def test_curves_figure(tmp_path, training):
    two = dict(list(training.groupby("run"))[:2])
    path = figures.curves_figure(two, tmp_path / "engines.png", "one sample, two engines")
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="vy_std"):
        figures.curves_figure(
            {"e": next(iter(two.values())).drop(columns=["vy_std"])}, tmp_path / "x.png", "x"
        )


def test_feature_curves_figure(tmp_path, training):
    rock1 = training[training["rock"] == "rock1"]
    runs = {
        run: rows.assign(failure_time=rows.time + rows.time_to_failure)
        for run, rows in rock1.groupby("run")
    }
    groups = {run: "training" for run in runs}
    groups[min(runs)] = "test11, slightly modified"
    path = figures.feature_curves_figure(runs, groups, tmp_path / "features.png", "rock1")
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="failure_time"):
        unlabelled = {
            run: rows.drop(columns=["failure_time"], errors="ignore")
            for run, rows in rock1.groupby("run")
        }
        figures.feature_curves_figure(unlabelled, groups, tmp_path / "x.png", "x")


def test_predicted_vs_actual_figure(tmp_path, models, drawn):
    names = {"rock1": "Sandstone 1, Brenna", "rock2": "Sandstone 2, Mucharz"}
    path = figures.predicted_vs_actual_figure(models, tmp_path / "predicted_vs_actual.png", names)
    assert_single_png(path, tmp_path)
    legend = [text.get_text() for text in drawn[0].legends[0].get_texts()]
    assert legend[:2] == list(names.values()) and "rock3" in legend  # a rock without a name


def test_shap_figure(tmp_path, models, training):
    """Features carry their role: ours compress along z."""
    shap_by_target = {
        m.target: learning.shap_values(m, training, TINY) for m in models if m.protocol == "random"
    }
    path = figures.shap_figure(shap_by_target, tmp_path / "shap.png")
    assert_single_png(path, tmp_path)


@pytest.mark.parametrize("target", list(learning.TARGETS))
def test_verification_figure(tmp_path, models, target):
    verification = synthetic_runs(n_runs=8, n_checkpoints=40, seed=7, split="verification")
    predicted = learning.predictions([m for m in models if m.protocol == "random"], verification)
    rock1 = predicted[predicted.rock == "rock1"]
    path = figures.verification_figure(
        rock1,
        target,
        tmp_path / f"verification_{target}.png",
        "trained on 10 synthetic runs",
        test_names={"rock1_test00": "test11"},
    )
    assert_single_png(path, tmp_path)
    first = path.read_bytes()
    figures.verification_figure(
        rock1, target, path, "trained on 10 synthetic runs", test_names={"rock1_test00": "test11"}
    )
    assert_single_png(path, tmp_path)
    assert path.read_bytes() == first  # same input, same picture
    with pytest.raises(ValueError, match="lower"):
        figures.verification_figure(
            predicted.drop(columns=["lower"]), target, tmp_path / "missing.png", "x"
        )
    with pytest.raises(ValueError, match="several models"):
        figures.verification_figure(
            learning.predictions(models, verification), target, tmp_path / "mixed.png", "x"
        )


def test_moving_window_figure(tmp_path, training):
    run = training[training.run == training.run.iloc[0]]
    window = run.assign(vz_std_window=run.vz_std.rolling(2, min_periods=1).mean())
    path = figures.moving_window_figure(window, "rock1_train00", tmp_path / "moving_window.png")
    assert_single_png(path, tmp_path)
    with pytest.raises(ValueError, match="vz_std_window"):
        figures.moving_window_figure(run, "rock1_train00", tmp_path / "x.png")


def test_the_sample_views(tmp_path):
    sample = tmp_path / "sample.data"
    pack_sample(SMALL_CYLINDER, sample)
    spheres = read_data_file(sample)
    # a few bonds "broken" at their midpoints, one per 10 ns
    a, b = spheres.bonds[:5].T
    middle = (spheres.positions[a] + spheres.positions[b]) / 2
    breaks = tmp_path / "breaks.parquet"
    pd.DataFrame({"x": middle[:, 0], "y": middle[:, 1], "z": middle[:, 2]}).assign(
        time=np.arange(1, 6) * 1e-8
    ).to_parquet(breaks)
    figures_folder = tmp_path / "figures"
    figures_folder.mkdir()
    path = sample_views(sample, sample, breaks, figures_folder / "sample.png", "test rock: sample")
    assert_single_png(path, figures_folder)


@pytest.fixture(autouse=True)
def drawn(monkeypatch):
    """Every figure a test saves, checked after it: drawn at its print size, no text
    smaller than the minimum there, none cut off by the figure's edge."""
    saved = []
    savefig = Figure.savefig

    def keep(figure, *args, **kwargs):
        saved.append(figure)
        return savefig(figure, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    yield saved
    for figure in saved:
        assert figure.get_figwidth() <= PRINT_WIDTH
        for text in figure.findobj(Text):
            if text.get_visible() and text.get_text().strip():
                assert text.get_fontsize() >= MIN_FONT_SIZE, text
        figure.canvas.draw()  # at the figure's own dpi, as its frame
        drawn_extent = figure.get_tightbbox(figure.canvas.get_renderer())  # inches
        frame = figure.bbox_inches.padded(0.02)
        assert frame.contains(drawn_extent.x0, drawn_extent.y0), "cut off at the figure's edge"
        assert frame.contains(drawn_extent.x1, drawn_extent.y1), "cut off at the figure's edge"


def test_shift_figure_draws_every_shifted_parameter_at_print_width(tmp_path):
    # the study's default shifts two parameters; one column each must still fit
    rows = [
        {
            "scored_as": target,
            "parameter": parameter,
            "factor": factor,
            "learner": learner,
            "median_r2": 0.9 - abs(factor - 1.0),
            "median_skill": 0.0 if learner == "rock clock" else 0.2 - abs(factor - 1.0),
        }
        for target in learning.TARGETS
        for parameter in ("E_b", "c_b")
        for factor in (0.7, 0.85, 1.0, 1.15, 1.3)
        for learner in ("rock clock", "paper forest", "strain forest")
    ]
    path = figures.shift_figure(pd.DataFrame(rows), tmp_path / "shift.png")
    assert_single_png(path, tmp_path)
