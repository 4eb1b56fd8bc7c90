"""One compression run end to end: schema, the scaling laws calibration rests on,
quasi-static loading, determinism, the failure-time definition and bad input."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest
import yaml

import failcast
from failcast import config as configuration
from failcast.cli import main as rock_cli
from failcast.engine import EngineError
from failcast.macro import (
    DEFAULT_FAILURE,
    MacroError,
    StoppedBeforeFailure,
    failure_index,
    failure_time,
    macro_properties,
)
from failcast.parameters import MicroParameters
from failcast.quantities import CHECKPOINT_COLUMNS, FEATURES
from failcast.simulation import run_compression
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK, small_rock_config


def compress(folder, micro=SMALL_ROCK, **loading):
    settings = dataclasses.replace(SMALL_LOADING, **loading)
    return run_compression(folder, SMALL_CYLINDER, micro, settings, timeout=600)


@pytest.fixture(scope="module")
def reference(tmp_path_factory, liggghts):
    return compress(tmp_path_factory.mktemp("reference"))


@pytest.mark.engine
def test_run_writes_its_table_and_summary(reference):
    folder = reference.folder
    table = pd.read_parquet(folder / "checkpoints.parquet")
    assert list(table.columns) == CHECKPOINT_COLUMNS + ["time_to_failure"]
    assert (np.diff(table.step) == SMALL_LOADING.checkpoint_every).all()
    assert np.isfinite(table[FEATURES].to_numpy()).all()
    assert (np.diff(table.bonds) >= 0).all() and table.bonds.iloc[-1] > 0
    summary = json.loads((folder / "macro.json").read_text())
    for key in (
        "youngs_modulus",
        "ucs",
        "poisson_ratio",
        "critical_strain",
        "failure_time",
        "particles",
        "bonds",
        "time_step",
        "wall_time",
    ):
        assert np.isfinite(summary[key])
    assert 0.0 < summary["poisson_ratio"] < 0.5
    # the time step is the stated fraction of the engine's critical step
    log = (folder / "in.compression.log").read_text()
    critical = float(log.split("failcast: critical time step ")[1].split()[0])
    assert summary["time_step"] == pytest.approx(SMALL_LOADING.dt_fraction * critical, rel=1e-9)
    assert not list(folder.glob(".*partial"))


@pytest.mark.engine
def test_youngs_modulus_scales_linearly_with_bond_modulus(reference, tmp_path):
    doubled = compress(tmp_path, dataclasses.replace(SMALL_ROCK, E_b=2 * SMALL_ROCK.E_b))
    ratio = doubled.summary["youngs_modulus"] / reference.summary["youngs_modulus"]
    assert ratio == pytest.approx(2.0, rel=0.05)


@pytest.mark.engine
def test_strength_grows_with_cohesion_while_stiffness_barely_moves(reference, tmp_path):
    stronger = compress(tmp_path, dataclasses.replace(SMALL_ROCK, c_b=1.5 * SMALL_ROCK.c_b))
    assert stronger.summary["ucs"] > 1.2 * reference.summary["ucs"]
    assert stronger.summary["youngs_modulus"] == pytest.approx(
        reference.summary["youngs_modulus"], rel=0.05
    )


@pytest.mark.engine
def test_loading_is_quasi_static(reference, tmp_path):
    slower = compress(tmp_path, platen_speed=0.5 * SMALL_LOADING.platen_speed)
    assert slower.summary["ucs"] == pytest.approx(reference.summary["ucs"], rel=0.03)


@pytest.mark.engine
def test_same_seeds_give_the_same_run(reference, tmp_path):
    again = compress(tmp_path)
    pd.testing.assert_frame_equal(again.checkpoints, reference.checkpoints)


@pytest.mark.engine
def test_sorting_the_atoms_changes_the_run_by_round_off_only(reference, tmp_path):
    # the study sorts the atoms in space every 1000 steps (and at each
    # checkpoint's setup); never sorting keeps the packer's order, so the force
    # sums run in another order, which may change the last digits only
    unsorted = compress(tmp_path, sort_every=0)
    assert "atom_modify     map array sort 0 0" in (tmp_path / "in.compression").read_text()
    both = reference.checkpoints.merge(unsorted.checkpoints, on="step", suffixes=("", "_unsorted"))
    intact = both[both.broken_bonds == 0]
    assert len(intact) >= 3 and (intact.broken_bonds_unsorted == 0).all()
    drift = (intact.stress_unsorted - intact.stress).abs().max()
    assert drift <= 1e-9 * reference.summary["ucs"]
    assert unsorted.summary["youngs_modulus"] == pytest.approx(
        reference.summary["youngs_modulus"], rel=1e-7
    )


@pytest.mark.engine
def test_time_step_above_critical_is_refused_with_the_log_named(tmp_path, liggghts):
    with pytest.raises(EngineError, match="critical time step") as failure:
        compress(tmp_path, dt_fraction=1.5)
    assert str(tmp_path / "in.compression.log") in str(failure.value)
    assert not (tmp_path / "macro.json").exists()
    stop = json.loads((tmp_path / "stop.json").read_text())
    assert stop["stop_reason"] == "error" and "critical time step" in stop["refused"]


@pytest.mark.engine
def test_a_run_records_that_it_failed(reference):
    assert reference.summary["stop_reason"] == "failed"
    stop = json.loads((reference.folder / "stop.json").read_text())
    assert stop == {"stop_reason": "failed", "refused": None}


@pytest.mark.engine
def test_a_run_stopped_by_the_step_cap_is_refused(reference, tmp_path):
    # the reference's checkpoint before its stop: the stress was still above the stop level
    cap = reference.summary["steps"] - SMALL_LOADING.checkpoint_every
    with pytest.raises(StoppedBeforeFailure, match=f"loading.max_steps = {cap}") as refusal:
        compress(tmp_path, max_steps=cap)
    assert "raise loading.max_steps" in str(refusal.value)
    assert not (tmp_path / "macro.json").exists()
    assert json.loads((tmp_path / "stop.json").read_text())["stop_reason"] == "step_cap"


@pytest.mark.engine
def test_a_run_that_never_weakens_names_the_step_cap(tmp_path, liggghts):
    unbreakable = dataclasses.replace(SMALL_ROCK, c_b=1e12)
    with pytest.raises(StoppedBeforeFailure, match="step cap"):
        compress(tmp_path, unbreakable, max_steps=3000)


def test_bad_micro_parameters_are_named():
    with pytest.raises(ValueError, match="E_b"):
        MicroParameters(E_b=-1e9, nu_b=0.25, c_b=1e6, tan_phi_b=1.0)
    with pytest.raises(ValueError, match="nu_b"):
        MicroParameters(E_b=1e9, nu_b=0.7, c_b=1e6, tan_phi_b=1.0)


def test_inverted_radius_range_is_named(tmp_path):
    bad = dataclasses.replace(SMALL_CYLINDER, r_min=0.7e-3)
    with pytest.raises(ValueError, match="inverted"):
        run_compression(tmp_path, bad, SMALL_ROCK, SMALL_LOADING)


def synthetic_checkpoints(burst_at, peak_at, n=20):
    step = np.arange(1, n + 1) * 1000
    stress = np.where(
        np.arange(n) <= peak_at, np.arange(n) * 1e6, (2 * peak_at - np.arange(n)) * 1e6
    )
    broken = np.cumsum(np.where(np.arange(n) == burst_at, 50, 1))
    strain = np.arange(n) * 1e-4
    return pd.DataFrame(
        {
            "step": step,
            "time": step * 1e-8,
            "strain": strain,
            "stress": stress,
            "lateral_strain": 0.2 * strain,
            "broken_bonds": broken,
        }
    )


def test_the_legacy_failure_is_the_largest_breaking_burst_at_or_after_the_peak():
    table = synthetic_checkpoints(burst_at=12, peak_at=10)
    assert failure_index(table, "most_breaks") == 12
    macro = macro_properties(table)
    assert macro.peak_step == 11000
    # the summary's failure follows the configured definition, not the legacy one
    assert macro.failure_time == failure_time(table, DEFAULT_FAILURE)
    assert macro.failure_step == table.step.iloc[failure_index(table)]
    assert macro.youngs_modulus == pytest.approx(1e10)
    assert macro.poisson_ratio == pytest.approx(0.2)
    # a burst before the peak is damage, not the main crack
    assert failure_index(synthetic_checkpoints(burst_at=4, peak_at=10), "most_breaks") >= 10


def test_a_run_that_never_fails_is_reported():
    table = synthetic_checkpoints(burst_at=5, peak_at=25)
    with pytest.raises(MacroError, match="never dropped"):
        macro_properties(table)


def test_config_errors_name_the_key(tmp_path):
    config = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())
    config["loading"]["platen_sped"] = 0.1
    with pytest.raises(configuration.ConfigError, match="platen_sped"):
        configuration.validate(config)
    config = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())
    config["rocks"]["rock1"]["micro"]["E_b"] = -5.0
    with pytest.raises(configuration.ConfigError, match="E_b"):
        configuration.validate(config)
    config = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())
    config["rocks"]["rock2"]["geometry"]["r_min"] = 1e-3
    with pytest.raises(configuration.ConfigError, match="rock2.*inverted"):
        configuration.validate(config)


def test_an_unknown_contact_model_is_refused_by_name():
    config = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())
    config["loading"]["contact_model"] = "hooke"
    with pytest.raises(configuration.ConfigError, match="contact_model"):
        configuration.validate(config)
    with pytest.raises(ValueError, match="contact_model"):
        dataclasses.replace(SMALL_LOADING, contact_model="hooke")


@pytest.mark.engine
def test_one_rock_from_the_command_line(tmp_path, liggghts, capsys):
    config = small_rock_config()
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    assert (
        rock_cli(
            ["tiny", "--config", str(path), "--out", str(tmp_path / "run"), "--c_b", "50e6"]
            + ["--dumps"]
        )
        == 0
    )
    printed = capsys.readouterr()
    assert "ucs" in printed.out and (tmp_path / "run" / "checkpoints.parquet").exists()
    # --dumps: a frame per checkpoint (the config's dump_every is 0), for OVITO and ParaView
    frames = tmp_path / "run" / "dumps"
    checkpoints = len(pd.read_parquet(tmp_path / "run" / "checkpoints.parquet"))
    assert len(list(frames.glob("particles.*.gz"))) == checkpoints + 1  # and step 0
    assert len(list(frames.glob("particles.*.vtu"))) == checkpoints + 1
    assert (frames / "particles.pvd").exists() and (tmp_path / "run" / "final.data").exists()
    summary = json.loads((tmp_path / "run" / "macro.json").read_text())
    assert summary["micro"]["c_b"] == 50e6
    # a progress line per checkpoint on standard error, the peak reached being the UCS
    progress = [line for line in printed.err.splitlines() if line.startswith("step ")]
    assert len(progress) == len(pd.read_parquet(tmp_path / "run" / "checkpoints.parquet"))
    assert f"(peak so far {summary['ucs'] / 1e6:.2f})" in progress[-1]
    assert rock_cli(["nope", "--config", str(path), "--out", str(tmp_path / "x")]) == 1


def test_failcast_rock_tells_its_version_and_its_config_default(capsys):
    for flag in ("--version", "--help"):
        with pytest.raises(SystemExit) as done:
            rock_cli([flag])
        assert done.value.code == 0
    printed = " ".join(capsys.readouterr().out.split())
    assert printed.startswith(f"failcast-rock {failcast.__version__} usage: failcast-rock")
    assert "(default: config/config.yaml, in the current folder" in printed
    assert "--calibration CALIBRATION" in printed and "--stiffness_ratio" in printed


def test_a_calibration_report_that_is_not_there_is_named(tmp_path, capsys):
    missing = tmp_path / "rock1.json"
    arguments = ["rock1", "--config", str(configuration.DEFAULT_CONFIG), "--out", str(tmp_path)]
    assert rock_cli([*arguments, "--calibration", str(missing)]) == 1
    assert f"{missing} is not a readable JSON file" in capsys.readouterr().err
