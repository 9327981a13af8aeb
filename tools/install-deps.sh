#!/usr/bin/env bash
# Installs the Debian packages omnitraj builds with, when any is missing. Needs root (or sudo).
# Usage: bash tools/install-deps.sh [--figures] [--python] [--sanitizers] [--readers]
#   --figures     also python3-matplotlib (the demo's and the benches' PNG charts)
#   --python      also pybind11, numpy, pytest and pandas (the Python module and its tests, python/)
#   --sanitizers  also clang and its runtimes (the ASan/UBSan build and the libFuzzer targets)
#   --readers     also the independent readers of the export tests: python3-rosbag, Node.js and
#                 npm (tests/js's packages come from the npm registry: tools/test.sh runs npm ci)
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libfmt-dev nlohmann-json3-dev
          libcli11-dev libgtest-dev libbenchmark-dev libnlopt-cxx-dev coinor-libipopt-dev
          libceres-dev libsqlite3-dev libassimp-dev liboctomap-dev libfcl-dev libccd-dev
          libqhull-dev libompl-dev
          librosbag-storage-dev libtrajectory-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
          libstd-msgs-dev libroscpp-core-dev libconsole-bridge-dev pluginlib-dev libfastcdr-dev)
for arg in "$@"; do
  case "$arg" in
    --figures) packages+=(python3-matplotlib) ;;
    --python) packages+=(pybind11-dev python3-dev python3-numpy python3-pytest python3-pandas) ;;
    --sanitizers) packages+=(clang libclang-rt-dev) ;;
    --readers)
      packages+=(python3-rosbag)
      # Node.js and npm from Debian only where the machine has none (the machine's own
      # nodejs package, NodeSource's, carries npm and conflicts with Debian's npm).
      if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
        packages+=(nodejs npm)
      fi ;;
    *) echo "install-deps: unknown option '$arg' (known: --figures, --python, --sanitizers, --readers)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps: need root to run: apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
