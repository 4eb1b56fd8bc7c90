#!/usr/bin/env bash
# The main job (README): bootstrap, then the default workflow on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap.sh
snakemake --cores 2 "$@"
