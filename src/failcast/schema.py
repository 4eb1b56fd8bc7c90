"""The configuration schema: the one description of every config key and its default.

``workflow/schemas/config.schema.yaml`` describes each key of
``config/config.yaml`` with its default.  The workflow validates against it,
and the parameter classes take their defaults from it, so a default is
written in one place.  ``schema_problem`` says what a config breaks in one
line: the dotted key, what it may be, and for a typo the nearest known key.
"""

from __future__ import annotations

import difflib
from functools import cache

import jsonschema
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


def _resolved(node: dict) -> dict:
    """``node`` with a ``$ref`` to a definition merged in (the node's own keys win)."""
    reference = node.get("$ref")
    if not reference:
        return node
    target = schema()["definitions"][reference.rsplit("/", 1)[1]]
    return {**_resolved(target), **{k: v for k, v in node.items() if k != "$ref"}}


def _allowed(node: dict) -> str:
    """What values a key takes, as the reference table prints it."""
    if "enum" in node:
        return ", ".join(f"`{value}`" for value in node["enum"])
    if "oneOf" in node:
        return " or ".join(_allowed(_resolved(option)) or "an object" for option in node["oneOf"])
    if "const" in node:
        return f"`{node['const']}`"
    kind = node.get("type", "")
    kind = " or ".join(kind) if isinstance(kind, list) else kind
    bounds = [
        f"{sign} {node[key]}"
        for key, sign in (
            ("minimum", ">="),
            ("exclusiveMinimum", ">"),
            ("maximum", "<="),
            ("exclusiveMaximum", "<"),
        )
        if key in node
    ]
    if kind == "array" and "items" in node:
        kind = f"list of {_allowed(_resolved(node['items'])) or 'values'}"
        if node.get("minItems") == node.get("maxItems") and "minItems" in node:
            kind = f"{kind} ({node['minItems']} items)"
    return ", ".join([kind, *bounds]) if kind else ", ".join(bounds)


def _dotted(path) -> str:
    """A JSON path as the config's keys read: ``rocks.rock1.laboratory.ucs[0]``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else f".{part}" if text else str(part)
    return text


def _joined(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def schema_problem(config: dict) -> str | None:
    """What ``config`` breaks in the schema, in one line, or None: the key's dotted
    path, what it may hold, and for an unknown key the nearest known one."""
    document = schema()
    validator = jsonschema.validators.validator_for(document)(document)
    error = jsonschema.exceptions.best_match(validator.iter_errors(config))
    if error is None:
        return None
    where, node, value = _dotted(error.absolute_path), error.schema, error.instance
    if error.validator == "additionalProperties" and isinstance(value, dict):
        known = list(node.get("properties", {}))
        unknown = [key for key in value if key not in known]
        nearest = difflib.get_close_matches(unknown[0], known, n=1)
        hint = f"did you mean '{nearest[0]}'? " if nearest else ""
        return f"{_joined(where, unknown[0])}: unknown key; {hint}known: {', '.join(known)}"
    if error.validator == "required":
        missing = [key for key in error.validator_value if key not in value]
        return f"{_joined(where, missing[0])}: missing; it is required"
    allowed = _allowed(_resolved(node)).replace("`", "")
    return f"{where or 'the config'}: {error.message}" + (
        f" (allowed: {allowed})" if allowed else ""
    )


def _rows(path: str, node: dict, required: bool) -> list[str]:
    node = _resolved(node)
    rows = []
    if path:
        default_text = (
            f"`{node['default']}`" if "default" in node else ("required" if required else "")
        )
        description = node.get("description", "").replace("|", "\\|").replace("\n", " ")
        rows.append(f"| `{path}` | {_allowed(node)} | {default_text} | {description} |")
    children = node.get("properties", {})
    for key, child in children.items():
        rows += _rows(f"{path}.{key}" if path else key, child, key in node.get("required", []))
    if isinstance(node.get("additionalProperties"), dict) and not children:
        rows += _rows(f"{path}.<name>", node["additionalProperties"], False)
    return rows


def markdown_reference() -> str:
    """Every config key, its values, default and description, as a Markdown page
    (``config/README.md``, written by ``tools/config_reference.py``)."""
    document = schema()
    lines = [
        "# Configuration reference",
        "",
        "Generated from `workflow/schemas/config.schema.yaml` by "
        "`python3 tools/config_reference.py`; do not edit by hand.",
        "",
        f"{document['description']} `config/config.yaml` is the default study, "
        "`config/smoke.yaml` the smoke profile's overlay (each top-level section it gives "
        "is merged over it key by key, as `snakemake --configfile` merges files). With "
        "`calibration.enabled` the calibration replaces "
        "`rocks.<name>.micro`'s `E_b`, `c_b` and `stiffness_ratio` by fitted values "
        "(`results/calibration/<rock>.json`).",
        "",
    ]
    for section, node in document["properties"].items():
        node = _resolved(node)
        lines += [
            f"## `{section}`",
            "",
            node.get("description", ""),
            "",
            "| key | values | default | what it is |",
            "| --- | --- | --- | --- |",
            *_rows(section, node, section in document.get("required", []))[1:],
            "",
        ]
    return "\n".join(lines)
