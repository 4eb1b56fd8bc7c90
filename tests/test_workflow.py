"""The whole study through Snakemake on the smoke profile (tiny samples, every rule).

One smoke run in a scratch working directory feeds all tests here: every
table and figure exists, datasets have the schema, metrics are finite, the
verification covers all eight tests, a second invocation has nothing to do,
an interrupted run resumes without recomputing finished runs, and the
run-time-against-error benchmark target writes its table, plot and
recommendation.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from failcast.dataset import ROCK_DESCRIPTORS
from failcast.quantities import FEATURE_SETS

REPO = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.engine


def snakemake(workdir: Path, *extra: str, **kwargs) -> subprocess.CompletedProcess:
    command = ["snakemake", "--profile", str(REPO / "profiles" / "smoke"),
               "--directory", str(workdir), *extra]
    return subprocess.run(command, cwd=REPO, capture_output=True, text=True, **kwargs)


def expected_outputs(workdir: Path) -> list[Path]:
    names = ["metrics", "cross_validation", "verification", "verification_summary", "intervals",
             "failure_definitions", "feature_sets", "shap", "transfer", "paper_vs_failcast"]
    rocks = ["rock1", "rock2", "rock3", "rock4"]
    files = [f"results/tables/{n}.{e}" for n in names for e in ("md", "csv")]
    files += [f"results/tables/table_{r}.{e}" for r in rocks for e in ("md", "csv")]
    files += [f"results/figures/{kind}_{r}.png" for kind in ("stress_strain", "sample")
              for r in rocks]
    files += [f"results/figures/{f}.png" for f in ("predicted_vs_actual", "shap_paper", "shap_memory",
                                                   "verification_axial_stress",
                                                   "verification_time_to_failure_ms",
                                                   "moving_window")]
    return [workdir / f for f in files]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory, liggghts):
    workdir = tmp_path_factory.mktemp("smoke")
    result = snakemake(workdir, timeout=1500)
    assert result.returncode == 0, result.stderr[-3000:]
    return workdir


def test_every_table_and_figure_is_written(smoke):
    for path in expected_outputs(smoke):
        assert path.exists() and path.stat().st_size > 0, path
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_datasets_have_the_schema(smoke):
    smoke_config = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    runs_per_rock = smoke_config["study"]["training_runs"]
    training = pd.read_parquet(smoke / "results/dataset/training.parquet")
    verification = pd.read_parquet(smoke / "results/dataset/verification.parquet")
    for table in (training, verification):
        for column in ["run", "rock", "split", "step", "time", "strain", "stress",
                       "time_to_failure", "failure_time", *FEATURE_SETS["memory"],
                       *ROCK_DESCRIPTORS]:
            assert column in table.columns
        assert table[FEATURE_SETS["memory"]].notna().all().all()
    assert training.run.nunique() == 4 * runs_per_rock
    assert set(training.split) == {"training"} and set(verification.split) == {"verification"}
    assert not set(training.run) & set(verification.run)


def test_metrics_are_finite_and_verification_covers_all_eight_tests(smoke):
    metrics = pd.read_csv(smoke / "results/tables/metrics.csv")
    assert set(zip(metrics.features, metrics.target, metrics.protocol)) == {
        (f, t, p) for f in ("paper", "memory") for t in ("axial_stress", "time_to_failure_ms")
        for p in ("random", "grouped")}
    assert metrics.filter(regex="^test_").notna().all().all()
    smoke_config = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    assert (metrics.repeats == smoke_config["learning"]["repeats"]).all()
    # the grouped protocol never shares a run between training and test set
    assert (metrics[metrics.protocol == "grouped"].shared_runs == 0).all()
    cv = pd.read_csv(smoke / "results/tables/cross_validation.csv")
    assert set(cv["cross validation"]) == {"kfold_shuffled", "kfold_unshuffled", "group_kfold"}
    verification = pd.read_csv(smoke / "results/tables/verification.csv")
    tests = {run.split("_")[1] for run in verification.run}
    assert tests == {f"test{r}{k}" for r in range(1, 5) for k in (1, 2)}
    assert verification[["r2", "mae", "mse", "coverage"]].notna().all().all()
    assert len(verification) == 8 * 2 * 2 * 2 * 2  # runs, targets, protocols, sets, spans
    intervals = pd.read_csv(smoke / "results/tables/intervals.csv")
    assert intervals.coverage.between(0, 1).all() and (intervals.half_width > 0).all()
    definitions = pd.read_csv(smoke / "results/tables/failure_definitions.csv")
    assert {"peak", "stress_below_80", "most_breaks"} <= set(definitions.definition)
    shap = pd.read_csv(smoke / "results/tables/shap.csv")
    assert set(shap[shap.feature == "vz_std"].axis) == {"axial"}
    transfer = pd.read_csv(smoke / "results/tables/transfer.csv")
    assert {"pooled", "pooled + rock descriptors", "per rock"} == set(transfer.variant)
    assert {"absolute", "dimensionless"} == set(transfer.targets)


def test_a_second_invocation_has_nothing_to_do(smoke):
    again = snakemake(smoke, "--dry-run")
    assert again.returncode == 0
    assert "Nothing to be done" in again.stdout + again.stderr


def finished_runs(snakemake_log: Path) -> set[str]:
    """Runs Snakemake has reported finished (and so recorded as complete)."""
    run_of_job, finished, jobid = {}, set(), None
    for line in snakemake_log.read_text().splitlines():
        line = line.strip()
        if line.startswith("jobid: "):
            jobid = line.split()[1]
        elif line.startswith("wildcards: run=") and jobid is not None:
            run_of_job[jobid] = line.split("=", 1)[1]
        elif line.startswith("Finished jobid: ") and "(Rule: simulate)" in line:
            finished.add(run_of_job[line.split()[2]])
    return finished


def test_an_interrupted_run_resumes_without_recomputing(tmp_path, liggghts):
    workdir = tmp_path / "interrupted"
    snakemake_log = tmp_path / "snakemake.log"
    with snakemake_log.open("w") as log:
        process = subprocess.Popen(
            ["snakemake", "--profile", str(REPO / "profiles" / "smoke"), "--directory",
             str(workdir), "--cores", "1"], cwd=REPO, stdout=log, stderr=subprocess.STDOUT,
            start_new_session=True)
    runs = workdir / "results" / "runs"
    deadline = time.time() + 600
    while time.time() < deadline and len(finished_runs(snakemake_log)) < 2:
        time.sleep(0.5)
    finished = {run: (runs / run / "macro.json").stat().st_mtime_ns
                for run in finished_runs(snakemake_log)}
    os.killpg(process.pid, signal.SIGINT)  # as Ctrl-C does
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


def test_the_report_holds_the_figures_with_captions(smoke):
    made = snakemake(smoke, "--report", "report.html", timeout=600)
    assert made.returncode == 0, made.stderr[-2000:]
    html = (smoke / "report.html").read_text(errors="replace")
    assert "stress_strain_rock1.png" in html
    assert "Axial stress against axial strain" in html


def test_the_tradeoff_target_writes_its_table_plot_and_recommendation(smoke):
    made = snakemake(smoke, "tradeoff", timeout=900)
    assert made.returncode == 0, made.stderr[-3000:]
    settings = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())["benchmark"]
    table = pd.read_csv(smoke / "results/benchmark/tradeoff.csv")
    for knob, values in settings["knobs"].items():
        swept = table[table.knob == knob]
        # each value asked for, and the study's own (one shared run per seed)
        assert set(values) < set(swept.value), knob
        assert swept.study_setting.sum() == 1, knob
    assert (table.seeds == len(settings["seeds"])).all()
    errors = table.filter(regex="_(error|worst)$")
    assert errors.notna().all().all() and (errors >= 0).all().all()
    assert (table[table.study_setting].gain_worst == 1.0).all()
    pareto = smoke / "results/benchmark/pareto.png"
    assert pareto.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    recommended = json.loads((smoke / "results/benchmark/recommended.json").read_text())
    assert set(recommended["recommended"]) == {"dt_fraction", "skin_fraction", "contact_delay"}
    for knob, choice in recommended["recommended"].items():
        assert choice["value"] in set(table[table.knob == knob].value)
    curve = pd.read_csv(smoke / "results/benchmark/learning_curve.csv")
    assert set(curve.runs_per_rock) == set(settings["runs_per_rock"])
    assert set(curve.checkpoint_stride) == set(settings["checkpoint_strides"])
