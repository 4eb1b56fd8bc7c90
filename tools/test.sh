#!/usr/bin/env bash
# The project's test command (README): bootstrap, then the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap.sh
python3 -m pytest -q "$@"
