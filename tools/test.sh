#!/usr/bin/env bash
# The project's test command (README): lint, then the fast tier (no engine),
# then the engine's build and the tests that start it. Arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install.sh
pytest() { python3 -m pytest -q --durations=15 "$@"; }
pytest tests/test_style.py "$@"
pytest -m "not engine" --ignore=tests/test_style.py "$@"
failcast-engine build
pytest -m engine "$@"
