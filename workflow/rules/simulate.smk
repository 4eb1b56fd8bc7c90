# The packed, bonded samples, and one LIGGGHTS compression per run of the plan
# (per design 40 training, 8 verification).


rule pack:
    output:
        data="results/samples/{rock}/seed{seed}.data",
    log:
        "logs/pack/{rock}_seed{seed}.log",
    benchmark:
        "benchmarks/pack/{rock}_seed{seed}.tsv"
    params:
        geometry=rock_geometry,
        sample=sample_settings(),
    script:
        "../scripts/pack.py"


rule simulate:
    input:
        unpack(simulation_inputs),
    output:
        table="results/{design}/runs/{run}/checkpoints.parquet",
        summary="results/{design}/runs/{run}/macro.json",
    log:
        "logs/simulate/{design}/{run}.log",
    benchmark:
        "benchmarks/simulate/{design}/{run}.tsv"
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
