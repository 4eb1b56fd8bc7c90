"""The ESyS driver's pure-Python parts (no ESyS needed): its unit system, its
reader of failcast's data files, its checkpoint quantities and the table
failcast reads back."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from failcast import config as configuration
from failcast.datafile import read_data_file
from failcast.macro import macro_properties
from failcast.parameters import FORMER_STUDY
from failcast.quantities import CHECKPOINT_COLUMNS
from failcast.simulation import pack_sample, read_checkpoints
from failcast.validation import esys_driver as driver
from failcast.validation.esys_report import SWITCHES, comparison_table, switch_steps
from failcast.validation.esys_runs import ESYS_COLUMNS, EngineRun, EsysSettings, driver_settings
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK


def test_nothing_beside_the_driver_shadows_esys_particles_own_package():
    # ESyS's interpreter puts the driver's folder first on its path, where a module
    # named esys would be imported in place of ESyS-Particle's esys.lsm
    folder = Path(driver.__file__).parent
    assert not (folder / "esys.py").exists() and not (folder / "esys").exists()


def test_units_round_trip_for_every_quantity():
    for quantity in driver.TO_ESYS:
        for value in (1.0, 2.429e3, 5.8e9, 1.46e-8):
            assert driver.to_si(driver.to_esys(value, quantity), quantity) == pytest.approx(
                value, rel=1e-15
            )


def test_derived_units_follow_from_millimetre_newton_millisecond():
    f = driver.TO_ESYS
    length, time, force = f["length"], f["time"], f["force"]
    mass = force * time**2 / length  # F = m a
    assert f["mass"] == pytest.approx(mass)
    assert f["stress"] == pytest.approx(force / length**2)
    assert f["density"] == pytest.approx(mass / length**3)
    assert f["velocity"] == pytest.approx(length / time)
    assert f["energy"] == pytest.approx(force * length)
    assert f["rate"] == pytest.approx(1 / time)


def test_units_give_the_papers_numbers():
    # the paper states rock 1's E_b in MPa and its time step in ms (pipeline design notes)
    assert driver.to_esys(5.8e9, "stress") == pytest.approx(5800.0)
    assert driver.to_esys(1.17068e-8, "time") == pytest.approx(1.17068e-5)
    assert driver.to_esys(2429.0, "density") == pytest.approx(2.429e-3)  # g/mm^3
    # 0.1 m/s per platen is 0.1 mm/ms: the paper's "0.2 mm/s" stroke, in ms
    assert driver.to_esys(0.1, "velocity") == pytest.approx(0.1)


@pytest.fixture(scope="module")
def small_data_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sample") / "sample.data"
    pack_sample(SMALL_CYLINDER, path)
    return path


def test_driver_reads_the_data_file_failcast_wrote(small_data_file):
    particles, bonds, box = driver.read_sample(small_data_file)
    expected = read_data_file(small_data_file)
    got = np.array(particles)
    np.testing.assert_array_equal(got[:, :3], expected.positions)
    np.testing.assert_array_equal(got[:, 3], expected.radii)
    assert np.all(got[:, 4] == expected.density)
    np.testing.assert_array_equal(np.array(bonds), expected.bonds)
    assert box == expected.box


@pytest.mark.parametrize(
    "edit, problem",
    [
        (lambda text: text.replace("\n2 1 ", "\n7 1 ", 1), "atom IDs"),
        (lambda text: text.replace(" bonds\n", "0 bonds\n", 1), "bonds"),
        (
            lambda text: text.rsplit("\n", 2)[0] + "\n999 1 1 100000\n",
            "bond between atoms 1 and 100000",
        ),
    ],
)
def test_driver_names_what_is_wrong_with_a_data_file(small_data_file, tmp_path, edit, problem):
    broken = tmp_path / "broken.data"
    broken.write_text(edit(small_data_file.read_text()))
    with pytest.raises(driver.DriverError, match=problem):
        driver.read_sample(broken)


def test_ramp_matches_the_decks_speed_variable():
    # the deck: speed * ((step < ramp) * step / ramp + (step >= ramp))
    ramp = 2000
    for step in (1, 999, 1999, 2000, 2001, 10**6):
        expected = step / ramp if step < ramp else 1.0
        assert driver.speed_factor(step, ramp) == expected


def test_checkpoint_row_of_a_known_state():
    """A uniformly expanded, uniformly moving state: every quantity is known."""
    height, radius = 0.02, 0.005  # m
    settings = {"height": height, "radius": radius, "time_step": 1e-8}
    expansion = 1e-3
    initial, state = {}, []
    for pid, (x, y, z) in enumerate(
        [(1.0, 0.0, 10.0), (0.0, -2.0, 8.0), (1.5, 1.5, 12.0), (2.0, 0.0, 1.0)]
    ):  # mm; the last lies outside the middle half
        initial[pid] = (x, y, z)
        spin = (0.0, 0.0, 2.0) if pid == 0 else (0.0, 0.0, 0.0)  # rad/ms
        # the middle half shortened by 2e-3 about mid-height, and shifted by 0.01 mm
        squeezed = 10.0 + (z - 10.0) * (1 - 2e-3) + 0.01
        moved = (x * (1 + expansion), y * (1 + expansion), squeezed) if pid < 3 else (5 * x, y, z)
        state.append((pid, moved, (0.0, 0.0, 3.0), spin, 2.0, 0.5))  # mm/ms, g, mm
    # platens 0.01 mm closer, the walls pushing the particles with 50 N each
    walls = (20.0 - 0.005, 0.005, -50.0, 50.0)
    row = dict(
        zip(
            CHECKPOINT_COLUMNS,
            driver.checkpoint_row(4000, settings, walls, state, initial, 90, 100),
        )
    )
    assert row["step"] == 4000 and row["time"] == pytest.approx(4e-5)
    assert row["displacement"] == pytest.approx(1e-5) and row["strain"] == pytest.approx(5e-4)
    assert row["stress"] == pytest.approx(50.0 / (math.pi * radius**2))
    assert row["lateral_strain"] == pytest.approx(expansion)
    assert row["mid_strain"] == pytest.approx(2e-3)
    assert row["vz_mean"] == pytest.approx(3.0) and row["vz_std"] == pytest.approx(0.0, abs=1e-12)
    assert row["vx_mean"] == 0.0
    assert row["bonds"] == pytest.approx(0.1) and row["broken_bonds"] == 10
    assert row["particles"] == 4
    # 4 x (1/2 2 g (3 m/s)^2) + 1/2 (2/5 2 g (0.5 mm)^2) (2000 rad/s)^2, in J
    assert row["kinetic_energy"] == pytest.approx(
        4 * 0.5 * 2e-3 * 9 + 0.5 * 0.4 * 2e-3 * 0.5e-3**2 * 2000**2
    )


def test_failcast_reads_the_drivers_table(tmp_path):
    # the deck's columns up to the kinetic energy, without its window statistics
    assert driver.CHECKPOINT_COLUMNS == ESYS_COLUMNS
    assert ESYS_COLUMNS == CHECKPOINT_COLUMNS[: CHECKPOINT_COLUMNS.index("kinetic_energy") + 1]
    rows = [
        [1000 * (i + 1), 1e-5 * (i + 1), *np.linspace(0.1, 1.0, 12) * (i + 1), i, 1410, 1e-6]
        for i in range(3)
    ]
    path = tmp_path / "checkpoints.txt"
    path.write_text(
        " ".join(driver.CHECKPOINT_COLUMNS)
        + "\n"
        + "".join(driver.format_row(row) + "\n" for row in rows)
    )
    table = read_checkpoints(path, ESYS_COLUMNS)
    np.testing.assert_array_equal(table.to_numpy(dtype=float), np.array(rows, dtype=float))


def _run(label: str, youngs: float) -> EngineRun:
    """A run whose stress rises linearly with modulus ``youngs`` to 60 MPa, then drops."""
    strain = np.arange(1, 21) * 1e-4
    stress = np.where(strain <= 15e-4, youngs * strain, youngs * 15e-4 * 0.5)
    frame = pd.DataFrame(
        {
            "step": np.arange(1, 21) * 1000,
            "time": strain,
            "strain": strain,
            "stress": stress,
            "lateral_strain": 0.2 * strain,
            "mid_strain": 0.8 * strain,
            "bonds": np.where(strain <= 15e-4, 0.01, 0.2),
            "broken_bonds": np.where(strain <= 15e-4, 3, 60),
        }
    )
    return EngineRun(label, frame, macro_properties(frame), 1e-8, 10.0, 12.0, 2, "passed")


def test_comparison_table_states_units_and_differences():
    table = comparison_table(_run("A", 20e9), _run("B", 22e9)).set_index("quantity")
    platens = "E (platens' strain)"
    assert table.loc[platens, "unit"] == "GPa"
    assert table.loc[platens, "A"] == pytest.approx(20.0)
    assert table.loc[platens, "B"] == pytest.approx(22.0)
    assert table.loc[platens, "ESyS - LIGGGHTS"] == pytest.approx(2.0)
    assert table.loc[platens, "relative difference (%)"] == pytest.approx(10.0)
    # the middle half strains 0.8 times the platens' strain: E is 1/0.8 as large
    assert table.loc["E (mid-sample strain)", "A"] == pytest.approx(25.0)
    assert table.loc["Poisson's ratio", "A"] == pytest.approx(0.2)
    assert table.loc["critical strain", "unit"] == "%"
    assert table.loc["critical strain", "A"] == pytest.approx(0.15)
    assert table.loc["broken-bond fraction at the peak", "A"] == pytest.approx(1.0)  # %
    assert table.loc["core-seconds", "B"] == pytest.approx(12.0)


def test_validation_settings_are_checked():
    config = configuration.load()
    assert config["validation"]["rock"] == "rock1" and config["validation"]["paper_micro"] is True
    config["validation"]["ranks"] = 0
    with pytest.raises(configuration.ConfigError, match="ranks"):
        configuration.validate(config)


def test_an_unknown_validation_rock_is_named():
    config = configuration.read(configuration.DEFAULT_CONFIG)
    config["validation"] = {"rock": "rock9"}
    with pytest.raises(configuration.ConfigError, match="validation.rock: 'rock9'"):
        configuration.validate(config)


def test_the_driver_gets_the_studys_loading_and_a_wall_as_stiff_as_its_platens(tmp_path):
    """The study's own settings are ESyS-Particle's: the driver takes them as they are."""
    loading = dataclasses.replace(SMALL_LOADING, viscosity=500.0)
    settings = driver_settings(
        tmp_path,
        tmp_path / "sample.data",
        SMALL_CYLINDER,
        SMALL_ROCK,
        loading,
        1e-8,
        EsysSettings(),
    )
    assert settings["platen_speed"] == SMALL_LOADING.platen_speed
    assert settings["checkpoint_every"] == SMALL_LOADING.checkpoint_every
    assert settings["linear_viscosity"] == settings["rotational_viscosity"] == 500.0
    # an ESyS wall's spring is pi r K: an r_max particle meets platen_stiffness times an
    # r_max bond's normal spring, pi/2 E_b r_max
    r_max = SMALL_CYLINDER.r_max
    assert math.pi * r_max * settings["wall_modulus"] == pytest.approx(
        SMALL_LOADING.platen_stiffness * math.pi / 2 * SMALL_ROCK.E_b * r_max
    )


FORMER_LOADING = dataclasses.replace(
    SMALL_LOADING, **{key: value for key, value in FORMER_STUDY.items() if key != "bond_damping"}
)


@pytest.mark.parametrize(
    "micro, loading, problem",
    [
        (
            dataclasses.replace(SMALL_ROCK, radius_multiplier=1.5),
            SMALL_LOADING,
            "radius_multiplier",
        ),
        (dataclasses.replace(SMALL_ROCK, stiffness_ratio=4.0), SMALL_LOADING, "stiffness_ratio"),
        (dataclasses.replace(SMALL_ROCK, damping=0.05), SMALL_LOADING, "bond damping"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, contact_model="hertz"), "contact_model"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, bending_factor=1.0), "bending_factor"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, restitution=0.5), "restitution"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, lever_arm="proportional"), "lever_arm"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, breaking_step="unloaded"), "breaking_step"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, platen_spring="uniform"), "platen_spring"),
        (SMALL_ROCK, dataclasses.replace(SMALL_LOADING, platen_friction=0.6), "platen_friction"),
        (SMALL_ROCK, FORMER_LOADING, "restitution|lever_arm|breaking_step|platen"),
    ],
)
def test_a_setting_esys_cannot_express_is_refused(tmp_path, micro, loading, problem):
    with pytest.raises(ValueError, match=problem):
        driver_settings(
            tmp_path, tmp_path / "sample.data", SMALL_CYLINDER, micro, loading, 1e-8, EsysSettings()
        )


def test_esys_settings_need_a_worker():
    # ESyS's master rank only steers its workers: one rank alone cannot run
    with pytest.raises(ValueError, match="worker"):
        EsysSettings(workers=0)


def test_the_switch_steps_walk_from_the_former_study_to_the_studys_settings_one_at_a_time():
    steps = switch_steps(SMALL_ROCK, SMALL_LOADING)
    assert len(steps) == len(SWITCHES) + 1
    _, first_micro, first_loading = steps[0]
    assert first_micro.damping == FORMER_STUDY["bond_damping"]
    assert all(
        getattr(first_loading, key) == value
        for key, value in FORMER_STUDY.items()
        if key != "bond_damping"
    )
    assert steps[-1][1:] == (SMALL_ROCK, SMALL_LOADING)
    for (_, micro_before, before), (_, micro_after, after), (_, keys) in zip(
        steps, steps[1:], SWITCHES
    ):
        changed = {
            key for key in dataclasses.asdict(before) if getattr(before, key) != getattr(after, key)
        }
        if micro_before.damping != micro_after.damping:
            changed.add("bond_damping")
        assert changed == set(keys)
