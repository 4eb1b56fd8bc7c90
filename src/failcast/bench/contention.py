"""How much of the engine's cost is set by what else runs on the host.

``failcast-bench contention --deck FOLDER`` runs copies of a run folder's
deck on one core while the other core does nothing, arithmetic alone, or
reads streamed through memory, in interleaved rounds.
"""

from __future__ import annotations

import ctypes
import os
import signal
import statistics
import subprocess
import sys
from pathlib import Path

from failcast.bench.engine import deck_costs, same_file, two_cores

# what runs on the other core while the deck runs: nothing; arithmetic in
# registers (that core busy, the memory left alone); and reads streamed over
# 256 MB, far past any cache (the last-level cache and memory bandwidth taken)
CO_RUNNERS = {
    "none": None,
    "arithmetic": "while True: pass",
    "memory stream": "import numpy as np\nbuffer = np.ones(2**25)\nwhile True: buffer.sum()",
}


PR_SET_PDEATHSIG = 1  # prctl(2): the signal a process gets when its parent ends


def _co_runner(code: str, core: int) -> subprocess.Popen:
    """``code`` in a Python process of its own, on ``core`` from its first step,
    and killed when this process ends: a co-runner outliving a killed benchmark
    would keep a core busy for good."""

    def pinned_and_tied() -> None:
        os.sched_setaffinity(0, {core})
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)

    return subprocess.Popen([sys.executable, "-c", code], preexec_fn=pinned_and_tied)


def contention_benchmark(folder: Path, deck: Path, rounds: int) -> dict:
    """Copies of the run folder ``deck`` on one core beside each co-runner of
    ``CO_RUNNERS`` on the other, ``rounds`` times in turn (so the machine's drift
    falls on all of them alike): each run's cost per particle-step, each
    co-runner's median and its ratio to the lone runs' median, and whether every
    run printed the deck's own checkpoints."""
    if rounds < 1:
        raise ValueError("contention needs --rounds of at least 1")
    deck_core, other_core = two_cores("contention runs")
    own_cores = os.sched_getaffinity(0)
    runs = []
    for number in range(rounds):
        for name, code in CO_RUNNERS.items():
            run_folder = folder / f"round{number}_{name.replace(' ', '_')}"
            co_runner = _co_runner(code, other_core) if code else None
            try:
                # the affinity of this thread, which the engine's process inherits
                os.sched_setaffinity(0, {deck_core})
                cost = deck_costs(deck, run_folder, None)["us_per_particle_step_whole_run"]
            finally:
                os.sched_setaffinity(0, own_cores)
                if co_runner:
                    co_runner.kill()
                    co_runner.wait()
            runs.append(
                {
                    "round": number,
                    "co_runner": name,
                    "us_per_particle_step": cost,
                    "same_checkpoints": same_file(
                        deck / "checkpoints.txt", run_folder / "checkpoints.txt"
                    ),
                }
            )
    medians = {
        name: statistics.median(r["us_per_particle_step"] for r in runs if r["co_runner"] == name)
        for name in CO_RUNNERS
    }
    return {
        "deck": str(deck),
        "runs": runs,
        "median_us_per_particle_step": {name: round(cost, 4) for name, cost in medians.items()},
        "median_against_none": {
            name: round(cost / medians["none"], 3) for name, cost in medians.items()
        },
        "all_same_checkpoints": all(r["same_checkpoints"] for r in runs),
    }
