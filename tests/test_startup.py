"""Starting the workflow and the command lines: from wherever a user stands, with the
checkout's own code, and refusals in one line (issue 32, items 5-7; issue 31, item 6).

Each test is one of the probes that used to end in a traceback, a schema dump or a
silently wrong run: a run from a subdirectory, ``--directory`` without the profile,
a second clone whose editable install is another checkout's, an unknown target, a
refused config that left the directory it created, and ``failcast-rock``'s one
``--config``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from failcast import config as configuration
from failcast.cli import main as rock_cli
from failcast.startup import SOURCE_FOLDERS

REPO = Path(__file__).resolve().parents[1]
CONFIG, SMOKE = REPO / "config" / "config.yaml", REPO / "config" / "smoke.yaml"


def run(command: list[str], cwd: Path, src: Path = REPO / "src") -> subprocess.CompletedProcess:
    """``command`` in ``cwd``, importing failcast from ``src``."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def refusal(result: subprocess.CompletedProcess) -> str:
    """What a refused command ends with: from its first line of the program's own
    (``failcast: ...``), one line per problem, and nothing like a traceback."""
    assert result.returncode == 1, result.stdout + result.stderr
    assert "Traceback" not in result.stderr and 'File "' not in result.stderr, result.stderr
    lines = result.stderr.strip().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("failcast"))
    return "\n".join(lines[first:])


# ---- the workflow from wherever a user stands


def test_a_run_from_a_subdirectory_is_refused_with_where_to_stand():
    # it used to end in FileNotFoundError: 'config/config.yaml', a traceback
    docs = REPO / "docs"
    line = refusal(run(["snakemake", "--profile", "../profiles/smoke", "-n"], cwd=docs))
    assert line == (
        f"failcast: the working directory {docs}/.smoke is inside the checkout's sources "
        f"(docs/): run from {REPO}, or give --directory DIR for the results"
    )
    assert not (docs / ".smoke").exists()  # the directory it made goes again


def test_the_smoke_profile_runs_from_anywhere_into_its_own_directory(tmp_path):
    dry = run(["snakemake", "--profile", str(REPO / "profiles" / "smoke"), "-n"], cwd=tmp_path)
    assert dry.returncode == 0, dry.stderr[-3000:]
    assert f"Working directory: {tmp_path / '.smoke'}" in dry.stdout + dry.stderr


def test_a_working_directory_without_the_profile_finds_the_checkouts_config(tmp_path):
    # it looked for <directory>/config/config.yaml: "'rocks' is a required property"
    overlay = ["--configfile", "config/smoke.yaml"]
    dry = run(["snakemake", "-n", "--directory", str(tmp_path), *overlay], cwd=REPO)
    assert dry.returncode == 0, dry.stderr[-3000:]


def test_an_unknown_target_is_refused_with_the_targets_there_are(tmp_path):
    line = refusal(
        run(["snakemake", "-n", "rock_rock9", "--directory", str(tmp_path / "new")], REPO)
    )
    assert line.startswith("failcast: unknown target 'rock_rock9'; the targets are the rules ")
    assert "all, generalise, compare, rock_rock1, rock_rock2, rock_rock3, rock_rock4" in line
    assert not (tmp_path / "new").exists()


def test_a_refused_config_leaves_no_directory_it_created_and_keeps_one_in_use(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("loading:\n  checkpoint_every: 5000\n  max_steps: 1000\n")
    for folder, kept in ((tmp_path / "new", False), (tmp_path / "in_use", True)):
        if kept:
            folder.mkdir()
            (folder / "notes.txt").write_text("mine\n")
        command = [
            "snakemake",
            "--cores",
            "1",
            "--configfile",
            str(bad),
            "--directory",
            str(folder),
        ]
        line = refusal(run(command, cwd=REPO))  # not a dry run: Snakemake writes its log
        assert line.startswith(
            "failcast: loading.checkpoint_every: 5000 is more than loading.max_steps 1000"
        )
        assert folder.exists() == kept


def test_the_source_folders_are_the_checkouts_tracked_folders():
    tracked = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True)
    if tracked.returncode != 0:
        pytest.skip("not a git checkout")
    folders = {path.split("/")[0] for path in tracked.stdout.splitlines() if "/" in path}
    assert folders == set(SOURCE_FOLDERS)


# ---- the right code


@pytest.fixture(scope="module")
def clone(tmp_path_factory) -> Path:
    """A second checkout of these sources, beside this one."""
    clone = tmp_path_factory.mktemp("clone") / "failcast"
    ignored = shutil.ignore_patterns(".git", ".cache", ".snakemake", ".smoke*", "results", "logs")
    shutil.copytree(REPO, clone, ignore=ignored)
    return clone


def test_a_clone_run_with_another_checkouts_install_is_stopped_with_the_fix(clone, tmp_path):
    fix = (
        f"this checkout is {clone}, but Python imports failcast from {REPO}, another "
        f"checkout's install: run `pip install -e {clone}`, or set PYTHONPATH={clone}/src"
    )
    workflow = run(["snakemake", "-n", "--directory", str(tmp_path / "study")], cwd=clone)
    assert refusal(workflow) == f"failcast: {fix}"
    for program, module, arguments in (
        ("failcast-rock", "failcast.cli", ["rock1", "--out", str(tmp_path / "run")]),
        ("failcast-engine", "failcast.engine", ["path"]),
        ("failcast-bench", "failcast.bench", ["packing", "--rock", "rock9"]),
    ):
        command = run([sys.executable, "-m", module, *arguments], cwd=clone / "docs")
        assert refusal(command) == f"{program}: {fix}"
    assert not (tmp_path / "run").exists()


def test_a_clone_run_with_its_own_code_on_the_pythonpath_runs(clone, tmp_path):
    own = clone / "src"
    dry = run(["snakemake", "-n", "--directory", str(tmp_path / "study")], cwd=clone, src=own)
    assert dry.returncode == 0, dry.stderr[-3000:]
    rock = run([sys.executable, "-m", "failcast.cli", "nope", "--out", "x"], cwd=clone, src=own)
    assert refusal(rock).startswith("failcast-rock: no rock 'nope' in the config; known: rock1")


# ---- failcast-rock's config files and its one-line errors


def test_failcast_rock_refuses_bad_config_files_in_one_line(tmp_path, capsys):
    broken = tmp_path / "broken.yaml"
    broken.write_text("loading: [\n")
    typo = tmp_path / "typo.yaml"
    typo.write_text("loading:\n  platen_sped: 0.1\n")
    for files, expected in (
        ([tmp_path / "missing.yaml"], f"no config file {tmp_path / 'missing.yaml'}"),
        ([tmp_path], f"{tmp_path} is a directory, not a config file"),
        ([broken], f"{broken}, line 2, column 1: not valid YAML: expected the node content"),
        ([SMOKE], f"{SMOKE}: no rocks: section; a file that changes some sections only"),
        ([CONFIG, typo], "loading.platen_sped: unknown key; did you mean 'platen_speed'?"),
    ):
        arguments = ["rock1", "--out", str(tmp_path / "run"), "--config", *map(str, files)]
        assert rock_cli(arguments) == 1
        line, *rest = capsys.readouterr().err.splitlines()
        assert line.startswith(f"failcast-rock: {expected}") and not rest, line
    assert not (tmp_path / "run").exists()


def test_failcast_rock_merges_its_config_files_in_order_as_snakemake_does(tmp_path):
    from snakemake.utils import update_config

    merged = yaml.safe_load(CONFIG.read_text())
    update_config(merged, yaml.safe_load(SMOKE.read_text()))
    assert configuration.load(CONFIG, SMOKE) == configuration.validate(merged)


@pytest.mark.engine
def test_failcast_rock_runs_on_the_smoke_overlay(tmp_path, liggghts):
    # one --config only: the overlay was refused with a 133 kB schema dump
    out = tmp_path / "run"
    assert (
        rock_cli(["rock1", "--config", str(CONFIG), str(SMOKE), "--out", str(out), "--quiet"]) == 0
    )
    sample = yaml.safe_load((out / "macro.json").read_text())["sample"]
    override = yaml.safe_load(SMOKE.read_text())["sample"]["geometry_override"]
    assert {key: sample[key] for key in override} == override


def test_failcast_bench_refuses_bad_arguments_in_one_line(tmp_path):
    missing = tmp_path / "missing"
    for arguments, code, expected in (
        (["contention", "--deck", str(missing)], 2, f"argument --deck: no folder {missing}"),
        (
            ["scaling", "--calibration", str(missing)],
            2,
            f"argument --calibration: no file {missing}",
        ),
        (["scaling", "--rock", "rock9"], 1, "failcast-bench: no rock 'rock9' in the config; known"),
        (["packing", "--config", str(missing)], 1, f"failcast-bench: no config file {missing}"),
    ):
        result = run([sys.executable, "-m", "failcast.bench", *arguments], cwd=tmp_path)
        assert result.returncode == code and "Traceback" not in result.stderr, result.stderr
        assert expected in result.stderr.strip().splitlines()[-1], result.stderr
