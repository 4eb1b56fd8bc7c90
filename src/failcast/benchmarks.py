"""Benchmarks that report numbers (never timed assertions).

``failcast-bench engine`` compresses a dense bonded cylinder of about 5000
particles and reports the cost per particle-step on one core before and
after the stress peak, from LIGGGHTS' own loop timers, with the engine's
build time.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from failcast import engine
from failcast.atomic import write_text
from failcast.simulation import Loading, MicroParameters, Sample, run_compression

LOOP_LINE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")

# rock 2's geometry with slightly smaller grains: about 5000 particles
DENSE_CYLINDER = Sample(radius=5e-3, height=20e-3, r_min=0.235e-3, r_max=0.47e-3,
                        density=2655.0, seed=1)
DENSE_ROCK = MicroParameters(E_b=30e9, nu_b=0.25, c_b=60e6, tan_phi_b=1.0)


def loop_segments(log: Path) -> list[dict]:
    """Each timed run segment of a log: its wall time, steps, atoms and last step."""
    segments, step = [], 0
    for match in LOOP_LINE.finditer(log.read_bytes().decode(errors="replace")):
        seconds, procs, steps, atoms = match.groups()
        step += int(steps)
        if int(steps):
            segments.append({"seconds": float(seconds), "ranks": int(procs), "steps": int(steps),
                             "atoms": int(atoms), "end_step": step})
    return segments


def cost_per_particle_step(segments: list[dict]) -> float:
    """Microseconds of one core per particle and step, over the given segments."""
    core_seconds = sum(s["seconds"] * s["ranks"] for s in segments)
    particle_steps = sum(s["steps"] * s["atoms"] for s in segments)
    return 1e6 * core_seconds / particle_steps


def engine_benchmark(folder: Path) -> dict:
    result = run_compression(folder, DENSE_CYLINDER, DENSE_ROCK, Loading())
    segments = loop_segments(folder / "in.compression.log")
    peak = result.summary["peak_step"]
    before = [s for s in segments if s["end_step"] <= peak]
    after = [s for s in segments if s["end_step"] > peak]
    build_record = engine.binary_path().parent / "build.json"
    return {
        "particles": result.summary["particles"], "bonds": result.summary["bonds"],
        "steps": result.summary["steps"], "peak_step": peak,
        "wall_time_s": round(result.summary["wall_time"], 2),
        "us_per_particle_step_before_peak": round(cost_per_particle_step(before), 4),
        "us_per_particle_step_after_peak": round(cost_per_particle_step(after), 4),
        "engine_build": json.loads(build_record.read_text()) if build_record.exists() else None,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-bench", description=__doc__.split("\n")[0])
    parser.add_argument("benchmark", choices=["engine"])
    parser.add_argument("--folder", type=Path, default=Path("results/benchmarks/engine"))
    args = parser.parse_args(argv)
    report = engine_benchmark(args.folder)
    text = json.dumps(report, indent=2) + "\n"
    write_text(args.folder / "report.json", text)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
