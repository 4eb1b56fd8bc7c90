# The project's LIGGGHTS (cached by source hash under .cache/engine).


rule engine:
    output:
        record="results/engine/liggghts.json",
    log:
        "logs/engine/build.log",
    priority: 10**6  # before all else: every run needs it, and cached it takes a second
    threads: workflow.cores
    params:
        key=engine.build_key(),  # a changed engine source changes the key: rebuild, rerun
    script:
        "../scripts/build_engine.py"
