"""Benchmarks that report numbers (never timed assertions).

``failcast-bench engine`` compresses a dense bonded cylinder of about 5000
particles and reports the cost per particle-step on one core before and
after the stress peak, from LIGGGHTS' own loop timers, with the engine's
build time.  It runs the same sample at cautious settings (time step 0.5 x
critical, a broken pair's contact on the step after its break), then with
one change at a time up to the study's, and with ``--baseline BINARY``
(repeatable) first on other engine builds at the cautious settings, so
every speed-up is a ratio measured in one invocation.  With ``--side-by-side
ROUNDS`` each baseline also runs beside this engine, both at the same time on
a core each, swapping cores every round: where the machine's speed drifts
between runs, the two runs of a round still see the same machine.  Each round
also says whether the two runs printed bitwise the same checkpoints.  With
``--deck FOLDER`` (a run's folder: its ``in.compression`` and what the deck
reads, such as a ``failcast-bench scaling`` or a study run) the side-by-side
rounds run copies of that deck instead of the cylinder, and nothing else runs.

``failcast-bench window`` runs the dense cylinder at the study's settings
twice in one invocation, its window statistics (the ``memory`` features)
sampled ``loading.window_samples`` times per checkpoint interval and once, and
reports the cost per particle-step of each and their difference: what the
in-deck window statistics cost.

``failcast-bench stability`` sweeps the time step of a small test rock up to
and past the engine's guard (lifted where needed with ``dt_safety``), then
runs it without damping, at twenty times the loading rate and with extreme
but legal bond parameters, and reports per case the relative change of E and
UCS against a run at 0.25 x critical, or which check stopped the run: the
engine's guard or the run's sanity check.

``failcast-bench packing`` packs the config's rocks with the project's packer
and with GenGeo and tabulates them side by side (``failcast.packing_bench``).

``failcast-bench scaling`` packs one rock at about 1k, 5k, 20k and 80k
particles and reports the cost per particle-step and the memory per particle
on 1 and 2 MPI ranks, and the parallel efficiency (``failcast.scaling``).

``failcast-bench contention --deck FOLDER`` runs copies of a run folder's deck
on one core while the other core does nothing, arithmetic alone, or reads
streamed through memory, in interleaved rounds: how much of the engine's cost
is set by the cache and memory it shares with whatever else runs on the host.
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from failcast import config as configuration
from failcast import engine
from failcast.atomic import write_text
from failcast.loop_timers import cost_per_particle_step, loop_segments, steady_segments
from failcast.macro import MacroError
from failcast.packers import PACKERS
from failcast.packing_bench import packing_benchmark
from failcast.parameters import Loading, MicroParameters, Sample
from failcast.sanity import UnphysicalRun
from failcast.scaling import STEPS, TARGET_PARTICLES, scaling_benchmark
from failcast.simulation import pack_sample, run_compression

# rock 2's geometry with slightly smaller grains: about 5000 particles
DENSE_CYLINDER = Sample(radius=5e-3, height=20e-3, r_min=0.235e-3, r_max=0.47e-3,
                        density=2655.0, seed=1)
DENSE_ROCK = MicroParameters(E_b=30e9, nu_b=0.25, c_b=60e6, tan_phi_b=1.0)

# a cheap rock (also the tests'): a few hundred particles that fail within
# ~10,000 steps
SMALL_CYLINDER = Sample(radius=2.5e-3, height=10e-3, r_min=0.3e-3, r_max=0.6e-3,
                        density=2500.0, seed=11)
SMALL_ROCK = MicroParameters(E_b=20e9, nu_b=0.25, c_b=40e6, tan_phi_b=1.0)
# the stability runs: finer checkpoints, since large time steps reach failure
# within a few thousand steps; results are compared with a converged time step
STABILITY_LOADING = Loading(checkpoint_every=200)
CONVERGED_DT_FRACTION = 0.25
# (time step / critical estimate, the guard's dt_safety): up to the default
# guard, one refused by it, then past it with the guard lifted
STABILITY_STEPS = [(0.5, 1.0), (0.7, 1.0), (1.0, 1.0), (1.2, 1.0), (1.4, 2.0), (1.7, 2.0),
                   (2.0, 3.0), (2.5, 3.0)]
# (case, micro-parameter changes, loading changes) at the study's time step
STRESS_CASES = [
    ("no damping", {"damping": 0.0}, {}),
    ("20x loading rate", {}, {"platen_speed": 2.0, "ramp_steps": 200, "checkpoint_every": 20}),
    ("E_b 1e12 Pa, c_b 2e9 Pa", {"E_b": 1e12, "c_b": 2e9}, {}),
    ("tan_phi_b 10", {"tan_phi_b": 10.0}, {}),
    ("nu_b 0", {"nu_b": 0.0}, {}),
    ("nu_b 0.49", {"nu_b": 0.49}, {}),
]


# a time step well inside the stable range, a broken pair's contact on the
# step after its break and the Hertz contact every build has, then one change at
# a time up to the study's settings.  The deck leaves the bond conventions at
# the engine's defaults: a baseline build runs its own.
CAUTIOUS_SETTINGS = Loading(dt_fraction=0.5, contact_delay=1, contact_model="hertz")
SETTINGS_STEPS = [
    ("cautious settings (dt 0.5 x critical, contact_delay 1, Hertz contact)", CAUTIOUS_SETTINGS),
    ("time step 0.7 x critical", dataclasses.replace(CAUTIOUS_SETTINGS, dt_fraction=0.7)),
    ("study settings (also the linear contact)", Loading()),
]


def packed_dense_cylinder(folder: Path) -> Path:
    """The dense cylinder packed once into ``folder``, for all of a benchmark's
    runs: the packing is deterministic, and a run then starts with its engine."""
    folder.mkdir(parents=True, exist_ok=True)
    sample_file = folder / "dense_cylinder.data"
    pack_sample(DENSE_CYLINDER, sample_file)
    return sample_file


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


def loop_costs(folder: Path, loading: Loading, binary: Path | None, sample_file: Path) -> dict:
    """One compression of the dense cylinder (packed in ``sample_file``): its loop
    timers' cost per particle-step before and after the peak, and its result."""
    result = run_compression(folder, DENSE_CYLINDER, DENSE_ROCK, loading, binary=binary,
                             sample_file=sample_file)
    segments = loop_segments(folder / "in.compression.log")
    peak = result.summary["peak_step"]
    before = [s for s in segments if s["end_step"] <= peak]
    after = [s for s in segments if s["end_step"] > peak]
    return {
        "engine": str(binary or engine.binary_path()),
        "dt_fraction": loading.dt_fraction, "contact_delay": loading.contact_delay,
        "particles": result.summary["particles"], "bonds": result.summary["bonds"],
        "steps": result.summary["steps"], "peak_step": peak,
        "wall_time_s": round(result.summary["wall_time"], 2),
        "us_per_particle_step_before_peak": round(cost_per_particle_step(before), 4),
        "us_per_particle_step_after_peak": round(cost_per_particle_step(after), 4),
        "particle_steps": sum(s["steps"] * s["atoms"] for s in segments),
        "youngs_modulus_GPa": round(result.summary["youngs_modulus"] / 1e9, 3),
        "ucs_MPa": round(result.summary["ucs"] / 1e6, 2),
    }


def _children_cpu_seconds() -> float:
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# what a run writes into its folder, left out when a deck is copied to run again
RUN_OUTPUTS = ("*.log", "checkpoints.*", "macro.json", "stop.json")


def deck_costs(deck: Path, folder: Path, binary: Path | None) -> dict:
    """The run folder ``deck`` copied to ``folder`` and its ``in.compression`` run
    again on one rank: the loop timers' cost per particle-step over its steady
    segments."""
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(deck, folder, ignore=shutil.ignore_patterns(*RUN_OUTPUTS))
    log = engine.run_deck(folder / "in.compression", binary=binary)
    return {"us_per_particle_step_whole_run": round(cost_per_particle_step(steady_segments(log)), 4)}


def side_by_side(folder: Path, baseline: Path, rounds: int, sample_file: Path | None = None,
                 deck: Path | None = None) -> dict:
    """``baseline`` and this engine run at the same time, each pinned to a core of
    its own (the cores swapped every round), ``rounds`` times: the dense cylinder
    (packed in ``sample_file``) at the cautious settings, or copies of the run
    folder ``deck``.  Per round both costs (before and after the peak, or over
    the deck's whole run), their ratios (baseline over this engine), and whether
    both printed bitwise the same checkpoints; and the ratios' range."""
    cores = _two_cores("side-by-side runs")

    def pinned(run_folder: Path, binary: Path | None, core: int) -> dict:
        # the affinity of this thread, which the engine's process inherits
        os.sched_setaffinity(0, {core})
        if deck is not None:
            return deck_costs(deck, run_folder, binary)
        return loop_costs(run_folder, CAUTIOUS_SETTINGS, binary, sample_file)

    phases = ("whole_run",) if deck is not None else ("before_peak", "after_peak")
    per_round = []
    for number in range(rounds):
        cores_now = cores if number % 2 == 0 else cores[::-1]
        folders = folder / f"round{number}_baseline", folder / f"round{number}_this"
        with ThreadPoolExecutor(max_workers=2) as pool:
            theirs = pool.submit(pinned, folders[0], baseline, cores_now[0])
            ours = pool.submit(pinned, folders[1], None, cores_now[1])
            theirs, ours = theirs.result(), ours.result()
        row = {"baseline_core": cores_now[0], "this_core": cores_now[1],
               "same_checkpoints": _same_file(*(f / "checkpoints.txt" for f in folders))}
        for phase in phases:
            key = f"us_per_particle_step_{phase}"
            row[f"baseline_{key}"], row[f"this_{key}"] = theirs[key], ours[key]
            row[f"speedup_{phase}"] = round(theirs[key] / ours[key], 3)
        per_round.append(row)
    summary = {f"speedup_{phase}_{name}": round(reduce([r[f"speedup_{phase}"] for r in per_round]), 3)
               for phase in phases
               for name, reduce in (("min", min), ("median", statistics.median), ("max", max))}
    return {"baseline": str(baseline), "rounds": per_round, **summary}


def _two_cores(what: str) -> list[int]:
    cores = sorted(os.sched_getaffinity(0))[:2]
    if len(cores) < 2:
        raise ValueError(f"{what} need 2 cores; this process may use {len(cores)}")
    return cores


def _same_file(first: Path, second: Path) -> bool:
    return first.exists() and second.exists() and first.read_bytes() == second.read_bytes()


# what runs on the other core while the deck runs: nothing; arithmetic in
# registers (that core busy, the memory left alone); and reads streamed over
# 256 MB, far past any cache (the last-level cache and memory bandwidth taken)
CO_RUNNERS = {
    "none": None,
    "arithmetic": "while True: pass",
    "memory stream": "import numpy as np\nbuffer = np.ones(2**25)\nwhile True: buffer.sum()",
}


PR_SET_PDEATHSIG = 1  # prctl(2): the signal a process gets when its parent ends


def _co_runner(code: str, core: int) -> subprocess.Popen:
    """``code`` in a Python process of its own, on ``core`` from its first step,
    and killed when this process ends: a co-runner outliving a killed benchmark
    would keep a core busy for good."""
    def pinned_and_tied() -> None:
        os.sched_setaffinity(0, {core})
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    return subprocess.Popen([sys.executable, "-c", code], preexec_fn=pinned_and_tied)


def contention_benchmark(folder: Path, deck: Path, rounds: int) -> dict:
    """Copies of the run folder ``deck`` on one core beside each co-runner of
    ``CO_RUNNERS`` on the other, ``rounds`` times in turn (so the machine's drift
    falls on all of them alike): each run's cost per particle-step, each
    co-runner's median and its ratio to the lone runs' median, and whether every
    run printed the deck's own checkpoints."""
    if rounds < 1:
        raise ValueError("contention needs --rounds of at least 1")
    deck_core, other_core = _two_cores("contention runs")
    own_cores = os.sched_getaffinity(0)
    runs = []
    for number in range(rounds):
        for name, code in CO_RUNNERS.items():
            run_folder = folder / f"round{number}_{name.replace(' ', '_')}"
            co_runner = _co_runner(code, other_core) if code else None
            try:
                # the affinity of this thread, which the engine's process inherits
                os.sched_setaffinity(0, {deck_core})
                cost = deck_costs(deck, run_folder, None)["us_per_particle_step_whole_run"]
            finally:
                os.sched_setaffinity(0, own_cores)
                if co_runner:
                    co_runner.kill()
                    co_runner.wait()
            runs.append({"round": number, "co_runner": name, "us_per_particle_step": cost,
                         "same_checkpoints": _same_file(deck / "checkpoints.txt",
                                                        run_folder / "checkpoints.txt")})
    medians = {name: statistics.median(r["us_per_particle_step"] for r in runs if r["co_runner"] == name)
               for name in CO_RUNNERS}
    return {"deck": str(deck), "runs": runs,
            "median_us_per_particle_step": {name: round(cost, 4) for name, cost in medians.items()},
            "median_against_none": {name: round(cost / medians["none"], 3) for name, cost in medians.items()},
            "all_same_checkpoints": all(r["same_checkpoints"] for r in runs)}


def engine_benchmark(folder: Path, baselines: list[Path] = (), side_by_side_rounds: int = 0,
                     deck: Path | None = None) -> dict:
    if deck is not None:
        if not side_by_side_rounds or not baselines:
            raise ValueError("--deck runs side by side only: give --side-by-side ROUNDS and a --baseline")
        return {"deck": str(deck),
                "side_by_side": [side_by_side(folder / f"side_by_side{index}", binary,
                                              side_by_side_rounds, deck=deck)
                                 for index, binary in enumerate(baselines)]}
    variants = [(f"baseline {binary}, cautious settings", CAUTIOUS_SETTINGS, binary)
                for binary in baselines]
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
    beside = [side_by_side(folder / f"side_by_side{index}", binary, side_by_side_rounds, sample_file)
              for index, binary in enumerate(baselines)] if side_by_side_rounds else []
    build_record = engine.binary_path().parent / "build.json"
    return {"runs": runs, "side_by_side": beside,
            "engine_build": json.loads(build_record.read_text()) if build_record.exists() else None}


def window_benchmark(folder: Path) -> dict:
    """Cost per particle-step with the window statistics sampled as the study
    does (``loading.window_samples`` times per checkpoint interval), and once
    (their cost is the difference)."""
    sample_file = packed_dense_cylinder(folder)
    runs = {f"{samples} sample(s) per window": timed_run(
                folder / f"samples{samples}", Loading(window_samples=samples), None, sample_file)
            for samples in (1, Loading().window_samples)}
    once, full = runs.values()
    extra = {f"extra_{key}": round(full[key] - once[key], 4)
             for key in ("us_per_particle_step_before_peak", "us_per_particle_step_after_peak",
                         "cpu_us_per_particle_step")}
    return {"runs": runs, **extra,
            "extra_cpu_share": round(extra["extra_cpu_us_per_particle_step"]
                                     / once["cpu_us_per_particle_step"], 4)}


def stability_benchmark(folder: Path) -> dict:
    loading = STABILITY_LOADING
    reference = run_compression(folder / "reference", SMALL_CYLINDER, SMALL_ROCK,
                                dataclasses.replace(loading, dt_fraction=CONVERGED_DT_FRACTION)).summary

    def outcome(name: str, micro: MicroParameters, case_loading: Loading) -> dict:
        try:
            summary = run_compression(folder / name, SMALL_CYLINDER, micro, case_loading).summary
        except (engine.EngineError, UnphysicalRun, MacroError) as stopped:
            return {"outcome": type(stopped).__name__,
                    "message": str(stopped).splitlines()[0][:300]}
        return {"outcome": "ran",
                "youngs_modulus_change": round(summary["youngs_modulus"] / reference["youngs_modulus"] - 1, 5),
                "ucs_change": round(summary["ucs"] / reference["ucs"] - 1, 5)}

    steps = [{"dt_fraction": dt_fraction, "dt_safety": dt_safety,
              **outcome(f"dt_{dt_fraction}", SMALL_ROCK, dataclasses.replace(
                  loading, dt_fraction=dt_fraction, dt_safety=dt_safety))}
             for dt_fraction, dt_safety in STABILITY_STEPS]
    cases = [{"case": case, **outcome(f"case_{index}", dataclasses.replace(SMALL_ROCK, **micro),
                                      dataclasses.replace(loading, **changes))}
             for index, (case, micro, changes) in enumerate(STRESS_CASES)]
    return {"reference": {"dt_fraction": CONVERGED_DT_FRACTION, "youngs_modulus": reference["youngs_modulus"],
                          "ucs": reference["ucs"]}, "time_steps": steps, "stress_cases": cases}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-bench", description=__doc__.split("\n")[0])
    parser.add_argument("benchmark", choices=["engine", "window", "stability", "packing", "scaling",
                                              "contention"])
    parser.add_argument("--folder", type=Path, default=None,
                        help="where the runs go (default results/benchmarks/<benchmark>)")
    parser.add_argument("--baseline", type=Path, action="append", default=[],
                        help="another engine binary to run first (repeatable): engine, at the "
                             "cautious settings; scaling, at every size")
    parser.add_argument("--side-by-side", type=int, default=0, metavar="ROUNDS",
                        help="engine: also run each baseline and this engine at the same time, "
                             "a core each, ROUNDS times (the cores swapped every round)")
    parser.add_argument("--deck", type=Path, default=None, metavar="FOLDER",
                        help="engine: run the side-by-side rounds on copies of this run folder's "
                             "in.compression (and nothing else) instead of the dense cylinder; "
                             "contention: the deck to run")
    parser.add_argument("--rounds", type=int, default=6,
                        help="contention: rounds of the deck beside each co-runner (default 6)")
    parser.add_argument("--config", type=Path, default=configuration.DEFAULT_CONFIG,
                        help="packing: the config whose rocks, seed and GenGeo settings are used")
    parser.add_argument("--rock", action="append", default=None,
                        help="packing: only this rock (repeatable; default all); "
                             "scaling: the rock (default the config's size_effect.rock)")
    parser.add_argument("--seed", type=int, default=None,
                        help="packing: the packing seed (default the config's sample.seed)")
    parser.add_argument("--packer", action="append", choices=PACKERS, default=None,
                        help="packing: only this packer (repeatable; default all, failcast first); "
                             "scaling: the packer (default the config's sample.packer)")
    parser.add_argument("--calibration", type=Path, default=None,
                        help="scaling: a calibration report whose micro-parameters to use "
                             "(default the config's)")
    parser.add_argument("--steps", type=int, default=STEPS,
                        help=f"scaling: steps per run (default {STEPS})")
    parser.add_argument("--particles", type=int, action="append", default=None,
                        help="scaling: a particle count to aim at (repeatable; default "
                             f"{', '.join(map(str, TARGET_PARTICLES))})")
    args = parser.parse_args(argv)
    args.folder = args.folder or Path("results/benchmarks") / args.benchmark
    if args.benchmark == "engine":
        report = engine_benchmark(args.folder, args.baseline, args.side_by_side, args.deck)
    elif args.benchmark == "window":
        report = window_benchmark(args.folder)
    elif args.benchmark == "contention":
        if args.deck is None:
            parser.error("contention needs --deck FOLDER")
        report = contention_benchmark(args.folder, args.deck, args.rounds)
    elif args.benchmark == "stability":
        report = stability_benchmark(args.folder)
    elif args.benchmark == "scaling":
        config = configuration.load(args.config)
        report = scaling_benchmark(args.folder, config, (args.rock or [config["size_effect"]["rock"]])[0],
                                   args.calibration, tuple(args.particles or TARGET_PARTICLES),
                                   steps=args.steps, packer=(args.packer or [None])[0],
                                   baselines=args.baseline)
    else:
        report = packing_benchmark(args.folder, configuration.load(args.config), args.seed,
                                   args.rock, tuple(args.packer or PACKERS))
    text = json.dumps(report, indent=2) + "\n"
    write_text(args.folder / "report.json", text)
    sys.stdout.write(report["markdown"] + "\n" if "markdown" in report else text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
