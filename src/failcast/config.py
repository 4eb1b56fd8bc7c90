"""The experiment configuration: loading and validation.

The JSON Schema in ``workflow/schemas/config.schema.yaml`` is the one
description of every key (with its default, see ``failcast.schema``); the
workflow and the command line validate against it the same way, so a bad key
fails with an error that names it before any simulation starts.  Beyond the
schema, ``validate`` cross-checks what no single key's schema can say (the
checks of ``failcast.config_checks``), and ``read`` refuses a YAML file
that gives one key twice.  ``load`` merges several files in order, as
Snakemake merges its ``--configfile`` files.  Every error is a ConfigError of
one line per problem.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from failcast import REPO_ROOT
from failcast.schema import SCHEMA_PATH, schema_problem

DEFAULT_CONFIG = REPO_ROOT / "config" / "config.yaml"
# sections renamed since an earlier release: old name -> (new name, release)
RENAMED_SECTIONS = {"benchmark": ("tradeoff", "0.2.0")}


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
    from snakemake.utils import validate as snakemake_validate

    from failcast.config_checks import cross_check, geometry_key

    for old, (new, release) in RENAMED_SECTIONS.items():
        if old in config:
            raise ConfigError(
                f"config section '{old}:' is called '{new}:' since failcast {release}: rename it"
            )
    problem = schema_problem(config)
    if problem:
        raise ConfigError(problem)
    snakemake_validate(config, str(SCHEMA_PATH), set_default=True)  # fills in the defaults
    override = config["sample"].get("geometry_override")
    for rock_id, rock in config["rocks"].items():
        if override:
            rock["geometry"] = {**rock["geometry"], **override}
        geometry = rock["geometry"]
        if geometry["r_min"] > geometry["r_max"]:
            raise ConfigError(
                f"{geometry_key(config, rock_id)}: radius range inverted "
                f"({geometry_key(config, rock_id, 'r_min')} {geometry['r_min']} > "
                f"{geometry_key(config, rock_id, 'r_max')} {geometry['r_max']})"
            )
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
                raise ConfigError(
                    f"{key_node.start_mark.name}: key {key!r} given twice "
                    f"(lines {seen[key] + 1} and {key_node.start_mark.line + 1})"
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def read(path: Path | str) -> dict:
    """A YAML config file's sections, unvalidated (an empty file has none).

    Raises
    ------
    ConfigError
        The file is missing, is no YAML mapping, or gives one key twice.
    """
    try:
        with open(path) as handle:
            sections = yaml.load(handle, Loader=_UniqueKeyLoader)
    except FileNotFoundError:
        raise ConfigError(f"no config file {path}") from None
    except IsADirectoryError:
        raise ConfigError(f"{path} is a directory, not a config file") from None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark
        raise ConfigError(
            f"{path}, line {mark.line + 1}, column {mark.column + 1}: not valid YAML: "
            f"{error.problem}"
        ) from None
    if sections is None:
        return {}
    if not isinstance(sections, dict):
        raise ConfigError(
            f"{path}: not a mapping of config sections but a {type(sections).__name__}"
        )
    return sections


def load(*paths: Path | str) -> dict:
    """Read config files (by default ``DEFAULT_CONFIG``), each merged over those before
    it as Snakemake merges ``--configfile`` files, and validate the result."""
    from snakemake.utils import update_config

    paths = paths or (DEFAULT_CONFIG,)
    config: dict = {}
    for path in paths:
        update_config(config, read(path))
    if "rocks" not in config:
        raise ConfigError(
            f"{' '.join(map(str, paths))}: no rocks: section; a file that changes some "
            "sections only, like config/smoke.yaml, goes after a whole config "
            "(config/config.yaml config/smoke.yaml)"
        )
    return validate(config)


def rock(config: dict, rock_id: str) -> dict:
    """The settings of the config's rock ``rock_id``; a ConfigError names the known ones."""
    if rock_id not in config["rocks"]:
        raise ConfigError(f"no rock {rock_id!r} in the config; known: {', '.join(config['rocks'])}")
    return config["rocks"][rock_id]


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
