"""What each workflow rule does, as plain functions (the scripts only unpack Snakemake)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from failcast import config as configuration
from failcast import engine
from failcast.datafile import write_atomically
from failcast.simulation import run_compression
from failcast.study import RunSpec


def record_engine(output: str, jobs: int) -> None:
    binary = engine.build(jobs=jobs)
    record = {"binary": str(binary), "key": engine.build_key(), "version": engine.version(binary)}
    write_atomically(Path(output), json.dumps(record, indent=2) + "\n")


def simulate_run(spec: RunSpec, rock: dict, sample: dict, loading: dict, table: str, *,
                 ranks: int, launcher: str) -> None:
    settings = {"rocks": {spec.rock: rock}, "sample": sample, "loading": loading}
    micro = spec.micro(rock["micro"])
    run_compression(
        Path(table).parent,
        configuration.sample_of(settings, spec.rock, seed=spec.seed),
        configuration.micro_of(settings, spec.rock, **micro),
        configuration.loading_of(settings, particle_dumps=spec.particle_dumps),
        ranks=ranks, launcher=launcher,
        labels={"run": spec.run_id, "rock": spec.rock, "split": spec.split, "kind": spec.kind})


def build_dataset(tables: list[str], output: str) -> None:
    """One row per checkpoint of every run, labelled with run, rock and split."""
    parts = []
    for table in tables:
        summary = json.loads((Path(table).parent / "macro.json").read_text())
        labels = {key: summary[key] for key in ("run", "rock", "split", "kind")}
        parts.append(pd.read_parquet(table).assign(**labels))
    dataset = pd.concat(parts, ignore_index=True)
    staged = Path(output).with_name(f".{Path(output).name}.partial")
    dataset.to_parquet(staged, index=False)
    staged.replace(output)
