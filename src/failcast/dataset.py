"""The learning data set: every checkpoint row of a set of runs, labelled with its run.

Each row also carries

- ``time_to_failure`` (s) under the chosen failure definition, recomputed here
  from the run's own checkpoints (so a new definition needs no new run), and
  ``failure_time_<definition>`` for every definition (NaN where a run never
  reaches the event), which the failure-definition table compares;
- ``broken_in_interval``: bonds broken since the previous checkpoint;
- ``packing``: the seed of the run's packed sample;
- the catalogue features of each checkpoint, from the run's AE events
  (``quantities.CATALOGUE_COLUMNS``), when their tables are given;
- the rock descriptors (``ROCK_DESCRIPTORS``): what is known of the rock
  before its test (laboratory E and UCS, grain radii, sample size), never
  read from the run's own response.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from failcast.macro import DEFAULT_FAILURE, FAILURE_DEFINITIONS, MacroError, failure_time
from failcast.outputs import read_json, read_parquet
from failcast.quantities import CATALOGUE_COLUMNS
from failcast.seismicity import catalogue_features

# what a row takes from its run's macro.json
RUN_LABELS = ("run", "rock", "split", "kind", "design")
ROCK_DESCRIPTORS = [
    "rock_youngs_modulus",
    "rock_ucs",
    "rock_r_min",
    "rock_r_max",
    "rock_radius",
    "rock_height",
]


def rock_descriptors(rock: dict, sample: dict) -> dict:
    """A rock's laboratory E and UCS (Pa, the middle of their ranges) and its
    sample's geometry (m)."""
    lab = rock["laboratory"]
    return {
        "rock_youngs_modulus": float(np.mean(lab["youngs_modulus"])),
        "rock_ucs": float(np.mean(lab["ucs"])),
        "rock_r_min": sample["r_min"],
        "rock_r_max": sample["r_max"],
        "rock_radius": sample["radius"],
        "rock_height": sample["height"],
    }


def failure_times(checkpoints: pd.DataFrame) -> dict:
    """definition -> failure time (s), NaN where the run never reaches the event."""
    times = {}
    for definition in FAILURE_DEFINITIONS:
        try:
            times[definition] = failure_time(checkpoints, definition)
        except MacroError:
            times[definition] = float("nan")
    return times


def labelled(checkpoints: pd.DataFrame, failure: str = DEFAULT_FAILURE) -> pd.DataFrame:
    """One run's checkpoints with its failure times, time to failure and interval counts."""
    times = failure_times(checkpoints)
    if not np.isfinite(times[failure]):
        failure_time(checkpoints, failure)  # raises, naming why
    broken = checkpoints["broken_bonds"].to_numpy(dtype=float)
    return checkpoints.assign(
        failure_time=times[failure],
        time_to_failure=times[failure] - checkpoints["time"],
        broken_in_interval=np.diff(broken, prepend=0.0),
        **{f"failure_time_{name}": value for name, value in times.items()},
    )


def assemble(
    tables: list[Path | str],
    rocks: dict | None = None,
    failure: str = DEFAULT_FAILURE,
    intervals: list[Path | str] | None = None,
) -> pd.DataFrame:
    """The checkpoint tables (``<run>/checkpoints.parquet``) one under the other.

    Parameters
    ----------
    tables : list of path
        Checkpoint tables; each row is labelled with the run, rock, split,
        kind and design its ``macro.json`` names.
    rocks : dict, optional
        Rock id -> its ``laboratory`` ranges (``youngs_modulus``, ``ucs``): with
        it, each row carries its rock's descriptors.
    failure : str
        The failure definition of ``time_to_failure`` (a key of
        ``macro.FAILURE_DEFINITIONS``).
    intervals : list of path, optional
        Each run's ``event_intervals.parquet``, in the order of ``tables``: with
        them, each row carries the catalogue features of its checkpoint
        (``quantities.CATALOGUE_COLUMNS``, ``seismicity.catalogue_features``).
    """
    if intervals is not None and len(intervals) != len(tables):
        raise ValueError(f"{len(intervals)} event tables for {len(tables)} runs")
    parts = []
    for number, table in enumerate(tables):
        summary = read_json(Path(table).parent / "macro.json")
        try:
            part = labelled(read_parquet(table), failure)
        except MacroError as error:
            raise MacroError(f"{table}: {error}") from error
        part = part.assign(**{key: summary[key] for key in RUN_LABELS})
        part = part.assign(packing=summary["sample"]["seed"])
        if intervals is not None:
            features = catalogue_features(read_parquet(intervals[number]))
            part = part.merge(features, on="step", how="left", validate="one_to_one")
            if part[CATALOGUE_COLUMNS].isna().any().any():
                raise MacroError(f"{intervals[number]}: no event statistics for every checkpoint")
        if rocks is not None:
            part = part.assign(**rock_descriptors(rocks[summary["rock"]], summary["sample"]))
        parts.append(part)
    return pd.concat(parts, ignore_index=True)
