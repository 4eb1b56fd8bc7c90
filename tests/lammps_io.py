"""The opening of the engine tests' LIGGGHTS decks, and readers for the outputs they look at."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd


def bonded_deck_opening(data_file: str, skin: float, contact_model: str) -> list[str]:
    """The first commands of a deck of a few bonded particles: SI units, fixed
    boundaries, the atoms of ``data_file``, neighbor lists of skin ``skin`` (m)
    rebuilt with no delay, and ``contact_model`` for the pairs that touch."""
    return [
        "atom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom 4",
        "atom_modify map array",
        "boundary f f f",
        "newton off",
        "communicate single vel yes",
        "units si",
        "hard_particles yes",
        f"read_data {data_file}",
        f"neighbor {skin} bin",
        "neigh_modify delay 0",
        f"pair_style gran model {contact_model} tangential history",
        "pair_coeff * *",
    ]


def read_dump_frames(path: Path) -> dict[int, pd.DataFrame]:
    """Every frame of a ``dump custom`` file, keyed by time step, indexed by atom id."""
    frames: dict[int, pd.DataFrame] = {}
    lines = Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            count = int(lines[i + 3])
            columns = lines[i + 8].split()[2:]
            rows = [line.split() for line in lines[i + 9 : i + 9 + count]]
            frame = pd.DataFrame(np.array(rows, dtype=float), columns=columns)
            frame["id"] = frame["id"].astype(int)
            frames[step] = frame.set_index("id").sort_index()
            i += 9 + count
        else:
            i += 1
    return frames


def read_thermo(log: Path) -> pd.DataFrame:
    """All thermo rows of a log, runs concatenated (a row repeated by a new run's setup is kept once)."""
    tables = []
    lines = Path(log).read_text(errors="replace").splitlines()
    for n, line in enumerate(lines):
        if line.split()[:1] == ["Step"]:
            header = line.split()
            rows = []
            for row in lines[n + 1 :]:
                words = row.split()
                if len(words) != len(header):
                    break
                try:
                    rows.append([float(w) for w in words])
                except ValueError:
                    break
            tables.append(pd.DataFrame(rows, columns=header))
    table = pd.concat(tables, ignore_index=True)
    return table.drop_duplicates(subset="Step", keep="last").reset_index(drop=True)
