#!/usr/bin/env bash
# Builds pfc with AddressSanitizer + UndefinedBehaviorSanitizer (PFC_SANITIZE)
# into build-asan/ and runs the whole test suite there. Any ASan/UBSan report
# fails the test that triggered it (-fno-sanitize-recover, halt_on_error).
# Without arguments it runs every test not tagged [slow] (the slow ones are
# the big TOSCA checks, 10-20x slower under ASan); arguments are a Catch2
# test spec instead (e.g. '*' for all, or '[bad_input]').
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-asan}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake -S . -B "$BUILD" -DPFC_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
if [ $# -eq 0 ]; then set -- '~[slow]'; fi
"$BUILD/bin/pfc_tests" "$@"
