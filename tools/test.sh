#!/usr/bin/env bash
# Installs what is missing (matplotlib too, so that the figure scripts are tested, and pybind11,
# numpy and pytest for the Python module), builds, runs every test (ctest, the module's pytest
# suite among them), then builds the example plugins as an outside project would,
# against the installed package, and plans and checks their problems (tools/ci-plugins.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash tools/build.sh --figures --python --readers
# The export tests' independent readers (tests/js/package.json, pinned by its lock file).
npm ci --prefix tests/js --no-audit --no-fund --loglevel=error
built=$(date +%s)
ctest --test-dir build --output-on-failure -j"$(nproc)"
tested=$(date +%s)
bash tools/ci-plugins.sh build
echo "test.sh: build $((built - start)) s, ctest $((tested - built)) s, plugins $(($(date +%s) - tested)) s"
