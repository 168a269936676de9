#!/usr/bin/env bash
# Builds manta and runs the whole test suite (ctest).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
MANTA_TEST_PACKAGES=1 "$here/scripts/setup.sh" "$here/build"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)"
