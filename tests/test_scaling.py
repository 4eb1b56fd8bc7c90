"""The scaling benchmark's measurements: a process's peak memory, and a tiny real sweep."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from failcast import config as configuration
from failcast.bench.scaling import PeakMemory, scaling_benchmark

ALLOCATED = 200 * 2**20


def test_the_peak_memory_of_a_process_is_what_it_allocated(tmp_path):
    python = Path(sys.executable).resolve()
    holds_memory = f"import time; block = bytearray({ALLOCATED}); block[::4096] = b'x' * len(block[::4096]); time.sleep(1.0)"
    with PeakMemory(python, tmp_path, interval=0.05) as memory:
        subprocess.run([str(python), "-c", holds_memory], cwd=tmp_path, check=True)
    assert len(memory.peaks) == 1  # this test's own interpreter runs elsewhere
    assert ALLOCATED < memory.total < ALLOCATED + 100 * 2**20


@pytest.mark.engine
@pytest.mark.mpi
def test_a_sweep_grows_with_the_cube_of_the_scale_on_one_and_two_ranks(tmp_path, liggghts):
    config = configuration.load(configuration.DEFAULT_CONFIG)
    report = scaling_benchmark(
        tmp_path, config, "rock1", targets=(400, 1600), steps=2000, packer="failcast"
    )
    rows = report["rows"]
    assert [(row["target"], row["ranks"]) for row in rows] == [
        (400, 1),
        (400, 2),
        (1600, 1),
        (1600, 2),
    ]
    # counts follow the volume of the scaled cylinder, apart from wall effects
    # (rock 1's largest grains are 2 mm across a 3.3 mm radius at 400 particles)
    for row in rows:
        assert abs(row["particles"] / row["target"] - 1.0) < 0.35, row
    assert rows[1]["particles"] == rows[0]["particles"] < rows[2]["particles"]
    for row in rows:
        assert row["timed_steps"] == 1000  # the first checkpoint interval left out
        assert row["us_per_particle_step"] > 0 and row["bytes_per_particle"] > 0
        assert row["core_us_per_particle_step"] == pytest.approx(
            row["ranks"] * row["us_per_particle_step"]
        )
    assert rows[0]["parallel_efficiency"] == 1.0 and rows[1]["parallel_efficiency"] > 0
    assert (tmp_path / "scaling.md").read_text().count("\n|") == 6  # header, rule, four rows


@pytest.mark.engine
def test_a_baseline_engine_runs_beside_this_one_at_every_size(tmp_path, liggghts):
    config = configuration.load(configuration.DEFAULT_CONFIG)
    # a copy of this engine's binary stands for another build: a real engine,
    # told apart by its folder
    other = tmp_path / "other-build" / "liggghts"
    other.parent.mkdir()
    other.write_bytes(Path(liggghts).read_bytes())
    other.chmod(0o755)
    report = scaling_benchmark(
        tmp_path / "sweep",
        config,
        "rock1",
        targets=(400,),
        ranks=(1,),
        steps=2000,
        packer="failcast",
        baselines=[other],
    )
    rows = report["rows"]
    assert [row["engine"] for row in rows] == ["other-build", Path(liggghts).parent.name]
    assert rows[0]["particles"] == rows[1]["particles"] and rows[0]["bonds"] == rows[1]["bonds"]
    assert rows[0]["speedup"] == 1.0
    assert rows[1]["speedup"] == pytest.approx(
        rows[0]["us_per_particle_step"] / rows[1]["us_per_particle_step"]
    )
    assert "engine other-build:" in report["markdown"]
