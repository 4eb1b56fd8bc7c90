"""How a LIGGGHTS process is started: alone, or under an MPI launcher.

The engine is linked with Debian's Open MPI, whose only way to learn its rank
from a launcher is PMIx.  Two things follow on a Slurm cluster:

- ``srun`` starts MPI ranks only with ``--mpi=pmix`` (unless the site's
  ``MpiDefault`` happens to be pmix); Open MPI cannot talk to Slurm's
  ``none`` or ``pmi2`` plugins.
- A single rank started from inside a job step (Snakemake's Slurm plugin runs
  every non-MPI job under ``srun -n1``) inherits that step's identity.  Open
  MPI reads ``SLURM_STEP_ID`` as "srun launched me" and, with ``MpiDefault``
  none, aborts in ``MPI_Init`` for want of PMI support; with pmix it joins
  the step as its rank 0 through the inherited ``PMIX_*`` variables, which
  works once: a second process claiming the same rank is refused.  Started
  without those variables, the process is an ordinary Open MPI singleton, as
  in a batch script or on a workstation.

Open MPI keeps a job's session files under
``<tmpdir>/ompi.<host>.<uid>/jf.<family>/<job>``, and every singleton is job
``[0,1]``: singletons that run at once share one folder, and the first to end
removes it while another is still making it, which fails that one in
``MPI_Init`` ("orte_session_dir failed").  So every launch made with
`launched` keeps its session files in a folder of its own, made inside the
site's ``OMPI_MCA_orte_tmpdir_base`` when the environment names one.
"""

from __future__ import annotations

import os
import shlex
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

# Variables that hand a launcher's process identity down to its children:
# Slurm's job step (SLURM_STEP_ID, SLURM_STEPID, SLURM_STEP_NODELIST, ...) and
# the step's PMIx and PMI-2 ranks.  The job allocation (SLURM_JOB_ID,
# SLURM_NODELIST, ...) and OMPI_MCA_* site settings are kept.
STEP_IDENTITY_PREFIXES = ("SLURM_STEP", "PMIX_", "PMI_")
# what srun needs to give Open MPI its ranks, whatever MpiDefault says
SRUN_MPI_OPTION = "--mpi=pmix"
# PMIx servers authenticate their clients with munge whenever Slurm's munge
# library is installed, and retry while its daemon is down: 2.3 s of every
# launch here (an empty deck took 2.62 s as a singleton, 0.36 s with the local
# check; `mpirun -n 1 /bin/true` 2.33 s against 0.09 s).  So a singleton of
# Open MPI 4, which starts a support daemon (orted) with such a server, is told
# it stays alone (the engine spawns no processes; 0.26 s), and mpirun's servers,
# whose clients are the ranks on their own node, check them locally.  A
# setting of the site's own wins; srun's PMIx is Slurm's business.
ISOLATED_SINGLETON = {"OMPI_MCA_ess_singleton_isolated": "1"}
MPIRUN_CLIENT_CHECK = {"PMIX_MCA_psec": "native"}
# where Open MPI puts its session folder; srun's ranks may run on other nodes,
# whose session files are Slurm's business
SESSION_ROOT = "OMPI_MCA_orte_tmpdir_base"


class LaunchError(ValueError):
    """A launch request that cannot work (bad rank count or launcher)."""


def singleton_environment(environ: Mapping[str, str]) -> dict[str, str]:
    """``environ`` without the job step's identity, for a process run alone,
    which is told to start no support daemon (``ISOLATED_SINGLETON``)."""
    return {
        **ISOLATED_SINGLETON,
        **{
            name: value
            for name, value in environ.items()
            if not name.startswith(STEP_IDENTITY_PREFIXES)
        },
    }


def launch(
    command: list[str],
    *,
    ranks: int = 1,
    launcher: str = "mpirun",
    environ: Mapping[str, str] | None = None,
    session_root: Path | str | None = None,
) -> tuple[list[str], dict[str, str]]:
    """The argument list and environment that start ``command`` on ``ranks`` MPI ranks.

    Parameters
    ----------
    command : list of str
        The engine's own command line (binary and arguments).
    ranks : int
        MPI ranks (processes).  One rank runs ``command`` alone, as an Open
        MPI singleton, whatever ``launcher`` says.
    launcher : str
        The MPI launcher for more than one rank, with any options of its own:
        ``mpirun`` (Open MPI's; ``--allow-run-as-root --oversubscribe`` are
        added) or ``srun`` (``--mpi=pmix`` is added unless an ``--mpi``
        option is given).  ``-n ranks`` is appended.
    environ : mapping, optional
        The environment to start from (default: this process's).
    session_root : path, optional
        The folder in which a singleton or mpirun keeps Open MPI's session
        files (``SESSION_ROOT``, in place of any that ``environ`` names);
        `launched` gives each launch its own.

    Returns
    -------
    argv : list of str
    env : dict
        For one rank, ``environ`` without the job step's identity and with no
        support daemon (`singleton_environment`); for more, ``environ``, to
        which mpirun adds the local check of its ranks (``MPIRUN_CLIENT_CHECK``).
    """
    environ = dict(os.environ if environ is None else environ)
    if isinstance(ranks, bool) or not isinstance(ranks, int) or ranks < 1:
        raise LaunchError(f"MPI ranks must be a positive integer, got {ranks!r}")
    own_session = {} if session_root is None else {SESSION_ROOT: str(session_root)}
    if ranks == 1:
        return list(command), {**singleton_environment(environ), **own_session}
    start = shlex.split(launcher or "")
    if not start:
        raise LaunchError(f"{ranks} MPI ranks need a launcher (mpirun or srun), got {launcher!r}")
    program = Path(start[0]).name
    if program == "mpirun":  # runs as root here, may share cores
        start += ["--allow-run-as-root", "--oversubscribe"]
        environ = {**MPIRUN_CLIENT_CHECK, **environ, **own_session}
    elif program == "srun" and not any(arg.startswith("--mpi") for arg in start[1:]):
        start.append(SRUN_MPI_OPTION)
    return start + ["-n", str(ranks)] + list(command), environ


@contextmanager
def launched(
    command: list[str],
    *,
    ranks: int = 1,
    launcher: str = "mpirun",
    environ: Mapping[str, str] | None = None,
) -> Iterator[tuple[list[str], dict[str, str]]]:
    """`launch`'s argument list and environment, with Open MPI's session files
    in a folder of this launch's own (inside the site's ``SESSION_ROOT`` if
    ``environ`` names one), which is removed when the block ends."""
    environ = dict(os.environ if environ is None else environ)
    # a killed launcher's ranks may still be writing there as it is removed:
    # that must not hide why the run ended
    with tempfile.TemporaryDirectory(
        prefix="failcast-mpi-", dir=environ.get(SESSION_ROOT), ignore_cleanup_errors=True
    ) as session_root:
        yield launch(
            command, ranks=ranks, launcher=launcher, environ=environ, session_root=session_root
        )
