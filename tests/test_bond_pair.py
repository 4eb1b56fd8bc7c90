"""Two bonded spheres against the brittle-beam formulas on paper.

Stiffness decks prescribe velocities without integrating positions, so the
geometry stays fixed while the incremental springs load: the answers are
exact functions of the imposed displacement or rotation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from failcast.datafile import BondedSpheres, write_data_file
from failcast.engine import EngineError, run_deck
from lammps_io import read_dump_frames, read_thermo

pytestmark = pytest.mark.engine


@dataclass
class Bond:
    E: float = 1.0e9
    nu: float = 0.25
    cohesion: float = 1.0e12  # effectively unbreakable unless a test lowers it
    tan_phi: float = 1.0
    r1: float = 1.0e-3
    r2: float = 0.6e-3
    bending_factor: float = 0.5
    density: float = 2500.0
    friction: float = 0.5

    @property
    def L0(self):
        return self.r1 + self.r2

    @property
    def R(self):
        return 0.5 * (self.r1 + self.r2)

    @property
    def A(self):
        return math.pi * self.R**2

    @property
    def I(self):
        return math.pi * self.R**4 / 4

    @property
    def G(self):
        return self.E / (2 * (1 + self.nu))

    @property
    def k_n(self):
        return self.E * self.A / self.L0

    @property
    def k_s(self):
        return self.G * self.A / self.L0

    @property
    def k_t(self):
        return self.G * 2 * self.I / self.L0

    @property
    def k_b(self):
        return self.E * self.I / self.L0

    @property
    def critical_step(self):
        m = [4 / 3 * math.pi * r**3 * self.density for r in (self.r1, self.r2)]
        return min(math.sqrt(mass / self.k_n) for mass in m)


@dataclass
class PairDeck:
    """A deck of two bonded spheres on the x axis; ``loading`` holds the test's commands."""

    bond: Bond
    loading: list[str] = field(default_factory=list)
    dt_fraction: float = 0.01
    style_options: str = ""  # extra bond_style keywords
    overlap: float = 0.0  # the spheres' overlap when bonded (rest length r1 + r2 - overlap)

    @property
    def dt(self):
        return self.dt_fraction * self.bond.critical_step

    def text(self):
        b = self.bond
        return "\n".join([
            "atom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom 4",
            "atom_modify map array",
            "boundary f f f",
            "newton off",
            "communicate single vel yes",
            "units si",
            "read_data pair.data",
            "neighbor 0.0005 bin",
            "neigh_modify delay 0",
            "pair_style gran model hertz tangential history",
            "pair_coeff * *",
            "fix m1 all property/global youngsModulus peratomtype 1.0e9",
            "fix m2 all property/global poissonsRatio peratomtype 0.25",
            "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
            f"fix m4 all property/global coefficientFriction peratomtypepair 1 {b.friction}",
            f"bond_style gran/brittle bending_factor {b.bending_factor} {self.style_options}",
            f"bond_coeff 1 {b.E} {b.nu} {b.cohesion} {b.tan_phi}",
            f"timestep {self.dt!r}",
            "group one id 1",
            "group two id 2",
            "compute bb all bond/broken",
            "thermo_style custom step c_bb[1] c_bb[3] c_bb[4]",
            "thermo 1",
            "dump forces all custom 1 forces.dump id x y z fx fy fz tqx tqy tqz",
            "dump_modify forces sort id format '%d" + " %.16e" * 9 + "'",
            "run 0",
            *self.loading,
        ]) + "\n"

    def run(self, folder):
        b = self.bond
        spheres = BondedSpheres(
            positions=np.array([[0.0, 0.0, 0.0], [b.L0 - self.overlap, 0.0, 0.0]]),
            radii=np.array([b.r1, b.r2]), density=b.density, bonds=np.array([[0, 1]]),
            box=((-0.01, 0.01), (-0.01, 0.01), (-0.01, 0.01)))
        write_data_file(folder / "pair.data", spheres)
        deck = folder / "in.pair"
        deck.write_text(self.text())
        log = run_deck(deck)
        return read_dump_frames(folder / "forces.dump"), read_thermo(log)


def last(frames):
    return frames[max(frames)]


def test_axial_stiffness_in_compression_has_no_contact_on_top(tmp_path, liggghts):
    # compressed bonded particles overlap: a contact force would add to the bond's
    bond = Bond()
    shortening = 1.0e-7
    frames, _ = PairDeck(bond, [f"displace_atoms two move {-shortening} 0 0", "run 1"]).run(tmp_path)
    frame = last(frames)
    assert frame.loc[2, "fx"] == pytest.approx(bond.k_n * shortening, rel=1e-6)
    assert frame.loc[1, "fx"] == pytest.approx(-bond.k_n * shortening, rel=1e-6)


def test_axial_stiffness_under_tension(tmp_path, liggghts):
    bond = Bond()
    stretch = 1.0e-7
    frames, _ = PairDeck(bond, [f"displace_atoms two move {stretch} 0 0", "run 1"]).run(tmp_path)
    frame = last(frames)
    assert frame.loc[2, "fx"] == pytest.approx(-bond.k_n * stretch, rel=1e-6)
    assert frame.loc[1, "fx"] == pytest.approx(bond.k_n * stretch, rel=1e-6)
    assert np.abs(frame[["fy", "fz", "tqx", "tqy", "tqz"]].to_numpy()).max() == 0.0


def test_shear_stiffness_and_lever_arm_torques(tmp_path, liggghts):
    bond = Bond()
    steps, slip = 200, 2.0e-8
    deck = PairDeck(bond)
    speed = slip / (steps * deck.dt)
    deck.loading = [f"velocity two set 0 {speed!r} 0", f"run {steps}"]
    frames, _ = deck.run(tmp_path)
    frame = last(frames)
    shear_force = bond.k_s * slip
    assert frame.loc[2, "fy"] == pytest.approx(-shear_force, rel=1e-3)
    assert frame.loc[1, "fy"] == pytest.approx(shear_force, rel=1e-3)
    # the shear force acts at each particle's surface (ESyS convention)
    # (b is dragged back along -y at its left surface, a forward along +y at its right one)
    assert frame.loc[2, "tqz"] == pytest.approx(bond.r2 * shear_force, rel=1e-3)
    assert frame.loc[1, "tqz"] == pytest.approx(bond.r1 * shear_force, rel=1e-3)


def test_twisting_stiffness(tmp_path, liggghts):
    bond = Bond()
    steps, angle = 200, 1.0e-5
    deck = PairDeck(bond)
    spin = angle / (steps * deck.dt)
    deck.loading = [f"set atom 2 omegax {spin!r}", f"run {steps}"]
    frame = last(deck.run(tmp_path)[0])
    assert frame.loc[2, "tqx"] == pytest.approx(-bond.k_t * angle, rel=1e-3)
    assert frame.loc[1, "tqx"] == pytest.approx(bond.k_t * angle, rel=1e-3)
    assert abs(frame.loc[2, "fy"]) + abs(frame.loc[2, "fz"]) == 0.0


@pytest.mark.parametrize("bending_factor", [0.5, 1.0])
def test_bending_stiffness(tmp_path, liggghts, bending_factor):
    # equal radii turned in opposite senses: relative rotation without shear slip
    bond = Bond(r1=0.8e-3, r2=0.8e-3, bending_factor=bending_factor)
    steps, angle = 200, 1.0e-5
    deck = PairDeck(bond)
    spin = 0.5 * angle / (steps * deck.dt)
    deck.loading = [f"set atom 1 omegaz {-spin!r}", f"set atom 2 omegaz {spin!r}", f"run {steps}"]
    frame = last(deck.run(tmp_path)[0])
    moment = bending_factor * bond.k_b * angle
    assert frame.loc[2, "tqz"] == pytest.approx(-moment, rel=1e-3)
    assert frame.loc[1, "tqz"] == pytest.approx(moment, rel=1e-3)
    assert abs(frame.loc[2, "fy"]) < 1e-9 * bond.k_s * bond.R * angle


def first_broken_step(thermo):
    broken = thermo[thermo["bb[1]"] >= 1]
    return int(broken["Step"].iloc[0]) if len(broken) else None


def test_breaks_in_pure_tension_at_the_cutoff(tmp_path, liggghts):
    bond = Bond(cohesion=2.0e6, tan_phi=1.0)
    deck = PairDeck(bond)
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    per_step = critical_stretch / 150.5  # the criterion is crossed inside step 151
    deck.loading = [f"velocity two set {per_step / deck.dt!r} 0 0",
                    "fix pull two nve/sphere", "fix hold two setforce 0 0 0", "run 300"]
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 151
    # before: the bond carries kn * stretch; after: nothing, the pair is apart
    assert frames[150].loc[1, "fx"] == pytest.approx(bond.k_n * 150 * per_step, rel=1e-6)
    assert frames[151].loc[1, "fx"] == 0.0
    assert all(frames[s].loc[1, "fx"] == 0.0 for s in range(151, 301))


@pytest.mark.parametrize("pre_stretch_ratio", [0.0, 0.4, -0.6])
def test_breaks_in_shear_by_mohr_coulomb(tmp_path, liggghts, pre_stretch_ratio):
    """Pure shear (0), shear under tension (0.4) and under compression (-0.6),
    the normal stress given as a fraction of the tensile cut-off."""
    bond = Bond(cohesion=2.0e6, tan_phi=0.7)
    deck = PairDeck(bond)
    sigma = pre_stretch_ratio * bond.cohesion / bond.tan_phi
    pre_stretch = sigma * bond.A / bond.k_n
    shear_strength = bond.cohesion - sigma * bond.tan_phi  # tau at failure
    critical_slip = shear_strength * bond.A / bond.k_s
    per_step = critical_slip / 120.5
    deck.loading = [f"displace_atoms two move {pre_stretch!r} 0 0",
                    f"velocity two set 0 {per_step / deck.dt!r} 0", "run 200"]
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 121
    assert frames[120].loc[2, "fy"] == pytest.approx(-bond.k_s * 120 * per_step, rel=1e-6)
    assert frames[121].loc[2, "fy"] == 0.0 or pre_stretch_ratio < 0  # compressed: contact


def test_after_breaking_only_frictional_contact_remains(tmp_path, liggghts):
    bond = Bond(cohesion=2.0e6, tan_phi=1.0, friction=0.5)
    deck = PairDeck(bond)
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    overlap = 2.0e-6
    slide = 1.0e-5 / (200 * deck.dt)
    deck.loading = [
        f"displace_atoms two move {2 * critical_stretch!r} 0 0", "run 1",    # break in tension
        f"displace_atoms two move {3 * critical_stretch!r} 0 0", "run 1",    # pulled apart
        f"displace_atoms two move {-5 * critical_stretch - overlap!r} 0 0",  # pushed to overlap
        f"velocity two set 0 {slide!r} 0", "fix slide two nve/sphere", "fix hold two setforce 0 0 0",
        "run 400",
    ]
    frames, thermo = deck.run(tmp_path)
    assert thermo["bb[1]"].iloc[-1] == 1
    apart = frames[2]
    assert (apart[["fx", "fy", "fz"]].to_numpy() == 0.0).all()  # no tension after the break
    pushed = frames[max(frames)]
    axis = pushed.loc[2, ["x", "y", "z"]].to_numpy() - pushed.loc[1, ["x", "y", "z"]].to_numpy()
    axis /= np.linalg.norm(axis)
    force = pushed.loc[1, ["fx", "fy", "fz"]].to_numpy()
    normal = force @ axis
    tangential = np.linalg.norm(force - normal * axis)
    assert normal < 0.0  # repulsion: particle 1 is pushed away from particle 2
    # sliding contact: the tangential force sits at the Coulomb limit
    assert tangential == pytest.approx(bond.friction * abs(normal), rel=1e-3)


@pytest.mark.parametrize("contact_delay", [1, 5])
def test_a_broken_pair_meets_by_contact_after_the_contact_delay(tmp_path, liggghts, contact_delay):
    # bonded while overlapping, then stretched past the tensile strength by
    # less than the overlap: the bond breaks with the spheres still pressed together
    bond = Bond(cohesion=2.0e6, tan_phi=1.0)
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    deck = PairDeck(bond, style_options=f"contact_delay {contact_delay}",
                    overlap=4 * critical_stretch)
    deck.loading = [f"displace_atoms two move {2 * critical_stretch!r} 0 0", "run 8"]
    frames, thermo = deck.run(tmp_path)
    assert thermo["bb[1]"].iloc[-1] == 1  # broke in the run's set-up, at step 0
    push_on_two = [frames[step].loc[2, "fx"] for step in range(1, 9)]
    # no interaction until the neighbor rebuild contact_delay steps later,
    # then the contact's repulsion (sphere 2 sits on the +x side)
    assert push_on_two[:contact_delay - 1] == [0.0] * (contact_delay - 1)
    assert all(force > 0.0 for force in push_on_two[contact_delay - 1:])


def test_contact_delay_below_one_step_is_refused(tmp_path, liggghts):
    with pytest.raises(EngineError, match="contact_delay must be >= 1"):
        PairDeck(Bond(), style_options="contact_delay 0").run(tmp_path)


def test_time_step_above_the_safe_fraction_stops_with_a_clear_error(tmp_path, liggghts):
    deck = PairDeck(Bond(), ["run 10"], dt_fraction=1.5)  # default dt_safety is 1.0
    with pytest.raises(EngineError, match="critical time step") as failure:
        deck.run(tmp_path)
    assert "in.pair.log" in str(failure.value)


def test_compute_reports_the_critical_time_step(tmp_path, liggghts):
    bond = Bond()
    _, thermo = PairDeck(bond).run(tmp_path)
    # one bond per particle: sqrt(m/k_n) of the lighter particle, unless rotation is tighter
    masses = [4 / 3 * math.pi * r**3 * bond.density for r in (bond.r1, bond.r2)]
    rotational = [math.sqrt(0.4 * m * r**2 / (bond.bending_factor * bond.k_b + bond.k_t + bond.k_s * r**2))
                  for m, r in zip(masses, (bond.r1, bond.r2))]
    expected = min(min(math.sqrt(m / bond.k_n) for m in masses), min(rotational))
    assert thermo["bb[4]"].iloc[-1] == pytest.approx(expected, rel=1e-4)
