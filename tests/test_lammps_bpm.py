"""The LAMMPS comparison's deck (failcast-bench lammps): LAMMPS' BPM package
runs the project's sample with every bond, and a failed run says why in one line."""

from __future__ import annotations

import pytest

from failcast.bench import lammps
from failcast.datafile import read_data_file
from failcast.parameters import Loading
from failcast.simulation import pack_sample
from small_rock import SMALL_CYLINDER

STABLE_STEP = 2e-8  # s, below the small sample's critical step with the deck's bonds (about 3e-8 s)


@pytest.fixture(scope="module")
def small_sample(tmp_path_factory):
    data_file = tmp_path_factory.mktemp("sample") / "small.data"
    pack_sample(SMALL_CYLINDER, data_file)
    return read_data_file(data_file)


def test_lammps_holds_every_bond_of_the_sample_while_both_ends_close(small_sample, tmp_path):
    run = lammps.run_lammps(tmp_path, small_sample, STABLE_STEP, Loading())
    assert run["particles"] == len(small_sample.radii)
    # every bond of the sample, read once and kept through the elastic window
    assert run["bonds_at_start"] == len(small_sample.bonds)
    assert run["bonds_at_end"] == len(small_sample.bonds)
    # the sample pushes back on both driven layers, and the two forces balance
    top, bottom = run["axial_force_top_N"], run["axial_force_bottom_N"]
    assert top > 0 > bottom
    assert abs(top + bottom) < 0.01 * top
    assert run["us_per_particle_step"] > 0


def test_a_failed_lammps_run_names_lammps_error_in_one_line(small_sample, tmp_path):
    # a time step far past the critical one: the bonds overshoot until atoms
    # leave the box, which LAMMPS stops with an error
    with pytest.raises(lammps.LammpsError, match=r"LAMMPS failed in .*: ERROR") as raised:
        lammps.run_lammps(tmp_path, small_sample, 1e-5, Loading())
    assert "\n" not in str(raised.value)
