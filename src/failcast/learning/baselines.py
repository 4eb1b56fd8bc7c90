"""A prediction without pseudo acoustic emission: the rock's mean training curve.

The rock clock knows which rock a run is and how far into its run a checkpoint
lies (its step), and nothing the run itself records.  At a checkpoint step it
predicts the mean of the target over the training rows of the same rock at
the same step.  A step that no training row of the rock reaches (the run
lasts longer than every training run of its rock) takes the rock's value at
its last step.  A rock without training rows (leave one rock out) takes the
mean curve of all training rows, rock by rock averaged alike.

A learned score means something only beside such a baseline: where the runs
of a rock are near-copies, the clock alone predicts their stress and time to
failure, and pseudo-AE carries information only where it beats the clock.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast.learning.rows import check_columns

# what the clock reads of a row: which rock, and how far into its run
CLOCK_COLUMNS = ("rock", "step")


class RockClock:
    """The mean training curve of each rock, by checkpoint step (see the module's notes)."""

    def fit(self, rows: pd.DataFrame, target: str) -> RockClock:
        check_columns(rows, [*CLOCK_COLUMNS, target], "rock clock")
        if not len(rows):
            raise ValueError("the rock clock needs training rows")
        means = rows.groupby(["rock", "step"], sort=True)[target].mean()
        self.curves_ = {
            str(rock): curve.droplevel("rock") for rock, curve in means.groupby(level="rock")
        }
        # every step the training reaches, each rock's curve held at its last value beyond it
        steps = np.unique(rows["step"].to_numpy())
        self.pooled_ = pd.Series(
            np.mean([_held(curve, steps) for curve in self.curves_.values()], axis=0),
            index=steps,
        )
        return self

    def predict_rows(self, rows: pd.DataFrame) -> np.ndarray:
        """The clock's prediction of each row (in the target's unit)."""
        check_columns(rows, CLOCK_COLUMNS, "rock clock")
        predicted = np.empty(len(rows))
        rocks = rows["rock"].astype(str).to_numpy()
        steps = rows["step"].to_numpy()
        for rock in np.unique(rocks):
            here = rocks == rock
            predicted[here] = _held(self.curves_.get(rock, self.pooled_), steps[here])
        return predicted


def _held(curve: pd.Series, steps: np.ndarray) -> np.ndarray:
    """``curve`` (indexed by ascending step) at ``steps``: its value at the last step
    at or before each, its first value before it starts."""
    known = curve.index.to_numpy()
    position = np.clip(np.searchsorted(known, steps, side="right") - 1, 0, len(known) - 1)
    return curve.to_numpy(dtype=float)[position]
