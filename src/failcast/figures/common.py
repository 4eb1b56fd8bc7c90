"""What every figure shares: a headless canvas in the study's style, an atomic PNG,
and small drawing helpers.

Every figure is drawn at its print size: at most ``PRINT_WIDTH`` wide (a page's
text width), in seaborn's ``paper`` context, so that no text is smaller than
``MIN_FONT_SIZE`` when printed (``tests/test_figures.py`` checks each figure).
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import seaborn as sns
from matplotlib import rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from failcast.atomic import staged
from failcast.quantities import axis_role

DPI = 200
PRINT_WIDTH = 7.0  # inches: an A4 or letter page's text width
MIN_FONT_SIZE = 8.0  # points, at print size


def styled(draw):
    """Draw inside the study's style: seaborn's white grid, its ``paper`` context
    (no text below 8.8 pt), legends without frames."""

    @functools.wraps(draw)
    def in_style(*args, **kwargs):
        with (
            sns.axes_style("whitegrid"),
            sns.plotting_context("paper"),
            rc_context({"legend.frameon": False}),
        ):
            return draw(*args, **kwargs)

    return in_style


def new_figure(width: float, height: float, layout: str | None = "constrained") -> Figure:
    if width > PRINT_WIDTH:
        raise ValueError(f"a figure is drawn at its print size, {PRINT_WIDTH} in wide at most")
    figure = Figure(figsize=(width, height), layout=layout)
    FigureCanvasAgg(figure)
    return figure


def save(figure: Figure, path) -> Path:
    with staged(path) as scratch:
        figure.savefig(scratch, format="png", dpi=DPI)
    return Path(path)


def identity_line(ax, *arrays) -> None:
    values = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return
    low, high = float(values.min()), float(values.max())
    pad = 0.03 * (high - low or 1.0)
    ax.plot([low - pad, high + pad], [low - pad, high + pad], "k--", lw=1, label="y = x")
    ax.set_xlim(low - pad, high + pad)
    ax.set_ylim(low - pad, high + pad)


def r2(actual, predicted) -> float:
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    spread = np.sum((actual - actual.mean()) ** 2)
    return float("nan") if spread == 0 else float(1.0 - np.sum((actual - predicted) ** 2) / spread)


def run_colours(n: int):
    return sns.color_palette("tab10" if n <= 10 else "tab20", n)


def with_axis(feature: str) -> str:
    role = axis_role(feature)
    return feature if role == "-" else f"{feature} ({role})"
