"""Progress lines of a running compression, from a checkpoint file as the engine writes it,
and their time left, tested against runs whose end is known."""

from __future__ import annotations

import dataclasses
import io
import re

import numpy as np
import pytest

from failcast.engine import runner
from failcast.progress import Checkpoint, CheckpointProgress, steps_left, time_left
from failcast.simulation import run_compression
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

TITLE = "step time strain stress broken_bonds\n"
LINE = re.compile(r"step (\d+) at ([\d.]+) s, .*, (about|at most) ([\d.]+) s left")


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
    assert lines[0].startswith("rock1_train01: step 1000 at ")
    assert "strain 0.100 %, stress 2.00 MPa" in lines[0]
    assert "stress 4.00 MPa (peak so far 4.00), 3 bonds broken" in lines[1]


def test_the_time_left_rests_on_the_fall_then_the_failure_strain_then_the_step_cap():
    loading = dataclasses.replace(SMALL_LOADING, max_steps=10000, stop_fraction=0.6)
    now, previous = Checkpoint(2000, 0.002, 5e6), Checkpoint(1000, 0.001, 4e6)
    # no expected failure strain: the cap leaves 8000 steps, a bound
    assert steps_left(now, previous, now, loading) == (8000, "step cap")
    # failure expected at 0.5 % strain, 0.3 % to go at 1e-6 per step
    steps, basis = steps_left(now, previous, now, loading, failure_strain=0.005)
    assert (steps, basis) == (pytest.approx(3000), "failure strain")
    # 2000 steps past a 100 MPa peak, at 80 MPa (rising again in the last interval):
    # falling 10 MPa per 1000 steps since the peak, 2000 steps to 60 MPa
    peak = Checkpoint(3000, 0.003, 100e6)
    now, previous = Checkpoint(5000, 0.004, 80e6), Checkpoint(4000, 0.0035, 79e6)
    assert steps_left(now, previous, peak, loading, failure_strain=0.005) == (2000, "falling")
    assert time_left(2000, "falling", 100.0) == "about 20 s left"
    assert time_left(8000, "step cap", 100.0) == "at most 80 s left (step cap)"
    assert time_left(450, "failure strain", 100.0) == "about 4.5 s left"


def estimate_at_a_quarter(log: str) -> tuple[float, float]:
    """From a finished run's progress lines: the time left that the line read at a
    quarter of the run estimated, and the time the run actually had left then (s).

    Lines read together carry one time; the last of them is the one of that moment."""
    lines = [LINE.search(line) for line in log.splitlines()]
    read = [(float(m[2]), m[3], float(m[4])) for m in lines if m]
    end = read[-1][0]  # the last read follows the engine's exit
    at, basis, estimate = [r for r in read if r[0] == min(t for t, *_ in read if t >= end / 4)][-1]
    assert basis == "about", "the estimate at a quarter rests on a bound"
    return estimate, end - at


def test_the_time_left_at_a_quarter_of_a_replayed_run_is_within_a_factor_1_5(tmp_path):
    # a run that peaks at 0.45 % strain and stops soon after, while the rock's
    # calibration expected failure at 0.5 %
    steps = np.arange(1, 61) * 1000
    strain = steps * 8e-8
    stress = np.where(strain <= 0.0045, strain * 2e10, 0.0045 * 2e10 - (strain - 0.0045) * 2e12)
    rows = [f"{s} {s * 1e-8} {e} {p} 0" for s, e, p in zip(steps, strain, stress) if p > 0]
    path, stream, clock = tmp_path / "checkpoints.txt", io.StringIO(), [0.0]
    watch = CheckpointProgress(
        path, SMALL_LOADING, stream=stream, failure_strain=0.005, clock=lambda: clock[0]
    )
    path.write_text(TITLE)
    for row in rows:  # 1000 steps a second
        clock[0] += 1.0
        with path.open("a") as handle:
            handle.write(row + "\n")
        watch()
    estimate, actual = estimate_at_a_quarter(stream.getvalue())
    assert actual == pytest.approx(0.75 * len(rows), abs=1.0)
    assert 1 / 1.5 <= estimate / actual <= 1.5, (estimate, actual)


def test_the_time_left_at_a_quarter_of_a_real_run_is_within_a_factor_1_5(
    tmp_path, liggghts, monkeypatch
):
    """The expected failure strain comes from another run of the rock, as a study's
    runs take their calibration's: here one at the usual speed, while the run
    watched is slightly stronger and loaded 16 times slower, so that it lasts
    long enough (~7 s) for the time left to be measured."""
    monkeypatch.setattr(runner, "WATCH_INTERVAL", 0.25)  # read often: many estimates
    calibration = run_compression(
        tmp_path / "calibration", SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING
    )
    stream = io.StringIO()
    run_compression(
        tmp_path / "run",
        SMALL_CYLINDER,
        dataclasses.replace(SMALL_ROCK, c_b=1.01 * SMALL_ROCK.c_b),
        dataclasses.replace(
            SMALL_LOADING, platen_speed=SMALL_LOADING.platen_speed / 16, checkpoint_every=1000
        ),
        progress=stream,
        failure_strain=calibration.summary["critical_strain"],
    )
    estimate, actual = estimate_at_a_quarter(stream.getvalue())
    print(f"at a quarter of the run: about {estimate} s left estimated, {actual:.2f} s actual")
    assert 1 / 1.5 <= estimate / actual <= 1.5, (estimate, actual)
