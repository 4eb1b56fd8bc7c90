# The project's LIGGGHTS (cached by source hash under .cache/engine).


rule engine:
    output:
        record="results/engine/liggghts.json",
    log:
        "logs/engine/build.log",
    threads: workflow.cores
    params:
        key=engine.build_key(),  # a changed engine source changes the key: rebuild, rerun
    script:
        "../scripts/build_engine.py"
