# Shared by the rules: the validated config, the plan of runs, every input
# function and every list of outputs more than one rule takes.
from failcast import config as configuration
from failcast import engine, study, tradeoff
from failcast.calibration import KNOBS
from failcast.quantities import PROTOCOLS, TARGETS

# Snakemake's own YAML reading keeps the last of a key given twice: refuse it
for configfile in workflow.configfiles:
    configuration.read(configfile)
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


# ---- params of the rules: only what a rule uses, normalised (keys sorted,
# defaults filled in by the validation), so that reordered keys, a default
# written out, a display name or the paper's numbers rerun nothing


def simulated_rock(rock):
    """What a simulation takes from a rock's config: a change reruns only its runs."""
    settings = config["rocks"][rock]
    return configuration.normalised({"geometry": settings["geometry"], "micro": settings["micro"]})


def loading_settings():
    return configuration.normalised(config["loading"])


def sample_settings():
    # a geometry override is already part of every rock's geometry
    return configuration.normalised(
        {k: v for k, v in config["sample"].items() if k != "geometry_override"}
    )


def calibration_settings():
    # max_runs only bounds the search (a calibration that finished within it
    # stands); enabled decides whether the rule runs at all
    return configuration.normalised(
        {k: v for k, v in config["calibration"].items() if k not in ("enabled", "max_runs")}
    )


def calibrated_rock(wildcards):
    """What a calibration takes from a rock's config: a changed target reruns this rock only."""
    settings = config["rocks"][wildcards.rock]
    laboratory = {name: settings["laboratory"][name] for name in KNOBS}
    return {**simulated_rock(wildcards.rock), "laboratory": configuration.normalised(laboratory)}


def simulation_inputs(wildcards):
    return engine_and_calibration(RUNS[wildcards.run].rock)


def run_spec(wildcards):
    return configuration.normalised(RUNS[wildcards.run].as_params())


def run_rock(wildcards):
    return simulated_rock(RUNS[wildcards.run].rock)


def rock_config(wildcards):
    return configuration.normalised(config["rocks"][wildcards.rock])


def learning_settings():
    return configuration.normalised(config["learning"])


def split_tables(wildcards):
    return run_tables(runs_of(wildcards.split))


def split_summaries(wildcards):
    return run_summaries(runs_of(wildcards.split))


def dataset_of(split):
    return rules.dataset.output.table.format(split=split)


# ---- learning


def all_models(wildcards):
    return expand(rules.train.output.model, target=TARGETS, protocol=PROTOCOLS)


def explained_model(wildcards):
    """SHAP explains the model of the paper's protocol."""
    return rules.train.output.model.format(target=wildcards.target, protocol="random")


def all_explanations(wildcards):
    return expand(rules.shap.output.values, target=TARGETS)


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
    runs = [r.run_id for r in RUNS.values() if r.rock == rock]
    # both results of every run: a deleted one is made again, even when
    # nothing downstream has to be
    return (
        calibration
        + run_tables(runs)
        + run_summaries(runs)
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
        + [rules.verify.output.table, rules.verify.output.csv]
        + list(rules.paper_vs_failcast.output)
        + list(rules.learning_figures.output)
    )


# ---- run time against error (`snakemake --cores 2 tradeoff`)


def sweep_inputs(wildcards):
    return engine_and_calibration(BENCHMARK["rock"])


def sweep_rock(wildcards):
    return simulated_rock(BENCHMARK["rock"])


def sweep_run_settings(wildcards):
    """What one sweep run takes from the benchmark section."""
    return configuration.normalised({k: BENCHMARK[k] for k in ("rock", "reference")})


def benchmark_settings():
    return configuration.normalised(BENCHMARK)


def sweep_summaries(wildcards):
    # every point on each packing seed, against that seed's reference
    return expand(rules.tradeoff_run.output.summary, point=SWEEP_POINTS, seed=BENCHMARK["seeds"])


def sweep_tables(wildcards):
    return expand(rules.tradeoff_run.output.table, point=SWEEP_POINTS, seed=BENCHMARK["seeds"])
