"""One writer per run folder: an exclusive lock that ends with its holder.

Two runs writing into one folder mix their files: of two ``failcast-rock``
runs into one ``--out``, the second printed the first's UCS.  A run holds an
exclusive ``flock`` on ``<folder>/.lock`` while it writes.  The kernel drops
it when the holding process ends, however it ends (a ``kill -9`` too), so a
lock file left behind by a killed run is taken over by the next one.  The
file names its holder, so a refused writer can say who has the folder.
"""

from __future__ import annotations

import fcntl
import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

LOCK_NAME = ".lock"


class FolderBusy(RuntimeError):
    """Another process is writing into the run folder."""


def _still_named(handle, path: Path) -> bool:
    """Whether ``path`` is still the file ``handle`` has open (a holder that ended
    may have removed it between our open and our lock)."""
    try:
        return os.stat(path).st_ino == os.fstat(handle.fileno()).st_ino
    except FileNotFoundError:
        return False


@contextmanager
def locked(folder: Path | str) -> Iterator[Path]:
    """Hold ``folder`` (created if missing) for this process while the block runs.

    Raises
    ------
    FolderBusy
        Another live process holds it; the message names that process.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_NAME
    while True:
        handle = open(path, "a+")  # not inherited by the engine (PEP 446)
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            handle.close()
            raise FolderBusy(
                f"{folder} is being written by {holder} (lock {path}): wait for that "
                "run to end, or write into another folder"
            ) from None
        if _still_named(handle, path):
            break
        handle.close()
    handle.seek(0)
    handle.truncate()
    handle.write(f"pid {os.getpid()} on {socket.gethostname()}\n")
    handle.flush()
    try:
        yield folder
    finally:
        path.unlink(missing_ok=True)  # while still held: the next writer finds a fresh file
        handle.close()
