"""Many bonds at once: energy conservation, restarts, MPI, a compressed cylinder."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from failcast import bonding, packing
from failcast.datafile import BondedSpheres, write_data_file
from failcast.engine import EngineError, run_deck
from failcast.simulation import run_compression
from lammps_io import read_dump_frames, read_thermo
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

CLUSTER_SETUP = """\
atom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom {bonds_per_atom}
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
hard_particles yes
processors 1 1 *
read_data cluster.data
neighbor 0.0001 bin
neigh_modify delay 0
pair_style gran model hertz tangential history
pair_coeff * *
fix m1 all property/global youngsModulus peratomtype 5.0e9
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
bond_style gran/brittle {bond_options}
bond_coeff 1 5.0e9 0.25 {cohesion} 1.0
"""

RUN_SETTINGS = """\
fix integrate all nve/sphere
compute bb all bond/broken
compute erot all erotate/sphere
thermo_style custom step ke c_erot c_bb[5] c_bb[1] c_bb[4]
thermo_modify norm no
thermo {thermo_every}
"""


def write_cluster(folder, seed=5):
    """A small bonded cylinder of ~60 spheres, written as cluster.data."""
    packed = packing.pack_cylinder(1.5e-3, 4e-3, 0.25e-3, 0.5e-3, seed=seed)
    bonds = bonding.find_bonds(packed, 0.05)
    bonding.write_liggghts_data(folder / "cluster.data", packed, bonds, 2500.0)
    return packed, bonds


def cluster_deck(cohesion, thermo_every, body, bonds_per_atom=24, bond_options=""):
    return (
        CLUSTER_SETUP.format(
            cohesion=cohesion, bonds_per_atom=bonds_per_atom, bond_options=bond_options
        )
        + RUN_SETTINGS.format(thermo_every=thermo_every)
        + body
    )


def critical_step(folder, bonds_per_atom=24, bond_options=""):
    """The engine's critical time step for the cluster (from a run 0)."""
    deck = folder / "in.critical"
    deck.write_text(cluster_deck(1e12, 1, "timestep 1e-15\nrun 0\n", bonds_per_atom, bond_options))
    return float(read_thermo(run_deck(deck))["bb[4]"].iloc[-1])


def test_undamped_cluster_conserves_energy(tmp_path, liggghts):
    """With the symmetric lever arm (proportional): the bond then derives from
    an energy.  ESyS-Particle's arms (esys, the default) make the rotational
    stiffness non-symmetric, and an undamped network no longer keeps its
    energy exactly (doc/bond_gran.txt)."""
    write_cluster(tmp_path)
    dt = 0.1 * critical_step(tmp_path, bond_options="lever_arm proportional")
    deck = tmp_path / "in.energy"
    # bonds take their rest length at run 0; a random displacement then
    # stores elastic energy that the undamped cluster must keep
    deck.write_text(
        cluster_deck(
            1e12,
            1000,
            bond_options="lever_arm proportional",
            body=f"""\
timestep {dt!r}
run 0
displace_atoms all random 2e-7 2e-7 2e-7 15485863
run 100000
""",
        )
    )
    thermo = read_thermo(run_deck(deck, timeout=600))
    total = thermo["KinEng"] + thermo["erot"] + thermo["bb[5]"]
    initial = total.iloc[0]
    assert initial > 0 and thermo["bb[5]"].iloc[0] == pytest.approx(initial)
    assert thermo["KinEng"].max() > 0.2 * initial  # energy really moves around
    assert thermo["Step"].iloc[-1] == 100000
    drift = np.abs(total - initial).max() / initial
    assert drift < 0.01


def test_unstable_time_step_is_refused(tmp_path, liggghts):
    write_cluster(tmp_path)
    dt = 1.2 * critical_step(tmp_path)  # above the default safe fraction 1.0
    deck = tmp_path / "in.unstable"
    deck.write_text(cluster_deck(1e12, 1, f"timestep {dt!r}\nrun 100\n"))
    with pytest.raises(EngineError, match="exceeds the safe fraction"):
        run_deck(deck)


@pytest.mark.parametrize("multiple,stable", [(1.0, True), (3.0, False)])
def test_the_critical_time_step_estimate_is_within_a_factor_three_of_real_stability(
    tmp_path, liggghts, multiple, stable
):
    """The undamped cluster, its bonds loaded by random displacements, run for
    1e5 steps (the guard lifted): at the engine's estimate its energy stays
    bounded; at three times the estimate velocity Verlet blows up (the energy
    grows by orders of magnitude, or the cluster flies apart and the engine
    stops).  With the symmetric lever arms: ESyS-Particle's make the undamped
    cluster flutter at any time step (the next test)."""
    options = "lever_arm proportional"
    write_cluster(tmp_path)
    dt = multiple * critical_step(tmp_path, bond_options=options)
    deck = tmp_path / "in.stability"
    deck.write_text(
        cluster_deck(
            1e12,
            1000,
            bond_options=f"{options} dt_safety 5.0",
            body=f"""\
timestep {dt!r}
run 0
displace_atoms all random 2e-7 2e-7 2e-7 15485863
run 100000
""",
        )
    )
    try:
        thermo = read_thermo(run_deck(deck, timeout=600))
    except EngineError:
        assert not stable
        return
    total = thermo["KinEng"] + thermo["erot"] + thermo["bb[5]"]
    growth = total.max() / total.iloc[0]
    if stable:
        assert thermo["Step"].iloc[-1] == 100000 and growth < 2.0
    else:
        assert not np.isfinite(growth) or growth > 100.0


@pytest.mark.parametrize("viscosity,grows", [(0.0, True), (3.0e4, False)])
def test_esys_lever_arms_make_an_undamped_cluster_flutter_unless_globally_damped(
    tmp_path, liggghts, viscosity, grows
):
    """ESyS-Particle's bond takes the slip from both spins with the arm L/2 but
    turns each particle with r_i L/(r_i + r_j): for unequal radii the
    stiffness is not symmetric, the bond does work over closed cycles, and
    some modes of a network grow (flutter).  The undamped cluster (radii 0.25
    to 0.5 mm) at half its critical step gains energy by orders of magnitude
    in 1e5 steps; global viscous damping of 3e4/s (fix damping/global) holds
    it: its energy never exceeds the initial."""
    options = "lever_arm esys"
    write_cluster(tmp_path)
    dt = 0.5 * critical_step(tmp_path, bond_options=options)
    damping = (
        f"fix damping all damping/global linear {viscosity} rotational {viscosity}"
        if viscosity
        else ""
    )
    deck = tmp_path / "in.flutter"
    deck.write_text(
        cluster_deck(
            1e12,
            1000,
            bond_options=options,
            body=f"""\
{damping}
timestep {dt!r}
run 0
displace_atoms all random 2e-7 2e-7 2e-7 15485863
run 100000
""",
        )
    )
    thermo = read_thermo(run_deck(deck, timeout=600))
    total = thermo["KinEng"] + thermo["erot"] + thermo["bb[5]"]
    growth = total.max() / total.iloc[0]
    if grows:
        assert growth > 100.0
    else:
        assert growth <= 1.0 + 1e-9


def test_restart_continues_identically(tmp_path, liggghts):
    write_cluster(tmp_path)
    dt = 0.1 * critical_step(tmp_path)
    # a weak cohesion: bonds break during both halves, so broken state matters
    straight = tmp_path / "in.straight"
    straight.write_text(
        cluster_deck(
            3.0e6,
            100,
            f"""\
timestep {dt!r}
run 0
displace_atoms all random 1e-6 1e-6 1e-6 15485863
run 100
write_restart half.restart
dump state all custom 100 straight.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format "%d %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e"
run 2000
""",
        )
    )
    straight_thermo = read_thermo(run_deck(straight))
    resumed = tmp_path / "in.resumed"
    resumed.write_text(
        restart_deck(
            "half.restart",
            100,
            f"""\
timestep {dt!r}
dump state all custom 100 resumed.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format "%d %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e"
run 2000
""",
        )
    )
    resumed_thermo = read_thermo(run_deck(resumed))
    first_half_breaks = straight_thermo.loc[straight_thermo.Step == 100, "bb[1]"].iloc[0]
    assert 0 < first_half_breaks < straight_thermo["bb[1]"].iloc[-1]
    assert resumed_thermo["bb[1]"].iloc[-1] == straight_thermo["bb[1]"].iloc[-1]
    a = read_dump_frames(tmp_path / "straight.dump")[2100]
    b = read_dump_frames(tmp_path / "resumed.dump")[2100]
    scale = a.abs().max()
    assert (np.abs(a - b) / scale).to_numpy().max() < 1e-9


def restart_deck(restart, thermo_every, body):
    """The cluster deck reading ``restart`` (bond style and coefficients included)."""
    setup = CLUSTER_SETUP.format(cohesion=0.0, bonds_per_atom=24, bond_options="").replace(
        "read_data cluster.data", f"read_restart {restart}"
    )
    kept = [
        line for line in setup.splitlines() if not line.startswith(("bond_style", "bond_coeff"))
    ]
    return "\n".join(kept) + "\n" + RUN_SETTINGS.format(thermo_every=thermo_every) + body


STATE_FORMAT = '"%d' + " %.16e" * 9 + '"'


def bare_contacts(deck):
    """The cluster deck with contacts of neither dashpot nor friction."""
    return deck.replace(
        "coefficientRestitution peratomtypepair 1 0.5",
        "coefficientRestitution peratomtypepair 1 1.0",
    ).replace(
        "coefficientFriction peratomtypepair 1 0.5", "coefficientFriction peratomtypepair 1 0.0"
    )


def test_a_restart_written_mid_run_on_two_ranks_continues_identically(tmp_path, liggghts):
    """On 2 ranks, a restart file written inside a run (the restart command, at
    step 200 of 1000) read back and run on: the bonds' states, histories and
    loads, which live in the bond style's store while a run goes, come back
    complete, broken bonds included (bonds break in both halves).  No bond
    breaks in the restart step, where the resumed run's setup would let its
    pair touch a step early (README, "Contact between bonded particles").
    The contacts have neither dashpots (velocity Verlet evaluates forces at
    the half-step velocities, a setup at the full-step ones) nor friction:
    LIGGGHTS' contact history (fix contact/history) goes into a restart file
    as the atoms hold it, copied at the start of the step, so a periodic
    restart carries the tangential springs one step behind (measured: the
    same run with friction 0.5 differs by 2e-5 one step after the restart)."""
    write_cluster(tmp_path)
    dt = 0.1 * critical_step(tmp_path)
    straight = cluster_deck(
        3.0e6,
        1,
        f"""\
timestep {dt!r}
run 0
displace_atoms all random 1e-6 1e-6 1e-6 15485863
restart 200 mid.restart
dump state all custom 1000 state.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format {STATE_FORMAT}
run 1000
""",
    )
    straight_state, straight_thermo = run_on_ranks(tmp_path, bare_contacts(straight), 2, "straight")
    resumed = restart_deck(
        tmp_path / "straight" / "mid.restart.200",
        1,
        f"""\
timestep {dt!r}
dump state all custom 1000 state.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format {STATE_FORMAT}
run 800
""",
    )
    resumed_state, resumed_thermo = run_on_ranks(tmp_path, bare_contacts(resumed), 2, "resumed")
    broken = straight_thermo.set_index("Step")["bb[1]"]
    assert 0 < broken[200] < broken[1000]
    assert broken[199] == broken[200]  # none broke in the restart step
    assert resumed_thermo["bb[1]"].iloc[-1] == broken[1000]
    a, b = straight_state[1000], resumed_state[1000]
    assert (np.abs(a - b) / a.abs().max()).to_numpy().max() < 1e-9


def run_whole_and_split(folder, cohesion, displacement, split):
    """The cluster displaced at random, then run 1500 steps at once and as the
    runs of ``split``: each one's thermo table and its atoms' state at step 1500."""
    write_cluster(folder)
    dt = 0.1 * critical_step(folder)
    outcome = {}
    for name, runs in (("whole", "run 1500\n"), ("split", split)):
        deck = folder / f"in.{name}"
        deck.write_text(
            cluster_deck(
                cohesion,
                100,
                f"""\
timestep {dt!r}
run 0
displace_atoms all random {displacement} {displacement} {displacement} 15485863
dump state all custom 1500 {name}.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format "%d %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e"
{runs}""",
            )
        )
        outcome[name] = (
            read_thermo(run_deck(deck)),
            read_dump_frames(folder / f"{name}.dump")[1500],
        )
    return outcome


def test_a_run_split_in_three_continues_as_one_run(tmp_path, liggghts):
    """The bonds' spring loads, which the bond style keeps apart from the atoms
    between neighbor builds, survive the ends and setups of runs: an elastic
    cluster's trajectory does not see where a run was split."""
    outcome = run_whole_and_split(tmp_path, 1e12, 2e-7, "run 100\nrun 200\nrun 1200\n")
    for name, (thermo, _) in outcome.items():
        # the springs hold most of the energy at the splits: losing their loads would show
        assert (thermo["bb[5]"] > 0.1 * (thermo["KinEng"] + thermo["erot"])).all(), name
    whole, split = outcome["whole"][1], outcome["split"][1]
    assert (np.abs(whole - split) / whole.abs().max()).to_numpy().max() < 1e-9


def test_runs_chained_without_setup_continue_as_one_run_through_breaks(tmp_path, liggghts):
    """The compression deck chains its checkpoint intervals as runs with `pre no`:
    those boundaries must be invisible, breaks and contacts included.  (A run's
    setup, `pre yes`, evaluates the forces once more at its first step, where a
    pair whose bond broke in the step before already touches: a step earlier
    than in an unbroken run, so such a split is not bitwise free.)"""
    outcome = run_whole_and_split(
        tmp_path, 3.0e6, 1e-6, "run 100\nrun 200 pre no post no\nrun 1200 pre no post no\n"
    )
    breaks = {
        name: thermo.drop_duplicates("Step").set_index("Step")["bb[1]"]
        for name, (thermo, _) in outcome.items()
    }
    # bonds break before, across and after both boundaries (steps 100 and 300)
    broken = breaks["whole"]
    assert 0 < broken[100] < broken[300] < broken[1500]
    assert breaks["split"].equals(broken)
    assert outcome["split"][1].equals(outcome["whole"][1])


@pytest.fixture(scope="module")
def compressed_cylinder(tmp_path_factory, liggghts):
    return run_compression(
        tmp_path_factory.mktemp("serial"), SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, timeout=600
    )


def test_cylinder_compression_has_linear_start_peak_and_breaking_burst(compressed_cylinder):
    table = compressed_cylinder.checkpoints
    summary = compressed_cylinder.summary
    assert summary["particles"] > 200
    peak = int(table.stress.idxmax())
    # linear start: between 10 % and 50 % of the peak a line fits the curve
    before = table.iloc[:peak]
    start = before[
        (before.stress > 0.1 * table.stress[peak]) & (before.stress < 0.5 * table.stress[peak])
    ]
    slope, offset = np.polyfit(start.strain, start.stress, 1)
    residual = start.stress - (slope * start.strain + offset)
    assert np.abs(residual).max() < 0.02 * table.stress[peak]
    assert slope == pytest.approx(summary["youngs_modulus"])
    # a peak, then a clear drop
    assert peak < len(table) - 1
    assert table.stress.iloc[-1] < 0.6 * table.stress[peak]
    # bonds break in a burst at failure: far more per interval than before the peak
    per_interval = table.broken_bonds.diff().fillna(table.broken_bonds)
    assert per_interval.iloc[peak:].max() > 5 * max(per_interval.iloc[:peak].max(), 1)
    assert (table.bonds.diff().dropna() >= 0).all()
    assert (table.particles == summary["particles"]).all()


@pytest.mark.parametrize("ranks", [2, 3])
def test_mpi_ranks_agree_with_one_up_to_the_peak(compressed_cylinder, tmp_path, ranks):
    # the deck splits the sample along its axis (processors 1 1 *): on 3 ranks
    # both boundaries lie off the mid-plane, where particles move axially
    serial = compressed_cylinder.checkpoints
    parallel = run_compression(
        tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, ranks=ranks, timeout=600
    ).checkpoints
    peak = int(serial.stress.idxmax())
    # the elastic part and the peak agree within 1 %, step by step
    up_to_peak = slice(0, peak + 1)
    difference = np.abs(serial.stress[up_to_peak] - parallel.stress[up_to_peak])
    assert difference.max() < 0.01 * serial.stress[peak]
    assert parallel.stress.max() == pytest.approx(serial.stress.max(), rel=0.01)
    at_peak = serial.broken_bonds[peak]
    assert parallel.broken_bonds[peak] == pytest.approx(at_peak, rel=0.01, abs=1)


STATE_DUMP = """\
dump state all custom {every} state.dump id x y z vx vy vz fx fy fz tqx tqy tqz
dump_modify state sort id format "%d{formats}"
""".format(every="{every}", formats=" %.16e" * 12)


def run_on_ranks(folder, deck_text, ranks, name=None):
    """Run the deck in its own subfolder (``name``, by default ranksN) on ``ranks``
    ranks: its state dump and thermo."""
    run = folder / (name or f"ranks{ranks}")
    run.mkdir()
    for data in folder.glob("*.data"):
        (run / data.name).write_bytes(data.read_bytes())
    deck = run / "in.deck"
    deck.write_text(deck_text)
    thermo = read_thermo(run_deck(deck, ranks=ranks, timeout=600))
    return read_dump_frames(run / "state.dump"), thermo


def largest_difference(serial, parallel):
    """Over every dumped frame, the largest difference of the positions,
    velocities, forces and torques, each relative to that quantity's largest
    magnitude in the frame."""
    assert sorted(serial) == sorted(parallel)
    largest = 0.0
    for step, frame in serial.items():
        for columns in (
            ["x", "y", "z"],
            ["vx", "vy", "vz"],
            ["fx", "fy", "fz"],
            ["tqx", "tqy", "tqz"],
        ):
            values = frame[columns].to_numpy()
            scale = np.abs(values).max()
            if scale > 0.0:
                difference = np.abs(values - parallel[step][columns].to_numpy()).max()
                largest = max(largest, difference / scale)
    return largest


def rank_of(z, box, ranks):
    """Index of the sub-domain holding height z when the box is cut into ``ranks`` slabs."""
    lo, hi = box
    return np.clip(np.floor((z - lo) / (hi - lo) * ranks), 0, ranks - 1).astype(int)


SHEAR_EVERY = 20  # steps between the sheared cluster's dumps and thermo lines


def sheared_cluster_deck(folder, cohesion):
    """The cluster (written to ``folder``) in 600 steps of simple shear, the rim
    3 m/s along z against the axis, on a drift that carries every particle half
    a millimetre up in the run: the packing, its bonds and the deck's text."""
    packed, bonds = write_cluster(folder)
    dt = 0.5 * critical_step(folder)
    steps = 600
    shear_rate = 3.0 / packed.cylinder_radius
    drift = 0.5e-3 / (steps * dt)
    body = f"""\
timestep {dt!r}
run 0
variable shear_vz atom {drift!r}+{shear_rate!r}*x
velocity all set 0 0 v_shear_vz
thermo_modify format float %.16e
{STATE_DUMP.format(every=SHEAR_EVERY)}
run {steps}
"""
    return packed, bonds, cluster_deck(cohesion, SHEAR_EVERY, body)


def test_three_ranks_match_one_under_shear_with_particles_crossing_both_boundaries(
    tmp_path, liggghts
):
    """A sheared cluster on 1 and 3 ranks (the sub-domains are slabs along
    z): forces, torques and the bonds' stored energy, which holds every
    shear force, twisting and bending moment, agree to round-off step by step."""
    packed, _, deck = sheared_cluster_deck(tmp_path, 1e12)
    serial, serial_thermo = run_on_ranks(tmp_path, deck, 1)
    parallel, parallel_thermo = run_on_ranks(tmp_path, deck, 3)

    box = (
        -bonding.BOX_HEIGHT_MARGIN * packed.height,
        (1 + bonding.BOX_HEIGHT_MARGIN) * packed.height,
    )
    before = rank_of(serial[min(serial)]["z"].to_numpy(), box, 3)
    after = rank_of(serial[max(serial)]["z"].to_numpy(), box, 3)
    crossings = {frozenset(pair) for pair in zip(before, after) if pair[0] != pair[1]}
    assert {frozenset((0, 1)), frozenset((1, 2))} <= crossings
    assert serial_thermo["bb[5]"].iloc[-1] > 0.0  # the shear loads the bonds
    assert largest_difference(serial, parallel) < 1e-9  # 2.3e-11 measured
    np.testing.assert_allclose(parallel_thermo["bb[5]"], serial_thermo["bb[5]"], rtol=1e-9)


def test_two_ranks_match_one_while_a_sheared_cluster_breaks(tmp_path, liggghts):
    """The sheared cluster with weak bonds: two thirds of them break during
    the run, and each broken pair joins the contact model in place, on the
    rank of each of its atoms (a bond across the sub-domains' boundary is
    evaluated, broken and joined on both).  Broken counts agree at every
    checkpoint and the states to round-off."""
    _, bonds, deck = sheared_cluster_deck(tmp_path, 3e6)
    serial, serial_thermo = run_on_ranks(tmp_path, deck, 1)
    parallel, parallel_thermo = run_on_ranks(tmp_path, deck, 2)
    broken = serial_thermo["bb[1]"]
    assert broken.iloc[-1] > 0.5 * len(bonds)
    assert broken.diff().gt(0).sum() > 5  # breaks spread over the run, not one burst
    assert (parallel_thermo["bb[1]"] == broken).all()
    assert largest_difference(serial, parallel) < 1e-9  # 1.8e-11 measured


LADDER_PAIRS = 300
BOND_BLOCK = 128  # bonds the engine evaluates together (bond_gran_brittle.cpp)


def test_bonds_breaking_across_a_block_boundary_break_alike_on_two_ranks(tmp_path, liggghts):
    """A ladder of 300 bonded pairs across the boundary between two slab
    sub-domains (z = 0): pair k's bond is entry k of each rank's bond list (the
    atoms stay in file order), so pairs 127 and 128 end one block of the force
    loop and start the next.  Only those two pairs are pulled apart; they break
    in one step on both ranks.  Neighbor lists are then rebuilt every step
    from each rank's copy of every bond: a copy left intact would list its
    bond again.  The 2-rank run must equal the serial one step by step, with
    exactly two broken bonds."""
    radius, spacing = 0.25e-3, 0.75e-3
    x = (np.arange(LADDER_PAIRS) - LADDER_PAIRS / 2) * spacing
    lower = np.column_stack([x, np.zeros(LADDER_PAIRS), np.full(LADDER_PAIRS, -radius)])
    upper = lower * np.array([1.0, 1.0, -1.0])
    positions = np.vstack([lower, upper])
    bonds = np.column_stack([np.arange(LADDER_PAIRS), np.arange(LADDER_PAIRS) + LADDER_PAIRS])
    half_width = LADDER_PAIRS * spacing
    box = ((-half_width, half_width), (-1e-3, 1e-3), (-2e-3, 2e-3))
    write_data_file(
        tmp_path / "cluster.data",
        BondedSpheres(positions, np.full(2 * LADDER_PAIRS, radius), 2500.0, bonds, box),
    )
    dt = 0.1 * critical_step(tmp_path)
    pulled = [BOND_BLOCK - 1 + LADDER_PAIRS + 1, BOND_BLOCK + LADDER_PAIRS + 1]  # atom ids
    speed = 5.0  # m/s: the bond's strain energy at its break is 4 % of the kinetic
    body = f"""\
atom_modify sort 0 0
neigh_modify every 1 delay 0 check no
timestep {dt!r}
run 0
velocity pulled set 0 0 {speed}
thermo_modify format float %.16e
{STATE_DUMP.format(every=10)}
run 400
"""
    deck = cluster_deck(3.0e6, 10, body).replace(
        "fix integrate all nve/sphere",
        f"group pulled id {pulled[0]} {pulled[1]}\nfix integrate pulled nve/sphere",
    )
    serial, serial_thermo = run_on_ranks(tmp_path, deck, 1)
    parallel, parallel_thermo = run_on_ranks(tmp_path, deck, 2)
    assert serial_thermo["bb[1]"].iloc[-1] == 2
    assert serial_thermo["bb[1]"].diff().max() == 2  # both in one step
    assert (parallel_thermo["bb[1]"] == serial_thermo["bb[1]"]).all()
    assert largest_difference(serial, parallel) < 1e-12
    # apart: the pulled atoms fly on, feeling no bond
    final = serial[max(serial)]
    assert (final.loc[pulled, ["fx", "fy", "fz"]].to_numpy() == 0.0).all()
    assert final.loc[pulled, "vz"].to_numpy() == pytest.approx([speed, speed], rel=0.05)


def fibonacci_sphere(count, radius):
    """``count`` points spread evenly over a sphere of the given radius."""
    index = np.arange(count) + 0.5
    polar = np.arccos(1 - 2 * index / count)
    azimuth = math.pi * (1 + 5**0.5) * index
    return radius * np.column_stack(
        [np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)]
    )


def test_an_atom_with_80_bonds_migrates_between_ranks_intact(tmp_path, liggghts):
    """A 1 mm sphere bonded to 80 touching 0.15 mm spheres flies along z
    through both boundaries of three slab sub-domains: its record (80 bonds,
    their histories and its 80 special neighbours) exceeds the room LIGGGHTS
    keeps for one atom by default.  The run must equal the serial one."""
    centre_radius, satellite_radius, satellites = 1.0e-3, 0.15e-3, 80
    start = np.array([0.0, 0.0, -2.0e-3])
    positions = np.vstack(
        [start, start + fibonacci_sphere(satellites, centre_radius + satellite_radius)]
    )
    radii = np.array([centre_radius] + [satellite_radius] * satellites)
    bonds = np.array([[0, n] for n in range(1, satellites + 1)])
    box = ((-3.0e-3, 3.0e-3), (-3.0e-3, 3.0e-3), (-3.5e-3, 3.5e-3))
    write_data_file(tmp_path / "cluster.data", BondedSpheres(positions, radii, 2500.0, bonds, box))
    dt = 0.5 * critical_step(tmp_path, bonds_per_atom=satellites)
    steps = 2000
    speed = 4.0e-3 / (steps * dt)  # the centre ends at z = +2 mm
    body = f"""\
timestep {dt!r}
run 0
displace_atoms all random 1e-7 1e-7 1e-7 15485863
velocity all set 0 0 {speed!r}
thermo_modify format float %.16e
{STATE_DUMP.format(every=500)}
run {steps}
"""
    deck = cluster_deck(1e12, 500, body, bonds_per_atom=satellites)
    serial, serial_thermo = run_on_ranks(tmp_path, deck, 1)
    parallel, parallel_thermo = run_on_ranks(tmp_path, deck, 3)
    first, last = serial[min(serial)], serial[max(serial)]
    assert rank_of(np.array([first.loc[1, "z"], last.loc[1, "z"]]), box[2], 3).tolist() == [0, 2]
    assert (parallel_thermo["bb[1]"] == 0).all()  # no bond broke, none was lost
    assert serial_thermo["bb[5]"].iloc[-1] > 0.0  # the bonds carry loads and histories
    # 2000 steps of vibrating bonds carry the round-off of the ranks' other
    # summation order further than the shear test's 600 (1.0e-9 measured)
    assert largest_difference(serial, parallel) < 1e-8
    np.testing.assert_allclose(parallel_thermo["bb[5]"], serial_thermo["bb[5]"], rtol=1e-9)


@pytest.mark.skipif(
    not os.environ.get("FAILCAST_BASELINE_ENGINE"),
    reason="needs FAILCAST_BASELINE_ENGINE: a build from before the history store",
)
def test_a_restart_file_of_the_older_layout_is_refused_by_name(tmp_path, liggghts):
    write_cluster(tmp_path)
    older = Path(os.environ["FAILCAST_BASELINE_ENGINE"])
    deck = tmp_path / "in.write"
    deck.write_text(cluster_deck(1e12, 1, "timestep 1e-9\nrun 10\nwrite_restart old.restart\n"))
    run_deck(deck, binary=older)
    resumed = tmp_path / "in.read"
    resumed.write_text(
        "atom_modify map array\nnewton off\ncommunicate single vel yes\n"
        "units si\nhard_particles yes\nread_restart old.restart\n"
    )
    with pytest.raises(EngineError, match="older BONDGRAN"):
        run_deck(resumed)
