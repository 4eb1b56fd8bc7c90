"""What the engine costs per particle-step, from LIGGGHTS' own loop timers.

``failcast-bench engine`` compresses the dense cylinder (about 5000
particles) and reports the cost per particle-step on one core before and
after the stress peak, with the engine's build time.  It runs the sample at
cautious settings, then with one change at a time up to the study's, and
with ``--baseline BINARY`` (repeatable) first on other engine builds at the
cautious settings, so every speed-up is a ratio measured in one invocation.
``--side-by-side ROUNDS`` also runs each baseline beside this engine, both
at once on a core each, swapping cores every round: where the machine's
speed drifts between runs, the two runs of a round still see the same
machine; each round says whether both printed bitwise the same checkpoints.
With ``--deck FOLDER`` (a run's folder) the side-by-side rounds run copies
of that deck instead of the cylinder, and nothing else runs.

``failcast-bench catalogue --rounds N`` runs the cylinder at the study's
settings with the break catalogue (BONDGRAN's fix bond/breaks) and without,
side by side on this engine: what the catalogue costs.

``failcast-bench window`` runs the cylinder at the study's settings with its
window statistics (the ``memory`` features) sampled as the study does and
once: what the in-deck window statistics cost.
"""

from __future__ import annotations

import dataclasses
import json
import os
import resource
import shutil
import statistics
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd

from failcast import engine
from failcast.bench.samples import DENSE_CYLINDER, DENSE_ROCK, packed_dense_cylinder
from failcast.engine.loop_timers import cost_per_particle_step, loop_segments, steady_segments
from failcast.parameters import Loading, Sample
from failcast.simulation import run_compression

# a time step well inside the stable range, a broken pair's contact on the
# step after its break and the Hertz contact every build has, then one change at
# a time up to the study's settings.  The deck leaves the bond conventions at
# the engine's defaults: a baseline build runs its own.
# The break catalogue (fix bond/breaks) is off there too, so that builds
# before it run the same deck.
CAUTIOUS_SETTINGS = Loading(
    dt_fraction=0.5, contact_delay=1, contact_model="hertz", break_catalogue=False
)
STUDY_WITHOUT_CATALOGUE = dataclasses.replace(Loading(), break_catalogue=False)
SETTINGS_STEPS = [
    ("cautious settings (dt 0.5 x critical, contact_delay 1, Hertz contact)", CAUTIOUS_SETTINGS),
    ("time step 0.7 x critical", dataclasses.replace(CAUTIOUS_SETTINGS, dt_fraction=0.7)),
    ("study settings (also the linear contact), no break catalogue", STUDY_WITHOUT_CATALOGUE),
    ("study settings with the break catalogue", Loading()),
]


def timed_run(folder: Path, loading: Loading, binary: Path | None, sample_file: Path) -> dict:
    """One compression of the dense cylinder (packed in ``sample_file``): its cost and its result.

    Besides LIGGGHTS' loop (wall) times, the engine's CPU time (user and system,
    from the operating system's account of finished child processes): on a
    shared machine wall times follow the load, CPU times far less."""
    cpu_before = _children_cpu_seconds()
    run = loop_costs(folder, loading, binary, sample_file)
    cpu_seconds = _children_cpu_seconds() - cpu_before
    run["cpu_us_per_particle_step"] = round(1e6 * cpu_seconds / run.pop("particle_steps"), 4)
    return run


def loop_costs(
    folder: Path,
    loading: Loading,
    binary: Path | None,
    sample_file: Path,
    sample: Sample = DENSE_CYLINDER,
) -> dict:
    """One compression of ``sample`` (by default the dense cylinder), packed in
    ``sample_file``: its loop timers' cost per particle-step before and after
    the peak, and its result."""
    result = run_compression(
        folder, sample, DENSE_ROCK, loading, binary=binary, sample_file=sample_file
    )
    segments = loop_segments(folder / "in.compression.log")
    peak = result.summary["peak_step"]
    before = [s for s in segments if s["end_step"] <= peak]
    after = [s for s in segments if s["end_step"] > peak]
    return {
        "engine": str(binary or engine.binary_path()),
        "dt_fraction": loading.dt_fraction,
        "contact_delay": loading.contact_delay,
        "particles": result.summary["particles"],
        "bonds": result.summary["bonds"],
        "steps": result.summary["steps"],
        "peak_step": peak,
        "time_step_s": result.summary["time_step"],
        "wall_time_s": round(result.summary["wall_time"], 2),
        "us_per_particle_step_before_peak": round(cost_per_particle_step(before), 4),
        "us_per_particle_step_after_peak": round(cost_per_particle_step(after), 4),
        "particle_steps": sum(s["steps"] * s["atoms"] for s in segments),
        "youngs_modulus_GPa": round(result.summary["youngs_modulus"] / 1e9, 3),
        "ucs_MPa": round(result.summary["ucs"] / 1e6, 2),
    }


def _children_cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# what a run writes into its folder, left out when a deck is copied to run again
RUN_OUTPUTS = ("*.log", "checkpoints.*", "breaks.*", "dumps", "macro.json", "stop.json")


def deck_costs(deck: Path, folder: Path, binary: Path | None) -> dict:
    """The run folder ``deck`` copied to ``folder`` and its ``in.compression`` run
    again on one rank: the loop timers' cost per particle-step over its steady
    segments."""
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(deck, folder, ignore=shutil.ignore_patterns(*RUN_OUTPUTS))
    log = engine.run_deck(folder / "in.compression", binary=binary)
    return {
        "us_per_particle_step_whole_run": round(cost_per_particle_step(steady_segments(log)), 4)
    }


def side_by_side(
    folder: Path,
    baseline: Path,
    rounds: int,
    sample_file: Path | None = None,
    deck: Path | None = None,
    loadings: tuple[Loading, Loading] = (CAUTIOUS_SETTINGS, CAUTIOUS_SETTINGS),
) -> dict:
    """``baseline`` and this engine run at the same time, each pinned to a core of
    its own (the cores swapped every round), ``rounds`` times: the dense cylinder
    (packed in ``sample_file``) at the baseline's and this engine's ``loadings``
    (both the cautious settings unless given), or copies of the run folder
    ``deck``.  Per round both costs (before and after the peak, or over the
    deck's whole run), their ratios (baseline over this engine), and whether
    both printed bitwise the same checkpoints; and the ratios' range."""
    cores = two_cores("side-by-side runs")

    def costs(run_folder: Path, binary: Path | None, loading: Loading) -> dict:
        if deck is not None:
            return deck_costs(deck, run_folder, binary)
        return loop_costs(run_folder, loading, binary, sample_file)

    phases = ("whole_run",) if deck is not None else ("before_peak", "after_peak")
    per_round = []
    for number in range(rounds):
        cores_now = cores if number % 2 == 0 else cores[::-1]
        folders = folder / f"round{number}_baseline", folder / f"round{number}_this"
        theirs, ours = at_once_on(
            cores_now,
            lambda: costs(folders[0], baseline, loadings[0]),
            lambda: costs(folders[1], None, loadings[1]),
        )
        row = {
            "baseline_core": cores_now[0],
            "this_core": cores_now[1],
            "same_checkpoints": same_file(*(f / "checkpoints.txt" for f in folders)),
        }
        for phase in phases:
            key = f"us_per_particle_step_{phase}"
            row[f"baseline_{key}"], row[f"this_{key}"] = theirs[key], ours[key]
            row[f"speedup_{phase}"] = round(theirs[key] / ours[key], 3)
        if "wall_time_s" in ours:  # a whole compression: its end of run's writing too
            row["baseline_wall_time_s"], row["this_wall_time_s"] = (
                theirs["wall_time_s"],
                ours["wall_time_s"],
            )
        per_round.append(row)
    summary = {
        f"speedup_{phase}_{name}": round(reduce([r[f"speedup_{phase}"] for r in per_round]), 3)
        for phase in phases
        for name, reduce in (("min", min), ("median", statistics.median), ("max", max))
    }
    return {"baseline": str(baseline), "rounds": per_round, **summary}


def catalogue_benchmark(folder: Path, rounds: int) -> dict:
    """What the break catalogue costs: the dense cylinder at the study's settings
    without it and with it, on this engine, side by side ``rounds`` times.  Per
    round and phase the cost ratio, with over without (``side_by_side``'s
    speed-up inverted; the loop timers leave out the end of each run command,
    where the catalogue is written, so also the whole run's wall time), and
    whether the catalogue left the checkpoints bitwise as they were; the breaks
    it recorded."""
    sample_file = packed_dense_cylinder(folder)
    beside = side_by_side(
        folder,
        engine.binary_path(),
        rounds,
        sample_file,
        loadings=(STUDY_WITHOUT_CATALOGUE, Loading()),
    )
    ratios = {
        phase: [round(1.0 / row[f"speedup_{phase}"], 3) for row in beside["rounds"]]
        for phase in ("before_peak", "after_peak")
    }
    ratios["wall"] = [
        round(row["this_wall_time_s"] / row["baseline_wall_time_s"], 3) for row in beside["rounds"]
    ]
    return {
        **beside,
        **{
            f"cost_ratio_on_off_{phase}_{name}": round(reduce(values), 3)
            for phase, values in ratios.items()
            for name, reduce in (("min", min), ("median", statistics.median), ("max", max))
        },
        "breaks_recorded": len(pd.read_parquet(folder / "round0_this" / "breaks.parquet")),
    }


def at_once_on(cores: list[int], first, second) -> tuple:
    """``first()`` and ``second()`` run at the same time, each in a thread pinned
    to its core of ``cores`` (an engine process started there inherits it):
    their results."""

    def pinned(core: int, work):
        os.sched_setaffinity(0, {core})
        return work()

    with ThreadPoolExecutor(max_workers=2) as pool:
        started = [pool.submit(pinned, core, work) for core, work in zip(cores, (first, second))]
        return tuple(future.result() for future in started)


def two_cores(what: str) -> list[int]:
    cores = sorted(os.sched_getaffinity(0))[:2]
    if len(cores) < 2:
        raise ValueError(f"{what} need 2 cores; this process may use {len(cores)}")
    return cores


def same_file(first: Path, second: Path) -> bool:
    return first.exists() and second.exists() and first.read_bytes() == second.read_bytes()


def engine_benchmark(
    folder: Path, baselines: list[Path] = (), side_by_side_rounds: int = 0, deck: Path | None = None
) -> dict:
    if deck is not None:
        if not side_by_side_rounds or not baselines:
            raise ValueError(
                "--deck runs side by side only: give --side-by-side ROUNDS and a --baseline"
            )
        return {
            "deck": str(deck),
            "side_by_side": [
                side_by_side(
                    folder / f"side_by_side{index}", binary, side_by_side_rounds, deck=deck
                )
                for index, binary in enumerate(baselines)
            ],
        }
    variants = [
        (f"baseline {binary}, cautious settings", CAUTIOUS_SETTINGS, binary) for binary in baselines
    ]
    variants += [(f"this engine, {name}", loading, None) for name, loading in SETTINGS_STEPS]
    sample_file = packed_dense_cylinder(folder)
    runs = {}
    for index, (name, loading, binary) in enumerate(variants):
        runs[name] = timed_run(folder / f"variant{index}", loading, binary, sample_file)
    first = next(iter(runs.values()))
    for run in runs.values():  # speed-ups against the first variant, same sample
        run["speedup_wall"] = round(first["wall_time_s"] / run["wall_time_s"], 3)
        for phase in ("before_peak", "after_peak"):
            key = f"us_per_particle_step_{phase}"
            run[f"speedup_per_particle_step_{phase}"] = round(first[key] / run[key], 3)
    beside = (
        [
            side_by_side(folder / f"side_by_side{index}", binary, side_by_side_rounds, sample_file)
            for index, binary in enumerate(baselines)
        ]
        if side_by_side_rounds
        else []
    )
    build_record = engine.binary_path().parent / "build.json"
    return {
        "runs": runs,
        "side_by_side": beside,
        "engine_build": json.loads(build_record.read_text()) if build_record.exists() else None,
    }


def window_benchmark(folder: Path) -> dict:
    """Cost per particle-step with the window statistics sampled as the study
    does (``loading.window_samples`` times per checkpoint interval), and once
    (their cost is the difference)."""
    sample_file = packed_dense_cylinder(folder)
    runs = {
        f"{samples} sample(s) per window": timed_run(
            folder / f"samples{samples}", Loading(window_samples=samples), None, sample_file
        )
        for samples in (1, Loading().window_samples)
    }
    once, full = runs.values()
    extra = {
        f"extra_{key}": round(full[key] - once[key], 4)
        for key in (
            "us_per_particle_step_before_peak",
            "us_per_particle_step_after_peak",
            "cpu_us_per_particle_step",
        )
    }
    return {
        "runs": runs,
        **extra,
        "extra_cpu_share": round(
            extra["extra_cpu_us_per_particle_step"] / once["cpu_us_per_particle_step"], 4
        ),
    }
