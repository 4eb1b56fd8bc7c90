"""The study's runs: which simulations exist and with what parameters, under two designs.

Per rock, ``training_runs`` training runs draw each varied micro-parameter
uniformly within +-spread (relative) of the rock's calibrated
micro-parameters; two verification runs follow: ``<rock>_test1`` is drawn
the same way (slightly modified, unseen parameters) and ``<rock>_test2``
multiplies one micro-parameter by the rock's stated factor so that one
macro-property clearly differs (significantly modified).  The paper calls
them test<N>1 and test<N>2, N being the rock's ``paper.number``.  The
designs ask two questions:

- ``paper`` (the default): does the paper's result reproduce?  As in the
  paper, all runs of a rock share one packing, the one its calibration ran
  on (seed ``sample.seed``), and the draws stay within the paper's relative
  ranges (spread ``from_paper``: each rock's own E_b and c_b ranges, e.g.
  +-0.17 % and +-0.67 % for rock 1), so the verification runs are
  near-duplicates of the training runs, as the paper's test<N>1 were.
- ``generalise``: does the method carry to a new sample?  Every run packs a
  sample of its own (training seeds ``sample.seed + index``, verification
  seeds clear of them), with wider draws.

Everything follows from the config and its seeds, so the plan is the same on
every machine, and a run's id and draws follow from its rock's id, never
from the rock's place in the config: adding, dropping or reordering a rock
leaves every other rock's runs as they were.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass

import numpy as np

DESIGNS = ("paper", "generalise")
VERIFICATION_SEED_OFFSET = 100  # packing seeds of verification runs: clear of training ones
SHIFT_SEED_OFFSET = 200  # and of the shift runs: clear of both
SHIFT = "shift"  # the split of the generalise design's shifted runs
FROM_PAPER = "from_paper"  # a spread read from each rock's reported ranges
VARIED = ("E_b", "c_b")  # what the paper's ranges vary


@dataclass(frozen=True)
class RunSpec:
    run_id: str
    rock: str
    split: str  # "training" or "verification"
    kind: str  # "training", "slightly modified" or "significantly modified"
    seed: int  # packing seed
    factors: dict  # micro-parameter -> factor on the rock's (possibly calibrated) value
    particle_dumps: bool  # per-particle views for the sample figures
    design: str = "paper"

    def micro(self, base: dict) -> dict:
        """This run's micro-parameters, given the rock's."""
        return {name: value * self.factors.get(name, 1.0) for name, value in base.items()}

    def labels(self) -> dict:
        """What the run's summary records of its place in the study."""
        return {
            "run": self.run_id,
            "rock": self.rock,
            "split": self.split,
            "kind": self.kind,
            "design": self.design,
        }

    def as_params(self) -> dict:
        """The spec as plain values: rule params Snakemake compares (a dataclass it ignores)."""
        return asdict(self)


def paper_spread(rock: dict) -> dict:
    """Relative half-widths of the E_b and c_b ranges the paper reports for a rock."""
    reported = rock.get("paper", {})
    missing = [name for name in VARIED if name not in reported]
    if missing:
        raise ValueError(
            f"spread {FROM_PAPER!r} needs the rock's paper.{' and paper.'.join(missing)}"
        )
    return {
        name: (reported[name][1] - reported[name][0]) / (reported[name][1] + reported[name][0])
        for name in VARIED
    }


def design_spread(config: dict, design: str, rock: dict) -> dict:
    """The relative half-widths of a design's draws for one rock."""
    spread = config["study"]["designs"][design]["spread"]
    return paper_spread(rock) if spread == FROM_PAPER else spread


def rock_stream(rock_id: str) -> int:
    """A stable number for a rock id (the first 8 bytes of its SHA-256): the
    rock's draws depend on its id, not on its place in the config."""
    return int.from_bytes(hashlib.sha256(rock_id.encode()).digest()[:8], "little")


def paper_test_name(rocks: dict, run_id: str) -> str | None:
    """The paper's name (``test11`` ... ``test42``) of verification run ``run_id``,
    if its rock (in the config's ``rocks``) gives its ``paper.number``."""
    rock_id, _, which = run_id.rpartition("_test")
    number = rocks.get(rock_id, {}).get("paper", {}).get("number")
    return None if number is None else f"test{number}{which}"


def _drawn_factors(spread: dict, rng: np.random.Generator) -> dict:
    return {name: 1 + spread[name] * rng.uniform(-1, 1) for name in sorted(spread)}


def plan(config: dict, design: str = "paper") -> dict[str, RunSpec]:
    """All runs of the study under one design.

    Parameters
    ----------
    config : dict
        A validated configuration (``failcast.config.validate``): its ``rocks``,
        ``study`` and ``sample`` sections are read.
    design : str
        ``"paper"`` (one shared packing per rock, the paper's ranges) or
        ``"generalise"`` (a packing per run); see the module's notes.

    Returns
    -------
    dict of str to RunSpec
        Run id (``<rock>_train<NN>``, ``<rock>_test1``, ``<rock>_test2``) to
        its specification, rock by rock, training runs first.  Micro-parameters
        are factors (dimensionless) on the rock's calibrated values; packing
        seeds are integers.

    Examples
    --------
    >>> runs = plan(failcast.config.load())
    >>> runs["rock1_test2"].factors
    {'c_b': 1.3}
    """
    if design not in DESIGNS:
        raise ValueError(f"unknown design {design!r}; choose one of {', '.join(DESIGNS)}")
    study = config["study"]
    base_seed = config["sample"]["seed"]
    shared_packing = design == "paper"
    runs: dict[str, RunSpec] = {}
    for rock_id, rock in config["rocks"].items():
        # one generator per rock, seeded by its id: other rocks never move its draws
        rng = np.random.default_rng([study["seed"], rock_stream(rock_id)])
        spread = design_spread(config, design, rock)
        for index in range(study["training_runs"]):
            run_id = f"{rock_id}_train{index + 1:02d}"
            runs[run_id] = RunSpec(
                run_id,
                rock_id,
                "training",
                "training",
                base_seed if shared_packing else base_seed + index,
                _drawn_factors(spread, rng),
                particle_dumps=index == 0,
                design=design,
            )
        slightly = _drawn_factors(spread, rng)
        significantly = {
            name: rock["significant_change"][name] for name in sorted(rock["significant_change"])
        }
        for suffix, kind, factors in (
            ("1", "slightly modified", slightly),
            ("2", "significantly modified", significantly),
        ):
            run_id = f"{rock_id}_test{suffix}"
            seed = (
                base_seed if shared_packing else base_seed + VERIFICATION_SEED_OFFSET + int(suffix)
            )
            runs[run_id] = RunSpec(
                run_id,
                rock_id,
                "verification",
                kind,
                seed,
                factors,
                particle_dumps=False,
                design=design,
            )
        if not shared_packing:
            runs.update(shift_runs(config, rock_id, design))
    return runs


def shift_label(parameter: str, factor: float) -> str:
    """A shift run's kind: which micro-parameter, by which factor (``nominal`` for 1)."""
    return "nominal" if factor == 1.0 else f"{parameter} x{factor:g}"


def shift_runs(config: dict, rock_id: str, design: str) -> dict[str, RunSpec]:
    """The graded shift runs of one rock (``study.shift``): each parameter times each
    factor, on the same packings (seeds clear of the design's other runs), the
    rock's own values once for all parameters."""
    shift = config["study"]["shift"]
    seeds = [config["sample"]["seed"] + SHIFT_SEED_OFFSET + k for k in range(shift["packings"])]
    levels = {shift_label(p, f): {p: f} for p in shift["parameters"] for f in shift["factors"]}
    runs = {}
    for label, factors in levels.items():
        name = label.replace(" x", "")
        for packing, seed in enumerate(seeds):
            run_id = f"{rock_id}_shift_{name}_p{packing + 1}"
            factors_of_run = {} if label == "nominal" else factors
            runs[run_id] = RunSpec(
                run_id, rock_id, SHIFT, label, seed, factors_of_run, False, design
            )
    return runs
