#!/usr/bin/env bash
# omnitraj without its optional libraries (NLopt, Ipopt, Ceres, SQLite and OMPL all OFF,
# cmake/omnitrajOptionalDeps.cmake): configures, builds and passes its tests. The tests of a
# left-out library are not built or skip, saying why. Cheap on purpose, for CI's time budget:
# -O1 without debug information (-O0 compiles hardly faster, parsing is most of the time, and
# the tests would run far slower), no Python module (its link-time optimisation) and no
# microbenchmarks; the library, the program, the plugins and the tests are all built, and
# ctest runs every test this build has. First, with each library hidden from CMake in turn,
# configuring with its option ON must fail and name the option.
# Usage: bash tools/ci-minimal.sh [BUILD_DIR]   (default: build-minimal)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-minimal}
jobs=$(nproc 2>/dev/null || echo 2)
fail() { echo "ci-minimal: $*" >&2; exit 1; }
start=$(date +%s)
# With its library missing, an option left ON stops the configure, naming the option.
probe=$(mktemp -d "${TMPDIR:-/tmp}/omnitraj-ci-minimal.XXXXXX")
trap 'rm -rf "$probe"' EXIT
for missing in NLopt:NLOPT PkgConfig:IPOPT Ceres:CERES SQLite3:SQLITE ompl:OMPL; do
  package=${missing%%:*} option=OMNITRAJ_WITH_${missing##*:}
  if cmake -S . -B "$probe/$package" -DCMAKE_DISABLE_FIND_PACKAGE_"$package"=TRUE \
       >"$probe/$package.log" 2>&1; then
    fail "configuring without $package passed with $option ON"
  fi
  grep -q -- "-D$option=OFF" "$probe/$package.log" ||
    { cat "$probe/$package.log" >&2; fail "configuring without $package: the error does not name $option"; }
done
# A build type of its own: the top-level CMakeLists.txt pins Release to -O3.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=CiMinimal -DCMAKE_CXX_FLAGS_CIMINIMAL="-O1 -DNDEBUG" \
  -DOMNITRAJ_WITH_NLOPT=OFF -DOMNITRAJ_WITH_IPOPT=OFF -DOMNITRAJ_WITH_CERES=OFF \
  -DOMNITRAJ_WITH_SQLITE=OFF -DOMNITRAJ_WITH_OMPL=OFF -DOMNITRAJ_PYTHON=OFF -DOMNITRAJ_BUILD_BENCH=OFF
cmake --build "$build" -j"$jobs"
built=$(date +%s)
"$build/bin/omnitraj" --version
# Left out means not linked either.
if readelf -d "$build/lib/libomnitraj.so" "$build/bin/omnitraj" |
     grep -iE "NEEDED.*(nlopt|ipopt|ceres|sqlite|ompl)"; then
  fail "the build without NLopt, Ipopt, Ceres, SQLite and OMPL links one of them (above)"
fi
ctest --test-dir "$build" --output-on-failure -j"$jobs"
echo "ci-minimal: configure and build $((built - start)) s, ctest $(($(date +%s) - built)) s"
