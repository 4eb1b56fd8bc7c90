"""What each workflow rule does, as plain functions (the scripts only unpack Snakemake)."""

from __future__ import annotations

import json
from pathlib import Path
from statistics import fmean

import pandas as pd

from failcast import config as configuration
from failcast import engine
from failcast.atomic import staged, write_text
from failcast.simulation import run_compression
from failcast.study import RunSpec


def record_engine(output: str, jobs: int) -> None:
    binary = engine.build(jobs=jobs)
    record = {"binary": str(binary), "key": engine.build_key(), "version": engine.version(binary)}
    write_text(Path(output), json.dumps(record, indent=2) + "\n")


def _engine_binary(engine_record: str) -> str:
    return json.loads(Path(engine_record).read_text())["binary"]


def _one_rock_config(rock_id: str, rock: dict, sample: dict, loading: dict) -> dict:
    """A config holding just the rules' pieces, for the config module's builders."""
    return {"rocks": {rock_id: rock}, "sample": sample, "loading": loading}


def _base_micro(calibration: str | None, rock: dict) -> dict:
    """The rock's calibrated micro-parameters, or the config's when not calibrated."""
    return json.loads(Path(calibration).read_text())["micro"] if calibration else rock["micro"]


def simulate_run(engine_record: str, calibration: str | None, spec: RunSpec, rock: dict,
                 sample: dict, loading: dict, table: str, *, ranks: int, launcher: str) -> None:
    """One run of the plan, around the rock's calibrated micro-parameters if given."""
    settings = _one_rock_config(spec.rock, rock, sample, loading)
    micro = spec.micro(_base_micro(calibration, rock))
    run_compression(
        Path(table).parent,
        configuration.sample_of(settings, spec.rock, seed=spec.seed),
        configuration.micro_of(settings, spec.rock, **micro),
        configuration.loading_of(settings, particle_dumps=spec.particle_dumps),
        ranks=ranks, launcher=launcher, binary=_engine_binary(engine_record),
        labels={"run": spec.run_id, "rock": spec.rock, "split": spec.split, "kind": spec.kind})


def calibrate_rock(engine_record: str, rock_id: str, rock: dict, calibration: dict, sample: dict,
                   loading: dict, output: str) -> None:
    """Calibrate from the config's micro-parameters; the report lands beside the output."""
    from failcast.calibration import Targets, calibrate

    settings = _one_rock_config(rock_id, rock, sample, loading)
    targets = Targets.middle_of(rock["laboratory"],
                                relative_tolerance=calibration["relative_tolerance"],
                                poisson_tolerance=calibration["poisson_tolerance"],
                                poisson=calibration["poisson"])
    report = calibrate(Path(output).with_suffix(""), configuration.sample_of(settings, rock_id),
                       configuration.micro_of(settings, rock_id), configuration.loading_of(settings),
                       targets, max_runs=calibration["max_runs"],
                       binary=_engine_binary(engine_record))
    write_text(Path(output), json.dumps(report, indent=2) + "\n")


def build_dataset(tables: list[str], output: str) -> None:
    """One row per checkpoint of every run, labelled with run, rock and split."""
    parts = []
    for table in tables:
        summary = json.loads((Path(table).parent / "macro.json").read_text())
        labels = {key: summary[key] for key in ("run", "rock", "split", "kind")}
        parts.append(pd.read_parquet(table).assign(**labels))
    _write_parquet(pd.concat(parts, ignore_index=True), output)


def _write_parquet(frame: pd.DataFrame, output: str) -> None:
    with staged(output) as scratch:
        frame.to_parquet(scratch, index=False)


def learning_settings(settings: dict, threads: int = 1) -> "learning.LearningSettings":
    from failcast import learning

    return learning.LearningSettings(**settings, n_jobs=threads)


def train_model(dataset: str, target: str, protocol: str, settings: dict, threads: int,
                output: str) -> None:
    from failcast import learning

    model = learning.train_and_score(learning.add_targets(pd.read_parquet(dataset)), target,
                                     protocol, learning_settings(settings, threads))
    learning.save_model(model, output)


def explain_model(model_path: str, dataset: str, output: str) -> None:
    import joblib

    from failcast import learning

    model = learning.load_model(model_path)
    values, rows = learning.shap_values(model, pd.read_parquet(dataset))
    with staged(output) as scratch:
        joblib.dump({"target": model.target, "values": values, "rows": rows}, scratch)


def _load_models(paths: list[str]) -> dict:
    from failcast import learning

    models: dict = {}
    for path in paths:
        model = learning.load_model(path)
        models.setdefault(model.target, {})[model.protocol] = model
    return models


def metrics_tables(model_paths: list[str], markdown: str, csv: str) -> None:
    from failcast import learning, tables

    table = learning.metrics_table(_load_models(model_paths))
    tables.write_table(table, markdown, csv, "Test metrics: paper's random split vs split by run")


def verify_models(model_paths: list[str], dataset: str, predictions: str, markdown: str,
                  csv: str) -> None:
    from failcast import learning, tables

    models = _load_models(model_paths)
    verification = pd.read_parquet(dataset)
    _write_parquet(learning.add_predictions(models, verification), predictions)
    tables.write_table(learning.verify(models, verification), markdown, csv,
                       "Verification runs: models trained on the 40 training runs")


def stress_strain(tables: list[str], output: str, title: str) -> None:
    from failcast import figures

    curves = {Path(t).parent.name: pd.read_parquet(t) for t in tables}
    figures.stress_strain_figure(curves, output, title)


def sample_figure(summary: str, output: str, title: str) -> None:
    from failcast.views import sample_views

    folder = Path(summary).parent
    sample_views(folder / "sample.data", folder / "final.data", Path(output), title)


def rock_table(summaries: list[str], rock: dict, markdown: str, csv: str) -> None:
    from failcast import tables

    loaded = [json.loads(Path(s).read_text()) for s in summaries]
    tables.write_table(tables.rock_table(rock, loaded), markdown, csv, rock["name"])


def learning_figures(model_paths: list[str], shap_paths: list[str], predictions: str,
                     outputs: dict) -> None:
    import joblib

    from failcast import figures

    models = _load_models(model_paths)
    figures.predicted_vs_actual_figure(models, outputs["predicted"])
    explained = {d["target"]: (d["values"], d["rows"]) for d in map(joblib.load, shap_paths)}
    figures.shap_figure(explained, outputs["shap"])
    predicted = pd.read_parquet(predictions)
    figures.verification_figure(predicted, "axial_stress", outputs["verification_as"])
    figures.verification_figure(predicted, "time_to_failure_ms", outputs["verification_ttf"])


def paper_vs_failcast(metrics_csv: str, verification_csv: str, summaries: list[str],
                      config: dict, markdown: str, csv: str) -> None:
    from failcast import tables

    table = tables.paper_vs_failcast(pd.read_csv(metrics_csv), pd.read_csv(verification_csv),
                                     [json.loads(Path(s).read_text()) for s in summaries], config)
    tables.write_table(table, markdown, csv, "The paper's numbers beside failcast's")


def benchmark_point(engine_record: str, calibration: str | None, point: str, seed: int,
                    benchmark: dict, rock: dict, sample: dict, loading: dict, table: str) -> None:
    """The reference run, or the study's settings with one knob changed, on
    the packing of ``seed``."""
    from failcast import tradeoff

    rock_id = benchmark["rock"]
    settings = _one_rock_config(rock_id, rock, sample, loading)
    base = _base_micro(calibration, rock)
    study_sample = configuration.sample_of(settings, rock_id, seed=seed)
    study_loading = configuration.loading_of(settings)
    if point == "reference":
        run_sample, run_loading = study_sample, configuration.loading_of(settings, **benchmark["reference"])
    elif point == "study":
        run_sample, run_loading = study_sample, study_loading
    else:
        knob, value = point.split("__")
        run_sample, run_loading = tradeoff.point_settings(study_sample, study_loading, knob,
                                                          float(value))
    run_compression(Path(table).parent, run_sample, configuration.micro_of(settings, rock_id, **base),
                    run_loading, binary=_engine_binary(engine_record),
                    labels={"run": f"{point}_seed{seed}", "rock": rock_id})


def benchmark_summary(summaries: list[str], training: str, verification: str, benchmark: dict,
                      loading: dict, outputs: dict) -> None:
    from failcast import tables, tradeoff

    # results/benchmark/runs/<point>/seed<N>/macro.json
    by_point: dict[str, dict[str, tuple[dict, pd.DataFrame]]] = {}
    for s in summaries:
        folder = Path(s).parent
        by_point.setdefault(folder.parent.name, {})[folder.name] = (
            json.loads(Path(s).read_text()), pd.read_parquet(folder / "checkpoints.parquet"))
    references = by_point.pop("reference")
    study_runs = by_point.pop("study")

    def errors_over_seeds(runs: dict[str, tuple[dict, pd.DataFrame]]) -> dict:
        return tradeoff.over_seeds([
            tradeoff.compare(summary, references[seed][0], checkpoints, references[seed][1],
                             study_wall_time=study_runs[seed][0]["wall_time"])
            for seed, (summary, checkpoints) in runs.items()])

    study = errors_over_seeds(study_runs)
    rows = []
    for point, runs in by_point.items():
        knob, value = point.split("__")
        rows.append({"knob": knob, "value": float(value), "study_setting": False,
                     **errors_over_seeds(runs)})
    study_loading = configuration.loading_of({"loading": loading})
    for knob in benchmark["knobs"]:  # the study's own value of every knob: one shared run
        value = getattr(study_loading, knob, 1.0)  # radius_scale 1: the sample as configured
        rows.append({"knob": knob, "value": float(value), "study_setting": True, **study})
    table = pd.DataFrame(rows).sort_values(["knob", "value"]).reset_index(drop=True)
    reference_seconds = fmean([summary["wall_time"] for summary, _ in references.values()])
    reference_steps = fmean([summary["steps"] for summary, _ in references.values()])
    tables.write_table(table, outputs["table"], outputs["csv"],
                       f"Run time against error, {benchmark['rock']}, mean over packing seeds "
                       f"{', '.join(sorted(references))} (reference: {reference_seconds:.1f} s, "
                       f"{reference_steps:.0f} steps)")
    tradeoff.pareto_figure(table, outputs["pareto"], benchmark["tolerance"])
    recommended = tradeoff.recommend(table, benchmark["tolerance"])
    write_text(Path(outputs["recommended"]), json.dumps(
        {"tolerance": benchmark["tolerance"], "recommended": recommended,
         "study_uses": {k: getattr(study_loading, k, 1.0) for k in recommended}},
        indent=2, default=float) + "\n")
    curve = tradeoff.learning_curve(pd.read_parquet(training), pd.read_parquet(verification),
                                    benchmark["runs_per_rock"], benchmark["checkpoint_strides"])
    tables.write_table(curve, outputs["curve"], outputs["curve_csv"],
                       "Verification R² against training runs per rock and checkpoint stride")
