# Shared by the rules: the validated config, the plan of runs, every input
# function and every list of outputs more than one rule takes.
from failcast import config as configuration
from failcast import engine, size_effect, study, tradeoff
from failcast.calibration import KNOBS
from failcast.quantities import FEATURE_SETS, PROTOCOLS, TARGETS

# Snakemake's own YAML reading keeps the last of a key given twice: refuse it
for configfile in workflow.configfiles:
    configuration.read(configfile)
configuration.validate(config)
DESIGNS = study.DESIGNS
RUNS = {design: study.plan(config, design) for design in DESIGNS}
ROCKS = list(config["rocks"])
RUN_IDS = sorted({run for plan in RUNS.values() for run in plan})
SPLITS = ["training", "verification"]
BENCHMARK = config["benchmark"]
VALIDATION = config["validation"]
SIZE_EFFECT = config["size_effect"]
SIZE_EFFECT_RUNS = size_effect.planned_runs(SIZE_EFFECT)
SWEEP_POINTS = tradeoff.sweep_points(BENCHMARK, config["loading"]["platen_speed"])


wildcard_constraints:
    design="|".join(DESIGNS),
    run="|".join(RUN_IDS),
    rock="|".join(ROCKS),
    split="|".join(SPLITS),
    target="|".join(TARGETS),
    protocol="|".join(PROTOCOLS),
    features="|".join(FEATURE_SETS),
    point="|".join(SWEEP_POINTS),
    seed=r"\d+",
    scale=r"\d+(\.\d+)?",


# ---- samples and runs of the study


def packed_sample(rock, seed):
    return rules.pack.output.data.format(rock=rock, seed=seed)


def rock_geometry(wildcards):
    return configuration.normalised(config["rocks"][wildcards.rock]["geometry"])


def runs_of(design, split, rock=None):
    return [r.run_id for r in RUNS[design].values() if r.split == split and rock in (None, r.rock)]


def run_tables(design, run_ids):
    return expand(rules.simulate.output.table, design=design, run=run_ids)


def run_summaries(design, run_ids):
    return expand(rules.simulate.output.summary, design=design, run=run_ids)


def engine_and_calibration(rock, calibrated=config["calibration"]["enabled"]):
    """The engine, and the rock's calibration when the study calibrates (or ``calibrated`` says)."""
    inputs = {"engine": rules.engine.output.record}
    if calibrated:
        inputs["calibration"] = rules.calibrate.output.report.format(rock=rock)
    return inputs


def calibration_inputs(wildcards):
    """The engine and the packing the rock's runs of the paper design share."""
    return {
        "engine": rules.engine.output.record,
        "sample": packed_sample(wildcards.rock, config["sample"]["seed"]),
    }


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


def planned_run(wildcards):
    return RUNS[wildcards.design][wildcards.run]


def simulation_inputs(wildcards):
    spec = planned_run(wildcards)
    return {**engine_and_calibration(spec.rock), "sample": packed_sample(spec.rock, spec.seed)}


def run_spec(wildcards):
    return configuration.normalised(planned_run(wildcards).as_params())


def run_rock(wildcards):
    return simulated_rock(planned_run(wildcards).rock)


def rock_config(wildcards):
    return configuration.normalised(config["rocks"][wildcards.rock])


def learning_settings():
    return configuration.normalised(config["learning"])


def rock_descriptor_settings():
    """What the data set takes from each rock: its laboratory E and UCS ranges."""
    return configuration.normalised(
        {
            rock_id: {"laboratory": {k: rock["laboratory"][k] for k in ("youngs_modulus", "ucs")}}
            for rock_id, rock in config["rocks"].items()
        }
    )


def split_tables(wildcards):
    return run_tables(wildcards.design, runs_of(wildcards.design, wildcards.split))


def split_summaries(wildcards):
    return run_summaries(wildcards.design, runs_of(wildcards.design, wildcards.split))


def dataset_of(split, design=None):
    """The data set of a split: of the rule's own design, or of the one named."""

    def path(wildcards):
        return rules.dataset.output.table.format(design=design or wildcards.design, split=split)

    return path


# ---- learning


def all_models(wildcards):
    return expand(
        rules.train.output.model,
        design=wildcards.design,
        features=FEATURE_SETS,
        target=TARGETS,
        protocol=PROTOCOLS,
    )


def explained_model(wildcards):
    """SHAP explains the model of the paper's protocol."""
    return rules.train.output.model.format(
        design=wildcards.design,
        features=wildcards.features,
        target=wildcards.target,
        protocol="random",
    )


def all_explanations(wildcards):
    return expand(
        rules.shap.output.values, design=wildcards.design, features=FEATURE_SETS, target=TARGETS
    )


def moving_window_table(wildcards):
    """The run the moving-window figure is drawn from: the first training run."""
    return run_tables(wildcards.design, runs_of(wildcards.design, "training"))[0]


# ---- figures and tables


def rock_training_tables(wildcards):
    return run_tables(wildcards.design, runs_of(wildcards.design, "training", wildcards.rock))


def rock_training_summaries(wildcards):
    return run_summaries(wildcards.design, runs_of(wildcards.design, "training", wildcards.rock))


def training_summaries(wildcards):
    return run_summaries(wildcards.design, runs_of(wildcards.design, "training"))


def first_training_summary(wildcards):
    """The run whose final state the sample figure shows (it writes one, see study.plan)."""
    first = runs_of(wildcards.design, "training", wildcards.rock)[0]
    return rules.simulate.output.summary.format(design=wildcards.design, run=first)


def rock_outputs(rock, design="paper"):
    """Everything one rock contributes: `snakemake --cores 2 rock_rock1` re-runs it."""
    calibration = (
        [rules.calibrate.output.report.format(rock=rock)]
        if config["calibration"]["enabled"]
        else []
    )
    per_rock = [
        rules.stress_strain_figure.output.figure,
        rules.sample_figure.output.figure,
        rules.rock_table.output.table,
        rules.rock_table.output.csv,
    ]
    runs = [r.run_id for r in RUNS[design].values() if r.rock == rock]
    # both results of every run: a deleted one is made again, even when
    # nothing downstream has to be
    return (
        calibration
        + run_tables(design, runs)
        + run_summaries(design, runs)
        + [path.format(design=design, rock=rock) for path in per_rock]
    )


def final_outputs(design):
    """Everything the study makes under one design (the paper's is the default target)."""
    learned = [
        rules.metrics.output,
        [o for name, o in rules.verify.output.items() if name != "predictions"],
        rules.failure_definitions.output,
        rules.feature_sets.output,
        rules.transfer.output,
        rules.paper_vs_failcast.output,
        rules.learning_figures.output,
        rules.moving_window_figure.output,
    ]
    return [o for rock in ROCKS for o in rock_outputs(rock, design)] + [
        path.format(design=design) for outputs in learned for path in outputs
    ]


# ---- run time against error (`snakemake --cores 2 tradeoff`)


def sweep_inputs(wildcards):
    return engine_and_calibration(BENCHMARK["rock"])


def sweep_rock(wildcards):
    return simulated_rock(BENCHMARK["rock"])


def design_comparison_inputs(wildcards):
    return {
        "metrics": expand(rules.metrics.output.csv, design=DESIGNS),
        "verification": expand(rules.verify.output.csv, design=DESIGNS),
        "summaries": [s for design in DESIGNS for s in run_summaries(design, list(RUNS[design]))],
    }


def sweep_run_settings(wildcards):
    """What one sweep run takes from the benchmark section."""
    return configuration.normalised({k: BENCHMARK[k] for k in ("rock", "reference")})


def benchmark_settings():
    return configuration.normalised(BENCHMARK)


def sweep_summaries(wildcards):
    # every point on each packing seed, against that seed's references (the
    # converged one and one per other platen speed)
    return expand(rules.tradeoff_run.output.summary, point=SWEEP_POINTS, seed=BENCHMARK["seeds"])


def sweep_tables(wildcards):
    return expand(rules.tradeoff_run.output.table, point=SWEEP_POINTS, seed=BENCHMARK["seeds"])


# ---- ESyS-Particle side by side (`snakemake --cores 2 esys_validation`)


def validation_inputs(wildcards):
    """The engine, and the rock's calibration when the validation takes calibrated micro-parameters."""
    return engine_and_calibration(VALIDATION["rock"], calibrated=not VALIDATION["paper_micro"])


def validation_settings():
    return configuration.normalised(VALIDATION)


# ---- the size-effect target (failcast.size_effect)


def size_effect_geometry(wildcards):
    geometry = config["rocks"][SIZE_EFFECT["rock"]]["geometry"]
    return configuration.normalised(size_effect.scaled_geometry(geometry, float(wildcards.scale)))


def size_effect_run_inputs(wildcards):
    return {
        **engine_and_calibration(SIZE_EFFECT["rock"]),
        "sample": rules.size_effect_pack.output.data.format(**wildcards),
    }


def size_effect_outputs(pattern):
    return [pattern.format(scale=scale, seed=seed) for scale, seed in SIZE_EFFECT_RUNS]
