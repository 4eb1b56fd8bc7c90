"""The project's LIGGGHTS: ``builder`` compiles it, ``runner`` runs decks on it.

Command line: ``failcast-engine build`` (prints the binary's path) and
``failcast-engine path``.
"""

from failcast.engine.builder import EngineError, binary_path, build, build_key, version
from failcast.engine.runner import binary_from_record, check_runnable, run_deck

__all__ = [
    "EngineError",
    "binary_from_record",
    "binary_path",
    "build",
    "build_key",
    "check_runnable",
    "run_deck",
    "version",
]
