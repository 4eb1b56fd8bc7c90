"""failcast's LIGGGHTS against ESyS-Particle on one small sample.

Runs only where Debian's ESyS-Particle is installed (``snakemake
esys_validation`` installs it; CI does not), and skips cleanly elsewhere."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from failcast.esys_validation import (
    AS_ESYS,
    EsysError,
    EsysSettings,
    esys_installed,
    run_esys,
    validate,
)
from failcast.schema import default
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

pytestmark = [
    pytest.mark.engine, pytest.mark.esys,
    pytest.mark.skipif(not esys_installed(),
                       reason="ESyS-Particle is not installed (Debian's esys-particle: no "
                              "esysparticle or mpirun on the PATH)"),
]

# touching pairs only, as the validation bonds them: ESyS's bond rest length
# is r_i + r_j, so both engines start with every bond unstressed
TOUCHING = dataclasses.replace(SMALL_CYLINDER, gap_tolerance=default("validation", "gap_tolerance"))


@pytest.fixture(scope="module")
def engines(tmp_path_factory, liggghts):
    liggghts_run, esys_run = validate(tmp_path_factory.mktemp("esys"), TOUCHING, SMALL_ROCK,
                                      SMALL_LOADING, bond_damping=0.0,
                                      esys=EsysSettings(timeout=1800), binary=liggghts)
    return liggghts_run, esys_run


def test_both_engines_read_the_same_sample(engines):
    liggghts_run, esys_run = engines
    assert esys_run.processes >= 2  # ESyS's master rank and its worker
    assert esys_run.checkpoints.particles.iloc[0] == liggghts_run.checkpoints.particles.iloc[0]
    assert esys_run.time_step == liggghts_run.time_step


def test_both_engines_close_the_platens_alike(engines):
    liggghts_run, esys_run = engines
    common = min(len(liggghts_run.checkpoints), len(esys_run.checkpoints))
    ours, theirs = liggghts_run.checkpoints.iloc[:common], esys_run.checkpoints.iloc[:common]
    np.testing.assert_array_equal(ours.step, theirs.step)
    np.testing.assert_allclose(theirs.displacement, ours.displacement, rtol=1e-9)
    np.testing.assert_allclose(theirs.time, ours.time, rtol=1e-12)


def test_every_listed_bond_starts_intact_in_esys(engines):
    _, esys_run = engines
    assert esys_run.checkpoints.broken_bonds.iloc[0] == 0


def test_elastic_slopes_agree(engines):
    """Same bond normal and shear springs (pi E_b R^2 / L0 and its shear
    analogue, R the mean radius of touching particles) in both engines: the
    linear part of the stress-strain curve differs only through bending,
    contacts and platens, which a bonded rock's stiffness barely feels."""
    liggghts_run, esys_run = engines
    ratio = esys_run.macro.youngs_modulus / liggghts_run.macro.youngs_modulus
    assert 0.8 < ratio < 1.25


def test_esys_sample_fails_by_breaking_bonds(engines):
    _, esys_run = engines
    table = esys_run.checkpoints
    at_peak = table.broken_bonds[table.step == esys_run.macro.peak_step].iloc[0]
    assert table.stress.iloc[-1] < 0.6 * esys_run.macro.ucs
    # failure is the bonds breaking: more break after the peak than before it
    assert table.broken_bonds.iloc[-1] > 2 * at_peak


def test_a_failing_driver_stops_with_its_error_and_log(tmp_path):
    broken = tmp_path / "broken.data"
    broken.write_text("LIGGGHTS data file\n\n1 atoms\n0 bonds\n")  # no box, no atoms
    with pytest.raises(EsysError, match=r"DriverError: .*broken.data.*log: .*esys.log"):
        run_esys(tmp_path / "run", broken, TOUCHING, SMALL_ROCK,
                 dataclasses.replace(SMALL_LOADING, **AS_ESYS), 1e-8, EsysSettings(timeout=300))
