"""Figures of the scores beside the baselines: skill against the rock clock."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from failcast.figures.common import MIN_FONT_SIZE, PRINT_WIDTH, new_figure, run_colours, save
from failcast.quantities import TARGETS

CLOCK = "rock clock"  # its skill is 0 by definition: drawn as the zero line


def shift_figure(table: pd.DataFrame, path) -> Path:
    """Median per-run R² and skill against the factor of each shifted parameter
    (``evaluation.shift_table``): a row per target and score, a column per parameter."""
    parameters = sorted(table.parameter.unique())
    targets = [t for t in TARGETS if t in set(table.scored_as)]
    learners = [name for name in dict.fromkeys(table.learner) if name != CLOCK]
    colours = dict(zip(learners, run_colours(len(learners))))
    figure = new_figure(min(PRINT_WIDTH, 3.5 * len(parameters)), 3.0 * 2 * len(targets) + 0.8)
    axes = figure.subplots(2 * len(targets), len(parameters), squeeze=False)
    for i, target in enumerate(targets):
        for k, (score, label) in enumerate(
            (("median_r2", "median R²"), ("median_skill", "median skill"))
        ):
            for j, parameter in enumerate(parameters):
                ax = axes[2 * i + k][j]
                part = table[(table.scored_as == target) & (table.parameter == parameter)]
                for learner in learners:
                    line = part[part.learner == learner].sort_values("factor")
                    ax.plot(line.factor, line[score], "o-", color=colours[learner], label=learner)
                ax.axhline(0.0, color="k", lw=0.8, ls="--")
                if score == "median_skill":
                    low = np.nanmin(part[score].to_numpy()) if len(part) else -1.0
                    ax.set_ylim(max(low, -2.0) - 0.1, 1.05)
                ax.set_title(f"{TARGETS[target].label}: {parameter} shifted", fontsize=9)
                ax.set_xlabel(f"factor on {parameter}")
                ax.set_ylabel(label)
    # one legend for every panel, below them: inside, it hides the lines it names
    handles, labels = axes[0][0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=MIN_FONT_SIZE)
    return save(figure, path)
