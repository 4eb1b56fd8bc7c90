#!/usr/bin/env bash
# Set up a fresh Debian machine for failcast: the Python package and its
# dependencies, then the project's LIGGGHTS (which installs its own build
# dependencies with apt-get and is cached under .cache/engine).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install.sh
failcast-engine build
