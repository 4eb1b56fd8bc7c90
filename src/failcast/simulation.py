"""One uniaxial compression run: sample, deck, LIGGGHTS, checkpoint table, macro-properties.

``run_compression`` is the unit the study repeats: it packs and bonds a
cylinder (or takes a packed one), renders ``liggghts_templates/compression.in``,
runs the engine and leaves in the run folder

- ``checkpoints.parquet``: one row per checkpoint (step, time, platen
  displacement, axial strain and stress, lateral strain, the seven features
  and the window statistics,
  broken bonds, time to failure);
- ``macro.json``: E, UCS, Poisson's ratio, critical strain, failure time, and
  what the run was (particles, bonds, time step, wall time, parameters, why
  it stopped);
- ``breaks.parquet``: the engine's catalogue of bond breaks, one row per
  broken bond (``failcast.catalogue``), written just before the two;
- ``dumps/particles.<step>.gz``: particle frames every ``loading.dump_every``
  steps, if asked for (``failcast.dumps``).

Both are written atomically and last, so a folder holding them holds a
finished run.  ``stop.json`` records why every run stopped, a refused one
too: ``failed`` (the only reason a run is kept), ``step_cap`` or ``error``,
with the message of its refusal.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
import pandas as pd

from failcast import bonding, catalogue, dumps, engine, packers, packing
from failcast.atomic import write_parquet, write_text
from failcast.compression_deck import BREAKS_FILE, render_compression_deck, write_deck_sample
from failcast.datafile import read_data_file
from failcast.digests import run_digests
from failcast.macro import (
    ERROR,
    MacroError,
    check_stop,
    macro_properties,
    with_time_to_failure,
)
from failcast.parameters import (
    STABLE_DT_FRACTION,
    Loading,
    MicroParameters,
    Sample,
)
from failcast.progress import CheckpointProgress
from failcast.quantities import CHECKPOINT_COLUMNS
from failcast.run_folder import locked
from failcast.sanity import UnphysicalRun, check_run, check_sample

# what a run leaves in its folder that a rerun must not take for its own; the
# engine's log goes too (``engine.run_deck``)
EARLIER_RUN_FILES = (
    "macro.json",
    "checkpoints.parquet",
    "breaks.parquet",
    "stop.json",
    "checkpoints.txt",
    BREAKS_FILE,
    "final.data",
)


@dataclass(frozen=True)
class RunResult:
    folder: Path
    checkpoints: pd.DataFrame
    summary: dict


def pack_sample(sample: Sample, data_file: Path, progress: TextIO | None = None) -> None:
    """Pack (with the sample's packer) and bond the cylinder; write it as a LIGGGHTS
    data file, saying what it does on ``progress`` if given."""
    started = time.perf_counter()
    if progress is not None:
        print(
            f"packing a cylinder of radius {sample.radius * 1e3:g} mm and height "
            f"{sample.height * 1e3:g} mm, radii {sample.r_min * 1e3:g}-{sample.r_max * 1e3:g} mm, "
            f"with the {sample.packer} packer, seed {sample.seed}",
            file=progress,
            flush=True,
        )
    packed = packers.pack(
        sample.packer,
        sample.radius,
        sample.height,
        sample.r_min,
        sample.r_max,
        sample.seed,
        sample.gengeo,
    )
    bonds = bonding.find_bonds(packed, sample.gap_tolerance)
    bonding.write_liggghts_data(data_file, packed, bonds, sample.density)
    if progress is not None:
        stats = sample_statistics(Path(data_file), sample)
        print(
            f"wrote {data_file} in {time.perf_counter() - started:.1f} s: "
            f"{stats['particles']} particles, {stats['bonds']} bonds, solid fraction "
            f"{stats['solid_fraction']:.3f}, coordination number {stats['coordination_number']:.2f}",
            file=progress,
            flush=True,
        )


def packed_cylinder(data_file: Path, sample: Sample) -> tuple[packing.Packing, np.ndarray]:
    """A packed sample's data file as the packing of ``sample``'s cylinder, and its bonds."""
    spheres = read_data_file(data_file)
    cylinder = packing.Packing(spheres.positions, spheres.radii, sample.radius, sample.height)
    return cylinder, spheres.bonds


def sample_statistics(data_file: Path, sample: Sample) -> dict:
    """Particles, bonds, solid fraction and coordination of a packed sample's data file."""
    cylinder, bonds = packed_cylinder(data_file, sample)
    particles = len(cylinder.radii)
    degree = np.bincount(bonds.ravel(), minlength=particles)
    return {
        "particles": particles,
        "bonds": int(len(bonds)),
        "solid_fraction": cylinder.solid_fraction(),
        "coordination_number": bonding.coordination_number(particles, bonds),
        "max_bonds_per_particle": int(degree.max()),
    }


def read_checkpoints(path: Path, columns: list[str] = CHECKPOINT_COLUMNS) -> pd.DataFrame:
    """A checkpoint table as an engine printed it, refused unless its columns are ``columns``."""
    if not path.exists():
        raise engine.EngineError(
            f"the engine wrote no checkpoint file {path}; see the log beside it"
        )
    table = pd.read_csv(path, sep=r"\s+")
    if list(table.columns) != columns:
        raise engine.EngineError(f"{path}: unexpected columns {list(table.columns)}")
    return table


def run_compression(
    folder: Path,
    sample: Sample,
    micro: MicroParameters,
    loading: Loading,
    *,
    sample_file: Path | None = None,
    ranks: int = 1,
    launcher: str = "mpirun",
    timeout: float | None = None,
    labels: dict | None = None,
    binary: Path | None = None,
    progress: TextIO | None = None,
    failure_strain: float | None = None,
) -> RunResult:
    """Compress one bonded sample in LIGGGHTS until it has failed.

    Parameters
    ----------
    folder : Path
        Where the run's files go (created if missing), held by this process
        while it runs (``run_folder.locked``); an earlier run's files in it are
        removed first.
    sample, micro, loading : Sample, MicroParameters, Loading
        The cylinder (m, kg/m^3), the bond micro-parameters (Pa, -) and the
        loading (platen speed in m/s, time step as a fraction of the critical
        step, checkpoint interval in steps ...).
    sample_file : Path, optional
        The sample, packed and bonded (``pack_sample``); by default ``sample``
        is packed here.
    ranks : int
        MPI ranks for LIGGGHTS, started with ``launcher -n ranks`` when above 1.
    launcher : str
        The MPI launcher (``mpirun``, or ``srun`` on a cluster).
    timeout : float, optional
        Seconds after which the engine is stopped and an EngineError raised.
    labels : dict, optional
        What the run is in a study (run id, rock, split, kind); copied into
        ``macro.json``.
    binary : Path, optional
        The LIGGGHTS binary; by default the one built from the current sources.
    progress : text stream, optional
        Where to report each checkpoint while the run goes (step, strain,
        stress against the peak, broken bonds, time left); none by default.
    failure_strain : float, optional
        The axial strain at which the run is expected to peak (its rock's
        calibration's, or laboratory critical strain): the progress lines'
        time left is estimated from it (``failcast.progress``).

    Returns
    -------
    RunResult
        The folder, the checkpoint table (one row per checkpoint: step, time
        in s, platen displacement in m, axial strain, axial stress in Pa,
        lateral strain, the seven features in m/s and -, time to failure in s)
        and the summary written to ``macro.json`` (E and UCS in Pa, Poisson's
        ratio, critical strain, failure time in s, wall time in s ...).

    Raises
    ------
    FolderBusy
        Another process is writing into ``folder``.
    EngineError
        LIGGGHTS failed (the message names its log).
    UnphysicalRun, MacroError
        The run's output fails the sanity checks, defines no peak, or the run
        stopped at the step cap before failing (``StoppedBeforeFailure``).
    """
    binary = Path(binary) if binary else engine.binary_path()
    folder = Path(folder)
    with locked(folder):
        # an earlier run's files go first, its results (which mark a finished run) before
        # the rest: no stale log, checkpoint file or final state can stand for this run
        for earlier in EARLIER_RUN_FILES:
            (folder / earlier).unlink(missing_ok=True)
        dumps.prepare_frames(folder, loading.dump_every > 0)
        data_file = folder / "sample.data"
        if sample_file is None:
            pack_sample(sample, data_file)
            sample_file = data_file
        engine.check_runnable(binary)  # the digests read it
        # of the sample as given: the run's copy also declares the platens' material
        digests = run_digests(sample_file, binary)
        write_deck_sample(sample_file, data_file)
        stats = sample_statistics(data_file, sample)
        deck = render_compression_deck(folder, sample, stats, micro, loading)
        started = time.perf_counter()
        stop_reason = ERROR
        try:
            check_sample(packed_cylinder(data_file, sample)[0], sample_file)
            watcher = (
                None
                if progress is None
                else CheckpointProgress(
                    folder / "checkpoints.txt",
                    loading,
                    (labels or {}).get("run", ""),
                    progress,
                    failure_strain,
                )
            )
            log = engine.run_deck(
                deck,
                binary=binary,
                while_running=watcher,
                ranks=ranks,
                launcher=launcher,
                timeout=timeout,
            )
            wall_time = time.perf_counter() - started
            checkpoints = read_checkpoints(folder / "checkpoints.txt")
            check_run(checkpoints, stats["particles"], sample.cross_section)
            stop_reason = _logged_stop_reason(log)
            check_stop(checkpoints, stop_reason, loading.stop_fraction, loading.max_steps)
            macro = macro_properties(checkpoints)
            breaks = _checked_breaks(folder, loading, int(checkpoints.broken_bonds.iloc[-1]))
        except (engine.EngineError, UnphysicalRun, MacroError) as refused:
            explained = with_likely_cause(refused, folder, stats["particles"], loading)
            _record_stop(folder, stop_reason, str(explained))
            if explained is refused:
                raise
            raise explained from None
        _record_stop(folder, stop_reason)
        checkpoints = with_time_to_failure(checkpoints, macro.failure_time)
        summary = {
            **(labels or {}),
            **macro.as_dict(),
            **stats,
            "stop_reason": stop_reason,
            "time_step": _logged_time_step(log),
            "steps": int(checkpoints.step.iloc[-1]),
            "wall_time": wall_time,
            "ranks": ranks,
            "sample": asdict(sample),
            "micro": asdict(micro),
            "loading": asdict(loading),
            "engine": str(binary),
            "digests": digests,
        }
        if breaks is not None:
            catalogue.write_breaks(breaks, folder / "breaks.parquet")
        write_parquet(checkpoints, folder / "checkpoints.parquet")
        write_text(folder / "macro.json", json.dumps(summary, indent=2, default=list) + "\n")
        return RunResult(folder, checkpoints, summary)


def _checked_breaks(folder: Path, loading: Loading, broken_bonds: int) -> pd.DataFrame | None:
    """The engine's catalogue of the run's breaks (None when it was not asked for),
    checked against the broken bonds that compute bond/broken counted at the stop."""
    if not loading.break_catalogue:
        return None
    breaks = catalogue.read_engine_breaks(folder / BREAKS_FILE)
    catalogue.check_count(breaks, broken_bonds, folder / BREAKS_FILE)
    return breaks


def with_likely_cause(
    error: Exception, folder: Path, particles: int, loading: Loading
) -> Exception:
    """``error``, led by its likely cause where the engine's own words do not give it:
    a blow-up ends in "Bond atoms ... missing", a sample that flew apart in
    "Divide by 0 in variable formula" (the lateral strain of an empty middle)."""
    unstable = (
        f"a time step or platen stiffness past stability (loading.dt_fraction "
        f"{loading.dt_fraction!r} of the critical step, stable up to {STABLE_DT_FRACTION}; "
        f"loading.platen_stiffness {loading.platen_stiffness!r})"
    )
    message = str(error)
    if "Bond atoms" in message and "missing" in message:
        cause = (
            "the run blew up: bonded particles flew further apart than LIGGGHTS follows "
            f"them; likely cause: {unstable}"
        )
    elif "Divide by 0 in variable formula" in message:
        cause = (
            f"the sample flew apart{_particles_left(folder / 'checkpoints.txt', particles)}; "
            f"likely cause: grains that overlap at the start (the sample file), or {unstable}"
        )
    else:
        return error
    return engine.EngineError(f"{cause}\n{message}")


def _particles_left(checkpoints: Path, particles: int) -> str:
    """How many of the sample's particles the last checkpoint still had, if it was written."""
    try:
        last = read_checkpoints(checkpoints).iloc[-1]
    except (engine.EngineError, IndexError, ValueError):  # none written, or only its header
        return ""
    return f" ({int(last.particles)} of {particles} particles left at step {int(last.step)})"


def _record_stop(folder: Path, reason: str, message: str | None = None) -> None:
    """``stop.json``: why the run stopped, and why it was refused if it was."""
    write_text(
        folder / "stop.json",
        json.dumps({"stop_reason": reason, "refused": message}, indent=2) + "\n",
    )


def _logged_stop_reason(log: Path) -> str:
    """The deck's ``stop_reason`` (``failed`` or ``step_cap``), from its last line."""
    for line in reversed(log.read_bytes().decode(errors="replace").splitlines()):
        if line.startswith("failcast: stopped at step"):
            return line.split("(", 1)[1].split(")", 1)[0]
    raise engine.EngineError(f"{log}: no stop line: the run ended before its loading loop did")


def _logged_time_step(log: Path) -> float:
    for line in log.read_bytes().decode(errors="replace").splitlines():
        if line.startswith("failcast: critical time step"):
            return float(line.split("dt")[-1].split()[0])
    raise engine.EngineError(f"{log}: no time step line")
