"""Progress of a running compression, one line per checkpoint, for a human.

The engine's checkpoint file grows by one line per checkpoint; while LIGGGHTS
runs, ``CheckpointProgress`` reads the lines added since it last looked and
reports step, strain, stress against the peak so far, broken bonds and an
estimate of the time left.  It writes to its own stream (standard error by
default), never into the engine's log or the checkpoint file, which the
pipeline parses.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import TextIO

from failcast.parameters import Loading


def time_left(step: int, stress: float, previous: tuple[int, float] | None, peak: float,
              steps_per_second: float, loading: Loading) -> str:
    """Seconds left, as text: by the stress's fall towards the stop once it falls,
    else at most what the step cap leaves."""
    if steps_per_second <= 0:
        return "time left unknown"
    if previous is not None and stress < peak:
        previous_step, previous_stress = previous
        falling = (previous_stress - stress) / max(step - previous_step, 1)  # Pa per step
        if falling > 0:
            steps = max(stress - loading.stop_fraction * peak, 0.0) / falling
            return f"about {steps / steps_per_second:.0f} s left"
    return f"at most {(loading.max_steps - step) / steps_per_second:.0f} s left (step cap)"


class CheckpointProgress:
    """Called while the engine runs: reports each checkpoint added since the last call."""

    def __init__(self, checkpoint_file: Path, loading: Loading, label: str = "",
                 stream: TextIO | None = None):
        self.path = Path(checkpoint_file)
        self.loading = loading
        self.label = f"{label}: " if label else ""
        self.stream = stream if stream is not None else sys.stderr
        self.started = time.perf_counter()
        self.read_up_to = 0  # bytes of the file already reported
        self.columns: list[str] | None = None
        self.peak = float("-inf")
        self.previous: tuple[int, float] | None = None

    def __call__(self) -> None:
        if not self.path.exists():
            return
        with self.path.open("rb") as handle:
            handle.seek(self.read_up_to)
            added = handle.read()
        complete = added[: added.rfind(b"\n") + 1]  # a line still being written waits
        self.read_up_to += len(complete)
        for line in complete.decode(errors="replace").splitlines():
            self._report(line.split())

    def _report(self, words: list[str]) -> None:
        if not words:
            return
        if self.columns is None:  # fix print's title line names the columns
            self.columns = words
            return
        if len(words) != len(self.columns):
            return
        row = dict(zip(self.columns, words))
        step, stress = int(float(row["step"])), float(row["stress"])
        self.peak = max(self.peak, stress)
        rate = step / (time.perf_counter() - self.started)
        left = time_left(step, stress, self.previous, self.peak, rate, self.loading)
        self.previous = (step, stress)
        print(f"{self.label}step {step}, strain {100 * float(row['strain']):.3f} %, "
              f"stress {stress / 1e6:.2f} MPa (peak so far {self.peak / 1e6:.2f}), "
              f"{int(float(row['broken_bonds']))} bonds broken, {left}",
              file=self.stream, flush=True)
