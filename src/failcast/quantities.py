"""The quantities the study records and learns, named once.

- ``FEATURES``: the paper's seven pseudo-acoustic-emission features, reduced
  inside LIGGGHTS at every checkpoint;
- ``CHECKPOINT_COLUMNS``: a checkpoint row as the compression deck prints it;
- ``TARGETS``: what the forests predict, in the paper's units;
- ``PROTOCOLS``: how training and test rows are split (see ``failcast.learning``).
"""

from __future__ import annotations

from dataclasses import dataclass

FEATURES = ["vx_mean", "vx_std", "vy_mean", "vy_std", "vz_mean", "vz_std", "bonds"]
CHECKPOINT_COLUMNS = ["step", "time", "displacement", "strain", "stress", "lateral_strain",
                      *FEATURES, "broken_bonds", "particles", "kinetic_energy"]


@dataclass(frozen=True)
class Target:
    """A learning target: ``source`` column of the checkpoint table times ``scale``."""

    source: str
    scale: float
    label: str
    unit: str

    @property
    def axis_label(self) -> str:
        return f"{self.label} ({self.unit})"


TARGETS = {
    "axial_stress": Target(source="stress", scale=1e-6, label="axial stress", unit="MPa"),
    "time_to_failure_ms": Target(source="time_to_failure", scale=1e3, label="time to failure",
                                 unit="ms"),
}
PROTOCOLS = ("random", "grouped")
