"""How LIGGGHTS is started: the launcher's command line and a lone rank's environment.

That a lone rank really starts inside a Slurm job step, and ranks under srun,
is shown on a real cluster by tests/test_slurm.py; here the rules themselves,
and a lone rank that starts where Open MPI's shared session folder is unusable.
"""

from __future__ import annotations

import os
import socket
from pathlib import Path

import pytest

from failcast import engine
from failcast.engine.launch import SESSION_ROOT, LaunchError, launch, launched

ENGINE = ["stdbuf", "-o0", "/opt/liggghts", "-in", "deck.in"]

# what a task of `srun -n1` sees with MpiDefault=pmix (abridged from a real step)
STEP_ENVIRONMENT = {
    "PATH": "/usr/bin",
    "OMPI_MCA_btl": "self,vader",
    "SLURM_JOB_ID": "41",
    "SLURM_NODELIST": "vm",
    "SLURM_NTASKS": "1",
    "SLURM_STEP_ID": "0",
    "SLURM_STEPID": "0",
    "SLURM_STEP_NODELIST": "vm",
    "SLURM_STEP_NUM_TASKS": "1",
    "SLURM_MPI_TYPE": "pmix",
    "PMIX_NAMESPACE": "slurm.pmix.41.0",
    "PMIX_RANK": "0",
    "PMIX_SERVER_URI4": "pmix-server.2206;tcp4://127.0.0.1:42935",
    "PMI_FD": "5",
    "PMI_RANK": "0",
    "PMI_SIZE": "1",
}


def test_one_rank_runs_alone_without_the_job_steps_identity():
    argv, env = launch(ENGINE, ranks=1, launcher="srun --mpi=pmix", environ=STEP_ENVIRONMENT)
    assert argv == ENGINE
    assert not [name for name in env if name.startswith(("SLURM_STEP", "PMIX_", "PMI_"))]
    # the allocation, the path and the site's Open MPI settings stay
    for kept in ("PATH", "OMPI_MCA_btl", "SLURM_JOB_ID", "SLURM_NODELIST", "SLURM_NTASKS"):
        assert env[kept] == STEP_ENVIRONMENT[kept]


def test_a_lone_rank_starts_no_support_daemon_unless_the_site_says_otherwise():
    _, env = launch(ENGINE, ranks=1, environ={"PATH": "/usr/bin"})
    assert env["OMPI_MCA_ess_singleton_isolated"] == "1"
    _, env = launch(ENGINE, ranks=1, environ={"OMPI_MCA_ess_singleton_isolated": "0"})
    assert env["OMPI_MCA_ess_singleton_isolated"] == "0"
    # ranks under a launcher are the launcher's business
    _, env = launch(ENGINE, ranks=2, environ={"PATH": "/usr/bin"})
    assert "OMPI_MCA_ess_singleton_isolated" not in env


def test_mpirun_checks_its_ranks_locally_and_srun_is_left_to_slurm():
    _, env = launch(ENGINE, ranks=2, launcher="mpirun", environ={"PATH": "/usr/bin"})
    assert env["PMIX_MCA_psec"] == "native"
    _, env = launch(ENGINE, ranks=2, launcher="mpirun", environ={"PMIX_MCA_psec": "munge"})
    assert env["PMIX_MCA_psec"] == "munge"
    _, env = launch(ENGINE, ranks=2, launcher="srun", environ=STEP_ENVIRONMENT)
    assert env == STEP_ENVIRONMENT


def test_srun_gets_pmix_unless_it_names_its_own_mpi_plugin():
    argv, env = launch(ENGINE, ranks=2, launcher="srun", environ=STEP_ENVIRONMENT)
    assert argv == ["srun", "--mpi=pmix", "-n", "2", *ENGINE]
    assert env == STEP_ENVIRONMENT  # ranks learn who they are from srun
    for given in ("--mpi=pmix_v4", "--mpi pmix_v4"):
        argv, _ = launch(ENGINE, ranks=4, launcher=f"/usr/bin/srun {given}", environ={})
        assert argv == ["/usr/bin/srun", *given.split(), "-n", "4", *ENGINE]


def test_mpirun_may_run_as_root_and_share_cores():
    argv, _ = launch(ENGINE, ranks=3, launcher="mpirun", environ={})
    assert argv == ["mpirun", "--allow-run-as-root", "--oversubscribe", "-n", "3", *ENGINE]


@pytest.mark.parametrize("ranks", [0, -2, 1.5, True, "2"])
def test_a_rank_count_that_is_no_positive_integer_is_refused(ranks):
    with pytest.raises(LaunchError, match="positive integer"):
        launch(ENGINE, ranks=ranks, environ={})


@pytest.mark.parametrize("launcher", ["", "  ", None])
def test_several_ranks_without_a_launcher_are_refused(launcher):
    with pytest.raises(LaunchError, match="need a launcher"):
        launch(ENGINE, ranks=2, launcher=launcher, environ={})


def test_a_lone_rank_and_mpirun_keep_their_session_files_where_they_are_told():
    _, env = launch(ENGINE, ranks=1, environ={}, session_root="/tmp/own")
    assert env[SESSION_ROOT] == "/tmp/own"
    _, env = launch(ENGINE, ranks=2, launcher="mpirun", environ={}, session_root="/tmp/own")
    assert env[SESSION_ROOT] == "/tmp/own"
    # srun's ranks may be on other nodes: their session files are Slurm's
    _, env = launch(ENGINE, ranks=2, launcher="srun", environ={}, session_root="/tmp/own")
    assert SESSION_ROOT not in env


def test_each_launch_has_a_session_folder_of_its_own_removed_after_it(tmp_path):
    with launched(ENGINE, environ={}) as (_, first), launched(ENGINE, environ={}) as (_, second):
        roots = [Path(first[SESSION_ROOT]), Path(second[SESSION_ROOT])]
        assert roots[0] != roots[1] and all(root.is_dir() for root in roots)
    assert not any(root.exists() for root in roots)
    # a site's session folder holds each launch's own
    with launched(ENGINE, environ={SESSION_ROOT: str(tmp_path)}) as (_, env):
        assert Path(env[SESSION_ROOT]).parent == tmp_path


def test_a_lone_rank_starts_where_the_shared_session_folder_is_unusable(
    tmp_path, monkeypatch, liggghts
):
    """Every Open MPI singleton is job [0,1]: one that ends removes the
    folder ``ompi.<host>.<uid>/jf.0/1`` that another, starting, is making.
    A file in its place makes that failure certain for a singleton that
    uses the shared folder."""
    host = socket.gethostname().split(".")[0]
    shared = tmp_path / "tmp" / f"ompi.{host}.{os.getuid()}" / "jf.0"
    shared.mkdir(parents=True)
    (shared / "1").write_text("in the way\n")
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))  # Open MPI's default root
    monkeypatch.delenv(SESSION_ROOT, raising=False)
    deck = tmp_path / "in.hello"
    deck.write_text("print hello\n")
    log = engine.run_deck(deck, binary=liggghts)
    assert "hello" in log.read_text()
