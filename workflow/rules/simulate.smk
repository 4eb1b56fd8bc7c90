# The packed, bonded samples, and one LIGGGHTS compression per run of the plan
# (per design 40 training, 8 verification).


rule pack:
    output:
        data="results/samples/{rock}/seed{seed}.data",
    log:
        "logs/pack/{rock}_seed{seed}.log",
    benchmark:
        "benchmarks/pack/{rock}_seed{seed}.tsv"
    priority: longest_first
    params:
        geometry=rock_geometry,
        sample=sample_settings(),
        packer=digests.packer_digest(),  # a fix of the packer's code packs again
    script:
        "../scripts/pack.py"


rule simulate:
    input:
        unpack(simulation_inputs),
    output:
        table="results/{design}/runs/{run}/checkpoints.parquet",
        summary="results/{design}/runs/{run}/macro.json",
        breaks="results/{design}/runs/{run}/breaks.parquet",
    log:
        "logs/simulate/{design}/{run}.log",
    benchmark:
        "benchmarks/simulate/{design}/{run}.tsv"
    wildcard_constraints:
        run="|".join(PLAIN_RUNS),
    priority: longest_first
    resources:
        tasks=1,
        mpi="mpirun",
    params:
        spec=run_spec,
        rock=run_rock,
        loading=loading_settings(),
        sample=sample_settings(),
        deck=digests.deck_digest(),  # an edit of the deck runs again
    script:
        "../scripts/simulate.py"


# the runs whose final state (particles and intact bonds) the sample figures show
use rule simulate as simulate_with_final_state with:
    output:
        table="results/{design}/runs/{run}/checkpoints.parquet",
        summary="results/{design}/runs/{run}/macro.json",
        breaks="results/{design}/runs/{run}/breaks.parquet",
        final_state="results/{design}/runs/{run}/final.data",
    wildcard_constraints:
        run="|".join(FINAL_STATE_RUNS),
