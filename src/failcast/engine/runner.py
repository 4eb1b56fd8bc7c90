"""Run the project's LIGGGHTS on a deck, and read which binary a study uses."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from failcast.engine.builder import EngineError, binary_path, build_key
from failcast.engine.launch import launched
from failcast.outputs import read_json

LAST_LINES = 5  # of the log, in an error that has no ERROR line to name
WATCH_INTERVAL = 2.0  # s between progress reports of a running engine
OPEN_MPI_FRAME = "-" * 74  # the dashed line above and below Open MPI's messages
MPI_INIT_ABORT = "An error occurred in MPI_Init"  # Open MPI's line for a failed start
MAX_MPI_MESSAGE = 400  # characters of Open MPI's message in an error


def _first_error_line(text: str) -> str | None:
    for line in text.splitlines():
        if line.startswith("ERROR"):
            return line.strip()
    return None


def _why_mpi_did_not_start(text: str) -> str | None:
    """For a process that Open MPI failed to start, the first message it framed
    between dashed lines, on one line: it says why ("A call to mkdir was unable
    to create ..."), where the lines after it say only that MPI_Init aborted.
    None for a process that started."""
    if MPI_INIT_ABORT not in text:
        return None
    framed: list[list[str]] = []
    inside = False
    for line in text.splitlines():
        if line.startswith(OPEN_MPI_FRAME):
            inside = not inside
            if inside:
                framed.append([])
        elif inside and line.strip():
            framed[-1].append(line.strip())
    message = next((" ".join(lines) for lines in framed if lines), None)
    if message and len(message) > MAX_MPI_MESSAGE:
        message = message[:MAX_MPI_MESSAGE] + " ..."
    return message


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _failure_reason(returncode: int, log_text: str, result: subprocess.CompletedProcess) -> str:
    """Why a run failed: its ERROR line, else the signal that killed it (or its
    exit code), why Open MPI could not start it, and its last lines."""
    error_line = _first_error_line(log_text) or _first_error_line(result.stdout)
    if error_line:
        return error_line
    if returncode < 0:
        reason = f"killed by {_signal_name(-returncode)}"
    elif 128 < returncode < 128 + 65:
        # a launcher (mpirun, srun) reports a child killed by a signal as 128 + its number
        reason = f"exit {returncode} (128 + {_signal_name(returncode - 128)}: killed?)"
    else:
        reason = f"exit {returncode}"
    not_started = _why_mpi_did_not_start(result.stderr) or _why_mpi_did_not_start(result.stdout)
    if not_started:
        reason += f"; Open MPI could not start it: {not_started}"
    tail = (log_text.strip() or result.stdout.strip() or result.stderr.strip()).splitlines()
    if tail:
        reason += "; its last lines:\n  " + "\n  ".join(tail[-LAST_LINES:])
    else:
        reason += "; it printed nothing"
    return reason


def check_runnable(binary: Path) -> None:
    """Refuse, in one line, a binary that is missing or cannot be executed."""
    if not binary.exists():
        raise EngineError(f"LIGGGHTS binary {binary} is missing: run `failcast-engine build`")
    if not binary.is_file() or not os.access(binary, os.X_OK):
        raise EngineError(
            f"LIGGGHTS binary {binary} is not an executable file: "
            "run `failcast-engine build --force`"
        )


def run_deck(
    deck: Path,
    *,
    ranks: int = 1,
    launcher: str = "mpirun",
    variables: dict[str, object] | None = None,
    binary: Path | None = None,
    timeout: float | None = None,
    while_running: Callable[[], None] | None = None,
) -> Path:
    """Run LIGGGHTS on ``deck`` in the deck's folder; return the log's path.

    More than one rank starts it with ``launcher -n ranks`` (``mpirun`` here,
    ``srun`` on a cluster; ``failcast.engine.launch.launch`` says what is added),
    one rank alone, even inside a Slurm job step.  ``variables`` become
    ``-var NAME VALUE``.  ``while_running`` is called every few seconds while
    the engine runs, and once when it ends (a progress report).  A failing run
    raises EngineError naming the log and why: the engine's first ERROR line,
    else the signal that killed it, why Open MPI could not start it, and its
    last lines; so does a binary that cannot run or writes no log.
    """
    binary = Path(binary).resolve() if binary else binary_path()  # it runs in the deck's folder
    check_runnable(binary)
    deck = Path(deck).resolve()
    log = deck.parent / f"{deck.name}.log"
    # an earlier run's log would stand for this one if the engine died before writing its own
    log.unlink(missing_ok=True)
    # unbuffered screen: an error raised on one rank is printed just before
    # MPI_Abort, which would otherwise drop it with the stdio buffer
    command = ["stdbuf", "-o0", str(binary), "-in", deck.name, "-log", log.name, "-echo", "none"]
    for name, value in (variables or {}).items():
        command += ["-var", name, str(value)]
    with launched(command, ranks=ranks, launcher=launcher) as (command, env):
        try:
            result = _run_watched(command, deck.parent, env, timeout, while_running)
        except subprocess.TimeoutExpired as error:
            raise EngineError(
                f"LIGGGHTS timed out after {timeout} s on {deck}; log: {log}"
            ) from error
    log_text = log.read_bytes().decode(errors="replace") if log.exists() else ""
    # errors raised on one rank only reach the screen, not the log
    if result.returncode != 0 or _first_error_line(log_text) or _first_error_line(result.stdout):
        raise EngineError(
            f"LIGGGHTS failed on {deck}: "
            f"{_failure_reason(result.returncode, log_text, result)}\nlog: {log}"
        )
    if not log.exists():
        raise EngineError(
            f"{binary} ran {deck} without writing its log {log}: "
            "is it the project's LIGGGHTS? Run `failcast-engine build --force`"
        )
    return log


def _run_watched(
    command: list[str],
    folder: Path,
    env: dict,
    timeout: float | None,
    while_running: Callable[[], None] | None,
) -> subprocess.CompletedProcess:
    """Run ``command`` with its output captured, like ``subprocess.run``, calling
    ``while_running`` every ``WATCH_INTERVAL`` seconds as it waits and once at the end."""
    deadline = None if timeout is None else time.monotonic() + timeout
    with subprocess.Popen(
        command,
        cwd=folder,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        errors="replace",
    ) as process:
        while True:
            waits = [] if deadline is None else [max(deadline - time.monotonic(), 0.0)]
            if while_running is not None:
                waits.append(WATCH_INTERVAL)
            wait = min(waits, default=None)
            try:
                stdout, stderr = process.communicate(timeout=wait)
                break
            except subprocess.TimeoutExpired:
                if deadline is not None and time.monotonic() >= deadline:
                    process.kill()
                    process.communicate()
                    raise
                while_running()
    if while_running is not None:
        while_running()
    return subprocess.CompletedProcess(command, process.returncode, stdout, stderr)


def binary_from_record(record: Path | str) -> Path:
    """The binary of the build an engine record (``results/engine/liggghts.json``) names.

    The record names a build key; the binary is looked up in the engine
    cache (``FAILCAST_CACHE``) when the record is read, so a cache that moved
    with its checkout is found where it is now, and an emptied one is
    rebuilt by ``failcast-engine build``.

    Raises
    ------
    EngineError
        The binary of that build is missing; the message says the command
        that makes it.
    """
    key = read_json(record)["key"]
    binary = binary_path(key)
    if binary.exists():
        return binary
    if key == build_key():
        raise EngineError(
            f"the LIGGGHTS binary of build {key} (named by {record}) is missing "
            f"at {binary}: run `failcast-engine build`"
        )
    raise EngineError(
        f"{record} names LIGGGHTS build {key}, which is not in the cache "
        f"({binary}), and the engine sources now give build {build_key()}: "
        f"run `snakemake --cores 2 --forcerun {record}` to record the current build"
    )
