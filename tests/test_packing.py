import numpy as np
import pytest

from failcast.bonding import coordination_number, find_bonds, max_overlap, write_liggghts_data
from failcast.packing import Packing, pack_cylinder

R_MIN, R_MAX = 0.25e-3, 0.5e-3


@pytest.fixture(scope="module")
def small_packing():
    return pack_cylinder(2e-3, 8e-3, R_MIN, R_MAX, seed=7)


@pytest.fixture(scope="module")
def tiny_packing():
    return pack_cylinder(1.5e-3, 4e-3, R_MIN, R_MAX, seed=3)


def brute_force_gaps(packing):
    """Surface gaps of all pairs i < j, without any spatial index."""
    first, second = np.triu_indices(len(packing.radii), k=1)
    distances = np.linalg.norm(packing.positions[first] - packing.positions[second], axis=1)
    return first, second, distances - packing.radii[first] - packing.radii[second]


def test_spheres_lie_inside_the_cylinder(small_packing):
    p = small_packing
    x, y, z = p.positions.T
    assert np.all(np.hypot(x, y) + p.radii <= p.cylinder_radius * (1 + 1e-9))
    assert np.all(z - p.radii >= -1e-9 * p.height)
    assert np.all(z + p.radii <= p.height * (1 + 1e-9))


def test_radii_stay_in_the_requested_range(small_packing):
    assert small_packing.radii.min() >= R_MIN
    assert small_packing.radii.max() <= R_MAX
    # The fill-in must reach down to the small end of the range.
    assert small_packing.radii.min() < 1.1 * R_MIN


def test_spheres_do_not_overlap(small_packing):
    first, second, gaps = brute_force_gaps(small_packing)
    smaller = np.minimum(small_packing.radii[first], small_packing.radii[second])
    assert np.max(-gaps / smaller) <= 1e-6
    assert max_overlap(small_packing) <= 1e-6


def test_max_overlap_measures_relative_to_the_smaller_sphere():
    packing = Packing(
        np.array([[0.0, 0.0, 0.0], [2.8, 0.0, 0.0], [10.0, 0.0, 0.0]]),
        np.array([2.0, 1.0, 1.0]),
        cylinder_radius=20.0,
        height=20.0,
    )
    assert max_overlap(packing) == pytest.approx(0.2)


def test_packing_is_dense(small_packing):
    # A narrow cylinder loses density at its wall; random loose packings stay near 0.4.
    assert small_packing.solid_fraction() >= 0.5


def test_wide_radius_range_packs_denser(small_packing):
    wide = pack_cylinder(2e-3, 8e-3, R_MIN / 2, R_MAX, seed=7)
    assert wide.solid_fraction() > small_packing.solid_fraction()


def test_bonds_match_brute_force(tiny_packing):
    tolerance = 0.05
    bonds = find_bonds(tiny_packing, tolerance)
    first, second, gaps = brute_force_gaps(tiny_packing)
    smaller = np.minimum(tiny_packing.radii[first], tiny_packing.radii[second])
    expected = np.column_stack([first, second])[gaps <= tolerance * smaller]
    expected = expected[np.lexsort((expected[:, 1], expected[:, 0]))]
    np.testing.assert_array_equal(bonds, expected)
    assert len(bonds) > len(tiny_packing.radii)


def test_every_particle_is_bonded(small_packing):
    bonds = find_bonds(small_packing, 0.05)
    assert np.all(np.bincount(bonds.ravel(), minlength=len(small_packing.radii)) >= 1)


def test_coordination_number_counts_both_ends_of_a_bond(small_packing):
    bonds = find_bonds(small_packing, 0.05)
    assert coordination_number(len(small_packing.radii), bonds) == pytest.approx(
        2 * len(bonds) / len(small_packing.radii)
    )
    # Gap-fitted spheres touch several neighbours each.
    assert coordination_number(len(small_packing.radii), bonds) > 4


def test_same_seed_gives_identical_packing(tiny_packing):
    again = pack_cylinder(1.5e-3, 4e-3, R_MIN, R_MAX, seed=3)
    np.testing.assert_array_equal(again.positions, tiny_packing.positions)
    np.testing.assert_array_equal(again.radii, tiny_packing.radii)


def test_other_seed_gives_other_packing(tiny_packing):
    other = pack_cylinder(1.5e-3, 4e-3, R_MIN, R_MAX, seed=4)
    assert len(other.radii) != len(tiny_packing.radii) or not np.array_equal(
        other.positions, tiny_packing.positions
    )


@pytest.mark.parametrize(
    "arguments, name",
    [
        ((0.0, 8e-3, R_MIN, R_MAX), "cylinder_radius"),
        ((2e-3, -1.0, R_MIN, R_MAX), "height"),
        ((2e-3, 8e-3, 0.0, R_MAX), "r_min"),
        ((2e-3, 8e-3, R_MAX, R_MIN), "radius range inverted"),
        ((2e-3, 8e-3, R_MIN, 2.5e-3), "r_max"),
        ((2e-3, 3e-3, R_MIN, 1.6e-3), "r_max"),
    ],
)
def test_bad_packing_parameters_are_named(arguments, name):
    with pytest.raises(ValueError, match=name):
        pack_cylinder(*arguments, seed=0)


def test_negative_gap_tolerance_is_rejected(tiny_packing):
    with pytest.raises(ValueError, match="gap_tolerance"):
        find_bonds(tiny_packing, -0.01)


def test_non_positive_density_is_rejected(tiny_packing, tmp_path):
    with pytest.raises(ValueError, match="density"):
        write_liggghts_data(tmp_path / "rock.data", tiny_packing, np.empty((0, 2), int), 0.0)
    assert list(tmp_path.iterdir()) == []


def read_data_file(path):
    """Header counts, box, atoms and zero-based bonds of a LIGGGHTS data file."""
    lines = path.read_text().splitlines()
    counts = {
        line.split()[1]: int(line.split()[0]) for line in lines if line.endswith(("atoms", "bonds"))
    }
    box = [tuple(map(float, line.split()[:2])) for line in lines if line.endswith("hi")]
    sections, current = {}, None
    for line in lines[1:]:
        if line in ("Atoms", "Bonds"):
            current = sections.setdefault(line, [])
        elif line and current is not None:
            current.append(line.split())
    atoms = np.array(sections["Atoms"], dtype=float)
    bonds = np.array(sections["Bonds"], dtype=int)
    return lines[0], counts, box, atoms, bonds


def test_data_file_round_trips(tiny_packing, tmp_path):
    path = tmp_path / "rock.data"
    path.write_text("stale\n")
    bonds = find_bonds(tiny_packing, 0.05)
    write_liggghts_data(path, tiny_packing, bonds, 2650.0)

    title, counts, box, atoms, bond_rows = read_data_file(path)
    n = len(tiny_packing.radii)
    assert title == (
        f"LIGGGHTS data file: bonded cylinder, {n} particles, {len(bonds)} bonds (failcast)"
    )
    assert counts == {"atoms": n, "bonds": len(bonds)}
    half_width = 3.0 * tiny_packing.cylinder_radius
    assert box == [
        (-half_width, half_width),
        (-half_width, half_width),
        (-0.5 * tiny_packing.height, 1.5 * tiny_packing.height),
    ]
    np.testing.assert_array_equal(atoms[:, 0], np.arange(1, n + 1))
    np.testing.assert_array_equal(atoms[:, 1], 1)
    np.testing.assert_array_equal(atoms[:, 2:5], tiny_packing.positions)
    np.testing.assert_array_equal(atoms[:, 5], 2 * tiny_packing.radii)
    np.testing.assert_array_equal(atoms[:, 6], 2650.0)
    np.testing.assert_array_equal(
        bond_rows[:, :2], np.column_stack([np.arange(1, len(bonds) + 1), np.ones(len(bonds))])
    )
    np.testing.assert_array_equal(bond_rows[:, 2:] - 1, bonds)
    assert [entry.name for entry in tmp_path.iterdir()] == ["rock.data"]
