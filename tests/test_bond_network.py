"""Many bonds at once: energy conservation, restarts, MPI, a compressed cylinder."""

from __future__ import annotations

import numpy as np
import pytest

from failcast import packing
from failcast.engine import EngineError, run_deck
from failcast.simulation import run_compression
from lammps_io import read_dump_frames, read_thermo
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

pytestmark = pytest.mark.engine

CLUSTER_SETUP = """\
atom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom 24
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
hard_particles yes
read_data cluster.data
neighbor 0.0001 bin
neigh_modify delay 0
pair_style gran model hertz tangential history
pair_coeff * *
fix m1 all property/global youngsModulus peratomtype 5.0e9
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
bond_style gran/brittle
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
    bonds = packing.find_bonds(packed, 0.05)
    packing.write_liggghts_data(folder / "cluster.data", packed, bonds, 2500.0)
    return packed, bonds


def cluster_deck(cohesion, thermo_every, body):
    return CLUSTER_SETUP.format(cohesion=cohesion) + RUN_SETTINGS.format(
        thermo_every=thermo_every) + body


def critical_step(folder):
    """The engine's critical time step for the cluster (from a run 0)."""
    deck = folder / "in.critical"
    deck.write_text(cluster_deck(1e12, 1, "timestep 1e-15\nrun 0\n"))
    return float(read_thermo(run_deck(deck))["bb[4]"].iloc[-1])


def test_undamped_cluster_conserves_energy(tmp_path, liggghts):
    write_cluster(tmp_path)
    dt = 0.1 * critical_step(tmp_path)
    deck = tmp_path / "in.energy"
    # bonds take their rest length at run 0; a random displacement then
    # stores elastic energy that the undamped cluster must keep
    deck.write_text(cluster_deck(1e12, 1000, f"""\
timestep {dt!r}
run 0
displace_atoms all random 2e-7 2e-7 2e-7 15485863
run 100000
"""))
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


def test_restart_continues_identically(tmp_path, liggghts):
    write_cluster(tmp_path)
    dt = 0.1 * critical_step(tmp_path)
    # a weak cohesion: bonds break during both halves, so broken state matters
    straight = tmp_path / "in.straight"
    straight.write_text(cluster_deck(3.0e6, 100, f"""\
timestep {dt!r}
run 0
displace_atoms all random 1e-6 1e-6 1e-6 15485863
run 100
write_restart half.restart
dump state all custom 100 straight.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format "%d %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e"
run 2000
"""))
    straight_thermo = read_thermo(run_deck(straight))
    resumed = tmp_path / "in.resumed"
    resumed.write_text(CLUSTER_SETUP.format(cohesion=3.0e6).replace(
        "read_data cluster.data", "read_restart half.restart").replace(
        "bond_style gran/brittle\nbond_coeff 1 5.0e9 0.25 3000000.0 1.0\n", "")
        + RUN_SETTINGS.format(thermo_every=100) + f"""\
timestep {dt!r}
dump state all custom 100 resumed.dump id x y z vx vy vz omegax omegay omegaz
dump_modify state sort id format "%d %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e %.16e"
run 2000
""")
    resumed_thermo = read_thermo(run_deck(resumed))
    first_half_breaks = straight_thermo.loc[straight_thermo.Step == 100, "bb[1]"].iloc[0]
    assert 0 < first_half_breaks < straight_thermo["bb[1]"].iloc[-1]
    assert resumed_thermo["bb[1]"].iloc[-1] == straight_thermo["bb[1]"].iloc[-1]
    a = read_dump_frames(tmp_path / "straight.dump")[2100]
    b = read_dump_frames(tmp_path / "resumed.dump")[2100]
    scale = a.abs().max()
    assert (np.abs(a - b) / scale).to_numpy().max() < 1e-9


@pytest.fixture(scope="module")
def compressed_cylinder(tmp_path_factory, liggghts):
    return run_compression(tmp_path_factory.mktemp("serial"), SMALL_CYLINDER, SMALL_ROCK,
                           SMALL_LOADING, timeout=600)


def test_cylinder_compression_has_linear_start_peak_and_breaking_burst(compressed_cylinder):
    table = compressed_cylinder.checkpoints
    summary = compressed_cylinder.summary
    assert summary["particles"] > 200
    peak = int(table.stress.idxmax())
    # linear start: between 10 % and 50 % of the peak a line fits the curve
    before = table.iloc[:peak]
    start = before[(before.stress > 0.1 * table.stress[peak])
                   & (before.stress < 0.5 * table.stress[peak])]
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


def test_two_mpi_ranks_agree_with_one(compressed_cylinder, tmp_path):
    serial = compressed_cylinder.checkpoints
    parallel = run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, ranks=2,
                               timeout=600).checkpoints
    peak = int(serial.stress.idxmax())
    # the elastic part and the peak agree within 1 %, step by step
    up_to_peak = slice(0, peak + 1)
    difference = np.abs(serial.stress[up_to_peak] - parallel.stress[up_to_peak])
    assert difference.max() < 0.01 * serial.stress[peak]
    assert parallel.stress.max() == pytest.approx(serial.stress.max(), rel=0.01)
    at_peak = serial.broken_bonds[peak]
    assert parallel.broken_bonds[peak] == pytest.approx(at_peak, rel=0.01, abs=1)
