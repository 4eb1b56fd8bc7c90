"""The learning data set: every checkpoint row of a set of runs, labelled with its run."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

# what a row takes from its run's macro.json
RUN_LABELS = ("run", "rock", "split", "kind", "design")


def assemble(tables: list[Path | str]) -> pd.DataFrame:
    """The checkpoint tables (``<run>/checkpoints.parquet``) one under the other, each
    row labelled with the run, rock, split, kind and design its ``macro.json`` names."""
    parts = []
    for table in tables:
        summary = json.loads((Path(table).parent / "macro.json").read_text())
        parts.append(pd.read_parquet(table).assign(**{key: summary[key] for key in RUN_LABELS}))
    return pd.concat(parts, ignore_index=True)
