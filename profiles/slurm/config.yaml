# Cluster profile: `snakemake --profile profiles/slurm` (needs the
# snakemake-executor-plugin-slurm package). LIGGGHTS runs under MPI with
# `srun -n <tasks>`; no workflow edits are needed.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
default-resources:
  slurm_partition: "compute"
  runtime: 60
  mem_mb: 4000
set-resources:
  simulate:
    tasks: 4
    mpi: "srun"
    runtime: 120
  train:
    cpus_per_task: 8
set-threads:
  train: 8
