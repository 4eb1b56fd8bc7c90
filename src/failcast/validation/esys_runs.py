"""Validation against ESyS-Particle: samples in both engines, side by side.

The paper ran ESyS-Particle 2.3; failcast runs its own LIGGGHTS bond.  Here
each sample is packed and bonded by failcast and compressed from the same
data file by failcast's LIGGGHTS (``run_compression``) at the study's own
settings and by ESyS-Particle (``esys_driver.py`` under Debian's
``esysparticle``), with the same particles, the same bond list, the same
platen speed and ramp, the same time step, global viscosity and
checkpoints.  Both checkpoint tables go through the same reader and
``macro_properties``, so E, UCS, Poisson's ratio and critical strain are
defined identically; E is also measured from the axial strain of the
middle half of the sample (``mid_strain``), which the platens' contact
does not enter.

The study's defaults are ESyS-Particle's conventions (ESyS facts read from
its 2.3.5 source): the bond radius half the initial centre distance, the
slip from both spins with the arm L/2 and the torques with r_i L/(r_i + r_j)
(``lever_arm esys``), half of k_b times the angle as bending moment, a
bond's load applied in the step it breaks and its pair's linear frictional
contact (``FrictionPrms``, stiffness from E_b, no dashpot) from the next,
frictionless platens with a spring pi r K per particle, no bond dashpots.
``driver_settings`` refuses a loading that leaves them (``ESYS_LOADING``):
ESyS could not run it.  ``switch_table`` turns the former study's settings
(``parameters.FORMER_STUDY``) into ESyS's one switch at a time.  What still
differs by construction:

- bond: ESyS's BrittleBeam is a total formulation (forces from the current
  relative position and orientation), failcast's incremental (shear force
  and moments accumulated from increments).  ESyS's rest length is
  r_i + r_j, not the initial distance, so a bond created across a gap starts
  in tension there: the strongest pulls break at once and shake the sample.
  The validation therefore bonds touching pairs only by default
  (``validation.gap_tolerance``);
- unbonded contacts: ESyS's Coulomb friction has a static and a dynamic
  coefficient, both set to the loading's one;
- platens: ESyS's walls are planes, failcast's meshes of two triangles;
- integration: ESyS steps velocities then positions (symplectic Euler),
  LIGGGHTS uses velocity Verlet.

Core-seconds are the processor time of each engine's process tree (its MPI
ranks included, ESyS's steering master rank too), read from the operating
system's accounting of finished child processes; wall time is the elapsed
time of the engine's command.
"""

from __future__ import annotations

import json
import re
import resource
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from failcast.apt import AptError, install_debian_packages
from failcast.atomic import write_text
from failcast.compression_deck import platen_modulus
from failcast.engine.launch import launched
from failcast.macro import MacroProperties, elastic_modulus, macro_properties
from failcast.parameters import (
    Loading,
    MicroParameters,
    Sample,
)
from failcast.quantities import CHECKPOINT_COLUMNS, WINDOW_COLUMNS
from failcast.sanity import UnphysicalRun, check_run
from failcast.schema import default
from failcast.simulation import pack_sample, read_checkpoints, run_compression

ESYS_PACKAGES = ["esys-particle", "python3-gengeo"]
DRIVER = Path(__file__).with_name("esys_driver.py")
# what the ESyS driver writes: the deck's checkpoint columns without its window statistics
ESYS_COLUMNS = [column for column in CHECKPOINT_COLUMNS if column not in WINDOW_COLUMNS]
# the loading settings ESyS-Particle's model has (and the study's defaults):
# its linear frictional contact, without a dashpot, from the step after a
# break; half of k_b times the bending angle as bending moment; ESyS's slip,
# lever arms and breaking step; frictionless walls with a spring pi r K
ESYS_LOADING = {
    "contact_model": "linear",
    "restitution": 1.0,
    "contact_delay": 1,
    "bending_factor": 0.5,
    "lever_arm": "esys",
    "breaking_step": "loaded",
    "platen_spring": "radius",
    "platen_friction": 0.0,
}
# a rank waiting for another yields its core (Open MPI otherwise spins)
YIELD_WHEN_IDLE = {"OMPI_MCA_mpi_yield_when_idle": "1"}


class EsysError(RuntimeError):
    """ESyS-Particle could not be installed, or a run of it failed."""


def esys_installed() -> bool:
    """Whether Debian's ESyS-Particle (``esysparticle``) and ``mpirun`` are present."""
    return shutil.which("esysparticle") is not None and shutil.which("mpirun") is not None


def ensure_esys(log: Path) -> None:
    """Install ESyS-Particle and GenGeo from Debian if missing, as the engine
    build installs its compiler; apt-get's output goes to ``log``."""
    if esys_installed():
        return
    try:
        install_debian_packages(ESYS_PACKAGES, log, present=esys_installed)
    except AptError as error:
        raise EsysError(f"ESyS-Particle is missing and could not be installed: {error}") from None
    if not esys_installed():
        raise EsysError(
            f"installed {' '.join(ESYS_PACKAGES)}, yet esysparticle or mpirun is "
            f"still missing; see {log}"
        )


@dataclass(frozen=True)
class EsysSettings:
    """How ESyS runs: worker processes (plus its master rank, so at least two
    MPI ranks) and a time limit (s)."""

    workers: int = default("validation", "ranks")
    timeout: float | None = default("validation", "timeout")

    def __post_init__(self):
        if self.workers < 1:
            raise ValueError(f"ESyS needs at least one worker process, got {self.workers}")


def driver_settings(
    folder: Path,
    data_file: Path,
    sample: Sample,
    micro: MicroParameters,
    loading: Loading,
    time_step: float,
    esys: EsysSettings,
) -> dict:
    """The driver's run description (SI), as ``esys_driver.py`` documents it.

    Raises
    ------
    ValueError
        A setting ESyS-Particle cannot express: a bond radius multiplier, a
        stiffness ratio other than 2(1 + nu_b), bond dashpots, or a loading
        setting other than ``ESYS_LOADING`` says.
    """
    if micro.radius_multiplier != 1.0:
        raise ValueError(
            f"radius_multiplier {micro.radius_multiplier}: ESyS's BrittleBeamPrms "
            "has none (its bond radius is half the bond's length)"
        )
    if not np.isclose(micro.stiffness_ratio, micro.isotropic_stiffness_ratio):
        raise ValueError(
            f"stiffness_ratio {micro.stiffness_ratio}: ESyS's BrittleBeamPrms ties "
            f"the shear spring to nu_b, 2(1 + nu_b) = "
            f"{micro.isotropic_stiffness_ratio}"
        )
    if micro.damping != 0:
        raise ValueError(
            f"bond damping {micro.damping}: ESyS's BrittleBeamPrms has no dashpot "
            "(loading.viscosity damps both engines alike)"
        )
    for key, value in ESYS_LOADING.items():
        if getattr(loading, key) != value:
            raise ValueError(
                f"loading {key} {getattr(loading, key)!r}: ESyS-Particle's is "
                f"{value!r} (failcast.validation.esys_runs.ESYS_LOADING)"
            )
    folder = Path(folder).resolve()
    return {
        "data_file": str(Path(data_file).resolve()),
        "checkpoints": str(folder / "checkpoints.txt"),
        "summary": str(folder / "esys.json"),
        "height": sample.height,
        "radius": sample.radius,
        "time_step": time_step,
        "platen_speed": loading.platen_speed,
        "ramp_steps": loading.ramp_steps,
        "checkpoint_every": loading.checkpoint_every,
        "stop_fraction": loading.stop_fraction,
        "min_stop_strain": loading.min_stop_strain,
        "max_steps": loading.max_steps,
        "E_b": micro.E_b,
        "nu_b": micro.nu_b,
        "c_b": micro.c_b,
        "tan_phi_b": micro.tan_phi_b,
        "friction": loading.friction,
        # an ESyS wall spring is pi r K, as failcast's platen spring
        "wall_modulus": platen_modulus(micro, loading),
        "linear_viscosity": loading.viscosity,
        "rotational_viscosity": loading.viscosity,
        "skin": loading.skin_fraction * sample.r_min,
        "workers": esys.workers,
    }


@dataclass(frozen=True)
class EngineRun:
    """One engine's compression of the sample."""

    label: str
    checkpoints: pd.DataFrame
    macro: MacroProperties
    time_step: float  # s
    wall_time: float  # s
    core_seconds: float  # s
    processes: int
    sanity: str  # "passed", or what the sanity check found

    @property
    def broken_at_peak(self) -> float:
        """Broken-bond fraction at the stress peak."""
        return float(self.checkpoints.bonds[self.checkpoints.step == self.macro.peak_step].iloc[0])

    @property
    def youngs_modulus_mid(self) -> float:
        """E (Pa) from the axial strain of the middle half of the sample."""
        return elastic_modulus(self.checkpoints, "mid_strain")


def _children_cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_esys(
    folder: Path,
    data_file: Path,
    sample: Sample,
    micro: MicroParameters,
    loading: Loading,
    time_step: float,
    esys: EsysSettings,
    label: str = "ESyS-Particle",
) -> EngineRun:
    """Compress the sample of ``data_file`` in ESyS-Particle, in ``folder``.

    Parameters
    ----------
    folder : Path
        Where the driver's files go (``run.json``, ``checkpoints.txt``,
        ``esys.json``, ``esys.log``).
    data_file : Path
        The packed, bonded sample (a failcast data file).
    sample, micro, loading : Sample, MicroParameters, Loading
        As for ``run_compression`` (SI units), within what ESyS can express
        (``driver_settings``); ``loading.viscosity`` is ESyS's global damping.
    time_step : float
        The time step (s), used as given: the validation passes the step the
        LIGGGHTS engine chose for the same sample.
    esys : EsysSettings
        Worker processes, time limit.

    Returns
    -------
    EngineRun
        The checkpoint table (the deck's columns less its window statistics,
        SI), macro-properties, wall time and core-seconds (s), the sanity
        check's verdict.

    Raises
    ------
    EsysError
        The run failed or timed out; the message names the driver's error and its log.
    """
    folder = Path(folder).resolve()  # the driver runs in it
    folder.mkdir(parents=True, exist_ok=True)
    for finished in ("checkpoints.txt", "esys.json"):
        (folder / finished).unlink(missing_ok=True)
    settings = driver_settings(folder, data_file, sample, micro, loading, time_step, esys)
    write_text(folder / "run.json", json.dumps(settings, indent=2) + "\n")
    log = folder / "esys.log"
    cpu_before, started = _children_cpu_seconds(), time.perf_counter()
    # ESyS's master rank only steers: one worker makes two ranks
    with launched(
        ["esysparticle", str(DRIVER), str(folder / "run.json")], ranks=esys.workers + 1
    ) as (command, environment):
        # master and workers meet several times a step; on a shared machine a rank
        # that waits by spinning keeps the core from the rank it waits for
        environment = {**YIELD_WHEN_IDLE, **environment}
        try:
            with open(log, "w") as handle:
                result = subprocess.run(
                    command,
                    cwd=folder,
                    stdout=handle,
                    stderr=subprocess.STDOUT,
                    timeout=esys.timeout,
                    env=environment,
                )
        except subprocess.TimeoutExpired:
            raise EsysError(f"ESyS-Particle timed out after {esys.timeout} s; log: {log}") from None
    wall_time = time.perf_counter() - started
    core_seconds = _children_cpu_seconds() - cpu_before
    if result.returncode != 0 or not (folder / "esys.json").exists():
        raise EsysError(
            f"ESyS-Particle failed (exit {result.returncode}): {_last_error_line(log)}; log: {log}"
        )
    checkpoints = read_checkpoints(folder / "checkpoints.txt", ESYS_COLUMNS)
    summary = json.loads((folder / "esys.json").read_text())
    return EngineRun(
        label,
        checkpoints,
        macro_properties(checkpoints),
        time_step,
        wall_time,
        core_seconds,
        esys.workers + 1,
        _sanity(checkpoints, summary["particles"], sample.cross_section),
    )


PYTHON_ERROR = re.compile(r"^[A-Za-z_.]*(Error|Exception): ")


def _last_error_line(log: Path) -> str:
    """The driver's exception (the last line of its traceback), if it raised one."""
    lines = log.read_text(errors="replace").splitlines()
    errors = [line.strip() for line in lines if PYTHON_ERROR.match(line)]
    return errors[-1][:300] if errors else "no Python error in the log"


def _sanity(checkpoints: pd.DataFrame, particles: int, cross_section: float) -> str:
    try:
        check_run(checkpoints, particles, cross_section)
    except UnphysicalRun as found:
        return str(found).split(", ")[0]  # what was found, without the explanation
    return "passed"


def run_liggghts(
    folder: Path,
    data_file: Path,
    sample: Sample,
    micro: MicroParameters,
    loading: Loading,
    *,
    ranks: int,
    binary: Path | None,
    label: str,
) -> EngineRun:
    """failcast's compression of the sample in ``data_file`` (``run_compression``
    refuses a run that fails its sanity check)."""
    cpu_before = _children_cpu_seconds()
    result = run_compression(
        folder, sample, micro, loading, sample_file=data_file, ranks=ranks, binary=binary
    )
    core_seconds = _children_cpu_seconds() - cpu_before
    summary = result.summary
    return EngineRun(
        label,
        result.checkpoints,
        macro_properties(result.checkpoints),
        summary["time_step"],
        summary["wall_time"],
        core_seconds,
        ranks,
        "passed",
    )


# quantity: (label, unit, scale from SI to the unit)


def validate(
    folder: Path,
    sample: Sample,
    micro: MicroParameters,
    loading: Loading,
    *,
    esys: EsysSettings,
    ranks: int = default("validation", "ranks"),
    binary: Path | None = None,
) -> list[EngineRun]:
    """Both engines on one sample, at the settings given (the study's).

    Packs and bonds ``sample`` into ``folder/sample.data``, then compresses it
    with failcast's LIGGGHTS at ``micro`` and ``loading`` and with
    ESyS-Particle at that run's time step and the same settings.

    Returns
    -------
    list of EngineRun
        LIGGGHTS, then ESyS; each engine's files stay in a subfolder of ``folder``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    data_file = folder / "sample.data"
    pack_sample(sample, data_file)
    ours = run_liggghts(
        folder / "liggghts",
        data_file,
        sample,
        micro,
        loading,
        ranks=ranks,
        binary=binary,
        label="LIGGGHTS (failcast), the study's settings",
    )
    esys_label = "ESyS-Particle" + (
        f", viscosity {loading.viscosity:g}/s" if loading.viscosity else ""
    )
    return [
        ours,
        run_esys(
            folder / "esys",
            data_file,
            sample,
            micro,
            loading,
            ours.time_step,
            esys,
            label=esys_label,
        ),
    ]


# the switches from the former study's physics to ESyS-Particle's, in the order the
# issue ranks their likely effect: a label and the settings (loading keys, and the
# bond damping) it turns to the study's
