"""The workflow passes Snakemake's linter and the code its formatters and linter.

These run the tools the project's style rests on, so the test command catches
a rule without a log, a mixed rules-and-functions file, an unformatted file or
an unused import the same way CI does.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PYTHON_TREES = ["src", "tests", "workflow/scripts", "tools"]
# the one lint the workflow accepts: its software comes from the project's own
# set-up (tools/bootstrap.sh), not from per-rule conda environments
ACCEPTED_LINT = "Specify a conda environment or container for each rule."


def run(*command: str) -> subprocess.CompletedProcess:
    return subprocess.run(command, cwd=REPO, capture_output=True, text=True)


def test_snakemake_lint_finds_nothing_but_the_missing_conda_environments():
    linted = run("snakemake", "--lint", "--directory", str(REPO))
    found = re.findall(r"^\s+\* (.+?):?$", linted.stdout + linted.stderr, flags=re.MULTILINE)
    assert found, "the linter reported nothing: did it run?\n" + linted.stderr[-2000:]
    assert set(found) == {ACCEPTED_LINT}, linted.stdout + linted.stderr


def test_workflow_files_are_formatted_by_snakefmt():
    checked = run("snakefmt", "--check", "Snakefile", "workflow/rules")
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_python_passes_ruff():
    checked = run("ruff", "check", *PYTHON_TREES)
    assert checked.returncode == 0, checked.stdout + checked.stderr
