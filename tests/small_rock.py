"""A cheap rock for tests: a few hundred particles that fail within ~10,000 steps."""

from failcast.benchmarks import SMALL_CYLINDER, SMALL_ROCK
from failcast.parameters import Loading

__all__ = ["SMALL_CYLINDER", "SMALL_ROCK", "SMALL_LOADING"]

# a small sample fails within ~10,000 steps: checkpoints closer than the study's 1000
SMALL_LOADING = Loading(checkpoint_every=250)
