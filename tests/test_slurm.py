"""The cluster profile on a real Slurm: the smoke study through profiles/slurm.

Runs whenever Slurm answers (`sinfo`), else skips; `bash tools/slurm_cluster.sh`
sets up a one-node cluster on this machine (CI does). Every job goes through
sbatch; rock 1's two verification runs run LIGGGHTS on the profile's MPI
ranks under its launcher (srun), the other simulations one rank each, so that
a 2-CPU node runs two of them at a time.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from smoke_outputs import assert_every_output_written

REPO = Path(__file__).resolve().parents[1]
MPI_RUNS = "rock1_test"  # run names starting so run under srun on several ranks


def slurm_answers() -> bool:
    if shutil.which("sinfo") is None:
        return False
    try:
        answer = subprocess.run(
            ["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=30
        )
    except subprocess.TimeoutExpired:
        return False
    return answer.returncode == 0 and bool(answer.stdout.strip())


pytestmark = pytest.mark.skipif(
    not slurm_answers(), reason="no Slurm answers sinfo (tools/slurm_cluster.sh makes one)"
)


def read_yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def smoke_through_cluster_profile(folder: Path) -> Path:
    """profiles/slurm with the smoke profile's config, MPI for MPI_RUNS only."""
    profile = read_yaml(REPO / "profiles" / "slurm" / "config.yaml")
    profile["configfile"] = str(REPO / "config" / "smoke.yaml")  # the smoke profile's
    simulate = profile["set-resources"]["simulate"]
    chosen = f"wildcards.run.startswith({MPI_RUNS!r})"
    simulate["tasks"] = f"{simulate['tasks']} if {chosen} else 1"
    simulate["mpi"] = f"{simulate['mpi']!r} if {chosen} else ''"  # '': one rank, no launcher
    profile["slurm-init-seconds-before-status-checks"] = 1  # smoke jobs last seconds
    folder.mkdir(parents=True)
    (folder / "config.yaml").write_text(yaml.safe_dump(profile))
    return folder


def slurm_job_of_each_run(snakemake_log: str) -> dict[str, int]:
    """Slurm job id of each simulation, from the lines that report its submission."""
    # The executor names a job's log directory by its wildcards joined with "_": design, run.
    submitted = re.findall(
        r"submitted with SLURM jobid (\d+) \(log: \S*/rule_simulate(?:_with_final_state)?/"
        r"[a-z]+_(\w+)/",
        snakemake_log,
    )
    return {run: int(job) for job, run in submitted}


def ranks_in_liggghts_log(log: Path) -> set[int]:
    """Process counts of every run segment ("Loop time of T on N procs ...")."""
    return {
        int(n)
        for n in re.findall(
            r"^Loop time of \S+ on (\d+) procs", log.read_text(), flags=re.MULTILINE
        )
    }


@pytest.fixture(scope="module")
def cluster_smoke(tmp_path_factory, liggghts):
    scratch = tmp_path_factory.mktemp("slurm")
    profile = smoke_through_cluster_profile(scratch / "profile")
    workdir = scratch / "smoke"
    result = subprocess.run(
        ["snakemake", "--profile", str(profile), "--directory", str(workdir)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    log = result.stdout + result.stderr
    (scratch / "snakemake.log").write_text(log)
    assert result.returncode == 0, log[-3000:]
    return workdir, log


def test_the_smoke_study_completes_through_the_cluster_profile(cluster_smoke):
    workdir, _ = cluster_smoke
    assert_every_output_written(workdir, designs=["paper"], compared=False)  # rule all only
    runs_per_rock = read_yaml(REPO / "config" / "smoke.yaml")["study"]["training_runs"] + 2
    runs = sorted((workdir / "results" / "paper" / "runs").iterdir())
    assert len(runs) == 4 * runs_per_rock
    for run in runs:
        assert (run / "checkpoints.parquet").stat().st_size > 0, run
        assert (run / "macro.json").stat().st_size > 0, run


def test_every_simulation_is_a_slurm_job(cluster_smoke):
    workdir, log = cluster_smoke
    jobs = slurm_job_of_each_run(log)
    assert set(jobs) == {run.name for run in (workdir / "results" / "paper" / "runs").iterdir()}
    assert len(set(jobs.values())) == len(jobs)


def test_chosen_runs_ran_on_the_profiles_ranks_under_srun_the_rest_alone(cluster_smoke):
    workdir, _ = cluster_smoke
    ranks = read_yaml(REPO / "profiles" / "slurm" / "config.yaml")["set-resources"]["simulate"][
        "tasks"
    ]
    assert ranks > 1
    runs = sorted((workdir / "results" / "paper" / "runs").iterdir())
    parallel = [run for run in runs if run.name.startswith(MPI_RUNS)]
    assert len(parallel) == 2
    for run in runs:
        expected = ranks if run in parallel else 1
        assert json.loads((run / "macro.json").read_text())["ranks"] == expected, run
        assert ranks_in_liggghts_log(run / "in.compression.log") == {expected}, run


@pytest.mark.parametrize("mpi_plugin", ["none", "pmix"])
def test_lone_ranks_start_one_after_another_inside_a_job_step(mpi_plugin, liggghts):
    """As a calibration does inside its job: here under either MpiDefault a site may have."""
    twice = (
        "import sys; from failcast import engine; "
        "print(engine.version(sys.argv[1])); print(engine.version(sys.argv[1]))"
    )
    step = subprocess.run(
        ["srun", "-n1", f"--mpi={mpi_plugin}", sys.executable, "-c", twice, str(liggghts)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert step.returncode == 0, step.stderr[-2000:]
    assert step.stdout.count("LIGGGHTS (") == 2, step.stdout
