"""The quantities the study records and learns, named once.

- ``FEATURES``: the paper's seven pseudo-acoustic-emission features, reduced
  inside LIGGGHTS at every checkpoint (the ``paper`` feature set);
- ``WINDOW_COLUMNS``: statistics over each checkpoint interval (the window),
  also reduced inside LIGGGHTS (``fix ave/time``);
- ``FEATURE_SETS``: the features a forest may be given, by name;
- ``CHECKPOINT_COLUMNS``: a checkpoint row as the compression deck prints it;
- ``TARGETS``: what the forests predict, in the paper's units, and
  dimensionless;
- ``PROTOCOLS``: how training and test rows are split (see ``failcast.learning``);
- ``AXIAL``: the loading axis; ``PAPER_NAME``: the paper's name of a feature.
"""

from __future__ import annotations

from dataclasses import dataclass

FEATURES = ["vx_mean", "vx_std", "vy_mean", "vy_std", "vz_mean", "vz_std", "bonds"]
# over the window of each checkpoint (the interval since the previous one), sampled
# WINDOW_SAMPLES times: the mean of the per-particle spread, the spread (standard
# deviation over time) of the particle-mean velocity, the kurtosis of the axial
# particle-mean velocity, and the kinetic energy's mean and spread (J)
WINDOW_COLUMNS = [
    "vx_std_window",
    "vy_std_window",
    "vz_std_window",
    "vx_mean_fluctuation",
    "vy_mean_fluctuation",
    "vz_mean_fluctuation",
    "vz_mean_kurtosis",
    "kinetic_energy_window",
    "kinetic_energy_fluctuation",
]
# bonds broken in the interval: the difference of the deck's broken-bond count
INTERVAL_COLUMNS = ["broken_in_interval"]
# from the AE events clustered out of the engine's break catalogue, per checkpoint
# interval, causal (failcast.seismicity.catalogue_features)
CATALOGUE_COLUMNS = [
    "event_rate",
    "event_rate_trend",
    "energy_release_rate",
    "mean_magnitude",
    "max_magnitude",
    "b_value",
    "b_value_change",
    "localisation",
]
FEATURE_SETS = {
    "paper": list(FEATURES),
    # with memory of the window, after Rouet-Leduc et al. (2017)
    "memory": [*FEATURES, *WINDOW_COLUMNS, *INTERVAL_COLUMNS],
    # with the event catalogue's statistics (laboratory AE practice)
    "catalogue": [*FEATURES, *CATALOGUE_COLUMNS],
}
DEFAULT_FEATURE_SET = "paper"
# strain: the platens' (compression positive); mid_strain: the axial strain of the
# middle half of the sample, away from the platens (the lateral strain's particles)
CHECKPOINT_COLUMNS = [
    "step",
    "time",
    "displacement",
    "strain",
    "stress",
    "lateral_strain",
    "mid_strain",
    *FEATURES,
    "broken_bonds",
    "particles",
    "kinetic_energy",
    *WINDOW_COLUMNS,
]

# The project compresses along z.  ESyS-Particle's tutorial compresses along y,
# so the paper's vy_* are most likely the axial components: its names of ours
# (the lateral pair x, y of ours maps on its x, z; by symmetry either way).
AXIAL = "z"
PAPER_NAME = {
    "vx_mean": "vx_mean",
    "vx_std": "vx_std",
    "vy_mean": "vz_mean",
    "vy_std": "vz_std",
    "vz_mean": "vy_mean",
    "vz_std": "vy_std",
    "bonds": "bonds",
}


def axis_role(feature: str) -> str:
    """``axial``, ``lateral`` or ``-`` (not a velocity component)."""
    if feature[:2] in ("vx", "vy", "vz"):
        return "axial" if feature[1] == AXIAL else "lateral"
    return "-"


@dataclass(frozen=True)
class Target:
    """A learning target: ``source`` column of the checkpoint table times ``scale``.

    A dimensionless target divides ``source`` by the column ``per`` instead, and
    is scored as the paper's target ``headline`` (``learning.conversion``).
    """

    source: str
    scale: float
    label: str
    unit: str
    per: str = ""
    headline: str = ""

    @property
    def axis_label(self) -> str:
        return f"{self.label} ({self.unit})"


TARGETS = {
    "axial_stress": Target(source="stress", scale=1e-6, label="axial stress", unit="MPa"),
    "time_to_failure_ms": Target(
        source="time_to_failure", scale=1e3, label="time to failure", unit="ms"
    ),
}
# a pooled forest cannot extrapolate across strengths: the same curves, scaled by
# what is known of the rock before its test (its laboratory UCS) and by the run's
# own failure time (the share of its life used up)
DIMENSIONLESS_TARGETS = {
    "stress_over_ucs": Target(
        source="stress",
        scale=1.0,
        label="σ / UCS (laboratory)",
        unit="-",
        per="rock_ucs",
        headline="axial_stress",
    ),
    "time_over_failure_time": Target(
        source="time",
        scale=1.0,
        label="t / t_f",
        unit="-",
        per="failure_time",
        headline="time_to_failure_ms",
    ),
}
ALL_TARGETS = {**TARGETS, **DIMENSIONLESS_TARGETS}
PROTOCOLS = ("random", "grouped")
