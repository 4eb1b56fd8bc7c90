"""Editing a study safely: bad config is refused up front with its key named,
run identity follows the rock's id, unreadable results are named with the
command that redoes them, and every engine failure says why."""

from __future__ import annotations

import copy
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from failcast import config as configuration
from failcast import engine, study
from failcast.dataset import assemble
from failcast.outputs import OutputError, read_json
from failcast.sample_size import estimated_particles

REPO = Path(__file__).resolve().parents[1]
DEFAULT = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())


def refused(edit) -> str:
    """The ConfigError message of the default config with ``edit`` applied."""
    config = copy.deepcopy(DEFAULT)
    edit(config)
    with pytest.raises(configuration.ConfigError) as error:
        configuration.validate(config)
    return str(error.value)


# ---- cross-checks at validation time


def test_integers_written_as_floats_are_refused_with_their_key():
    message = refused(lambda c: c["study"].update(training_runs=4.0))
    assert "study.training_runs" in message and "4.0" in message
    message = refused(lambda c: c["loading"].update(checkpoint_every=200.0))
    assert "loading.checkpoint_every" in message and "200.0" in message
    message = refused(lambda c: c["learning"]["grid"].update(n_estimators=[100.0]))
    assert "learning.grid.n_estimators[0]" in message


def test_calibration_needs_the_laboratory_ranges_it_aims_at():
    message = refused(lambda c: c["rocks"]["rock1"]["laboratory"].pop("poisson_ratio"))
    assert "rocks.rock1.laboratory.poisson_ratio" in message
    config = copy.deepcopy(DEFAULT)
    config["rocks"]["rock1"]["laboratory"].pop("poisson_ratio")
    config["calibration"]["enabled"] = False
    configuration.validate(config)  # without calibration nothing aims at it


def test_a_changed_micro_parameter_must_stay_in_its_range():
    message = refused(lambda c: c["rocks"]["rock1"].update(significant_change={"nu_b": 2.5}))
    assert "rocks.rock1.significant_change.nu_b" in message and "2.5" in message
    assert "0.625" in message  # the nu_b the run would get
    # a training draw of nu_b = 0.25 x (1 +- 1.0) would reach 0.5
    message = refused(
        lambda c: (
            c["rocks"]["rock2"]["micro"].update(nu_b=0.45)
            or c["study"]["designs"]["generalise"]["spread"].update(nu_b=0.2)
        )
    )
    assert "study.designs.generalise.spread.nu_b" in message
    assert "rocks.rock2.micro.nu_b" in message


def test_folds_are_no_more_than_the_runs_they_fold():
    message = refused(lambda c: c["learning"].update(folds=100))
    assert "learning.folds" in message and "100" in message and "32 training runs" in message


def test_the_time_step_fraction_must_pass_the_engine_guard():
    message = refused(lambda c: c["loading"].update(dt_fraction=5))
    assert "loading.dt_fraction: 5" in message and "loading.dt_safety 1.0" in message
    message = refused(lambda c: c["tradeoff"]["knobs"].update(dt_fraction=[1.5]))
    assert "tradeoff.knobs.dt_fraction: 1.5" in message


def test_a_time_step_past_the_stable_one_is_refused_even_with_the_guard_lifted():
    # issue 32: 20x critical, allowed by dt_safety 20, ended in "Bond atoms missing"
    message = refused(lambda c: c["loading"].update(dt_fraction=20.0, dt_safety=20.0))
    assert message == (
        "loading.dt_fraction: 20.0 is above 1.4, the largest fraction of the critical time "
        "step at which runs stayed stable (docs/performance.md#stability): a larger step "
        "blows the sample apart, whatever dt_safety allows"
    )


def test_the_checkpoints_must_fit_below_the_step_cap():
    # issue 32: with 5000 and 1000 the run went to step 5000, then was refused for making energy
    message = refused(lambda c: c["loading"].update(checkpoint_every=5000, max_steps=1000))
    assert message.startswith("loading.checkpoint_every: 5000 is more than loading.max_steps 1000")
    message = refused(lambda c: c["loading"].update(checkpoint_every=5000, max_steps=20000))
    assert "fewer than 10 checkpoints within loading.max_steps 20000" in message
    message = refused(lambda c: c["loading"].update(ramp_steps=20000, max_steps=20000))
    assert message.startswith("loading.ramp_steps: 20000 is not below loading.max_steps 20000")
    message = refused(lambda c: c["tradeoff"]["knobs"].update(checkpoint_every=[500000]))
    assert message.startswith("tradeoff.knobs.checkpoint_every: 500000 is more than loading")


def test_a_bond_gap_tolerance_beyond_a_contact_is_refused():
    message = refused(lambda c: c["sample"].update(gap_tolerance=50))
    assert message == (
        "sample.gap_tolerance: 50 is greater than the maximum of 0.5 (allowed: number, >= 0, <= 0.5)"
    )


def test_a_schema_error_is_one_line_with_the_dotted_key_and_the_nearest_known_one():
    # it used to print the whole schema, 158 lines, with no path
    message = refused(lambda c: c["loading"].update(platen_sped=0.1))
    assert message.startswith(
        "loading.platen_sped: unknown key; did you mean 'platen_speed'? known: platen_speed, "
    )
    assert len(message.splitlines()) == 1
    message = refused(lambda c: c["calibration"].update(poisson="nearest"))
    assert message == (
        "calibration.poisson: 'nearest' is not one of ['required', 'closest'] "
        "(allowed: required, closest)"
    )
    assert refused(lambda c: c["rocks"]["rock1"]["laboratory"].update(ucs=[1.0])) == (
        "rocks.rock1.laboratory.ucs: [1.0] is too short (allowed: list of number (2 items))"
    )


def test_a_sample_too_large_is_refused_with_its_cost_until_the_limit_is_raised():
    # tens of millions of particles used to start silently
    huge = {"radius": 100e-3, "height": 200e-3}
    message = refused(lambda c: c["rocks"]["rock2"]["geometry"].update(huge))
    assert message.startswith("rocks.rock2.geometry: an estimated 21,368,9")
    assert "GB of memory and" in message and "days of engine time per run" in message
    assert "raise sample.max_particles to run it" in message
    config = copy.deepcopy(DEFAULT)
    config["rocks"]["rock2"]["geometry"].update(huge)
    config["sample"]["max_particles"] = 30_000_000
    configuration.validate(config)  # confirmed
    message = refused(lambda c: c.update(size_effect={"sizes": [{"scale": 10.0, "seeds": 1}]}))
    assert message.startswith("size_effect.sizes scale 10.0 x rocks.rock1.geometry: an estimated")


def test_the_estimate_of_a_samples_particles_is_near_the_papers_counts():
    for rock_id, rock in DEFAULT["rocks"].items():
        estimate = estimated_particles(rock["geometry"])
        assert estimate == pytest.approx(rock["paper"]["particles"], rel=0.13), rock_id


def test_a_bad_geometry_override_is_blamed_on_the_override():
    override = {"radius": 1.5e-3, "height": 6e-3, "r_min": 0.7e-3, "r_max": 0.6e-3}
    message = refused(lambda c: c["sample"].update(geometry_override=override))
    assert message == (
        "sample.geometry_override: radius range inverted "
        "(sample.geometry_override.r_min 0.0007 > sample.geometry_override.r_max 0.0006)"
    )
    too_big = {**override, "r_min": 0.3e-3, "r_max": 2e-3}
    message = refused(lambda c: c["sample"].update(geometry_override=too_big))
    assert message.splitlines()[0] == (
        "sample.geometry_override.r_max: 0.002 does not fit the cylinder (radius 0.0015, "
        "height 0.006)"
    )


def test_the_largest_particle_must_fit_the_cylinder():
    message = refused(lambda c: c["rocks"]["rock3"]["geometry"].update(r_max=6e-3))
    assert "rocks.rock3.geometry.r_max: 0.006" in message and "radius 0.005" in message


def test_tradeoff_names_must_be_known():
    message = refused(lambda c: c["tradeoff"]["reference"].update(dt_fractoin=0.2))
    assert "tradeoff.reference.dt_fractoin" in message
    message = refused(lambda c: c["tradeoff"]["knobs"].update(skin_fractoin=[0.2]))
    assert "tradeoff.knobs.skin_fractoin" in message
    message = refused(lambda c: c["tradeoff"].update(rock="rock9"))
    assert "tradeoff.rock: 'rock9'" in message


def test_the_old_benchmark_section_is_refused_with_its_new_name():
    message = refused(lambda c: c.update(benchmark=c.pop("tradeoff")))
    assert "'benchmark:'" in message and "'tradeoff:'" in message


def test_two_rocks_cannot_claim_one_paper_number():
    message = refused(lambda c: c["rocks"]["rock3"]["paper"].update(number=1))
    assert "rocks.rock3.paper.number: 1 is also rocks.rock1.paper.number" in message


def test_a_key_given_twice_is_refused(tmp_path):
    text = configuration.DEFAULT_CONFIG.read_text().replace(
        "  stop_fraction: 0.6\n", "  stop_fraction: 0.6\n  stop_fraction: 0.3\n"
    )
    path = tmp_path / "config.yaml"
    path.write_text(text)
    with pytest.raises(configuration.ConfigError, match="'stop_fraction' given twice"):
        configuration.load(path)


# ---- run identity


def test_runs_and_their_draws_follow_the_rock_id_not_its_place():
    config = configuration.validate(copy.deepcopy(DEFAULT))
    runs = study.plan(config)
    reordered = copy.deepcopy(DEFAULT)
    reordered["rocks"] = {rock: reordered["rocks"][rock] for rock in ("rock4", "rock2", "rock1")}
    rerun = study.plan(configuration.validate(reordered))
    assert set(rerun) < set(runs)
    for run_id, spec in rerun.items():
        assert spec == runs[run_id], run_id
    assert {"rock2_test1", "rock2_test2"} <= set(rerun)


def test_the_paper_names_its_tests_through_the_rocks_number():
    rocks = {**DEFAULT["rocks"], "new": {"name": "a rock the paper does not have"}}
    assert study.paper_test_name(rocks, "rock2_test1") == "test21"
    assert study.paper_test_name(rocks, "rock4_test2") == "test42"
    assert study.paper_test_name(rocks, "new_test1") is None
    assert study.paper_test_name(rocks, "rock1_train01") is None


def test_normalised_params_do_not_depend_on_key_order():
    shuffled = {"b": 1, "a": {"d": [{"y": 1, "x": 2}], "c": 3}}
    ordered = {"a": {"c": 3, "d": [{"x": 2, "y": 1}]}, "b": 1}
    assert repr(configuration.normalised(shuffled)) == repr(ordered)


# ---- outputs validated on read


@pytest.fixture
def run_folder(tmp_path):
    folder = tmp_path / "results" / "runs" / "rock1_train01"
    folder.mkdir(parents=True)
    # a run that peaks and fails: every failure definition finds its event
    stress = [1.0, 2.0, 3.0, 1.0, 0.5]
    pd.DataFrame(
        {
            "step": [1000, 2000, 3000, 4000, 5000],
            "time": [1e-5, 2e-5, 3e-5, 4e-5, 5e-5],
            "stress": stress,
            "broken_bonds": [0, 1, 5, 40, 60],
        }
    ).to_parquet(folder / "checkpoints.parquet", index=False)
    (folder / "macro.json").write_text(
        '{"run": "rock1_train01", "rock": "rock1", "split": "training", "kind": "training",'
        ' "design": "paper", "sample": {"seed": 1}}\n'
    )
    return folder


def test_a_truncated_table_is_named_with_the_command_that_redoes_it(run_folder):
    table = run_folder / "checkpoints.parquet"
    assert len(assemble([table])) == 5
    table.write_bytes(table.read_bytes()[: table.stat().st_size // 2])
    with pytest.raises(OutputError) as error:
        assemble([table])
    assert str(table) in str(error.value)
    assert f"snakemake --cores 2 --forcerun {table}" in str(error.value)


def test_a_directory_where_a_summary_belongs_is_named(run_folder):
    summary = run_folder / "macro.json"
    summary.unlink()
    summary.mkdir()
    with pytest.raises(OutputError, match="is a directory") as error:
        read_json(summary)
    assert f"--forcerun {summary}" in str(error.value)


# ---- engine failures carry a reason


def test_a_binary_that_cannot_run_is_an_engine_error(tmp_path):
    deck = tmp_path / "in.nothing"
    deck.write_text("print hello\n")
    not_executable = tmp_path / "liggghts"
    not_executable.write_text("not a program\n")
    with pytest.raises(engine.EngineError, match="not an executable"):
        engine.run_deck(deck, binary=not_executable)
    # a program that is not LIGGGHTS: it exits 0 and writes no log
    stub = tmp_path / "stub"
    stub.write_text("#!/bin/sh\nexit 0\n")
    stub.chmod(0o755)
    with pytest.raises(engine.EngineError, match="without writing its log"):
        engine.run_deck(deck, binary=stub)


def test_a_failure_without_an_error_line_gives_the_last_lines(tmp_path):
    deck = tmp_path / "in.nothing"
    deck.write_text("print hello\n")
    crashing = tmp_path / "crashing"
    crashing.write_text(
        "#!/bin/sh\necho 'reading the data file'\necho 'out of memory' >&2\nexit 3\n"
    )
    crashing.chmod(0o755)
    with pytest.raises(engine.EngineError) as error:
        engine.run_deck(deck, binary=crashing)
    assert "exit 3" in str(error.value) and "reading the data file" in str(error.value)


def test_a_failed_start_of_open_mpi_is_named_by_its_first_message(tmp_path):
    deck = tmp_path / "in.nothing"
    deck.write_text("print hello\n")
    frame = "-" * 74
    failing_start = tmp_path / "failing_start"
    failing_start.write_text(
        "#!/bin/sh\n"
        f"echo '{frame}' >&2\n"
        "echo 'A call to mkdir was unable to create the desired directory:' >&2\n"
        "echo '  Directory: /tmp/ompi.vm.0/jf.0/1' >&2\n"
        f"echo '{frame}' >&2\n"
        "for i in 1 2 3 4 5 6; do echo '*** An error occurred in MPI_Init' >&2; done\n"
        "exit 1\n"
    )
    failing_start.chmod(0o755)
    with pytest.raises(engine.EngineError) as error:
        engine.run_deck(deck, binary=failing_start)
    assert (
        "Open MPI could not start it: A call to mkdir was unable to create the desired "
        "directory: Directory: /tmp/ompi.vm.0/jf.0/1"
    ) in str(error.value)
    # a run that started and failed is not blamed on its start
    failing_start.write_text(
        failing_start.read_text().replace("An error occurred in MPI_Init", "rank 0 ended")
    )
    with pytest.raises(engine.EngineError) as error:
        engine.run_deck(deck, binary=failing_start)
    assert "could not start" not in str(error.value)


def _engine_processes_in(folder: Path) -> list[int]:
    """Ids of the processes running in ``folder`` (the engine this test started)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if Path(os.readlink(entry / "cwd")) == folder:
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


@pytest.mark.engine
def test_a_killed_engine_names_the_signal(tmp_path, liggghts):
    deck = tmp_path / "in.long"
    # a loop long enough to be killed while it runs
    deck.write_text("variable i loop 100000000\nlabel again\nnext i\njump SELF again\n")
    failure = {}

    def run():
        try:
            engine.run_deck(deck, binary=liggghts)
        except engine.EngineError as error:
            failure["message"] = str(error)

    runner = threading.Thread(target=run)
    runner.start()
    deadline = time.time() + 120
    while time.time() < deadline and not _engine_processes_in(tmp_path.resolve()):
        time.sleep(0.1)
    for pid in _engine_processes_in(tmp_path.resolve()):
        os.kill(pid, signal.SIGKILL)
    runner.join(timeout=120)
    assert "killed by SIGKILL" in failure["message"]
    assert str(tmp_path.resolve() / "in.long.log") in failure["message"]


# ---- the engine record names the build, not a path


def _python(*code: str, cache: Path, **kwargs) -> subprocess.CompletedProcess:
    env = {**os.environ, "FAILCAST_CACHE": str(cache), "PYTHONPATH": str(REPO / "src")}
    return subprocess.run(
        [sys.executable, *code],
        env=env,
        capture_output=True,
        text=True,
        cwd=kwargs.pop("cwd", None),
        **kwargs,
    )


@pytest.mark.engine
def test_a_moved_engine_cache_is_repaired_by_failcast_engine_build(tmp_path, liggghts):
    key = engine.build_key()
    first = tmp_path / "first-cache"
    (first / "engine" / key).mkdir(parents=True)
    shutil.copy2(liggghts, first / "engine" / key / "liggghts")
    record = tmp_path / "liggghts.json"
    recorded = _python(
        "-c",
        "import sys; from failcast.engine.builder import write_record; write_record(sys.argv[1])",
        str(record),
        cache=first,
    )
    assert recorded.returncode == 0, recorded.stderr
    deck = tmp_path / "in.hello"
    deck.write_text("print 'the engine runs'\n")
    run_from_record = (
        "-c",
        "import sys; from failcast.engine import binary_from_record, "
        "run_deck; run_deck(sys.argv[2], binary=binary_from_record(sys.argv[1]))",
        str(record),
        str(deck),
    )
    moved = tmp_path / "moved-cache"
    first.rename(moved)
    build = _python("-m", "failcast.engine", "build", cache=moved)  # finds the moved binary
    assert build.returncode == 0, build.stderr
    ran = _python(*run_from_record, cache=moved)
    assert ran.returncode == 0, ran.stderr
    assert "the engine runs" in (tmp_path / "in.hello.log").read_text()
    # an emptied cache: the error says the one command that rebuilds it
    (moved / "engine" / key).rename(moved / "engine" / "elsewhere")
    missing = _python(*run_from_record, cache=moved)
    assert missing.returncode != 0
    assert "is missing" in missing.stderr and "run `failcast-engine build`" in missing.stderr
