"""The run-time-versus-error bookkeeping on tables whose answer is known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from failcast.parameters import Loading
from failcast.quantities import FEATURES
from failcast.validation.tradeoff import (
    FEATURE_SLACK,
    SAME_RATE_REFERENCE,
    feature_error,
    parse_point,
    point_name,
    point_run_settings,
    point_settings,
    recommend,
    summarise,
    sweep_points,
)
from small_rock import SMALL_CYLINDER


def sweep_table():
    # gain_worst: the smallest speed-up over the study's value among the packings
    columns = [
        "knob",
        "value",
        "study_setting",
        "wall_time",
        "gain_worst",
        "youngs_modulus_error",
        "ucs_error",
        "feature_error",
    ]
    rows = [
        ("dt_fraction", 0.5, True, 40.0, 1.0, 0.001, 0.015, 0.60),
        ("dt_fraction", 0.7, False, 30.0, 1.25, 0.001, 0.011, 0.62),
        ("dt_fraction", 1.0, False, 24.0, 1.5, 0.001, 0.038, 0.62),  # misses UCS
        ("dt_fraction", 1.4, False, 18.0, 2.0, 0.001, 0.001, 0.90),  # features drift
        ("skin_fraction", 0.2, False, 39.0, 0.97, 0.0, 0.01, 0.6),
        ("skin_fraction", 0.5, True, 40.0, 1.0, 0.0, 0.01, 0.6),
        # 13 % faster on average, but slower than the study's value on one packing
        ("contact_delay", 1, False, 40.0, 0.7, 0.0, 0.01, 0.6),
        ("contact_delay", 10, True, 30.0, 1.0, 0.0, 0.01, 0.6),
        ("contact_delay", 50, False, 26.0, 0.95, 0.0, 0.01, 0.6),
        ("platen_speed", 0.2, False, 20.0, 1.5, 0.0, 0.007, 0.6),
    ]
    return pd.DataFrame(rows, columns=columns)


def test_recommends_the_fastest_setting_within_tolerance_whose_features_hold():
    chosen = recommend(sweep_table(), tolerance=0.02)
    assert chosen["dt_fraction"]["value"] == 0.7
    assert "platen_speed" not in chosen  # it defines the experiment: reported, not chosen


def test_keeps_the_study_value_unless_another_is_faster_on_every_packing():
    chosen = recommend(sweep_table(), tolerance=0.02)
    assert chosen["skin_fraction"]["value"] == 0.5  # 39 s against 40 s is timing noise
    assert chosen["contact_delay"]["value"] == 10
    consistently_faster = sweep_table()
    consistently_faster.loc[consistently_faster.value == 50, "gain_worst"] = 1.1
    assert recommend(consistently_faster, tolerance=0.02)["contact_delay"]["value"] == 50


def test_a_knob_none_of_whose_values_passes_gets_no_recommendation():
    # not even the study's own value: the sweep says nothing safe about the knob
    table = sweep_table()
    table.loc[table.knob == "skin_fraction", "ucs_error"] = 0.08
    chosen = recommend(table, tolerance=0.02)
    assert "skin_fraction" not in chosen
    assert {"dt_fraction", "contact_delay"} <= set(chosen)


def test_the_feature_floor_is_what_round_off_alone_gives():
    # dt 1.4 is twice as fast and within tolerance; its features, 0.80 from the
    # reference, drift past the study's own 0.60 ...
    table = sweep_table()
    table.loc[table.value == 1.4, "feature_error"] = 0.80
    assert recommend(table, tolerance=0.02)["dt_fraction"]["value"] == 0.7
    # ... but not past a round-off twin of the study's settings (the atoms sorted
    # at another interval), which errs by 0.75: then round-off alone explains them
    twin = pd.DataFrame(
        [("sort_every", 100, False, 41.0, 0.98, 0.0, 0.01, 0.75)], columns=table.columns
    )
    assert recommend(pd.concat([table, twin]), tolerance=0.02)["dt_fraction"]["value"] == 1.4
    with pytest.raises(ValueError, match="no row of the study's settings"):
        recommend(table[~table.study_setting], tolerance=0.02)


def curves(shift=0.0, platen_speed=None):
    """Feature curves against strain; at a ``platen_speed`` (m/s) the velocity
    features scale with it, as a platen pushing faster drives every grain faster."""
    strain = np.linspace(0, 0.005, 40)
    table = pd.DataFrame({"strain": strain})
    for k, feature in enumerate(FEATURES):
        table[feature] = np.sin(strain * 1000 + k) + shift
        if platen_speed is not None and feature.startswith("v"):
            table[feature] *= platen_speed
    return table


def test_feature_error_is_zero_for_the_same_curves_and_grows_with_a_shift():
    assert feature_error(curves(), curves()) == pytest.approx(0.0, abs=1e-12)
    assert feature_error(curves(0.5), curves()) > feature_error(curves(0.1), curves()) > 0


def test_sweep_points_change_one_knob():
    sample, loading = point_settings(SMALL_CYLINDER, Loading(), "dt_fraction", 0.7)
    assert loading.dt_fraction == 0.7 and sample == SMALL_CYLINDER
    coarser, _ = point_settings(SMALL_CYLINDER, Loading(), "radius_scale", 1.25)
    assert coarser.r_max == pytest.approx(1.25 * SMALL_CYLINDER.r_max)
    with pytest.raises(ValueError, match="unknown knob"):
        point_settings(SMALL_CYLINDER, Loading(), "gravity", 1.0)


def sweep_run(wall_time, youngs, ucs, shift=0.0, platen_speed=0.1, rate_scaled=False):
    """A run's summary and curves; ``rate_scaled`` scales its velocity features
    with the platen speed (else they are those of no particular speed)."""
    summary = {
        "wall_time": wall_time,
        "steps": 1000,
        "particles": 300,
        "youngs_modulus": youngs,
        "ucs": ucs,
        "critical_strain": 0.004,
        "failure_time": 4e-4 * 0.1 / platen_speed,
        "loading": {"platen_speed": platen_speed},
    }
    return summary, curves(shift, platen_speed if rate_scaled else None)


def same_rate(speed):
    return point_name(SAME_RATE_REFERENCE, speed)


def test_the_summary_averages_signed_errors_over_packings_and_keeps_the_worst():
    # dt 1.0 errs +4 % in E on one packing and -2 % on the other: systematic +1 %, worst 4 %
    runs = {
        "reference": {"seed1": sweep_run(100.0, 10e9, 50e6), "seed2": sweep_run(100.0, 20e9, 60e6)},
        "study": {"seed1": sweep_run(40.0, 10e9, 50e6), "seed2": sweep_run(50.0, 20e9, 60e6)},
        "dt_fraction__1.0": {
            "seed1": sweep_run(20.0, 10.4e9, 50e6),
            "seed2": sweep_run(50.0, 19.6e9, 60e6),
        },
    }
    settings = {"rock": "rock1", "tolerance": 0.02, "knobs": {"dt_fraction": [1.0]}}
    sweep = summarise(runs, settings, Loading(dt_fraction=0.7))
    row = sweep.table.set_index("value").loc[1.0]
    assert row.youngs_modulus_error == pytest.approx(0.01)
    assert row.youngs_modulus_worst == pytest.approx(0.04)
    assert row.gain_worst == pytest.approx(1.0)  # no faster than the study on packing 2
    assert row.wall_time == pytest.approx(35.0)
    study = sweep.table.set_index("value").loc[0.7]
    assert bool(study.study_setting) and study.youngs_modulus_error == 0.0
    # faster on average, but not on every packing: the study's 0.7 stays
    assert sweep.recommendation["recommended"]["dt_fraction"]["value"] == 0.7
    assert sweep.recommendation["study_uses"] == {"dt_fraction": 0.7}
    assert sweep.recommendation["feature_floor"] == pytest.approx(study.feature_error)
    assert "100.0 s" in sweep.title


def test_round_off_twins_set_the_feature_floor_and_are_tabled_per_packing():
    # a twin that round-off moved on packing 1 (its curves shifted) and left
    # bitwise alone on packing 2
    runs = {
        "reference": {"seed1": sweep_run(100.0, 10e9, 50e6), "seed2": sweep_run(100.0, 20e9, 60e6)},
        "study": {
            "seed1": sweep_run(40.0, 10e9, 50e6, shift=0.05),
            "seed2": sweep_run(50.0, 20e9, 60e6, shift=0.05),
        },
        "sort_every__0": {
            "seed1": sweep_run(40.0, 10e9, 50e6, shift=0.3),
            "seed2": sweep_run(50.0, 20e9, 60e6, shift=0.05),
        },
    }
    settings = {"rock": "rock1", "tolerance": 0.02, "knobs": {"sort_every": [0]}}
    sweep = summarise(runs, settings, Loading())
    twins = sweep.round_off.set_index("seed")
    assert list(twins.point) == ["sort_every__0"] * 2
    assert (twins.loc["seed2", FEATURES] == 0).all()
    assert (twins.loc["seed1", FEATURES] > 0).all()
    rows = sweep.table.set_index("value")
    # the twin errs more than the study's own settings, so it sets the floor
    assert rows.loc[0.0].feature_error > rows.loc[1000.0].feature_error
    assert sweep.recommendation["feature_floor"] == pytest.approx(rows.loc[0.0].feature_error)


def test_point_names_round_trip_and_the_reference_changes_only_its_settings():
    assert parse_point(point_name("contact_delay", 50)) == ("contact_delay", 50.0)
    assert sweep_points({"reference": {}, "knobs": {"dt_fraction": [0.5, 1.0]}}, 0.1) == [
        "reference",
        "study",
        "dt_fraction__0.5",
        "dt_fraction__1.0",
    ]
    _, loading = point_run_settings("reference", SMALL_CYLINDER, Loading(), {"dt_fraction": 0.2})
    assert loading == Loading(dt_fraction=0.2)
    assert point_run_settings("study", SMALL_CYLINDER, Loading(), {})[1] == Loading()


def test_every_platen_speed_of_the_sweep_gets_a_converged_reference_of_its_own():
    settings = {
        "reference": {"dt_fraction": 0.2, "platen_speed": 0.05},
        "knobs": {"platen_speed": [0.05, 0.2], "dt_fraction": [1.0]},
    }
    points = sweep_points(settings, 0.1)
    # the study's speed and the swept 0.2; 0.05 is the reference's own
    assert [p for p in points if p.startswith(SAME_RATE_REFERENCE)] == [
        same_rate(0.1),
        same_rate(0.2),
    ]
    _, loading = point_run_settings(
        same_rate(0.2), SMALL_CYLINDER, Loading(platen_speed=0.1), settings["reference"]
    )
    assert loading == Loading(dt_fraction=0.2, platen_speed=0.2)


def rate_sweep():
    """One packing: a half-speed reference, the study at 0.1 m/s that differs from
    its converged same-rate reference only by a small shift, dt 1.0 that drifts
    (faster on every packing, E and UCS exact), and a point at 0.2 m/s."""

    def run(wall_time, speed, shift=0.0):
        return {"seed1": sweep_run(wall_time, 10e9, 50e6, shift, speed, rate_scaled=True)}

    return {
        "reference": run(100.0, 0.05),
        "study": run(40.0, 0.1, shift=0.002),
        same_rate(0.1): run(60.0, 0.1),
        same_rate(0.2): run(35.0, 0.2),
        "dt_fraction__1.0": run(20.0, 0.1, shift=0.02),
        "platen_speed__0.2": run(20.0, 0.2),
    }


RATE_BENCHMARK = {
    "rock": "rock1",
    "tolerance": 0.02,
    "reference": {"dt_fraction": 0.2, "platen_speed": 0.05},
    "knobs": {"dt_fraction": [1.0], "platen_speed": [0.2]},
}


def test_runs_that_differ_by_the_platen_speed_alone_err_only_in_the_rate_column():
    table = summarise(rate_sweep(), RATE_BENCHMARK, Loading(dt_fraction=0.7)).table
    speed_point = table[(table.knob == "platen_speed") & (table.value == 0.2)].iloc[0]
    # its curves are its same-rate reference's: no numerical error, all of it the rate's
    assert speed_point.feature_error == pytest.approx(0.0, abs=1e-12)
    assert speed_point.rate_feature_error > 0.5
    assert (
        feature_error(
            rate_sweep()["platen_speed__0.2"]["seed1"][1], rate_sweep()["reference"]["seed1"][1]
        )
        > 0.5
    )
    assert speed_point.failure_time_error == pytest.approx(0.0, abs=1e-12)  # compared as a strain
    study = table[table.study_setting].iloc[0]
    assert 0 < study.feature_error < 0.1 < study.rate_feature_error
    # the same-rate references are rows of their own: the rate's effect and no more
    references = table[table.knob == SAME_RATE_REFERENCE].set_index("value")
    assert list(references.index) == [0.1, 0.2]
    assert (references.feature_error == 0).all()
    assert references.rate_feature_error[0.2] > references.rate_feature_error[0.1] > 0


def test_the_rate_no_longer_hides_a_drift_of_the_features():
    # against the half-speed reference the study's and dt 1.0's curves err alike
    # (within FEATURE_SLACK), against the same-rate one dt 1.0 drifts far off
    runs = rate_sweep()
    half_speed = runs["reference"]["seed1"][1]
    assert feature_error(runs["dt_fraction__1.0"]["seed1"][1], half_speed) < (
        FEATURE_SLACK * feature_error(runs["study"]["seed1"][1], half_speed)
    )
    sweep = summarise(runs, RATE_BENCHMARK, Loading(dt_fraction=0.7))
    assert sweep.recommendation["recommended"]["dt_fraction"]["value"] == 0.7


def test_a_point_at_a_speed_no_reference_loads_at_is_refused_by_name():
    runs = rate_sweep()
    del runs[same_rate(0.2)]
    with pytest.raises(ValueError, match=r"platen_speed__0\.2 \(seed1\) loads at 0\.2 m/s"):
        summarise(runs, RATE_BENCHMARK, Loading(dt_fraction=0.7))
