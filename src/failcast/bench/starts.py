"""How often a lone engine rank fails to start when several start at once.

``failcast-bench starts`` starts the engine on a deck that only prints, many
times, several at a time: first with Open MPI's session files in the folder
all singletons share (job ``[0,1]`` under ``ompi.<host>.<uid>``), then in a
folder of each launch's own, as every run of the project starts
(``failcast.engine.launch.launched``).  The two are interleaved in rounds so
that the host's drift falls on both alike.
"""

from __future__ import annotations

import subprocess
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import partial
from pathlib import Path

import pandas as pd

from failcast import engine
from failcast.engine.launch import launch, launched

ROUNDS = 4  # per session-folder choice, interleaved
START_TIMEOUT = 120.0  # s; a start of this deck takes under 1 s, a hung one counts as failed


def _run(argv: list[str], env: dict, folder: Path) -> str | None:
    """Why the start failed (its standard error), or None if it ran."""
    try:
        result = subprocess.run(
            argv, env=env, cwd=folder, capture_output=True, text=True, timeout=START_TIMEOUT
        )
    except subprocess.TimeoutExpired:
        return f"timed out after {START_TIMEOUT:.0f} s"
    return None if result.returncode == 0 else result.stderr.strip() or f"exit {result.returncode}"


def _start_shared(command: list[str], folder: Path) -> str | None:
    return _run(*launch(command), folder)


def _start_own(command: list[str], folder: Path) -> str | None:
    with launched(command) as (argv, env):
        return _run(argv, env, folder)


SESSION_FOLDERS: dict[str, Callable[[list[str], Path], str | None]] = {
    "shared": _start_shared,
    "own": _start_own,
}


def starts_benchmark(folder: Path, starts: int, at_once: int, binary: Path | None = None) -> dict:
    """``starts`` engine starts per session-folder choice, ``at_once`` at a time:
    how many failed, and the first failure's words."""
    if starts < ROUNDS or at_once < 2:
        raise ValueError(f"starts needs --starts of at least {ROUNDS} and --at-once of at least 2")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "in.hello").write_text("print hello\n")
    command = [str(binary or engine.build()), "-in", "in.hello", "-log", "none", "-echo", "none"]
    failed = {name: 0 for name in SESSION_FOLDERS}
    first_failure: dict[str, str] = {}
    with ThreadPoolExecutor(at_once) as pool:
        for number in range(ROUNDS):
            share = starts // ROUNDS + (number < starts % ROUNDS)
            for name, start in SESSION_FOLDERS.items():
                for failure in pool.map(partial(start, command), [folder] * share):
                    if failure is not None:
                        failed[name] += 1
                        first_failure.setdefault(name, failure[:2000])
    table = pd.DataFrame(
        {
            "session folder": list(SESSION_FOLDERS),
            "failed starts": [f"{failed[name]} of {starts}" for name in SESSION_FOLDERS],
            "share": [f"{failed[name] / starts:.2%}" for name in SESSION_FOLDERS],
        }
    )
    return {
        "starts": starts,
        "at_once": at_once,
        "failed": failed,
        "first_failure": first_failure,
        "markdown": f"Engine starts, {at_once} at a time:\n\n{table.to_markdown(index=False)}",
    }
