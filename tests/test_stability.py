"""Numerical-stability stress tests: time step up to and past the critical one,
damping down to zero, loading up to dynamic, extreme but legal parameters.
Every failure mode is either within tolerance, refused by the engine's guard,
or caught by the run's sanity check: none produces silent garbage."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from failcast.bench.stability import CONVERGED_DT_FRACTION, STABILITY_LOADING
from failcast.engine import EngineError
from failcast.quantities import FEATURES
from failcast.sanity import UnphysicalRun
from failcast.simulation import run_compression
from small_rock import SMALL_CYLINDER, SMALL_ROCK


def compress(folder, micro=SMALL_ROCK, **loading):
    return run_compression(
        folder,
        SMALL_CYLINDER,
        micro,
        dataclasses.replace(STABILITY_LOADING, **loading),
        timeout=600,
    )


@pytest.fixture(scope="module")
def converged(tmp_path_factory, liggghts):
    return compress(tmp_path_factory.mktemp("converged"), dt_fraction=CONVERGED_DT_FRACTION)


def assert_physical(result):
    table = result.checkpoints
    assert np.isfinite(table[FEATURES + ["stress", "strain"]].to_numpy()).all()
    assert (
        table.particles.iloc[: int(table.stress.idxmax()) + 1] == result.summary["particles"]
    ).all()


@pytest.mark.parametrize("dt_fraction", [0.5, 1.0])
def test_time_steps_up_to_the_guard_stay_within_tolerance(converged, tmp_path, dt_fraction):
    result = compress(tmp_path, dt_fraction=dt_fraction)
    assert_physical(result)
    assert result.summary["youngs_modulus"] == pytest.approx(
        converged.summary["youngs_modulus"], rel=0.02
    )
    assert result.summary["ucs"] == pytest.approx(converged.summary["ucs"], rel=0.05)


def test_time_step_past_the_guard_is_refused(tmp_path, liggghts):
    with pytest.raises(EngineError, match="exceeds the safe fraction"):
        compress(tmp_path, dt_fraction=1.2)


def test_the_guard_allows_for_a_printed_time_step_and_no_more(tmp_path, liggghts):
    # the deck sets its time step from the critical estimate as printed text,
    # which may come back larger in its last digits than the estimate itself
    compress(tmp_path / "rounding", dt_fraction=1.0, dt_safety=1.0 - 1e-14)
    with pytest.raises(EngineError, match="exceeds the safe fraction"):
        compress(tmp_path / "over", dt_fraction=1.0, dt_safety=1.0 - 1e-6)


def test_a_platen_too_stiff_for_the_time_step_is_refused_naming_the_stable_spring(
    tmp_path, liggghts
):
    """The guard counts a particle's platen spring with its bonds: a platen
    500 times an r_max bond's stiffness is unstable at the study's time step
    (the smallest particles on it would be thrown off), and the refusal names
    the stiffest spring that particle could take."""
    with pytest.raises(EngineError, match="particle on a wall") as refusal:
        compress(tmp_path, platen_stiffness=500.0)
    message = str(refusal.value)
    stable = float(message.split("stable up to a wall spring of ")[1].split()[0])
    spring = float(message.split("the wall's spring ")[1].split()[0])
    assert 0 < stable < spring


def test_blow_up_past_the_guard_is_caught_not_silent(tmp_path, liggghts):
    # with the guard lifted, 2.5 times the critical step breaks down: the
    # integrator makes energy and throws particles out, and the run is rejected
    with pytest.raises(
        UnphysicalRun,
        match="exceeds the .* work the platens did|particles left the sample before failure",
    ):
        compress(tmp_path, dt_fraction=2.5, dt_safety=5.0)
    assert not (tmp_path / "macro.json").exists()


def test_no_damping_stays_physical(converged, tmp_path):
    result = compress(tmp_path, dataclasses.replace(SMALL_ROCK, damping=0.0), dt_fraction=0.25)
    assert_physical(result)
    assert result.summary["youngs_modulus"] == pytest.approx(
        converged.summary["youngs_modulus"], rel=0.02
    )


def test_dynamic_loading_stays_finite_and_shows_rate_dependence(converged, tmp_path):
    result = compress(
        tmp_path, platen_speed=2.0, ramp_steps=200, dt_fraction=0.25, checkpoint_every=20
    )
    assert_physical(result)
    # twenty times the paper's rate: no longer quasi-static, the strength rises
    assert result.summary["ucs"] > 1.03 * converged.summary["ucs"]


@pytest.mark.parametrize(
    "changes", [{"E_b": 1e12, "c_b": 2e9}, {"tan_phi_b": 10.0}, {"nu_b": 0.0}, {"nu_b": 0.49}]
)
def test_extreme_but_legal_parameters_run_cleanly(tmp_path, liggghts, changes):
    result = compress(tmp_path, dataclasses.replace(SMALL_ROCK, **changes))
    assert_physical(result)
    assert result.summary["ucs"] > 0 and 0 < result.summary["critical_strain"] < 0.1
