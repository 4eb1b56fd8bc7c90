"""The learning data set: every checkpoint row of a set of runs, labelled with its run."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from failcast.outputs import read_json, read_parquet

# what a row takes from its run's macro.json
RUN_LABELS = ("run", "rock", "split", "kind", "design")


def assemble(tables: list[Path | str]) -> pd.DataFrame:
    """The checkpoint tables (``<run>/checkpoints.parquet``) one under the other, each
    row labelled with the run, rock, split, kind and design its ``macro.json`` names."""
    parts = []
    for table in tables:
        summary = read_json(Path(table).parent / "macro.json")
        parts.append(read_parquet(table).assign(**{key: summary[key] for key in RUN_LABELS}))
    return pd.concat(parts, ignore_index=True)
