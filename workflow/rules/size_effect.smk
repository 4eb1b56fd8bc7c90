# `snakemake --cores 2 size_effect`: one rock at several linear sizes, the same
# grains and strain rate, on `size_effect.ranks` MPI ranks per run (the paper's
# size-independence claim, failcast.size_effect). Not part of the study (rule all).


rule size_effect_pack:
    output:
        data="results/size_effect/samples/scale{scale}_seed{seed}.data",
    log:
        "logs/size_effect/pack_scale{scale}_seed{seed}.log",
    benchmark:
        "benchmarks/size_effect/pack_scale{scale}_seed{seed}.tsv"
    params:
        geometry=size_effect_geometry,
        sample=sample_settings(),
        packer=digests.packer_digest(),
    script:
        "../scripts/pack.py"


rule size_effect_run:
    input:
        unpack(size_effect_run_inputs),
    output:
        table="results/size_effect/runs/scale{scale}_seed{seed}/checkpoints.parquet",
        summary="results/size_effect/runs/scale{scale}_seed{seed}/macro.json",
    log:
        "logs/size_effect/run_scale{scale}_seed{seed}.log",
    benchmark:
        "benchmarks/size_effect/run_scale{scale}_seed{seed}.tsv"
    threads: SIZE_EFFECT["ranks"]
    resources:
        tasks=SIZE_EFFECT["ranks"],
        mpi="mpirun",
    params:
        rock=simulated_rock(SIZE_EFFECT["rock"]),
        loading=loading_settings(),
        sample=sample_settings(),
        deck=digests.deck_digest(),
    script:
        "../scripts/size_effect_run.py"


rule size_effect:
    input:
        summaries=size_effect_outputs(rules.size_effect_run.output.summary),
        tables=size_effect_outputs(rules.size_effect_run.output.table),
    output:
        table="results/size_effect/table.md",
        csv="results/size_effect/table.csv",
        runs="results/size_effect/runs.csv",
        figure="results/size_effect/figure.png",
    log:
        "logs/size_effect/summary.log",
    params:
        rock_id=SIZE_EFFECT["rock"],
    script:
        "../scripts/size_effect.py"
