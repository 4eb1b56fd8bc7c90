"""One writer per run folder, and a rerun that cannot pass off an earlier run's files.

Issue 32's probes: two ``failcast-rock`` runs into one ``--out`` both exited 0
and the second printed the first's UCS; a rerun whose engine was killed quoted
the previous run's log, which reads like a success, and kept its final state.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from failcast.engine import EngineError
from failcast.run_folder import LOCK_NAME, FolderBusy, locked
from failcast.simulation import run_compression
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK, small_rock_config

REPO = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(REPO / "src")}


def holder(folder: Path) -> subprocess.Popen:
    """Another process that holds ``folder`` until it is killed."""
    process = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from failcast.run_folder import locked\n"
            "with locked(sys.argv[1]):\n    print('held', flush=True); time.sleep(600)",
            str(folder),
        ],
        env=ENV,
        stdout=subprocess.PIPE,
        text=True,
    )
    assert process.stdout.readline().strip() == "held"
    return process


def test_a_second_writer_is_refused_naming_the_holder_and_a_dead_ones_lock_is_taken(tmp_path):
    first = holder(tmp_path)
    try:
        with pytest.raises(FolderBusy, match=f"written by pid {first.pid} on "), locked(tmp_path):
            pass
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    assert (tmp_path / LOCK_NAME).read_text().startswith(f"pid {first.pid} ")  # left behind
    with locked(tmp_path):
        assert (tmp_path / LOCK_NAME).read_text().startswith(f"pid {os.getpid()} ")
    assert not (tmp_path / LOCK_NAME).exists()


def test_a_run_into_a_folder_in_use_is_refused_before_it_writes(tmp_path):
    first = holder(tmp_path)
    try:
        with pytest.raises(FolderBusy):
            run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING)
    finally:
        first.kill()
        first.wait()
    assert sorted(p.name for p in tmp_path.iterdir()) == [LOCK_NAME]


def test_a_rerun_killed_before_its_log_reports_its_own_end(tmp_path):
    # what an earlier, finished run left in the folder
    (tmp_path / "in.compression.log").write_text(
        "failcast: stopped at step 6600 (failed), peak stress 1e8 Pa\n"
    )
    (tmp_path / "final.data").write_text("the earlier run's final state\n")
    killed = tmp_path / "killed"  # an engine killed before it writes anything
    killed.write_text("#!/bin/sh\nkill -9 $$\n")
    killed.chmod(0o755)
    with pytest.raises(EngineError) as failure:
        run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, binary=killed)
    assert "killed by SIGKILL" in str(failure.value)
    assert "it printed nothing" in str(failure.value)
    assert "stopped at step 6600" not in str(failure.value)
    assert not (tmp_path / "final.data").exists()
    assert not (tmp_path / "in.compression.log").exists()


def rock_command(config: Path, out: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "failcast.cli",
        "tiny",
        "--config",
        str(config),
        "--out",
        str(out),
        *extra,
    ]


def test_two_failcast_rock_runs_into_one_folder_one_is_refused(tmp_path, liggghts):
    # loaded 25x slower than the study, the first run lasts about 10 s: long enough
    # that the second starts while it runs, on a loaded machine too
    slowed = small_rock_config()
    slowed["loading"]["platen_speed"] = 0.004
    config = tmp_path / "config.yaml"
    config.write_text(yaml.safe_dump(slowed))
    out = tmp_path / "run"
    first = subprocess.Popen(
        rock_command(config, out, "--quiet"), env=ENV, stdout=subprocess.PIPE, text=True
    )
    deadline = time.time() + 60
    lock = out / LOCK_NAME
    while time.time() < deadline and not (lock.is_file() and lock.read_text()):
        time.sleep(0.05)
    second = subprocess.run(
        rock_command(config, out, "--c_b", "30e6"), env=ENV, capture_output=True, text=True
    )
    printed, _ = first.communicate(timeout=600)
    assert first.returncode == 0, printed
    assert second.returncode == 1
    assert second.stderr.strip().splitlines() == [
        f"failcast-rock: {out} is being written by pid {first.pid} on {os.uname().nodename} "
        f"(lock {out / LOCK_NAME}): wait for that run to end, or write into another folder"
    ]
    # the refused run may list the micro-parameters it was given, but no result
    assert "ucs" in printed and "ucs" not in second.stdout.lower()
