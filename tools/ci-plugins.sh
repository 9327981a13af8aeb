#!/usr/bin/env bash
# The plugin examples as an outside user builds them: installs omnitraj from a finished build
# to a temporary prefix, then for every examples/plugins/<name>/ (a standalone CMake project that uses
# find_package(omnitraj) and builds lib<name>.so):
#   - configures and builds it against the INSTALLED package only, and runs its own tests;
#   - `omnitraj list --plugin` must show it, `omnitraj plan --plugin` must plan its
#     problem.json (exit 0) and `omnitraj check --plugin` must pass;
#   - plans the problem once more with the plugin named in the file's "plugins" instead, as a
#     path relative to the problem file.
# Before that, the installed headers (tests/installed/, an outside project): no internal header is
# installed, every installed one compiles alone, and a plugin that includes the plugin API by
# its earlier path (core/plugin_api.hpp) builds with a deprecation warning and loads, while one
# that includes plugins/plugin_api.hpp builds without any warning.
# Usage: bash tools/ci-plugins.sh [BUILD_DIR]   (default: build, already built)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=$(nproc 2>/dev/null || echo 2)
work=$(mktemp -d "${TMPDIR:-/tmp}/omnitraj-ci-plugins.XXXXXX")
trap 'rm -rf "$work"' EXIT

step() { echo "ci-plugins: $*"; }
fail() { echo "ci-plugins: $*" >&2; exit 1; }

step "installing $build to a temporary prefix"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
omnitraj="$work/prefix/bin/omnitraj"
"$omnitraj" --version

headers="$work/installed"
step "the installed headers: no internal one, each compiles alone"
cmake -S tests/installed -B "$headers" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$headers" -j"$jobs" --target headers_alone >/dev/null
step "a plugin with core/plugin_api.hpp builds with the deprecation warning, one with plugins/plugin_api.hpp without"
for api in old new; do
  cmake --build "$headers" --target ${api}_include >"$headers/$api.log" 2>&1 ||
    { cat "$headers/$api.log" >&2; fail "the plugin ${api}_include did not build"; }
  "$omnitraj" list --plugin "$headers/lib${api}_include.so" | grep -q "\[plugin ${api}_include\]" ||
    fail "'omnitraj list --plugin' does not show ${api}_include"
done
grep -q "warning: .*core/plugin_api.hpp is deprecated" "$headers/old.log" ||
  { cat "$headers/old.log" >&2; fail "including core/plugin_api.hpp showed no deprecation warning"; }
if grep -qi "warning" "$headers/new.log"; then
  cat "$headers/new.log" >&2; fail "including plugins/plugin_api.hpp showed a warning"
fi

count=0
for dir in examples/plugins/*/; do
  dir=${dir%/}
  name=$(basename "$dir")
  out="$work/$name"
  step "$name: building against the installed package"
  cmake -S "$dir" -B "$out" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$out" -j"$jobs" >/dev/null
  plugin="$out/lib$name.so"
  [ -f "$plugin" ] || fail "$name did not build $plugin"
  if [ -f "$out/CTestTestfile.cmake" ]; then
    step "$name: its own tests"
    (cd "$out" && ctest --output-on-failure)
  fi
  step "$name: omnitraj list / plan / check with --plugin"
  "$omnitraj" list --plugin "$plugin" | grep -q "\[plugin $name\]" ||
    fail "'omnitraj list --plugin' does not show $name"
  "$omnitraj" plan "$dir/problem.json" -o "$out/trajectory.json" --plugin "$plugin"
  "$omnitraj" check "$dir/problem.json" --plugin "$plugin"
  step "$name: plan with \"plugins\": [\"lib$name.so\"] in the problem file"
  sed "0,/{/s//{\n  \"plugins\": [\"lib$name.so\"],/" "$dir/problem.json" >"$out/problem.json"
  "$omnitraj" plan "$out/problem.json" -o "$out/trajectory2.json" -q
  count=$((count + 1))
done
[ "$count" -gt 0 ] || fail "no plugin examples found"
# The Python module, where it was built: importable from the installed prefix alone.
if [ -d "$build/python/omnitraj" ]; then
  step "the Python module from the installed prefix"
  site="$work/prefix/lib/python3/dist-packages"
  slot="$(pwd)/examples/slot.json"
  (cd "$work" && PYTHONPATH="$site" /usr/bin/python3 -c "
import omnitraj, sys
assert omnitraj.__file__.startswith('$site'), omnitraj.__file__
r = omnitraj.plan(omnitraj.Problem.from_file(sys.argv[1]))
assert r.verified, r.message
print('ci-plugins: omnitraj', omnitraj.__file__, 'plans', sys.argv[1], r.status)
" "$slot")
fi
step "all $count plugin examples build, plan and pass the check"
