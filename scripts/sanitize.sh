#!/usr/bin/env bash
# Builds and runs the tests once under AddressSanitizer + UndefinedBehaviorSanitizer (portable
# code generation: GCC 12 misreports uninitialised values in the AVX-512 intrinsics it would use).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMANTA_SANITIZE=ON -DMANTA_BUILD_BENCH=OFF -DMANTA_NATIVE=OFF
cd "$here/build-sanitize"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j "$(nproc)"
