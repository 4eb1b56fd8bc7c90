"""Run the project's LIGGGHTS on a deck, and read which binary a study uses."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from failcast.engine.builder import EngineError, binary_path
from failcast.engine.launch import launch


def _first_error_line(text: str) -> str | None:
    for line in text.splitlines():
        if line.startswith("ERROR"):
            return line.strip()
    return None


def run_deck(deck: Path, *, ranks: int = 1, launcher: str = "mpirun",
             variables: dict[str, object] | None = None, binary: Path | None = None,
             timeout: float | None = None) -> Path:
    """Run LIGGGHTS on ``deck`` in the deck's folder; return the log's path.

    More than one rank starts it with ``launcher -n ranks`` (``mpirun`` here,
    ``srun`` on a cluster; ``failcast.engine.launch.launch`` says what is added),
    one rank alone, even inside a Slurm job step.  ``variables`` become
    ``-var NAME VALUE``.  A failing run raises EngineError naming the log and
    the engine's first ERROR line.
    """
    binary = Path(binary).resolve() if binary else binary_path()  # it runs in the deck's folder
    if not binary.exists():
        raise EngineError(f"LIGGGHTS binary {binary} is missing: run `failcast-engine build`")
    deck = Path(deck).resolve()
    log = deck.parent / f"{deck.name}.log"
    # unbuffered screen: an error raised on one rank is printed just before
    # MPI_Abort, which would otherwise drop it with the stdio buffer
    command = ["stdbuf", "-o0", str(binary), "-in", deck.name, "-log", log.name, "-echo", "none"]
    for name, value in (variables or {}).items():
        command += ["-var", name, str(value)]
    command, env = launch(command, ranks=ranks, launcher=launcher)
    try:
        result = subprocess.run(command, cwd=deck.parent, env=env, capture_output=True,
                                text=True, errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired as error:
        raise EngineError(f"LIGGGHTS timed out after {timeout} s on {deck}; log: {log}") from error
    log_text = log.read_bytes().decode(errors="replace") if log.exists() else ""
    # errors raised on one rank only reach the screen, not the log
    error_line = _first_error_line(log_text) or _first_error_line(result.stdout)
    if result.returncode != 0 or error_line:
        raise EngineError(f"LIGGGHTS failed on {deck} (exit {result.returncode}): "
                          f"{error_line or result.stderr.strip()[-300:]}; log: {log}")
    return log


def binary_from_record(record: Path | str) -> Path:
    """The binary named by an engine record (``results/engine/liggghts.json``)."""
    return Path(json.loads(Path(record).read_text())["binary"])
