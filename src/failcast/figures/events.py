"""Figures of the acoustic-emission catalogue: where the rock broke, and its seismicity.

- ``crack_map_figure``: one run's broken bonds on an axial section and in
  projection, coloured by break time (left) and by mode (right), with the
  cylinder's outline to scale.  The vertical plane of both is chosen to show
  the crack edge-on: it holds the axis and the horizontal part of the normal of
  the plane the breaks gather on (their locations' least-spread direction).
- ``seismicity_figure``: b-value and event rate at each checkpoint against
  the axial stress and the time to failure, every run of a rock.
- ``magnitude_figure``: the magnitude-frequency distribution of a rock's
  events, with Aki's fit above the completeness magnitude.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.cm import ScalarMappable
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Rectangle

from failcast.catalogue import MODES
from failcast.figures.common import PRINT_WIDTH, new_figure, run_colours, save
from failcast.seismicity import MAGNITUDE_BIN, b_value

MODE_COLOURS = {
    "tension": "tab:blue",
    "shear": "tab:red",
    "bending": "tab:green",
    "twisting": "tab:purple",
}


def crack_plane_axes(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal unit vectors (h, v): h, with the axis z, spans the plane of view,
    v is the direction of view.  h is the horizontal part of the normal of the
    plane the points gather on, so such a plane is seen edge-on (x when the
    normal is vertical or there are too few points)."""
    h = np.array([1.0, 0.0, 0.0])
    if len(points) >= 4:
        _, vectors = np.linalg.eigh(np.cov(points, rowvar=False))
        normal = vectors[:, 0]
        if np.hypot(normal[0], normal[1]) > 1e-6:
            h = np.array([normal[0], normal[1], 0.0]) / np.hypot(normal[0], normal[1])
    return h, np.array([-h[1], h[0], 0.0])


def crack_map_figure(
    breaks: pd.DataFrame, radius: float, height: float, failure_time: float, path, title: str
) -> Path:
    """One run's broken bonds (``breaks.parquet``) in a cylinder of ``radius`` and
    ``height`` (m); ``failure_time`` (s) is marked on the time scale."""
    points = breaks[["x", "y", "z"]].to_numpy(dtype=float)
    h, v = crack_plane_axes(points)
    across, depth, z = points @ h * 1e3, points @ v * 1e3, points[:, 2] * 1e3
    slab = float((breaks["radius_a"] + breaks["radius_b"]).mean()) * 1e3 if len(breaks) else 0.0
    in_section = np.abs(depth) <= slab
    time = breaks["time"].to_numpy(dtype=float) * 1e3
    # four panels across the page, each with the cylinder's aspect
    panel_width = (PRINT_WIDTH - 0.6) / 4
    figure = new_figure(PRINT_WIDTH, panel_width * height / (2 * radius) + 2.3)
    axes = figure.subplots(1, 4, sharex=True, sharey=True)
    azimuth = np.degrees(np.arctan2(h[1], h[0]))
    views = [
        (in_section, f"axial section\n|depth| <= {slab:.2f} mm\n{int(in_section.sum())} breaks"),
        (np.ones(len(breaks), dtype=bool), f"projection\nall {len(breaks)} breaks"),
    ]
    span = (time.min(), time.max()) if len(time) else (0.0, 1.0)
    for column, (shown, label) in enumerate(views):
        by_time, by_mode = axes[column], axes[2 + column]
        scale = by_time.scatter(
            across[shown], z[shown], c=time[shown], s=5, cmap="viridis", vmin=span[0], vmax=span[1]
        )
        for mode in MODES.values():
            chosen = shown & (breaks["mode"] == mode).to_numpy()
            by_mode.scatter(across[chosen], z[chosen], s=5, color=MODE_COLOURS[mode])
        for ax in (by_time, by_mode):
            ax.set_title(label, fontsize=8)
            ax.add_patch(_outline(radius * 1e3, height * 1e3))
            ax.set_aspect("equal")
            ax.set_xlim(-radius * 1.1e3, radius * 1.1e3)
            ax.set_ylim(-0.05 * height * 1e3, 1.05 * height * 1e3)
    for ax in axes:
        ax.set_xlabel(f"along azimuth\n{azimuth:.0f}° (mm)")
    axes[0].set_ylabel("height z (mm)")
    bar = figure.colorbar(scale, ax=axes[:2], location="bottom", shrink=0.9, aspect=30)
    bar.set_label("break time (ms); black: the failure time")
    bar.ax.axvline(failure_time * 1e3, color="k", lw=2)
    # the modes as a scale of four colours, under the panels coloured by mode
    counts = breaks["mode"].value_counts()
    modes = ScalarMappable(
        norm=BoundaryNorm(np.arange(len(MODES) + 1), len(MODES)),
        cmap=ListedColormap([MODE_COLOURS[mode] for mode in MODES.values()]),
    )
    key = figure.colorbar(modes, ax=axes[2:], location="bottom", shrink=0.9, aspect=30)
    key.set_ticks(np.arange(len(MODES)) + 0.5)
    key.set_ticklabels([f"{mode}\n{counts.get(mode, 0)}" for mode in MODES.values()])
    key.set_label("mode: the criterion's largest term")
    figure.suptitle(title, fontsize=10)
    return save(figure, path)


def _outline(radius_mm: float, height_mm: float) -> Rectangle:
    return Rectangle((-radius_mm, 0.0), 2 * radius_mm, height_mm, fill=False, color="k", lw=1.0)


def seismicity_figure(
    runs: Mapping[str, tuple[pd.DataFrame, pd.DataFrame]], path, title: str
) -> Path:
    """b-value (with its standard error) and event rate at each checkpoint against
    the axial stress (MPa) and the time to failure (ms); ``runs``: run id to its
    (event_intervals, checkpoints) tables."""
    if not runs:
        raise ValueError("no run to draw")
    figure = new_figure(PRINT_WIDTH, 6.6)
    axes = figure.subplots(2, 2, sharex="col", sharey="row")
    for colour, (run, (intervals, checkpoints)) in zip(
        run_colours(len(runs)), sorted(runs.items())
    ):
        rows = intervals.merge(checkpoints[["step", "stress", "time_to_failure"]], on="step")
        stress = rows["stress"].to_numpy() * 1e-6
        to_failure = rows["time_to_failure"].to_numpy() * 1e3
        peak = int(np.argmax(stress)) if len(stress) else 0
        for row, (column, error) in enumerate((("b_value", "b_value_error"), ("event_rate", None))):
            values = rows[column].to_numpy(dtype=float)
            # the title names the rock: the legend names the run within it
            label = run.split("_", 1)[-1]
            axes[row, 1].plot(to_failure, values, ".-", color=colour, lw=1.0, ms=3, label=label)
            if error:
                spread = rows[error].to_numpy(dtype=float)
                axes[row, 1].fill_between(
                    to_failure, values - spread, values + spread, color=colour, alpha=0.12, lw=0
                )
            axes[row, 0].plot(
                stress[: peak + 1], values[: peak + 1], ".-", color=colour, lw=1.0, ms=3
            )
            axes[row, 0].plot(stress[peak:], values[peak:], color=colour, lw=0.8, ls=":")
    axes[0, 0].set_ylabel("b-value (Aki), sliding window")
    axes[1, 0].set_ylabel("event rate (1/s)")
    # one event in an interval is the smallest rate above zero: linear below it
    rates = np.concatenate([intervals["event_rate"].to_numpy() for intervals, _ in runs.values()])
    rates = rates[np.isfinite(rates) & (rates > 0)]
    axes[1, 0].set_yscale("symlog", linthresh=rates.min() if len(rates) else 1.0)
    for ax in axes[1]:
        ax.set_xlabel(
            "axial stress (MPa); dotted: after the peak"
            if ax is axes[1, 0]
            else "time to failure (ms)"
        )
    axes[0, 1].invert_xaxis()  # failure on the right (the column shares its x axis)
    for ax in axes[:, 1]:
        ax.axvline(0.0, color="k", lw=0.8, ls="--")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    # under the panels, where it hides no curve
    handles, labels = axes[0, 1].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncol=5, frameon=False)
    figure.suptitle(title, fontsize=10)
    return save(figure, path)


def magnitude_figure(events: pd.DataFrame, path, title: str, min_events: int) -> Path:
    """The magnitude-frequency distribution of ``events`` (a rock's runs pooled):
    counts per bin of 0.1 and N(>=M), with Aki's b-value above the completeness
    magnitude and the Gutenberg-Richter line it implies."""
    magnitudes = np.sort(events["magnitude"].to_numpy(dtype=float))
    if not len(magnitudes):
        raise ValueError("no event to draw")
    fit = b_value(magnitudes, min_events)
    figure = new_figure(6.5, 4.8)
    ax = figure.add_subplot()
    edges = (
        np.arange(
            np.floor(magnitudes[0] / MAGNITUDE_BIN), np.ceil(magnitudes[-1] / MAGNITUDE_BIN) + 1
        )
        * MAGNITUDE_BIN
    )
    counts, _ = np.histogram(magnitudes, edges)
    ax.bar(
        edges[:-1], counts, width=MAGNITUDE_BIN, align="edge", color="0.75", label="events per bin"
    )
    ax.step(
        magnitudes,
        len(magnitudes) - np.arange(len(magnitudes)),
        "k-",
        where="post",
        lw=1.2,
        label="N(>=M)",
    )
    ax.axvline(
        fit.completeness, color="tab:red", ls="--", lw=1, label=f"M_c = {fit.completeness:.2f}"
    )
    if np.isfinite(fit.b):
        line = np.array([fit.completeness, magnitudes[-1]])
        ax.plot(
            line,
            fit.events * 10 ** (-fit.b * (line - fit.completeness)),
            color="tab:red",
            lw=1.5,
            label=f"b = {fit.b:.2f} ± {fit.error:.2f} ({fit.events} events >= M_c)",
        )
    ax.set_yscale("log")
    ax.set_xlabel("magnitude 2/3 log10(E / J) - 3.2")
    ax.set_ylabel("events")
    ax.grid(alpha=0.3)
    ax.legend(frameon=False)
    ax.set_title(f"{title}: {len(magnitudes)} events", fontsize=10)
    return save(figure, path)
