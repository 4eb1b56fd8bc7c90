# Cluster profile: `snakemake --profile profiles/slurm` submits every job to
# Slurm through snakemake-executor-plugin-slurm (`pip install -e '.[slurm]'`);
# no workflow edits are needed. The defaults fit any node of 2 or more CPUs;
# the lines marked "change:" are where a larger cluster is used. Any of them
# can also be given on the command line, e.g.
#   --set-resources simulate:tasks=16 simulate_with_final_state:tasks=16 \
#   --set-threads search=16 train=16
executor: slurm
jobs: 100              # jobs queued or running at once
latency-wait: 60       # s a finished job's outputs may take to appear on the shared file system
rerun-incomplete: true

# Job state from squeue, which works with accounting off (no slurmdbd: sacct
# knows no jobs and the workflow would wait for ever). squeue sees a job for
# MinJobAge (slurm.conf, 300 s by default) after it ends, which must be at least
# 3x the first status check below, or the plugin falls back to sacct.
# change: on a cluster with accounting, sacct is the more robust choice.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 40   # s from submission to a job's first status check

default-resources:
  runtime: 60          # min, per job
  mem_mb: 2000         # per job
  # change: the partition and account, if the cluster's defaults will not do
  # (unset: Slurm's default partition; the plugin guesses an account)
  # slurm_partition: "compute"
  # slurm_account: "myproject"

set-resources:
  simulate: &simulate
    # MPI ranks per simulation. change: up to a node's cores (sinfo -o %c), or
    # more across nodes; 2 is the least the plugin takes for an MPI job (one
    # rank: tasks: 1 and mpi: "").
    tasks: 2
    # LIGGGHTS is linked with Open MPI, which takes its ranks from srun only
    # through PMIx: --mpi=pmix works whatever the site's MpiDefault.
    # change: the PMIx plugin's name if the site has no plain "pmix" (srun --mpi=list).
    mpi: "srun --mpi=pmix"
    runtime: 120
  simulate_with_final_state: *simulate   # the runs the sample figures show: the same

set-threads:
  # CPUs of each Random Forest search and train job (one makes both protocols'
  # models; the plugin asks Slurm for as many per task). change: up to a node's cores.
  search: 2
  train: 2
