"""The run sanity checks on checkpoint tables whose answer is known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from failcast.sanity import UnphysicalRun, check_run, platen_work

AREA = 1.0e-4  # m^2


def elastic_run(rows=20, kinetic_share=0.01):
    """A linear-elastic loading: stress k * displacement, a little kinetic energy."""
    displacement = np.linspace(1e-6, 2e-5, rows)
    stiffness = 1.0e12  # Pa/m
    table = pd.DataFrame(
        {
            "step": np.arange(1, rows + 1) * 1000,
            "displacement": displacement,
            "stress": stiffness * displacement,
            "particles": 100,
        }
    )
    work = 0.5 * stiffness * AREA * displacement**2
    table["kinetic_energy"] = kinetic_share * work
    return table, work


def test_platen_work_of_a_linear_spring_is_its_elastic_energy():
    table, work = elastic_run()
    assert platen_work(table, AREA) == pytest.approx(work, rel=1e-12)


def test_a_quasi_static_run_passes():
    check_run(elastic_run()[0], particles=100, cross_section=AREA)


def test_kinetic_energy_beyond_the_platens_work_is_a_blow_up():
    table, work = elastic_run()
    table.loc[5, "kinetic_energy"] = 3 * work[5]
    with pytest.raises(UnphysicalRun, match=f"step {int(table.step[5])}"):
        check_run(table, particles=100, cross_section=AREA)


def test_non_finite_values_and_lost_particles_are_reported():
    table, _ = elastic_run()
    table.loc[3, "stress"] = np.nan
    with pytest.raises(UnphysicalRun, match="non-finite stress at step 4000"):
        check_run(table, particles=100, cross_section=AREA)
    table, _ = elastic_run()
    table.loc[2:, "particles"] = 98
    with pytest.raises(UnphysicalRun, match="2 particles left the sample before failure"):
        check_run(table, particles=100, cross_section=AREA)
