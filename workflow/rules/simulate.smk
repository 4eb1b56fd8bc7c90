# One LIGGGHTS compression per run of the plan (40 training, 8 verification).


rule simulate:
    input:
        unpack(simulation_inputs),
    output:
        table="results/runs/{run}/checkpoints.parquet",
        summary="results/runs/{run}/macro.json",
    params:
        spec=run_spec,
        rock=rock_settings,
        loading=config["loading"],
        sample=config["sample"],
    log:
        "logs/simulate/{run}.log",
    benchmark:
        "benchmarks/simulate/{run}.tsv"
    resources:
        tasks=1,
        mpi="mpirun",
    script:
        "../scripts/simulate.py"


for _rock in ROCKS:

    rule:
        name:
            f"rock_{_rock}"
        input:
            rock_outputs(_rock),
