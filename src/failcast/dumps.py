"""Particle frames of a run, for OVITO and ParaView (``loading.dump_every``, off by default).

The deck then writes every ``dump_every`` steps a gzipped LIGGGHTS ``dump
custom`` frame, ``dumps/particles.<step>.gz``, with the columns ``id type x y
z radius vx vy vz c_broken_bonds`` (SI units; the last is the number of the
particle's bonds that have broken, BONDGRAN's compute bond/broken/atom).
OVITO reads the frames as they are (open the first; it finds the series);
``failcast-dumps FOLDER`` (``to_vtu``) writes each as ``particles.<step>.vtu``
for ParaView, with ``particles.pvd`` listing them by step.
"""

from __future__ import annotations

import argparse
import gzip
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from failcast.atomic import staged, write_text

FOLDER = "dumps"
PREFIX = "particles."
COLUMNS = ["id", "type", "x", "y", "z", "radius", "vx", "vy", "vz", "c_broken_bonds"]


def dump_commands(every: int) -> str:
    """The deck's lines that write a frame every ``every`` steps (0: none)."""
    if every == 0:
        return "# no particle frames (loading.dump_every 0)"
    return "\n".join(
        [
            "compute broken_bonds all bond/broken/atom",
            f"dump particles all custom {every} {FOLDER}/{PREFIX}*.gz {' '.join(COLUMNS[:-1])} "
            "c_broken_bonds",
            "dump_modify particles sort id",
        ]
    )


def prepare_frames(run_folder: Path, wanted: bool) -> None:
    """Frames of an earlier run in ``run_folder`` removed, and an empty frame folder
    for the engine to write into if ``wanted``."""
    folder = Path(run_folder) / FOLDER
    for old in folder.glob(f"{PREFIX}*"):
        old.unlink()
    if wanted:
        folder.mkdir(parents=True, exist_ok=True)


def frame_paths(folder: Path) -> dict[int, Path]:
    """The gzipped frames in ``folder``, by step."""
    paths = {}
    for path in Path(folder).glob(f"{PREFIX}*.gz"):
        step = path.name[len(PREFIX) : -len(".gz")]
        if step.isdigit():
            paths[int(step)] = path
    return dict(sorted(paths.items()))


def read_frame(path: Path) -> tuple[int, pd.DataFrame]:
    """The step and the particles (one row each, ``COLUMNS``) of one gzipped frame."""
    with gzip.open(path, "rt") as text:
        lines = text.read().splitlines()
    if len(lines) < 9 or lines[0] != "ITEM: TIMESTEP" or not lines[8].startswith("ITEM: ATOMS"):
        raise ValueError(f"{path}: not a LIGGGHTS dump custom frame")
    columns = lines[8].split()[2:]
    if columns != COLUMNS:
        raise ValueError(f"{path}: columns {columns}, expected {COLUMNS}")
    count = int(lines[3])
    values = np.array([line.split() for line in lines[9 : 9 + count]], dtype=float)
    frame = pd.DataFrame(values.reshape(count, len(COLUMNS)), columns=COLUMNS)
    return int(lines[1]), frame.astype({"id": int, "type": int, "c_broken_bonds": int})


def write_vtu(frame: pd.DataFrame, path: Path) -> None:
    """One frame as a VTK unstructured grid of vertices (meshio), atomically."""
    import meshio

    points = frame[["x", "y", "z"]].to_numpy(dtype=float)
    point_data = {
        "id": frame["id"].to_numpy(),
        "type": frame["type"].to_numpy(),
        "radius": frame["radius"].to_numpy(dtype=float),
        "velocity": frame[["vx", "vy", "vz"]].to_numpy(dtype=float),
        "broken_bonds": frame["c_broken_bonds"].to_numpy(),
    }
    cells = [("vertex", np.arange(len(frame)).reshape(-1, 1))]
    with staged(path) as scratch:
        meshio.write_points_cells(scratch, points, cells, point_data=point_data, file_format="vtu")


def to_vtu(folder: Path) -> list[Path]:
    """Every frame in ``folder`` as ``particles.<step>.vtu``, and ``particles.pvd``
    (a ParaView collection, its time the step); the paths written."""
    folder = Path(folder)
    frames = frame_paths(folder)
    if not frames:
        raise ValueError(f"{folder}: no {PREFIX}<step>.gz frames")
    written = []
    for step, path in frames.items():
        target = folder / f"{PREFIX}{step}.vtu"
        write_vtu(read_frame(path)[1], target)
        written.append(target)
    entries = "\n".join(
        f'    <DataSet timestep="{step}" file="{target.name}"/>'
        for step, target in zip(frames, written)
    )
    collection = folder / "particles.pvd"
    write_text(
        collection,
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
        f"{entries}\n  </Collection>\n</VTKFile>\n",
    )
    return [*written, collection]


def main(argv: list[str] | None = None) -> int:
    """``failcast-dumps FOLDER``: a run's gzipped frames as VTU files for ParaView."""
    parser = argparse.ArgumentParser(prog="failcast-dumps", description=main.__doc__)
    parser.add_argument("folder", type=Path, help="a run's dumps/ folder")
    args = parser.parse_args(argv)
    try:
        written = to_vtu(args.folder)
    except (OSError, ValueError) as error:
        print(f"failcast-dumps: {error}", file=sys.stderr)
        return 1
    print(f"{len(written) - 1} frames as VTU, collection {written[-1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
