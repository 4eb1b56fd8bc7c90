"""The packer choice and the comparison of the project's packer with GenGeo.

The GenGeo tests run only where the system Python imports Debian's
python3-gengeo (CI may install it); they never install it themselves.
"""

import numpy as np
import pandas as pd
import pytest

from failcast import config as configuration
from failcast import packers
from failcast.bench.packing import (
    Cylinder,
    compare_packers,
    packing_benchmark,
    radii_figure,
    radius_histogram,
)
from failcast.bonding import max_overlap
from failcast.datafile import read_data_file
from failcast.parameters import PACKERS, GenGeoSettings, Sample, sample_of
from failcast.simulation import pack_sample, sample_statistics

needs_gengeo = pytest.mark.skipif(
    not packers.gengeo_importable(), reason="/usr/bin/python3 cannot import gengeo"
)

# a small cylinder, and a GenGeo budget that packs it in seconds
SMALL = Cylinder("small", radius=2.5e-3, height=10e-3, r_min=0.3e-3, r_max=0.6e-3)
QUICK_GENGEO = GenGeoSettings(insert_fails=1000)


@pytest.fixture(scope="module")
def comparison():
    return compare_packers([SMALL], seed=3, gap_tolerance=0.05, gengeo=QUICK_GENGEO)


def test_unknown_packer_is_refused_by_name():
    with pytest.raises(packers.PackerError, match="unknown packer 'gengo'"):
        packers.pack("gengo", 1e-3, 4e-3, 0.2e-3, 0.4e-3, seed=1)
    with pytest.raises(ValueError, match="unknown packer 'gengo'"):
        Sample(
            radius=1e-3,
            height=4e-3,
            r_min=0.2e-3,
            r_max=0.4e-3,
            density=2500.0,
            seed=1,
            packer="gengo",
        )


def test_config_names_the_packer_and_rejects_others():
    config = configuration.load()
    sample = sample_of(config["rocks"]["rock1"]["geometry"], config["sample"])
    assert sample.packer in PACKERS
    assert sample.gengeo == GenGeoSettings(**config["sample"]["gengeo"])
    config["sample"]["packer"] = "gengo"
    with pytest.raises(configuration.ConfigError, match="gengo"):
        configuration.validate(config)


def test_gengeo_settings_and_seed_are_checked():
    with pytest.raises(ValueError, match="insert_fails must be positive"):
        GenGeoSettings(insert_fails=0)
    with pytest.raises(packers.PackerError, match=r"seed must lie in \[0, 2\^32\)"):
        packers.pack_with_gengeo(1e-3, 4e-3, 0.2e-3, 0.4e-3, seed=-1)


def test_radius_histogram_counts_every_radius_in_equal_bins():
    radii = np.array([1.0, 1.1, 1.9, 2.0, 2.0])
    counts = radius_histogram(radii, 1.0, 2.0)
    assert counts.sum() == len(radii)
    assert counts[0] == 2 and counts[-1] == 3


@needs_gengeo
def test_gengeo_gives_one_packing_per_seed():
    first, again, other = (
        packers.pack_with_gengeo(1.5e-3, 6e-3, 0.3e-3, 0.6e-3, seed, QUICK_GENGEO)
        for seed in (5, 5, 6)
    )
    np.testing.assert_array_equal(first.positions, again.positions)
    np.testing.assert_array_equal(first.radii, again.radii)
    assert not (
        len(first.radii) == len(other.radii) and np.array_equal(first.positions, other.positions)
    )


@needs_gengeo
def test_both_packings_lie_inside_the_cylinder_without_overlaps(comparison):
    _, packings = comparison
    for packer in packers.PACKERS:
        packed = packings[SMALL.rock, packer]
        x, y, z = packed.positions.T
        assert np.all(np.hypot(x, y) + packed.radii <= SMALL.radius * (1 + 1e-9)), packer
        assert np.all(z - packed.radii >= -1e-9 * SMALL.height), packer
        assert np.all(z + packed.radii <= SMALL.height * (1 + 1e-9)), packer
        assert max_overlap(packed) <= 1e-6, packer
        assert packed.radii.min() >= SMALL.r_min * (1 - 1e-9), packer
        assert packed.radii.max() <= SMALL.r_max * (1 + 1e-9), packer


@needs_gengeo
def test_packers_agree_within_a_stated_factor(comparison):
    table, _ = comparison
    rows = table.set_index("packer")
    counts = rows["particles"]
    # both fill the same cylinder with the same radius range: the counts
    # differ by the packers' size distributions, not by multiples
    assert 1 / 1.5 <= counts["gengeo"] / counts["failcast"] <= 1.5
    for packer in packers.PACKERS:
        assert 0.4 <= rows.loc[packer, "solid fraction"] <= 0.74  # 0.74: densest sphere packing
        assert rows.loc[packer, "coordination number"] >= 4  # every sample is one bonded body
        mean = rows.loc[packer, "mean radius (mm)"]
        assert SMALL.r_min * 1e3 <= mean <= SMALL.r_max * 1e3
        quantiles = rows.loc[packer, [c for c in table.columns if c.startswith("r q")]]
        assert np.all(np.diff(quantiles.to_numpy(dtype=float)) >= 0)
        histogram = [
            int(n)
            for n in rows.loc[
                packer, table.columns[table.columns.str.startswith("particles per radius bin")][0]
            ].split()
        ]
        assert sum(histogram) == counts[packer]


@needs_gengeo
def test_comparison_writes_its_figure(comparison, tmp_path):
    _, packings = comparison
    figure = radii_figure([SMALL], packings, tmp_path / "radii.png")
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@needs_gengeo
def test_gengeo_sample_is_bonded_and_written(tmp_path):
    sample = Sample(
        radius=1.5e-3,
        height=6e-3,
        r_min=0.3e-3,
        r_max=0.6e-3,
        density=2500.0,
        seed=2,
        packer="gengeo",
        gengeo=QUICK_GENGEO,
    )
    pack_sample(sample, tmp_path / "sample.data")
    stats = sample_statistics(tmp_path / "sample.data", sample)
    written = read_data_file(tmp_path / "sample.data")
    expected = packers.pack_with_gengeo(1.5e-3, 6e-3, 0.3e-3, 0.6e-3, 2, QUICK_GENGEO)
    assert stats["particles"] == len(expected.radii) == len(written.radii)
    np.testing.assert_allclose(np.sort(written.radii), np.sort(expected.radii), rtol=1e-9)
    assert stats["bonds"] == len(written.bonds) > stats["particles"]


def test_benchmark_table_is_written_for_the_configs_rocks(tmp_path):
    # the table machinery alone, on the project's packer (GenGeo may be absent)
    config = configuration.load()
    config["rocks"] = {"rock2": config["rocks"]["rock2"]}
    config["rocks"]["rock2"]["geometry"] = {
        **config["rocks"]["rock2"]["geometry"],
        "radius": 1.5e-3,
        "height": 6e-3,
    }
    report = packing_benchmark(tmp_path, config, seed=1, packer_names=("failcast",))
    table = pd.read_csv(tmp_path / "packing.csv")
    assert list(table["rock"]) == ["rock2"] and list(table["packer"]) == ["failcast"]
    assert table.loc[0, "paper particles"] == config["rocks"]["rock2"]["paper"]["particles"]
    assert (tmp_path / "packing.md").read_text().startswith("# Packers side by side")
    assert (tmp_path / "packing_radii.png").exists()
    assert report["rows"][0]["particles"] == table.loc[0, "particles"]
