"""Validation against ESyS-Particle: one sample, both engines, side by side.

The paper ran ESyS-Particle 2.3; failcast runs its own LIGGGHTS bond.  Here
one sample is packed and bonded by failcast and compressed twice from the
same data file: by failcast's LIGGGHTS (``run_compression``) and by
ESyS-Particle (``esys_driver.py`` under Debian's ``esysparticle``), with the
same particles, the same bond list, the same platen speed and ramp, the same
time step and the same checkpoints.  Both checkpoint tables go through the
same reader and ``macro_properties``, so E, UCS, Poisson's ratio and
critical strain are defined identically.

The engine's defaults are ESyS-Particle's conventions (bond radius half the
initial centre distance, lever arm ``r_i L/(r_i + r_j)``, bending moment half
of ``k_b`` times the angle, broken pairs in a linear frictional contact with
``FrictionPrms``' stiffness from E_b).  The compared LIGGGHTS run also takes
the loading settings in which ESyS has no choice (``AS_ESYS``): the linear
contact, no contact dashpot (restitution 1: ``FrictionPrms`` is a spring and
Coulomb friction), a broken pair's contact from the next step (ESyS's
``TSubLattice::updateInteractions`` rebuilds the contacts in the step a bond
breaks), and ``driver_settings`` refuses a loading that leaves them.  What
still differs by construction (ESyS facts read from its 2.3.5 source):

- bond: ESyS's BrittleBeam is a total formulation (forces from the current
  relative position and orientation), failcast's incremental (shear force
  and moments accumulated from increments).  ESyS's rest length is
  r_i + r_j, not the initial distance, so a bond created across a gap starts
  in tension there: the strongest pulls break at once and shake the sample.
  The validation therefore bonds touching pairs only by default
  (``validation.gap_tolerance``);
- unbonded contacts: ESyS's Coulomb friction has a static and a dynamic
  coefficient, both set to the loading's one;
- platens: ESyS's walls are frictionless planes with a spring pi r K per
  particle (K chosen so an r_max particle meets failcast's platen spring);
  failcast's platens are frictional meshes with one spring for every particle;
- damping: ESyS's bond has none; the compared failcast run uses the bond
  damping ``bond_damping`` (default none) and ESyS the global viscous damping
  ``esys_viscosity`` (default none); a further failcast run at the study's
  own settings (its bond damping, contact dashpot and contact delay) shows
  what those choices change;
- integration: ESyS steps velocities then positions (symplectic Euler),
  LIGGGHTS uses velocity Verlet.

Core-seconds are the processor time of each engine's process tree (its MPI
ranks included, ESyS's steering master rank too), read from the operating
system's accounting of finished child processes; wall time is the elapsed
time of the engine's command.
"""

from __future__ import annotations

import dataclasses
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

from failcast import figures
from failcast.atomic import write_parquet, write_text
from failcast.calibration import rock_micro
from failcast.engine import binary_from_record
from failcast.engine.builder import EngineError, install_debian_packages
from failcast.engine.launch import launch
from failcast.macro import MacroProperties, macro_properties
from failcast.parameters import Loading, MicroParameters, Sample, run_parameters
from failcast.quantities import CHECKPOINT_COLUMNS, WINDOW_COLUMNS
from failcast.sanity import UnphysicalRun, check_run
from failcast.schema import default
from failcast.simulation import pack_sample, platen_spring, read_checkpoints, run_compression
from failcast.tables import write_table

ESYS_PACKAGES = ["esys-particle", "python3-gengeo"]
DRIVER = Path(__file__).with_name("esys_driver.py")
# what the ESyS driver writes: the deck's checkpoint columns without its window statistics
ESYS_COLUMNS = [column for column in CHECKPOINT_COLUMNS if column not in WINDOW_COLUMNS]
# the loading settings with which LIGGGHTS does what ESyS-Particle does: its
# linear frictional contact, without a dashpot, from the step after a break;
# half of k_b times the bending angle as bending moment
AS_ESYS = {"contact_model": "linear", "restitution": 1.0, "contact_delay": 1,
           "bending_factor": 0.5}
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
    except EngineError as error:
        raise EsysError(f"ESyS-Particle is missing and could not be installed: {error}") from None
    if not esys_installed():
        raise EsysError(f"installed {' '.join(ESYS_PACKAGES)}, yet esysparticle or mpirun is "
                        f"still missing; see {log}")


@dataclass(frozen=True)
class EsysSettings:
    """How ESyS runs: worker processes (plus its master rank, so at least two
    MPI ranks), global viscous damping (1/s, translational and rotational
    alike), and a time limit (s)."""

    workers: int = default("validation", "ranks")
    viscosity: float = default("validation", "esys_viscosity")
    timeout: float | None = default("validation", "timeout")

    def __post_init__(self):
        if self.workers < 1:
            raise ValueError(f"ESyS needs at least one worker process, got {self.workers}")
        if self.viscosity < 0:
            raise ValueError(f"ESyS viscosity must be >= 0, got {self.viscosity}")


def driver_settings(folder: Path, data_file: Path, sample: Sample, micro: MicroParameters,
                    loading: Loading, time_step: float, esys: EsysSettings) -> dict:
    """The driver's run description (SI), as ``esys_driver.py`` documents it.

    Raises
    ------
    ValueError
        A setting ESyS-Particle cannot express: a bond radius multiplier, a
        stiffness ratio other than 2(1 + nu_b), or a loading setting other
        than ``AS_ESYS`` says.
    """
    if micro.radius_multiplier != 1.0:
        raise ValueError(f"radius_multiplier {micro.radius_multiplier}: ESyS's BrittleBeamPrms "
                         "has none (its bond radius is half the bond's length)")
    if not np.isclose(micro.stiffness_ratio, micro.isotropic_stiffness_ratio):
        raise ValueError(f"stiffness_ratio {micro.stiffness_ratio}: ESyS's BrittleBeamPrms ties "
                         f"the shear spring to nu_b, 2(1 + nu_b) = "
                         f"{micro.isotropic_stiffness_ratio}")
    for key, value in AS_ESYS.items():
        if getattr(loading, key) != value:
            raise ValueError(f"loading {key} {getattr(loading, key)!r}: ESyS-Particle's is "
                             f"{value!r} (esys_validation.AS_ESYS)")
    folder = Path(folder).resolve()
    return {
        "data_file": str(Path(data_file).resolve()),
        "checkpoints": str(folder / "checkpoints.txt"),
        "summary": str(folder / "esys.json"),
        "height": sample.height, "radius": sample.radius,
        "time_step": time_step, "platen_speed": loading.platen_speed,
        "ramp_steps": loading.ramp_steps, "checkpoint_every": loading.checkpoint_every,
        "stop_fraction": loading.stop_fraction, "min_stop_strain": loading.min_stop_strain,
        "max_steps": loading.max_steps,
        "E_b": micro.E_b, "nu_b": micro.nu_b, "c_b": micro.c_b, "tan_phi_b": micro.tan_phi_b,
        "friction": loading.friction,
        # an ESyS wall spring is pi r K: an r_max particle meets failcast's platen spring
        "wall_modulus": platen_spring(sample, micro, loading) / (np.pi * sample.r_max),
        "linear_viscosity": esys.viscosity, "rotational_viscosity": esys.viscosity,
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


def _children_cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_esys(folder: Path, data_file: Path, sample: Sample, micro: MicroParameters,
             loading: Loading, time_step: float, esys: EsysSettings,
             label: str = "ESyS-Particle") -> EngineRun:
    """Compress the sample of ``data_file`` in ESyS-Particle, in ``folder``.

    Parameters
    ----------
    folder : Path
        Where the driver's files go (``run.json``, ``checkpoints.txt``,
        ``esys.json``, ``esys.log``).
    data_file : Path
        The packed, bonded sample (a failcast data file).
    sample, micro, loading : Sample, MicroParameters, Loading
        As for ``run_compression`` (SI units); ``micro.damping`` is not used
        (ESyS's bond has none).
    time_step : float
        The time step (s), used as given: the validation passes the step the
        LIGGGHTS engine chose for the same sample.
    esys : EsysSettings
        Worker processes, global viscosity, time limit.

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
    # ESyS's master rank only steers: one worker makes two ranks
    command, environment = launch(["esysparticle", str(DRIVER), str(folder / "run.json")],
                                  ranks=esys.workers + 1)
    # master and workers meet several times a step; on a shared machine a rank
    # that waits by spinning keeps the core from the rank it waits for
    environment = {**YIELD_WHEN_IDLE, **environment}
    cpu_before, started = _children_cpu_seconds(), time.perf_counter()
    try:
        with open(log, "w") as handle:
            result = subprocess.run(command, cwd=folder, stdout=handle, stderr=subprocess.STDOUT,
                                    timeout=esys.timeout, env=environment)
    except subprocess.TimeoutExpired:
        raise EsysError(f"ESyS-Particle timed out after {esys.timeout} s; log: {log}") from None
    wall_time = time.perf_counter() - started
    core_seconds = _children_cpu_seconds() - cpu_before
    if result.returncode != 0 or not (folder / "esys.json").exists():
        raise EsysError(f"ESyS-Particle failed (exit {result.returncode}): "
                        f"{_last_error_line(log)}; log: {log}")
    checkpoints = read_checkpoints(folder / "checkpoints.txt", ESYS_COLUMNS)
    summary = json.loads((folder / "esys.json").read_text())
    return EngineRun(label, checkpoints, macro_properties(checkpoints), time_step, wall_time,
                     core_seconds, esys.workers + 1,
                     _sanity(checkpoints, summary["particles"], sample.cross_section))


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


def run_liggghts(folder: Path, data_file: Path, sample: Sample, micro: MicroParameters,
                 loading: Loading, *, ranks: int, binary: Path | None, label: str) -> EngineRun:
    """failcast's compression of the sample in ``data_file`` (``run_compression``
    refuses a run that fails its sanity check)."""
    cpu_before = _children_cpu_seconds()
    result = run_compression(folder, sample, micro, loading, sample_file=data_file, ranks=ranks,
                             binary=binary)
    core_seconds = _children_cpu_seconds() - cpu_before
    summary = result.summary
    return EngineRun(label, result.checkpoints, macro_properties(result.checkpoints),
                     summary["time_step"], summary["wall_time"], core_seconds, ranks, "passed")


# quantity: (label, unit, scale from SI to the unit)
COMPARED = {
    "youngs_modulus": ("E", "GPa", 1e-9),
    "ucs": ("UCS", "MPa", 1e-6),
    "poisson_ratio": ("Poisson's ratio", "-", 1.0),
    "critical_strain": ("critical strain", "%", 100.0),
    "broken_at_peak": ("broken-bond fraction at the peak", "%", 100.0),
    "broken_first_checkpoint": ("bonds broken by the first checkpoint", "-", 1.0),
    "time_step": ("time step", "s", 1.0),
    "steps": ("steps run", "-", 1.0),
    "wall_time": ("wall time", "s", 1.0),
    "core_seconds": ("core-seconds", "s", 1.0),
    "processes": ("processes (MPI ranks)", "-", 1.0),
}


def _values(run: EngineRun) -> dict[str, float]:
    return {
        **run.macro.as_dict(), "broken_at_peak": run.broken_at_peak,
        "broken_first_checkpoint": float(run.checkpoints.broken_bonds.iloc[0]),
        "time_step": run.time_step, "steps": float(run.checkpoints.step.iloc[-1]),
        "wall_time": run.wall_time, "core_seconds": run.core_seconds,
        "processes": float(run.processes),
    }


def _significant(value: float, digits: int = 4) -> float:
    return float(f"{value:.{digits}g}")


def comparison_table(liggghts: EngineRun, esys: EngineRun,
                     others: list[EngineRun] = ()) -> pd.DataFrame:
    """One row per quantity, in the stated unit: failcast's LIGGGHTS, ESyS, their
    difference (ESyS minus LIGGGHTS, and relative to LIGGGHTS in per cent), then
    any further failcast runs; last, each run's sanity verdict."""
    ours, theirs = _values(liggghts), _values(esys)
    rows = []
    for key, (label, unit, scale) in COMPARED.items():
        a, b = ours[key] * scale, theirs[key] * scale
        row = {"quantity": label, "unit": unit, liggghts.label: _significant(a),
               esys.label: _significant(b), "ESyS - LIGGGHTS": _significant(b - a),
               "relative difference (%)": _significant(100 * (b - a) / a) if a else np.nan}
        for other in others:
            row[other.label] = _significant(_values(other)[key] * scale)
        rows.append(row)
    sanity = {"quantity": "sanity check", "unit": "", liggghts.label: liggghts.sanity,
              esys.label: esys.sanity, "ESyS - LIGGGHTS": "", "relative difference (%)": ""}
    rows.append({**sanity, **{other.label: other.sanity for other in others}})
    return pd.DataFrame(rows)


def validate(folder: Path, sample: Sample, micro: MicroParameters, loading: Loading, *,
             bond_damping: float, esys: EsysSettings, ranks: int = default("validation", "ranks"),
             study_run: bool = False, binary: Path | None = None) -> list[EngineRun]:
    """Both engines on one sample.

    Packs and bonds ``sample`` into ``folder/sample.data``, then compresses it
    with failcast's LIGGGHTS at bond damping ``bond_damping`` (fraction of
    critical) and ``loading`` with the settings of ``AS_ESYS``, with
    ESyS-Particle at that run's time step and, if ``study_run``, with
    LIGGGHTS once more at ``micro`` and ``loading`` as given (the study's
    settings).

    Returns
    -------
    list of EngineRun
        In that order; each engine's files stay in a subfolder of ``folder``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    data_file = folder / "sample.data"
    pack_sample(sample, data_file)
    as_esys = dataclasses.replace(loading, **AS_ESYS)
    compared = run_liggghts(folder / "liggghts", data_file, sample,
                            dataclasses.replace(micro, damping=bond_damping), as_esys,
                            ranks=ranks, binary=binary,
                            label=f"LIGGGHTS (failcast), bond damping {bond_damping:g}")
    esys_label = "ESyS-Particle" + (f", viscosity {esys.viscosity:g}/s" if esys.viscosity else "")
    runs = [compared, run_esys(folder / "esys", data_file, sample, micro, as_esys,
                               compared.time_step, esys, label=esys_label)]
    if study_run:
        runs.append(run_liggghts(folder / "liggghts_study_settings", data_file, sample, micro,
                                 loading, ranks=ranks, binary=binary,
                                 label="LIGGGHTS (failcast), the study's settings"))
    return runs


def write_checkpoints(runs: list[EngineRun], path: Path) -> None:
    """All runs' checkpoints in one table, labelled by engine (the columns both engines write)."""
    frame = pd.concat([run.checkpoints[ESYS_COLUMNS].assign(engine=run.label) for run in runs],
                      ignore_index=True)
    write_parquet(frame, path)


def validation_target(outputs: dict[str, str], *, engine_record: str, calibration: str | None,
                      rock_id: str, rock: dict, validation: dict, sample_settings: dict,
                      loading_settings: dict) -> list[EngineRun]:
    """The workflow's ``esys_validation``: one sample of a rock in both engines.

    Installs ESyS-Particle if needed, runs ``validate`` and writes, into
    ``outputs``: ``table`` (Markdown) and ``csv`` (``comparison_table``),
    ``figure`` (stress-strain and feature curves of every run), ``checkpoints``
    (Parquet, every run's) and ``summary`` (JSON).  The engines' own files and
    apt-get's log (``install.log``) go beside them.

    Parameters
    ----------
    outputs : dict
        Output name -> path, as above.
    engine_record : str
        The engine record (``results/engine/liggghts.json``).
    calibration : str or None
        The rock's calibration report when ``validation.paper_micro`` is false.
    rock_id, rock : str, dict
        The rock and its ``geometry`` and ``micro`` config (SI).
    validation, sample_settings, loading_settings : dict
        The config's ``validation``, ``sample`` and ``loading`` sections.
        The sample's bond gap tolerance is ``validation.gap_tolerance`` unless
        that is null.
    """
    gap_tolerance = validation["gap_tolerance"]
    if gap_tolerance is not None:
        sample_settings = {**sample_settings, "gap_tolerance": gap_tolerance}
    if validation["paper_micro"]:
        micro_source = "the config's micro-parameters"
    elif calibration is None:
        raise ValueError("validation.paper_micro is false but no calibration report was given")
    else:
        micro_source = "calibrated micro-parameters"
    sample, micro, loading = run_parameters(
        rock["geometry"], sample_settings, loading_settings,
        rock_micro(rock, None if validation["paper_micro"] else calibration),
        validation["seed"])
    folder = Path(outputs["table"]).parent
    folder.mkdir(parents=True, exist_ok=True)
    ensure_esys(folder / "install.log")
    runs = validate(folder, sample, micro, loading, bond_damping=validation["bond_damping"],
                    esys=EsysSettings(workers=validation["ranks"],
                                      viscosity=validation["esys_viscosity"],
                                      timeout=validation["timeout"]),
                    ranks=validation["ranks"],
                    study_run=validation["study_settings_run"],
                    binary=binary_from_record(engine_record))
    particles = int(runs[0].checkpoints.particles.iloc[0])
    title = (f"{rock_id}: failcast's LIGGGHTS and ESyS-Particle on one sample "
             f"({particles} particles, seed {validation['seed']}, {micro_source})")
    write_table(comparison_table(runs[0], runs[1], runs[2:]), Path(outputs["table"]),
                Path(outputs["csv"]), title)
    figures.curves_figure({run.label: run.checkpoints for run in runs},
                                     outputs["figure"], title)
    write_checkpoints(runs, Path(outputs["checkpoints"]))
    summary = {"rock": rock_id, "micro_source": micro_source,
               "sample": dataclasses.asdict(sample), "micro": dataclasses.asdict(micro),
               "loading": dataclasses.asdict(loading), "compared_loading_as_esys": AS_ESYS,
               "validation": validation,
               "esys_version": json.loads((folder / "esys" / "esys.json").read_text())[
                   "esys_version"],
               "runs": {run.label: {**_values(run), "sanity": run.sanity} for run in runs}}
    write_text(Path(outputs["summary"]), json.dumps(summary, indent=2) + "\n")
    return runs
