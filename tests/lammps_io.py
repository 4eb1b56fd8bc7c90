"""Readers for the LIGGGHTS outputs the engine tests look at."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd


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
