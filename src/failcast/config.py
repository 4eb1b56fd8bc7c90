"""The experiment configuration: loading, validation, and the objects it describes.

The JSON Schema in ``workflow/schemas/config.schema.yaml`` is the one
description of every key (with its default); the workflow and the command
line validate against it the same way, so a bad key fails with an error
that names it before any simulation starts.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from failcast.packers import GenGeoSettings
from failcast.simulation import Loading, MicroParameters, Sample

REPO_ROOT = Path(__file__).resolve().parents[2]
SCHEMA = REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"
DEFAULT_CONFIG = REPO_ROOT / "config" / "config.yaml"


class ConfigError(ValueError):
    """The configuration does not follow the schema."""


def validate(config: dict) -> dict:
    """Check ``config`` against the schema and fill in defaults (in place)."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate as snakemake_validate

    try:
        snakemake_validate(config, str(SCHEMA), set_default=True)
    except WorkflowError as error:
        raise ConfigError(str(error)) from None
    override = config["sample"].get("geometry_override")
    for rock_id, rock in config["rocks"].items():
        if override:
            rock["geometry"] = {**rock["geometry"], **override}
        geometry = rock["geometry"]
        if geometry["r_min"] > geometry["r_max"]:
            raise ConfigError(f"rocks.{rock_id}.geometry: radius range inverted "
                              f"(r_min {geometry['r_min']} > r_max {geometry['r_max']})")
    return config


def load(path: Path | str = DEFAULT_CONFIG) -> dict:
    with open(path) as handle:
        return validate(yaml.safe_load(handle))


def sample_of(config: dict, rock_id: str, seed: int | None = None) -> Sample:
    geometry = config["rocks"][rock_id]["geometry"]
    sample = config["sample"]
    return Sample(**geometry, seed=sample["seed"] if seed is None else seed,
                  gap_tolerance=sample["gap_tolerance"], packer=sample["packer"],
                  gengeo=GenGeoSettings(**sample["gengeo"]))


def micro_of(config: dict, rock_id: str, **overrides: float) -> MicroParameters:
    micro = {**config["rocks"][rock_id]["micro"], **overrides}
    return MicroParameters(**micro, damping=config["loading"]["bond_damping"])


def loading_of(config: dict, **overrides) -> Loading:
    settings = {k: v for k, v in config["loading"].items() if k != "bond_damping"}
    return Loading(**{**settings, **overrides})
