"""The whole study through Snakemake on the smoke profile (tiny samples, every rule).

One smoke run in a scratch working directory feeds all tests here: every
table and figure exists, datasets have the schema, metrics are finite, the
verification covers all eight tests, a second invocation has nothing to do,
edits that change no run (reordered keys, defaults written out, a display
name, dropping a rock) schedule no simulation or calibration, a missing or
damaged run output is found, an interrupted run resumes without recomputing
finished runs, and the run-time-against-error target writes its
table, plot and recommendation.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import time
from importlib.metadata import version
from pathlib import Path

import pandas as pd
import pytest
import yaml

from failcast.dataset import ROCK_DESCRIPTORS
from failcast.quantities import FEATURE_SETS
from failcast.validation.tradeoff import recommend
from smoke_outputs import DESIGNS, REPO, assert_every_output_written, smoke_config, snakemake


def test_every_table_and_figure_is_written(smoke):
    assert_every_output_written(smoke)


@pytest.mark.parametrize("design", DESIGNS)
def test_each_design_records_the_engine_and_packages_it_ran_with(smoke, design):
    record = json.loads((smoke / f"results/{design}/environment.json").read_text())
    engine = json.loads((smoke / "results/engine/liggghts.json").read_text())
    assert record["engine"]["key"] == engine["key"]
    assert record["engine"]["version"] == engine["version"]
    assert f"failcast-{record['failcast']}-" in record["engine"]["version"]
    assert f"snakemake=={version('snakemake')}" in record["packages"]
    assert record["platform"]["cpus"] >= 1


@pytest.mark.parametrize("design", DESIGNS)
def test_datasets_have_the_schema(smoke, design):
    smoke_config = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    runs_per_rock = smoke_config["study"]["training_runs"]
    training = pd.read_parquet(smoke / f"results/{design}/dataset/training.parquet")
    verification = pd.read_parquet(smoke / f"results/{design}/dataset/verification.parquet")
    for table in (training, verification):
        for column in [
            "run",
            "rock",
            "split",
            "design",
            "step",
            "time",
            "strain",
            "stress",
            "time_to_failure",
            "failure_time",
            *FEATURE_SETS["memory"],
            *ROCK_DESCRIPTORS,
        ]:
            assert column in table.columns
        assert table[FEATURE_SETS["memory"]].notna().all().all()
        assert set(table.design) == {design}
    assert training.run.nunique() == 4 * runs_per_rock
    assert set(training.split) == {"training"} and set(verification.split) == {"verification"}
    assert not set(training.run) & set(verification.run)


@pytest.mark.parametrize("design", DESIGNS)
def test_every_run_s_catalogue_holds_each_bond_broken_by_its_stop_once(smoke, design):
    runs = sorted((smoke / f"results/{design}/runs").glob("*/macro.json"))
    assert len(runs) == 24
    for summary in runs:
        folder = summary.parent
        breaks = pd.read_parquet(folder / "breaks.parquet")
        checkpoints = pd.read_parquet(folder / "checkpoints.parquet")
        assert len(breaks) == checkpoints["broken_bonds"].iloc[-1] > 0, folder.name
        assert not breaks.duplicated(["tag_a", "tag_b"]).any()
        events = pd.read_parquet(folder / "events.parquet")
        assert events["breaks"].sum() == len(breaks)
        intervals = pd.read_parquet(folder / "event_intervals.parquet")
        assert list(intervals["step"]) == list(checkpoints["step"])


def test_the_paper_design_shares_one_sample_per_rock_and_generalise_packs_per_run(smoke):
    for design, shared in (("paper", True), ("generalise", False)):
        samples: dict[str, list[bytes]] = {}
        for summary in (smoke / f"results/{design}/runs").glob("*/macro.json"):
            rock = json.loads(summary.read_text())["rock"]
            samples.setdefault(rock, []).append((summary.parent / "sample.data").read_bytes())
        assert len(samples) == 4
        for rock, files in samples.items():
            distinct = len(set(files))
            assert distinct == (1 if shared else len(files)), (design, rock, distinct)


@pytest.mark.parametrize("design", DESIGNS)
def test_metrics_are_finite_and_verification_covers_all_eight_tests(smoke, design):
    tables = smoke / f"results/{design}/tables"
    metrics = pd.read_csv(tables / "metrics.csv")
    assert set(zip(metrics.features, metrics.target, metrics.protocol)) == {
        ("paper", t, p)
        for t in ("axial_stress", "time_to_failure_ms")
        for p in ("random", "grouped")
    }
    assert metrics.filter(regex="^test_").notna().all().all()
    smoke_config = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    assert (metrics.repeats == smoke_config["learning"]["repeats"]).all()
    # the grouped protocol never shares a run between training and test set
    assert (metrics[metrics.protocol == "grouped"].shared_runs == 0).all()
    verification = pd.read_csv(tables / "verification.csv")
    assert set(verification.run) == {f"rock{r}_test{k}" for r in range(1, 5) for k in (1, 2)}
    assert verification[["r2", "mae", "mse", "coverage"]].notna().all().all()
    assert len(verification) == 8 * 2 * 2 * 2  # runs, targets, protocols, spans
    # the paper's names of the eight tests reach the side-by-side table
    paper = pd.read_csv(tables / "paper_vs_failcast.csv")
    named = paper[paper.section == "3.5 verification R² (until failure)"]
    assert len(named) == 16 and (named["failcast (random split)"].astype(str) != "").all()
    intervals = pd.read_csv(tables / "intervals.csv")
    assert intervals.coverage.between(0, 1).all() and (intervals.half_width > 0).all()


def test_the_comparisons_set_every_feature_set_and_choice_side_by_side(smoke):
    compared = smoke / "results/paper/compare"
    metrics = pd.read_csv(compared / "metrics.csv")
    assert set(metrics.features) == set(FEATURE_SETS)
    cv = pd.read_csv(compared / "cross_validation.csv")
    assert set(cv["cross validation"]) == {"kfold_shuffled", "kfold_unshuffled", "group_kfold"}
    definitions = pd.read_csv(compared / "failure_definitions.csv")
    assert {"peak", "stress_below_80", "most_breaks"} <= set(definitions.definition)
    shap = pd.read_csv(compared / "shap.csv")
    assert set(shap[shap.feature == "vz_std"].axis) == {"axial"}
    assert set(shap.features) == set(FEATURE_SETS)
    transfer = pd.read_csv(compared / "transfer.csv")
    assert {"pooled", "pooled + rock descriptors", "per rock"} == set(transfer.variant)
    assert {"absolute", "dimensionless"} == set(transfer.targets)


def test_the_design_comparison_has_both_designs_side_by_side(smoke):
    table = pd.read_csv(smoke / "results/tables/designs.csv")
    assert {"paper", "generalise"} <= set(table.columns)
    assert table[["paper", "generalise"]].notna().all().all()


def test_a_second_invocation_has_nothing_to_do(smoke):
    again = snakemake(smoke, "--dry-run", "all", "generalise", "compare")
    assert again.returncode == 0
    assert "Nothing to be done" in again.stdout + again.stderr


def scheduled(workdir: Path, config: dict, tmp_path: Path) -> dict[str, int]:
    """Rule -> jobs a dry run on ``config`` (keys in the order given) would run."""
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    dry = snakemake(workdir, "--configfile", str(path), "--dry-run")
    assert dry.returncode == 0, dry.stderr[-3000:]
    rules = re.findall(r"^(?:local)?rule (\w+):$", dry.stdout + dry.stderr, flags=re.MULTILINE)
    return {rule: rules.count(rule) for rule in set(rules)}


def reordered(config: dict) -> dict:
    for section in ("loading", "calibration"):
        config[section] = dict(reversed(list(config[section].items())))
    return config


def defaults_written_out(config: dict) -> dict:
    config["loading"].update(max_steps=400000, min_stop_strain=0.0, friction=0.6)
    config["rocks"]["rock1"]["micro"]["radius_multiplier"] = 1.0
    return config


def display_edits(config: dict) -> dict:
    config["rocks"]["rock1"]["name"] = "Sandstone 1, renamed"
    config["rocks"]["rock1"]["paper"]["computational_time"] = 300.0
    config["calibration"]["max_runs"] += 3
    return config


def first_rock_dropped(config: dict) -> dict:
    del config["rocks"]["rock1"]
    config["tradeoff"]["rock"] = "rock2"
    config["validation"] = {"rock": "rock2"}
    config["size_effect"]["rock"] = "rock2"
    return config


@pytest.mark.parametrize(
    "edit", [reordered, defaults_written_out, display_edits, first_rock_dropped]
)
def test_an_edit_that_changes_no_run_reruns_no_simulation(smoke, tmp_path, edit):
    jobs = scheduled(smoke, edit(smoke_config()), tmp_path)
    assert not {"simulate", "simulate_with_final_state", "calibrate"} & set(jobs), jobs


def test_a_changed_draw_reruns_the_simulations(smoke, tmp_path):
    config = smoke_config()
    # moves every paper-design run's draws, but no calibration
    config["study"]["designs"]["paper"]["spread"] = {"E_b": 0.002, "c_b": 0.01}
    jobs = scheduled(smoke, config, tmp_path)
    simulations = jobs.get("simulate", 0) + jobs.get("simulate_with_final_state", 0)
    assert simulations == 4 * (config["study"]["training_runs"] + 1), jobs
    assert "calibrate" not in jobs


@pytest.fixture
def smoke_copy(smoke, tmp_path):
    """A copy of the finished smoke directory (modification times kept) to damage."""
    copy = tmp_path / "smoke"
    shutil.copytree(smoke, copy, symlinks=True)
    return copy


def test_a_deleted_run_summary_is_made_again(smoke_copy):
    summary = smoke_copy / "results/paper/runs/rock3_test1/macro.json"
    summary.unlink()
    listed = snakemake(smoke_copy, "--summary")
    line = next(
        row
        for row in listed.stdout.splitlines()
        if row.startswith(str(summary.relative_to(smoke_copy)))
    )
    assert line.split("\t")[-2:] == ["missing", "update pending"], line
    dry = snakemake(smoke_copy, "--dry-run")
    assert re.search(r"^rule simulate:$", dry.stdout, flags=re.MULTILINE), dry.stdout[-3000:]
    assert "wildcards: design=paper, run=rock3_test1" in dry.stdout


def test_a_damaged_run_table_is_named_with_the_command_that_redoes_it(smoke_copy):
    table = "results/paper/runs/rock2_test2/checkpoints.parquet"
    damaged = smoke_copy / table
    damaged.write_bytes(damaged.read_bytes()[:100])
    rerun = snakemake(smoke_copy, "--until", "dataset", timeout=600)
    assert rerun.returncode != 0
    # whichever job reads the table first (the run's events, or the data set) names it
    named = [
        log.read_text()
        for log in (smoke_copy / "logs").rglob("*.log")
        if f"{table} is not a readable Parquet table" in log.read_text()
    ]
    assert named, rerun.stderr[-2000:]
    assert all(f"snakemake --cores 2 --forcerun {table}" in text for text in named)


def finished_runs(snakemake_log: Path) -> set[str]:
    """Runs Snakemake has reported finished (and so recorded as complete)."""
    run_of_job, finished, jobid = {}, set(), None
    for line in snakemake_log.read_text().splitlines():
        line = line.strip()
        if line.startswith("jobid: "):
            jobid = line.split()[1]
        elif line.startswith("wildcards: ") and jobid is not None:
            values = dict(item.split("=", 1) for item in line[len("wildcards: ") :].split(", "))
            if "run" in values:
                run_of_job[jobid] = values["run"]
        elif line.startswith("Finished jobid: ") and "(Rule: simulate" in line:
            finished.add(run_of_job[line.split()[2]])
    return finished


def test_an_interrupted_run_resumes_without_recomputing(tmp_path, liggghts):
    workdir = tmp_path / "interrupted"
    snakemake_log = tmp_path / "snakemake.log"
    with snakemake_log.open("w") as log:
        process = subprocess.Popen(
            [
                "snakemake",
                "--profile",
                str(REPO / "profiles" / "smoke"),
                "--directory",
                str(workdir),
                "--cores",
                "1",
            ],
            cwd=REPO,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    runs = workdir / "results" / "paper" / "runs"
    deadline = time.time() + 600
    while time.time() < deadline and len(finished_runs(snakemake_log)) < 2:
        time.sleep(0.5)
    finished = {
        run: (runs / run / "macro.json").stat().st_mtime_ns for run in finished_runs(snakemake_log)
    }
    os.killpg(process.pid, signal.SIGINT)  # as Ctrl-C does
    # a Ctrl-C can go unanswered (seen in clean-clone runs, where the workflow then
    # ran on): press it again every 10 s, as a user would, then stop it as a
    # scheduler does, with SIGTERM; either way the run is interrupted
    for stop in [signal.SIGINT] * 6 + [signal.SIGTERM] * 6:
        try:
            process.wait(timeout=10)
            break
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):  # it may end in between
                os.killpg(process.pid, stop)
    process.wait(timeout=120)
    assert len(finished) >= 2
    # a run folder without both results is unfinished, never half-written
    for folder in runs.iterdir():
        has_table = (folder / "checkpoints.parquet").exists()
        assert has_table == (folder / "macro.json").exists(), folder
    resumed = snakemake(workdir, "--until", "dataset", timeout=1500)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    for run, mtime in finished.items():
        assert (runs / run / "macro.json").stat().st_mtime_ns == mtime, run


def test_the_size_effect_target_scales_the_cylinder_and_the_platen_speed(smoke):
    made = snakemake(smoke, "size_effect", timeout=900)
    assert made.returncode == 0, made.stderr[-3000:]
    runs = pd.read_csv(smoke / "results/size_effect/runs.csv")
    assert list(zip(runs.scale, runs.seed)) == [(1.0, 1), (1.0, 2), (1.5, 1)]
    assert (runs.ranks == 2).all() and runs.youngs_modulus.gt(0).all() and runs.ucs.gt(0).all()
    # the same grains in 1.5 x the linear size: about 1.5^3 = 3.4 x the particles
    assert 2.5 < runs.particles.iloc[2] / runs.particles.iloc[:2].mean() < 4.5
    summaries = {
        (scale, seed): json.loads(
            (smoke / f"results/size_effect/runs/scale{scale}_seed{seed}/macro.json").read_text()
        )
        for scale, seed in (("1", 1), ("1.5", 1))
    }
    small, large = summaries["1", 1], summaries["1.5", 1]
    assert large["sample"]["height"] == pytest.approx(1.5 * small["sample"]["height"])
    assert large["loading"]["platen_speed"] == pytest.approx(1.5 * small["loading"]["platen_speed"])
    table = (smoke / "results/size_effect/table.md").read_text()
    assert "From 1x to 1.5x the linear size: E changes by" in table
    assert (smoke / "results/size_effect/figure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # each run reports its progress in its rule's log, one line per checkpoint
    log = (smoke / "logs/size_effect/run_scale1.5_seed1.log").read_text()
    assert re.search(r"scale1.5_seed1: step \d+ at [\d.]+ s, strain .* bonds broken", log)


def test_the_tradeoff_target_writes_its_table_plot_and_recommendation(smoke):
    made = snakemake(smoke, "tradeoff", timeout=900)
    assert made.returncode == 0, made.stderr[-3000:]
    settings = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())["tradeoff"]
    table = pd.read_csv(smoke / "results/tradeoff/tradeoff.csv")
    for knob, values in settings["knobs"].items():
        swept = table[table.knob == knob]
        # each value asked for, and the study's own (one shared run per seed)
        assert set(values) < set(swept.value), knob
        assert swept.study_setting.sum() == 1, knob
    assert (table.seeds == len(settings["seeds"])).all()
    errors = table.filter(regex="_(error|worst)$")
    assert errors.notna().all().all() and (errors >= 0).all().all()
    assert (table[table.study_setting].gain_worst == 1.0).all()
    # features against a reference at each point's platen speed, one row per such
    # reference (its errors: the loading rate's alone)
    study_speed = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["loading"][
        "platen_speed"
    ]
    references = table[table.knob == "same_rate_reference"]
    assert set(references.value) == {study_speed, *settings["knobs"]["platen_speed"]} - {
        settings["reference"]["platen_speed"]
    }
    assert (references.feature_error == 0).all() and (references.rate_feature_error > 0).all()
    pareto = smoke / "results/tradeoff/pareto.png"
    assert pareto.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the recommendation is the rule (tests/test_tradeoff.py) applied to this table; 58
    # particles are too few for any value to hold the 2 % tolerance reliably, so which
    # knobs get one is left open
    recommended = json.loads((smoke / "results/tradeoff/recommended.json").read_text())
    assert recommended["recommended"] == recommend(table, recommended["tolerance"])
    assert set(recommended["study_uses"]) == set(recommended["recommended"])
    # the round-off twins, per packing and feature, against the study's settings
    twins = pd.read_csv(smoke / "results/tradeoff/round_off.csv")
    assert set(twins.point) == {f"sort_every__{v}" for v in settings["knobs"]["sort_every"]}
    assert len(twins) == len(settings["knobs"]["sort_every"]) * len(settings["seeds"])
    assert recommended["feature_floor"] >= table[table.study_setting].feature_error.max()
    curve = pd.read_csv(smoke / "results/tradeoff/learning_curve.csv")
    assert set(curve.runs_per_rock) == set(settings["runs_per_rock"])
    assert set(curve.checkpoint_stride) == set(settings["checkpoint_strides"])
