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
from lammps_io import bonded_deck_opening, read_dump_frames, read_thermo


@dataclass
class Bond:
    """Two bonded spheres on the x axis, ``gap`` apart (negative: overlapping)."""

    E: float = 1.0e9
    nu: float = 0.25
    cohesion: float = 1.0e12  # effectively unbreakable unless a test lowers it
    tan_phi: float = 1.0
    r1: float = 1.0e-3
    r2: float = 0.6e-3
    gap: float = 0.0
    bending_factor: float = 0.5
    density: float = 2500.0
    friction: float = 0.5
    bond_radius: str = "half_length"
    stiffness_ratio: float | None = None  # k_n/k_s; None: 2(1 + nu), the isotropic relation

    @property
    def L0(self):
        return self.r1 + self.r2 + self.gap

    @property
    def R(self):
        # ESyS-Particle: half the bond's initial length; the named option: the mean radius
        return 0.5 * self.L0 if self.bond_radius == "half_length" else 0.5 * (self.r1 + self.r2)

    @property
    def A(self):
        return math.pi * self.R**2

    @property
    def I(self):
        return math.pi * self.R**4 / 4

    @property
    def J(self):
        return 2 * self.I

    @property
    def G(self):
        return self.E / (self.stiffness_ratio or 2 * (1 + self.nu))

    @property
    def k_n(self):
        return self.E * self.A / self.L0

    @property
    def k_s(self):
        return self.G * self.A / self.L0

    @property
    def k_t(self):
        return self.G * self.J / self.L0

    @property
    def k_b(self):
        return self.E * self.I / self.L0

    @property
    def masses(self):
        return [4 / 3 * math.pi * r**3 * self.density for r in (self.r1, self.r2)]

    @property
    def inertias(self):
        return [0.4 * m * r**2 for m, r in zip(self.masses, (self.r1, self.r2))]

    @property
    def critical_step(self):
        return min(math.sqrt(mass / self.k_n) for mass in self.masses)


@dataclass
class PairDeck:
    """A deck of two bonded spheres on the x axis; ``loading`` holds the test's commands."""

    bond: Bond
    loading: list[str] = field(default_factory=list)
    dt_fraction: float = 0.01
    style_options: str = ""  # extra bond_style keywords
    bond_options: str = ""  # extra bond_coeff keywords
    contact_model: str = "hooke/cylinder"  # of the broken pair
    thermo_columns: list[str] = field(default_factory=list)  # besides the bond counts
    computes: list[str] = field(default_factory=list)

    @property
    def dt(self):
        return self.dt_fraction * self.bond.critical_step

    def text(self):
        b = self.bond
        return (
            "\n".join(
                [
                    *bonded_deck_opening("pair.data", 0.0005, self.contact_model),
                    f"fix m1 all property/global youngsModulus peratomtype {b.E}",
                    f"fix m2 all property/global poissonsRatio peratomtype {b.nu}",
                    "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
                    f"fix m4 all property/global coefficientFriction peratomtypepair 1 {b.friction}",
                    f"bond_style gran/brittle bending_factor {b.bending_factor} bond_radius {b.bond_radius} "
                    f"{self.style_options}",
                    f"bond_coeff 1 {b.E} {b.nu} {b.cohesion} {b.tan_phi} {self.bond_options}",
                    f"timestep {self.dt!r}",
                    "group one id 1",
                    "group two id 2",
                    "compute bb all bond/broken",
                    *self.computes,
                    "thermo_style custom step c_bb[1] c_bb[3] c_bb[4] "
                    + " ".join(self.thermo_columns),
                    "thermo_modify format float %.16e",
                    "thermo 1",
                    "dump forces all custom 1 forces.dump id x y z fx fy fz tqx tqy tqz",
                    "dump_modify forces sort id format '%d" + " %.16e" * 9 + "'",
                    "run 0",
                    *self.loading,
                ]
            )
            + "\n"
        )

    def run(self, folder):
        b = self.bond
        spheres = BondedSpheres(
            positions=np.array([[0.0, 0.0, 0.0], [b.L0, 0.0, 0.0]]),
            radii=np.array([b.r1, b.r2]),
            density=b.density,
            bonds=np.array([[0, 1]]),
            box=((-0.01, 0.01), (-0.01, 0.01), (-0.01, 0.01)),
        )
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
    frames, _ = PairDeck(bond, [f"displace_atoms two move {-shortening} 0 0", "run 1"]).run(
        tmp_path
    )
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


@pytest.mark.parametrize("bond_radius", ["half_length", "mean_radius"])
def test_a_gapped_bond_takes_its_radius_from_the_chosen_convention(tmp_path, liggghts, bond_radius):
    # R = L0/2 (ESyS-Particle) is larger than the mean radius across a gap
    bond = Bond(gap=0.3e-3, bond_radius=bond_radius)
    stretch = 1.0e-7
    frames, _ = PairDeck(bond, [f"displace_atoms two move {stretch} 0 0", "run 1"]).run(tmp_path)
    expected_radius = {"half_length": 0.95e-3, "mean_radius": 0.8e-3}[bond_radius]
    k_n = bond.E * math.pi * expected_radius**2 / 1.9e-3
    assert last(frames).loc[2, "fx"] == pytest.approx(-k_n * stretch, rel=1e-6)


def lever_arms(bond, option):
    """Where the shear force acts, from each centre: (particle 1, particle 2)."""
    if option in ("esys", "proportional"):  # ESyS-Particle: the centre distance split by the radii
        return tuple(r * bond.L0 / (bond.r1 + bond.r2) for r in (bond.r1, bond.r2))
    if option == "radius":
        return bond.r1, bond.r2
    return 0.5 * bond.L0, 0.5 * bond.L0  # midpoint


@pytest.mark.parametrize("gap", [0.0, 0.3e-3])
@pytest.mark.parametrize("option", ["esys", "proportional", "radius", "midpoint"])
def test_shear_stiffness_and_lever_arm_torques(tmp_path, liggghts, gap, option):
    bond = Bond(gap=gap)
    steps, slip = 200, 2.0e-8
    deck = PairDeck(bond, style_options=f"lever_arm {option}")
    speed = slip / (steps * deck.dt)
    deck.loading = [f"velocity two set 0 {speed!r} 0", f"run {steps}"]
    frames, _ = deck.run(tmp_path)
    frame = last(frames)
    shear_force = bond.k_s * slip
    assert frame.loc[2, "fy"] == pytest.approx(-shear_force, rel=1e-3)
    assert frame.loc[1, "fy"] == pytest.approx(shear_force, rel=1e-3)
    # b is dragged back along -y where the force acts on it, a forward along +y
    arm1, arm2 = lever_arms(bond, option)
    assert frame.loc[2, "tqz"] == pytest.approx(arm2 * shear_force, rel=1e-3)
    assert frame.loc[1, "tqz"] == pytest.approx(arm1 * shear_force, rel=1e-3)
    # torque about the origin: the arms balance the shear force's couple
    # when they add up to the centre distance
    couple = bond.L0 * frame.loc[2, "fy"]
    total = couple + frame.loc[1, "tqz"] + frame.loc[2, "tqz"]
    if option == "radius" and gap > 0:
        assert total == pytest.approx(-gap * shear_force, rel=1e-3)  # arms short of L0 by g
    else:
        assert abs(total) < 1e-9 * abs(couple)


def test_a_given_stiffness_ratio_sets_the_shear_and_twisting_springs(tmp_path, liggghts):
    bond = Bond(stiffness_ratio=6.0)  # softer than the isotropic 2(1 + 0.25) = 2.5
    assert bond.k_s == pytest.approx(bond.k_n / 6.0)
    steps, slip, angle = 200, 2.0e-8, 1.0e-5
    sheared = PairDeck(bond, bond_options="stiffness_ratio 6.0")
    sheared.loading = [f"velocity two set 0 {slip / (steps * sheared.dt)!r} 0", f"run {steps}"]
    frame = last(sheared.run(tmp_path / "shear")[0])
    assert frame.loc[2, "fy"] == pytest.approx(-bond.k_s * slip, rel=1e-3)
    twisted = PairDeck(bond, bond_options="stiffness_ratio 6.0")
    twisted.loading = [f"set atom 2 omegax {angle / (steps * twisted.dt)!r}", f"run {steps}"]
    frame = last(twisted.run(tmp_path / "twist")[0])
    assert frame.loc[2, "tqx"] == pytest.approx(-bond.k_t * angle, rel=1e-3)


@pytest.mark.parametrize(
    "option,gap,objective",
    [
        ("esys", 0.0, True),
        ("esys", 0.3e-3, True),
        ("proportional", 0.0, True),
        ("proportional", 0.3e-3, True),
        ("midpoint", 0.3e-3, True),
        ("radius", 0.0, True),
        ("radius", 0.3e-3, False),
    ],
)
def test_a_rigid_rotation_of_the_pair_makes_no_force_and_no_torque(
    tmp_path, liggghts, option, gap, objective
):
    """fix move turns both spheres as one body (positions, velocities and
    spins), half a radian about an axis oblique to the bond."""
    bond = Bond(gap=gap)
    deck = PairDeck(bond, style_options=f"lever_arm {option}")
    steps, angle = 500, 0.5
    period = 2 * math.pi * steps * deck.dt / angle
    axis = [float(c) for c in np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])]
    deck.loading = [
        f"fix turn all move rotate {bond.L0 / 2!r} 0 0 {axis[0]!r} {axis[1]!r} "
        f"{axis[2]!r} {period!r}",
        f"run {steps}",
    ]
    frames, _ = deck.run(tmp_path)
    largest = max(
        np.abs(frame[["fx", "fy", "fz", "tqx", "tqy", "tqz"]].to_numpy()).max()
        for frame in frames.values()
    )
    # a gap bridged by the particles' own radii slips by the gap times the
    # rotation across the bond: the shear force the radius arm makes, k_s g theta
    spurious = bond.k_s * 0.3e-3 * angle * math.sqrt(1 - axis[0] ** 2)
    if objective:
        assert largest < 1e-9 * spurious
    else:
        shear = np.linalg.norm(last(frames).loc[2, ["fx", "fy", "fz"]].to_numpy().astype(float))
        assert shear == pytest.approx(spurious, rel=0.02)


def rotation_matrix(axis, angle):
    """Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


@pytest.mark.parametrize("option", ["esys", "proportional"])
def test_a_loaded_pair_turned_rigidly_carries_its_loads_round_unchanged(tmp_path, liggghts, option):
    """A gapped pair stretched, sheared along y, twisted about x and bent about
    z (velocities and spins prescribed without integrating, so the geometry
    stays put while the springs load), then turned as one body by half a
    radian about an oblique axis (fix move: positions, velocities and spins).
    Every force and torque on both particles must be the loaded state's
    vector turned by the same rotation: the same magnitude, the new direction."""
    bond = Bond(gap=0.3e-3)
    deck = PairDeck(bond, style_options=f"lever_arm {option}")
    load_steps, slip, twist, bend = 200, 2.0e-8, 1.0e-5, 1.0e-5
    rate = 1.0 / (load_steps * deck.dt)
    steps, angle = 4000, 0.5
    period = 2 * math.pi * steps * deck.dt / angle
    axis = [float(c) for c in np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])]
    deck.loading = [
        "displace_atoms two move 1.0e-7 0 0",
        f"velocity two set 0 {slip * rate!r} 0",
        f"set atom 1 omegax {-0.5 * twist * rate!r} omegaz {-0.5 * bend * rate!r}",
        f"set atom 2 omegax {0.5 * twist * rate!r} omegaz {0.5 * bend * rate!r}",
        f"run {load_steps}",
        "velocity all set 0 0 0",
        "set group all omegax 0 omegay 0 omegaz 0",
        "run 1",
        f"fix turn all move rotate {bond.L0 / 2!r} 0 0 {axis[0]!r} {axis[1]!r} {axis[2]!r} "
        f"{period!r}",
        f"run {steps}",
    ]
    frames, _ = deck.run(tmp_path)
    loaded, turned = frames[load_steps + 1], last(frames)
    assert last(frames) is frames[load_steps + 1 + steps]
    rotation = rotation_matrix(axis, angle)
    for columns in (["fx", "fy", "fz"], ["tqx", "tqy", "tqz"]):
        for atom in (1, 2):
            before = loaded.loc[atom, columns].to_numpy(dtype=float)
            after = turned.loc[atom, columns].to_numpy(dtype=float)
            size = np.linalg.norm(before)
            assert size > 0.0
            assert np.linalg.norm(after) == pytest.approx(size, rel=1e-6)
            assert np.linalg.norm(after - rotation @ before) < 1e-3 * size
    # every load was there to turn: shear, twist and bend, not only the stretch
    assert abs(loaded.loc[2, "fy"]) > 0.1 * bond.k_s * slip
    assert abs(loaded.loc[2, "tqx"]) > 0.5 * bond.k_t * twist


def test_one_particle_of_an_unequal_pair_turned_loads_as_in_esys_and_in_the_symmetric_choice(
    tmp_path, liggghts
):
    """Touching spheres of 1.0 and 0.6 mm on the x axis (L = 1.6 mm); the small
    one, 2, turned by theta = 1e-5 about z, the positions fixed.  Worked out by
    hand from the shear spring k_s and the bending spring k_b:

    esys (ESyS-Particle's RotBondedInteraction): both spins make slip with the
    arm L/2 = 0.8 mm: 2's slip point moves by 0.8 mm x theta along -y, so
    F_y(2) = +k_s 0.8 mm theta, F_y(1) = -F_y(2); the torques take the arms
    r_i L/(r_1 + r_2) = 1.0 and 0.6 mm: T_z(1) = 1.0 mm x F_y(1),
    T_z(2) = 0.6 mm x F_y(1), plus the bending moment +-0.5 k_b theta.
    proportional (symmetric): the slip arm of 2 is its lever arm, 0.6 mm:
    F_y(2) = +k_s 0.6 mm theta, T_z(1) = 1.0 mm x F_y(1), T_z(2) = 0.6 mm x F_y(1).
    So ESyS's convention is 4/3 as stiff for the small particle's rotation."""
    bond = Bond()
    theta, steps = 1.0e-5, 200
    slip_arm = {"esys": 0.8e-3, "proportional": 0.6e-3}
    for option, arm in slip_arm.items():
        deck = PairDeck(bond, style_options=f"lever_arm {option}")
        deck.loading = [f"set atom 2 omegaz {theta / (steps * deck.dt)!r}", f"run {steps}"]
        frame = last(deck.run(tmp_path / option)[0])
        shear = bond.k_s * arm * theta
        bending = 0.5 * bond.k_b * theta
        assert frame.loc[2, "fy"] == pytest.approx(shear, rel=1e-6)
        assert frame.loc[1, "fy"] == pytest.approx(-shear, rel=1e-6)
        assert frame.loc[1, "tqz"] == pytest.approx(-1.0e-3 * shear + bending, rel=1e-6)
        assert frame.loc[2, "tqz"] == pytest.approx(-0.6e-3 * shear - bending, rel=1e-6)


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


def test_breaks_in_pure_twisting_at_the_criterion_moment(tmp_path, liggghts):
    # tau = |M_t| R/J alone reaches c_b: M_tc = c_b J/R
    bond = Bond(cohesion=2.0e6, tan_phi=0.7)
    deck = PairDeck(bond)
    critical_angle = bond.cohesion * bond.J / bond.R / bond.k_t
    per_step = critical_angle / 120.5  # the criterion is crossed inside step 121
    deck.loading = [f"set atom 2 omegax {per_step / deck.dt!r}", "run 200"]
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 121
    assert frames[120].loc[2, "tqx"] == pytest.approx(-bond.k_t * 120 * per_step, rel=1e-6)
    # the bond carries its load in the step it breaks (ESyS-Particle's convention)
    assert frames[121].loc[2, "tqx"] == pytest.approx(-bond.k_t * 121 * per_step, rel=1e-6)
    assert all(
        (frames[step][["tqx", "tqy", "tqz"]].to_numpy() == 0.0).all() for step in range(122, 201)
    )


@pytest.mark.parametrize("bending_factor", [0.5, 1.0])
def test_breaks_in_pure_bending_at_the_criterion_moment(tmp_path, liggghts, bending_factor):
    # sigma = |M_b| R/I alone reaches the tensile cut-off c_b/tan_phi_b (and
    # with it tau = 0 >= c_b - sigma tan_phi_b): M_bc = c_b I/(R tan_phi_b),
    # of the moment the bond applies
    bond = Bond(r1=0.8e-3, r2=0.8e-3, cohesion=2.0e6, tan_phi=0.7, bending_factor=bending_factor)
    deck = PairDeck(bond)
    critical_moment = bond.cohesion * bond.I / (bond.R * bond.tan_phi)
    critical_angle = critical_moment / (bending_factor * bond.k_b)
    per_step = critical_angle / 120.5
    spin = 0.5 * per_step / deck.dt  # opposite spins: relative rotation without slip
    deck.loading = [f"set atom 1 omegaz {-spin!r}", f"set atom 2 omegaz {spin!r}", "run 200"]
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 121
    assert frames[120].loc[2, "tqz"] == pytest.approx(
        -bending_factor * bond.k_b * 120 * per_step, rel=1e-6
    )
    assert frames[121].loc[2, "tqz"] == pytest.approx(
        -bending_factor * bond.k_b * 121 * per_step, rel=1e-6
    )
    assert (frames[122][["fx", "fy", "fz", "tqx", "tqy", "tqz"]].to_numpy() == 0.0).all()


def pull_apart(deck: PairDeck) -> float:
    """Load ``deck`` to pull particle 2 away at a constant speed that crosses the
    tensile cut-off inside step 151, for 300 steps; the stretch per step."""
    bond = deck.bond
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    per_step = critical_stretch / 150.5
    deck.loading = [
        f"velocity two set {per_step / deck.dt!r} 0 0",
        "fix pull two nve/sphere",
        "fix hold two setforce 0 0 0",
        "run 300",
    ]
    return per_step


def test_breaks_in_pure_tension_at_the_cutoff(tmp_path, liggghts):
    deck = PairDeck(Bond(cohesion=2.0e6, tan_phi=1.0))
    bond, per_step = deck.bond, pull_apart(deck)
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 151
    # before and in the breaking step: the bond carries kn * stretch; after:
    # nothing, the pair is apart
    assert frames[150].loc[1, "fx"] == pytest.approx(bond.k_n * 150 * per_step, rel=1e-6)
    assert frames[151].loc[1, "fx"] == pytest.approx(bond.k_n * 151 * per_step, rel=1e-6)
    assert all(frames[s].loc[1, "fx"] == 0.0 for s in range(152, 301))


@pytest.mark.parametrize("pre_stretch_ratio", [0.0, 0.4, -0.6])
def test_breaks_in_shear_by_mohr_coulomb(tmp_path, liggghts, pre_stretch_ratio):
    """Pure shear (0), shear under tension (0.4) and under compression (-0.6),
    the normal stress given as a fraction of the tensile cut-off.  The bond
    carries its load in the step it breaks; from the next step the pair meets
    by contact only: none in tension or when just touching, and when
    compressed the linear contact's k_n pi E (r_1+r_2)/4 times the overlap
    (the pair does not move along the axis, so no dashpot acts)."""
    bond = Bond(cohesion=2.0e6, tan_phi=0.7)
    deck = PairDeck(bond)
    sigma = pre_stretch_ratio * bond.cohesion / bond.tan_phi
    pre_stretch = sigma * bond.A / bond.k_n
    shear_strength = bond.cohesion - sigma * bond.tan_phi  # tau at failure
    critical_slip = shear_strength * bond.A / bond.k_s
    per_step = critical_slip / 120.5
    deck.loading = [
        f"displace_atoms two move {pre_stretch!r} 0 0",
        f"velocity two set 0 {per_step / deck.dt!r} 0",
        "run 200",
    ]
    frames, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 121
    assert frames[120].loc[2, "fy"] == pytest.approx(-bond.k_s * 120 * per_step, rel=1e-6)
    assert frames[121].loc[2, "fy"] == pytest.approx(-bond.k_s * 121 * per_step, rel=1e-6)
    assert frames[121].loc[2, "fx"] == pytest.approx(-bond.k_n * pre_stretch, rel=1e-6)
    contact_k_n = math.pi * bond.E * (bond.r1 + bond.r2) / 4
    for step in range(122, 201):
        pushed = frames[step].loc[2, "fx"]
        if pre_stretch_ratio < 0:
            assert pushed == pytest.approx(contact_k_n * -pre_stretch, rel=1e-6)
        else:
            assert (frames[step].loc[2, ["fx", "fy", "fz"]].to_numpy() == 0.0).all()


@pytest.mark.parametrize("contact_model", ["hooke/cylinder", "hertz"])
def test_after_breaking_only_frictional_contact_remains(tmp_path, liggghts, contact_model):
    bond = Bond(cohesion=2.0e6, tan_phi=1.0, friction=0.5)
    deck = PairDeck(bond, contact_model=contact_model)
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    overlap = 2.0e-6
    slide = 1.0e-5 / (200 * deck.dt)
    deck.loading = [
        f"displace_atoms two move {2 * critical_stretch!r} 0 0",
        "run 1",  # break in tension
        f"displace_atoms two move {3 * critical_stretch!r} 0 0",
        "run 1",  # pulled apart
        f"displace_atoms two move {-5 * critical_stretch - overlap!r} 0 0",  # pushed to overlap
        f"fix slide two move linear 0 {slide!r} 0",
        "run 400",  # sliding without rolling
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


def test_a_broken_pair_touches_by_esys_particles_linear_contact(tmp_path, liggghts):
    """k_n = pi E (r_i+r_j)/4 and k_t = pi G (r_i+r_j)/4: the stiffness of a
    cylinder of diameter and length r_i + r_j (ESyS-Particle's frictional
    interaction, scaled from E and nu)."""
    bond = Bond(cohesion=2.0e6, tan_phi=1.0, friction=0.5)
    deck = PairDeck(bond)
    critical_stretch = bond.cohesion / bond.tan_phi * bond.A / bond.k_n
    overlap, steps, slide = 2.0e-6, 50, 1.0e-7
    deck.loading = [
        f"displace_atoms two move {2 * critical_stretch!r} 0 0",
        "run 1",  # break in tension
        f"displace_atoms two move {-2 * critical_stretch - overlap!r} 0 0",
        "run 1",  # overlap, at rest
        f"velocity two set 0 {slide / (steps * deck.dt)!r} 0",
        f"run {steps}",  # tangential slip
        "velocity two set 0 0 0",
        "run 1",  # at rest: no damping
    ]
    frames, thermo = deck.run(tmp_path)
    assert thermo["bb[1]"].iloc[-1] == 1
    k_n = math.pi * bond.E * (bond.r1 + bond.r2) / 4
    k_t = math.pi * bond.G * (bond.r1 + bond.r2) / 4
    at_rest = frames[2]
    assert at_rest.loc[2, "fx"] == pytest.approx(k_n * overlap, rel=1e-6)
    assert (at_rest.loc[2, ["fy", "fz"]].to_numpy() == 0.0).all()
    slid = last(frames)
    assert slid.loc[2, "fx"] == pytest.approx(k_n * overlap, rel=1e-6)
    assert abs(k_t * slide) < bond.friction * k_n * overlap  # below the Coulomb limit
    assert slid.loc[2, "fy"] == pytest.approx(-k_t * slide, rel=1e-6)


@pytest.mark.parametrize("contact_delay", [1, 5])
def test_a_broken_pair_meets_by_contact_after_the_contact_delay(tmp_path, liggghts, contact_delay):
    # bonded while overlapping, then stretched past the tensile strength by
    # less than the overlap: the bond breaks with the spheres still pressed together
    touching = Bond(cohesion=2.0e6, tan_phi=1.0)
    critical_stretch = touching.cohesion / touching.tan_phi * touching.A / touching.k_n
    bond = Bond(cohesion=2.0e6, tan_phi=1.0, gap=-4 * critical_stretch)
    deck = PairDeck(bond, style_options=f"contact_delay {contact_delay}")
    deck.loading = [f"displace_atoms two move {2 * critical_stretch!r} 0 0", "run 8"]
    frames, thermo = deck.run(tmp_path)
    assert thermo["bb[1]"].iloc[-1] == 1  # broke in the run's set-up, at step 0
    push_on_two = [frames[step].loc[2, "fx"] for step in range(1, 9)]
    # no interaction until contact_delay steps later, then the contact's
    # repulsion (sphere 2 sits on the +x side)
    assert push_on_two[: contact_delay - 1] == [0.0] * (contact_delay - 1)
    assert all(force > 0.0 for force in push_on_two[contact_delay - 1 :])


def neighbor_builds_of_last_run(log):
    """The "Neighbor list builds" count LIGGGHTS prints after the log's last run."""
    counts = [
        int(line.split("=")[1])
        for line in log.read_text().splitlines()
        if line.startswith("Neighbor list builds")
    ]
    return counts[-1]


def test_an_overlapping_pair_feels_its_bond_then_the_contact_without_a_rebuild(tmp_path, liggghts):
    """Bonded while overlapping and twisted until the bond breaks, at rest
    otherwise: while intact only the bond acts (no stretch, so no force along
    the axis, only the twisting moment); from the step after the break the
    linear contact's k_n * overlap pushes the spheres apart, with no
    neighbor rebuild in the whole run (the pair is already listed)."""
    overlap = 2.0e-6
    bond = Bond(cohesion=2.0e6, tan_phi=1.0, gap=-overlap)
    deck = PairDeck(bond)
    critical_angle = bond.cohesion * bond.J / bond.R / bond.k_t
    per_step = critical_angle / 4.5  # the criterion is crossed inside step 5
    deck.loading = [f"set atom 2 omegax {per_step / deck.dt!r}", "run 10"]
    frames, thermo = deck.run(tmp_path)
    broken_at = first_broken_step(thermo)
    assert broken_at == 5
    intact = [frames[step].loc[2] for step in range(1, broken_at + 1)]
    assert all(frame["fx"] == 0.0 for frame in intact)
    assert all(frame["tqx"] < 0.0 for frame in intact[:-1])  # the twisting moment resists
    k_n = math.pi * bond.E * (bond.r1 + bond.r2) / 4  # ESyS-Particle's linear contact
    # the spin is along the normal: no slip at the contact point, no damping at rest
    for step in range(broken_at + 1, 11):
        assert frames[step].loc[2, "fx"] == pytest.approx(k_n * overlap, rel=1e-6)
        assert (frames[step].loc[2, ["fy", "fz", "tqx", "tqy", "tqz"]].to_numpy() == 0.0).all()
    assert neighbor_builds_of_last_run(tmp_path / "in.pair.log") == 0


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
    # one bond per particle: sqrt(m/k_n) of the lighter particle, unless rotation
    # is tighter; the shear spring turns a particle with its radius (touching:
    # r_i L/(r_1+r_2) = r_i) for a slip its spin makes with the arm L/2 (esys)
    masses = [4 / 3 * math.pi * r**3 * bond.density for r in (bond.r1, bond.r2)]
    rotational = [
        math.sqrt(
            0.4
            * m
            * r**2
            / (bond.bending_factor * bond.k_b + bond.k_t + bond.k_s * r * bond.L0 / 2)
        )
        for m, r in zip(masses, (bond.r1, bond.r2))
    ]
    expected = min(min(math.sqrt(m / bond.k_n) for m in masses), min(rotational))
    assert thermo["bb[4]"].iloc[-1] == pytest.approx(expected, rel=1e-4)


def test_the_pressure_holds_the_shear_forces_virial(tmp_path, liggghts):
    # the bond's only force is the shear force on b, F_y = -k_s slip, at
    # separation (L0, 0, 0): the virial's xy term is L0 F_y over the box volume
    bond = Bond()
    steps, slip = 200, 2.0e-8
    deck = PairDeck(
        bond,
        computes=["compute p all pressure thermo_temp virial"],
        thermo_columns=["c_p[1]", "c_p[4]"],
    )
    deck.loading = [f"velocity two set 0 {slip / (steps * deck.dt)!r} 0", f"run {steps}"]
    frames, thermo = deck.run(tmp_path)
    volume = 0.02**3
    shear_force = last(frames).loc[2, "fy"]
    assert shear_force == pytest.approx(-bond.k_s * slip, rel=1e-3)
    assert thermo["p[4]"].iloc[-1] == pytest.approx(bond.L0 * shear_force / volume, rel=1e-9)
    assert abs(thermo["p[1]"].iloc[-1]) < 1e-9 * abs(thermo["p[4]"].iloc[-1])


def successive_peaks(signal):
    """Values and positions of the local maxima of a sampled oscillation."""
    inner = signal[1:-1]
    at = np.flatnonzero((inner > signal[:-2]) & (inner >= signal[2:]) & (inner > 0)) + 1
    return signal[at], at


@pytest.mark.parametrize("mode", ["normal", "slip", "twisting", "bending"])
def test_bond_damping_is_a_fraction_of_critical_for_each_mode(tmp_path, liggghts, mode):
    """Two free equal spheres set vibrating in one mode of their relative
    motion: the decay per cycle and the period are those of a damped
    oscillator with the mode's stiffness and inertia, worked out on paper
    for two spheres of mass m and moment of inertia I = 0.4 m r^2 touching
    (the lever arms are r):
      normal    k_n / (m/2)
      slip      k_s (1/m + 1/m + r^2/I + r^2/I) = 7 k_s/m
                (the shear-force points move by translation and rotation)
      twisting  k_t / (I/2)
      bending   bending_factor k_b / (I/2)"""
    beta = 0.05
    bond = Bond(r1=0.8e-3, r2=0.8e-3)
    m, inertia = bond.masses[0], bond.inertias[0]
    stiffness_over_inertia = {
        "normal": bond.k_n / (m / 2),
        "slip": 7 * bond.k_s / m,
        "twisting": bond.k_t / (inertia / 2),
        "bending": bond.bending_factor * bond.k_b / (inertia / 2),
    }[mode]
    natural = math.sqrt(stiffness_over_inertia)
    period = 2 * math.pi / (natural * math.sqrt(1 - beta**2))
    deck = PairDeck(bond, bond_options=f"damping {beta}")
    deck.dt_fraction = period / 400 / bond.critical_step
    cycles = 6
    v, w = 1.0e-4, 0.1
    # the slip mode with no net angular momentum: spins that balance the
    # particles' opposite sideways motion, m v L0 + 2 I omega = 0
    balancing_spin = -m * v * bond.L0 / (2 * inertia)
    start = {
        "normal": [f"velocity one set {-v} 0 0", f"velocity two set {v} 0 0"],
        "slip": [
            f"velocity one set 0 {-v} 0",
            f"velocity two set 0 {v} 0",
            f"set atom 1 omegaz {balancing_spin!r}",
            f"set atom 2 omegaz {balancing_spin!r}",
        ],
        "twisting": [f"set atom 1 omegax {-w}", f"set atom 2 omegax {w}"],
        "bending": [f"set atom 1 omegaz {-w}", f"set atom 2 omegaz {w}"],
    }[mode]
    steps = int(cycles * period / deck.dt)
    deck.loading = [*start, "fix integrate all nve/sphere", f"run {steps}"]
    frames, _ = deck.run(tmp_path)
    column = {"normal": "fx", "slip": "fy", "twisting": "tqx", "bending": "tqz"}[mode]
    signal = np.array([frames[step].loc[2, column] for step in sorted(frames)])
    peaks, at = successive_peaks(signal)
    assert len(peaks) >= cycles - 1
    decrement = np.polyfit(np.arange(len(peaks)), np.log(peaks), 1)[0]
    assert -decrement == pytest.approx(2 * math.pi * beta / math.sqrt(1 - beta**2), rel=0.03)
    assert np.diff(at).mean() * deck.dt == pytest.approx(period, rel=0.01)
