"""Fingerprints of a workflow's results, to show that a change left them as they were.

``python tools/output_fingerprint.py DIR`` prints one hash per file under
``DIR/results``; ``python tools/output_fingerprint.py DIR_A DIR_B`` compares
two working directories (e.g. two smoke runs, before and after a refactor)
and exits 1 if any result differs. ``--rename OLD=NEW`` (repeatable) compares
DIR_A's results folder OLD with DIR_B's NEW (a renamed output folder).

What is hashed is what a result means, not its bytes where the bytes carry
more than that:

- Parquet: the table's columns, dtypes and values;
- JSON: the content, without the fields that measure the machine rather
  than the study (wall times, the engine's path and version line);
- CSV tables: the values, without the rows and columns that report run times; a
  Markdown or HTML table with a CSV twin stands for the same table and is left out;
- other text (Markdown, LIGGGHTS decks and data): the text, without lines
  that report wall times;
- PNG: the pixels (savefig metadata may differ), except plots whose axis is
  a run time (``VOLATILE_FILES``);
- joblib (models, SHAP values): the arrays, parameters and scores they hold, but not
  the number of processes they were fitted on;
- LIGGGHTS logs and Snakemake's own files are left out (timings), and so is
  each design's ``environment.json`` (the machine and install it ran on).
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

# fields that measure the machine or the install, not the study
VOLATILE_KEYS = {"wall_time", "engine", "binary", "version", "compile_seconds", "project_commit"}
# lines that report run times, and the header of a data file the engine wrote
# (it names the engine's version line)
VOLATILE_LINE = re.compile(
    r"run time|wall time|wall_time|^LAMMPS data file via write_data", re.IGNORECASE
)
# columns that report run times or costs
VOLATILE_COLUMN = re.compile(
    r"wall.?time|speedup|gain_over_study|gain_worst|per.particle.step", re.IGNORECASE
)
VOLATILE_FILES = {"pareto.png"}  # the tradeoff plot: run time on one axis
# the machine and install a design ran on, not what it found
MACHINE_FILES = {"environment.json"}
SKIPPED_SUFFIXES = {".log"}


def _digest(*parts: bytes) -> str:
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part)
    return digest.hexdigest()[:16]


def _without_volatile(value):
    if isinstance(value, dict):
        return {k: _without_volatile(v) for k, v in value.items() if k not in VOLATILE_KEYS}
    if isinstance(value, list):
        return [_without_volatile(v) for v in value]
    return value


def _frame_digest(frame: pd.DataFrame) -> bytes:
    values = pd.util.hash_pandas_object(frame, index=True).to_numpy().tobytes()
    return repr((list(frame.columns), [str(t) for t in frame.dtypes])).encode() + values


# the processes a model was fitted on say how it ran, not what it holds
RUN_FIELDS = {"n_jobs"}


def _object_digest(value) -> bytes:
    """Bytes standing for what a loaded joblib object holds."""
    if isinstance(value, pd.DataFrame):
        return _frame_digest(value)
    if isinstance(value, np.ndarray):
        return (
            repr((value.shape, str(value.dtype))).encode() + np.ascontiguousarray(value).tobytes()
        )
    if isinstance(value, dict):
        return b"".join(repr(k).encode() + _object_digest(v) for k, v in sorted(value.items()))
    if isinstance(value, (list, tuple)):
        return b"".join(_object_digest(v) for v in value)
    if hasattr(value, "__dataclass_fields__"):
        fields = [name for name in value.__dataclass_fields__ if name not in RUN_FIELDS]
        return _object_digest({name: getattr(value, name) for name in fields})
    if hasattr(value, "estimators_"):  # a fitted forest: its parameters and every tree
        trees = [t.tree_ for t in value.estimators_]
        return repr(sorted(value.get_params().items())).encode() + b"".join(
            np.ascontiguousarray(getattr(t, a)).tobytes()
            for t in trees
            for a in ("threshold", "feature", "value")
        )
    return repr(value).encode()


def fingerprint(path: Path) -> str:
    suffix = path.suffix
    if suffix == ".parquet":
        return _digest(_frame_digest(pd.read_parquet(path)))
    if suffix == ".json":
        content = _without_volatile(json.loads(path.read_text()))
        return _digest(json.dumps(content, sort_keys=True).encode())
    if suffix == ".csv":
        table = pd.read_csv(path)
        timed = (
            table.astype(str).apply(lambda column: column.str.contains(VOLATILE_LINE)).any(axis=1)
        )
        table = table[~timed].drop(columns=[c for c in table.columns if VOLATILE_COLUMN.search(c)])
        return _digest(_frame_digest(table))
    if suffix == ".png":
        from matplotlib.image import imread

        pixels = imread(path)
        return _digest(repr(pixels.shape).encode(), pixels.tobytes())
    if suffix == ".joblib":
        import joblib

        return _digest(_object_digest(joblib.load(path)))
    return _digest(_stable_text(path).encode())


def _stable_text(path: Path) -> str:
    lines = path.read_bytes().decode(errors="replace").splitlines()
    return "\n".join(line for line in lines if not VOLATILE_LINE.search(line))


def fingerprints(workdir: Path) -> dict[str, str]:
    results = Path(workdir) / "results"
    return {
        name: fingerprint(p)
        for p in sorted(results.rglob("*"))
        if _compared(p, name := str(p.relative_to(results)))
    }


def _compared(path: Path, name: str) -> bool:
    if not path.is_file() or path.name.startswith(".") or path.suffix in SKIPPED_SUFFIXES:
        return False
    if path.name in VOLATILE_FILES | MACHINE_FILES:
        return False
    return not (path.suffix in (".md", ".html") and path.with_suffix(".csv").exists())


def renamed(prints: dict[str, str], renames: list[str]) -> dict[str, str]:
    """``prints`` with each result folder ``OLD`` of ``OLD=NEW`` named ``NEW``."""
    for rename in renames:
        old, new = rename.split("=", 1)
        prints = {
            new + name[len(old) :] if name.startswith(old + "/") else name: digest
            for name, digest in prints.items()
        }
    return prints


def main(argv: list[str]) -> int:
    renames = [argv[i + 1] for i, arg in enumerate(argv[:-1]) if arg == "--rename"]
    argv = [
        arg
        for i, arg in enumerate(argv)
        if arg != "--rename" and (i == 0 or argv[i - 1] != "--rename")
    ]
    if len(argv) == 1:
        for name, digest in fingerprints(Path(argv[0])).items():
            print(f"{digest}  {name}")
        return 0
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    before = renamed(fingerprints(Path(argv[0])), renames)
    after = fingerprints(Path(argv[1]))
    differing = sorted(n for n in before.keys() & after.keys() if before[n] != after[n])
    only = sorted(before.keys() ^ after.keys())
    for name in differing:
        print(f"differs: {name}")
    for name in only:
        print(f"only in {'first' if name in before else 'second'}: {name}")
    same = len(before.keys() & after.keys()) - len(differing)
    print(f"{same} results identical, {len(differing)} differ, {len(only)} in one directory only")
    return 1 if differing or only else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
