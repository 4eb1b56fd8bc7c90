"""Checks that a run starts from a packing and ends as physics, not numerical garbage.

Before the engine starts, ``check_sample`` refuses a sample whose grains
overlap: an edited or wrongly packed sample used to fly apart inside the
engine, which then failed with "Divide by 0 in variable formula".

The engine refuses an unstable time step before it starts; the other checks
look at what a run produced, so a blow-up that slipped through is reported
with its step instead of becoming a dataset row:

- every stress, strain, feature and energy value is finite;
- before the stress peak no particle left the sample (lost from the box);
- the particles' kinetic energy never exceeds the work the platens have done
  on the sample.  Energy is conserved: the platens' work goes into bond
  strain, motion and damping, so kinetic energy above it was made by the
  integrator (a time step past the stable one), or the platens strike a
  sample too small or loose to be held between them.  The work is integrated
  from the checkpoints by the trapezoidal rule, which ``WORK_MARGIN`` allows
  for.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from failcast.bonding import worst_overlap
from failcast.packing import Packing

WORK_MARGIN = 1.5
# overlap of two grains / the smaller radius: the packers leave at most about 5e-6
# (GenGeo's tolerance); 1 % already squeezes a contact to twice a bond's failure strain
OVERLAP_LIMIT = 0.01


class UnphysicalRun(RuntimeError):
    """A run's output shows numerical breakdown."""


def check_sample(packing: Packing, data_file: Path) -> None:
    """Refuse a sample whose worst-overlapping grains overlap beyond ``OVERLAP_LIMIT``."""
    overlap, first, second = worst_overlap(packing)
    if overlap > OVERLAP_LIMIT:
        x, y, z = packing.positions[first] * 1e3
        raise UnphysicalRun(
            f"{data_file}: particles {first + 1} and {second + 1} overlap by {overlap:.1%} of "
            f"the smaller radius, at ({x:.3g}, {y:.3g}, {z:.3g}) mm; no packing leaves more "
            f"than {OVERLAP_LIMIT:.0%}, and the engine would blow the sample apart: was the "
            "file edited, or its radii changed? Pack it again"
        )


def platen_work(checkpoints: pd.DataFrame, cross_section: float) -> np.ndarray:
    """Work done by the platens up to each checkpoint (J): force (stress times
    the initial cross-section) integrated over their closure, from rest."""
    force = np.concatenate([[0.0], checkpoints.stress.to_numpy() * cross_section])
    closure = np.concatenate([[0.0], checkpoints.displacement.to_numpy()])
    return np.cumsum(0.5 * (force[1:] + force[:-1]) * np.diff(closure))


def check_run(checkpoints: pd.DataFrame, particles: int, cross_section: float) -> None:
    numeric = checkpoints.select_dtypes("number")
    bad = ~np.isfinite(numeric.to_numpy())
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise UnphysicalRun(
            f"non-finite {numeric.columns[column]} at step {int(checkpoints.step.iloc[row])}"
        )
    peak = int(np.argmax(checkpoints.stress.to_numpy()))
    before = checkpoints.iloc[: peak + 1]
    lost = before[before.particles < particles]
    if len(lost):
        first = lost.iloc[0]
        raise UnphysicalRun(
            f"{particles - int(first.particles)} particles left the sample "
            f"before failure (step {int(first.step)})"
        )
    work = platen_work(checkpoints, cross_section)
    created = checkpoints.kinetic_energy.to_numpy() > WORK_MARGIN * work
    if created.any():
        row = int(np.argmax(created))
        raise UnphysicalRun(
            f"kinetic energy {checkpoints.kinetic_energy.iloc[row]:.3g} J exceeds the "
            f"{work[row]:.3g} J of work the platens did (step {int(checkpoints.step.iloc[row])}), "
            "more than a quasi-static compression allows: either the integrator made energy "
            "(a time step past the stable one) or the platens knock about a sample too small "
            "or loose to be held between them"
        )
