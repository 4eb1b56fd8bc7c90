"""The engine benchmark's bookkeeping, on a log, on costs whose answer is known, and on a deck one engine runs twice."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from failcast.bench import contention, grid, starts
from failcast.bench import engine as engine_bench
from failcast.engine.loop_timers import cost_per_particle_step, loop_segments
from failcast.learning import LearningSettings
from failcast.quantities import TARGETS
from failcast.simulation import run_compression
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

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


def _costs_by_engine(seen):
    """Stands in for a run of the dense cylinder: a cost per particle-step and
    checkpoints that only say which engine ran, and the cores the run's thread
    was allowed."""

    def run(folder, loading, binary, sample_file):
        seen.append((binary, sorted(os.sched_getaffinity(0))))
        folder.mkdir(parents=True)
        (folder / "checkpoints.txt").write_text(f"step stress\n1000 {binary}\n")
        cost = 0.3 if binary is not None else 0.1
        return {
            "us_per_particle_step_before_peak": cost,
            "us_per_particle_step_after_peak": 2 * cost,
        }

    return run


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_side_by_side_pins_each_run_to_its_own_core_and_swaps_them(tmp_path, monkeypatch):
    seen = []
    monkeypatch.setattr(engine_bench, "loop_costs", _costs_by_engine(seen))
    report = engine_bench.side_by_side(
        tmp_path, Path("/old/liggghts"), rounds=3, sample_file=tmp_path / "sample.data"
    )
    cores = sorted(os.sched_getaffinity(0))[:2]
    assert [(r["baseline_core"], r["this_core"]) for r in report["rounds"]] == [
        (cores[0], cores[1]),
        (cores[1], cores[0]),
        (cores[0], cores[1]),
    ]
    for row in report["rounds"]:
        assert (Path("/old/liggghts"), [row["baseline_core"]]) in seen
        assert (None, [row["this_core"]]) in seen
        assert row["speedup_before_peak"] == pytest.approx(3.0)
        assert row["same_checkpoints"] is False
    assert report["speedup_after_peak_median"] == pytest.approx(3.0)
    # the pinning stays with the runs' threads
    assert sorted(os.sched_getaffinity(0))[:2] == cores


def test_side_by_side_refuses_a_single_core(tmp_path, monkeypatch):
    monkeypatch.setattr(engine_bench.os, "sched_getaffinity", lambda pid: {0})
    with pytest.raises(ValueError, match="need 2 cores"):
        engine_bench.side_by_side(
            tmp_path, Path("/old/liggghts"), rounds=1, sample_file=tmp_path / "sample.data"
        )


def test_a_deck_run_side_by_side_by_one_engine_twice_prints_the_same_checkpoints(
    tmp_path, liggghts
):
    deck = tmp_path / "deck"
    run_compression(deck, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, timeout=600)
    report = engine_bench.side_by_side(tmp_path / "beside", liggghts, rounds=1, deck=deck)
    (row,) = report["rounds"]
    assert row["same_checkpoints"] is True
    assert row["baseline_us_per_particle_step_whole_run"] > 0
    assert row["this_us_per_particle_step_whole_run"] > 0
    # the copies hold the deck, not what its run wrote, and rerun it to the same result
    copy = tmp_path / "beside" / "round0_this"
    assert not (copy / "macro.json").exists()
    assert (copy / "checkpoints.txt").read_bytes() == (deck / "checkpoints.txt").read_bytes()


def test_a_deck_benchmark_without_a_baseline_is_refused(tmp_path):
    with pytest.raises(ValueError, match="--side-by-side ROUNDS and a --baseline"):
        engine_bench.engine_benchmark(tmp_path, [], side_by_side_rounds=2, deck=tmp_path)


def _co_runner_pids() -> list[int]:
    """The processes now running one of the contention benchmark's co-runners."""
    codes = {code.encode() for code in contention.CO_RUNNERS.values() if code}
    pids = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if any(code in cmdline.read_bytes() for code in codes):
                pids.append(int(cmdline.parent.name))
        except OSError:  # the process ended while it was read
            pass
    return pids


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_contention_runs_the_deck_on_one_core_beside_each_co_runner_on_the_other(
    tmp_path, monkeypatch
):
    deck = tmp_path / "deck"
    deck.mkdir()
    (deck / "checkpoints.txt").write_text("step stress\n1000 1.0\n")
    seen = []

    def run(deck_folder, folder, binary):
        seen.append(
            (
                sorted(os.sched_getaffinity(0)),
                [sorted(os.sched_getaffinity(pid)) for pid in _co_runner_pids()],
            )
        )
        folder.mkdir(parents=True)
        (folder / "checkpoints.txt").write_text(
            "step stress\n1000 1.0\n" if len(seen) % 3 else "other\n"
        )
        return {"us_per_particle_step_whole_run": float(len(seen))}

    monkeypatch.setattr(contention, "deck_costs", run)
    own_cores = os.sched_getaffinity(0)
    report = contention.contention_benchmark(tmp_path / "runs", deck, rounds=2)
    cores = sorted(os.sched_getaffinity(0))[:2]
    # per round: alone, then beside one co-runner at a time, pinned to the other core
    assert seen == [([cores[0]], []), ([cores[0]], [[cores[1]]]), ([cores[0]], [[cores[1]]])] * 2
    assert [r["co_runner"] for r in report["runs"]] == list(contention.CO_RUNNERS) * 2
    assert report["median_us_per_particle_step"] == {
        "none": 2.5,
        "arithmetic": 3.5,
        "memory stream": 4.5,
    }
    assert report["median_against_none"]["memory stream"] == pytest.approx(1.8)
    # the third run of each round printed other checkpoints than the deck's
    assert [r["same_checkpoints"] for r in report["runs"]] == [True, True, False] * 2
    assert report["all_same_checkpoints"] is False
    assert _co_runner_pids() == []
    # this process is given back every core it had
    assert os.sched_getaffinity(0) == own_cores


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_a_deck_run_beside_a_memory_stream_prints_the_deck_s_own_checkpoints(tmp_path, liggghts):
    deck = tmp_path / "deck"
    run_compression(deck, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, timeout=600)
    report = contention.contention_benchmark(tmp_path / "runs", deck, rounds=1)
    assert report["all_same_checkpoints"] is True
    assert all(cost > 0 for cost in report["median_us_per_particle_step"].values())
    assert _co_runner_pids() == []


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_a_killed_contention_benchmark_leaves_no_co_runner_behind(tmp_path):
    # the benchmark in a process of its own, its deck a wait, killed outright
    # (no cleanup of its own runs) while a co-runner runs beside it
    script = (
        "import sys, time\n"
        "from pathlib import Path\n"
        "from failcast.bench import contention\n"
        "contention.deck_costs = lambda deck, folder, binary: time.sleep(600)\n"
        "contention.CO_RUNNERS = {'arithmetic': contention.CO_RUNNERS['arithmetic']}\n"
        "contention.contention_benchmark(Path(sys.argv[1]), Path(sys.argv[1]), rounds=1)\n"
    )
    benchmark = subprocess.Popen([sys.executable, "-c", script, str(tmp_path)])
    try:
        deadline = time.monotonic() + 60
        while not _co_runner_pids() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _co_runner_pids(), "no co-runner started"
    finally:
        benchmark.kill()
        benchmark.wait()
    deadline = time.monotonic() + 10
    while _co_runner_pids() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _co_runner_pids() == []


def test_the_starts_benchmark_counts_every_start_of_both_kinds(tmp_path, liggghts):
    report = starts.starts_benchmark(tmp_path, starts=8, at_once=2, binary=liggghts)
    assert report["failed"]["own"] == 0, report["first_failure"]
    assert set(report["failed"]) == {"shared", "own"}
    own_row = next(line for line in report["markdown"].splitlines() if line.startswith("| own "))
    assert own_row.split("|")[2].strip() == "0 of 8"


def test_the_grid_benchmark_finds_the_config_grid_s_point_only_in_a_grid_that_holds_it(
    tmp_path,
):
    """The stress follows one feature, so unlimited depth beats depth 2 under both
    protocols' folds.  A candidate that keeps depth None selects the config grid's
    point with the same mean R², to the bit; one that only has depth 2 cannot."""
    from test_learning import synthetic_runs

    dataset = tmp_path / "training.parquet"
    synthetic_runs(n_runs=8, n_checkpoints=20, seed=3).to_parquet(dataset)
    settings = LearningSettings(
        folds=3,
        repeats=2,
        grid={"n_estimators": [5, 10], "max_depth": [None, 2], "min_samples_leaf": [1]},
        n_jobs=2,
    )
    for candidate, same in (
        ({"n_estimators": [5, 10], "max_depth": [None]}, True),
        ({"n_estimators": [5, 10], "max_depth": [2]}, False),
    ):
        report = grid.grid_benchmark(tmp_path / str(same), dataset, settings, candidate, ("paper",))
        stress = [row for row in report["searches"] if row["target"] == "axial_stress"]
        assert [row["search folds"] for row in stress] == ["kfold_shuffled", "group_kfold"]
        for row in stress:
            assert "max_depth None" in row["config grid's point"]
            assert row["same point"] is same
            assert (row["config grid CV R²"] == row["candidate CV R²"]) is same
        assert len(report["protocols"]) == len(TARGETS)
        assert (tmp_path / str(same) / "searches.md").read_text().startswith("| features")


@pytest.mark.parametrize(
    "candidate, named",
    [
        ('{"max_depth": 10}', "learning.grid.max_depth: 10 is not of type 'array'"),
        ('{"n_estimators": [0]}', "learning.grid.n_estimators[0]: 0 is less than the minimum"),
        ('{"depth": [1]}', "learning.grid.depth: unknown key; did you mean 'max_depth'?"),
        ("x", "--candidate is not JSON"),
    ],
)
def test_a_malformed_candidate_grid_is_refused_in_one_line_before_any_search(
    tmp_path, capsys, candidate, named
):
    from failcast.bench import main

    dataset = tmp_path / "training.parquet"
    dataset.write_bytes(b"never read")
    folder = tmp_path / "report"
    assert (
        main(["grid", "--candidate", candidate, "--dataset", str(dataset), "--folder", str(folder)])
        == 1
    )
    error = capsys.readouterr().err
    assert error.startswith("failcast-bench: ") and named in error and error.count("\n") == 1
    assert not folder.exists()
