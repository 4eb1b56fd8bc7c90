"""Atomic writes: a result file is either absent, the old one, or complete.

Every writer in the project stages its output beside the target and renames
it into place, so an interrupted step never leaves a half-written result
that looks finished.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def staged(path: Path | str) -> Iterator[Path]:
    """A scratch path beside ``path``: renamed onto it on success, removed on failure."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, scratch = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".partial")
    os.close(handle)
    try:
        yield Path(scratch)
        os.chmod(scratch, 0o666 & ~_umask())  # mkstemp makes 0600; results are for everyone
        os.replace(scratch, path)
    except BaseException:
        Path(scratch).unlink(missing_ok=True)
        raise


def write_text(path: Path | str, text: str) -> None:
    with staged(path) as scratch:
        scratch.write_text(text)


def write_parquet(frame, path: Path | str) -> None:
    """Write a pandas DataFrame as Parquet (without its index), atomically."""
    with staged(path) as scratch:
        frame.to_parquet(scratch, index=False)
