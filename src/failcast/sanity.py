"""Checks that a finished run is physics, not silent numerical garbage.

The engine refuses an unstable time step before it starts; these checks look
at what a run produced, so a blow-up that slipped through (or a deck that
loads too fast) is reported with its step instead of becoming a dataset row:

- every stress, strain and feature value is finite;
- before the stress peak no particle left the sample (lost from the box);
- before the peak the particles' velocity spread stays below
  ``MAX_VELOCITY_SPREAD`` times the platen speed: quasi-static loading moves
  particles at most at the platen speed, a blow-up throws them far faster.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

MAX_VELOCITY_SPREAD = 50.0
SPREADS = ["vx_std", "vy_std", "vz_std"]


class UnphysicalRun(RuntimeError):
    """A run's output shows numerical breakdown."""


def check_run(checkpoints: pd.DataFrame, particles: int, platen_speed: float) -> None:
    numeric = checkpoints.select_dtypes("number")
    bad = ~np.isfinite(numeric.to_numpy())
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise UnphysicalRun(f"non-finite {numeric.columns[column]} at step "
                            f"{int(checkpoints.step.iloc[row])}")
    peak = int(np.argmax(checkpoints.stress.to_numpy()))
    before = checkpoints.iloc[:peak + 1]
    lost = before[before.particles < particles]
    if len(lost):
        first = lost.iloc[0]
        raise UnphysicalRun(f"{particles - int(first.particles)} particles left the sample "
                            f"before failure (step {int(first.step)})")
    limit = MAX_VELOCITY_SPREAD * platen_speed
    fast = before[before[SPREADS].max(axis=1) > limit]
    if len(fast):
        first = fast.iloc[0]
        raise UnphysicalRun(f"velocity spread {first[SPREADS].max():.3g} m/s exceeds "
                            f"{limit:.3g} m/s before failure (step {int(first.step)}): "
                            "kinetic-energy blow-up or dynamic loading")
