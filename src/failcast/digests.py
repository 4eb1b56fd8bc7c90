"""Content digests: a result is reused only while what it was made from is unchanged.

Settings alone do not say what a result was made from: a repacked sample, an
edited deck or a fixed packer leave them as they were.  So

- every run's ``macro.json`` records the digests of its sample file, deck
  template and engine binary (``run_digests``), which a calibration compares
  before it reads an iteration back;
- the workflow's rules take ``deck_digest`` (runs) and ``packer_digest``
  (packings) as params, so that an edit of the deck or of the packer's code
  reruns what they made, as the engine's build key does for its sources.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from failcast.deck import COMPRESSION_DECK

PACKAGE = Path(__file__).resolve().parent
# the modules a packed sample follows from, besides its settings
PACKER_SOURCES = [
    PACKAGE / name
    for name in ("packing.py", "packers.py", "gengeo_script.py", "bonding.py", "datafile.py")
]


def file_digest(path: Path | str) -> str:
    """SHA-256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def sources_digest(paths: list[Path]) -> str:
    """SHA-256 of several files, each by its name and bytes, in the order given."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def deck_digest() -> str:
    return file_digest(COMPRESSION_DECK)


def packer_digest() -> str:
    return sources_digest(PACKER_SOURCES)


def run_digests(sample_file: Path, binary: Path) -> dict[str, str]:
    """What a run's result is made from beside its parameters, by content: the
    sample file, the deck template and the engine binary."""
    return {
        "sample": file_digest(sample_file),
        "deck_template": deck_digest(),
        "engine": file_digest(binary),
    }
