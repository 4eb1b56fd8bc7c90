"""LIGGGHTS data files of bonded spheres (atom_style hybrid granular bond/gran).

Atom lines are ``id type x y z diameter density molecule``, every particle of
type 1 (further declared types are walls' materials); bonds are listed
once each in a ``Bonds`` section (read_data stores them on both atoms under
``newton off``).  The same spheres can be written for LAMMPS' atom style
``bpm/sphere`` (``id type molecule diameter density x y z``), which the
benchmark against LAMMPS BPM reads.  Files are written atomically.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from failcast.atomic import write_text


@dataclass(frozen=True)
class BondedSpheres:
    positions: np.ndarray  # (N, 3) m
    radii: np.ndarray  # (N,) m
    density: float  # kg/m^3
    bonds: np.ndarray  # (M, 2) zero-based particle indices
    box: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]


def _granular_row(index: int, x: float, y: float, z: float, diameter: float, density: float):
    return f"{index} 1 {x:.17g} {y:.17g} {z:.17g} {diameter:.17g} {density:.17g} 1"


def _bpm_sphere_row(index: int, x: float, y: float, z: float, diameter: float, density: float):
    return f"{index} 1 1 {diameter:.17g} {density:.17g} {x:.17g} {y:.17g} {z:.17g}"


# per atom style: the engine named on the title line, the Atoms section's title, a row
ATOM_STYLES = {
    "granular": ("LIGGGHTS", "Atoms", _granular_row),
    "bpm/sphere": ("LAMMPS", "Atoms # bpm/sphere", _bpm_sphere_row),
}


def write_data_file(
    path: Path,
    spheres: BondedSpheres,
    title: str = "bonded spheres",
    atom_types: int = 1,
    atom_style: str = "granular",
) -> None:
    """Write ``spheres`` as a data file declaring ``atom_types`` atom types (every
    property per type then needs that many values), its atoms in ``atom_style``
    (a key of ``ATOM_STYLES``)."""
    engine, atoms_title, row = ATOM_STYLES[atom_style]
    positions = np.asarray(spheres.positions, dtype=float)
    bonds = np.asarray(spheres.bonds, dtype=int).reshape(-1, 2)
    lines = [
        f"{engine} data file: {title}, {len(positions)} particles, {len(bonds)} bonds (failcast)",
        "",
        f"{len(positions)} atoms",
        f"{len(bonds)} bonds",
        f"{atom_types} atom types",
        "1 bond types",
        "",
    ]
    for (lo, hi), axis in zip(spheres.box, "xyz"):
        lines.append(f"{lo:.17g} {hi:.17g} {axis}lo {axis}hi")
    lines += ["", atoms_title, ""]
    for index, ((x, y, z), radius) in enumerate(zip(positions, spheres.radii), start=1):
        lines.append(row(index, x, y, z, 2 * radius, spheres.density))
    if len(bonds):  # LIGGGHTS rejects an empty Bonds section
        lines += ["", "Bonds", ""]
        lines += [f"{n} 1 {i + 1} {j + 1}" for n, (i, j) in enumerate(bonds, start=1)]
    write_text(path, "\n".join(lines) + "\n")


def _is_number(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def read_data_file(path: Path) -> BondedSpheres:
    """Parse a data file of :func:`write_data_file` or LIGGGHTS' write_data
    (which adds velocities, image flags and a Bond Coeffs section)."""
    sections: dict[str, list[list[str]]] = {}
    header: list[list[str]] = []
    current = header
    for raw in Path(path).read_text().splitlines()[1:]:
        words = raw.split("#")[0].split()
        if not words:
            continue
        if not _is_number(words[0]):  # a section title such as "Atoms" or "Bond Coeffs"
            current = sections.setdefault(" ".join(words), [])
        else:
            current.append(words)
    box = tuple((float(w[0]), float(w[1])) for w in header if len(w) == 4 and w[2].endswith("lo"))
    atoms = np.array(
        sorted((w[:8] for w in sections["Atoms"]), key=lambda w: int(w[0])), dtype=float
    )
    bonds = np.array(
        [[int(w[2]) - 1, int(w[3]) - 1] for w in sections.get("Bonds", [])], dtype=int
    ).reshape(-1, 2)
    # write_data recomputes density from mass and volume: equal up to rounding
    density = float(np.median(atoms[:, 6]))
    if np.abs(atoms[:, 6] - density).max() > 1e-9 * density:
        raise ValueError(f"{path}: expected one density, found {np.unique(atoms[:, 6])}")
    return BondedSpheres(atoms[:, 2:5], atoms[:, 5] / 2, density, bonds, box)
