# Helpers shared by the rules: validated config, the plan of runs, paths.
import json

from failcast import config as configuration
from failcast import study

configuration.validate(config)
RUNS = study.plan(config)
ROCKS = list(config["rocks"])
TARGETS = ["axial_stress", "time_to_failure_ms"]
PROTOCOLS = ["random", "grouped"]


wildcard_constraints:
    run="|".join(RUNS),
    rock="|".join(ROCKS),
    target="|".join(TARGETS),
    protocol="|".join(PROTOCOLS),


def runs_of(split, rock=None):
    return [r.run_id for r in RUNS.values() if r.split == split and rock in (None, r.rock)]


def run_outputs(run_ids):
    return expand("results/runs/{run}/checkpoints.parquet", run=run_ids)


def run_spec(wildcards):
    return RUNS[wildcards.run]


def _engine_and_calibration(rock):
    """The engine, and the rock's calibration when the study calibrates."""
    inputs = {"engine": "results/engine/liggghts.json"}
    if config["calibration"]["enabled"]:
        inputs["calibration"] = f"results/calibration/{rock}.json"
    return inputs


def _simulated_rock(rock):
    """What a simulation takes from a rock's config: a change reruns only its runs."""
    settings = config["rocks"][rock]
    return {"geometry": settings["geometry"], "micro": settings["micro"]}


def simulation_inputs(wildcards):
    return _engine_and_calibration(RUNS[wildcards.run].rock)


def rock_settings(wildcards):
    return _simulated_rock(RUNS[wildcards.run].rock)


def benchmark_inputs(wildcards):
    return _engine_and_calibration(config["benchmark"]["rock"])


def benchmark_rock(wildcards):
    return _simulated_rock(config["benchmark"]["rock"])


def rock_config(wildcards):
    return config["rocks"][wildcards.rock]


def rock_outputs(rock):
    """Everything one rock contributes: `snakemake --cores 2 rock_rock1` re-runs it."""
    calibration = [f"results/calibration/{rock}.json"] if config["calibration"]["enabled"] else []
    return calibration + run_outputs([r.run_id for r in RUNS.values() if r.rock == rock]) + [
        f"results/figures/stress_strain_{rock}.png",
        f"results/figures/sample_{rock}.png",
        f"results/tables/table_{rock}.md",
    ]


def final_outputs():
    tables = ["metrics", "verification", "paper_vs_failcast"]
    return (
        [o for rock in ROCKS for o in rock_outputs(rock)]
        + expand("results/tables/{table}.{ext}", table=tables, ext=["md", "csv"])
        + expand("results/tables/table_{rock}.csv", rock=ROCKS)
        + [
            "results/figures/predicted_vs_actual.png",
            "results/figures/shap.png",
            "results/figures/verification_axial_stress.png",
            "results/figures/verification_time_to_failure_ms.png",
        ]
    )
