"""Predictions of a learned target in the paper's units (MPa, ms), from what is known
at the checkpoint.

A forest may learn a target that carries across rocks better than the paper's:

- ``stress_over_ucs``, the stress over the rock's laboratory UCS (known before
  the test): back in MPa times that UCS;
- ``time_over_failure_time``, the share of its life a run has used up: each
  checkpoint's prediction p of t / t_f gives an estimate t / p of the run's
  failure time, and the estimate used at a checkpoint is the median of those
  made so far (that checkpoint's and the ones before, never a later one), so
  time to failure is that median minus t.

Every score is then taken in the paper's units, whatever was learnt.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from failcast.learning.rows import check_columns
from failcast.quantities import ALL_TARGETS, TARGETS

# a share of life below this says little about the failure time (t / p explodes)
SMALLEST_SHARE = 0.05


def paper_target(target: str) -> str:
    """The paper's target (a key of ``TARGETS``) that ``target`` is scored as."""
    return ALL_TARGETS[target].headline or target


def causal_failure_times(rows: pd.DataFrame, share: np.ndarray) -> np.ndarray:
    """Per row, the running median, over its run's checkpoints up to and including it,
    of the failure-time estimates t / p (s); ``share`` is the predicted t / t_f."""
    check_columns(rows, ["run", "step", "time"], "run")
    share = np.asarray(share, dtype=float)
    estimates = rows["time"].to_numpy(dtype=float) / np.maximum(share, SMALLEST_SHARE)
    estimated = np.empty(len(rows))
    for _, positions in rows.groupby("run", sort=False).indices.items():
        ordered = positions[np.argsort(rows["step"].to_numpy()[positions], kind="stable")]
        values = estimates[ordered]
        estimated[ordered] = [np.median(values[: k + 1]) for k in range(len(values))]
    return estimated


def in_paper_units(target: str, predicted, rows: pd.DataFrame) -> np.ndarray:
    """``predicted`` values of ``target`` for ``rows`` as the paper's target they stand for."""
    predicted = np.asarray(predicted, dtype=float)
    if target in TARGETS:
        return predicted
    if target == "stress_over_ucs":
        check_columns(rows, ["rock_ucs"], "rock descriptor")
        return predicted * rows["rock_ucs"].to_numpy(dtype=float) * TARGETS["axial_stress"].scale
    if target == "time_over_failure_time":
        remaining = causal_failure_times(rows, predicted) - rows["time"].to_numpy(dtype=float)
        return remaining * TARGETS["time_to_failure_ms"].scale
    raise ValueError(f"no conversion of {target!r} to the paper's units")
