#!/usr/bin/env bash
# Installs the Debian 12 packages manta needs (when missing) and builds it.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
shift || true
mkdir -p "$build" && build="$(cd "$build" && pwd)"

packages=(build-essential cmake pkg-config libeigen3-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev
          libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libceres-dev libsqlite3-dev
          libopenblas-dev  # the panel method's dense LU (OpenBLAS's LAPACK)
          openfoam openmpi-bin  # OpenFOAM v1912: the RANS back end (manta captive --solver openfoam)
          python3 python3-matplotlib  # the report renderer (manta report)
          python3-dev pybind11-dev python3-numpy)  # the Python module (import manta)
# The tests also open the report in a headless browser, check its manifest against its JSON
# schema and run the Python API's pytest suite: MANTA_TEST_PACKAGES=1 adds Chromium, jsonschema
# and pytest.
if [ "${MANTA_TEST_PACKAGES:-0}" = 1 ]; then packages+=(chromium python3-jsonschema python3-pytest); fi
# The fuzzing harness (scripts/fuzz.sh) builds with clang, its OpenMP and libFuzzer runtimes.
if [ "${MANTA_FUZZ_PACKAGES:-0}" = 1 ]; then packages+=(clang libomp-dev libclang-rt-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "manta setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
# MANTA_BUILD_TARGET: build only that target (the fuzzers' build needs nothing else).
cmake --build "$build" -j "$(nproc)" ${MANTA_BUILD_TARGET:+--target "$MANTA_BUILD_TARGET"}

# The Python module (build/python/manta) of the default build: on Debian's python3 path through a
# .pth file in its site directory for local packages, where the set-up runs as root; otherwise
# PYTHONPATH. (Other build trees, the sanitizer's for one, are not installed.)
[ "$build" = "$here/build" ] || exit 0
site="$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])' 2>/dev/null || true)"
if [ -n "$site" ] && mkdir -p "$site" 2>/dev/null && [ -w "$site" ]; then
  echo "$build/python" > "$site/manta.pth"
else
  echo "manta setup: add $build/python to PYTHONPATH to import manta"
fi
