"""The experiment configuration: loading and validation.

The JSON Schema in ``workflow/schemas/config.schema.yaml`` is the one
description of every key (with its default, see ``failcast.schema``); the
workflow and the command line validate against it the same way, so a bad key
fails with an error that names it before any simulation starts.  Beyond the
schema, ``validate`` cross-checks what no single key's schema can say (the
checks of ``failcast.config_checks``), and ``read`` refuses a YAML file
that gives one key twice.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from failcast import REPO_ROOT
from failcast.schema import SCHEMA_PATH

DEFAULT_CONFIG = REPO_ROOT / "config" / "config.yaml"


class ConfigError(ValueError):
    """The configuration does not follow the schema."""


def validate(config: dict) -> dict:
    """Check ``config`` against the schema, fill in defaults (in place) and cross-check it.

    Raises
    ------
    ConfigError
        A key breaks the schema or a cross-check; the message names the key's
        path (``rocks.rock1.geometry.r_max``) and its value.
    """
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate as snakemake_validate

    from failcast.config_checks import cross_check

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
    problem = cross_check(config)
    if problem:
        raise ConfigError(problem)
    return config


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses a mapping giving one key twice (plain
    YAML keeps the last value silently)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise ConfigError(f"{key_node.start_mark.name}: key {key!r} given twice "
                                  f"(lines {seen[key] + 1} and {key_node.start_mark.line + 1})")
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def read(path: Path | str) -> dict:
    """A YAML config file's contents, unvalidated; a key given twice raises ConfigError."""
    with open(path) as handle:
        return yaml.load(handle, Loader=_UniqueKeyLoader)


def load(path: Path | str = DEFAULT_CONFIG) -> dict:
    """Read and validate a config file."""
    return validate(read(path))


def normalised(value):
    """``value`` with the keys of every mapping in it sorted.

    Rule params are compared by their ``repr``: normalised, a validated
    config section (defaults already filled in by ``validate``) gives the
    same params whether its keys come in another order or a default is
    written out.
    """
    if isinstance(value, dict):
        return {key: normalised(value[key]) for key in sorted(value)}
    if isinstance(value, list | tuple):
        return [normalised(item) for item in value]
    return value
