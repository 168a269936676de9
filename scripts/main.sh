#!/usr/bin/env bash
# The main job on the embedded default: a SUBOFF turning circle at 20° rudder from the
# shipped reference coefficients (Roddy 1990) and its stability indices (out/suboff/), its report
# (out/suboff_report/), then the pipeline on the AFF-8 geometry with the embedded panel solver and its
# report (out/suboff_aff8/).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build"
set_file="$here/data/vehicles/suboff_roddy1990.json"
"$here/build/app/manta" turn "$set_file" --speed 3.3439 --rudder 20 --duration 600 --out "$here/out/suboff"
"$here/build/app/manta" stability "$set_file" --speed 3.3439 --out "$here/out/suboff"
# The stability-margin report of the shipped SUBOFF set (out/suboff_report/report.html: figures,
# turning circles at 10/20/30°, zig-zag, stability indices and their margins).
"$here/build/app/manta" report "$set_file" --out "$here/out/suboff_report"
# The pipeline on the embedded solver: AFF-8 geometry -> captive tests -> Ceres fits -> coefficient
# set -> stability and turning circles, compared with Roddy's set, as a report (out/suboff_aff8/).
"$here/build/app/manta" report "$here/data/geometry/suboff_aff8.toml" --out "$here/out/suboff_aff8"
echo "reports: $here/out/suboff_report/report.html and $here/out/suboff_aff8/report.html"
