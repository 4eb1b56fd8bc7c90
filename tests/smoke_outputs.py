"""What a finished smoke run (config/smoke.yaml, every rule) must have written."""

from __future__ import annotations

from pathlib import Path


def expected_outputs(workdir: Path) -> list[Path]:
    names = ["metrics", "verification", "paper_vs_failcast"]
    rocks = ["rock1", "rock2", "rock3", "rock4"]
    files = [f"results/tables/{n}.{e}" for n in names for e in ("md", "csv")]
    files += [f"results/tables/table_{r}.{e}" for r in rocks for e in ("md", "csv")]
    files += [f"results/figures/{kind}_{r}.png" for kind in ("stress_strain", "sample")
              for r in rocks]
    files += [f"results/figures/{f}.png" for f in ("predicted_vs_actual", "shap",
                                                   "verification_axial_stress",
                                                   "verification_time_to_failure_ms")]
    return [workdir / f for f in files]


def assert_every_output_written(workdir: Path) -> None:
    """Every table and figure exists and is not empty; figures are PNG files."""
    for path in expected_outputs(workdir):
        assert path.exists() and path.stat().st_size > 0, path
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
