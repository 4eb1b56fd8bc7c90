"""The engine benchmark's bookkeeping on a log whose answer is known."""

from __future__ import annotations

import pytest

from failcast.loop_timers import cost_per_particle_step, loop_segments

LOG = """\
Loop time of 4.27e-07 on 1 procs for 0 steps with 1000 atoms
Loop time of 2.0 on 1 procs for 1000 steps with 1000 atoms
Loop time of 3.0 on 2 procs for 1000 steps with 1000 atoms
"""


def test_segments_skip_empty_runs_and_count_steps(tmp_path):
    log = tmp_path / "log"
    log.write_text(LOG)
    segments = loop_segments(log)
    assert [s["end_step"] for s in segments] == [1000, 2000]
    assert [s["ranks"] for s in segments] == [1, 2]


def test_cost_counts_every_rank_as_a_core(tmp_path):
    log = tmp_path / "log"
    log.write_text(LOG)
    # (2 s x 1 + 3 s x 2 cores) over 2 x 1000 x 1000 particle-steps = 4 us
    assert cost_per_particle_step(loop_segments(log)) == pytest.approx(4.0)
