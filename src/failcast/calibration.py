"""Automatic calibration of a rock's micro-parameters to laboratory E, UCS and Poisson's ratio.

The paper's method, automated and made quasi-Newton.  Three knobs steer three
properties:

    E_b -> E,   c_b -> UCS,   stiffness_ratio -> Poisson's ratio,

and the scaling laws of a bonded-particle model at a fixed packing say most of
how: every stiffness (bonds, contacts, platens) scales with E_b, so E is
proportional to E_b; every strength scales with c_b, so UCS is proportional
to c_b; cohesion leaves E alone.  The stiffness ratio k_n/k_s = E_b/G_b moves
all three (softer shear springs let the sample bulge more, and lower E and
UCS by a little), by amounts ``RATIO_SENSITIVITY`` states, as measured on
rock 1.  In logarithms of the knobs and of E and UCS (Poisson's ratio as it
is) these laws are a matrix of sensitivities; each iteration runs one
compression, solves that linear model for the step to the targets, and then
corrects the matrix by the step it saw (Broyden's update), so the laws fitted
on the first run carry the second, and two runs the third.  No knob moves by
more than a factor ``MAX_STEP`` at once.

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
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from failcast import engine
from failcast.atomic import write_text
from failcast.digests import run_digests
from failcast.macro import FAILED
from failcast.outputs import OutputError, read_json
from failcast.parameters import Loading, MicroParameters, Sample, run_parameters
from failcast.simulation import pack_sample, run_compression

# property in the run summary -> the micro-parameter that steers it
KNOBS = {"youngs_modulus": "E_b", "ucs": "c_b", "poisson_ratio": "stiffness_ratio"}
# k_n/k_s: from shear springs as stiff as the normal ones to ten times softer
STIFFNESS_RATIO_BOUNDS = (1.0, 10.0)
# d log E, d log UCS and d (Poisson's ratio) per d log(stiffness ratio), before a
# run says otherwise: rock 1's study sample at the paper's micro-parameters, ratio
# 2.5 against 5 (E 13.66 -> 11.01 GPa, UCS 65.65 -> 55.41 MPa, nu 0.174 -> 0.247;
# docs/workflow.md, "Calibration")
RATIO_SENSITIVITY = (-0.31, -0.24, 0.105)
MAX_STEP = 3.0  # largest factor a knob moves by in one iteration


class CalibrationError(RuntimeError):
    """The targets were not reached within the allowed runs or the knobs' bounds."""


@dataclass(frozen=True)
class Targets:
    """What a rock is calibrated to: a value and a tolerance per property."""

    youngs_modulus: float
    ucs: float
    poisson_ratio: float
    relative_tolerance: float = 0.02  # for E and UCS
    poisson_tolerance: float = 0.01  # absolute
    poisson: str = "required"  # or "closest": accept the ratio's bound when the target is beyond it

    def __post_init__(self):
        if self.poisson not in ("required", "closest"):
            raise ValueError(f"poisson must be 'required' or 'closest', got {self.poisson!r}")

    @classmethod
    def middle_of(cls, laboratory: dict, **tolerances) -> Targets:
        return cls(**{name: 0.5 * sum(laboratory[name]) for name in KNOBS}, **tolerances)

    def miss(self, name: str, value: float) -> float | None:
        """How far ``value`` of property ``name`` is from its target (absolute for
        Poisson's ratio, relative otherwise), or None within tolerance."""
        target = getattr(self, name)
        if name == "poisson_ratio":
            return value - target if abs(value - target) > self.poisson_tolerance else None
        return value / target - 1 if abs(value / target - 1) > self.relative_tolerance else None

    def misses(self, summary: dict) -> dict[str, float]:
        """Property -> how far it is from its target, for those outside tolerance."""
        missed = {name: self.miss(name, summary[name]) for name in KNOBS}
        return {name: miss for name, miss in missed.items() if miss is not None}


def prior_sensitivities() -> np.ndarray:
    """The scaling laws as a matrix: rows log E, log UCS, Poisson's ratio; columns
    log E_b, log c_b, log stiffness ratio."""
    return np.array(
        [
            [1.0, 0.0, RATIO_SENSITIVITY[0]],
            [0.0, 1.0, RATIO_SENSITIVITY[1]],
            [0.0, 0.0, RATIO_SENSITIVITY[2]],
        ]
    )


def _knobs(micro: MicroParameters) -> np.ndarray:
    return np.log([getattr(micro, knob) for knob in KNOBS.values()])


def _properties(summary: dict) -> np.ndarray:
    return np.array(
        [np.log(summary["youngs_modulus"]), np.log(summary["ucs"]), summary["poisson_ratio"]]
    )


def sensitivities(runs: list[tuple[MicroParameters, dict]]) -> np.ndarray:
    """The scaling laws corrected by every step between consecutive runs (Broyden)."""
    matrix = prior_sensitivities()
    for (before, seen), (after, now) in zip(runs, runs[1:]):
        step = _knobs(after) - _knobs(before)
        if step @ step > 0:
            change = _properties(now) - _properties(seen)
            matrix += np.outer(change - matrix @ step, step) / (step @ step)
    return matrix


def next_micro(runs: list[tuple[MicroParameters, dict]], targets: Targets) -> MicroParameters:
    """The next iteration's parameters from the runs so far (micro-parameters and
    their run summaries, in order): the step the corrected scaling laws say reaches
    the targets, each knob by at most a factor ``MAX_STEP``, the stiffness ratio
    within its bounds (then E_b and c_b make up for where it stopped), and held
    while Poisson's ratio is met."""
    micro, summary = runs[-1]
    matrix = sensitivities(runs)
    wanted = np.array([np.log(targets.youngs_modulus), np.log(targets.ucs), targets.poisson_ratio])
    miss = wanted - _properties(summary)
    knobs = _knobs(micro)
    if targets.miss("poisson_ratio", summary["poisson_ratio"]) is None:
        ratio_step = 0.0
    else:
        ratio_step = float(np.linalg.lstsq(matrix, miss, rcond=None)[0][2])
    low, high = np.log(STIFFNESS_RATIO_BOUNDS)
    ratio_step = float(np.clip(knobs[2] + ratio_step, low, high) - knobs[2])
    ratio_step = float(np.clip(ratio_step, -np.log(MAX_STEP), np.log(MAX_STEP)))
    # E_b and c_b for the ratio's step: the upper rows of the linear model
    rest = np.linalg.lstsq(matrix[:2, :2], miss[:2] - matrix[:2, 2] * ratio_step, rcond=None)[0]
    steps = np.clip([*rest, ratio_step], -np.log(MAX_STEP), np.log(MAX_STEP))
    values = np.exp(knobs + steps)
    return dataclasses.replace(micro, **dict(zip(KNOBS.values(), map(float, values))))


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
        The targets were not met within ``max_runs``, or a knob hit its bound.
    """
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
