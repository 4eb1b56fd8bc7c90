"""The engine's catalogue of bond breaks (fix bond/breaks) against answers on paper,
under MPI, and through a compression run (breaks.parquet, events, particle frames)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from failcast import dumps
from failcast.catalogue import BREAK_COLUMNS, column_units, read_engine_breaks
from failcast.events import EventSettings
from failcast.seismicity import write_run_events
from failcast.simulation import run_compression
from lammps_io import read_dump_frames
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK
from test_bond_network import run_on_ranks, sheared_cluster_deck
from test_bond_pair import Bond, PairDeck, first_broken_step, pull_apart

CATALOGUE = "fix breaks all bond/breaks breaks.txt"


def test_a_pulled_pair_records_one_tensile_break_at_its_step_place_and_energy(tmp_path, liggghts):
    deck = PairDeck(Bond(cohesion=2.0e6, tan_phi=1.0), computes=[CATALOGUE])
    bond, per_step = deck.bond, pull_apart(deck)  # the criterion is crossed inside step 151
    _, thermo = deck.run(tmp_path)
    assert first_broken_step(thermo) == 151
    (row,) = read_engine_breaks(tmp_path / "breaks.txt").itertuples()
    stretch = 151 * per_step
    assert (row.step, row.tag_a, row.tag_b, row.mode) == (151, 1, 2, "tension")
    assert row.time == pytest.approx(151 * deck.dt, rel=1e-12)
    assert (row.x, row.y, row.z) == pytest.approx((0.5 * (bond.L0 + stretch), 0.0, 0.0), rel=1e-12)
    assert row.energy == pytest.approx(0.5 * bond.k_n * stretch**2, rel=1e-6)
    assert (row.radius_a, row.radius_b) == (bond.r1, bond.r2)
    # F_n/F_nc just past 1, nothing else loaded
    assert row.tension == pytest.approx(151 / 150.5, rel=1e-6)
    assert row.shear == row.bending == row.twisting == 0.0


def test_a_twisted_pair_records_a_twisting_break(tmp_path, liggghts):
    bond = Bond(cohesion=2.0e6, tan_phi=0.7)
    deck = PairDeck(bond, computes=[CATALOGUE])
    critical_angle = bond.cohesion * bond.J / bond.R / bond.k_t
    per_step = critical_angle / 120.5
    deck.loading = [f"set atom 2 omegax {per_step / deck.dt!r}", "run 200"]
    deck.run(tmp_path)
    (row,) = read_engine_breaks(tmp_path / "breaks.txt").itertuples()
    assert (row.step, row.mode) == (121, "twisting")
    moment = bond.k_t * 121 * per_step
    assert row.energy == pytest.approx(0.5 * moment**2 / bond.k_t, rel=1e-6)
    assert row.twisting == pytest.approx(121 / 120.5, rel=1e-6)
    assert max(row.tension, row.shear, row.bending) < 1e-12  # round-off of the spin's frame


def test_without_the_fix_the_engine_writes_no_catalogue(tmp_path, liggghts):
    bond = Bond(cohesion=2.0e6, tan_phi=0.7)
    deck = PairDeck(bond)
    deck.loading = ["set atom 2 omegax 1.0e3", "run 20"]
    deck.run(tmp_path)
    assert not (tmp_path / "breaks.txt").exists()


PER_ATOM = """\
compute per_atom all bond/broken/atom
dump counts all custom 600 counts.dump id c_per_atom
dump_modify counts sort id
"""


def test_a_cluster_breaking_on_one_two_and_three_ranks_records_each_break_once(tmp_path, liggghts):
    """The sheared cluster with weak bonds (two thirds of them break, many across
    the sub-domains' boundaries): on every rank count each break is written once,
    as many as compute bond/broken counts, and the same breaks at the same steps.
    Each atom's count of broken bonds (compute bond/broken/atom) adds up to twice
    the broken bonds."""
    _, bonds, deck = sheared_cluster_deck(tmp_path, 3e6)
    deck = deck.replace("run 0\n", f"run 0\n{CATALOGUE}\n{PER_ATOM}", 1)
    catalogues = {}
    for ranks in (1, 2, 3):
        _, thermo = run_on_ranks(tmp_path, deck, ranks)
        breaks = read_engine_breaks(tmp_path / f"ranks{ranks}" / "breaks.txt")
        broken = int(thermo["bb[1]"].iloc[-1])
        assert broken > 0.5 * len(bonds)
        assert len(breaks) == broken
        assert not breaks.duplicated(["tag_a", "tag_b"]).any()
        assert (breaks["tag_a"] < breaks["tag_b"]).all()
        counts = read_dump_frames(tmp_path / f"ranks{ranks}" / "counts.dump")
        assert counts[max(counts)]["c_per_atom"].sum() == 2 * broken
        catalogues[ranks] = breaks
    serial = catalogues[1]
    assert set(serial["mode"]) >= {"tension", "shear"}
    for ranks in (2, 3):
        parallel = catalogues[ranks]
        key = ["step", "tag_a", "tag_b", "mode"]
        pd.testing.assert_frame_equal(parallel[key], serial[key])
        np.testing.assert_allclose(parallel["energy"], serial["energy"], rtol=1e-6)


@pytest.fixture(scope="module")
def compressed(tmp_path_factory, liggghts):
    loading = dataclasses.replace(SMALL_LOADING, dump_every=1000)
    return run_compression(
        tmp_path_factory.mktemp("compressed"), SMALL_CYLINDER, SMALL_ROCK, loading, timeout=600
    )


def test_a_run_writes_a_catalogue_of_as_many_breaks_as_it_broke_with_units(compressed):
    folder = compressed.folder
    breaks = pd.read_parquet(folder / "breaks.parquet")
    assert list(breaks.columns) == list(BREAK_COLUMNS)
    assert len(breaks) == compressed.checkpoints["broken_bonds"].iloc[-1] > 0
    assert column_units(folder / "breaks.parquet")["energy"] == "J"
    assert (breaks["energy"] > 0).all() and breaks["step"].is_monotonic_increasing
    # inside the cylinder, and every break's mode is the largest of its terms
    assert (np.hypot(breaks["x"], breaks["y"]) < 1.1 * SMALL_CYLINDER.radius).all()
    terms = breaks[["tension", "shear", "bending", "twisting"]].to_numpy()
    assert (terms.max(axis=1) == terms[np.arange(len(breaks)), _mode_columns(breaks)]).all()


def _mode_columns(breaks):
    return breaks["mode"].map({"tension": 0, "shear": 1, "bending": 2, "twisting": 3}).to_numpy()


def test_a_run_s_events_account_for_every_break_and_each_checkpoint(compressed, tmp_path):
    folder = compressed.folder
    events, intervals = write_run_events(
        folder / "breaks.parquet",
        folder / "checkpoints.parquet",
        folder / "macro.json",
        folder / "sample.data",
        EventSettings(sliding_events=30, min_events=10),
        compressed.summary["youngs_modulus"],
        tmp_path / "events.parquet",
        tmp_path / "event_intervals.parquet",
    )
    assert events["breaks"].sum() == len(pd.read_parquet(folder / "breaks.parquet"))
    assert list(intervals["step"]) == list(compressed.checkpoints["step"])
    assert intervals["breaks"].sum() == events["breaks"].sum()
    assert intervals["known_events"].iloc[-1] == len(events)
    assert column_units(tmp_path / "event_intervals.parquet")["event_rate"] == "1/s"


def test_frames_for_ovito_and_paraview(compressed, tmp_path):
    import meshio

    frames = dumps.frame_paths(compressed.folder / dumps.FOLDER)
    assert 0 in frames and len(frames) >= 3
    step, last = dumps.read_frame(frames[max(frames)])
    assert step == max(frames) and len(last) == compressed.summary["particles"]
    checkpoint = compressed.checkpoints.set_index("step").loc[step]
    assert last["c_broken_bonds"].sum() == 2 * checkpoint["broken_bonds"] > 0
    written = dumps.to_vtu(compressed.folder / dumps.FOLDER)
    grid = meshio.read(written[-2])
    np.testing.assert_allclose(grid.points, last[["x", "y", "z"]].to_numpy())
    np.testing.assert_array_equal(grid.point_data["broken_bonds"], last["c_broken_bonds"])
    assert written[-1].read_text().count("<DataSet") == len(frames)
