"""Macroscopic properties of one compression run, from its checkpoint table.

Definitions (stated once, used everywhere):

- UCS: the peak axial stress.
- critical strain: the axial strain at that peak.
- E: least-squares slope of stress against strain over the pre-peak
  checkpoints whose stress lies between ``LINEAR_WINDOW`` fractions of the
  UCS (the linear part: above the seating ramp, below damage).
- Poisson's ratio: the slope of lateral strain (expansion positive) against
  axial strain (compression positive)
  over the same checkpoints.
- failure time (the main crack): the time of the checkpoint, at or after the
  peak, that closes the interval with the most bonds broken; time to failure
  of a checkpoint is failure time minus its time (negative after failure).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

LINEAR_WINDOW = (0.1, 0.5)


class MacroError(ValueError):
    """The run's checkpoints do not define a property (too few, no peak ...)."""


@dataclass(frozen=True)
class MacroProperties:
    youngs_modulus: float  # Pa
    ucs: float  # Pa
    poisson_ratio: float
    critical_strain: float
    failure_time: float  # s
    failure_step: int
    peak_step: int

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def _linear_part(checkpoints: pd.DataFrame, peak_index: int, ucs: float) -> pd.DataFrame:
    before_peak = checkpoints.iloc[:peak_index + 1]
    low, high = LINEAR_WINDOW
    window = before_peak[(before_peak.stress >= low * ucs) & (before_peak.stress <= high * ucs)]
    if len(window) < 3:
        raise MacroError(f"only {len(window)} checkpoints between {low:.0%} and {high:.0%} of "
                         "the peak: lower the checkpoint interval or the loading rate")
    return window


def failure_index(checkpoints: pd.DataFrame) -> int:
    """Position of the main crack: most bonds broken in one interval, at or after the peak."""
    peak = int(np.argmax(checkpoints.stress.to_numpy()))
    broken_per_interval = np.diff(checkpoints.broken_bonds.to_numpy(), prepend=0.0)
    return peak + int(np.argmax(broken_per_interval[peak:]))


def macro_properties(checkpoints: pd.DataFrame) -> MacroProperties:
    if len(checkpoints) < 5:
        raise MacroError(f"{len(checkpoints)} checkpoints are too few to define a stress-strain curve")
    stress = checkpoints.stress.to_numpy()
    peak = int(np.argmax(stress))
    if peak == len(stress) - 1 or stress[-1] >= stress[peak]:
        raise MacroError("the stress never dropped after its maximum: the run stopped before failure")
    ucs = float(stress[peak])
    window = _linear_part(checkpoints, peak, ucs)
    youngs = np.polyfit(window.strain, window.stress, 1)[0]
    # axial strain counts compression positive, lateral strain counts expansion positive
    poisson = np.polyfit(window.strain, window.lateral_strain, 1)[0]
    failure = failure_index(checkpoints)
    return MacroProperties(
        youngs_modulus=float(youngs), ucs=ucs, poisson_ratio=float(poisson),
        critical_strain=float(checkpoints.strain.iloc[peak]),
        failure_time=float(checkpoints.time.iloc[failure]),
        failure_step=int(checkpoints.step.iloc[failure]), peak_step=int(checkpoints.step.iloc[peak]))


def with_time_to_failure(checkpoints: pd.DataFrame, failure_time: float) -> pd.DataFrame:
    return checkpoints.assign(time_to_failure=failure_time - checkpoints.time)
