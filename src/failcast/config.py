"""The experiment configuration: loading and validation.

The JSON Schema in ``workflow/schemas/config.schema.yaml`` is the one
description of every key (with its default, see ``failcast.schema``); the
workflow and the command line validate against it the same way, so a bad key
fails with an error that names it before any simulation starts.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from failcast import REPO_ROOT
from failcast.schema import SCHEMA_PATH
from failcast.study import DESIGNS, design_spread

DEFAULT_CONFIG = REPO_ROOT / "config" / "config.yaml"


class ConfigError(ValueError):
    """The configuration does not follow the schema."""


def validate(config: dict) -> dict:
    """Check ``config`` against the schema and fill in defaults (in place)."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate as snakemake_validate

    try:
        snakemake_validate(config, str(SCHEMA_PATH), set_default=True)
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
        for design in DESIGNS:
            try:
                design_spread(config, design, rock)
            except ValueError as error:
                raise ConfigError(f"study.designs.{design}.spread for rocks.{rock_id}: "
                                  f"{error}") from None
    return config


def load(path: Path | str = DEFAULT_CONFIG) -> dict:
    with open(path) as handle:
        return validate(yaml.safe_load(handle))
