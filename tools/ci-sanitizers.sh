#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer: configures a
# separate build folder with clang (-O1 with line tables for the reports' file:line, assertions
# on, every finding fatal), builds every
# target (the libFuzzer targets too, so tools/ci-fuzz.sh can reuse the build) and runs ctest,
# which also replays every fuzz seed and regression input once (fuzz_*_corpus tests). Then the
# thread pool's test alone under ThreadSanitizer.
# Usage: bash tools/ci-sanitizers.sh [BUILD_DIR]   (default build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --sanitizers
build=${1:-build-sanitize}
jobs=${JOBS:-$(nproc)}
start=$(date +%s)

CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DOMNITRAJ_FUZZ=ON -DOMNITRAJ_BUILD_BENCH=OFF \
  -DOMNITRAJ_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j"$jobs"
built=$(date +%s)

# Leaks, use-after-return and initialisation order as well; every report stops the process.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 600
tested=$(date +%s)

# The thread pool's hand-off, the one place where threads share memory without a lock, under
# ThreadSanitizer: its own source and test only (a few seconds; TSan cannot share a build
# with ASan).
mkdir -p "$build/tsan"
clang++ -std=c++17 -O1 -g -fsanitize=thread -I. problem/piece_pool.cpp tests/piece_pool_test.cpp \
  -lgtest -lgtest_main -pthread -o "$build/tsan/piece_pool_test"
TSAN_OPTIONS="halt_on_error=1" "$build/tsan/piece_pool_test"
echo "ci-sanitizers: build $((built - start)) s, tests $((tested - built)) s," \
     "thread pool under TSan $(($(date +%s) - tested)) s"
