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
  it stopped).

Both are written atomically and last, so a folder holding them holds a
finished run.  ``stop.json`` records why every run stopped, a refused one
too: ``failed`` (the only reason a run is kept), ``step_cap`` or ``error``,
with the message of its refusal.
"""

from __future__ import annotations

import json
import math
import shutil
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
import pandas as pd

from failcast import engine, packers, packing
from failcast.atomic import write_parquet, write_text
from failcast.datafile import read_data_file
from failcast.deck import render, write_platen_stl
from failcast.macro import (
    ERROR,
    MacroError,
    check_stop,
    macro_properties,
    with_time_to_failure,
)
from failcast.parameters import CONTACT_MODELS, Loading, MicroParameters, Sample
from failcast.progress import CheckpointProgress
from failcast.quantities import CHECKPOINT_COLUMNS
from failcast.sanity import UnphysicalRun, check_run


@dataclass(frozen=True)
class RunResult:
    folder: Path
    checkpoints: pd.DataFrame
    summary: dict


def pack_sample(sample: Sample, data_file: Path) -> None:
    """Pack (with the sample's packer) and bond the cylinder; write it as a LIGGGHTS data file."""
    packed = packers.pack(sample.packer, sample.radius, sample.height, sample.r_min, sample.r_max,
                          sample.seed, sample.gengeo)
    bonds = packing.find_bonds(packed, sample.gap_tolerance)
    packing.write_liggghts_data(data_file, packed, bonds, sample.density)


def sample_statistics(data_file: Path, sample: Sample) -> dict:
    """Particles, bonds, solid fraction and coordination of a packed sample's data file."""
    spheres = read_data_file(data_file)
    particles, bonds = len(spheres.radii), spheres.bonds
    cylinder = packing.Packing(spheres.positions, spheres.radii, sample.radius, sample.height)
    degree = np.bincount(bonds.ravel(), minlength=particles)
    return {
        "particles": particles, "bonds": int(len(bonds)),
        "solid_fraction": cylinder.solid_fraction(),
        "coordination_number": packing.coordination_number(particles, bonds),
        "max_bonds_per_particle": int(degree.max()),
    }


def platen_spring(sample: Sample, micro: MicroParameters, loading: Loading) -> float:
    """Normal spring of a particle's contact with a platen (N/m): an r_max bond's
    normal stiffness, pi/2 E_b r_max, times ``loading.platen_stiffness``."""
    return loading.platen_stiffness * math.pi / 2 * micro.E_b * sample.r_max


def render_compression_deck(folder: Path, sample: Sample, stats: dict, micro: MicroParameters,
                            loading: Loading) -> Path:
    folder = Path(folder)
    half_width = 1.5 * sample.radius
    write_platen_stl(folder / "top.stl", half_width, sample.height, "top")
    write_platen_stl(folder / "bottom.stl", half_width, 0.0, "bottom")
    skin = loading.skin_fraction * sample.r_min
    platen_kn = platen_spring(sample, micro, loading)
    longest_bond = 2 * sample.r_max * (1 + sample.gap_tolerance)
    parameters = {
        "bonds_per_atom": stats["max_bonds_per_particle"],
        "comm_cutoff": longest_bond + skin,
        "data_file": "sample.data",
        "skin": skin,
        "contact_model": CONTACT_MODELS[loading.contact_model],
        "contact_E": micro.E_b, "contact_nu": micro.nu_b,
        "restitution": loading.restitution, "friction": loading.friction,
        "bending_factor": loading.bending_factor, "dt_safety": loading.dt_safety,
        # a keyword at the engine's default is left out: a deck that needs no
        # keyword also runs on a build without it (the engine benchmark's baselines)
        "bond_options": "" if loading.contact_delay == 1 else f"contact_delay {loading.contact_delay}",
        "bond_coeff_options": ("" if micro.stiffness_ratio == micro.isotropic_stiffness_ratio
                               else f"stiffness_ratio {micro.stiffness_ratio!r}"),
        "platen_kn": platen_kn, "platen_kt": platen_kn / (2 * (1 + micro.nu_b)),
        "E_b": micro.E_b, "nu_b": micro.nu_b, "c_b": micro.c_b, "tan_phi_b": micro.tan_phi_b,
        "radius_multiplier": micro.radius_multiplier, "bond_damping": micro.damping,
        "top_stl": "top.stl", "bottom_stl": "bottom.stl",
        "height": sample.height, "cross_section": sample.cross_section,
        "checkpoint_every": loading.checkpoint_every, "dt_fraction": loading.dt_fraction,
        **window_sampling(loading.checkpoint_every, loading.window_samples),
        "platen_speed": loading.platen_speed, "ramp_steps": loading.ramp_steps,
        "checkpoint_file": "checkpoints.txt",
        "final_state": _final_state_commands(loading.particle_dumps),
        "stop_fraction": loading.stop_fraction, "min_stop_strain": loading.min_stop_strain,
        "max_steps": loading.max_steps, "sort_every": loading.sort_every,
    }
    deck = folder / "in.compression"
    write_text(deck, render("compression.in", parameters))
    return deck


def window_sampling(checkpoint_every: int, samples: int) -> dict:
    """Every how many steps, and how often, the window statistics sample a checkpoint
    interval: ``samples`` times when that divides the interval, else every step."""
    every = checkpoint_every // samples if checkpoint_every % samples == 0 else 1
    return {"window_every": every, "window_samples": checkpoint_every // every}


def _final_state_commands(wanted: bool) -> str:
    """After failure: a data file of the particles and the bonds still intact
    (broken bonds have type 0, which write_data leaves out)."""
    return "write_data final.data" if wanted else "# no final-state data file"


def read_checkpoints(path: Path, columns: list[str] = CHECKPOINT_COLUMNS) -> pd.DataFrame:
    """A checkpoint table as an engine printed it, refused unless its columns are ``columns``."""
    if not path.exists():
        raise engine.EngineError(f"the engine wrote no checkpoint file {path}; see the log beside it")
    table = pd.read_csv(path, sep=r"\s+")
    if list(table.columns) != columns:
        raise engine.EngineError(f"{path}: unexpected columns {list(table.columns)}")
    return table


def run_compression(folder: Path, sample: Sample, micro: MicroParameters, loading: Loading,
                    *, sample_file: Path | None = None, ranks: int = 1,
                    launcher: str = "mpirun", timeout: float | None = None,
                    labels: dict | None = None, binary: Path | None = None,
                    progress: TextIO | None = None) -> RunResult:
    """Compress one bonded sample in LIGGGHTS until it has failed.

    Parameters
    ----------
    folder : Path
        Where the run's files go (created if missing; earlier results in it
        are removed first).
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
    EngineError
        LIGGGHTS failed (the message names its log).
    UnphysicalRun, MacroError
        The run's output fails the sanity checks, defines no peak, or the run
        stopped at the step cap before failing (``StoppedBeforeFailure``).
    """
    binary = Path(binary) if binary else engine.binary_path()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for finished in ("checkpoints.parquet", "macro.json", "stop.json"):
        (folder / finished).unlink(missing_ok=True)
    data_file = folder / "sample.data"
    if sample_file is None:
        pack_sample(sample, data_file)
    else:
        shutil.copyfile(sample_file, data_file)
    stats = sample_statistics(data_file, sample)
    deck = render_compression_deck(folder, sample, stats, micro, loading)
    (folder / "checkpoints.txt").unlink(missing_ok=True)
    started = time.perf_counter()
    stop_reason = ERROR
    try:
        watcher = None if progress is None else CheckpointProgress(
            folder / "checkpoints.txt", loading, (labels or {}).get("run", ""), progress)
        log = engine.run_deck(deck, ranks=ranks, launcher=launcher, timeout=timeout,
                              binary=binary, while_running=watcher)
        wall_time = time.perf_counter() - started
        checkpoints = read_checkpoints(folder / "checkpoints.txt")
        check_run(checkpoints, stats["particles"], sample.cross_section)
        stop_reason = _logged_stop_reason(log)
        check_stop(checkpoints, stop_reason, loading.stop_fraction, loading.max_steps)
        macro = macro_properties(checkpoints)
    except (engine.EngineError, UnphysicalRun, MacroError) as refused:
        _record_stop(folder, stop_reason, str(refused))
        raise
    _record_stop(folder, stop_reason)
    checkpoints = with_time_to_failure(checkpoints, macro.failure_time)
    summary = {
        **(labels or {}), **macro.as_dict(), **stats, "stop_reason": stop_reason,
        "time_step": _logged_time_step(log), "steps": int(checkpoints.step.iloc[-1]),
        "wall_time": wall_time, "ranks": ranks,
        "sample": asdict(sample), "micro": asdict(micro), "loading": asdict(loading),
        "engine": str(binary),
    }
    write_parquet(checkpoints, folder / "checkpoints.parquet")
    write_text(folder / "macro.json", json.dumps(summary, indent=2, default=list) + "\n")
    return RunResult(folder, checkpoints, summary)


def _record_stop(folder: Path, reason: str, message: str | None = None) -> None:
    """``stop.json``: why the run stopped, and why it was refused if it was."""
    write_text(folder / "stop.json",
               json.dumps({"stop_reason": reason, "refused": message}, indent=2) + "\n")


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
