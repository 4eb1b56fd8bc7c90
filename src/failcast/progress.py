"""Progress of a running compression, one line per checkpoint, for a human.

The engine's checkpoint file grows by one line per checkpoint; while LIGGGHTS
runs, ``CheckpointProgress`` reads the lines added since it last looked and
reports step, seconds since the start, strain, stress against the peak so
far, broken bonds and an estimate of the time left.  It writes to its own
stream (standard error by default, a rule's log in the workflow), never into
the engine's log or the checkpoint file, which the pipeline parses.

The time left is estimated, in this order of preference,

- once the stress falls from its peak, from the rate of its fall towards the
  stop (``loading.stop_fraction`` times the peak);
- before that, from the strain still to go to the strain at which the rock is
  expected to fail (its calibration's, or the laboratory critical strain), at
  the strain rate of the last checkpoint interval;
- without an expected failure strain, or past it, as at most what the step
  cap leaves (a bound, often far above the truth).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from failcast.parameters import Loading


@dataclass(frozen=True)
class Checkpoint:
    """What the estimate reads of one checkpoint line."""

    step: int
    strain: float
    stress: float  # Pa


def steps_left(
    now: Checkpoint,
    previous: Checkpoint | None,
    peak: Checkpoint,
    loading: Loading,
    failure_strain: float | None = None,
) -> tuple[float, str]:
    """Steps left and what the estimate rests on (``falling``, ``failure strain``
    or ``step cap``, the last a bound); see the module's notes.

    Past the peak the stress falls at its mean rate since the peak (a last
    interval may rise again while the sample cracks)."""
    if now.stress < peak.stress and now.step > peak.step:
        falling = (peak.stress - now.stress) / (now.step - peak.step)  # Pa per step
        return max(now.stress - loading.stop_fraction * peak.stress, 0.0) / falling, "falling"
    if previous is not None and now.step > previous.step and failure_strain is not None:
        straining = (now.strain - previous.strain) / (now.step - previous.step)  # per step
        if now.strain < failure_strain and straining > 0:
            return (failure_strain - now.strain) / straining, "failure strain"
    return float(max(loading.max_steps - now.step, 0)), "step cap"


def time_left(steps: float, basis: str, steps_per_second: float) -> str:
    """The estimate of ``steps_left`` as text, in seconds."""
    if steps_per_second <= 0:
        return "time left unknown"
    seconds = steps / steps_per_second
    shown = f"{seconds:.0f}" if seconds >= 10 else f"{seconds:.1f}"
    if basis == "step cap":
        return f"at most {shown} s left (step cap)"
    return f"about {shown} s left"


class CheckpointProgress:
    """Called while the engine runs: reports each checkpoint added since the last call.

    ``failure_strain``: the axial strain at which the run is expected to peak
    (None: unknown).  ``clock``: seconds, monotonic (replaced in tests).
    """

    def __init__(
        self,
        checkpoint_file: Path,
        loading: Loading,
        label: str = "",
        stream: TextIO | None = None,
        failure_strain: float | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ):
        self.path = Path(checkpoint_file)
        self.loading = loading
        self.label = f"{label}: " if label else ""
        self.stream = stream if stream is not None else sys.stderr
        self.failure_strain = failure_strain
        self.clock = clock
        self.started = clock()
        self.read_up_to = 0  # bytes of the file already reported
        self.columns: list[str] | None = None
        self.peak: Checkpoint | None = None
        self.previous: Checkpoint | None = None
        # the first read's last step and time: the step rate is measured from
        # there, past the engine's set-up
        self.first_read: tuple[int, float] | None = None

    def __call__(self) -> None:
        if not self.path.exists():
            return
        with self.path.open("rb") as handle:
            handle.seek(self.read_up_to)
            added = handle.read()
        complete = added[: added.rfind(b"\n") + 1]  # a line still being written waits
        self.read_up_to += len(complete)
        rows = [line.split() for line in complete.decode(errors="replace").splitlines()]
        if rows and self.columns is None:  # fix print's title line names the columns
            self.columns = rows.pop(0)
        rows = [dict(zip(self.columns, r)) for r in rows if len(r) == len(self.columns or ())]
        if not rows:
            return
        now = self.clock()
        latest = int(float(rows[-1]["step"]))
        rate = self._steps_per_second(latest, now)
        for row in rows:
            self._report(row, now, rate)
        if self.first_read is None:
            self.first_read = (latest, now)

    def _steps_per_second(self, latest: int, now: float) -> float:
        if self.first_read is not None and now > self.first_read[1]:
            first_step, first_time = self.first_read
            return (latest - first_step) / (now - first_time)
        return latest / max(now - self.started, 1e-9)

    def _report(self, row: dict, now: float, rate: float) -> None:
        checkpoint = Checkpoint(int(float(row["step"])), float(row["strain"]), float(row["stress"]))
        if self.peak is None or checkpoint.stress > self.peak.stress:
            self.peak = checkpoint
        steps, basis = steps_left(
            checkpoint, self.previous, self.peak, self.loading, self.failure_strain
        )
        self.previous = checkpoint
        expected = "" if self.failure_strain is None else f" of ~{100 * self.failure_strain:.3f}"
        print(
            f"{self.label}step {checkpoint.step} at {now - self.started:.1f} s, "
            f"strain {100 * checkpoint.strain:.3f}{expected} %, "
            f"stress {checkpoint.stress / 1e6:.2f} MPa (peak so far {self.peak.stress / 1e6:.2f}), "
            f"{int(float(row['broken_bonds']))} bonds broken, {time_left(steps, basis, rate)}",
            file=self.stream,
            flush=True,
        )
