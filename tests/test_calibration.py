"""Calibration on a cheap rock: reaches E and UCS targets in few runs, names a
target that its knob cannot reach, resumes an interrupted calibration, and
runs again on a repacked sample."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from failcast.calibration import CalibrationError, calibrate
from failcast.calibration_steps import (
    STIFFNESS_RATIO_BOUNDS,
    Targets,
    next_micro,
    voigt_poisson,
)
from failcast.simulation import pack_sample, run_compression
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK


@pytest.fixture(scope="module")
def reference(tmp_path_factory, liggghts):
    return run_compression(
        tmp_path_factory.mktemp("reference"), SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING
    ).summary


def stiffer_and_weaker(reference: dict) -> Targets:
    return Targets(
        youngs_modulus=1.4 * reference["youngs_modulus"],
        ucs=0.75 * reference["ucs"],
        poisson_ratio=reference["poisson_ratio"],
        poisson_tolerance=0.05,
    )


@pytest.fixture(scope="module")
def calibrated(reference, tmp_path_factory):
    """An uninterrupted calibration: its folder and report."""
    folder = tmp_path_factory.mktemp("calibrated")
    return folder, calibrate(
        folder, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, stiffer_and_weaker(reference), max_runs=6
    )


def test_reaches_e_and_ucs_targets_within_three_runs(reference, calibrated):
    tmp_path, report = calibrated
    targets = stiffer_and_weaker(reference)
    assert report["runs"] <= 3
    final = report["iterations"][-1]
    assert final["youngs_modulus"] == pytest.approx(targets.youngs_modulus, rel=0.02)
    assert final["ucs"] == pytest.approx(targets.ucs, rel=0.02)
    assert report["micro"]["E_b"] > SMALL_ROCK.E_b and report["micro"]["c_b"] < SMALL_ROCK.c_b
    saved = json.loads((tmp_path / "calibration.json").read_text())
    assert saved["micro"] == report["micro"] and len(saved["iterations"]) == report["runs"]


def without_wall_times(report: dict) -> dict:
    return {
        **report,
        "wall_time": None,
        "iterations": [{**i, "wall_time": None} for i in report["iterations"]],
    }


def test_an_interrupted_calibration_resumes_from_its_last_finished_iteration(
    reference, calibrated, tmp_path
):
    _, uninterrupted = calibrated
    assert uninterrupted["runs"] >= 2  # else nothing is left to resume
    targets = stiffer_and_weaker(reference)
    with pytest.raises(CalibrationError):  # stopped after its first iteration
        calibrate(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, targets, max_runs=1)
    first = tmp_path / "iteration_01" / "macro.json"
    finished_at = first.stat().st_mtime_ns
    resumed = calibrate(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, targets, max_runs=6)
    assert first.stat().st_mtime_ns == finished_at  # read back, not run again
    assert without_wall_times(resumed) == without_wall_times(uninterrupted)


def test_a_repacked_sample_runs_the_calibration_again(reference, tmp_path):
    # the probe of issue 32: the sample file changed under the same sample
    # settings, and the calibration read back the iterations made on the old one
    targets = stiffer_and_weaker(reference)
    sample_file, folder = tmp_path / "sample.data", tmp_path / "calibration"
    pack_sample(SMALL_CYLINDER, sample_file)

    def first_iteration() -> dict:
        with pytest.raises(CalibrationError):  # one run allowed: stops after it
            calibrate(
                folder,
                SMALL_CYLINDER,
                SMALL_ROCK,
                SMALL_LOADING,
                targets,
                max_runs=1,
                sample_file=sample_file,
            )
        summary = folder / "iteration_01" / "macro.json"
        return {"made": summary.stat().st_mtime_ns, **json.loads(summary.read_text())}

    before = first_iteration()
    assert first_iteration()["made"] == before["made"]  # the same file: read back
    pack_sample(dataclasses.replace(SMALL_CYLINDER, seed=SMALL_CYLINDER.seed + 1), sample_file)
    after = first_iteration()
    assert after["made"] != before["made"]  # run again on the new packing
    assert (after["bonds"], after["ucs"]) != (before["bonds"], before["ucs"])


def test_unreachable_poisson_ratio_is_reported(reference, tmp_path):
    targets = Targets(
        youngs_modulus=reference["youngs_modulus"],
        ucs=reference["ucs"],
        poisson_ratio=0.49,
        relative_tolerance=0.5,
    )
    with pytest.raises(CalibrationError, match="poisson_ratio"):
        calibrate(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, targets, max_runs=8)


def synthetic_rock(micro) -> dict:
    """A rock whose E, UCS and Poisson's ratio follow power laws in the knobs unlike
    the calibration's prior ones (E softer, UCS weaker, nu steeper in the ratio)."""
    ratio = micro.stiffness_ratio
    return {
        "youngs_modulus": 1.7 * micro.E_b * ratio**-0.45,
        "ucs": 3.1 * micro.c_b * ratio**-0.1,
        "poisson_ratio": 0.08 + 0.15 * math.log(ratio),
    }


def test_the_scaling_laws_reach_targets_on_a_rock_unlike_their_prior_in_three_runs():
    targets = Targets(youngs_modulus=25e9, ucs=120e6, poisson_ratio=0.26)
    runs, micro = [], SMALL_ROCK
    while len(runs) < 6:
        summary = synthetic_rock(micro)
        runs.append((micro, summary))
        if not targets.misses(summary):
            break
        micro = next_micro(runs, targets)
    assert not targets.misses(runs[-1][1]) and len(runs) <= 3


def test_a_met_poisson_ratio_holds_the_stiffness_ratio_and_e_b_and_c_b_scale():
    targets = Targets(youngs_modulus=20e9, ucs=100e6, poisson_ratio=0.25)
    met = {"youngs_modulus": 10e9, "ucs": 50e6, "poisson_ratio": 0.255}
    following = next_micro([(SMALL_ROCK, met)], targets)
    assert following.stiffness_ratio == pytest.approx(SMALL_ROCK.stiffness_ratio, rel=1e-12)
    assert following.E_b == pytest.approx(2 * SMALL_ROCK.E_b)  # E is proportional to E_b
    assert following.c_b == pytest.approx(2 * SMALL_ROCK.c_b)  # UCS to c_b
    assert following.nu_b == SMALL_ROCK.nu_b  # only the contact model's now


def test_a_poisson_target_beyond_reach_asks_for_the_bound_itself():
    start = dataclasses.replace(SMALL_ROCK, stiffness_ratio=5.0)
    run = {"youngs_modulus": 10e9, "ucs": 50e6, "poisson_ratio": 0.25}
    following = next_micro([(start, run)], Targets(10e9, 50e6, 0.49))
    assert following.stiffness_ratio == STIFFNESS_RATIO_BOUNDS[1]


def test_where_measured_laws_peak_the_ratio_is_the_root_nearest_the_last_run():
    # two runs whose Poisson's ratio over its Voigt estimate falls steeply (as d log /
    # d log ratio = -0.4): the law then peaks near a ratio of 3.9, above its values at
    # both bounds, so the target has two roots and neither bound brackets them
    level = 0.2 / voigt_poisson(2.5)
    runs = [
        (
            micro,
            {
                "youngs_modulus": 10e9,
                "ucs": 50e6,
                "poisson_ratio": level
                * (micro.stiffness_ratio / 2.5) ** -0.4
                * voigt_poisson(micro.stiffness_ratio),
            },
        )
        for micro in (dataclasses.replace(SMALL_ROCK, stiffness_ratio=r) for r in (2.5, 3.0))
    ]
    targets = Targets(10e9, 50e6, poisson_ratio=0.212, poisson_tolerance=0.001)
    assert 3.0 < next_micro(runs, targets).stiffness_ratio < 3.9


def test_a_starting_stiffness_ratio_outside_the_bounds_is_refused_before_any_run(tmp_path):
    start = dataclasses.replace(SMALL_ROCK, stiffness_ratio=1.0)
    targets = Targets(youngs_modulus=20e9, ucs=100e6, poisson_ratio=0.25)
    with pytest.raises(CalibrationError, match="starting stiffness ratio 1 is outside"):
        calibrate(tmp_path, SMALL_CYLINDER, start, SMALL_LOADING, targets)
    assert not any(tmp_path.iterdir())  # nothing packed, nothing run


def test_closest_mode_settles_at_the_bound_and_records_the_miss(reference, tmp_path):
    targets = Targets(
        youngs_modulus=reference["youngs_modulus"],
        ucs=reference["ucs"],
        poisson_ratio=0.49,
        relative_tolerance=0.5,
        poisson="closest",
    )
    report = calibrate(tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, targets, max_runs=8)
    assert report["micro"]["stiffness_ratio"] == pytest.approx(STIFFNESS_RATIO_BOUNDS[1])
    assert report["unreachable"]["poisson_ratio"] < 0.49


def test_poissons_ratio_grows_with_the_stiffness_ratio_in_the_voigt_estimate_s_shape(
    reference, tmp_path
):
    # softer shear springs (k_n/k_s up) let the sample bulge more, and by the
    # uniform-strain estimate's shape (1 - l)/(4 + l), l = k_s/k_n, which the
    # calibration's laws take: its level moves far less than Poisson's ratio itself
    ratios = [SMALL_ROCK.stiffness_ratio, 4.0, 7.0]
    poisson = [reference["poisson_ratio"]] + [
        run_compression(
            tmp_path / f"ratio_{ratio}",
            SMALL_CYLINDER,
            dataclasses.replace(SMALL_ROCK, stiffness_ratio=ratio),
            SMALL_LOADING,
        ).summary["poisson_ratio"]
        for ratio in ratios[1:]
    ]
    assert poisson[0] < poisson[1] < poisson[2], dict(zip(ratios, poisson))
    level = [nu / voigt_poisson(ratio) for nu, ratio in zip(poisson, ratios)]
    assert abs(math.log(level[2] / level[0])) < 0.3 * math.log(poisson[2] / poisson[0]), level
