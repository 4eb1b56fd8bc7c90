# The checkpoints of all runs of a split in one table, labelled with their
# failure times and rock descriptors.


rule dataset:
    input:
        tables=split_tables,
    output:
        table="results/dataset/{split}.parquet",
    log:
        "logs/dataset/{split}.log",
    params:
        rocks=config["rocks"],  # the rock descriptors
        failure=config["learning"]["failure"],
    script:
        "../scripts/dataset.py"
