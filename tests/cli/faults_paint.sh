# Paint worn away (issue 14): the sample town's 60 s drive of seed 1 with 30 % of its paint, the
# drive of bench/faults. Its first fix lies 1.5 m left of the car; the first registration settled on
# the lane to the left (the car's right edge line was gone), shrank the covariance there, and every
# registration in the car's own lane after (800 points at 0.02 m) was refused as a jump back for
# 22 s: lateral RMS 1.64 m, right lane 63 %. The lines' watch moves the pose back where for 1.5 s the
# lines a lane over fitted and the car's lane did not, with the fixes on that side. Measured
# 2026-12-22: lateral RMS 0.975 m, right lane 91.2 % (the lock over at 5.4 s).
source "$(dirname "$0")/lib.sh"
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$LANEMAP" simulate town.sqlite -o paint --frames 600 --seed 1 --fault paint=0.3 -q || { fail "simulate paint=0.3"; finish; }
"$LANEMAP" localize town.sqlite --log paint -o paint.csv -q || fail "localize paint=0.3"
"$LANEMAP" evaluate paint.csv --truth paint/ground_truth.csv --json >paint.json || fail "evaluate paint=0.3"
check "paint=0.3 on seed 1: the lines move the pose back to its lane (lane_from_lines), right lane >= 90 %, lateral RMS <= 1.1 m" python3 - paint.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(e["lateral_m"], e["right_lane"], e["lane_moves"], e["fallbacks"])
sys.exit(0 if e["lane_moves"].get("lane_from_lines", 0) >= 1 and e["right_lane"] >= 0.90 and e["lateral_m"]["rms"] <= 1.1 else 1)
PY
check "evaluate prints the lane moves" bash -c "'$LANEMAP' evaluate paint.csv --truth paint/ground_truth.csv | grep -q 'the pose moved a lane over: lane_from_lines'"
finish
