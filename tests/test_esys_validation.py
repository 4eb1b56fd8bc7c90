"""failcast's LIGGGHTS against ESyS-Particle on one small sample.

Runs only where Debian's ESyS-Particle is installed (``snakemake
esys_validation`` installs it; CI does not), and skips cleanly elsewhere."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from failcast.schema import default
from failcast.validation.esys_runs import (
    EsysError,
    EsysSettings,
    esys_installed,
    run_esys,
    validate,
)
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

pytestmark = [
    pytest.mark.esys,
    pytest.mark.skipif(
        not esys_installed(),
        reason="ESyS-Particle is not installed (Debian's esys-particle: no "
        "esysparticle or mpirun on the PATH)",
    ),
]

# touching pairs only, as the validation bonds them: ESyS's bond rest length
# is r_i + r_j, so both engines start with every bond unstressed
TOUCHING = dataclasses.replace(SMALL_CYLINDER, gap_tolerance=default("validation", "gap_tolerance"))


@pytest.fixture(scope="module")
def engines(tmp_path_factory, liggghts):
    liggghts_run, esys_run = validate(
        tmp_path_factory.mktemp("esys"),
        TOUCHING,
        SMALL_ROCK,
        SMALL_LOADING,
        esys=EsysSettings(timeout=1800),
        binary=liggghts,
    )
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


def test_the_studys_settings_give_esys_particles_stiffness_and_strength(engines):
    """The study's defaults are ESyS-Particle's conventions (bond, slip and
    lever arms, breaking step, platen springs pi r K, frictionless platens,
    no dashpots): E from the platens and from the middle half, and UCS, agree
    within 3 %, Poisson's ratio within 0.02 (what docs/esys-validation.md
    measures on rock 1's packing)."""
    liggghts_run, esys_run = engines
    ours, theirs = liggghts_run.macro, esys_run.macro
    assert ours.youngs_modulus == pytest.approx(theirs.youngs_modulus, rel=0.03)
    assert liggghts_run.youngs_modulus_mid == pytest.approx(esys_run.youngs_modulus_mid, rel=0.03)
    assert ours.ucs == pytest.approx(theirs.ucs, rel=0.03)
    assert ours.poisson_ratio == pytest.approx(theirs.poisson_ratio, abs=0.02)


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
        run_esys(
            tmp_path / "run",
            broken,
            TOUCHING,
            SMALL_ROCK,
            SMALL_LOADING,
            1e-8,
            EsysSettings(timeout=300),
        )
