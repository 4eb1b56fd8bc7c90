"""``failcast-rock``: compress one rock with given micro-parameters, without the study.

Example: ``failcast-rock rock1 --E_b 9e9 --c_b 24e6 --out results/single/rock1``
runs rock 1's geometry and loading from the config with those bond
parameters and prints its macro-properties.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from failcast import config as configuration
from failcast.engine import EngineError
from failcast.macro import MacroError
from failcast.packers import PackerError
from failcast.parameters import run_parameters
from failcast.sanity import UnphysicalRun
from failcast.simulation import run_compression

SHOWN = [("particles", "{:d}"), ("bonds", "{:d}"), ("solid_fraction", "{:.3f}"),
         ("coordination_number", "{:.2f}"), ("time_step", "{:.3e} s"), ("steps", "{:d}"),
         ("wall_time", "{:.1f} s"), ("youngs_modulus", "{:.4g} Pa"), ("ucs", "{:.4g} Pa"),
         ("poisson_ratio", "{:.3f}"), ("critical_strain", "{:.4%}"), ("failure_time", "{:.4g} s")]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-rock", description=__doc__.split("\n")[0])
    parser.add_argument("rock", help="rock identifier in the config (e.g. rock1)")
    parser.add_argument("--out", type=Path, required=True, help="folder for the run")
    parser.add_argument("--config", type=Path, default=configuration.DEFAULT_CONFIG)
    for name in ("E_b", "nu_b", "c_b", "tan_phi_b", "radius_multiplier"):
        parser.add_argument(f"--{name}", type=float, help=f"override the config's {name}")
    parser.add_argument("--seed", type=int, help="packing seed (default: the config's)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks for LIGGGHTS")
    parser.add_argument("--dumps", action="store_true", help="per-particle views before/after")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress line per checkpoint on standard error")
    args = parser.parse_args(argv)
    try:
        config = configuration.load(args.config)
        if args.rock not in config["rocks"]:
            raise configuration.ConfigError(f"no rock {args.rock!r} in {args.config}; "
                                            f"known: {', '.join(config['rocks'])}")
        overrides = {name: getattr(args, name) for name in
                     ("E_b", "nu_b", "c_b", "tan_phi_b", "radius_multiplier")
                     if getattr(args, name) is not None}
        rock = config["rocks"][args.rock]
        sample, micro, loading = run_parameters(rock["geometry"], config["sample"],
                                                config["loading"], {**rock["micro"], **overrides},
                                                args.seed, particle_dumps=args.dumps)
        result = run_compression(args.out, sample, micro, loading, ranks=args.ranks,
                                 progress=None if args.quiet else sys.stderr)
    except (configuration.ConfigError, EngineError, MacroError, PackerError, UnphysicalRun,
            ValueError) as error:
        print(f"failcast-rock: {error}", file=sys.stderr)
        return 1
    for key, fmt in SHOWN:
        print(f"{key:>20}  {fmt.format(result.summary[key])}")
    print(f"{'results':>20}  {args.out}/checkpoints.parquet, {args.out}/macro.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
