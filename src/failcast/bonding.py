"""The bonds of a packing, its overlaps, and its LIGGGHTS data file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from failcast.datafile import BondedSpheres, write_data_file
from failcast.packing import Packing, require_positive

BOX_RADII = 3.0  # data-file box half width, in cylinder radii
BOX_HEIGHT_MARGIN = 0.5  # box extends this fraction of the height below and above


def _pairs_within(packing: Packing, surface_gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Candidate pairs (i < j) whose surfaces may be closer than ``surface_gap``, and their gaps."""
    reach = 2 * packing.radii.max() + surface_gap
    pairs = cKDTree(packing.positions).query_pairs(reach, output_type="ndarray").reshape(-1, 2)
    first, second = pairs[:, 0], pairs[:, 1]
    gaps = (
        np.linalg.norm(packing.positions[first] - packing.positions[second], axis=1)
        - packing.radii[first]
        - packing.radii[second]
    )
    return pairs, gaps


def worst_overlap(packing: Packing) -> tuple[float, int, int]:
    """The largest overlap of two spheres relative to the smaller radius (0 when
    none touch), and the two spheres' indices (-1 when no two are near)."""
    pairs, gaps = _pairs_within(packing, 0.0)
    if not len(pairs):
        return 0.0, -1, -1
    smaller = np.minimum(packing.radii[pairs[:, 0]], packing.radii[pairs[:, 1]])
    overlaps = -gaps / smaller
    worst = int(np.argmax(overlaps))
    return float(max(0.0, overlaps[worst])), int(pairs[worst, 0]), int(pairs[worst, 1])


def max_overlap(packing: Packing) -> float:
    """Largest overlap of two spheres relative to the smaller radius (0 when none touch)."""
    return worst_overlap(packing)[0]


def find_bonds(packing: Packing, gap_tolerance: float) -> np.ndarray:
    """Pairs (i < j, sorted) whose surface gap is at most ``gap_tolerance * min(r_i, r_j)``."""
    if not gap_tolerance >= 0:
        raise ValueError(f"gap_tolerance must be non-negative, got {gap_tolerance!r}")
    # Twice the reach the criterion needs, so round-off cannot drop a pair at the limit.
    pairs, gaps = _pairs_within(packing, 2 * gap_tolerance * packing.radii.max())
    smaller = np.minimum(packing.radii[pairs[:, 0]], packing.radii[pairs[:, 1]])
    bonds = pairs[gaps <= gap_tolerance * smaller].astype(int)
    return bonds[np.lexsort((bonds[:, 1], bonds[:, 0]))]


def coordination_number(n_particles: int, bonds: np.ndarray) -> float:
    """Mean number of bonds per particle."""
    require_positive("n_particles", n_particles)
    return 2 * len(bonds) / n_particles


def write_liggghts_data(
    path: Path | str, packing: Packing, bonds: np.ndarray, density: float
) -> None:
    """Write the bonded packing as a LIGGGHTS data file, atomically.

    The box reaches three cylinder radii from the axis and half the height
    above and below the sample: room for the platens and for fragments thrown
    off at failure (a particle leaving the box is lost).
    """
    require_positive("density", density)
    half_width = BOX_RADII * packing.cylinder_radius
    box = (
        (-half_width, half_width),
        (-half_width, half_width),
        (-BOX_HEIGHT_MARGIN * packing.height, (1 + BOX_HEIGHT_MARGIN) * packing.height),
    )
    spheres = BondedSpheres(packing.positions, packing.radii, density, bonds, box)
    write_data_file(Path(path), spheres, title="bonded cylinder")
