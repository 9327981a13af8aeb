#!/usr/bin/env bash
# Installs what is missing, builds, and runs the end-to-end demo on built-in data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
build/bin/omnitraj demo --out out/demo "$@"
