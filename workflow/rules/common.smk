# Shared by the rules: the validated config, the plan of runs, every input
# function and every list of outputs more than one rule takes.
import sys
from pathlib import Path

import failcast

# first, before the modules below: another checkout's failcast (an editable install
# elsewhere) would run here silently, or lack them
CHECKOUT = Path(workflow.basedir).resolve()
if failcast.REPO_ROOT != CHECKOUT:
    sys.exit(
        f"failcast: this checkout is {CHECKOUT}, but Python imports failcast from "
        f"{failcast.REPO_ROOT}, another checkout's install: run `pip install -e "
        f"{CHECKOUT}`, or set PYTHONPATH={CHECKOUT}/src"
    )

from failcast import config as configuration
from failcast import digests, engine, sample_size, startup, study
from failcast.validation import size_effect, tradeoff
from failcast.calibration_steps import KNOBS
from failcast.calibration import STUDY_REPORT as CALIBRATION_REPORT
from failcast.learning.settings import SEARCH_KEYS
from failcast.quantities import FEATURE_SETS, PROTOCOLS, TARGETS


def drop_a_new_working_directory():
    """The working directory of a refused invocation goes again if it created it (an
    empty --directory, but for Snakemake's log of this invocation)."""
    if workflow.overwrite_workdir is not None:
        startup.remove_if_only(Path.cwd(), set(workflow.logger_manager.get_logfile()))


def refuse_unknown_targets():
    rule_names = [rule.name for rule in workflow.rules if not rule.has_wildcards()]
    if workflow.is_main_process:
        problem = startup.unknown_targets(startup.requested_targets(sys.argv), rule_names)
        with startup.refused("failcast", cleanup=drop_a_new_working_directory):
            if problem:
                raise startup.StartError(problem)


with startup.refused("failcast", cleanup=drop_a_new_working_directory):
    misplaced = startup.working_directory_problem(CHECKOUT, Path.cwd())
    if misplaced:
        raise startup.StartError(misplaced)
    # Snakemake's own YAML reading keeps the last of a key given twice: refuse it
    for configfile in workflow.configfiles:
        configuration.read(configfile)
    configuration.validate(config)
DESIGNS = study.DESIGNS
RUNS = {design: study.plan(config, design) for design in DESIGNS}
ROCKS = list(config["rocks"])
RUN_IDS = sorted({run for plan in RUNS.values() for run in plan})
# the runs that also write their final state (the first training run of each rock,
# in every design: study.plan), and the rest
FINAL_STATE_RUNS = sorted(
    {run for plan in RUNS.values() for run, spec in plan.items() if spec.particle_dumps}
)
PLAIN_RUNS = sorted(set(RUN_IDS) - set(FINAL_STATE_RUNS))
SPLITS = ["training", "verification", study.SHIFT]
TRADEOFF = config["tradeoff"]
VALIDATION = config["validation"]
VALIDATION_SAMPLES = [entry["name"] for entry in VALIDATION["samples"]]
SIZE_EFFECT = config["size_effect"]
SIZE_EFFECT_RUNS = size_effect.planned_runs(SIZE_EFFECT)
SWEEP_POINTS = tradeoff.sweep_points(TRADEOFF, config["loading"]["platen_speed"])


wildcard_constraints:
    design="|".join(DESIGNS),
    run="|".join(RUN_IDS),
    rock="|".join(ROCKS),
    split="|".join(SPLITS),
    target="|".join(TARGETS),
    features="|".join(FEATURE_SETS),
    point="|".join(SWEEP_POINTS),
    seed=r"\d+",
    sample="|".join(VALIDATION_SAMPLES),
    scale=r"\d+(\.\d+)?",


# ---- samples and runs of the study


def packed_sample(rock, seed):
    return rules.pack.output.data.format(rock=rock, seed=seed)


def rock_geometry(wildcards):
    return configuration.normalised(config["rocks"][wildcards.rock]["geometry"])


def study_runs(design):
    """A design's training and verification runs (its shift runs serve `shift` alone)."""
    return [r for r in RUNS[design].values() if r.split != study.SHIFT]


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


def longest_first(wildcards):
    """A rock's jobs' priority: its estimated particle-steps per run, in millions
    (a float: the smoke study's rocks are all below one).  Of the jobs ready, the two
    workers start the longest first, so that they end together."""
    rock_id = wildcards.rock if hasattr(wildcards, "rock") else planned_run(wildcards).rock
    rock = config["rocks"][rock_id]
    geometry = rock["geometry"]
    steps = sample_size.estimated_rock_steps(rock, geometry, config["loading"])
    return sample_size.estimated_particles(geometry) * steps / 1e6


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


def search_settings():
    """Only what a grid search depends on, so that other learning edits keep the searches."""
    return {key: learning_settings()[key] for key in SEARCH_KEYS}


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


def split_event_intervals(wildcards):
    return expand(
        rules.events.output.intervals,
        design=wildcards.design,
        run=runs_of(wildcards.design, wildcards.split),
    )


def dataset_of(split, design=None):
    """The data set of a split: of the rule's own design, or of the one named."""

    def path(wildcards):
        return rules.dataset.output.table.format(design=design or wildcards.design, split=split)

    return path


# ---- learning


# the feature set of the study (rule all), and the sets `snakemake compare` sets beside it
STUDY_SETS = ["paper"]
COMPARED_SETS = list(FEATURE_SETS)


MODEL = "results/{design}/models/{features}/{target}_{protocol}.joblib"


def protocol_models():
    """The train rule's outputs: one model per protocol, made in one job."""
    return {protocol: MODEL.replace("{protocol}", protocol) for protocol in PROTOCOLS}


def models_of(design, feature_sets):
    return expand(
        MODEL,
        design=design,
        features=feature_sets,
        target=TARGETS,
        protocol=PROTOCOLS,
    )


def all_models(wildcards):
    """The study's models: its feature set's, every target and protocol."""
    return models_of(wildcards.design, STUDY_SETS)


def compared_models(wildcards):
    return models_of(wildcards.design, COMPARED_SETS)


def evaluation_protocols(wildcards):
    """Held-out packings only where the design packs a sample per run."""
    protocols = ["verification", "held-out runs", "leave one rock out"]
    return protocols + (["held-out packings"] if wildcards.design == "generalise" else [])


def explained_model(wildcards):
    """SHAP explains the model of the paper's protocol."""
    return MODEL.format(
        design=wildcards.design,
        features=wildcards.features,
        target=wildcards.target,
        protocol="random",
    )


def explanations_of(feature_sets):
    def paths(wildcards):
        return expand(
            rules.shap.output.values, design=wildcards.design, features=feature_sets, target=TARGETS
        )

    return paths


def moving_window_table(wildcards):
    """The run the moving-window figure is drawn from: the first training run."""
    return run_tables(wildcards.design, runs_of(wildcards.design, "training"))[0]


# ---- figures and tables


def rock_training_tables(wildcards):
    return run_tables(wildcards.design, runs_of(wildcards.design, "training", wildcards.rock))


def rock_run_tables(wildcards):
    """Every run of the rock, training and verification."""
    runs = study_runs(wildcards.design)
    return run_tables(wildcards.design, [r.run_id for r in runs if r.rock == wildcards.rock])


def rock_names():
    return {rock_id: rock["name"] for rock_id, rock in config["rocks"].items()}


def rock_name(wildcards):
    return config["rocks"][wildcards.rock]["name"]


def training_run_count(wildcards):
    return len(runs_of(wildcards.design, "training"))


def rock_training_summaries(wildcards):
    return run_summaries(wildcards.design, runs_of(wildcards.design, "training", wildcards.rock))


def training_summaries(wildcards):
    return run_summaries(wildcards.design, runs_of(wildcards.design, "training"))


def first_training_final_state(wildcards):
    """The run whose final state the sample figure shows (it writes one, see study.plan)."""
    first = runs_of(wildcards.design, "training", wildcards.rock)[0]
    return rules.simulate_with_final_state.output.final_state.format(
        design=wildcards.design, run=first
    )


def rock_outputs(rock, design="paper"):
    """Everything one rock contributes: `snakemake --cores 2 rock_rock1` re-runs it."""
    calibration = (
        [rules.calibrate.output.report.format(rock=rock)]
        if config["calibration"]["enabled"]
        else []
    )
    per_rock = [
        rules.stress_strain_figure.output.figure,
        rules.feature_curves_figure.output.figure,
        rules.sample_figure.output.figure,
        *rules.rock_table.output,
    ]
    runs = [r.run_id for r in study_runs(design) if r.rock == rock]
    # both results of every run: a deleted one is made again, even when
    # nothing downstream has to be
    return (
        calibration
        + run_tables(design, runs)
        + run_summaries(design, runs)
        + [path.format(design=design, rock=rock) for path in per_rock]
        + rock_event_outputs(rock, design)  # events.smk
    )


def compared_outputs(design):
    """What `snakemake --cores 2 compare` sets beside the study: the other feature sets,
    the definitions of failure, transfer across rocks, every kind of cross validation."""
    compared = [
        rules.compare_scores.output,
        [o for name, o in rules.compare_evaluate.output.items() if name != "predictions"],
        rules.feature_sets.output,
        rules.failure_definitions.output,
        rules.transfer.output,
    ]
    return [path.format(design=design) for outputs in compared for path in outputs]


def final_outputs(design):
    """Everything the study makes under one design (the paper's is the default target)."""
    learned = [
        rules.metrics.output,
        [o for name, o in rules.verify.output.items() if name != "predictions"],
        rules.paper_vs_failcast.output,
        rules.learning_figures.output,
        rules.moving_window_figure.output,
        rules.environment.output,
        [o for name, o in rules.evaluate.output.items() if name != "predictions"],
    ]
    verification_figures = expand(
        list(rules.verification_figures.output), design=design, rock=ROCKS
    )
    return (
        [o for rock in ROCKS for o in rock_outputs(rock, design)]
        + [path.format(design=design) for outputs in learned for path in outputs]
        + verification_figures
    )


def summary_inputs(wildcards, design="paper"):
    """The tables SUMMARY.md is made from, and every output it links to."""
    return {
        "metrics": rules.metrics.output.csv.format(design=design),
        "verification": rules.verify.output.csv.format(design=design),
        "rock_tables": [rules.rock_table.output.csv.format(design=design, rock=r) for r in ROCKS],
        "environment": rules.environment.output.record.format(design=design),
        "skill": rules.evaluate.output.skill_csv.format(design=design),
        "outputs": final_outputs(design),
    }


def summarised_rocks():
    """What the summary shows of each rock: its name and the paper's number for it."""
    return configuration.normalised(
        {
            rock_id: {
                "name": rock["name"],
                "paper": {"number": rock.get("paper", {}).get("number")},
            }
            for rock_id, rock in config["rocks"].items()
        }
    )


# ---- run time against error (`snakemake --cores 2 tradeoff`)


def sweep_inputs(wildcards):
    return engine_and_calibration(TRADEOFF["rock"])


def sweep_rock(wildcards):
    return simulated_rock(TRADEOFF["rock"])


def design_comparison_inputs(wildcards):
    return {
        "metrics": expand(rules.metrics.output.csv, design=DESIGNS),
        "verification": expand(rules.verify.output.csv, design=DESIGNS),
        "summaries": [
            s
            for design in DESIGNS
            for s in run_summaries(design, [r.run_id for r in study_runs(design)])
        ],
    }


def sweep_run_settings(wildcards):
    """What one sweep run takes from the tradeoff section."""
    return configuration.normalised({k: TRADEOFF[k] for k in ("rock", "reference")})


def tradeoff_settings():
    return configuration.normalised(TRADEOFF)


def sweep_summaries(wildcards):
    # every point on each packing seed, against that seed's references (the
    # converged one and one per other platen speed)
    return expand(rules.tradeoff_run.output.summary, point=SWEEP_POINTS, seed=TRADEOFF["seeds"])


def sweep_tables(wildcards):
    return expand(rules.tradeoff_run.output.table, point=SWEEP_POINTS, seed=TRADEOFF["seeds"])


# ---- ESyS-Particle side by side (`snakemake --cores 2 esys_validation`)


def validation_inputs(wildcards):
    """The engine, and the rock's calibration when the validation takes calibrated micro-parameters."""
    return engine_and_calibration(VALIDATION["rock"], calibrated=not VALIDATION["paper_micro"])


def validation_settings():
    return configuration.normalised(VALIDATION)


def validation_tables(wildcards):
    return expand(rules.esys_validation_sample.output.table, sample=VALIDATION_SAMPLES)


def switches_inputs(wildcards):
    """The engine, and the validation of the first sample, whose packing and ESyS run
    the switch table takes."""
    return {
        "engine": rules.engine.output.record,
        "validated": rules.esys_validation_sample.output.summary.format(
            sample=VALIDATION_SAMPLES[0]
        ),
    }


# ---- the size-effect target (failcast.validation.size_effect)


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


# ---- acoustic-emission events and their figures (events.smk)


def event_settings():
    return configuration.normalised(config["events"])


def run_laboratory_modulus(wildcards):
    """The middle of the run's rock's laboratory E (Pa): the events' time window."""
    rock = config["rocks"][RUNS[wildcards.design][wildcards.run].rock]
    return sum(rock["laboratory"]["youngs_modulus"]) / 2


def event_inputs(wildcards):
    """A run's break catalogue and checkpoints, its summary (E, density) and its packing."""
    run = {"design": wildcards.design, "run": wildcards.run}
    return {
        "breaks": rules.simulate.output.breaks.format(**run),
        "checkpoints": rules.simulate.output.table.format(**run),
        "summary": rules.simulate.output.summary.format(**run),
        "sample": simulation_inputs(wildcards)["sample"],
    }


def rock_training_outputs(output):
    """An output of the rock's training runs: ``output`` (a rule's path) per run."""

    def paths(wildcards):
        runs = runs_of(wildcards.design, "training", wildcards.rock)
        return expand(output, design=wildcards.design, run=runs)

    return paths


def first_training_run(output):
    """An output of the rock's first training run, the one the sample figure shows."""

    def path(wildcards):
        first = runs_of(wildcards.design, "training", wildcards.rock)[0]
        return output.format(design=wildcards.design, run=first)

    return path


def rock_event_outputs(rock, design):
    """The events of every run of the rock (training and verification), and its three
    figures."""
    runs = [r.run_id for r in study_runs(design) if r.rock == rock]
    figures = [
        rules.crack_map_figure.output.figure,
        rules.seismicity_figure.output.figure,
        rules.magnitude_figure.output.figure,
    ]
    return (
        expand(rules.events.output.events, design=design, run=runs)
        + expand(rules.events.output.intervals, design=design, run=runs)
        + [path.format(design=design, rock=rock) for path in figures]
    )
