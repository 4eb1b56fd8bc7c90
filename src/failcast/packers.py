"""The packers a sample can be made with: the project's own, and GenGeo (the paper's).

``pack`` is the one entry point; ``sample.packer`` in the config names the packer.

- ``failcast``: ``failcast.packing.pack_cylinder``, in this Python (seconds per rock).
- ``gengeo``: GenGeo's ``InsertGenerator3D`` filling a ``CylinderVol``, the
  packer ESyS-Particle users (and the paper) use.  Debian's ``python3-gengeo``
  imports only under the system Python, so ``gengeo_script.py`` runs there
  in a subprocess and hands back a JSON file; the package is installed with
  apt-get on first use when missing (as root on Debian).  GenGeo's random
  numbers come from the C library's ``rand()``, seeded here with ``srand(seed)``,
  so a seed gives one packing.
"""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from failcast.apt import AptError, install_debian_packages
from failcast.packing import Packing, pack_cylinder
from failcast.parameters import PACKERS, GenGeoSettings

SYSTEM_PYTHON = Path("/usr/bin/python3")
GENGEO_PACKAGE = "python3-gengeo"
GENGEO_SCRIPT = Path(__file__).with_name("gengeo_script.py")
GENGEO_INSTALL_LOG = Path(tempfile.gettempdir()) / "failcast-gengeo-install.log"
C_SEED_LIMIT = 2**32  # srand takes an unsigned int


class PackerError(RuntimeError):
    """A packer is unknown, cannot be installed, or failed."""


def gengeo_arguments(settings: GenGeoSettings) -> list[str]:
    """The GenGeo script's command-line flags for ``settings``."""
    flags = [
        "--insert-fails",
        str(settings.insert_fails),
        "--max-iterations",
        str(settings.max_iterations),
        "--tolerance",
        repr(settings.tolerance_mm),
    ]
    return flags + (["--old-seeding"] if settings.old_seeding else [])


def gengeo_importable() -> bool:
    """Whether the system Python can import GenGeo."""
    if not SYSTEM_PYTHON.exists():
        return False
    probe = subprocess.run([str(SYSTEM_PYTHON), "-c", "import gengeo"], capture_output=True)
    return probe.returncode == 0


def ensure_gengeo() -> None:
    """Install Debian's GenGeo for the system Python if it cannot import it yet
    (apt-get's output goes to ``GENGEO_INSTALL_LOG``)."""
    if gengeo_importable():
        return
    try:
        install_debian_packages([GENGEO_PACKAGE], GENGEO_INSTALL_LOG, present=gengeo_importable)
    except AptError as error:
        raise PackerError(
            f"packer 'gengeo' needs Debian's {GENGEO_PACKAGE} under {SYSTEM_PYTHON}: {error}"
        ) from None
    if not gengeo_importable():
        raise PackerError(f"{GENGEO_PACKAGE} is installed but {SYSTEM_PYTHON} cannot import gengeo")


def pack_with_gengeo(
    cylinder_radius: float,
    height: float,
    r_min: float,
    r_max: float,
    seed: int,
    settings: GenGeoSettings = GenGeoSettings(),
) -> Packing:
    """Pack the cylinder 0 <= z <= height with GenGeo (SI units; radii in [r_min, r_max]).

    The result depends only on the arguments (and GenGeo's build).
    """
    if not 0 <= seed < C_SEED_LIMIT:
        raise PackerError(f"GenGeo's seed must lie in [0, 2^32), got {seed}")
    if not 0 < r_min <= r_max:
        raise PackerError(f"GenGeo needs 0 < r_min <= r_max, got r_min {r_min}, r_max {r_max}")
    ensure_gengeo()
    with tempfile.TemporaryDirectory(prefix="failcast-gengeo-") as scratch:
        out = Path(scratch) / "packing.json"
        command = [
            str(SYSTEM_PYTHON),
            str(GENGEO_SCRIPT),
            "--radius",
            repr(cylinder_radius),
            "--height",
            repr(height),
            "--r-min",
            repr(r_min),
            "--r-max",
            repr(r_max),
            "--seed",
            str(seed),
            *gengeo_arguments(settings),
            "--out",
            str(out),
        ]
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0 or not out.exists():
            raise PackerError(
                f"GenGeo packing failed ({result.returncode}): {' '.join(command)}\n"
                f"{result.stderr[-2000:]}"
            )
        record = json.loads(out.read_text())
    positions = np.array(record["positions"], dtype=float).reshape(-1, 3)
    if not len(positions):
        raise PackerError(
            f"GenGeo packed no sphere into a cylinder of radius {cylinder_radius} m "
            f"and height {height} m with radii {r_min}-{r_max} m"
        )
    return Packing(
        positions, np.array(record["radii"], dtype=float), float(cylinder_radius), float(height)
    )


def pack(
    packer: str,
    cylinder_radius: float,
    height: float,
    r_min: float,
    r_max: float,
    seed: int,
    gengeo: GenGeoSettings = GenGeoSettings(),
) -> Packing:
    """Pack the cylinder with the named packer (one of ``PACKERS``), in SI units.

    ``gengeo`` is used by the GenGeo packer only.
    """
    if packer == "failcast":
        return pack_cylinder(cylinder_radius, height, r_min, r_max, seed)
    if packer == "gengeo":
        return pack_with_gengeo(cylinder_radius, height, r_min, r_max, seed, gengeo)
    raise PackerError(f"unknown packer {packer!r}; choose one of {', '.join(PACKERS)}")
