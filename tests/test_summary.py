"""results/SUMMARY.md from the study's tables: scores beside the paper's, the aims,
the rocks in brief, every output linked, and room for another table of scores."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from failcast import summary
from failcast.summary import SummaryInputs, summary_page

ROCKS = {"rock1": {"name": "Sandstone 1, Brenna", "paper": {"number": 1}}}


def rock_table(inside: str) -> pd.DataFrame:
    rows = [("particles", "-", "", "62", "")]
    rows += [(name, "x", "1 - 2", "1.5", inside) for name in summary.BRIEF]
    return pd.DataFrame(
        rows,
        columns=["quantity", "unit", "laboratory", "failcast", "failcast runs inside lab range"],
    )


@pytest.fixture
def inputs() -> SummaryInputs:
    metrics = pd.DataFrame(
        [
            {
                "features": "paper",
                "target": t,
                "protocol": p,
                "repeats": 10,
                "test_r2_mean": 0.9,
                "test_r2_std": 0.01,
            }
            for t in ("axial_stress", "time_to_failure_ms")
            for p in ("random", "grouped")
        ]
    )
    verification = pd.DataFrame(
        [
            {
                "run": run,
                "features": "paper",
                "protocol": "random",
                "span": "until failure",
                "target": t,
                "r2": r2,
            }
            for run, r2 in (("rock1_test1", 0.9), ("rock1_test2", 0.6))
            for t in ("axial_stress", "time_to_failure_ms")
        ]
    )
    environment = {
        "failcast": "0.2.0",
        "engine": {"key": "abc", "version": "LIGGGHTS (Version x)"},
        "platform": {"python": "3.11", "system": "Linux", "cpus": 2, "cpu": "x86"},
        "packages": ["numpy==2.0"],
    }
    outputs = [
        Path(p)
        for p in (
            "paper/figures/features_rock1.png",
            "paper/tables/metrics.md",
            "paper/tables/metrics.csv",
            "paper/runs/rock1_test1/macro.json",
            "paper/runs/rock1_test2/macro.json",
        )
    ]
    skill = pd.DataFrame(
        [
            {
                "protocol": protocol,
                "scored_as": target,
                "population": population,
                "learner": learner,
                "runs": 8,
                "median_r2": median,
                "worst_r2": median - 0.5,
                "beats_clock": beats,
            }
            for protocol in ("verification", "held-out runs", "leave one rock out")
            for target in ("axial_stress", "time_to_failure_ms")
            for population in ("all runs", "slightly modified")
            for learner, median, beats in (
                ("rock clock", 0.97, 0),
                ("strain forest", 0.9, 1),
                ("paper forest", 0.8, 2),
                ("broken-bond forest", 0.1, 0),
            )
        ]
    )
    return SummaryInputs(
        metrics, verification, {"rock1": rock_table("all")}, environment, ROCKS, outputs, skill
    )


def test_the_summary_gives_scores_aims_rocks_links_and_environment(inputs):
    page = summary_page(inputs)
    assert "| axial stress    | 0.84 ± 0.06 | 0.9 ± 0.01" in page
    # test12 misses the axial-stress aim (0.6 < 0.75), test11 meets both
    assert "Aims met on 1 of 2 verification runs (test11); missed on test12." in page
    assert "| test12 | rock1_test2 |" in page and "**no**" in page
    assert "rock1: Sandstone 1, Brenna" in page and "1.5 (lab 1 - 2; inside: all)" in page
    assert (
        "- metrics ([csv](paper/tables/metrics.csv), [md](paper/tables/metrics.md)): test-set"
        in page
    )
    assert "- features_rock1 ([png](paper/figures/features_rock1.png)): the seven" in page
    assert "**paper/runs/**: 2 runs" in page
    assert "engine build abc: LIGGGHTS (Version x)" in page


def test_the_summary_sets_the_paper_forest_beside_the_baselines_on_two_protocols(inputs):
    page = summary_page(inputs)
    table = page[page.index("## Beside baselines") : page.index("## The four sandstones")]
    rows = [
        line for line in table.splitlines() if line.startswith("| held") or line.startswith("| ver")
    ]
    # held-out runs before verification, one row per target; the other protocol,
    # population and learner left out
    assert [row.split("|")[1].strip() for row in rows] == ["held-out runs"] * 2 + [
        "verification"
    ] * 2
    assert "leave one rock out" not in table and "broken-bond" not in table
    assert "| 0.970 (worst 0.470) | 0.900 (worst 0.400; beats it on 1) |" in rows[0]
    assert "0.800 (worst 0.300; beats it on 2)" in rows[0]


def test_another_table_of_scores_is_one_entry(inputs, monkeypatch):
    def baselines(given):
        return pd.DataFrame({"baseline": ["rock clock"], "R²": [0.95]}), "No pseudo-AE."

    monkeypatch.setattr(summary, "SCORE_TABLES", [*summary.SCORE_TABLES, ("Baselines", baselines)])
    page = summary_page(inputs)
    assert "## Baselines\n\n| baseline   |   R² |" in page and "No pseudo-AE." in page
    assert page.index("## Baselines") < page.index("## The four sandstones")
