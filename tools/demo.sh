#!/usr/bin/env bash
# Installs what is missing (matplotlib too, for the figures), builds, and runs the end-to-end
# demo on built-in data: the paper's random map, path, corridor, plan, obstacle check, figures.
# Arguments go to `omnitraj demo` (e.g. --seed 3, --out DIR, --no-figures).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh --figures
build/bin/omnitraj demo --out out/demo "$@"
