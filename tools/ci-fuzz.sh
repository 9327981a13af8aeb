#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time under ASan + UBSan and fails on any finding
# (crash, sanitizer report, uncaught exception, broken invariant, timeout or out of memory).
# Reuses the build of tools/ci-sanitizers.sh when it is there. Findings are left in
# ARTIFACTS (default fuzz-artifacts/): add each to fuzz/corpus/<target>/regression-<name>
# once fixed, so that it is replayed by every later run and by ctest.
# When it configures the folder itself it builds no tests: only the instrumented library and
# the targets (about 4 minutes on 2 cores), which is what .ci/run uses.
# Usage: FUZZ_SECONDS=60 bash tools/ci-fuzz.sh [BUILD_DIR]   (default build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --sanitizers
build=${1:-build-sanitize}
seconds=${FUZZ_SECONDS:-60}
jobs=${JOBS:-$(nproc)}
artifacts=${ARTIFACTS:-fuzz-artifacts}
start=$(date +%s)

if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q "OMNITRAJ_FUZZ:BOOL=ON" "$build/CMakeCache.txt"; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DOMNITRAJ_FUZZ=ON -DOMNITRAJ_BUILD_BENCH=OFF \
    -DOMNITRAJ_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$build" --target omnitraj_fuzzers -j"$jobs"
built=$(date +%s)

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
for exe in "$build"/bin/fuzz_*; do
  target=$(basename "$exe")
  # Mutate a copy: the repository's corpus only changes by hand (seeds and regressions).
  mkdir -p "$work/$target"
  cp fuzz/corpus/"$target"/* "$work/$target"/ 2>/dev/null || true
  dict=()
  case "$target" in *_reader | fuzz_export) dict=(-dict=fuzz/json.dict) ;; esac
  echo "ci-fuzz: $target for ${seconds} s"
  if ! "$exe" "$work/$target" "${dict[@]}" -max_total_time="$seconds" -timeout=30 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
      -artifact_prefix="$artifacts/$target-" >"$work/$target.log" 2>&1; then
    echo "ci-fuzz: FINDING in $target:"
    tail -n 60 "$work/$target.log"
    failed=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$work/$target.log" | tr '\n' ' '
    echo
  fi
done
echo "ci-fuzz: build $((built - start)) s, fuzzing $(($(date +%s) - built)) s"
exit $failed
