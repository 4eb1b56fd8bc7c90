# The checkpoints of all runs of a split in one table.


rule dataset:
    input:
        tables=split_tables,
        summaries=split_summaries,  # the runs' labels
    output:
        table="results/{design}/dataset/{split}.parquet",
    log:
        "logs/dataset/{design}/{split}.log",
    script:
        "../scripts/dataset.py"
