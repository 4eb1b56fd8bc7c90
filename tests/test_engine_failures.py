"""Engine failures that name their cause (issue 32, item 4).

A time step 20x critical (allowed once dt_safety was raised) failed with
"Bond atoms 8 44 missing on proc 0", and a sample whose grains overlap
massively with "Divide by 0 in variable formula": the engine's words, with
nothing about why.  Overlapping grains are now refused before the engine
starts, naming the worst pair, and the engine's two messages come led by
their likely cause.
"""

from __future__ import annotations

import dataclasses
import json
import re

import pytest

from failcast.datafile import read_data_file, write_data_file
from failcast.engine import EngineError
from failcast.quantities import CHECKPOINT_COLUMNS
from failcast.sanity import UnphysicalRun
from failcast.simulation import pack_sample, run_compression, with_likely_cause
from small_rock import SMALL_CYLINDER, SMALL_LOADING, SMALL_ROCK

# the engine's own lines, as they ended the two probes' logs
BOND_ATOMS_MISSING = (
    "LIGGGHTS failed on run/in.compression: ERROR on proc 0: Bond atoms 101 286 missing on "
    "proc 0 at step 5 (../neigh_bond.cpp:96)\nlog: run/in.compression.log"
)
DIVIDE_BY_ZERO = (
    "LIGGGHTS failed on run/in.compression: ERROR: Divide by 0 in variable formula "
    "(../variable.cpp:1594)\nlog: run/in.compression.log"
)


def checkpoint_file(rows: list[tuple[int, int]]) -> str:
    """A checkpoint file as the deck prints it, of (step, particles) rows."""
    lines = [" ".join(CHECKPOINT_COLUMNS)]
    for step, particles in rows:
        values = dict.fromkeys(CHECKPOINT_COLUMNS, 0.0) | {"step": step, "particles": particles}
        lines.append(" ".join(str(values[column]) for column in CHECKPOINT_COLUMNS))
    return "\n".join(lines) + "\n"


def test_the_engines_words_for_a_blow_up_come_led_by_the_likely_cause(tmp_path):
    loading = dataclasses.replace(SMALL_LOADING, dt_fraction=20.0, dt_safety=20.0)
    explained = str(with_likely_cause(EngineError(BOND_ATOMS_MISSING), tmp_path, 323, loading))
    assert explained.splitlines()[0] == (
        "the run blew up: bonded particles flew further apart than LIGGGHTS follows them; "
        "likely cause: a time step or platen stiffness past stability (loading.dt_fraction "
        "20.0 of the critical step, stable up to 1.4; loading.platen_stiffness 10.0)"
    )
    assert explained.endswith(BOND_ATOMS_MISSING)
    # the probe's last checkpoints: the sample had flown apart
    (tmp_path / "checkpoints.txt").write_text(checkpoint_file([(250, 4), (500, 3)]))
    explained = str(with_likely_cause(EngineError(DIVIDE_BY_ZERO), tmp_path, 323, SMALL_LOADING))
    assert explained.splitlines()[0].startswith(
        "the sample flew apart (3 of 323 particles left at step 500); likely cause: grains "
        "that overlap at the start (the sample file), or a time step or platen stiffness"
    )
    other = EngineError("LIGGGHTS failed on run/in.compression: killed by SIGKILL")
    assert with_likely_cause(other, tmp_path, 323, SMALL_LOADING) is other


# the engine is built but never started: a run's record hashes its binary
def test_overlapping_grains_are_refused_before_the_engine_starts(tmp_path, liggghts):
    packed = tmp_path / "packed.data"
    pack_sample(SMALL_CYLINDER, packed)
    spheres = read_data_file(packed)
    edited = tmp_path / "edited.data"  # the probe: every grain's diameter doubled
    write_data_file(edited, dataclasses.replace(spheres, radii=2 * spheres.radii))
    with pytest.raises(UnphysicalRun) as refusal:
        run_compression(
            tmp_path / "run",
            SMALL_CYLINDER,
            SMALL_ROCK,
            SMALL_LOADING,
            sample_file=edited,
            binary=liggghts,
        )
    message = str(refusal.value)
    assert message.startswith(f"{edited}: particles ")
    assert "overlap by 150.0% of the smaller radius" in message
    assert "no packing leaves more than 1%" in message
    assert not (tmp_path / "run" / "in.compression.log").exists()  # the engine never started
    assert json.loads((tmp_path / "run" / "stop.json").read_text())["refused"] == message


@pytest.mark.engine
def test_a_time_step_past_critical_is_reported_as_a_blow_up_of_the_time_step(tmp_path, liggghts):
    loading = dataclasses.replace(SMALL_LOADING, dt_fraction=20.0, dt_safety=20.0)
    with pytest.raises(EngineError) as failure:
        run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, loading, timeout=300)
    first, engine_line, _ = str(failure.value).splitlines()
    assert first.startswith("the run blew up:") and "loading.dt_fraction 20.0" in first
    assert "Bond atoms" in engine_line and "missing" in engine_line
    stop = json.loads((tmp_path / "stop.json").read_text())
    assert stop["refused"] == str(failure.value)


@pytest.mark.engine
def test_a_platen_too_stiff_for_the_time_step_is_refused_naming_the_stable_one(tmp_path, liggghts):
    loading = dataclasses.replace(SMALL_LOADING, platen_stiffness=1e5)
    with pytest.raises(EngineError) as failure:
        run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, loading, timeout=300)
    message = str(failure.value)
    assert "critical time step of a particle on a wall" in message
    stable = float(re.search(r"stable up to a wall spring of (\S+) N/m", message).group(1))
    used = float(re.search(r"the wall's spring (\S+) N/m", message).group(1))
    assert 0 < stable < used


@pytest.mark.engine
def test_a_sample_flung_apart_by_its_platens_names_the_particles_left(tmp_path, liggghts):
    # past the guard on purpose: the platens' spring is then far too stiff for the step
    loading = dataclasses.replace(SMALL_LOADING, platen_stiffness=1e5, dt_safety=100.0)
    with pytest.raises(UnphysicalRun) as failure:
        run_compression(tmp_path, SMALL_CYLINDER, SMALL_ROCK, loading, timeout=300)
    assert re.fullmatch(
        r"\d+ particles left the sample before failure \(step \d+\)", str(failure.value)
    )


def test_a_run_on_a_missing_engine_is_refused_in_one_line(tmp_path):
    with pytest.raises(EngineError, match=r"is missing: run `failcast-engine build`") as raised:
        run_compression(
            tmp_path, SMALL_CYLINDER, SMALL_ROCK, SMALL_LOADING, binary=tmp_path / "no-engine"
        )
    assert "\n" not in str(raised.value)
