"""ESyS-Particle's platen spring and global damping, and the time-step guard's
platen and contact springs, against answers on paper.

Single particles and unbonded pairs: the platen a two-triangle mesh as in the
compression deck (material type 2), the particles of type 1.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from failcast.datafile import BondedSpheres, write_data_file
from failcast.deck import write_platen_stl
from failcast.engine import EngineError, run_deck
from lammps_io import bonded_deck_opening, read_dump_frames

DENSITY = 2500.0
E_BOND = 1.0e9


def deck_text(loading, contact_E=E_BOND, dt=1.0e-9, platen=""):
    """Particles of ``particles.data``; ``platen`` holds the wall's commands."""
    return (
        "\n".join(
            [
                *bonded_deck_opening("particles.data", 0.0002, "hooke/cylinder"),
                f"fix m1 all property/global youngsModulus peratomtype {contact_E} {contact_E}",
                "fix m2 all property/global poissonsRatio peratomtype 0.25 0.25",
                "fix m3 all property/global coefficientRestitution peratomtypepair 2 1.0 1.0 1.0 1.0",
                "fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.0 0.0 0.0",
                "bond_style gran/brittle",
                f"bond_coeff 1 {E_BOND} 0.25 1.0e12 1.0",
                f"timestep {dt!r}",
                platen,
                "dump state all custom 1 state.dump id x y z vx vy vz fx fy fz omegax omegay omegaz",
                "dump_modify state sort id format '%d" + " %.16e" * 12 + "'",
                *loading,
            ]
        )
        + "\n"
    )


def write_particles(folder, positions, radii):
    write_data_file(
        folder / "particles.data",
        BondedSpheres(
            np.asarray(positions, dtype=float),
            np.asarray(radii, dtype=float),
            DENSITY,
            np.zeros((0, 2), dtype=int),
            ((-0.01, 0.01), (-0.01, 0.01), (-0.01, 0.01)),
        ),
        atom_types=2,
    )


def platen_commands(folder, modulus, options=""):
    """A platen at z = 0 facing up: ESyS-Particle's wall spring pi r K, no tangential part."""
    write_platen_stl(folder / "platen.stl", 5.0e-3, 0.0, "platen")
    return "\n".join(
        [
            "fix platen all mesh/surface file platen.stl type 2",
            f"fix platen_K all property/global platenModulus peratomtypepair 2 0.0 {modulus!r} "
            f"{modulus!r} 0.0",
            "fix platen_Kt all property/global platenShearModulus peratomtypepair 2 0.0 0.0 0.0 0.0",
            f"fix wall all wall/gran model hooke/platen tangential history mesh n_meshes 1 "
            f"meshes platen {options}",
        ]
    )


def pressed_force(folder, radius, overlap, modulus, options=""):
    """The platen's force on a lone particle pressed into it by ``overlap``, at rest."""
    folder.mkdir()
    write_particles(folder, [[0.0, 0.0, radius - overlap]], [radius])
    deck = folder / "in.platen"
    deck.write_text(deck_text(["run 1"], platen=platen_commands(folder, modulus, options)))
    run_deck(deck)
    return read_dump_frames(folder / "state.dump")[1].loc[1]


@pytest.mark.parametrize("radius", [0.3e-3, 0.6e-3])
def test_a_particle_pressed_on_a_platen_meets_esys_particles_wall_spring(
    tmp_path, liggghts, radius
):
    """ESyS-Particle's elastic wall (EWallInteraction.hpp): k = pi r K, r the
    particle's own radius, K the wall's normalK; a normal force only."""
    modulus, overlap = 2.0e9, 1.0e-7
    state = pressed_force(tmp_path / "own", radius, overlap, modulus)
    assert state["fz"] == pytest.approx(math.pi * radius * modulus * overlap, rel=1e-9)
    assert state["fx"] == 0.0 and state["fy"] == 0.0


@pytest.mark.parametrize("radius", [0.3e-3, 0.6e-3])
def test_a_uniform_platen_gives_every_particle_the_reference_radius_spring(
    tmp_path, liggghts, radius
):
    modulus, overlap, reference = 2.0e9, 1.0e-7, 1.0e-3
    state = pressed_force(
        tmp_path / "uniform", radius, overlap, modulus, f"reference_radius {reference!r}"
    )
    assert state["fz"] == pytest.approx(math.pi * reference * modulus * overlap, rel=1e-9)


def stated_limit(message, name):
    return float(re.search(name + r" of ([0-9.e+-]+) N/m", message).group(1))


def test_a_platen_too_stiff_for_the_time_step_is_refused_naming_the_stable_spring(
    tmp_path, liggghts
):
    """A lone particle of mass m on a platen at time step dt: the guard's
    critical step sqrt(m/k) reaches dt at the spring k = m/dt^2, which the
    refusal names; just below it the run goes."""
    radius, dt = 0.3e-3, 1.0e-7
    mass = 4 / 3 * math.pi * radius**3 * DENSITY
    limit = mass / dt**2
    for name, spring, refused in (("over", 1.01 * limit, True), ("under", 0.99 * limit, False)):
        folder = tmp_path / name
        folder.mkdir()
        write_particles(folder, [[0.0, 0.0, radius - 1.0e-9]], [radius])
        deck = folder / "in.platen"
        modulus = spring / (math.pi * radius)
        deck.write_text(deck_text(["run 1"], dt=dt, platen=platen_commands(folder, modulus)))
        if not refused:
            run_deck(deck)
            continue
        with pytest.raises(EngineError, match="particle on a wall") as refusal:
            run_deck(deck)
        assert stated_limit(str(refusal.value), "stable up to a wall spring") == pytest.approx(
            limit, rel=1e-5
        )


def test_a_contact_between_particles_too_stiff_for_the_time_step_is_refused(tmp_path, liggghts):
    """Two unbonded spheres touching by ESyS-Particle's linear contact,
    k = pi E (r_1+r_2)/4: at a time step above sqrt(m/k) of the lighter the
    guard stops the run at its setup."""
    radii = [0.3e-3, 0.5e-3]
    write_particles(tmp_path, [[0.0, 0.0, 0.0], [sum(radii) - 1.0e-8, 0.0, 0.0]], radii)
    contact_E = 1.0e11
    k = math.pi * contact_E * sum(radii) / 4
    critical = math.sqrt(4 / 3 * math.pi * radii[0] ** 3 * DENSITY / k)
    deck = tmp_path / "in.contact"
    deck.write_text(deck_text(["run 1"], contact_E=contact_E, dt=1.2 * critical))
    with pytest.raises(EngineError, match="contacts acting now"):
        run_deck(deck)


def test_global_damping_slows_free_particles_at_esys_particles_rate(tmp_path, liggghts):
    """ESyS-Particle's LinDampingPrms and RotDampingPrms: a force -nu m v and a
    torque -nu_r I omega on every particle, so a free particle of any mass and
    size slows as exp(-nu t), and spins down as exp(-nu_r t).  (The engine
    takes ESyS's end-of-step velocity inside velocity Verlet: per step a
    factor (1 - nu dt/2)/(1 + nu dt/2), which is exp(-nu dt) to a relative
    (nu dt)^3/12; ESyS's own symplectic Euler gives 1/(1 + nu dt).)"""
    radii = [0.3e-3, 0.8e-3]
    write_particles(tmp_path, [[-2.0e-3, 0.0, 0.0], [2.0e-3, 0.0, 0.0]], radii)
    nu, nu_rot, dt, steps = 2.0e4, 5.0e4, 5.0e-8, 2000
    velocity, spin = [0.1, -0.2, 0.05], [30.0, 10.0, -20.0]
    deck = tmp_path / "in.damping"
    deck.write_text(
        deck_text(
            [
                f"velocity all set {velocity[0]} {velocity[1]} {velocity[2]}",
                f"set group all omegax {spin[0]} omegay {spin[1]} omegaz {spin[2]}",
                "fix integrate all nve/sphere",
                f"fix damping all damping/global linear {nu} rotational {nu_rot}",
                f"run {steps}",
            ],
            dt=dt,
        )
    )
    run_deck(deck)
    final = read_dump_frames(tmp_path / "state.dump")[steps]
    time = steps * dt
    for atom in (1, 2):
        np.testing.assert_allclose(
            final.loc[atom, ["vx", "vy", "vz"]].to_numpy(dtype=float),
            np.array(velocity) * math.exp(-nu * time),
            rtol=1e-6,
        )
        np.testing.assert_allclose(
            final.loc[atom, ["omegax", "omegay", "omegaz"]].to_numpy(dtype=float),
            np.array(spin) * math.exp(-nu_rot * time),
            rtol=1e-5,
        )
