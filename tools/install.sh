#!/usr/bin/env bash
# The Python package and its dependencies, tools for the tests included (editable:
# the workflow and the tests run this checkout's src/).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check -e '.[test]'
