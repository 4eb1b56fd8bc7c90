"""The two study designs' run plans: which runs share a packing, and where their draws lie."""

from __future__ import annotations

from failcast import config as configuration
from failcast import study

CONFIG = configuration.load(configuration.DEFAULT_CONFIG)


def test_the_paper_design_shares_a_packing_and_draws_within_the_papers_ranges():
    runs = study.plan(CONFIG, "paper")
    for rock_id, rock in CONFIG["rocks"].items():
        own = [spec for spec in runs.values() if spec.rock == rock_id]
        assert len(own) == CONFIG["study"]["training_runs"] + 2
        assert len({spec.seed for spec in own}) == 1, rock_id  # one packing
        drawn = [spec for spec in own if spec.kind != "significantly modified"]
        for spec in drawn:  # the paper's value at the middle of its range, scaled by the draw
            for name in ("E_b", "c_b"):
                low, high = rock["paper"][name]
                assert low <= spec.factors[name] * (low + high) / 2 <= high, (spec.run_id, name)
        changed = runs[f"{rock_id}_test2"]
        assert changed.factors == rock["significant_change"]


def test_the_generalisation_design_packs_every_run_anew_within_its_spread():
    runs = study.plan(CONFIG, "generalise")
    assert len({(spec.rock, spec.seed) for spec in runs.values()}) == len(runs)
    spread = CONFIG["study"]["designs"]["generalise"]["spread"]
    for spec in runs.values():
        if spec.kind != "significantly modified":
            for name, width in spread.items():
                assert abs(spec.factors[name] - 1) <= width, (spec.run_id, name)
