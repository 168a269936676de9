#!/usr/bin/env bash
# The SUBOFF AFF-8 panel set corrected from synthetic trials of Roddy's set (issue 20):
#   1. the embedded pipeline's set from the AFF-8 geometry (manta run), with the mass properties of
#      Roddy's boat (weight and balance are measured, not identified);
#   2. a 20° turning circle (150 s), a 20/20 zig-zag to its 10th execute and a pull-out from 20° rudder
#      (60 s turn, 90 s release) of Roddy's set at 10 Hz, with navigation-grade noise
#      (bench/synthetic_trial.py), the horizontal-plane channels (x0 y0 psi u v r phi p);
#   3. manta identify with the horizontal-plane coefficients free;
#   4. turning circles of the start, the identified set and Roddy's.
# usage: bench/identify_suboff.sh OUT [MANTA]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="$1"
manta="${2:-$here/build/app/manta}"
roddy="$here/data/vehicles/suboff_roddy1990.json"
mkdir -p "$out"
cd "$out"
"$manta" run "$here/data/geometry/suboff_aff8.toml" --out panel > panel.log
/usr/bin/python3 - "$roddy" <<'PY'
import json, sys
a = json.load(open("panel/set.json"))
b = json.load(open(sys.argv[1]))
a["mass_properties"] = b["mass_properties"]
a.setdefault("notes", []).append("mass properties replaced by those of suboff_roddy1990.json (the trials' boat)")
json.dump(a, open("start.json", "w"), indent=1)
PY
U=3.3439
"$manta" turn "$roddy" --speed $U --rudder 20 --duration 150 --sample 0.1 --out roddy_turn > /dev/null
"$manta" zigzag "$roddy" --speed $U --rudder 20 --switch 20 --executes 10 --duration 150 --sample 0.1 --out roddy_zigzag > /dev/null
"$manta" pullout "$roddy" --speed $U --rudder 20 --turn-time 60 --release-time 90 --sample 0.1 --out roddy_pullout > /dev/null
H=x0_m,y0_m,psi_deg,u_m_s,v_m_s,r_deg_s,phi_deg,p_deg_s
/usr/bin/python3 "$here/bench/synthetic_trial.py" roddy_turn/turning_circle.csv turn.csv --seed 1 --channels $H
/usr/bin/python3 "$here/bench/synthetic_trial.py" roddy_zigzag/zigzag.csv zigzag.csv --seed 2 --channels $H
/usr/bin/python3 "$here/bench/synthetic_trial.py" roddy_pullout/pullout_positive_rudder.csv pullout.csv --seed 3 --channels $H
"$manta" identify start.json --trajectory turn.csv --trajectory zigzag.csv --trajectory pullout.csv \
  --free Yv,Yr,Nv,Nr,Ydr,Ndr,Kp,Kv --max-iterations 100 --out identified
for s in start identified/set roddy; do
  f="$s.json"; [ "$s" = roddy ] && f="$roddy"
  echo "== $s"
  "$manta" turn "$f" --speed $U --rudder 20 | grep -E "tactical diameter|steady diameter|advance|drift"
  "$manta" stability "$f" | grep -E "G_h|G_v" | head -2
done
