"""Automatic calibration of a rock's micro-parameters to laboratory E, UCS and Poisson's ratio.

The paper's method, automated.  Three knobs steer three properties:

    E_b -> E,   c_b -> UCS,   stiffness_ratio -> Poisson's ratio,

and ``calibration_steps`` says how each iteration steps them.

Tied to nu_b as for an isotropic solid, 2(1 + nu_b), the stiffness ratio
cannot pass 3 (nu_b < 0.5), which left three of the paper's rocks below their
laboratory Poisson's ratio, so the bond has the ratio as a parameter of its
own, starting from that relation and bounded by ``STIFFNESS_RATIO_BOUNDS``.
With ``poisson="required"`` a target beyond the bound fails the
calibration; with ``poisson="closest"`` the calibration settles for the
bound, finishes on E and UCS and records the miss.

Iteration stops when every property lies within its tolerance of the
middle of the laboratory range, or fails with a CalibrationError after
``max_runs`` runs, naming what missed.

An interrupted calibration resumes: each iteration's run folder survives a
failed job, and an iteration whose finished run was made with exactly the
parameters (sample settings, micro-parameters, loading) that the replayed
history asks for, and from the same files by content (the packed sample,
the deck template, the engine binary), is read back instead of run again,
so the result is that of an uninterrupted calibration.  A repacked or edited
sample, a changed deck or another engine runs every iteration again.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TextIO

import numpy as np

from failcast import engine
from failcast.atomic import write_text
from failcast.calibration_steps import KNOBS, STIFFNESS_RATIO_BOUNDS, Targets, next_micro
from failcast.digests import run_digests
from failcast.macro import FAILED
from failcast.outputs import OutputError, read_json
from failcast.parameters import Loading, MicroParameters, Sample, run_parameters
from failcast.simulation import pack_sample, run_compression


class CalibrationError(RuntimeError):
    """The targets were not reached within the allowed runs or the knobs' bounds."""


def calibrate(
    folder: Path,
    sample: Sample,
    start: MicroParameters,
    loading: Loading,
    targets: Targets,
    *,
    max_runs: int = 8,
    sample_file: Path | None = None,
    binary: Path | None = None,
    progress: TextIO | None = None,
    failure_strain: float | None = None,
) -> dict:
    """Iterate compressions until E, UCS and Poisson's ratio meet their targets.

    Parameters
    ----------
    folder : Path
        Each iteration runs in ``folder/iteration_NN``; the report is also
        written to ``folder/calibration.json``.
    sample, start, loading : Sample, MicroParameters, Loading
        The sample, the first iteration's micro-parameters (Pa, -) and the loading.
    targets : Targets
        E and UCS (Pa) and Poisson's ratio to reach, with their tolerances.
    max_runs : int
        Compressions allowed.
    sample_file : Path, optional
        The packed sample to calibrate on (the one the study's runs share);
        by default ``sample`` is packed into ``folder/sample.data``.
    binary : Path, optional
        The LIGGGHTS binary; by default the one built from the current sources.
    progress : text stream, optional
        Where to write each iteration (its micro-parameters, E, UCS, Poisson's
        ratio and misses) and its run's progress lines; none by default.
    failure_strain : float, optional
        The strain the first run is expected to peak at (the laboratory
        critical strain), for the progress lines' time left; later runs expect
        their predecessor's.

    Returns
    -------
    dict
        ``micro``: the calibrated micro-parameters (E_b, c_b in Pa; nu_b, stiffness_ratio,
        tan_phi_b, radius_multiplier dimensionless); ``iterations``: every
        run's parameters and properties (Pa, -) and what it missed by (relative
        for E and UCS, absolute for Poisson's ratio); ``unreachable``: a
        Poisson's ratio left at the stiffness ratio's bound; ``runs`` and ``wall_time`` (s).

    Raises
    ------
    CalibrationError
        The targets were not met within ``max_runs``, a knob hit its bound, or the
        starting stiffness ratio is outside ``STIFFNESS_RATIO_BOUNDS``.
    """
    low, high = STIFFNESS_RATIO_BOUNDS
    if not low <= start.stiffness_ratio <= high:
        raise CalibrationError(
            f"the starting stiffness ratio {start.stiffness_ratio:g} is outside the "
            f"calibration's bounds {low:g}-{high:g}"
        )
    folder = Path(folder)
    binary = Path(binary) if binary else engine.binary_path()
    if sample_file is None:
        sample_file = folder / "sample.data"
        pack_sample(sample, sample_file)
    # what every iteration is made from, by content: a finished one is reused only if it matches
    digests = run_digests(sample_file, binary)
    micro = start
    runs: list[tuple[MicroParameters, dict]] = []
    iterations: list[dict] = []
    unreachable: dict = {}  # Poisson's ratio left at the stiffness ratio's bound ("closest")
    for run in range(1, max_runs + 1):
        iteration = folder / f"iteration_{run:02d}"
        _say(progress, f"{iteration.name}: {micro.describe()}")
        summary = _finished_run(iteration, sample, micro, loading, digests)
        if summary is None:
            summary = run_compression(
                iteration,
                sample,
                micro,
                loading,
                sample_file=sample_file,
                binary=binary,
                progress=progress,
                failure_strain=failure_strain,
            ).summary
        else:
            _say(progress, f"{iteration.name}: read back from the finished run in {iteration}")
        failure_strain = summary["critical_strain"]
        misses = targets.misses(summary)
        _say(progress, f"{iteration.name}: {_describe_result(summary, misses)}")
        iterations.append(
            {
                "run": run,
                "micro": micro.rock_parameters(),
                **{prop: summary[prop] for prop in (*KNOBS, "critical_strain")},
                "wall_time": summary["wall_time"],
                "misses": misses,
            }
        )
        if not misses:
            return _finish(folder, micro, targets, iterations, unreachable, progress)
        runs.append((micro, summary))
        following = next_micro(runs, targets)
        stuck = [
            p
            for p, k in KNOBS.items()
            if p in misses and np.isclose(getattr(following, k), getattr(micro, k), rtol=1e-12)
        ]
        if stuck == ["poisson_ratio"] and targets.poisson == "closest":
            targets = dataclasses.replace(targets, poisson_tolerance=float("inf"))
            unreachable = {
                "poisson_ratio": summary["poisson_ratio"],
                "stiffness_ratio": micro.stiffness_ratio,
            }
            _say(progress, f"Poisson's ratio left at the stiffness ratio's bound: {unreachable}")
            if not targets.misses(summary):  # E and UCS already met: done at the bound
                return _finish(folder, micro, targets, iterations, unreachable, progress)
        elif stuck:
            raise CalibrationError(
                f"{', '.join(stuck)} cannot reach the target: its knob "
                f"({', '.join(KNOBS[p] for p in stuck)}) is at its bound; "
                f"last run: {_describe(iterations[-1])}"
            )
        micro = following
    raise CalibrationError(
        f"targets not reached in {max_runs} runs; last run: {_describe(iterations[-1])}"
    )


def _finished_run(
    folder: Path, sample: Sample, micro: MicroParameters, loading: Loading, digests: dict
) -> dict | None:
    """The summary of a finished run in ``folder`` made with exactly these parameters
    and from files of these ``digests`` (``simulation.run_digests``), if any."""
    try:
        summary = read_json(folder / "macro.json")
    except OutputError:  # never run, or unfinished
        return None
    made_with = {
        "sample": dataclasses.asdict(sample),
        "micro": dataclasses.asdict(micro),
        "loading": dataclasses.asdict(loading),
        "digests": digests,
        "stop_reason": FAILED,
    }
    same = all(summary.get(key) == value for key, value in made_with.items())
    return summary if same else None


def calibrate_rock(
    folder: Path,
    rock: dict,
    settings: dict,
    sample_settings: dict,
    loading_settings: dict,
    *,
    sample_file: Path | None = None,
    binary: Path | None = None,
    progress: TextIO | None = None,
    failure_strain: float | None = None,
) -> dict:
    """Calibrate one rock of the config, from its micro-parameters to the middle of
    its laboratory ranges, with the config's ``calibration`` ``settings``, on
    ``sample_file`` (by default its reference packing, packed once into ``folder``),
    writing each iteration to ``progress`` (``failure_strain``: the first run's
    expected, as ``calibrate`` takes it)."""
    targets = Targets.middle_of(
        rock["laboratory"],
        relative_tolerance=settings["relative_tolerance"],
        poisson_tolerance=settings["poisson_tolerance"],
        poisson=settings["poisson"],
    )
    sample, micro, loading = run_parameters(
        rock["geometry"], sample_settings, loading_settings, rock["micro"]
    )
    return calibrate(
        folder,
        sample,
        micro,
        loading,
        targets,
        max_runs=settings["max_runs"],
        sample_file=sample_file,
        binary=binary,
        progress=progress,
        failure_strain=failure_strain,
    )


# where the study's calibrate rule writes a rock's report, in its working directory
STUDY_REPORT = "results/calibration/{rock}.json"


def rock_micro(rock: dict, calibration_report: Path | str | None) -> dict:
    """A rock's micro-parameters: calibrated when a calibration report is given,
    else the config's."""
    if calibration_report is None:
        return rock["micro"]
    return read_json(calibration_report)["micro"]


def expected_failure_strain(
    rock: dict, calibration_report: Path | str | None = None
) -> float | None:
    """The axial strain at which a run of ``rock`` is expected to peak: that of
    its calibration's last run when a report is given, else the middle of its
    laboratory critical strain, else None (unknown)."""
    if calibration_report is not None:
        return read_json(calibration_report)["iterations"][-1]["critical_strain"]
    laboratory = rock.get("laboratory", {}).get("critical_strain")
    return None if laboratory is None else 0.5 * sum(laboratory)


def _finish(
    folder: Path,
    micro: MicroParameters,
    targets: Targets,
    iterations: list[dict],
    unreachable: dict,
    progress: TextIO | None,
) -> dict:
    report = {
        "micro": micro.rock_parameters(),
        "targets": dataclasses.asdict(targets),
        "runs": len(iterations),
        "wall_time": sum(i["wall_time"] for i in iterations),
        "unreachable": unreachable,
        "iterations": iterations,
    }
    write_text(folder / "calibration.json", json.dumps(report, indent=2) + "\n")
    _say(progress, f"calibrated in {report['runs']} runs: {micro.describe()}")
    return report


def _say(progress: TextIO | None, line: str) -> None:
    if progress is not None:
        print(line, file=progress, flush=True)


def _describe_result(summary: dict, misses: dict) -> str:
    missed = ", ".join(f"{prop} {miss:+.3g}" for prop, miss in misses.items())
    return (
        f"E {summary['youngs_modulus'] / 1e9:.4g} GPa, UCS {summary['ucs'] / 1e6:.4g} MPa, "
        f"Poisson's ratio {summary['poisson_ratio']:.3f}, critical strain "
        f"{100 * summary['critical_strain']:.3f} %; "
        + (f"misses (relative; absolute for Poisson's ratio): {missed}" if missed else "all met")
    )


def _describe(iteration: dict) -> str:
    return ", ".join(
        f"{prop} {iteration[prop]:.4g} (off by {miss:+.3g})"
        for prop, miss in iteration["misses"].items()
    )
