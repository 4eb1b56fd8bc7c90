"""The smoke study (config/smoke.yaml: all, generalise and compare): how to run
it, and what a finished one must have written."""

from __future__ import annotations

import subprocess
from pathlib import Path

import yaml
from snakemake.utils import update_config

REPO = Path(__file__).resolve().parents[1]
DESIGNS = ["paper", "generalise"]
ROCKS = ["rock1", "rock2", "rock3", "rock4"]


def expected_outputs(workdir: Path, designs: list[str], compared: bool = True) -> list[Path]:
    """The tables and figures of each design's study (and, with both designs, their
    comparison; with ``compared``, what `snakemake compare` adds)."""
    names = [
        "metrics",
        "verification",
        "verification_summary",
        "intervals",
        "paper_vs_failcast",
        "skill",
        "skill_runs",
        "horizons",
        "test_set",
    ]
    comparisons = [
        "metrics",
        "cross_validation",
        "verification_summary",
        "failure_definitions",
        "feature_sets",
        "shap",
        "transfer",
    ]
    files = ["results/tables/designs.md", "results/tables/designs.csv"] if len(designs) > 1 else []
    if compared:  # `snakemake compare`, beside the paper design's study
        files += [f"results/paper/compare/{n}.{e}" for n in comparisons for e in ("md", "csv")]
    files += ["results/SUMMARY.md"] if "paper" in designs else []  # rule all's
    for design in designs:
        results = f"results/{design}"
        files += [f"{results}/tables/{n}.{e}" for n in names for e in ("md", "csv")]
        files += [f"{results}/tables/table_{r}.{e}" for r in ROCKS for e in ("md", "csv")]
        files += [
            f"{results}/figures/{kind}_{r}.png"
            for kind in (
                "stress_strain",
                "features",
                "sample",
                "verification_axial_stress",
                "verification_time_to_failure_ms",
                "crack_map",
                "seismicity",
                "magnitudes",
            )
            for r in ROCKS
        ]
        files += [
            f"{results}/figures/{f}.png"
            for f in (
                "predicted_vs_actual",
                "shap_paper",
                "moving_window",
            )
        ]
    return [workdir / f for f in files]


def assert_every_output_written(
    workdir: Path, designs: list[str] = DESIGNS, compared: bool = True
) -> None:
    """Every table and figure exists and is not empty; figures are PNG files."""
    for path in expected_outputs(workdir, designs, compared):
        assert path.exists() and path.stat().st_size > 0, path
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def snakemake(workdir: Path, *extra: str, **kwargs) -> subprocess.CompletedProcess:
    """Snakemake on the smoke profile in ``workdir``, its output captured."""
    command = [
        "snakemake",
        "--profile",
        str(REPO / "profiles" / "smoke"),
        "--directory",
        str(workdir),
        *extra,
    ]
    return subprocess.run(command, cwd=REPO, capture_output=True, text=True, **kwargs)


def smoke_config() -> dict:
    """The smoke profile's config as Snakemake merges it (config.yaml, then smoke.yaml)."""
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    update_config(config, yaml.safe_load((REPO / "config" / "smoke.yaml").read_text()))
    return config
