"""Reading the workflow's own results back, validated.

A result that cannot be read (truncated, not the format, a directory where
the file belongs) raises an OutputError that names it and gives the command
that makes it again, instead of a bare parser error deep in a later rule.
"""

from __future__ import annotations

import json
from pathlib import Path


class OutputError(RuntimeError):
    """A result file of the workflow is missing or unreadable."""


def redo_command(path: Path | str) -> str:
    """The command that makes ``path`` again (and whatever depends on it)."""
    return f"snakemake --cores 2 --forcerun {path}"


def _unreadable(path: Path | str, what: str, error: Exception) -> OutputError:
    if Path(path).is_dir():
        reason = "it is a directory"  # --forcerun removes it
    else:
        reason = f"{type(error).__name__}: {error}"
    return OutputError(
        f"{path} is not a readable {what} ({reason}); make it again with `{redo_command(path)}`"
    )


def read_parquet(path: Path | str):
    """A Parquet table (pandas DataFrame); OutputError if it cannot be read."""
    import pandas as pd

    try:
        return pd.read_parquet(path)
    except (OSError, ValueError) as error:  # pyarrow's ArrowInvalid is a ValueError
        raise _unreadable(path, "Parquet table", error) from None


def read_json(path: Path | str):
    """A JSON document; OutputError if it cannot be read."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:  # JSONDecodeError and UnicodeDecodeError too
        raise _unreadable(path, "JSON file", error) from None


def log_written(paths) -> None:
    """A line per file a job wrote, with its size, on standard error (a rule's log):
    every log then says what its job did, even where the job prints nothing else."""
    import sys

    for path in paths:
        size = Path(path).stat().st_size
        print(f"wrote {path} ({size / 1e3:.1f} kB)", file=sys.stderr, flush=True)
