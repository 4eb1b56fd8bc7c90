# Shared by the rules: the validated config, the plan of runs, every input
# function and every list of outputs more than one rule takes.
from failcast import config as configuration
from failcast import engine, study, tradeoff
from failcast.quantities import FEATURE_SETS, PROTOCOLS, TARGETS

configuration.validate(config)
RUNS = study.plan(config)
ROCKS = list(config["rocks"])
SPLITS = ["training", "verification"]
BENCHMARK = config["benchmark"]
SWEEP_POINTS = tradeoff.sweep_points(BENCHMARK)


wildcard_constraints:
    run="|".join(RUNS),
    rock="|".join(ROCKS),
    split="|".join(SPLITS),
    target="|".join(TARGETS),
    protocol="|".join(PROTOCOLS),
    features="|".join(FEATURE_SETS),
    point="|".join(SWEEP_POINTS),
    seed=r"\d+",


# ---- runs of the study


def runs_of(split, rock=None):
    return [r.run_id for r in RUNS.values() if r.split == split and rock in (None, r.rock)]


def run_tables(run_ids):
    return expand(rules.simulate.output.table, run=run_ids)


def run_summaries(run_ids):
    return expand(rules.simulate.output.summary, run=run_ids)


def engine_and_calibration(rock):
    """The engine, and the rock's calibration when the study calibrates."""
    inputs = {"engine": rules.engine.output.record}
    if config["calibration"]["enabled"]:
        inputs["calibration"] = rules.calibrate.output.report.format(rock=rock)
    return inputs


def simulated_rock(rock):
    """What a simulation takes from a rock's config: a change reruns only its runs."""
    settings = config["rocks"][rock]
    return {"geometry": settings["geometry"], "micro": settings["micro"]}


def simulation_inputs(wildcards):
    return engine_and_calibration(RUNS[wildcards.run].rock)


def run_spec(wildcards):
    return RUNS[wildcards.run]


def run_rock(wildcards):
    return simulated_rock(RUNS[wildcards.run].rock)


def rock_config(wildcards):
    return config["rocks"][wildcards.rock]


def split_tables(wildcards):
    return run_tables(runs_of(wildcards.split))


def dataset_of(split):
    return rules.dataset.output.table.format(split=split)


# ---- learning


def all_models(wildcards):
    return expand(
        rules.train.output.model,
        features=FEATURE_SETS,
        target=TARGETS,
        protocol=PROTOCOLS,
    )


def explained_model(wildcards):
    """SHAP explains the model of the paper's protocol."""
    return rules.train.output.model.format(
        features=wildcards.features, target=wildcards.target, protocol="random"
    )


def all_explanations(wildcards):
    return expand(rules.shap.output.values, features=FEATURE_SETS, target=TARGETS)


def moving_window_table(wildcards):
    """The run the moving-window figure is drawn from: the first training run."""
    return run_tables(runs_of("training"))[0]


# ---- figures and tables


def rock_training_tables(wildcards):
    return run_tables(runs_of("training", wildcards.rock))


def rock_training_summaries(wildcards):
    return run_summaries(runs_of("training", wildcards.rock))


def training_summaries(wildcards):
    return run_summaries(runs_of("training"))


def first_training_summary(wildcards):
    """The run whose final state the sample figure shows (it writes one, see study.plan)."""
    return rules.simulate.output.summary.format(run=runs_of("training", wildcards.rock)[0])


def rock_outputs(rock):
    """Everything one rock contributes: `snakemake --cores 2 rock_rock1` re-runs it."""
    calibration = (
        [rules.calibrate.output.report.format(rock=rock)]
        if config["calibration"]["enabled"]
        else []
    )
    return (
        calibration
        + run_tables([r.run_id for r in RUNS.values() if r.rock == rock])
        + [
            rules.stress_strain_figure.output.figure.format(rock=rock),
            rules.sample_figure.output.figure.format(rock=rock),
            rules.rock_table.output.table.format(rock=rock),
        ]
    )


def final_outputs():
    return (
        [o for rock in ROCKS for o in rock_outputs(rock)]
        + expand(rules.rock_table.output.csv, rock=ROCKS)
        + list(rules.metrics.output)
        + [o for name, o in rules.verify.output.items() if name != "predictions"]
        + list(rules.failure_definitions.output)
        + list(rules.feature_sets.output)
        + list(rules.transfer.output)
        + list(rules.paper_vs_failcast.output)
        + list(rules.learning_figures.output)
        + list(rules.moving_window_figure.output)
    )


# ---- run time against error (`snakemake --cores 2 tradeoff`)


def sweep_inputs(wildcards):
    return engine_and_calibration(BENCHMARK["rock"])


def sweep_rock(wildcards):
    return simulated_rock(BENCHMARK["rock"])


def sweep_summaries(wildcards):
    # every point on each packing seed, against that seed's reference
    return expand(rules.tradeoff_run.output.summary, point=SWEEP_POINTS, seed=BENCHMARK["seeds"])
