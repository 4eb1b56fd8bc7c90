"""The workflow passes Snakemake's linter and the code its formatters and linter.

These run the tools the project's style rests on, so the test command catches
a rule without a log, a mixed rules-and-functions file, an unformatted file,
an unused import, a stale config reference, an overgrown module or README, or a
broken link in the docs the same way CI does.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PYTHON_TREES = ["src", "tests", "workflow/scripts", "tools"]
# a module longer than this holds more than one concern: split it
LONGEST_MODULE = 450
# the README is for users; method and results live in docs/
LONGEST_README = 200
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


def test_python_is_formatted_by_ruff():
    checked = run("ruff", "format", "--check", *PYTHON_TREES)
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_the_config_reference_is_generated_from_the_current_schema():
    checked = run("python3", "tools/config_reference.py", "--check")
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_no_module_of_the_package_is_longer_than_its_limit():
    lengths = {
        path.relative_to(REPO): len(path.read_text().splitlines())
        for path in (REPO / "src").rglob("*.py")
    }
    assert lengths, "no module found"
    assert {path: n for path, n in lengths.items() if n > LONGEST_MODULE} == {}


def test_the_readme_stays_short():
    assert len((REPO / "README.md").read_text().splitlines()) <= LONGEST_README


def test_every_relative_link_of_the_readme_and_docs_names_a_file_that_exists():
    pages = [REPO / "README.md", REPO / "profiles" / "README.md", *(REPO / "docs").rglob("*.md")]
    links = [
        (page, target)
        for page in pages
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text())
        if not re.match(r"[a-z]+:", target) and not target.startswith("#")
    ]
    assert len(links) > 20, "the link pattern found almost nothing: did it change?"
    broken = [
        f"{page.relative_to(REPO)}: {target}"
        for page, target in links
        if not (page.parent / target.split("#")[0]).exists()
    ]
    assert broken == []
