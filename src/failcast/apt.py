"""Debian packages installed with apt-get: the project's one place that does.

The engine build needs a compiler and Open MPI, the GenGeo packer Debian's
``python3-gengeo``, the ESyS-Particle validation ``esys-particle``: each asks
here, and jobs of one workflow that ask at once install once.
"""

from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from pathlib import Path

APT_LOCK_TIMEOUT = 900  # s: another job may hold the apt lock


class AptError(RuntimeError):
    """Debian packages could not be installed."""


def apt_get(*arguments: str) -> list[str]:
    """An unattended apt-get command line that waits for a package lock another job holds."""
    return [
        "env",
        "DEBIAN_FRONTEND=noninteractive",
        "apt-get",
        "-o",
        f"DPkg::Lock::Timeout={APT_LOCK_TIMEOUT}",
        *arguments,
    ]


def run_logged(command: list[str], log: Path) -> None:
    """Run ``command`` with its output appended to ``log``; a failure names both."""
    with open(log, "ab") as handle:
        result = subprocess.run(command, stdout=handle, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        raise AptError(f"command failed ({result.returncode}): {' '.join(command)}; see {log}")


def install_debian_packages(
    packages: list[str], log: Path, present: Callable[[], bool] | None = None
) -> None:
    """Install Debian packages with apt-get.

    Parameters
    ----------
    packages : list of str
        Debian package names.
    log : Path
        apt-get's output is appended here; an error names it.
    present : callable, optional
        Says whether what the packages provide is there.  Jobs of one workflow
        may ask for the same packages at once: one installs while the others
        wait on a lock, then skip the install when ``present()`` is true.

    Raises
    ------
    AptError
        Not root, no apt-get, or apt-get failed (the message names ``log``).
    """
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        raise AptError(f"installing needs root and apt-get; install: {' '.join(packages)}")
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    with open(Path(tempfile.gettempdir()) / "failcast-apt-install.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if present is not None and present():
            return
        run_logged(apt_get("update", "-q"), log)
        run_logged(apt_get("install", "-y", "-q", *packages), log)
