"""This engine against LAMMPS' bonded-particle model on a hold-out sample.

``failcast-bench lammps`` packs a cylinder of the dense cylinder's size with a
seed that no benchmark, test or study uses, so that nothing in the engine was
tuned on it.  This engine compresses it at the study's settings, to failure;
LAMMPS compresses the same particles and bonds with its BPM package
(``bond_style bpm/rotational``, ``fix nve/bpm/sphere``), a Hooke contact with
history for the unbonded pairs, its end layers driven at the platen speed,
at the same time step.  This engine's cost is per particle-step before the
stress peak (its loop timers), LAMMPS' over an elastic window in which no
bond breaks; this engine's also holds what the study measures (mesh platens,
window statistics, the break catalogue), LAMMPS' holds none of it.  The two
run side by side, a core each, swapping cores every round, so that the
host's drift reaches both alike: LAMMPS runs for as many steps as take as
long as this engine's steps before the peak (timed in a run of each alone).

LAMMPS comes from the package index's ``lammps`` wheel (packaged outside the
LAMMPS project, with MPICH's wheel), which the benchmark installs on first
use into a virtual environment of its own, ``.cache/lammps`` beside the
engine's cache: MPICH must stay off the PATH whose Open MPI the engine uses.
That build is generic x86-64; this engine is built for the host's
instruction set (``failcast-engine``).
"""

from __future__ import annotations

import dataclasses
import math
import re
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np

from failcast import engine
from failcast.atomic import write_text
from failcast.bench.engine import at_once_on, loop_costs, two_cores
from failcast.bench.samples import DENSE_CYLINDER, DENSE_ROCK
from failcast.datafile import BondedSpheres, read_data_file, write_data_file
from failcast.engine.builder import CACHE_DIR, EngineError
from failcast.parameters import Loading
from failcast.simulation import pack_sample

# a seed no sample of the tests, benchmarks or default study is packed with
HOLD_OUT_CYLINDER = dataclasses.replace(DENSE_CYLINDER, seed=8191)
LAMMPS_PACKAGE = "lammps[mpi]==2025.7.22.4.0"
LAMMPS_VENV = CACHE_DIR.parent / "lammps"  # .cache/lammps beside .cache/engine
# LAMMPS' steps: a warm-up run, then the timed one (by default this many), both before any break
WARM_UP_STEPS = 500
TIMED_STEPS = 1000


class LammpsError(EngineError):
    """LAMMPS with the BPM package could not be installed, or its run failed."""


def lammps_binary() -> Path:
    """LAMMPS' ``lmp`` from the benchmark's own virtual environment, installed on first use."""
    binary = LAMMPS_VENV / "bin" / "lmp"
    if binary.exists():
        return binary
    print(
        f"failcast-bench: installing {LAMMPS_PACKAGE} into {LAMMPS_VENV} (a minute or two, once)",
        file=sys.stderr,
        flush=True,
    )
    try:
        subprocess.run([sys.executable, "-m", "venv", str(LAMMPS_VENV)], check=True)
        subprocess.run(
            [str(LAMMPS_VENV / "bin" / "python"), "-m", "pip", "install", "--quiet"]
            + ["--disable-pip-version-check", LAMMPS_PACKAGE],
            check=True,
        )
    except (OSError, subprocess.CalledProcessError) as error:
        raise LammpsError(f"could not install {LAMMPS_PACKAGE}: {error}") from None
    if not binary.exists():
        raise LammpsError(f"{LAMMPS_PACKAGE} installed no lmp in {binary.parent}")
    return binary


def bond_lengths(spheres: BondedSpheres) -> np.ndarray:
    i, j = spheres.bonds.T
    return np.linalg.norm(spheres.positions[j] - spheres.positions[i], axis=1)


def lammps_deck(
    spheres: BondedSpheres, data_file: str, dt: float, loading: Loading, timed_steps: int
) -> str:
    """A LAMMPS deck that compresses the sample between its end layers, each
    driven at the platen speed (from the first step: this engine ramps it up
    over 2000), grains touching with the loading's Coulomb friction, for
    ``timed_steps`` after a warm-up.  One bond type, whose springs and
    strengths are the dense rock's for the sample's mean bond (k_n = E A/L,
    k_s = k_n/ratio, k_t = G J/L, k_b = E I/L times the bending factor, and
    ESyS-Particle's critical loads; LAMMPS sums the four load ratios where
    this engine tests Mohr-Coulomb), and no damping."""
    micro = DENSE_ROCK
    lengths = bond_lengths(spheres)
    length = float(lengths.mean())
    radius = 0.5 * length  # ESyS-Particle's bond radius, half the rest length
    area, inertia = math.pi * radius**2, 0.25 * math.pi * radius**4
    polar = 2 * inertia
    shear_modulus = micro.E_b / micro.stiffness_ratio
    k_n, k_s = micro.E_b * area / length, shear_modulus * area / length
    k_t = shear_modulus * polar / length
    k_b = loading.bending_factor * micro.E_b * inertia / length  # the moment this engine applies
    c, tan_phi = micro.c_b, micro.tan_phi_b
    critical = (c * area / tan_phi, c * area, c * polar / radius, c * inertia / (radius * tan_phi))
    contact_k = math.pi * micro.E_b * float(spheres.radii.mean()) / 2
    r_max = float(spheres.radii.max())
    skin = 0.25 * r_max
    cutoff = max(float(lengths.max()), 2 * r_max) + 2 * skin
    z_lo, z_hi = spheres.positions[:, 2].min(), spheres.positions[:, 2].max()
    coefficients = " ".join(f"{v:.10g}" for v in (k_n, k_s, k_t, k_b, *critical))
    return f"""\
units           si
atom_style      bpm/sphere
boundary        f f f
newton          on off
comm_modify     vel yes cutoff {cutoff:.6g}
read_data       {data_file} extra/special/per/atom 64
neighbor        {skin:.6g} bin
neigh_modify    delay 0 every 1 check yes
special_bonds   lj 0.0 1.0 1.0 coul 1.0 1.0 1.0
pair_style      gran/hooke/history {contact_k:.10g} {2 * contact_k / 7:.10g} 0.0 0.0 {loading.friction} 0
pair_coeff      * *
bond_style      bpm/rotational smooth no
bond_coeff      1 {coefficients} 0.0 0.0 0.0 0.0
fix             integrate all nve/bpm/sphere
region          top_layer block INF INF INF INF {z_hi - r_max:.10g} INF
region          bottom_layer block INF INF INF INF INF {z_lo + r_max:.10g}
group           top region top_layer
group           bottom region bottom_layer
velocity        top set 0 0 {-loading.platen_speed}
velocity        bottom set 0 0 {loading.platen_speed}
fix             drive_top top setforce 0 0 0
fix             drive_bottom bottom setforce 0 0 0
compute         bonds_now all nbond/atom
compute         bonds all reduce sum c_bonds_now
thermo_style    custom step c_bonds f_drive_top[3] f_drive_bottom[3]
thermo          500
timestep        {dt:.10g}
run             {WARM_UP_STEPS}
run             {timed_steps}
"""


def run_lammps(
    folder: Path,
    spheres: BondedSpheres,
    dt: float,
    loading: Loading,
    timed_steps: int = TIMED_STEPS,
) -> dict:
    """LAMMPS' cost per particle-step over its timed run; its bonds at the
    start and the end, and the axial force on the top and bottom layers at
    the end (what holds them to the platen speed).  Refused in one line if
    LAMMPS fails, or if a bond breaks: the window is meant to be elastic."""
    folder.mkdir(parents=True, exist_ok=True)
    write_data_file(folder / "sample.lmp", spheres, "hold-out sample", atom_style="bpm/sphere")
    write_text(folder / "in.bpm", lammps_deck(spheres, "sample.lmp", dt, loading, timed_steps))
    log = folder / "log.lammps"
    log.unlink(missing_ok=True)  # an earlier run's log must not speak for this one
    run = subprocess.run(
        [str(lammps_binary()), "-in", "in.bpm", "-log", log.name, "-screen", "none"],
        cwd=folder,
        capture_output=True,
        text=True,
    )
    text = log.read_text() if log.exists() else ""
    if run.returncode != 0:
        last = (re.findall(r"ERROR.*", text) or run.stderr.strip().splitlines() or ["no log"])[-1]
        raise LammpsError(f"LAMMPS failed in {folder}: {last}")
    loops = [float(t) for t in re.findall(r"Loop time of ([0-9.eE+-]+) on", text)]
    number = r"\s+([0-9.eE+-]+)"
    thermo = [
        [float(v) for v in row] for row in re.findall(rf"^\s*\d+{number * 3}\s*$", text, re.M)
    ]
    if not loops or not thermo:
        raise LammpsError(f"LAMMPS wrote no loop times or thermo rows in {log}")
    # nbond/atom counts each bond at both its atoms
    bonds_at_start, bonds_at_end = thermo[0][0] / 2, thermo[-1][0] / 2
    if not bonds_at_start == bonds_at_end == len(spheres.bonds):
        raise LammpsError(
            f"LAMMPS held {bonds_at_start:g} then {bonds_at_end:g} of the sample's "
            f"{len(spheres.bonds)} bonds in {folder}: the timed window is not elastic"
        )
    particles = len(spheres.radii)
    return {
        "particles": particles,
        "timed_steps": timed_steps,
        "bonds_at_start": bonds_at_start,
        "bonds_at_end": bonds_at_end,
        "axial_force_top_N": thermo[-1][1],
        "axial_force_bottom_N": thermo[-1][2],
        "us_per_particle_step": round(1e6 * loops[-1] / (timed_steps * particles), 4),
    }


def lammps_benchmark(folder: Path, rounds: int) -> dict:
    """Per round, this engine's cost per particle-step before the peak and
    LAMMPS' before any break, run at once on a core each, and their ratio
    (this engine over LAMMPS); the ratio's range over the rounds."""
    if rounds < 1:
        raise ValueError(f"--rounds must be at least 1, got {rounds}")
    folder.mkdir(parents=True, exist_ok=True)
    sample_file = folder / "hold_out.data"
    pack_sample(HOLD_OUT_CYLINDER, sample_file)
    spheres = read_data_file(sample_file)
    loading = Loading()
    particles = len(spheres.radii)

    def ours_in(run_folder: Path) -> dict:
        return loop_costs(run_folder, loading, None, sample_file, HOLD_OUT_CYLINDER)

    # each alone first: the engine's time step, and as many LAMMPS steps as
    # take as long as the engine's steps before the peak (same particles)
    probe = ours_in(folder / "probe")
    dt = probe["time_step_s"]
    lammps_probe = run_lammps(folder / "lammps_probe", spheres, dt, loading)
    timed_steps = math.ceil(
        probe["us_per_particle_step_before_peak"]
        * probe["peak_step"]
        / lammps_probe["us_per_particle_step"]
    )
    cores = two_cores("the LAMMPS comparison")

    per_round = []
    for number in range(rounds):
        ours_core, theirs_core = cores if number % 2 == 0 else cores[::-1]
        ours, theirs = at_once_on(
            [ours_core, theirs_core],
            lambda: ours_in(folder / f"round{number}_this"),
            lambda: run_lammps(folder / f"round{number}_lammps", spheres, dt, loading, timed_steps),
        )
        this_cost = ours["us_per_particle_step_before_peak"]
        per_round.append(
            {
                "this_core": ours_core,
                "lammps_core": theirs_core,
                "this_us_per_particle_step_before_peak": this_cost,
                "lammps_us_per_particle_step": theirs["us_per_particle_step"],
                "lammps_axial_force_top_N": theirs["axial_force_top_N"],
                "lammps_axial_force_bottom_N": theirs["axial_force_bottom_N"],
                "cost_ratio": round(this_cost / theirs["us_per_particle_step"], 3),
            }
        )
    ratios = [r["cost_ratio"] for r in per_round]
    return {
        "sample": dataclasses.asdict(HOLD_OUT_CYLINDER),
        "particles": particles,
        "bonds": len(spheres.bonds),
        "dt_s": dt,
        "peak_step": probe["peak_step"],
        "lammps_timed_steps": timed_steps,
        "lammps": LAMMPS_PACKAGE,
        "engine": str(engine.binary_path()),
        "rounds": per_round,
        "cost_ratio_min": min(ratios),
        "cost_ratio_median": statistics.median(ratios),
        "cost_ratio_max": max(ratios),
    }
