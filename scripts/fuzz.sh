#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/: clang, -fsanitize=fuzzer,address,undefined) and runs each
# for SECONDS over its corpus: seeds from data/ and tests/ (copied into build-fuzz/corpus/<target>,
# which keeps what libFuzzer finds interesting) and the committed regression inputs of
# fuzz/corpus/<target>/. A crash, sanitizer report, leak, hang (> 10 s per input) or
# out-of-memory (> 2.5 GB) fails the script; the input is saved in build-fuzz/findings/<target>/
# and belongs in fuzz/corpus/<target>/ once fixed.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 10)] [TARGET...]
#   CI:         bash scripts/fuzz.sh 10          (seven targets, about a minute)
#   developers: bash scripts/fuzz.sh 1800 case   (half an hour on the case reader)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-10}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(coefficient_set vehicle_file captive_matrix case captive_csv foam_forces trial_csv)
build="$here/build-fuzz"
MANTA_FUZZ_PACKAGES=1 MANTA_BUILD_TARGET=fuzzers "$here/scripts/setup.sh" "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DMANTA_FUZZ=ON -DMANTA_BUILD_TESTS=OFF -DMANTA_BUILD_BENCH=OFF -DMANTA_NATIVE=OFF

seeds() {  # the seed files of a target
  case "$1" in
    coefficient_set) ls "$here"/data/vehicles/*.json "$here"/tests/app/bad_input/*.json ;;
    vehicle_file) ls "$here"/data/geometry/*.toml "$here"/data/reference/bodies_of_revolution/*.toml "$here"/tests/cfd/bad/*.toml ;;
    captive_matrix) ls "$here"/data/matrices/*.toml ;;
    case) ls "$here"/tests/app/*.toml "$here"/tests/app/bad_input/*.toml ;;
    captive_csv) ls "$here"/data/results/*/captive.csv ;;
    foam_forces) ;;
    trial_csv) ls "$here"/tests/app/identify/*.csv ;;
  esac 2>/dev/null || true
}

failed=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings" "$here/fuzz/corpus/$t"
  for f in $(seeds "$t"); do cp -n "$f" "$corpus/" 2>/dev/null || true; done
  echo "fuzz: $t for $seconds s"
  if ! MANTA_FUZZ_SET="$here/data/vehicles/nps_auv2.json" ASAN_OPTIONS=detect_leaks=1 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$build/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$here/fuzz/corpus/$t" \
      > "$build/$t.log" 2>&1; then
    tail -40 "$build/$t.log"
    failed+=("$t")
  else
    grep -E "^(stat::number_of_executed_units|stat::new_units_added)" "$build/$t.log" | tr '\n' ' '
    echo
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]} (inputs in $build/findings/)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, no findings"
