"""What a finished smoke run (config/smoke.yaml, every rule) must have written."""

from __future__ import annotations

from pathlib import Path

DESIGNS = ["paper", "generalise"]
ROCKS = ["rock1", "rock2", "rock3", "rock4"]


def expected_outputs(workdir: Path, designs: list[str]) -> list[Path]:
    """The tables and figures of each design's study (and, with both designs, their
    comparison)."""
    names = ["metrics", "cross_validation", "verification", "verification_summary", "intervals",
             "failure_definitions", "feature_sets", "shap", "transfer", "paper_vs_failcast"]
    files = ["results/tables/designs.md", "results/tables/designs.csv"] if len(designs) > 1 else []
    for design in designs:
        results = f"results/{design}"
        files += [f"{results}/tables/{n}.{e}" for n in names for e in ("md", "csv")]
        files += [f"{results}/tables/table_{r}.{e}" for r in ROCKS for e in ("md", "csv")]
        files += [f"{results}/figures/{kind}_{r}.png" for kind in ("stress_strain", "sample")
                  for r in ROCKS]
        files += [f"{results}/figures/{f}.png" for f in ("predicted_vs_actual", "shap_paper",
                                                         "shap_memory",
                                                         "verification_axial_stress",
                                                         "verification_time_to_failure_ms",
                                                         "moving_window")]
    return [workdir / f for f in files]


def assert_every_output_written(workdir: Path, designs: list[str] = DESIGNS) -> None:
    """Every table and figure exists and is not empty; figures are PNG files."""
    for path in expected_outputs(workdir, designs):
        assert path.exists() and path.stat().st_size > 0, path
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
