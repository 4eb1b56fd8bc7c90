# The checkpoints of all runs of a split in one table, labelled with their
# failure times and rock descriptors.


rule dataset:
    input:
        tables=split_tables,
        summaries=split_summaries,  # the runs' labels
        intervals=split_event_intervals,  # the catalogue features
    output:
        table="results/{design}/dataset/{split}.parquet",
    log:
        "logs/dataset/{design}/{split}.log",
    params:
        rocks=rock_descriptor_settings(),
        failure=config["learning"]["failure"],
    script:
        "../scripts/dataset.py"
