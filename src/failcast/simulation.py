"""One uniaxial compression run: sample, deck, LIGGGHTS, checkpoint table, macro-properties.

``run_compression`` is the unit the study repeats: it packs and bonds a
cylinder (or takes a packed one), renders ``liggghts_templates/compression.in``,
runs the engine and leaves in the run folder

- ``checkpoints.parquet``: one row per checkpoint (step, time, platen
  displacement, axial strain and stress, lateral strain, the seven features,
  broken bonds, time to failure);
- ``macro.json``: E, UCS, Poisson's ratio, critical strain, failure time, and
  what the run was (particles, bonds, time step, wall time, parameters).

Both are written atomically and last, so a folder holding them holds a
finished run.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from failcast import engine, packers, packing
from failcast.atomic import staged, write_text
from failcast.deck import render, write_platen_stl
from failcast.macro import macro_properties, with_time_to_failure
from failcast.sanity import check_run

FEATURES = ["vx_mean", "vx_std", "vy_mean", "vy_std", "vz_mean", "vz_std", "bonds"]
CHECKPOINT_COLUMNS = ["step", "time", "displacement", "strain", "stress", "lateral_strain",
                      *FEATURES, "broken_bonds", "particles", "kinetic_energy"]


@dataclass(frozen=True)
class Sample:
    """A bonded cylinder's geometry and material (SI)."""

    radius: float
    height: float
    r_min: float
    r_max: float
    density: float
    seed: int
    gap_tolerance: float = 0.05  # bond partners: surface gap <= tolerance * smaller radius
    packer: str = "failcast"  # one of failcast.packers.PACKERS
    gengeo: packers.GenGeoSettings = packers.GenGeoSettings()  # used by packer "gengeo"

    def __post_init__(self):
        if self.density <= 0:
            raise ValueError(f"density must be > 0, got {self.density}")
        if self.packer not in packers.PACKERS:
            raise ValueError(f"unknown packer {self.packer!r}; choose one of "
                             f"{', '.join(packers.PACKERS)}")

    @property
    def cross_section(self) -> float:
        """Initial cross-section (m^2): axial stress is platen force over it."""
        return math.pi * self.radius ** 2


@dataclass(frozen=True)
class MicroParameters:
    """The bond's four parameters (the paper's) plus the two optional ones."""

    E_b: float
    nu_b: float
    c_b: float
    tan_phi_b: float
    radius_multiplier: float = 1.0
    damping: float = 0.05

    def __post_init__(self):
        for name in ("E_b", "c_b", "tan_phi_b", "radius_multiplier"):
            if getattr(self, name) <= 0:
                raise ValueError(f"micro-parameter {name} must be > 0, got {getattr(self, name)}")
        # the contact model (Hertz, whose Poisson's ratio is nu_b) needs 0 <= nu_b <= 0.5
        if not 0.0 <= self.nu_b < 0.5:
            raise ValueError(f"micro-parameter nu_b must lie in [0, 0.5), got {self.nu_b}")
        if self.damping < 0:
            raise ValueError(f"micro-parameter damping must be >= 0, got {self.damping}")

    def rock_parameters(self) -> dict:
        """The parameters that describe the rock (damping is a numerical setting)."""
        return {k: v for k, v in asdict(self).items() if k != "damping"}


@dataclass(frozen=True)
class Loading:
    """How the sample is compressed and recorded."""

    platen_speed: float = 0.1  # m/s per platen: the paper's 0.2 mm/ms stroke rate
    ramp_steps: int = 2000  # platen speed ramped linearly from zero over these steps
    dt_fraction: float = 0.7  # time step as a fraction of the engine's critical step
    dt_safety: float = 1.0  # the engine refuses dt above this fraction of critical
    checkpoint_every: int = 1000
    stop_fraction: float = 0.6  # stop once stress < this fraction of the peak ...
    min_stop_strain: float = 0.0  # ... and the strain exceeds this
    max_steps: int = 400_000
    skin_fraction: float = 0.5  # neighbor skin as a fraction of r_min
    contact_delay: int = 10  # steps from a bond's break to its pair's first contact check
    friction: float = 0.6  # Coulomb friction of unbonded contacts and platens
    platen_stiffness: float = 10.0  # platen contact spring / stiffest bond's normal spring
    restitution: float = 0.5
    bending_factor: float = 0.5
    particle_dumps: bool = False  # final.data (particles, intact bonds) for the sample views

    def __post_init__(self):
        if not 0 < self.dt_fraction:
            raise ValueError(f"loading dt_fraction must be > 0, got {self.dt_fraction}")
        for name in ("platen_speed", "checkpoint_every", "max_steps", "ramp_steps", "contact_delay"):
            if getattr(self, name) <= 0:
                raise ValueError(f"loading {name} must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class RunResult:
    folder: Path
    checkpoints: pd.DataFrame
    summary: dict


def build_sample(sample: Sample, data_file: Path) -> dict:
    """Pack, bond and write the cylinder; return its statistics."""
    packed = packers.pack(sample.packer, sample.radius, sample.height, sample.r_min, sample.r_max,
                          sample.seed, sample.gengeo)
    bonds = packing.find_bonds(packed, sample.gap_tolerance)
    packing.write_liggghts_data(data_file, packed, bonds, sample.density)
    degree = np.bincount(bonds.ravel(), minlength=len(packed.radii))
    return {
        "particles": int(len(packed.radii)), "bonds": int(len(bonds)),
        "solid_fraction": packed.solid_fraction(),
        "coordination_number": packing.coordination_number(len(packed.radii), bonds),
        "max_bonds_per_particle": int(degree.max()),
    }


def render_compression_deck(folder: Path, sample: Sample, stats: dict, micro: MicroParameters,
                            loading: Loading) -> Path:
    folder = Path(folder)
    half_width = 1.5 * sample.radius
    write_platen_stl(folder / "top.stl", half_width, sample.height, "top")
    write_platen_stl(folder / "bottom.stl", half_width, 0.0, "bottom")
    skin = loading.skin_fraction * sample.r_min
    # an r_max bond's normal stiffness, pi/2 E_b r_max, times the platen factor
    platen_kn = loading.platen_stiffness * math.pi / 2 * micro.E_b * sample.r_max
    longest_bond = 2 * sample.r_max * (1 + sample.gap_tolerance)
    parameters = {
        "bonds_per_atom": stats["max_bonds_per_particle"],
        "comm_cutoff": longest_bond + skin,
        "data_file": "sample.data",
        "skin": skin,
        "contact_E": micro.E_b, "contact_nu": micro.nu_b,
        "restitution": loading.restitution, "friction": loading.friction,
        "bending_factor": loading.bending_factor, "dt_safety": loading.dt_safety,
        # at its default the keyword is left out, so the deck also runs on an
        # engine that predates it (the engine benchmark's baseline)
        "bond_options": "" if loading.contact_delay == 1 else f"contact_delay {loading.contact_delay}",
        "platen_kn": platen_kn, "platen_kt": platen_kn / (2 * (1 + micro.nu_b)),
        "E_b": micro.E_b, "nu_b": micro.nu_b, "c_b": micro.c_b, "tan_phi_b": micro.tan_phi_b,
        "radius_multiplier": micro.radius_multiplier, "bond_damping": micro.damping,
        "top_stl": "top.stl", "bottom_stl": "bottom.stl",
        "height": sample.height, "cross_section": sample.cross_section,
        "checkpoint_every": loading.checkpoint_every, "dt_fraction": loading.dt_fraction,
        "platen_speed": loading.platen_speed, "ramp_steps": loading.ramp_steps,
        "checkpoint_file": "checkpoints.txt",
        "final_state": _final_state_commands(loading.particle_dumps),
        "stop_fraction": loading.stop_fraction, "min_stop_strain": loading.min_stop_strain,
        "max_steps": loading.max_steps,
    }
    deck = folder / "in.compression"
    write_text(deck, render("compression.in", parameters))
    return deck


def _final_state_commands(wanted: bool) -> str:
    """After failure: a data file of the particles and the bonds still intact
    (broken bonds have type 0, which write_data leaves out)."""
    return "write_data final.data" if wanted else "# no final-state data file"


def read_checkpoints(path: Path) -> pd.DataFrame:
    table = pd.read_csv(path, sep=r"\s+")
    if list(table.columns) != CHECKPOINT_COLUMNS:
        raise engine.EngineError(f"{path}: unexpected columns {list(table.columns)}")
    return table


def run_compression(folder: Path, sample: Sample, micro: MicroParameters, loading: Loading,
                    *, ranks: int = 1, launcher: str = "mpirun", timeout: float | None = None,
                    labels: dict | None = None, binary: Path | None = None) -> RunResult:
    """Run one compression in ``folder``; ``labels`` (run id, rock ...) go into macro.json.

    ``binary`` defaults to the engine built from the current sources."""
    binary = Path(binary) if binary else engine.binary_path()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for finished in ("checkpoints.parquet", "macro.json"):
        (folder / finished).unlink(missing_ok=True)
    stats = build_sample(sample, folder / "sample.data")
    deck = render_compression_deck(folder, sample, stats, micro, loading)
    (folder / "checkpoints.txt").unlink(missing_ok=True)
    started = time.perf_counter()
    log = engine.run_deck(deck, ranks=ranks, launcher=launcher, timeout=timeout, binary=binary)
    wall_time = time.perf_counter() - started
    checkpoints = read_checkpoints(folder / "checkpoints.txt")
    check_run(checkpoints, stats["particles"], sample.cross_section)
    macro = macro_properties(checkpoints)
    checkpoints = with_time_to_failure(checkpoints, macro.failure_time)
    summary = {
        **(labels or {}), **macro.as_dict(), **stats,
        "time_step": _logged_time_step(log), "steps": int(checkpoints.step.iloc[-1]),
        "wall_time": wall_time, "ranks": ranks,
        "sample": asdict(sample), "micro": asdict(micro), "loading": asdict(loading),
        "engine": str(binary),
    }
    with staged(folder / "checkpoints.parquet") as scratch:
        checkpoints.to_parquet(scratch, index=False)
    write_text(folder / "macro.json", json.dumps(summary, indent=2, default=list) + "\n")
    return RunResult(folder, checkpoints, summary)


def _logged_time_step(log: Path) -> float:
    for line in log.read_bytes().decode(errors="replace").splitlines():
        if line.startswith("failcast: critical time step"):
            return float(line.split("dt")[-1].split()[0])
    raise engine.EngineError(f"{log}: no time step line")
