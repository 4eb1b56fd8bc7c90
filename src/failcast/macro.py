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
- failure time (the main crack): one of ``FAILURE_DEFINITIONS`` (below),
  ``DEFAULT_FAILURE`` unless the learning config names another; time to
  failure of a checkpoint is failure time minus its time (negative after
  failure).

Why a run stopped (``STOP_REASONS``): ``failed``, its stress fell below
``loading.stop_fraction`` x its peak; ``step_cap``, it reached
``loading.max_steps`` first; ``error``, the engine or a check stopped it.
Only a failed run defines a failure time: ``check_stop`` refuses the others.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from failcast.schema import default

LINEAR_WINDOW = (0.1, 0.5)


class MacroError(ValueError):
    """The run's checkpoints do not define a property (too few, no peak ...)."""


FAILED, STEP_CAP, ERROR = "failed", "step_cap", "error"
STOP_REASONS = (FAILED, STEP_CAP, ERROR)


class StoppedBeforeFailure(MacroError):
    """The run ended at the step cap, before its stress fell below the stop level."""


def check_stop(
    checkpoints: pd.DataFrame, reason: str, stop_fraction: float, max_steps: int
) -> None:
    """Refuse a run that stopped for another reason than failure.

    A run cut off at the step cap has no failure time of its own: the
    largest breaking burst so far stands in for the main crack, and every
    checkpoint's time to failure would be measured from it.
    """
    if reason == FAILED:
        return
    stress = checkpoints.stress.to_numpy()
    reached = stress[-1] / stress.max() if stress.max() > 0 else float("nan")
    raise StoppedBeforeFailure(
        f"the run stopped at the step cap (loading.max_steps = {max_steps}, step "
        f"{int(checkpoints.step.iloc[-1])}) with its stress still at {reached:.1%} of its peak, "
        f"above the stop level (loading.stop_fraction = {stop_fraction} x peak): it had not "
        "failed, so it defines no failure time; raise loading.max_steps (a slower platen "
        "needs more steps)"
    )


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
    before_peak = checkpoints.iloc[: peak_index + 1]
    low, high = LINEAR_WINDOW
    window = before_peak[(before_peak.stress >= low * ucs) & (before_peak.stress <= high * ucs)]
    if len(window) < 3:
        raise MacroError(
            f"only {len(window)} checkpoints between {low:.0%} and {high:.0%} of "
            "the peak: lower the checkpoint interval or the loading rate"
        )
    return window


# What "the time of the main crack" is taken to be.  A checkpoint only says
# what happened by its step, so an event between two checkpoints is placed
# where the definition interpolates it.
FAILURE_DEFINITIONS = {
    "most_breaks": "the checkpoint, at or after the peak, closing the interval with the most "
    "bonds broken (fragile: a burst split between two intervals, or one after "
    "the stop, moves it by an interval)",
    "peak": "the checkpoint of the peak stress (the UCS)",
    "largest_drop": "the middle of the interval, at or after the peak, with the largest "
    "stress drop",
    "stress_below_90": "the first time after the peak that the stress falls below 90 % of it, "
    "interpolated linearly between checkpoints",
    "stress_below_80": "the first time after the peak that the stress falls below 80 % of it, "
    "interpolated linearly between checkpoints",
}
DEFAULT_FAILURE = default("learning", "failure")  # the config schema's, chosen with the table


def failure_time(checkpoints: pd.DataFrame, definition: str = DEFAULT_FAILURE) -> float:
    """The time of the main crack (s) under ``definition`` (a key of FAILURE_DEFINITIONS).

    Raises
    ------
    MacroError
        The run never reaches the event (a stress level not crossed before the stop).
    """
    if definition not in FAILURE_DEFINITIONS:
        raise ValueError(
            f"unknown failure definition {definition!r}; choose one of {list(FAILURE_DEFINITIONS)}"
        )
    stress = checkpoints.stress.to_numpy(dtype=float)
    time = checkpoints.time.to_numpy(dtype=float)
    peak = int(np.argmax(stress))
    if definition == "peak":
        return float(time[peak])
    if definition == "most_breaks":
        broken_per_interval = np.diff(checkpoints.broken_bonds.to_numpy(dtype=float), prepend=0.0)
        return float(time[peak + int(np.argmax(broken_per_interval[peak:]))])
    if definition == "largest_drop":
        if peak == len(stress) - 1:
            raise MacroError("no checkpoint after the peak: no stress drop to place failure at")
        after = peak + int(np.argmax(-np.diff(stress[peak:]))) + 1  # closes the largest drop
        return float(0.5 * (time[after - 1] + time[after]))
    level = int(definition.rsplit("_", 1)[1]) / 100 * stress[peak]
    below = np.flatnonzero(stress[peak:] < level)
    if not len(below):
        raise MacroError(
            f"the stress never fell below {definition.rsplit('_', 1)[1]} % of its "
            "peak before the run stopped: lower the stop fraction"
        )
    after = peak + int(below[0])
    share = (stress[after - 1] - level) / (stress[after - 1] - stress[after])
    return float(time[after - 1] + share * (time[after] - time[after - 1]))


def failure_index(checkpoints: pd.DataFrame, definition: str = DEFAULT_FAILURE) -> int:
    """Position of the first checkpoint at or after the main crack."""
    time = checkpoints.time.to_numpy(dtype=float)
    return int(np.searchsorted(time, failure_time(checkpoints, definition) * (1 - 1e-12)))


def elastic_modulus(checkpoints: pd.DataFrame, strain: str = "strain") -> float:
    """Young's modulus (Pa) from the axial strain column ``strain`` (``mid_strain``: the
    middle half of the sample, away from the platens): the stress's slope against it
    over the linear part of the curve, the window ``macro_properties`` fits E in."""
    stress = checkpoints.stress.to_numpy()
    peak = int(np.argmax(stress))
    window = _linear_part(checkpoints, peak, float(stress[peak]))
    return float(np.polyfit(window[strain], window.stress, 1)[0])


def macro_properties(checkpoints: pd.DataFrame) -> MacroProperties:
    if len(checkpoints) < 5:
        raise MacroError(
            f"{len(checkpoints)} checkpoints are too few to define a stress-strain curve"
        )
    stress = checkpoints.stress.to_numpy()
    peak = int(np.argmax(stress))
    if peak == len(stress) - 1 or stress[-1] >= stress[peak]:
        raise MacroError(
            "the stress never dropped after its maximum: the run stopped before failure"
        )
    ucs = float(stress[peak])
    window = _linear_part(checkpoints, peak, ucs)
    youngs = np.polyfit(window.strain, window.stress, 1)[0]
    # axial strain counts compression positive, lateral strain counts expansion positive
    poisson = np.polyfit(window.strain, window.lateral_strain, 1)[0]
    failure = failure_index(checkpoints)
    return MacroProperties(
        youngs_modulus=float(youngs),
        ucs=ucs,
        poisson_ratio=float(poisson),
        critical_strain=float(checkpoints.strain.iloc[peak]),
        failure_time=failure_time(checkpoints),
        failure_step=int(checkpoints.step.iloc[failure]),
        peak_step=int(checkpoints.step.iloc[peak]),
    )


def with_time_to_failure(checkpoints: pd.DataFrame, failure_time: float) -> pd.DataFrame:
    return checkpoints.assign(time_to_failure=failure_time - checkpoints.time)
