"""``failcast-rock``: compress one rock with given micro-parameters, without the study.

Example: ``failcast-rock rock1 --E_b 9e9 --c_b 24e6 --out results/single/rock1``
runs rock 1's geometry and loading from the config with those bond
parameters and prints its macro-properties.  Like a run of the study, it
starts from the rock's calibrated micro-parameters
(``results/calibration/<rock>.json`` in the current folder, when the config
calibrates and the study has made it; ``--calibration`` names another), and
the options replace single ones: given a study run's E_b and c_b (its
``macro.json``), it makes that run again.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from failcast import __version__, dumps
from failcast import config as configuration
from failcast.calibration import STUDY_REPORT, expected_failure_strain, rock_micro
from failcast.parameters import MicroParameters, run_parameters
from failcast.simulation import run_compression
from failcast.startup import check_command_checkout, user_errors

# what the summary shows: key, format, factor from SI
SHOWN = [
    ("particles", "{:d}", 1),
    ("bonds", "{:d}", 1),
    ("solid_fraction", "{:.3f}", 1),
    ("coordination_number", "{:.2f}", 1),
    ("time_step", "{:.3e} s", 1),
    ("steps", "{:d}", 1),
    ("wall_time", "{:.1f} s", 1),
    ("youngs_modulus", "{:.4g} GPa", 1e-9),
    ("ucs", "{:.4g} MPa", 1e-6),
    ("poisson_ratio", "{:.3f}", 1),
    ("critical_strain", "{:.4%}", 1),
    ("failure_time", "{:.4g} ms", 1e3),
]
OPTIONS = ("E_b", "nu_b", "c_b", "tan_phi_b", "radius_multiplier", "stiffness_ratio")
DEFAULT_CONFIG = Path("config/config.yaml")


def dump_interval(loading: dict) -> int:
    """Steps between the frames of ``--dumps``: the config's, else every checkpoint."""
    return loading["dump_every"] or loading["checkpoint_every"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-rock", description=__doc__.split("\n")[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("rock", help="rock identifier in the config (e.g. rock1)")
    parser.add_argument("--out", type=Path, required=True, help="folder for the run")
    parser.add_argument(
        "--config",
        type=Path,
        nargs="+",
        action="extend",
        metavar="FILE",
        help="the study's config: the rock's geometry, micro-parameters and laboratory "
        "ranges, and the loading; several files are merged in order, as snakemake "
        "--configfile merges them, e.g. --config config/config.yaml config/smoke.yaml "
        f"(default: {DEFAULT_CONFIG}, in the current folder, as Snakemake reads it)",
    )
    parser.add_argument(
        "--calibration",
        type=Path,
        help="a calibration report whose micro-parameters the run starts from (default: "
        f"{STUDY_REPORT.format(rock='<rock>')} in the current folder, if the config "
        "calibrates and the study has made it, as the study's runs do)",
    )
    for name in OPTIONS:
        parser.add_argument(
            f"--{name}", type=float, help=f"replace the calibrated (or the config's) {name}"
        )
    parser.add_argument("--seed", type=int, help="packing seed (default: the config's)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks for LIGGGHTS")
    parser.add_argument(
        "--dumps",
        action="store_true",
        help="particle frames for OVITO and ParaView in <out>/dumps/ (every loading.dump_every "
        "steps, every checkpoint if that is 0) and the final state, final.data",
    )
    parser.add_argument(
        "--quiet", action="store_true", help="no progress line per checkpoint on standard error"
    )
    args = parser.parse_args(argv)
    try:
        check_command_checkout()
        config = configuration.load(*(args.config or [DEFAULT_CONFIG]))
        rock = configuration.rock(config, args.rock)
        calibration = _calibration(args, config)
        given = {name: getattr(args, name) for name in OPTIONS if getattr(args, name) is not None}
        sample, micro, loading = run_parameters(
            rock["geometry"],
            config["sample"],
            config["loading"],
            {**rock_micro(rock, calibration), **given},
            args.seed,
            particle_dumps=args.dumps,
            **({"dump_every": dump_interval(config["loading"])} if args.dumps else {}),
        )
        _print_micro(micro, calibration, given)
        result = run_compression(
            args.out,
            sample,
            micro,
            loading,
            ranks=args.ranks,
            progress=None if args.quiet else sys.stderr,
            failure_strain=expected_failure_strain(rock, calibration),
        )
    except user_errors() as error:
        print(f"failcast-rock: {error}", file=sys.stderr)
        return 1
    for key, fmt, factor in SHOWN:
        print(f"{key:>20}  {fmt.format(result.summary[key] * factor)}")
    print(f"{'results':>20}  {args.out}/checkpoints.parquet, {args.out}/macro.json")
    print(f"{'breaks':>20}  {args.out}/breaks.parquet")
    if args.dumps:
        frames = dumps.to_vtu(args.out / dumps.FOLDER)
        print(
            f"{'frames':>20}  {args.out}/{dumps.FOLDER}/: {len(frames) - 1} for OVITO (.gz) "
            f"and ParaView ({frames[-1].name})"
        )
    return 0


def _calibration(args, config: dict) -> Path | None:
    """The calibration report the run starts from, as a study run would: the one
    given, else the study's when the config calibrates and it exists."""
    if args.calibration is not None:
        return args.calibration
    study = Path(STUDY_REPORT.format(rock=args.rock))
    if not config["calibration"]["enabled"]:
        return None
    if study.exists():
        return study
    print(
        f"failcast-rock: no calibration at {study} (the study makes it: snakemake --cores 2 "
        f"{study}); starting from the config's micro-parameters, uncalibrated",
        file=sys.stderr,
    )
    return None


def _print_micro(micro: MicroParameters, calibration: Path | None, given: dict) -> None:
    """Which micro-parameters the run takes, exactly, and where each comes from."""
    start = f"calibration {calibration}" if calibration else "config"
    print("micro-parameters of the run:")
    for name, value in micro.rock_parameters().items():
        source = "command line" if name in given else start
        print(f"{name:>20}  {value!r}  ({source})")


if __name__ == "__main__":
    sys.exit(main())
