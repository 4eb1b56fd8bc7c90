"""Figures of the learned models: predictions against the truth, SHAP, verification runs."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.lines import Line2D

from failcast.figures.common import (
    PRINT_WIDTH,
    identity_line,
    new_figure,
    r2,
    save,
    styled,
    with_axis,
)
from failcast.learning import model_list, shap_importance
from failcast.quantities import PROTOCOLS, TARGETS

FEATURE_VALUE_CMAP = "coolwarm"


@styled
def predicted_vs_actual_figure(models, path, rock_names: Mapping[str, str] | None = None) -> Path:
    """Test-set predictions against numerical values (the first of the repeated
    splits), coloured by rock: rows = targets, columns = protocols.
    ``rock_names``: rock id -> the name in the legend (the id by default)."""
    models = model_list(models)
    if not models:
        raise ValueError("no trained model to draw")
    targets = [t for t in TARGETS if any(m.target == t for m in models)]
    protocols = [p for p in PROTOCOLS if any(m.protocol == p for m in models)]
    figure = new_figure(PRINT_WIDTH, 3.2 * len(targets) + 0.6)
    axes = figure.subplots(len(targets), len(protocols), squeeze=False)
    by_key = {(m.target, m.protocol): m for m in models}
    rocks = sorted({str(r) for m in models for r in m.holdout["rock"]})
    names = {rock: (rock_names or {}).get(rock, rock) for rock in rocks}
    palette = dict(zip(names.values(), sns.color_palette("colorblind", len(rocks))))
    for i, target in enumerate(targets):
        label = TARGETS[target].axis_label
        for j, protocol in enumerate(protocols):
            ax = axes[i][j]
            model = by_key.get((target, protocol))
            if model is None:
                ax.set_axis_off()
                continue
            holdout = model.holdout.assign(rock=model.holdout["rock"].astype(str).map(names))
            sns.scatterplot(
                holdout,
                x="actual",
                y="predicted",
                hue="rock",
                hue_order=list(palette),
                palette=palette,
                s=10,
                alpha=0.7,
                lw=0,
                legend=False,
                ax=ax,
            )
            identity_line(ax, holdout["actual"], holdout["predicted"])
            mean, std = model.test_metrics["r2"]
            ax.set_title(
                f"{TARGETS[target].label}, {protocol} split\n"
                f"split 1: R² {r2(holdout['actual'], holdout['predicted']):.3f}; "
                f"{len(model.test_scores)} splits: {mean:.3f} ± {std:.3f}"
            )
            ax.set_xlabel(f"numerical {label}")
            ax.set_ylabel(f"predicted {label}")
            ax.set_aspect("equal", adjustable="box")
    handles = [
        Line2D([], [], ls="", marker="o", color=colour, label=name)
        for name, colour in palette.items()
    ]
    handles.append(Line2D([], [], ls="--", color="k", label="y = x"))
    figure.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 3))
    figure.suptitle("Test-set checkpoints of the first split, by rock")
    return save(figure, path)


@styled
def shap_figure(shap_by_target: Mapping[str, tuple], path) -> Path:
    """Mean |SHAP| bars (top row) and beeswarms (bottom row), one column per target.

    ``shap_by_target``: target -> ``(values, X_used)`` as ``learning.shap_values`` returns.
    Each feature is labelled axial or lateral (the project compresses along z).
    """
    if not shap_by_target:
        raise ValueError("no SHAP values to draw")
    targets = list(shap_by_target)
    figure = new_figure(PRINT_WIDTH, 9.0)
    axes = figure.subplots(2, len(targets), squeeze=False)
    for j, target in enumerate(targets):
        values, X_used = shap_by_target[target]
        values = np.asarray(values, dtype=float)
        names = list(X_used.columns)
        importance = shap_importance(values, names)
        order = list(importance.index)  # most important first
        unit = TARGETS[target].unit if target in TARGETS else ""
        label = TARGETS[target].label if target in TARGETS else target

        bars = axes[0][j]
        positions = np.arange(len(order))[::-1]  # most important on top
        bars.barh(positions, importance.to_numpy(), color="C0")
        bars.set_yticks(positions, [with_axis(name) for name in order])
        bars.set_xlabel(f"mean |SHAP value| ({unit})" if unit else "mean |SHAP value|")
        bars.set_title(f"{label}: importance")

        _beeswarm(axes[1][j], values, X_used, order, seed=j)
        axes[1][j].set_xlabel(f"SHAP value ({unit})" if unit else "SHAP value")
        axes[1][j].set_title(f"{label}: per checkpoint")
    colourbar = figure.colorbar(
        ScalarMappable(norm=Normalize(0, 1), cmap=FEATURE_VALUE_CMAP),
        ax=[axes[1][j] for j in range(len(targets))],
        shrink=0.8,
        pad=0.01,
    )
    colourbar.set_ticks([0, 1], labels=["low", "high"])
    colourbar.set_label("feature value")
    return save(figure, path)


def _beeswarm(ax, values: np.ndarray, X_used: pd.DataFrame, order: list, seed: int) -> None:
    """SHAP value per row and feature, spread vertically by local density, coloured by feature value."""
    rng = np.random.default_rng(seed)
    names = list(X_used.columns)
    for rank, name in enumerate(order):
        y0 = len(order) - 1 - rank
        shap_column = values[:, names.index(name)]
        feature = X_used[name].to_numpy(dtype=float)
        low, high = np.nanpercentile(feature, [5, 95]) if len(feature) else (0.0, 1.0)
        colour = (
            np.clip((feature - low) / (high - low), 0, 1)
            if high > low
            else np.full(len(feature), 0.5)
        )
        # vertical spread proportional to how many points share a SHAP-value bin
        bins = np.linspace(shap_column.min(), shap_column.max() + 1e-12, 41)
        which = np.clip(np.digitize(shap_column, bins) - 1, 0, len(bins) - 2)
        counts = np.bincount(which, minlength=len(bins) - 1)
        width = 0.4 * counts[which] / max(counts.max(), 1)
        jitter = rng.uniform(-1.0, 1.0, size=len(shap_column)) * width
        ax.scatter(
            shap_column,
            y0 + jitter,
            c=colour,
            cmap=FEATURE_VALUE_CMAP,
            vmin=0,
            vmax=1,
            s=6,
            lw=0,
            alpha=0.8,
            rasterized=True,
        )
    ax.axvline(0.0, color="grey", lw=0.8)
    ax.set_yticks(np.arange(len(order))[::-1], [with_axis(name) for name in order])
    ax.set_ylim(-0.6, len(order) - 0.4)


@styled
def verification_figure(
    predicted: pd.DataFrame,
    target: str,
    path,
    title: str,
    test_names: Mapping[str, str] | None = None,
) -> Path:
    """Verification runs of ``target`` (the study draws one rock's per figure): a
    row per run, in name order (testR1 before testR2), of two panels.

    Left, predicted against numerical values with the y = x line; right, the
    numerical curve against axial strain (stress-strain for axial stress, time
    to failure for TtF) with the predictions as points and the prediction
    interval as a band.  ``predicted``: rows of ``learning.predictions`` of one
    model per target (``actual``, ``predicted``, ``lower``, ``upper``,
    ``until_failure``).  R² is per run, over the rows until failure and over
    the whole curve.  ``test_names``: run -> the paper's name of it (test11 ...).
    """
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {list(TARGETS)}")
    required = [
        "run",
        "rock",
        "strain",
        "target",
        "actual",
        "predicted",
        "lower",
        "upper",
        "until_failure",
    ]
    missing = [c for c in required if c not in predicted.columns]
    if missing:
        raise ValueError(f"missing column(s) for the verification figure: {', '.join(missing)}")
    df = predicted[predicted["target"] == target]
    if df.empty:
        raise ValueError(f"no verification prediction of {target} to draw")
    for column in ("features", "protocol"):
        if column in df.columns and df[column].nunique() > 1:
            raise ValueError(f"predictions of several models ({column}): choose one per target")
    runs = sorted(df["run"].astype(str).unique())
    label = TARGETS[target].axis_label
    figure = new_figure(PRINT_WIDTH, 3.1 * len(runs) + 0.5)
    figure.suptitle(title)
    axes = figure.subplots(len(runs), 2, squeeze=False)
    for (scatter_ax, curve_ax), run in zip(axes, runs):
        name = (test_names or {}).get(run) or run
        rows = df[df["run"].astype(str) == run]
        if "step" in rows.columns:
            rows = rows.sort_values("step", kind="stable")
        before = rows["until_failure"].to_numpy(dtype=bool)
        actual = rows["actual"].to_numpy(dtype=float)
        guess = rows["predicted"].to_numpy(dtype=float)
        strain = rows["strain"].to_numpy(dtype=float) * 100.0

        for mask, colour, what in ((before, "C0", "until failure"), (~before, "C7", "after")):
            scatter_ax.scatter(
                actual[mask], guess[mask], s=10, alpha=0.7, lw=0, color=colour, label=what
            )
        identity_line(scatter_ax, actual, guess)
        scatter_ax.set_title(
            f"{name}: R² {r2(actual[before], guess[before]):.3f} until failure\n"
            f"({r2(actual, guess):.3f} whole curve)"
        )
        scatter_ax.set_xlabel(f"numerical {label}")
        scatter_ax.set_ylabel(f"predicted {label}")
        scatter_ax.legend()

        curve_ax.fill_between(
            strain,
            rows["lower"].to_numpy(dtype=float),
            rows["upper"].to_numpy(dtype=float),
            color="C3",
            alpha=0.15,
            lw=0,
            label="prediction interval",
        )
        curve_ax.plot(strain, actual, "k-", lw=1.2, label="numerical")
        curve_ax.scatter(strain, guess, s=10, color="C3", lw=0, label="predicted", zorder=3)
        if (~before).any():
            curve_ax.axvline(
                strain[before][-1] if before.any() else strain[0],
                color="grey",
                lw=0.8,
                ls="--",
                label="failure",
            )
        if target == "time_to_failure_ms":
            curve_ax.axhline(0.0, color="grey", lw=0.8, ls=":")
        curve_ax.set_title(f"{name}: predictions over the curve")
        curve_ax.set_xlabel("axial strain (%)")
        curve_ax.set_ylabel(label)
        curve_ax.legend()
    return save(figure, path)
