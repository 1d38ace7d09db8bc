#!/usr/bin/env bash
# Builds pfc with AddressSanitizer + UndefinedBehaviorSanitizer (PFC_SANITIZE)
# into build-asan/ and runs the whole test suite there. Any ASan/UBSan report
# fails the test that triggered it (-fno-sanitize-recover, halt_on_error).
# Extra arguments go to ctest (e.g. -R 'bad input' for a subset).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-asan}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake -S . -B "$BUILD" -DPFC_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" "$@"
