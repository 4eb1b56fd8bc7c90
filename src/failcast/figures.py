"""The study's figures, drawn headless (matplotlib's Agg canvas, no pyplot state).

Each function draws one figure, writes it as a PNG so that the path is either
absent, old or complete (temporary file in the same folder, then
``os.replace``) and returns the path.

- ``stress_strain_figure``: stress-strain curves of one rock (paper Figs. 2, 4, 6, 8);
- ``curves_figure``: several runs' stress and features against strain (one sample
  in several engines for the ESyS-Particle validation; one rock at several sizes);
- ``moving_window_figure``: the moving time window drawn from a real run (Fig. 9);
- ``predicted_vs_actual_figure``: test-set predictions per target and protocol (Fig. 10);
- ``shap_figure``: mean |SHAP| bars and beeswarms per target (Fig. 11);
- ``verification_figure``: the verification runs of one target, with the
  prediction interval as a band (Figs. 12, 13).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from failcast.atomic import staged
from failcast.learning import model_list, shap_importance
from failcast.quantities import AXIAL, FEATURES, PROTOCOLS, TARGETS, axis_role

DPI = 150
FEATURE_VALUE_CMAP = "coolwarm"


def _figure(width: float, height: float) -> Figure:
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _save(figure: Figure, path) -> Path:
    with staged(path) as scratch:
        figure.savefig(scratch, format="png", dpi=DPI)
    return Path(path)


def _identity_line(ax, *arrays) -> None:
    values = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return
    low, high = float(values.min()), float(values.max())
    pad = 0.03 * (high - low or 1.0)
    ax.plot([low - pad, high + pad], [low - pad, high + pad], "k--", lw=1, label="y = x")
    ax.set_xlim(low - pad, high + pad)
    ax.set_ylim(low - pad, high + pad)


def _r2(actual, predicted) -> float:
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    spread = np.sum((actual - actual.mean()) ** 2)
    return float("nan") if spread == 0 else float(1.0 - np.sum((actual - predicted) ** 2) / spread)


# ---------------------------------------------------------------- stress-strain

def stress_strain_figure(checkpoints_by_run: Mapping[str, pd.DataFrame], path, title: str) -> Path:
    """Stress (MPa) against axial strain (%) of each run, its peak marked."""
    if not checkpoints_by_run:
        raise ValueError("no run to draw")
    figure = _figure(6.5, 4.5)
    ax = figure.add_subplot()
    colours = _colours(len(checkpoints_by_run))
    for colour, run in zip(colours, sorted(checkpoints_by_run)):
        checkpoints = checkpoints_by_run[run]
        missing = [c for c in ("strain", "stress") if c not in checkpoints.columns]
        if missing:
            raise ValueError(f"run {run}: missing column(s) {', '.join(missing)}")
        strain = checkpoints["strain"].to_numpy(dtype=float) * 100.0
        stress = checkpoints["stress"].to_numpy(dtype=float) * 1e-6
        ax.plot(strain, stress, color=colour, lw=1.2, label=run)
        if len(stress):
            peak = int(np.nanargmax(stress))
            ax.plot(strain[peak], stress[peak], "o", color=colour, ms=5, mec="k", mew=0.6)
    ax.plot([], [], "o", color="grey", mec="k", mew=0.6, label="peak (UCS)")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_title(title)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2 if len(checkpoints_by_run) > 6 else 1, frameon=False)
    return _save(figure, path)


def curves_figure(checkpoints_by_run: Mapping[str, pd.DataFrame], path, title: str,
                  velocity_unit: str = "m/s") -> Path:
    """Stress (MPa) and each of the seven features against axial strain (%),
    every run in every panel; ``velocity_unit`` labels the velocity features."""
    if not checkpoints_by_run:
        raise ValueError("no run to draw")
    panels = {"stress": ("axial stress (MPa)", 1e-6),
              **{feature: (_feature_axis(feature, velocity_unit), 1.0) for feature in FEATURES}}
    figure = _figure(15.0, 7.0)
    axes = figure.subplots(2, 4).ravel()
    for colour, (run, checkpoints) in zip(_colours(len(checkpoints_by_run)),
                                          checkpoints_by_run.items()):
        missing = [c for c in ("strain", *panels) if c not in checkpoints.columns]
        if missing:
            raise ValueError(f"{run}: missing column(s) {', '.join(missing)}")
        strain = checkpoints["strain"].to_numpy(dtype=float) * 100.0
        for ax, (column, (_, scale)) in zip(axes, panels.items()):
            ax.plot(strain, checkpoints[column].to_numpy(dtype=float) * scale, color=colour,
                    lw=1.0, label=run)
    for ax, (label, _) in zip(axes, panels.values()):
        ax.set_xlabel("axial strain (%)")
        ax.set_ylabel(label)
        ax.set_xlim(left=0.0)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, frameon=False)
    figure.suptitle(title)
    return _save(figure, path)


def _feature_axis(feature: str, velocity_unit: str) -> str:
    """A feature's axis label with its unit: velocities in ``velocity_unit``, the
    broken-bond ratio without."""
    if axis_role(feature) == "-":
        return "broken-bond ratio (-)"
    return f"{_with_axis(feature)} ({velocity_unit})"


def _colours(n: int):
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return [cmap(i % cmap.N) for i in range(n)]


# ---------------------------------------------------------------- predicted vs actual

def predicted_vs_actual_figure(models, path) -> Path:
    """Test-set predictions against numerical values (the first of the repeated
    splits): rows = targets, columns = protocols."""
    models = model_list(models)
    if not models:
        raise ValueError("no trained model to draw")
    targets = [t for t in TARGETS if any(m.target == t for m in models)]
    protocols = [p for p in PROTOCOLS if any(m.protocol == p for m in models)]
    figure = _figure(4.2 * len(protocols), 4.0 * len(targets))
    axes = figure.subplots(len(targets), len(protocols), squeeze=False)
    by_key = {(m.target, m.protocol): m for m in models}
    for i, target in enumerate(targets):
        label = TARGETS[target].axis_label
        for j, protocol in enumerate(protocols):
            ax = axes[i][j]
            model = by_key.get((target, protocol))
            if model is None:
                ax.set_axis_off()
                continue
            holdout = model.holdout
            ax.scatter(holdout["actual"], holdout["predicted"], s=8, alpha=0.5, lw=0, color="C0",
                       label="test-set checkpoint (split 1)")
            _identity_line(ax, holdout["actual"], holdout["predicted"])
            mean, std = model.test_metrics["r2"]
            ax.set_title(f"{TARGETS[target].label}, {protocol} split\n"
                         f"split 1 R² = {_r2(holdout['actual'], holdout['predicted']):.3f}; "
                         f"{len(model.test_scores)} splits: {mean:.3f} ± {std:.3f}", fontsize=9)
            ax.set_xlabel(f"numerical {label}")
            ax.set_ylabel(f"predicted {label}")
            ax.set_aspect("equal", adjustable="box")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper left", frameon=False)
    return _save(figure, path)


# ---------------------------------------------------------------- SHAP

def shap_figure(shap_by_target: Mapping[str, tuple], path) -> Path:
    """Mean |SHAP| bars (top row) and beeswarms (bottom row), one column per target.

    ``shap_by_target``: target -> ``(values, X_used)`` as ``learning.shap_values`` returns.
    Each feature is labelled axial or lateral (the project compresses along z).
    """
    if not shap_by_target:
        raise ValueError("no SHAP values to draw")
    targets = list(shap_by_target)
    figure = _figure(5.2 * len(targets), 8.0)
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
        bars.set_yticks(positions, [_with_axis(name) for name in order])
        bars.set_xlabel(f"mean |SHAP value| ({unit})" if unit else "mean |SHAP value|")
        bars.set_title(f"{label}: feature importance", fontsize=10)
        bars.grid(axis="x", alpha=0.3)

        _beeswarm(axes[1][j], values, X_used, order, seed=j)
        axes[1][j].set_xlabel(f"SHAP value ({unit})" if unit else "SHAP value")
        axes[1][j].set_title(f"{label}: SHAP values per checkpoint", fontsize=10)
    colourbar = figure.colorbar(ScalarMappable(norm=Normalize(0, 1), cmap=FEATURE_VALUE_CMAP),
                                ax=[axes[1][j] for j in range(len(targets))], shrink=0.8, pad=0.01)
    colourbar.set_ticks([0, 1], labels=["low", "high"])
    colourbar.set_label("feature value")
    return _save(figure, path)


def _with_axis(feature: str) -> str:
    role = axis_role(feature)
    return feature if role == "-" else f"{feature} ({role})"


def _beeswarm(ax, values: np.ndarray, X_used: pd.DataFrame, order: list, seed: int) -> None:
    """SHAP value per row and feature, spread vertically by local density, coloured by feature value."""
    rng = np.random.default_rng(seed)
    names = list(X_used.columns)
    for rank, name in enumerate(order):
        y0 = len(order) - 1 - rank
        shap_column = values[:, names.index(name)]
        feature = X_used[name].to_numpy(dtype=float)
        low, high = np.nanpercentile(feature, [5, 95]) if len(feature) else (0.0, 1.0)
        colour = np.clip((feature - low) / (high - low), 0, 1) if high > low else np.full(len(feature), 0.5)
        # vertical spread proportional to how many points share a SHAP-value bin
        bins = np.linspace(shap_column.min(), shap_column.max() + 1e-12, 41)
        which = np.clip(np.digitize(shap_column, bins) - 1, 0, len(bins) - 2)
        counts = np.bincount(which, minlength=len(bins) - 1)
        width = 0.4 * counts[which] / max(counts.max(), 1)
        jitter = rng.uniform(-1.0, 1.0, size=len(shap_column)) * width
        ax.scatter(shap_column, y0 + jitter, c=colour, cmap=FEATURE_VALUE_CMAP, vmin=0, vmax=1,
                   s=6, lw=0, alpha=0.8, rasterized=True)
    ax.axvline(0.0, color="grey", lw=0.8)
    ax.set_yticks(np.arange(len(order))[::-1], [_with_axis(name) for name in order])
    ax.set_ylim(-0.6, len(order) - 0.4)
    ax.grid(axis="x", alpha=0.3)


# ---------------------------------------------------------------- verification

def verification_figure(predicted: pd.DataFrame, target: str, path, title: str) -> Path:
    """The verification runs of ``target``: one row per rock, two panels per run.

    For each run (in name order, so testR1 before testR2): predicted against
    numerical values with the y = x line, then the numerical curve against
    axial strain (stress-strain for axial stress, time to failure for TtF)
    with the predictions as points and the prediction interval as a band.
    ``predicted``: rows of ``learning.predictions`` of one model per target
    (``actual``, ``predicted``, ``lower``, ``upper``, ``until_failure``).
    R² is per run, over the rows until failure and over the whole curve.
    """
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {list(TARGETS)}")
    required = ["run", "rock", "strain", "target", "actual", "predicted", "lower", "upper",
                "until_failure"]
    missing = [c for c in required if c not in predicted.columns]
    if missing:
        raise ValueError(f"missing column(s) for the verification figure: {', '.join(missing)}")
    df = predicted[predicted["target"] == target]
    if df.empty:
        raise ValueError(f"no verification prediction of {target} to draw")
    for column in ("features", "protocol"):
        if column in df.columns and df[column].nunique() > 1:
            raise ValueError(f"predictions of several models ({column}): choose one per target")
    rocks = sorted(df["rock"].astype(str).unique())
    runs_by_rock = {rock: sorted(df.loc[df["rock"].astype(str) == rock, "run"].astype(str).unique())
                    for rock in rocks}
    per_rock = max(len(runs) for runs in runs_by_rock.values())
    label = TARGETS[target].axis_label
    figure = _figure(3.3 * 2 * per_rock, 2.9 * len(rocks) + 0.5)
    figure.suptitle(title, fontsize=10)
    axes = figure.subplots(len(rocks), 2 * per_rock, squeeze=False)
    for i, rock in enumerate(rocks):
        for k in range(per_rock):
            scatter_ax, curve_ax = axes[i][2 * k], axes[i][2 * k + 1]
            if k >= len(runs_by_rock[rock]):
                scatter_ax.set_axis_off()
                curve_ax.set_axis_off()
                continue
            run = runs_by_rock[rock][k]
            rows = df[df["run"].astype(str) == run]
            if "step" in rows.columns:
                rows = rows.sort_values("step", kind="stable")
            before = rows["until_failure"].to_numpy(dtype=bool)
            actual = rows["actual"].to_numpy(dtype=float)
            guess = rows["predicted"].to_numpy(dtype=float)
            strain = rows["strain"].to_numpy(dtype=float) * 100.0

            scatter_ax.scatter(actual[before], guess[before], s=8, alpha=0.6, lw=0, color="C0",
                               label="until failure")
            scatter_ax.scatter(actual[~before], guess[~before], s=8, alpha=0.6, lw=0, color="C7",
                               label="after failure")
            _identity_line(scatter_ax, actual, guess)
            scatter_ax.set_title(f"{run}: R² {_r2(actual[before], guess[before]):.3f} until "
                                 f"failure,\n{_r2(actual, guess):.3f} whole curve", fontsize=8)
            scatter_ax.set_xlabel(f"numerical {label}", fontsize=8)
            scatter_ax.set_ylabel(f"predicted {label}", fontsize=8)
            scatter_ax.grid(alpha=0.3)
            scatter_ax.legend(fontsize=6, frameon=False)

            curve_ax.fill_between(strain, rows["lower"].to_numpy(dtype=float),
                                  rows["upper"].to_numpy(dtype=float), color="C3", alpha=0.15,
                                  lw=0, label="prediction interval")
            curve_ax.plot(strain, actual, "k-", lw=1.2, label="numerical")
            curve_ax.scatter(strain, guess, s=8, color="C3", lw=0, label="predicted", zorder=3)
            if (~before).any():
                curve_ax.axvline(strain[before][-1] if before.any() else strain[0], color="grey",
                                 lw=0.8, ls="--", label="failure")
            if target == "time_to_failure_ms":
                curve_ax.axhline(0.0, color="grey", lw=0.8, ls=":")
            curve_ax.set_title(f"{run}: {TARGETS[target].label} vs strain", fontsize=8)
            curve_ax.set_xlabel("axial strain (%)", fontsize=8)
            curve_ax.set_ylabel(label, fontsize=8)
            curve_ax.grid(alpha=0.3)
            curve_ax.legend(fontsize=6, frameon=False)
    return _save(figure, path)


# ---------------------------------------------------------------- moving time window

def moving_window_figure(checkpoints: pd.DataFrame, run: str, path, windows: int = 4) -> Path:
    """The paper's Fig. 9 from a real run: its stress history with the checkpoints,
    a few windows (intervals between checkpoints) shaded, and what one row of the
    data set holds: the snapshot feature at the checkpoint, the statistic over its
    window, and the targets (stress, time to failure) at the checkpoint.

    ``checkpoints``: one run's checkpoint table (with ``vz_std`` and
    ``vz_std_window``, ``time_to_failure``).
    """
    snapshot, window = f"v{AXIAL}_std", f"v{AXIAL}_std_window"
    required = ["time", "stress", snapshot, window, "time_to_failure"]
    missing = [c for c in required if c not in checkpoints.columns]
    if missing:
        raise ValueError(f"missing column(s) for the moving-window figure: {', '.join(missing)}")
    rows = checkpoints.sort_values("time")
    time = rows["time"].to_numpy(dtype=float) * 1e3
    stress = rows["stress"].to_numpy(dtype=float) * 1e-6
    figure = _figure(8.0, 7.0)
    axes = figure.subplots(3, 1, sharex=True)
    failure = float((rows["time"] + rows["time_to_failure"]).iloc[0]) * 1e3
    peak = int(np.argmax(stress))
    # the windows shown: the last few before the peak, where a forecast matters
    shown = range(max(1, peak - windows + 1), peak + 1)
    for ax in axes:
        for k in shown:
            ax.axvspan(time[k - 1], time[k], color="C1" if k % 2 else "C2", alpha=0.15, lw=0)
        ax.axvline(failure, color="k", ls="--", lw=0.9)
        ax.grid(alpha=0.3)
    axes[0].plot(time, stress, "k-", lw=1.0)
    axes[0].plot(time, stress, "o", color="C0", ms=3, label="checkpoint (every window's end)")
    axes[0].set_ylabel("axial stress (MPa)")
    axes[0].annotate("failure (t_f)", (failure, stress.max() * 0.5), xytext=(4, 0),
                     textcoords="offset points", fontsize=8)
    axes[0].legend(fontsize=7, frameon=False, loc="upper left")
    axes[1].step(time, rows[window].to_numpy(dtype=float), where="pre", color="C3",
                 label=f"{window}: mean over the window")
    axes[1].plot(time, rows[snapshot].to_numpy(dtype=float), "o", color="C0", ms=3,
                 label=f"{snapshot}: snapshot at the checkpoint")
    axes[1].set_ylabel("axial velocity spread (m/s)")
    axes[1].legend(fontsize=7, frameon=False, loc="upper left")
    axes[2].plot(time, rows["time_to_failure"].to_numpy(dtype=float) * 1e3, "o-", color="C0",
                 ms=3, lw=0.8)
    axes[2].axhline(0.0, color="grey", lw=0.8, ls=":")
    axes[2].set_ylabel("time to failure (ms)")
    axes[2].set_xlabel("time (ms)")
    k = peak
    axes[2].annotate("one row: features of window k,\ntargets at its checkpoint",
                     (time[k], float(rows["time_to_failure"].iloc[k]) * 1e3), xytext=(-150, -5),
                     textcoords="offset points", fontsize=8, arrowprops={"arrowstyle": "->"})
    figure.suptitle(f"Moving time window, run {run} (shaded: windows {shown.start}-{shown.stop - 1})",
                    fontsize=10)
    return _save(figure, path)
