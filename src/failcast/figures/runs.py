"""Figures of the runs themselves: stress-strain curves, feature curves, the moving window."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.lines import Line2D

from failcast.figures.common import (
    MIN_FONT_SIZE,
    PRINT_WIDTH,
    new_figure,
    run_colours,
    save,
    styled,
    with_axis,
)
from failcast.quantities import AXIAL, FEATURES, axis_role


@styled
def stress_strain_figure(
    checkpoints_by_run: Mapping[str, pd.DataFrame],
    path,
    title: str,
    laboratory: Mapping[str, tuple[float, float]] | None = None,
) -> Path:
    """Stress (MPa) against axial strain (%) of each run, its peak marked, and the
    rock's laboratory ranges: E (``youngs_modulus``, Pa) as a wedge from the
    origin, UCS (``ucs``, Pa) as a band."""
    if not checkpoints_by_run:
        raise ValueError("no run to draw")
    for run, checkpoints in checkpoints_by_run.items():
        missing = [c for c in ("strain", "stress") if c not in checkpoints.columns]
        if missing:
            raise ValueError(f"run {run}: missing column(s) {', '.join(missing)}")
    figure = new_figure(PRINT_WIDTH, 4.6)
    ax = figure.add_subplot()
    runs = sorted(checkpoints_by_run)
    curves = pd.concat(
        [
            pd.DataFrame(
                {
                    "run": run,
                    "strain": checkpoints_by_run[run]["strain"].to_numpy(dtype=float) * 100.0,
                    "stress": checkpoints_by_run[run]["stress"].to_numpy(dtype=float) * 1e-6,
                }
            )
            for run in runs
        ],
        ignore_index=True,
    )
    palette = dict(zip(runs, run_colours(len(runs))))
    _laboratory_bands(ax, laboratory or {}, float(curves.strain.max()))
    sns.lineplot(
        curves, x="strain", y="stress", hue="run", palette=palette, sort=False, lw=1.2, ax=ax
    )
    peaks = curves.loc[curves.groupby("run").stress.idxmax()]
    sns.scatterplot(
        peaks, x="strain", y="stress", hue="run", palette=palette, s=30, ec="k", legend=False, ax=ax
    )
    ax.plot([], [], "o", color="grey", mec="k", mew=0.6, label="peak (UCS)")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_title(title)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.legend(ncol=2 if len(runs) > 5 else 1, loc="upper left", fontsize=MIN_FONT_SIZE)
    return save(figure, path)


def _laboratory_bands(ax, laboratory: Mapping, strain_max: float) -> None:
    """The laboratory UCS range as a band and E's as a wedge of slopes (stress in MPa
    against strain in %) up to the top of the UCS range."""
    ucs = laboratory.get("ucs")
    if ucs is not None:
        low, high = (value * 1e-6 for value in ucs)
        ax.axhspan(low, high, color="0.6", alpha=0.25, lw=0, label="laboratory UCS")
    moduli = laboratory.get("youngs_modulus")
    if moduli is not None:
        top = (ucs[1] if ucs is not None else max(moduli) * strain_max / 100) * 1e-6
        slopes = [modulus * 1e-6 / 100 for modulus in moduli]  # MPa per % of strain
        corners = [(0, 0), (top / slopes[1], top), (top / slopes[0], top)]
        ax.fill(*zip(*corners), color="C1", alpha=0.2, lw=0, label="laboratory E")


@styled
def curves_figure(
    checkpoints_by_run: Mapping[str, pd.DataFrame], path, title: str, velocity_unit: str = "m/s"
) -> Path:
    """Stress (MPa) and each of the seven features against axial strain (%),
    every run in every panel; ``velocity_unit`` labels the velocity features."""
    if not checkpoints_by_run:
        raise ValueError("no run to draw")
    panels = {
        "stress": ("axial stress (MPa)", 1e-6),
        **{feature: (_feature_axis(feature, velocity_unit), 1.0) for feature in FEATURES},
    }
    figure = new_figure(PRINT_WIDTH, 9.0)
    axes = figure.subplots(4, 2).ravel()
    for colour, (run, checkpoints) in zip(
        run_colours(len(checkpoints_by_run)), checkpoints_by_run.items()
    ):
        missing = [c for c in ("strain", *panels) if c not in checkpoints.columns]
        if missing:
            raise ValueError(f"{run}: missing column(s) {', '.join(missing)}")
        strain = checkpoints["strain"].to_numpy(dtype=float) * 100.0
        for ax, (column, (_, scale)) in zip(axes, panels.items()):
            ax.plot(
                strain,
                checkpoints[column].to_numpy(dtype=float) * scale,
                color=colour,
                lw=1.0,
                label=run,
            )
    for ax, (label, _) in zip(axes, panels.values()):
        ax.set_xlabel("axial strain (%)")
        ax.set_ylabel(label)
        ax.set_xlim(left=0.0)
    axes[0].legend()
    figure.suptitle(title)
    return save(figure, path)


@styled
def feature_curves_figure(
    checkpoints_by_run: Mapping[str, pd.DataFrame],
    groups: Mapping[str, str],
    path,
    title: str,
) -> Path:
    """The seven pseudo-AE features of one rock's runs against axial strain (%, left)
    and time to failure (ms, right, running towards failure at 0), failure marked.

    ``checkpoints_by_run``: each run's checkpoints labelled with its
    ``time_to_failure`` and ``failure_time`` (s), as ``dataset.labelled`` gives
    them; ``groups``: run -> what it is in the legend (``training``, or the
    verification run's test name): the training runs share a colour.
    """
    if not checkpoints_by_run:
        raise ValueError("no run to draw")
    required = ["strain", "time", "time_to_failure", "failure_time", *FEATURES]
    rows = []
    for run, checkpoints in checkpoints_by_run.items():
        missing = [c for c in required if c not in checkpoints.columns]
        if missing:
            raise ValueError(f"{run}: missing column(s) {', '.join(missing)}")
        rows.append(
            checkpoints[required].assign(
                run=run,
                group=groups[run],
                strain_percent=checkpoints["strain"] * 100.0,
                time_to_failure_ms=checkpoints["time_to_failure"] * 1e3,
            )
        )
    curves = pd.concat(rows, ignore_index=True)
    tests = sorted(set(groups.values()) - {"training"})
    palette = {"training": "0.55", **dict(zip(tests, sns.color_palette("deep", len(tests))))}
    failures = pd.DataFrame(
        [
            {
                "run": run,
                "group": groups[run],
                "strain_percent": 100.0 * _at_failure(table, "strain"),
                **{feature: _at_failure(table, feature) for feature in FEATURES},
            }
            for run, table in checkpoints_by_run.items()
        ]
    )
    figure = new_figure(PRINT_WIDTH, 10.0)
    axes = figure.subplots(len(FEATURES), 2, sharex="col", squeeze=False)
    for row, feature in enumerate(FEATURES):
        left, right = axes[row]
        for ax, x in ((left, "strain_percent"), (right, "time_to_failure_ms")):
            sns.lineplot(
                curves,
                x=x,
                y=feature,
                hue="group",
                hue_order=list(palette),
                palette=palette,
                units="run",
                estimator=None,
                sort=False,
                lw=0.9,
                legend=False,
                ax=ax,
            )
            ax.set_ylabel(
                _feature_axis(feature, "m/s").replace(" (", "\n(", 1) if ax is left else ""
            )
        sns.scatterplot(
            failures,
            x="strain_percent",
            y=feature,
            hue="group",
            palette=palette,
            marker="X",
            s=40,
            ec="k",
            legend=False,
            ax=left,
        )
        right.axvline(0.0, color="k", ls="--", lw=0.8)
    left.set_xlabel("axial strain (%)")
    right.set_xlabel("time to failure (ms)")
    right.invert_xaxis()  # time runs to the right, towards failure
    handles = [Line2D([], [], color=colour, label=group) for group, colour in palette.items()]
    handles.append(Line2D([], [], ls="", marker="X", color="0.55", mec="k", label="failure"))
    figure.legend(handles=handles, loc="outside lower center", ncol=2)
    axes[0][0].set_title("against axial strain")
    axes[0][1].set_title("against time to failure (failure at 0)")
    figure.suptitle(title)
    return save(figure, path)


def _at_failure(checkpoints: pd.DataFrame, column: str) -> float:
    """``column`` at the run's failure time, interpolated between checkpoints."""
    return float(
        np.interp(
            checkpoints["failure_time"].iloc[0],
            checkpoints["time"].to_numpy(dtype=float),
            checkpoints[column].to_numpy(dtype=float),
        )
    )


def _feature_axis(feature: str, velocity_unit: str) -> str:
    """A feature's axis label with its unit: velocities in ``velocity_unit``, the
    broken-bond ratio without."""
    if axis_role(feature) == "-":
        return "broken-bond ratio (-)"
    return f"{with_axis(feature)} ({velocity_unit})"


@styled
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
    figure = new_figure(PRINT_WIDTH, 6.5)
    axes = figure.subplots(3, 1, sharex=True)
    failure = float((rows["time"] + rows["time_to_failure"]).iloc[0]) * 1e3
    peak = int(np.argmax(stress))
    # the windows shown: the last few before the peak, where a forecast matters
    shown = range(max(1, peak - windows + 1), peak + 1)
    for ax in axes:
        for k in shown:
            ax.axvspan(time[k - 1], time[k], color="C1" if k % 2 else "C2", alpha=0.15, lw=0)
        ax.axvline(failure, color="k", ls="--", lw=0.9)
    axes[0].plot(time, stress, "k-", lw=1.0)
    axes[0].plot(time, stress, "o", color="C0", ms=3, label="checkpoint (every window's end)")
    axes[0].set_ylabel("axial stress (MPa)")
    axes[0].annotate(
        "failure (t_f)",
        (failure, stress.max() * 0.5),
        xytext=(4, 0),
        textcoords="offset points",
    )
    axes[0].legend(loc="upper left")
    axes[1].step(
        time,
        rows[window].to_numpy(dtype=float),
        where="pre",
        color="C3",
        label=f"{window}: mean over the window",
    )
    axes[1].plot(
        time,
        rows[snapshot].to_numpy(dtype=float),
        "o",
        color="C0",
        ms=3,
        label=f"{snapshot}: snapshot at the checkpoint",
    )
    axes[1].set_ylabel("axial velocity spread (m/s)")
    axes[1].legend(loc="upper left")
    axes[2].plot(
        time, rows["time_to_failure"].to_numpy(dtype=float) * 1e3, "o-", color="C0", ms=3, lw=0.8
    )
    axes[2].axhline(0.0, color="grey", lw=0.8, ls=":")
    axes[2].set_ylabel("time to failure (ms)")
    axes[2].set_xlabel("time (ms)")
    k = peak
    axes[2].annotate(
        "one row: features of window k,\ntargets at its checkpoint",
        (time[k], float(rows["time_to_failure"].iloc[k]) * 1e3),
        xytext=(-150, -5),
        textcoords="offset points",
        arrowprops={"arrowstyle": "->"},
    )
    figure.suptitle(
        f"Moving time window, run {run} (shaded: windows {shown.start}-{shown.stop - 1})"
    )
    return save(figure, path)
