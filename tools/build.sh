#!/usr/bin/env bash
# Configures and builds omnitraj in build/ (Release, -O3): build/bin/omnitraj and tests.
# Options are passed on to tools/install-deps.sh (--figures, --python, --sanitizers, --readers).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh "$@"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
