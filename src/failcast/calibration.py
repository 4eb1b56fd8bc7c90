"""Automatic calibration of a rock's micro-parameters to laboratory E, UCS and Poisson's ratio.

The paper's method, automated.  Three knobs steer three properties:

    E_b -> E,   c_b -> UCS,   stiffness_ratio -> Poisson's ratio,

and the scaling laws of a bonded-particle model at a fixed packing say most of
how: every stiffness scales with E_b, so E is proportional to E_b and Poisson's
ratio does not move with it; every strength scales with c_b, so UCS is
proportional to c_b.  E/E_b, UCS/c_b and Poisson's ratio then depend on the
stiffness ratio k_n/k_s alone (``_RatioLaws``).  So each iteration sets the
ratio for the target Poisson's ratio first, then E_b and c_b for E and UCS at
that ratio; once Poisson's ratio is met the ratio stays, and E_b and c_b scale
exactly.  That matters beyond speed: at a fixed packing UCS moves by a few per
cent with the ratio in ways no smooth law follows, but not with E_b and c_b.
No knob moves by more than a factor ``MAX_STEP`` at once.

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
from scipy.optimize import brentq

from failcast import engine
from failcast.atomic import write_text
from failcast.digests import run_digests
from failcast.macro import FAILED
from failcast.outputs import OutputError, read_json
from failcast.parameters import Loading, MicroParameters, Sample, run_parameters
from failcast.simulation import pack_sample, run_compression

# property in the run summary -> the micro-parameter that steers it
KNOBS = {"youngs_modulus": "E_b", "ucs": "c_b", "poisson_ratio": "stiffness_ratio"}
# k_n/k_s, shear springs softer than normal ones (at 1 the Voigt estimate is 0)
STIFFNESS_RATIO_BOUNDS = (1.1, 10.0)
# d log(E/E_b, UCS/c_b, Poisson's ratio / Voigt) / d log(ratio) until two runs measure
# them: rock 1's sample at the config's micro-parameters, ratio 2.5 against 10
# (docs/workflow.md, "Calibration")
RATIO_SENSITIVITY = (-0.30, -0.23, 0.06)
# two runs whose ratios differ by less (in log) measure no slope: the prior stays
RATIO_SPAN = 0.01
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


def voigt_poisson(stiffness_ratio: float) -> float:
    """Poisson's ratio of a random packing of bonded spheres under uniform strain,
    (1 - l)/(4 + l) with l = k_s/k_n = 1/stiffness_ratio: the shape, not the level,
    of how the ratio sets Poisson's ratio."""
    return (stiffness_ratio - 1) / (4 * stiffness_ratio + 1)


@dataclass(frozen=True)
class _RatioLaws:
    """E/E_b, UCS/c_b and Poisson's ratio over its uniform-strain (Voigt) estimate
    as functions of the stiffness ratio: power laws through the last run, with the
    slopes of the last two runs of different ratios, else ``RATIO_SENSITIVITY``.
    Softer shear springs let the sample bulge more, and lower E and UCS a little."""

    ratio: float  # the last run's
    youngs_per_e_b: float
    ucs_per_c_b: float
    poisson_over_voigt: float
    slopes: tuple[float, float, float]  # d log of each per d log ratio

    @classmethod
    def through(cls, runs: list[tuple[MicroParameters, dict]]) -> _RatioLaws:
        def point(micro: MicroParameters, summary: dict) -> np.ndarray:
            return np.array(
                [
                    summary["youngs_modulus"] / micro.E_b,
                    summary["ucs"] / micro.c_b,
                    summary["poisson_ratio"] / voigt_poisson(micro.stiffness_ratio),
                ]
            )

        micro, summary = runs[-1]
        last = point(micro, summary)
        slopes = RATIO_SENSITIVITY
        for earlier, seen in reversed(runs[:-1]):
            span = np.log(micro.stiffness_ratio / earlier.stiffness_ratio)
            if abs(span) > RATIO_SPAN:
                slopes = tuple(map(float, np.log(last / point(earlier, seen)) / span))
                break
        return cls(micro.stiffness_ratio, *map(float, last), slopes)

    def at(self, ratio: float) -> np.ndarray:
        """E/E_b, UCS/c_b and Poisson's ratio at ``ratio``."""
        scale = (ratio / self.ratio) ** np.array(self.slopes)
        youngs, ucs, over_voigt = scale * [
            self.youngs_per_e_b,
            self.ucs_per_c_b,
            self.poisson_over_voigt,
        ]
        return np.array([youngs, ucs, over_voigt * voigt_poisson(ratio)])

    def ratio_for(self, poisson_ratio: float) -> float:
        """The stiffness ratio these laws give ``poisson_ratio`` at, within the bounds."""
        low, high = np.log(STIFFNESS_RATIO_BOUNDS)

        def miss(log_ratio: float) -> float:
            return float(self.at(np.exp(log_ratio))[2] - poisson_ratio)

        if miss(low) * miss(high) > 0:  # no root between the bounds: the nearer bound
            return float(np.exp(min((low, high), key=lambda x: abs(miss(x)))))
        return float(np.exp(brentq(miss, low, high, xtol=1e-12)))


def next_micro(runs: list[tuple[MicroParameters, dict]], targets: Targets) -> MicroParameters:
    """The next iteration's parameters from the runs so far (micro-parameters and
    their run summaries, in order): the stiffness ratio whose Poisson's ratio the
    laws through the last run give the target (held while the target is met), then
    E_b and c_b that give E and UCS at that ratio; each knob moves by at most a
    factor ``MAX_STEP``, the ratio within its bounds."""
    micro, summary = runs[-1]
    laws = _RatioLaws.through(runs)
    ratio = micro.stiffness_ratio
    if targets.miss("poisson_ratio", summary["poisson_ratio"]) is not None:
        ratio = _within_step(ratio, laws.ratio_for(targets.poisson_ratio))
    youngs_per_e_b, ucs_per_c_b, _ = laws.at(ratio)
    return dataclasses.replace(
        micro,
        E_b=_within_step(micro.E_b, targets.youngs_modulus / youngs_per_e_b),
        c_b=_within_step(micro.c_b, targets.ucs / ucs_per_c_b),
        stiffness_ratio=ratio,
    )


def _within_step(now: float, wanted: float) -> float:
    return float(np.clip(wanted, now / MAX_STEP, now * MAX_STEP))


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
