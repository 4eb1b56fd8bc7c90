"""``failcast-bench``: benchmarks that report numbers (never timed assertions).

Each sub-command has its own ``--help`` and writes ``report.json`` (and its
tables) into ``results/benchmarks/<sub-command>/`` unless ``--folder`` says
otherwise:

- ``engine``: the engine's cost per particle-step on the dense cylinder,
  against other builds in one invocation, or side by side (``bench.engine``);
- ``catalogue``: what the break catalogue costs, side by side (``bench.engine``);
- ``window``: what the in-deck window statistics cost (``bench.engine``);
- ``lammps``: this engine against LAMMPS' BPM package on a hold-out sample,
  side by side (``bench.lammps``);
- ``stability``: the small test rock at and past the time-step guard, and at
  extreme settings (``bench.stability``);
- ``packing``: the project's packer and GenGeo side by side (``bench.packing``);
- ``scaling``: cost and memory per particle as samples grow (``bench.scaling``);
- ``contention``: one deck beside nothing, arithmetic or a memory stream on
  the other core (``bench.contention``);
- ``grid``: the grid search on the config's grid and on a smaller one, under
  each protocol's folds (``bench.grid``);
- ``starts``: lone engine ranks started several at a time, sharing Open MPI's
  session folder or each with its own (``bench.starts``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from failcast import config as configuration
from failcast.atomic import write_text
from failcast.bench.contention import contention_benchmark
from failcast.bench.engine import catalogue_benchmark, engine_benchmark, window_benchmark
from failcast.bench.grid import grid_benchmark
from failcast.bench.lammps import lammps_benchmark
from failcast.bench.packing import packing_benchmark
from failcast.bench.scaling import STEPS, TARGET_PARTICLES, scaling_benchmark
from failcast.bench.stability import stability_benchmark
from failcast.bench.starts import starts_benchmark
from failcast.learning.settings import LearningSettings
from failcast.packers import PACKERS
from failcast.quantities import FEATURE_SETS
from failcast.schema import schema_problem
from failcast.startup import check_command_checkout, user_errors


def _engine(args) -> dict:
    return engine_benchmark(args.folder, args.baseline, args.side_by_side, args.deck)


def _catalogue(args) -> dict:
    return catalogue_benchmark(args.folder, args.rounds)


def _window(args) -> dict:
    return window_benchmark(args.folder)


def _lammps(args) -> dict:
    return lammps_benchmark(args.folder, args.rounds)


def _stability(args) -> dict:
    return stability_benchmark(args.folder)


def _packing(args) -> dict:
    return packing_benchmark(
        args.folder,
        configuration.load(args.config),
        args.seed,
        args.rock,
        tuple(args.packer or PACKERS),
    )


def _scaling(args) -> dict:
    config = configuration.load(args.config)
    rock = args.rock or config["size_effect"]["rock"]
    configuration.rock(config, rock)  # refused here, before any packing, if unknown
    return scaling_benchmark(
        args.folder,
        config,
        rock,
        args.calibration,
        tuple(args.particles or TARGET_PARTICLES),
        steps=args.steps,
        packer=args.packer,
        baselines=args.baseline,
    )


def _contention(args) -> dict:
    return contention_benchmark(args.folder, args.deck, args.rounds)


def _grid(args) -> dict:
    config = configuration.load(args.config)
    settings = LearningSettings(**configuration.normalised(config["learning"]), n_jobs=2)
    try:
        candidate = json.loads(args.candidate)
    except json.JSONDecodeError as error:
        raise ValueError(f"--candidate is not JSON: {error}") from None
    # the schema's learning.grid says what a grid may hold, before any search runs
    problem = schema_problem({**config, "learning": {**config["learning"], "grid": candidate}})
    if problem:
        raise ValueError(f"--candidate: {problem}")
    return grid_benchmark(
        args.folder, args.dataset, settings, candidate, tuple(args.features or FEATURE_SETS)
    )


def _starts(args) -> dict:
    return starts_benchmark(args.folder, args.starts, args.at_once)


def existing(kind: str):
    """An argparse type: a path to an existing file or folder (``kind``), refused in one line."""

    def path(text: str) -> Path:
        found = Path(text)
        if not (found.is_dir() if kind == "folder" else found.is_file()):
            raise argparse.ArgumentTypeError(f"no {kind} {text}")
        return found

    return path


def parser() -> argparse.ArgumentParser:
    """The command line: one sub-command per benchmark, each with its own options."""
    top = argparse.ArgumentParser(prog="failcast-bench", description=__doc__.split("\n")[0])
    commands = top.add_subparsers(dest="benchmark", required=True, metavar="BENCHMARK")

    def command(name: str, run, help_text: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text, description=help_text)
        sub.set_defaults(run=run)
        sub.add_argument(
            "--folder",
            type=Path,
            default=Path("results/benchmarks") / name,
            help=f"where the runs and the report go (default results/benchmarks/{name})",
        )
        return sub

    def config_option(sub: argparse.ArgumentParser) -> None:
        sub.add_argument(
            "--config",
            type=Path,
            default=configuration.DEFAULT_CONFIG,
            help="the config whose rocks and settings are used (default config/config.yaml)",
        )

    engine = command(
        "engine",
        _engine,
        "the engine's cost per particle-step on the dense "
        "cylinder, at cautious settings, then one change at a time up to the study's",
    )
    engine.add_argument(
        "--baseline",
        type=existing("file"),
        action="append",
        default=[],
        metavar="BINARY",
        help="another engine binary to run first at the cautious settings (repeatable)",
    )
    engine.add_argument(
        "--side-by-side",
        type=int,
        default=0,
        metavar="ROUNDS",
        help="also run each baseline and this engine at the same time, a core "
        "each, ROUNDS times (the cores swapped every round)",
    )
    engine.add_argument(
        "--deck",
        type=existing("folder"),
        default=None,
        metavar="FOLDER",
        help="run the side-by-side rounds on copies of this run folder's "
        "in.compression (and nothing else) instead of the dense cylinder",
    )
    catalogue = command(
        "catalogue",
        _catalogue,
        "what the break catalogue costs: the dense cylinder at the study's settings "
        "with it and without, side by side on this engine",
    )
    catalogue.add_argument(
        "--rounds",
        type=int,
        default=2,
        help="side-by-side rounds, the cores swapped each (default 2)",
    )
    command("window", _window, "what the window statistics (the memory features) cost")
    lammps = command(
        "lammps",
        _lammps,
        "this engine against LAMMPS' bonded-particle model (BPM) on a hold-out sample, "
        "side by side",
    )
    lammps.add_argument(
        "--rounds",
        type=int,
        default=2,
        help="side-by-side rounds, the cores swapped each (default 2)",
    )
    command(
        "stability",
        _stability,
        "the small test rock at and past the time-step guard, "
        "without damping, at 20x the loading rate and with extreme bond parameters",
    )
    packing = command(
        "packing", _packing, "the project's packer and GenGeo side by side on the config's rocks"
    )
    config_option(packing)
    packing.add_argument(
        "--rock", action="append", default=None, help="only this rock (repeatable; default all)"
    )
    packing.add_argument(
        "--seed", type=int, default=None, help="the packing seed (default the config's sample.seed)"
    )
    packing.add_argument(
        "--packer",
        action="append",
        choices=PACKERS,
        default=None,
        help="only this packer (repeatable; default all, failcast first)",
    )
    scaling = command(
        "scaling",
        _scaling,
        "cost per particle-step and memory per particle as "
        "one rock's sample grows, on 1 and 2 MPI ranks",
    )
    config_option(scaling)
    scaling.add_argument(
        "--rock", default=None, help="the rock (default the config's size_effect.rock)"
    )
    scaling.add_argument(
        "--packer",
        choices=PACKERS,
        default=None,
        help="the packer (default the config's sample.packer)",
    )
    scaling.add_argument(
        "--calibration",
        type=existing("file"),
        default=None,
        help="a calibration report whose micro-parameters to use (default the config's)",
    )
    scaling.add_argument(
        "--steps", type=int, default=STEPS, help=f"steps per run (default {STEPS})"
    )
    scaling.add_argument(
        "--particles",
        type=int,
        action="append",
        default=None,
        help="a particle count to aim at (repeatable; default "
        f"{', '.join(map(str, TARGET_PARTICLES))})",
    )
    scaling.add_argument(
        "--baseline",
        type=existing("file"),
        action="append",
        default=[],
        metavar="BINARY",
        help="another engine binary to run first at every size (repeatable)",
    )
    contention = command(
        "contention",
        _contention,
        "one deck on one core beside nothing, "
        "arithmetic or a memory stream on the other, in interleaved rounds",
    )
    contention.add_argument(
        "--deck",
        type=existing("folder"),
        required=True,
        metavar="FOLDER",
        help="the run folder whose in.compression to run",
    )
    contention.add_argument(
        "--rounds", type=int, default=6, help="rounds of the deck beside each co-runner (default 6)"
    )
    grid = command(
        "grid",
        _grid,
        "the grid search on the config's grid and on a candidate grid, under the "
        "folds of each protocol: the points selected and the time taken",
    )
    config_option(grid)
    grid.add_argument(
        "--dataset",
        type=existing("file"),
        default="results/paper/dataset/training.parquet",
        help="the training data set (default results/paper/dataset/training.parquet)",
    )
    grid.add_argument(
        "--candidate",
        required=True,
        help="the smaller grid, as JSON: '{\"max_depth\": [null, 10], ...}'",
    )
    grid.add_argument(
        "--features",
        action="append",
        choices=list(FEATURE_SETS),
        default=None,
        help="only this feature set (repeatable; default all)",
    )
    starts = command(
        "starts",
        _starts,
        "lone engine ranks started several at a time, in Open MPI's shared "
        "session folder and each in a folder of its own",
    )
    starts.add_argument(
        "--starts", type=int, default=2000, help="starts of each kind (default 2000)"
    )
    starts.add_argument(
        "--at-once", type=int, default=6, help="starts running at a time (default 6)"
    )
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        check_command_checkout()
        report = args.run(args)
    except user_errors() as error:
        print(f"failcast-bench: {error}", file=sys.stderr)
        return 1
    text = json.dumps(report, indent=2) + "\n"
    write_text(args.folder / "report.json", text)
    sys.stdout.write(report["markdown"] + "\n" if "markdown" in report else text)
    return 0
