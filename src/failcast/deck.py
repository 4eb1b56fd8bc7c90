"""Render LIGGGHTS decks from ``liggghts_templates/`` and write platen meshes.

Templates mark parameters as ``{{name}}`` (LIGGGHTS itself owns ``${name}``).
Rendering fails on a parameter the template lacks or one it needs but was
not given, so a deck never runs with a silently missing value.
"""

from __future__ import annotations

import re
from pathlib import Path

from failcast import REPO_ROOT
from failcast.atomic import write_text

TEMPLATE_DIR = REPO_ROOT / "liggghts_templates"
COMPRESSION_DECK = TEMPLATE_DIR / "compression.in"  # the study's one deck
PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}\}")


class DeckError(ValueError):
    """A template and its parameters do not fit together."""


def render(template: str | Path, parameters: dict[str, object]) -> str:
    path = Path(template)
    if not path.is_absolute():
        path = TEMPLATE_DIR / path
    text = path.read_text()
    wanted = set(PLACEHOLDER.findall(text))
    missing = sorted(wanted - parameters.keys())
    unused = sorted(parameters.keys() - wanted)
    if missing:
        raise DeckError(f"{path.name}: parameters missing: {', '.join(missing)}")
    if unused:
        raise DeckError(f"{path.name}: parameters not in the template: {', '.join(unused)}")
    return PLACEHOLDER.sub(lambda match: _format(parameters[match.group(1)]), text)


def _format(value: object) -> str:
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_platen_stl(path: Path, half_width: float, height: float, name: str) -> None:
    """A square platen of side ``2*half_width`` at ``z = height`` (two triangles)."""
    corners = [
        (-half_width, -half_width),
        (half_width, -half_width),
        (half_width, half_width),
        (-half_width, half_width),
    ]
    triangles = [(0, 1, 2), (0, 2, 3)]
    lines = [f"solid {name}"]
    for triangle in triangles:
        lines.append("  facet normal 0 0 1")
        lines.append("    outer loop")
        for corner in triangle:
            x, y = corners[corner]
            lines.append(f"      vertex {x:.17g} {y:.17g} {height:.17g}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    write_text(path, "\n".join(lines) + "\n")
