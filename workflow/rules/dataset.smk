# The checkpoints of all runs of a split in one table.


def split_runs(wildcards):
    return run_outputs(runs_of(wildcards.split))


rule dataset:
    input:
        split_runs,
    output:
        "results/dataset/{split}.parquet",
    wildcard_constraints:
        split="training|verification",
    log:
        "logs/dataset/{split}.log",
    script:
        "../scripts/dataset.py"
