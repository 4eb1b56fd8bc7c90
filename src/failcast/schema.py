"""The configuration schema: the one description of every config key and its default.

``workflow/schemas/config.schema.yaml`` describes each key of
``config/config.yaml`` with its default.  The workflow validates against it,
and the parameter classes take their defaults from it, so a default is
written in one place.
"""

from __future__ import annotations

from functools import cache

import yaml

from failcast import REPO_ROOT

SCHEMA_PATH = REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"


@cache
def schema() -> dict:
    with open(SCHEMA_PATH) as handle:
        return yaml.safe_load(handle)


def defaults(section: str) -> dict:
    """Key -> default of one section: a top-level key (``loading``), a nested one
    (``sample.gengeo``) or a definition (``micro``)."""
    document = schema()
    first, *rest = section.split(".")
    node = document["properties"].get(first) or document["definitions"][first]
    for key in rest:
        node = node["properties"][key]
    return {key: spec["default"] for key, spec in node["properties"].items() if "default" in spec}


def default(section: str, key: str):
    """The default of one key; a KeyError names a key the schema gives no default."""
    found = defaults(section)
    if key not in found:
        raise KeyError(f"the config schema gives no default for {section}.{key}")
    return found[key]
