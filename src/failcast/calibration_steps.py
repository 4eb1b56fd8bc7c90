"""How a calibration steps E_b, c_b and the stiffness ratio from the runs so far.

The scaling laws of a bonded-particle model at a fixed packing say most of
how: every stiffness scales with E_b, so E is proportional to E_b and Poisson's
ratio does not move with it; every strength scales with c_b, so UCS is
proportional to c_b.  E/E_b, UCS/c_b and Poisson's ratio then depend on the
stiffness ratio k_n/k_s alone (``_RatioLaws``).  So each iteration sets the
ratio for the target Poisson's ratio first, then E_b and c_b for E and UCS at
that ratio; once Poisson's ratio is met the ratio stays, and E_b and c_b scale
by what E and UCS missed by.  E follows within 0.5 %, UCS within the 1-2 %
that any change of micro-parameters moves these undamped runs by.  The ratio
moves UCS by a few per cent more, in ways no smooth law follows, which is why it
is settled first.  No knob moves by more than a factor ``MAX_STEP`` at once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from failcast.parameters import MicroParameters

# property in the run summary -> the micro-parameter that steers it
KNOBS = {"youngs_modulus": "E_b", "ucs": "c_b", "poisson_ratio": "stiffness_ratio"}
# k_n/k_s, shear springs softer than normal ones (at 1 the Voigt estimate is 0)
STIFFNESS_RATIO_BOUNDS = (1.1, 10.0)
# d log(E/E_b, UCS/c_b, Poisson's ratio / Voigt) / d log(ratio) until two runs measure
# them: rock 1's sample at the config's micro-parameters, ratio 2.5 against 10
# (docs/workflow.md, "Calibration")
RATIO_SENSITIVITY = (-0.30, -0.23, 0.06)
# two runs whose ratios differ by less (in log) measure no slope (Poisson's ratio
# moves by about 3e-4 between runs at one ratio): the prior stays
RATIO_SPAN = 0.05
RATIO_GRID = 64  # ratios between the bounds searched for the Poisson target's roots
MAX_STEP = 3.0  # largest factor a knob moves by in one iteration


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
    slopes between it and the latest earlier run whose ratio differs by more than
    ``RATIO_SPAN``, else ``RATIO_SENSITIVITY``.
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
                measured = np.log(last / point(earlier, seen)) / span
                if np.all(np.isfinite(measured)):  # a property <= 0 measures nothing
                    slopes = tuple(map(float, measured))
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
        """The stiffness ratio these laws give ``poisson_ratio`` at: of the roots
        within the bounds the nearest to the last run's, else the bound that comes
        closest (a measured slope can make the law peak between the bounds)."""

        def miss(log_ratio: float) -> float:
            return float(self.at(np.exp(log_ratio))[2] - poisson_ratio)

        low, high = np.log(STIFFNESS_RATIO_BOUNDS)
        grid = np.linspace(low, high, RATIO_GRID)
        misses = np.array([miss(x) for x in grid])
        crossings = np.flatnonzero(misses[:-1] * misses[1:] <= 0)  # grid intervals with a root
        if not len(crossings):
            return min(STIFFNESS_RATIO_BOUNDS, key=lambda bound: abs(miss(np.log(bound))))
        chosen = min(crossings, key=lambda i: abs(grid[i] - np.log(self.ratio)))
        # bracketed as widely as holds no other root: a single root by the bounds themselves
        earlier, later = crossings[crossings < chosen], crossings[crossings > chosen]
        left = grid[earlier[-1] + 1] if len(earlier) else low
        right = grid[later[0]] if len(later) else high
        root = brentq(miss, left, right, xtol=1e-12)
        return float(np.clip(np.exp(root), *STIFFNESS_RATIO_BOUNDS))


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
