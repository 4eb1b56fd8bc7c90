"""LIGGGHTS' own loop timers, read from a log: what every benchmark's costs come from."""

from __future__ import annotations

import re
from pathlib import Path

LOOP_LINE = re.compile(
    r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms"
)


def loop_segments(log: Path) -> list[dict]:
    """Each timed run segment of a log: its wall time, steps, atoms and last step."""
    segments, step = [], 0
    for match in LOOP_LINE.finditer(log.read_bytes().decode(errors="replace")):
        seconds, procs, steps, atoms = match.groups()
        step += int(steps)
        if int(steps):
            segments.append(
                {
                    "seconds": float(seconds),
                    "ranks": int(procs),
                    "steps": int(steps),
                    "atoms": int(atoms),
                    "end_step": step,
                }
            )
    return segments


def steady_segments(log: Path) -> list[dict]:
    """The timed segments of a log but its first, which holds the first neighbour build."""
    return loop_segments(log)[1:]


def cost_per_particle_step(segments: list[dict]) -> float:
    """Microseconds of one core per particle and step, over the given segments."""
    core_seconds = sum(s["seconds"] * s["ranks"] for s in segments)
    particle_steps = sum(s["steps"] * s["atoms"] for s in segments)
    return 1e6 * core_seconds / particle_steps
