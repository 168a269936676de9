#!/usr/bin/env bash
# Runs the main job and every command's outputs with two manta binaries and diffs them, paths
# and wall times normalised (a refactoring must leave every CSV, JSON and printed line alone).
# usage: bench/compare_outputs.sh OLD_MANTA NEW_MANTA [WORK_DIR]
#   e.g. git worktree add /tmp/old HEAD~1 && cmake -S /tmp/old -B /tmp/old/build && cmake --build /tmp/old/build
#        --target manta && bench/compare_outputs.sh /tmp/old/build/app/manta build/app/manta
set -euo pipefail
R="$(cd "$(dirname "$0")/.." && pwd)"
W="${3:-$(mktemp -d)}"
set_file=$R/data/vehicles/suboff_roddy1990.json aff8=$R/data/geometry/suboff_aff8.toml
outputs() {  # MANTA DIR
  local M=$1 O=$2
  rm -rf "$O" && mkdir -p "$O"
  "$M" turn "$set_file" --speed 3.3439 --rudder 20 --duration 600 --out "$O/suboff" > "$O/turn.txt"
  "$M" stability "$set_file" --speed 3.3439 --out "$O/suboff" > "$O/stability.txt"
  "$M" report "$set_file" --out "$O/suboff_report" > "$O/report1.txt" 2> /dev/null
  "$M" report "$aff8" --out "$O/suboff_aff8" > "$O/report2.txt" 2> /dev/null
  "$M" captive "$aff8" --panels 1500 --out "$O/cap" --fit > "$O/captive.txt" 2> /dev/null
  "$M" fit "$O/cap/captive.csv" --length 4.261 --json "$O/fit.json" --joint > "$O/fit.txt"
  "$M" run "$aff8" --panels 1500 --out "$O/run" > "$O/run.txt" 2> /dev/null
  "$M" coefficients "$aff8" --panels 1500 --db "$O/run/manta.db" --out "$O/coefs.json" > "$O/coefs.txt"
  "$M" zigzag "$set_file" --out "$O/zz" > "$O/zz.txt"
  "$M" spiral "$set_file" --out "$O/sp" > "$O/sp.txt"
  "$M" pullout "$set_file" --out "$O/po" > "$O/po.txt"
  "$M" simulate "$R/tests/app/nps_zigzag.toml" > "$O/sim.txt"
  "$M" geometry "$aff8" --json "$O/geo.json" --sections "$O/sec.csv" > "$O/geo.txt"
  # Figures (matplotlib ids), databases and the HTML are not compared; wall times are blanked.
  find "$O" \( -name '*.png' -o -name '*.db*' -o -name '*.svg' -o -name report.html \) -delete
  find "$O" -type f -exec sed -i -E "s#$O#ROOT#g; s#,[0-9.]+,([^,]*panel[^,]*)\$#,T,\1#; s#[0-9.]+ s wall#T s wall#g" {} +
}
outputs "$(realpath "$1")" "$W/old"
outputs "$(realpath "$2")" "$W/new"
if diff -r "$W/old" "$W/new"; then echo "compare_outputs: identical ($(find "$W/new" -type f | wc -l) files)"; fi
