"""Automatic calibration of a rock's micro-parameters to laboratory E, UCS and Poisson's ratio.

The paper's method, automated: E grows linearly with E_b (through the origin,
as the engine's scaling test shows), UCS with c_b, while cohesion barely
moves E.  Each iteration runs one compression and moves every knob on its
own property:

    E_b -> E,   c_b -> UCS,   stiffness_ratio -> Poisson's ratio.

A knob takes the secant step through its last two runs (the paper's straight
line through two runs) when that line rises as physics says it must; the
first step, and any step whose line falls because another knob moved in the
same iteration (softer shear springs lower E by a few per cent), is
proportional for E_b and c_b (the line through the origin) and a fixed
factor for the stiffness ratio.

The stiffness ratio k_n/k_s = E_b/G_b moves the macroscopic Poisson's
ratio: softer shear springs let the sample bulge more.  Tied to nu_b as for
an isotropic solid, 2(1 + nu_b), it cannot pass 3 (nu_b < 0.5), which left
three of the paper's rocks below their laboratory Poisson's ratio (nu_b
0.25 -> 0.45 raised rock 1's from 0.189 to 0.210 only), so the bond has
the ratio as a parameter of its own, starting from that relation and bounded
by ``STIFFNESS_RATIO_BOUNDS``.  With ``poisson="required"`` a target beyond
the bound fails the calibration; with ``poisson="closest"`` the calibration
settles for the bound, finishes on E and UCS and records the miss.

Iteration stops when every property lies within its tolerance of the
middle of the laboratory range, or fails with a CalibrationError after
``max_runs`` runs, naming what missed.

An interrupted calibration resumes: each iteration's run folder survives a
failed job, and an iteration whose finished run was made with exactly the
parameters (sample, micro-parameters, loading, engine binary) that the
replayed history asks for is read back instead of run again, so the result
is that of an uninterrupted calibration.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

from failcast import engine
from failcast.atomic import write_text
from failcast.macro import FAILED
from failcast.outputs import OutputError, read_json
from failcast.parameters import Loading, MicroParameters, Sample, run_parameters
from failcast.simulation import run_compression

# property in the run summary -> the micro-parameter that steers it
KNOBS = {"youngs_modulus": "E_b", "ucs": "c_b", "poisson_ratio": "stiffness_ratio"}
# k_n/k_s: from shear springs as stiff as the normal ones to ten times softer
STIFFNESS_RATIO_BOUNDS = (1.0, 10.0)
FIRST_RATIO_FACTOR = 1.5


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


def _secant(history: list[tuple[float, float]], target: float) -> float | None:
    """Knob value where the line through the last two (knob, property) points hits
    target, if that line rises (each property grows with its knob)."""
    if len(history) < 2:
        return None
    (x0, y0), (x1, y1) = history[-2], history[-1]
    if x1 == x0 or (y1 - y0) / (x1 - x0) <= 0:
        return None
    return x1 + (target - y1) * (x1 - x0) / (y1 - y0)


def next_micro(micro: MicroParameters, history: dict[str, list[tuple[float, float]]],
               targets: Targets) -> MicroParameters:
    """The next iteration's parameters from every (knob, property) pair seen so far."""
    changes = {}
    for prop, knob in KNOBS.items():
        points, target = history[prop], getattr(targets, prop)
        knob_value, value = points[-1]
        guess = _secant(points, target)
        if knob == "stiffness_ratio":
            # held while Poisson's ratio is met: it moves E as well, and a secant through
            # two nearly equal ratios would only amplify the noise in Poisson's ratio
            if targets.miss(prop, value) is None:
                guess = knob_value
            elif guess is None:
                guess = knob_value * (FIRST_RATIO_FACTOR if value < target else 1 / FIRST_RATIO_FACTOR)
            changes[knob] = min(max(guess, STIFFNESS_RATIO_BOUNDS[0]), STIFFNESS_RATIO_BOUNDS[1])
        else:  # proportional when no rising line; never more than a factor 3 at once
            guess = knob_value * target / value if guess is None else guess
            changes[knob] = min(max(guess, knob_value / 3), knob_value * 3)
    return dataclasses.replace(micro, **changes)


def calibrate(folder: Path, sample: Sample, start: MicroParameters, loading: Loading,
              targets: Targets, *, max_runs: int = 8, sample_file: Path | None = None,
              binary: Path | None = None) -> dict:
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
        by default ``sample`` is packed for every iteration.
    binary : Path, optional
        The LIGGGHTS binary; by default the one built from the current sources.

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
    micro = start
    history: dict[str, list[tuple[float, float]]] = {prop: [] for prop in KNOBS}
    iterations: list[dict] = []
    unreachable: dict = {}  # Poisson's ratio left at the stiffness ratio's bound ("closest")
    for run in range(1, max_runs + 1):
        iteration = folder / f"iteration_{run:02d}"
        summary = _finished_run(iteration, sample, micro, loading, binary)
        if summary is None:
            summary = run_compression(iteration, sample, micro, loading,
                                      sample_file=sample_file, binary=binary).summary
        misses = targets.misses(summary)
        iterations.append({"run": run, "micro": micro.rock_parameters(),
                           **{prop: summary[prop] for prop in (*KNOBS, "critical_strain")},
                           "wall_time": summary["wall_time"], "misses": misses})
        if not misses:
            return _finish(folder, micro, targets, iterations, unreachable)
        for prop, knob in KNOBS.items():
            history[prop].append((getattr(micro, knob), summary[prop]))
        following = next_micro(micro, history, targets)
        stuck = [p for p, k in KNOBS.items() if p in misses
                 and getattr(following, k) == getattr(micro, k)]
        if stuck == ["poisson_ratio"] and targets.poisson == "closest":
            targets = dataclasses.replace(targets, poisson_tolerance=float("inf"))
            unreachable = {"poisson_ratio": summary["poisson_ratio"],
                           "stiffness_ratio": micro.stiffness_ratio}
            if not targets.misses(summary):  # E and UCS already met: done at the bound
                return _finish(folder, micro, targets, iterations, unreachable)
        elif stuck:
            raise CalibrationError(f"{', '.join(stuck)} cannot reach the target: its knob "
                                   f"({', '.join(KNOBS[p] for p in stuck)}) is at its bound; "
                                   f"last run: {_describe(iterations[-1])}")
        micro = following
    raise CalibrationError(f"targets not reached in {max_runs} runs; last run: "
                           f"{_describe(iterations[-1])}")


def _finished_run(folder: Path, sample: Sample, micro: MicroParameters, loading: Loading,
                  binary: Path) -> dict | None:
    """The summary of a finished run in ``folder`` made with exactly these parameters, if any."""
    try:
        summary = read_json(folder / "macro.json")
    except OutputError:  # never run, or unfinished
        return None
    made_with = {"sample": dataclasses.asdict(sample), "micro": dataclasses.asdict(micro),
                 "loading": dataclasses.asdict(loading), "engine": str(binary),
                 "stop_reason": FAILED}
    same = all(summary.get(key) == value for key, value in made_with.items())
    return summary if same else None


def calibrate_rock(folder: Path, rock: dict, settings: dict, sample_settings: dict,
                   loading_settings: dict, *, sample_file: Path | None = None,
                   binary: Path | None = None) -> dict:
    """Calibrate one rock of the config, from its micro-parameters to the middle of
    its laboratory ranges, with the config's ``calibration`` ``settings``, on
    ``sample_file`` (by default its reference packing, packed per iteration)."""
    targets = Targets.middle_of(rock["laboratory"],
                                relative_tolerance=settings["relative_tolerance"],
                                poisson_tolerance=settings["poisson_tolerance"],
                                poisson=settings["poisson"])
    sample, micro, loading = run_parameters(rock["geometry"], sample_settings, loading_settings,
                                            rock["micro"])
    return calibrate(folder, sample, micro, loading, targets, max_runs=settings["max_runs"],
                     sample_file=sample_file, binary=binary)


def rock_micro(rock: dict, calibration_report: Path | str | None) -> dict:
    """A rock's micro-parameters: calibrated when a calibration report is given,
    else the config's."""
    if calibration_report is None:
        return rock["micro"]
    return read_json(calibration_report)["micro"]


def _finish(folder: Path, micro: MicroParameters, targets: Targets, iterations: list[dict],
            unreachable: dict) -> dict:
    report = {"micro": micro.rock_parameters(), "targets": dataclasses.asdict(targets),
              "runs": len(iterations), "wall_time": sum(i["wall_time"] for i in iterations),
              "unreachable": unreachable, "iterations": iterations}
    write_text(folder / "calibration.json", json.dumps(report, indent=2) + "\n")
    return report


def _describe(iteration: dict) -> str:
    return ", ".join(f"{prop} {iteration[prop]:.4g} (off by {miss:+.3g})"
                     for prop, miss in iteration["misses"].items())
