"""``failcast-bench scaling``: cost per particle-step and memory per particle as samples grow.

One rock's cylinder (its grains kept) is packed at the linear scales that give
about 1k, 5k, 20k and 80k particles (the scale from the count of a first
packing at 1x: counts grow with the cube of the scale).  Each sample is
compressed for a fixed number of steps at the study's loading settings on 1
and on 2 MPI ranks, before any bond breaks, so every size does the same kind
of work; the cost after the peak depends on how a sample breaks (see
``failcast-bench engine``).

Each run reports its checkpoints on standard error as it goes.  Per size and
rank count the table gives:

- the cost per particle-step from LIGGGHTS' own loop timers (wall time, and
  wall time times ranks: core time), the first checkpoint interval left out
  (it holds the first neighbour build);
- the parallel efficiency: the 1-rank wall time over ranks x the n-rank one;
- the memory per particle: the peak resident memory of the engine's ranks
  (their high-water mark, read from ``/proc`` while they run), summed, over
  the particle count, and its slope between sizes (what one more particle
  costs, without the ranks' fixed share); and LIGGGHTS' own count of its
  arrays per processor.

With ``baselines`` (other engine binaries) every size runs on each of them
first, then on this engine, one after the other: their ``speedup`` against
the first engine at the same size and rank count is measured side by side,
which the machine's drifting speed allows for only over minutes.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from failcast import engine
from failcast.atomic import write_text
from failcast.calibration import rock_micro
from failcast.compression_deck import render_compression_deck, write_deck_sample
from failcast.engine.loop_timers import cost_per_particle_step, steady_segments
from failcast.parameters import run_parameters
from failcast.progress import CheckpointProgress
from failcast.simulation import pack_sample, sample_statistics
from failcast.validation.size_effect import scale_label, scaled_geometry

TARGET_PARTICLES = (1000, 5000, 20000, 80000)
RANKS = (1, 2)
STEPS = 4000
MEBIBYTE = 2**20


class PeakMemory:
    """While in its ``with`` block, samples every ``interval`` seconds the
    high-water mark of resident memory (bytes) of every process running
    ``binary`` in ``folder``, kept per process: the engine's ranks."""

    def __init__(self, binary: Path, folder: Path, interval: float = 0.1):
        self.binary = str(Path(binary).resolve())
        self.folder = str(Path(folder).resolve())
        self.interval = interval
        self.peaks: dict[int, int] = {}
        self._stop = threading.Event()
        self._sampler = threading.Thread(target=self._sample_until_stopped, daemon=True)

    def __enter__(self) -> PeakMemory:
        self._sampler.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._sampler.join()

    def _sample_until_stopped(self) -> None:
        while not self._stop.wait(self.interval):
            self.sample()

    def sample(self) -> None:
        for entry in os.scandir("/proc"):
            if not entry.name.isdigit():
                continue
            try:
                argv = Path(entry.path, "cmdline").read_bytes().split(b"\0")
                if argv[0].decode(errors="replace") != self.binary:
                    continue
                if os.readlink(Path(entry.path, "cwd")) != self.folder:
                    continue
                status = Path(entry.path, "status").read_text()
            except (FileNotFoundError, ProcessLookupError, PermissionError):
                continue  # ended meanwhile
            for line in status.splitlines():
                if line.startswith("VmHWM:"):
                    pid, peak = int(entry.name), int(line.split()[1]) * 1024
                    self.peaks[pid] = max(self.peaks.get(pid, 0), peak)

    @property
    def total(self) -> int:
        return sum(self.peaks.values())


def logged_memory_per_processor(log: Path) -> float:
    """The largest "Memory usage per processor" LIGGGHTS printed (MiB)."""
    values = [
        float(line.split("=")[1].split()[0])
        for line in log.read_bytes().decode(errors="replace").splitlines()
        if line.startswith("Memory usage per processor")
    ]
    if not values:
        raise engine.EngineError(f"{log}: no memory line")
    return max(values)


def timed_steps(
    folder: Path, data_file: Path, sample, micro, loading, ranks: int, binary: Path
) -> dict:
    """``loading.max_steps`` steps of one packed sample on ``ranks`` ranks: costs and memory."""
    folder.mkdir(parents=True, exist_ok=True)
    stats = sample_statistics(data_file, sample)
    write_deck_sample(data_file, folder / "sample.data")
    deck = render_compression_deck(folder, sample, stats, micro, loading)
    started = time.perf_counter()
    progress = CheckpointProgress(
        folder / "checkpoints.txt", loading, f"{stats['particles']} particles, {ranks} rank(s)"
    )
    with PeakMemory(binary, folder) as memory:
        log = engine.run_deck(deck, ranks=ranks, binary=binary, while_running=progress)
    wall = time.perf_counter() - started
    if len(memory.peaks) != ranks:
        raise engine.EngineError(
            f"memory of {len(memory.peaks)} engine process(es) sampled, "
            f"expected {ranks}: the run in {folder} ended too soon to measure"
        )
    segments = steady_segments(log)
    core_cost = cost_per_particle_step(segments)
    return {
        "particles": stats["particles"],
        "bonds": stats["bonds"],
        "ranks": ranks,
        "timed_steps": sum(s["steps"] for s in segments),
        "wall_time_s": round(wall, 2),
        "us_per_particle_step": core_cost / ranks,
        "core_us_per_particle_step": core_cost,
        "peak_resident_MiB": memory.total / MEBIBYTE,
        "bytes_per_particle": memory.total / stats["particles"],
        "liggghts_MiB_per_processor": logged_memory_per_processor(log),
    }


def scaling_benchmark(
    folder: Path,
    config: dict,
    rock: str,
    calibration: Path | None = None,
    targets: Sequence[int] = TARGET_PARTICLES,
    ranks: Sequence[int] = RANKS,
    steps: int = STEPS,
    packer: str | None = None,
    baselines: Sequence[Path] = (),
) -> dict:
    """Pack the rock at the scales that give ``targets`` particles and time
    ``steps`` steps of each on every rank count of ``ranks``.

    Parameters
    ----------
    folder : Path
        Where the samples and runs go; ``scaling.md`` and ``scaling.csv`` land here.
    config : dict
        A validated config: the rock's geometry and micro-parameters, the
        ``sample`` and ``loading`` sections.
    rock : str
        The rock.
    calibration : Path, optional
        The rock's calibration report; its micro-parameters replace the config's.
    targets : sequence of int
        Particle counts to aim at.
    ranks : sequence of int
        MPI rank counts; the first is the baseline of the parallel efficiency.
    steps : int
        Steps per run (the loading's step cap).
    packer : str, optional
        The packer; by default the config's ``sample.packer``.
    baselines : sequence of Path
        Other engine binaries, each run before this engine at every size.
    """
    folder = Path(folder)
    rock_config = config["rocks"][rock]
    sample_settings = {**config["sample"], **({"packer": packer} if packer else {})}
    micro = rock_micro(rock_config, calibration)
    binaries = [Path(binary) for binary in baselines] + [engine.binary_path()]

    def parameters(scale: float):
        return run_parameters(
            scaled_geometry(rock_config["geometry"], scale),
            sample_settings,
            config["loading"],
            micro,
            max_steps=steps,
        )

    def packed(scale: float) -> Path:
        data_file = folder / "samples" / f"scale{scale_label(scale)}.data"
        data_file.parent.mkdir(parents=True, exist_ok=True)
        pack_sample(parameters(scale)[0], data_file)
        return data_file

    unit_particles = sample_statistics(packed(1.0), parameters(1.0)[0])["particles"]
    rows = []
    for target in targets:
        scale = round((target / unit_particles) ** (1 / 3), 3)
        data_file = packed(scale)
        sample, micro_parameters, loading = parameters(scale)
        first_engine = {}
        for index, binary in enumerate(binaries):
            first_rank = None
            for rank_count in ranks:
                run = folder / "runs" / f"scale{scale_label(scale)}_ranks{rank_count}_engine{index}"
                row = {
                    "target": target,
                    "scale": scale,
                    "engine": binary.parent.name,
                    **timed_steps(
                        run, data_file, sample, micro_parameters, loading, rank_count, binary
                    ),
                }
                first_rank = first_rank or row
                row["parallel_efficiency"] = first_rank["us_per_particle_step"] / (
                    row["ranks"] / first_rank["ranks"] * row["us_per_particle_step"]
                )
                first = first_engine.setdefault(rank_count, row)
                row["speedup"] = first["us_per_particle_step"] / row["us_per_particle_step"]
                rows.append(row)
    table = pd.DataFrame(rows)
    # the ranks' fixed share (libraries, MPI buffers) dominates small samples:
    # what one more particle costs is the slope between sizes
    by_size = table.sort_values("particles").groupby(["engine", "ranks"])
    table["marginal_bytes_per_particle"] = (
        by_size["peak_resident_MiB"].diff() * MEBIBYTE / by_size["particles"].diff()
    )
    write_text(folder / "scaling.csv", table.to_csv(index=False))
    shown = table.round(
        {
            "us_per_particle_step": 3,
            "core_us_per_particle_step": 3,
            "peak_resident_MiB": 1,
            "bytes_per_particle": 0,
            "liggghts_MiB_per_processor": 1,
            "parallel_efficiency": 3,
            "speedup": 3,
            "marginal_bytes_per_particle": 0,
        }
    )
    micro_source = (
        f"micro-parameters of {calibration}" if calibration else "the config's micro-parameters"
    )
    markdown = (
        f"# Cost and memory against size: {rock} ({micro_source}, "
        f"{sample_settings['packer']} packing), {steps} steps at the study's loading\n\n"
        f"{shown.to_markdown(index=False)}\n\n"
        + "".join(f"engine {binary.parent.name}: {binary}\n" for binary in binaries)
    )
    write_text(folder / "scaling.md", markdown)
    return {"rows": rows, "markdown": markdown}
