# The project's LIGGGHTS (cached by source hash under .cache/engine).
from failcast import engine


rule engine:
    output:
        "results/engine/liggghts.json",
    params:
        key=engine.build_key(),  # a changed engine source changes the key: rebuild, rerun
    log:
        "logs/engine/build.log",
    threads: workflow.cores
    script:
        "../scripts/build_engine.py"
