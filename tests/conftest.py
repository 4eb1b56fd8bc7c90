"""Shared fixtures: the project's LIGGGHTS binary, built once per session."""

from __future__ import annotations

import pytest

from failcast import engine


@pytest.fixture(scope="session")
def liggghts():
    """Path of the BONDGRAN LIGGGHTS binary (built now if the cache lacks it)."""
    return engine.build()
