"""A cheap rock for tests: a few hundred particles that fail within ~10,000 steps."""

import dataclasses

import yaml

from failcast import config as configuration
from failcast.bench.samples import SMALL_CYLINDER, SMALL_ROCK
from failcast.parameters import Loading

__all__ = ["SMALL_CYLINDER", "SMALL_ROCK", "SMALL_LOADING", "small_rock_config"]

# a small sample fails within ~10,000 steps: checkpoints closer than the study's 1000
SMALL_LOADING = Loading(checkpoint_every=250)


def small_rock_config() -> dict:
    """The default config with the small rock as its only rock, ``tiny``, uncalibrated."""
    config = yaml.safe_load(configuration.DEFAULT_CONFIG.read_text())
    micro = dataclasses.asdict(SMALL_ROCK)
    del micro["damping"]
    config["rocks"] = {
        "tiny": {
            "name": "test rock",
            "micro": micro,
            "geometry": {
                k: getattr(SMALL_CYLINDER, k)
                for k in ("radius", "height", "r_min", "r_max", "density")
            },
            "significant_change": {"c_b": 1.3},
            "laboratory": {},
        }
    }
    # a rock without laboratory ranges: nothing to calibrate to; and no rock1 for the
    # tradeoff sweep, the ESyS validation and the size effect
    config["calibration"]["enabled"] = False
    config["tradeoff"]["rock"] = "tiny"
    config["validation"] = {"rock": "tiny"}
    config["size_effect"] = {"rock": "tiny"}
    # nor the paper's ranges of E_b and c_b to draw the paper design's runs within
    config["study"]["designs"]["paper"]["spread"] = {"E_b": 0.002, "c_b": 0.007}
    config["sample"]["packer"] = SMALL_CYLINDER.packer  # the test rock's sample, as packed
    config["loading"]["checkpoint_every"] = SMALL_LOADING.checkpoint_every
    return config
