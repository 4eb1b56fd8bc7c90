"""The study's runs: which simulations exist and with what parameters.

Per rock, ``training_runs`` training runs draw each varied micro-parameter
uniformly within +-``spread`` (relative) of the rock's micro-parameters and
pack a new sample (seed = the rock's sample seed + run index); the paper's
ten samples per rock differ the same two ways.  Two verification runs per
rock: ``test<R>1`` is drawn like a training run but with an unseen packing
and unseen parameters (slightly modified); ``test<R>2`` multiplies one
micro-parameter by the rock's stated factor so that one macro-property
clearly differs (significantly modified).  Everything follows from the
config and its seeds, so the plan is the same on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

VERIFICATION_SEED_OFFSET = 100  # packing seeds of verification runs: clear of training ones


@dataclass(frozen=True)
class RunSpec:
    run_id: str
    rock: str
    split: str  # "training" or "verification"
    kind: str  # "training", "slightly modified" or "significantly modified"
    seed: int  # packing seed
    factors: dict  # micro-parameter -> factor on the rock's (possibly calibrated) value
    particle_dumps: bool  # per-particle views for the sample figures

    def micro(self, base: dict) -> dict:
        """This run's micro-parameters, given the rock's."""
        return {name: value * self.factors.get(name, 1.0) for name, value in base.items()}

    def labels(self) -> dict:
        """What the run's summary records of its place in the study."""
        return {"run": self.run_id, "rock": self.rock, "split": self.split, "kind": self.kind}


def _drawn_factors(spread: dict, rng: np.random.Generator) -> dict:
    return {name: 1 + spread[name] * rng.uniform(-1, 1) for name in sorted(spread)}


def plan(config: dict) -> dict[str, RunSpec]:
    """All runs of the study.

    Parameters
    ----------
    config : dict
        A validated configuration (``failcast.config.validate``): its ``rocks``,
        ``study`` and ``sample`` sections are read.

    Returns
    -------
    dict of str to RunSpec
        Run id (``<rock>_train<NN>``, ``<rock>_test<R>1``, ``<rock>_test<R>2``) to
        its specification, rock by rock, training runs first.  Micro-parameters
        are factors (dimensionless) on the rock's calibrated values; packing
        seeds are integers.

    Examples
    --------
    >>> runs = plan(failcast.config.load())
    >>> runs["rock1_test12"].factors
    {'c_b': 1.3}
    """
    study = config["study"]
    runs: dict[str, RunSpec] = {}
    for number, (rock_id, rock) in enumerate(config["rocks"].items(), start=1):
        # one generator per rock: adding a rock leaves the others' draws alone
        rng = np.random.default_rng([study["seed"], number])
        base_seed = config["sample"]["seed"]
        for index in range(study["training_runs"]):
            run_id = f"{rock_id}_train{index + 1:02d}"
            runs[run_id] = RunSpec(run_id, rock_id, "training", "training", base_seed + index,
                                   _drawn_factors(study["spread"], rng),
                                   particle_dumps=index == 0)
        slightly = _drawn_factors(study["spread"], rng)
        significantly = dict(rock["significant_change"])
        for suffix, kind, factors in (("1", "slightly modified", slightly),
                                      ("2", "significantly modified", significantly)):
            run_id = f"{rock_id}_test{number}{suffix}"
            runs[run_id] = RunSpec(run_id, rock_id, "verification", kind,
                                   base_seed + VERIFICATION_SEED_OFFSET + int(suffix), factors,
                                   particle_dumps=False)
    return runs
