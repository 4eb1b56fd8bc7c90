"""What a study's results came from: the Python packages, the engine build, the machine.

Written beside each design's results (``results/<design>/environment.json``),
so that a reader of the numbers can rebuild what made them.
"""

from __future__ import annotations

import json
import os
import platform
from importlib import metadata
from pathlib import Path

from failcast import __version__
from failcast.atomic import write_text
from failcast.engine.builder import instruction_set


def installed_packages() -> list[str]:
    """``name==version`` of every installed distribution, sorted, as pip freeze lists them."""
    found = {(d.metadata["Name"] or "").lower(): d.version for d in metadata.distributions()}
    return [f"{name}=={version}" for name, version in sorted(found.items()) if name]


def _cpu_model() -> str:
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return platform.processor()
    return next(
        (line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")),
        platform.processor(),
    )


def environment(engine_record: dict) -> dict:
    """The record: failcast's version, the engine's key and version line (from the
    workflow's engine record), the platform and the installed packages."""
    return {
        "failcast": __version__,
        "engine": {
            "key": engine_record["key"],
            "version": engine_record["version"],
            "instruction_set": instruction_set(),
        },
        "platform": {
            "system": platform.platform(),
            "python": platform.python_version(),
            "machine": platform.machine(),
            "cpu": _cpu_model(),
            "cpus": os.cpu_count(),
        },
        "packages": installed_packages(),
    }


def write_environment(engine_record: Path, path: Path) -> None:
    """Write ``environment(...)`` for the engine record at ``engine_record`` to ``path``, atomically."""
    record = json.loads(Path(engine_record).read_text())
    write_text(Path(path), json.dumps(environment(record), indent=2) + "\n")
