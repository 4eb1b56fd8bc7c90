"""The size-effect target's plan, scaling and tables, on summaries whose answer is known."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from failcast.validation import size_effect


def summary(scale: float, seed: int, particles: int, E: float, ucs: float) -> dict:
    return {
        "scale": scale,
        "sample": {"seed": seed, "radius": 5e-3 * scale, "height": 20e-3 * scale},
        "particles": particles,
        "bonds": 3 * particles,
        "youngs_modulus": E,
        "ucs": ucs,
        "solid_fraction": 0.7,
        "coordination_number": 6.9,
        "poisson_ratio": 0.2,
        "critical_strain": 0.005,
        "steps": 50_000,
        "ranks": 2,
        "wall_time": 100.0 * scale**3,
    }


def test_every_size_runs_its_seeds_and_keeps_its_grains():
    settings = {"sizes": [{"scale": 1.0, "seeds": 3}, {"scale": 3.75, "seeds": 1}]}
    assert size_effect.planned_runs(settings) == [("1", 1), ("1", 2), ("1", 3), ("3.75", 1)]
    geometry = {"radius": 5e-3, "height": 20e-3, "r_min": 0.25e-3, "r_max": 2e-3, "density": 2429.0}
    scaled = size_effect.scaled_geometry(geometry, 3.75)
    assert (scaled["radius"], scaled["height"]) == pytest.approx((18.75e-3, 75e-3))
    assert {k: scaled[k] for k in ("r_min", "r_max", "density")} == {
        k: geometry[k] for k in ("r_min", "r_max", "density")
    }
    # the same strain rate: platen speed over height stays
    loading = size_effect.scaled_loading({"platen_speed": 0.1, "dt_fraction": 0.7}, 3.75)
    assert loading["platen_speed"] / scaled["height"] == pytest.approx(0.1 / geometry["height"])
    assert loading["dt_fraction"] == 0.7


def test_the_table_sets_each_change_beside_the_seed_spread():
    runs = size_effect.run_rows(
        [
            summary(1.0, 1, 1600, 20e9, 100e6),
            summary(1.0, 2, 1590, 22e9, 104e6),
            summary(1.0, 3, 1610, 21e9, 96e6),
            summary(2.0, 1, 12700, 23.1e9, 90e6),
        ]
    )
    table = size_effect.size_table(runs).set_index("scale")
    assert table.loc["1", "seeds"] == 3 and table.loc["2", "seeds"] == 1
    assert table.loc["1", "E (GPa)"] == "21 ± 1.0"  # mean 21 GPa, sample std 1 GPa
    assert table.loc["2", "E change"] == "+10.0 %"  # 23.1 against the mean 21
    assert table.loc["2", "UCS change"] == "-10.0 %"  # 90 against the mean 100
    assert table.loc["2", "diameter x height (mm)"] == "20 x 40"
    # core time: 2 ranks x 800 s over 12,700 particles x 50,000 steps
    assert float(table.loc["2", "core-µs per particle-step"]) == pytest.approx(
        1e6 * 1600 / (12_700 * 50_000), rel=1e-2
    )
    spread = size_effect.seed_spread(runs)
    assert spread["youngs_modulus"] == pytest.approx(1 / 21)
    assert spread["ucs"] == pytest.approx(4 / 100)
    sentence = size_effect.verdict(runs)
    assert "E changes by +10.0 % (seed spread at 1x: 4.8 %)" in sentence
    assert "UCS changes by -10.0 % (seed spread at 1x: 4.0 %)" in sentence


def test_a_single_seed_has_no_spread():
    runs = size_effect.run_rows(
        [summary(1.0, 1, 1600, 20e9, 100e6), summary(2.0, 1, 12700, 20e9, 100e6)]
    )
    assert all(math.isnan(value) for value in size_effect.seed_spread(runs).values())
    assert isinstance(size_effect.size_table(runs), pd.DataFrame)
