"""Progress lines of a running compression, from a checkpoint file as the engine writes it."""

from __future__ import annotations

import dataclasses
import io

from failcast.progress import CheckpointProgress, time_left
from small_rock import SMALL_LOADING

TITLE = "step time strain stress broken_bonds\n"


def test_only_complete_lines_are_reported_each_once(tmp_path):
    checkpoints, stream = tmp_path / "checkpoints.txt", io.StringIO()
    watch = CheckpointProgress(checkpoints, SMALL_LOADING, "rock1_train01", stream)
    watch()  # the engine has not written the file yet
    checkpoints.write_text(TITLE + "1000 1e-6 0.001 2.0e6 0\n2000 2e-6 0.002 4.")
    watch()
    with checkpoints.open("a") as handle:
        handle.write("0e6 3\n")
    watch()
    watch()
    lines = stream.getvalue().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("rock1_train01: step 1000, strain 0.100 %, stress 2.00 MPa")
    assert "stress 4.00 MPa (peak so far 4.00), 3 bonds broken" in lines[1]


def test_time_left_is_bounded_by_the_step_cap_until_the_stress_falls():
    loading = dataclasses.replace(SMALL_LOADING, max_steps=10000, stop_fraction=0.6)
    # rising at 100 steps/s, 2000 steps done: the cap leaves 8000 steps
    assert time_left(2000, 5e6, (1000, 4e6), 5e6, 100.0, loading) == \
        "at most 80 s left (step cap)"
    # past a 100 MPa peak, falling 10 MPa per 1000 steps, at 80 MPa: 2000 steps to 60 MPa
    assert time_left(5000, 80e6, (4000, 90e6), 100e6, 100.0, loading) == "about 20 s left"
