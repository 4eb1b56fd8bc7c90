"""What the workflow and the command lines check before they start, and how they refuse.

- **The right code.** ``foreign_code`` says when the ``failcast`` that Python
  imports is not the checkout's own: a second clone's Snakefile used to run
  the first clone's ``src``, schema and engine cache silently, since the
  editable install points at one checkout.  ``PYTHONPATH=<checkout>/src``
  makes the checkout's own code the imported one.  A command run inside a
  checkout is checked against that checkout (``checkout_of``); run elsewhere,
  it uses the installed one.
- **The right place.** ``working_directory_problem`` refuses a working
  directory among the checkout's own sources (``docs/``, ``workflow/`` ...),
  where a run from a subdirectory would otherwise put its results.
- **Known targets.** ``unknown_targets`` names a target that is neither a rule
  nor a file, with the rules a user can ask for.
- **Errors a user can act on** (``user_errors``) end in one line per problem,
  ``<program>: <message>``, and exit code 1, without a traceback
  (``refused``).
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import failcast

# the checkout's folders of sources: never a working directory
SOURCE_FOLDERS = (
    ".ci",
    "config",
    "docs",
    "engine",
    "liggghts_templates",
    "profiles",
    "src",
    "tests",
    "tools",
    "workflow",
)


class StartError(RuntimeError):
    """The code imported, the working directory or a target is not one to start with."""


def user_errors() -> tuple[type[Exception], ...]:
    """The errors that a user can act on: bad input, a busy folder, a failed run.
    (Imported when asked for, so that the checks here stay cheap to import.)"""
    from failcast.apt import AptError
    from failcast.calibration import CalibrationError
    from failcast.engine import EngineError
    from failcast.macro import MacroError
    from failcast.outputs import OutputError
    from failcast.packers import PackerError
    from failcast.run_folder import FolderBusy
    from failcast.sanity import UnphysicalRun

    return (
        AptError,
        CalibrationError,
        EngineError,
        FolderBusy,
        MacroError,
        OutputError,
        PackerError,
        UnphysicalRun,
        StartError,
        ValueError,  # a ConfigError, or a value object's check (failcast.parameters)
    )


def checkout_of(path: Path | str) -> Path | None:
    """The failcast checkout that ``path`` lies in, if any (its root: src/failcast beside
    a Snakefile)."""
    path = Path(path).resolve()
    for folder in (path, *path.parents):
        if (folder / "src" / "failcast" / "__init__.py").is_file() and (
            folder / "Snakefile"
        ).is_file():
            return folder
    return None


def foreign_code(checkout: Path | str) -> str | None:
    """Why the imported failcast is not ``checkout``'s own, with the command that fixes
    it; None when it is.  (The workflow says the same in ``workflow/rules/common.smk``
    before it imports more of failcast than its top package, which a foreign install
    of another version may lack.)"""
    checkout = Path(checkout).resolve()
    if failcast.REPO_ROOT == checkout:
        return None
    return (
        f"this checkout is {checkout}, but Python imports failcast from "
        f"{failcast.REPO_ROOT}, another checkout's install: run `pip install -e "
        f"{checkout}`, or set PYTHONPATH={checkout}/src"
    )


def check_command_checkout(working_directory: Path | str = ".") -> None:
    """A command line's check: run inside a checkout, it must import that checkout's code."""
    checkout = checkout_of(working_directory)
    problem = foreign_code(checkout) if checkout else None
    if problem:
        raise StartError(problem)


def working_directory_problem(checkout: Path | str, working_directory: Path | str) -> str | None:
    """Why the workflow must not run in ``working_directory``, with where to stand instead."""
    checkout, working_directory = Path(checkout).resolve(), Path(working_directory).resolve()
    if not working_directory.is_relative_to(checkout) or working_directory == checkout:
        return None
    folder = working_directory.relative_to(checkout).parts[0]
    if folder not in SOURCE_FOLDERS:
        return None
    return (
        f"the working directory {working_directory} is inside the checkout's sources "
        f"({folder}/): run from {checkout}, or give --directory DIR for the results"
    )


def requested_targets(argv: list[str]) -> list[str]:
    """The targets of a ``snakemake`` command line (none of any other): Snakemake tells
    a workflow its targets only after it has looked for rules to make them."""
    if Path(argv[0]).name not in ("snakemake", "__main__.py"):
        return []
    from snakemake.cli import get_argument_parser

    return get_argument_parser().parse_known_args(argv[1:])[0].targets or []


def unknown_targets(targets: list[str], rule_names: list[str]) -> str | None:
    """The targets that name no rule and no file, with the rules a user can ask for."""
    unknown = [
        target
        for target in targets
        if target not in rule_names and "/" not in target and "." not in target
    ]
    if not unknown:
        return None
    return (
        f"unknown target {', '.join(map(repr, unknown))}; the targets are the rules "
        f"{', '.join(rule_names)}, or a file one of them makes"
    )


def remove_if_only(folder: Path, made_here: set[Path]) -> None:
    """Remove ``folder`` if it holds no file but ``made_here``: the working directory of
    a refused invocation, which Snakemake created for it (or which was empty)."""
    folder = Path(folder).resolve()
    held = {path.resolve() for path in folder.rglob("*") if not path.is_dir()}
    if held <= {Path(path).resolve() for path in made_here}:
        shutil.rmtree(folder)


@contextmanager
def refused(program: str, cleanup: Callable[[], None] | None = None) -> Iterator[None]:
    """Turn a user's error inside the block into ``<program>: <message>`` on standard
    error and exit code 1, after ``cleanup``."""
    try:
        yield
    except user_errors() as error:
        if cleanup is not None:
            cleanup()
        print(f"{program}: {error}", file=sys.stderr)
        sys.exit(1)
