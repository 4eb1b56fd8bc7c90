"""Shared fixtures: the project's LIGGGHTS binary and the smoke study, made once per session.

Every test that starts LIGGGHTS asks for the ``liggghts`` fixture (itself or
through another fixture) and is marked ``engine`` here, so the fast tier,
``pytest -m "not engine"``, runs without an engine build.
"""

from __future__ import annotations

import pytest

from failcast import engine
from smoke_outputs import snakemake


@pytest.fixture(scope="session")
def liggghts():
    """Path of the BONDGRAN LIGGGHTS binary (built now if the cache lacks it)."""
    return engine.build()


@pytest.fixture(scope="session")
def smoke(tmp_path_factory, liggghts):
    """One smoke study for every test that reads one (tests/test_workflow.py,
    tests/test_reading.py): both designs, the default target (the paper's),
    `generalise`, and `compare` beside the paper's."""
    workdir = tmp_path_factory.mktemp("smoke")
    result = snakemake(workdir, "all", "generalise", "compare", timeout=2400)
    assert result.returncode == 0, result.stderr[-3000:]
    return workdir


def pytest_collection_modifyitems(items):
    for item in items:
        if "liggghts" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.engine)
