# One LIGGGHTS compression per run of the plan (40 training, 8 verification).


rule simulate:
    input:
        unpack(simulation_inputs),
    output:
        table="results/runs/{run}/checkpoints.parquet",
        summary="results/runs/{run}/macro.json",
    log:
        "logs/simulate/{run}.log",
    benchmark:
        "benchmarks/simulate/{run}.tsv"
    resources:
        tasks=1,
        mpi="mpirun",
    params:
        spec=run_spec,
        rock=run_rock,
        loading=loading_settings(),
        sample=sample_settings(),
    script:
        "../scripts/simulate.py"
