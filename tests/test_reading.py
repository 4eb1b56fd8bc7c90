"""What a user of the smoke study reads: the rule logs, the report (opened in a real
browser where Chromium is installed), and failcast-rock making a study run again."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pandas as pd
import pytest
import yaml

import report_browser
from smoke_outputs import ROCKS, expected_outputs, smoke_config, snakemake


def test_every_rule_log_says_what_its_job_did(smoke):
    logs = sorted((smoke / "logs").rglob("*.log"))
    empty = [str(log.relative_to(smoke)) for log in logs if log.stat().st_size == 0]
    assert logs and not empty, empty
    for log in (smoke / "logs/simulate").rglob("*.log"):
        assert re.search(r"step \d+ at [\d.]+ s, strain .* s left", log.read_text()), log
    for log in (smoke / "logs/calibrate").glob("*.log"):
        text = log.read_text()
        assert (
            "iteration_01: E_b " in text and "Poisson's ratio" in text and "calibrated in" in text
        )
    for log in (smoke / "logs/pack").glob("*.log"):
        assert "particles" in log.read_text()
    # a build made now, or found in the cache: either way the binary is recorded
    assert (
        "recorded in results/engine/liggghts.json" in (smoke / "logs/engine/build.log").read_text()
    )


def test_failcast_rock_makes_a_study_run_again_to_the_digit(smoke, tmp_path):
    """rock1_train01's E_b and c_b given, the rest from the study's calibration, which
    failcast-rock finds in the working directory by itself."""
    study = json.loads((smoke / "results/paper/runs/rock1_train01/macro.json").read_text())
    config = tmp_path / "smoke.yaml"
    config.write_text(yaml.safe_dump(smoke_config()))
    micro = [f"--{name}={study['micro'][name]!r}" for name in ("E_b", "c_b")]
    command = [sys.executable, "-m", "failcast.cli", "rock1", "--config", str(config), *micro]
    again = subprocess.run(
        [*command, "--out", str(tmp_path / "run")], cwd=smoke, capture_output=True, text=True
    )
    assert again.returncode == 0, again.stderr[-2000:]
    calibrated = json.loads((smoke / "results/calibration/rock1.json").read_text())["micro"]
    ratio = calibrated["stiffness_ratio"]
    assert (
        f"stiffness_ratio  {ratio!r}  (calibration results/calibration/rock1.json)" in again.stdout
    )
    assert f"youngs_modulus  {study['youngs_modulus'] / 1e9:.4g} GPa" in again.stdout
    assert f"ucs  {study['ucs'] / 1e6:.4g} MPa" in again.stdout
    made = json.loads((tmp_path / "run/macro.json").read_text())
    for name in ("youngs_modulus", "ucs", "poisson_ratio", "critical_strain", "failure_time"):
        assert made[name] == study[name], name


@pytest.fixture(scope="module")
def report(smoke):
    """The report a user opens: one HTML file, everything in it (not a zip)."""
    made = snakemake(smoke, "--report", "report.html", timeout=600)
    assert made.returncode == 0, made.stderr[-2000:]
    page = smoke / "report.html"
    assert page.read_bytes().lstrip()[:15].lower() == b"<!doctype html>"
    return page


def test_the_report_holds_the_figures_with_captions(report):
    html = report.read_text(errors="replace")
    assert "stress_strain_rock1.png" in html
    assert "Axial stress against axial strain" in html


REPORTED_TABLES = [
    *(("Tables (paper design)", name, None) for name in ("metrics", "verification", "intervals")),
    ("Tables (paper design)", "paper_vs_failcast", None),
    *(("Numerical sandstones (paper design)", f"table_{rock}", rock) for rock in ROCKS),
]


@pytest.mark.skipif(report_browser.missing() is not None, reason=str(report_browser.missing()))
def test_the_report_s_tables_render_in_a_browser(smoke, report):
    with report_browser.browser() as browser:
        for category, name, rock in REPORTED_TABLES:
            path = f"results/paper/tables/{name}.html"
            rows = report_browser.shown_table_rows(browser, report, category, path, rock)
            print(f"{name}: {rows} rows shown")
            assert rows == 1 + len(pd.read_csv(smoke / f"results/paper/tables/{name}.csv")), name


def test_the_summary_links_every_figure_and_table_that_exists(smoke):
    summary = (smoke / "results/SUMMARY.md").read_text()
    made = [
        *(smoke / "results/paper").glob("figures/*"),
        *(smoke / "results/paper").glob("tables/*"),
        *(smoke / "results/calibration").glob("*.json"),
        smoke / "results/paper/environment.json",
    ]
    expected = expected_outputs(smoke, ["paper"])
    assert {p for p in expected if {"figures", "tables"} & set(p.parts)} <= set(made)
    for path in made:
        assert f"]({path.relative_to(smoke / 'results').as_posix()})" in summary, path
    runs = len(list((smoke / "results/paper/runs").glob("*/macro.json")))
    assert f"**paper/runs/**: {runs} runs" in summary
    assert "Aims met on " in summary and "| test32 | rock3_test2 |" in summary
