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
    runs = {k: v for k, v in study.plan(CONFIG, "generalise").items() if v.split != study.SHIFT}
    assert len({(spec.rock, spec.seed) for spec in runs.values()}) == len(runs)
    spread = CONFIG["study"]["designs"]["generalise"]["spread"]
    for spec in runs.values():
        if spec.kind != "significantly modified":
            for name, width in spread.items():
                assert abs(spec.factors[name] - 1) <= width, (spec.run_id, name)


def test_the_shift_runs_grade_one_parameter_on_packings_of_their_own():
    plan = study.plan(CONFIG, "generalise")
    shifted = [spec for spec in plan.values() if spec.split == study.SHIFT]
    others = {(spec.rock, spec.seed) for spec in plan.values() if spec.split != study.SHIFT}
    shift = CONFIG["study"]["shift"]
    levels = {study.shift_label(p, f) for p in shift["parameters"] for f in shift["factors"]}
    assert len(shifted) == len(CONFIG["rocks"]) * len(levels) * shift["packings"]
    for rock_id in CONFIG["rocks"]:
        own = [spec for spec in shifted if spec.rock == rock_id]
        seeds = {spec.seed for spec in own}
        # every level on the same packings, none of them a training or verification run's
        assert len(seeds) == shift["packings"] and not {(rock_id, s) for s in seeds} & others
        for spec in own:
            assert len(spec.factors) == (0 if spec.kind == "nominal" else 1), spec.run_id
            for name, factor in spec.factors.items():
                assert spec.kind == f"{name} x{factor:g}"
    # the paper's design has none
    assert not [s for s in study.plan(CONFIG, "paper").values() if s.split == study.SHIFT]
