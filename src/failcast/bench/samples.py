"""The benchmarks' fixed samples, packed by the project's own packer (the tests use them too)."""

from __future__ import annotations

from pathlib import Path

from failcast.parameters import MicroParameters, Sample
from failcast.simulation import pack_sample

# rock 2's geometry with slightly smaller grains: about 5000 particles
DENSE_CYLINDER = Sample(
    radius=5e-3, height=20e-3, r_min=0.235e-3, r_max=0.47e-3, density=2655.0, seed=1
)
DENSE_ROCK = MicroParameters(E_b=30e9, nu_b=0.25, c_b=60e6, tan_phi_b=1.0)

# a cheap rock (also the tests'): a few hundred particles that fail within
# ~10,000 steps
SMALL_CYLINDER = Sample(
    radius=2.5e-3, height=10e-3, r_min=0.3e-3, r_max=0.6e-3, density=2500.0, seed=11
)
SMALL_ROCK = MicroParameters(E_b=20e9, nu_b=0.25, c_b=40e6, tan_phi_b=1.0)


def packed_dense_cylinder(folder: Path) -> Path:
    """The dense cylinder packed once into ``folder``, for all of a benchmark's
    runs: the packing is deterministic, and a run then starts with its engine."""
    folder.mkdir(parents=True, exist_ok=True)
    sample_file = folder / "dense_cylinder.data"
    pack_sample(DENSE_CYLINDER, sample_file)
    return sample_file
