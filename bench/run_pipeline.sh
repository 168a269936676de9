#!/usr/bin/env bash
# Wall time of the whole pipeline on SUBOFF AFF-8 (issue: at most 60 s on the 2-core machine):
# captive tests (fresh database), fits, coefficient set, stability, turning circle.
# Usage: bench/run_pipeline.sh [BUILD_DIR] [PANELS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
panels="${2:-4000}"
out="$(mktemp -d)"
start=$(date +%s%N)
"$build/app/manta" run "$here/data/geometry/suboff_aff8.toml" --panels "$panels" --out "$out" > "$out/run.log" 2>&1
cold=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
start=$(date +%s%N)
"$build/app/manta" run "$here/data/geometry/suboff_aff8.toml" --panels "$panels" --out "$out" > "$out/run2.log" 2>&1
warm=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
echo "manta run SUBOFF AFF-8, $panels panels target: $(grep -o '[0-9]* panels' "$out/run.log" | head -1)"
echo "  fresh database: ${cold} s wall"
echo "  every run served from the database: ${warm} s wall"
rm -rf "$out"
