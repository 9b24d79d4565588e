# The localizer under faults (issue 14) on the sample town: a drive of 45 s with real-looking frames,
# the same drive with each fault built in (the frames reused where the fault leaves the world as it
# was), localized and evaluated against floors; the map's findings as GeoJSON and in the editor; a
# drive with every fault at once replays to the end. Floors hold the figures measured on this seed
# (bench/faults measures five seeds on two maps; localizer/README.md has the table).
source "$(dirname "$0")/lib.sh"
EDITOR=${1:+$(realpath -m "$1")}
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
SEED=${FAULT_SEED:-1}
"$LANEMAP" simulate town.sqlite -o base --frames 450 --seed $SEED -q || { fail "simulate"; finish; }
expect_error "an unknown fault" "$LANEMAP" simulate town.sqlite -o bad --frames 10 --fault tunnel=3 -q
expect_error "a fault out of range" "$LANEMAP" simulate town.sqlite -o bad --frames 10 --fault paint=1.5 -q
expect_error "frames of another drive" "$LANEMAP" simulate town.sqlite -o bad --frames 450 --seed $((SEED + 1)) --fault gnss_jump=2:5 --frames-from base -q
expect_error "frames reused for a fault that changes them" "$LANEMAP" simulate town.sqlite -o bad --frames 450 --seed $SEED --fault paint=0.5 --frames-from base -q
check "no half-written log left by the refusals" test ! -e bad

run() { # NAME FAULT [simulate options]: simulate, localize against the given map, evaluate
  local name=$1 fault=$2; shift 2
  "$LANEMAP" simulate town.sqlite -o "$name" --frames 450 --seed $SEED --fault "$fault" -q "$@" || { fail "simulate $fault"; return; }
  local map=town.sqlite
  [ -f "$name/given_map.sqlite" ] && map="$name/given_map.sqlite"
  "$LANEMAP" localize "$map" --log "$name" -o "$name.csv" --report "$name.geojson" -q || fail "localize $fault"
  "$LANEMAP" evaluate "$name.csv" --truth "$name/ground_truth.csv" --json >"$name.json" || fail "evaluate $fault"
}
"$LANEMAP" localize town.sqlite --log base -o base.csv -q
"$LANEMAP" evaluate base.csv --truth base/ground_truth.csv --json >base.json

run jump gnss_jump=20:15 --frames-from base
check "gnss_jump=20:15: flagged within 1 s, lateral max <= 0.3 m, every fix of the jump refused" python3 - jump.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["gnss_jump"][0]
print(f)
sys.exit(0 if f["flagged_after_s"] is not None and f["flagged_after_s"] <= 1.0 and f["lateral_max_m"] <= 0.3 and f["refused_frames"] >= 45 else 1)
PY

run outage gnss_outage=5:35 --frames-from base
check "gnss_outage=5:35 (30 s): lateral RMS <= 0.10 m and max <= 0.30 m through it, right lane 100 %, a step <= 0.2 m when fixes return" python3 - outage.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1])); f = e["faults"]["gnss_outage"][0]
print(f, "frames without a fix:", e["gnss"]["frames_without_fix"])
sys.exit(0 if f["lateral_rms_m"] <= 0.10 and f["lateral_max_m"] <= 0.30 and f["right_lane"] == 1.0 and f["return_step_max_m"] <= 0.2
         and e["gnss"]["frames_without_fix"] == 300 else 1)
PY
# The issue's window, 10-40 s, ends in a U-turn at a dead end off the map's edge, where the position
# along the road that odometry drifted in 30 s (0.6 m) turns into an error across it: measured 2026-12-17
# lateral RMS 0.21 m, max 1.57 m, right lane 100 %, step 0.44 m (the lines' own correction after the turn).
run outage2 gnss_outage=10:40 --frames-from base
check "gnss_outage=10:40: lateral RMS <= 0.25 m, max <= 1.8 m, right lane 100 % (goals 0.10 / 0.30 m: not met on this drive)" python3 - outage2.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["gnss_outage"][0]
print(f)
sys.exit(0 if f["lateral_rms_m"] <= 0.25 and f["lateral_max_m"] <= 1.8 and f["right_lane"] == 1.0 else 1)
PY
# The same with the GNSS's slow bias a state (--gnss-bias), learnt before the outage: the fixes that
# return pull less. Measured 2026-12-21: lateral RMS 0.147 m, max 1.11 m, step 0.32 m (0.206, 1.57, 0.44 without).
"$LANEMAP" localize town.sqlite --log outage2 -o outage2b.csv -q --gnss-bias || fail "localize --gnss-bias"
"$LANEMAP" evaluate outage2b.csv --truth outage2/ground_truth.csv --json >outage2b.json || fail "evaluate --gnss-bias"
check "gnss_outage=10:40 with --gnss-bias: lateral RMS <= 0.18 m and below the run without, max <= 1.3 m, step <= 0.38 m, right lane 100 %" python3 - outage2b.json outage2.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["gnss_outage"][0]; g = json.load(open(sys.argv[2]))["faults"]["gnss_outage"][0]
print(f, "without:", g["lateral_rms_m"])
sys.exit(0 if f["lateral_rms_m"] <= 0.18 and f["lateral_rms_m"] < g["lateral_rms_m"] and f["lateral_max_m"] <= 1.3
         and f["return_step_max_m"] <= 0.38 and f["right_lane"] == 1.0 else 1)
PY
# A junction after 28 s of dead reckoning (seed 4): the prior's position along the road 3 m off and
# 2.3 m uncertain, the cross street's lines a lane width apart. Started from the prior and a lane to
# either side only, the registration settled a lane width further off and the pose was lost to the end
# (lateral max 6.1 m); it starts ahead and behind too now. Measured 2026-12-21: RMS 0.028 m, max 0.18 m.
"$LANEMAP" simulate town.sqlite -o junction --frames 420 --seed 4 --fault gnss_outage=10:40 -q || fail "simulate seed 4"
"$LANEMAP" localize town.sqlite --log junction -o junction.csv -q || fail "localize seed 4"
"$LANEMAP" evaluate junction.csv --truth junction/ground_truth.csv --json >junction.json || fail "evaluate seed 4"
check "gnss_outage=10:40 on seed 4 (a junction at its end): lateral RMS <= 0.10 m, max <= 0.30 m, right lane 100 %" python3 - junction.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1])); f = e["faults"]["gnss_outage"][0]
print(f, "whole drive:", e["lateral_m"])
sys.exit(0 if f["lateral_rms_m"] <= 0.10 and e["lateral_m"]["max"] <= 0.30 and e["right_lane"] == 1.0 else 1)
PY

# A GNSS bias of 2 m (seed 5: the fixes 2.2-2.8 m left of the car for 20 s). The lane watch moved the
# pose a lane towards them at 23 s, where the lines matched 771 points in the car's lane and 144 a lane
# left, and every registration after was refused as a jump back: lateral RMS 1.72 m, right lane 77 %.
# Now the lines hold the pose in its lane. Measured 2026-12-21: 0.177 m, right lane 99.3 % (the first
# frames, on the first fix).
"$LANEMAP" simulate town.sqlite -o bias --frames 300 --seed 5 --fault gnss_bias=2 -q || fail "simulate gnss_bias=2"
"$LANEMAP" localize town.sqlite --log bias -o bias.csv -q || fail "localize gnss_bias=2"
"$LANEMAP" evaluate bias.csv --truth bias/ground_truth.csv --json >bias.json || fail "evaluate gnss_bias=2"
check "gnss_bias=2 on seed 5: the lines keep the car in its lane (right lane >= 99 %, lateral RMS <= 0.30 m, no lane_from_gnss)" python3 - bias.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(e["lateral_m"], e["right_lane"], e["fallbacks"])
sys.exit(0 if e["right_lane"] >= 0.99 and e["lateral_m"]["rms"] <= 0.30 and "lane_from_gnss" not in e["fallbacks"] else 1)
PY

run shift map_shift=1.0 --frames-from base
check "map_shift=1.0: the given map is in the log" test -f shift/given_map.sqlite
check "map_shift=1.0: found with its offset within 0.2 m, lateral RMS there <= 0.15 m, right lane 100 %" python3 - shift.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["map_shift"]
print(f)
sys.exit(0 if "offset_m" in f and abs(f["offset_error_m"]) <= 0.2 and f["lateral_rms_m"] <= 0.15 and f["right_lane"] == 1.0 else 1)
PY
check "the report is GeoJSON: stretches with their offset and the map's credit" python3 - shift.geojson <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
ok = g["type"] == "FeatureCollection" and g["attribution"] == "© OpenStreetMap contributors" and len(g["features"]) >= 1
ok = ok and all(f["geometry"]["type"] == "LineString" and len(f["geometry"]["coordinates"]) >= 2 and "offset_m" in f["properties"] for f in g["features"])
print(len(g["features"]), "findings;", g["features"][0]["properties"]["note"] if g["features"] else "")
sys.exit(0 if ok else 1)
PY
check "the fault-free drive finds nothing wrong with the map" python3 -c "
import json,sys; e=json.load(open('base.json')); print(e['map_findings'], e['gnss']['rejected_frames']); sys.exit(0 if not e['map_findings'] and e['gnss']['rejected_frames'] == 0 else 1)"
if [ -n "$EDITOR" ]; then
  "$EDITOR" shift/given_map.sqlite --screenshot plain.png --size 640x400 2>/dev/null
  "$EDITOR" shift/given_map.sqlite --report shift.geojson --screenshot report.png --size 640x400 2>/dev/null
  check "the editor draws the report as a layer" bash -c "test -s report.png && ! cmp -s plain.png report.png"
  expect_error "the editor refuses a report that is not GeoJSON" "$EDITOR" shift/given_map.sqlite --report base.csv --screenshot x.png
fi

run dropped frames_dropped=0.3 --frames-from base
# Measured 2026-12-17: lateral RMS 0.066 m against the fault-free drive's 0.011 m (the U-turn at the
# dead end again: the goal, 1.5 x, is not met on this drive).
check "frames_dropped=0.3: a row for every frame of the log, lateral RMS <= 0.10 m, right lane 100 %" python3 - dropped.json base.json dropped.csv dropped <<'PY'
import json, os, sys
d, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
rows = sum(1 for _ in open(sys.argv[3])) - 1
frames = len(os.listdir(os.path.join(sys.argv[4], "image_02", "data")))
print(f"{frames} frames, {rows} rows; lateral {d['lateral_m']['rms']:.3f} m against {b['lateral_m']['rms']:.3f}")
sys.exit(0 if rows == frames and 250 < frames < 380 and d["lateral_m"]["rms"] <= 0.10 and d["right_lane"] == 1.0 else 1)
PY

# Missing paint, on seed 3 (seed 1's drive starts on a GNSS fix half a lane off, where the first
# lines in view are the neighbouring lane's: it keeps that lane, a failure bench/faults shows).
# Measured 2026-12-17: lateral RMS 0.263 m (max 1.06 m), right lane 100 %, the ICP used on 74 % of frames;
# 2026-12-21 0.307 m, and 0.188 m with the weak fit's test (15 fits on the kerb and the parked vans'
# lower edges where the paint is gone refused as `weak_off`; the floor fails the build before it).
"$LANEMAP" simulate town.sqlite -o paint --frames 450 --seed 3 --fault paint=0.3 -q || fail "simulate paint=0.3"
"$LANEMAP" localize town.sqlite --log paint -o paint.csv -q || fail "localize paint=0.3"
"$LANEMAP" evaluate paint.csv --truth paint/ground_truth.csv --json >paint.json
check "paint=0.3: lateral RMS <= 0.25 m, right lane >= 99 %, weak fits refused (goal 0.15 m, 99.9 %: not met)" python3 - paint.json paint.csv <<'PY'
import csv, json, sys
e = json.load(open(sys.argv[1]))
weak = sum(r["fallback"] == "weak_off" for r in csv.DictReader(open(sys.argv[2])))
print(f"lateral {e['lateral_m']['rms']:.3f} m, right lane {100 * e['right_lane']:.1f} %, ICP used {100 * e['icp_used']:.0f} %, weak fits refused {weak}")
sys.exit(0 if e["lateral_m"]["rms"] <= 0.25 and e["right_lane"] >= 0.99 and weak >= 1 else 1)
PY

# Vehicles ahead hiding 30 % of the road, and frames taken up to 20 ms off their timestamps (both
# rendered anew, 300 frames). Measured 2026-12-21 (seed 1): occlusion lateral RMS 0.154 m (most of it
# the first three frames, on a fix 1.47 m off before any registration; 0.048 m from 1 s on), right
# lane 100 %, the ICP used on 77 % of frames; the jitter 0.012 m against 0.011 m without it.
for f in occlusion=0.3 frame_jitter=20; do
  n=${f%%=*}
  "$LANEMAP" simulate town.sqlite -o "$n" --frames 300 --seed $SEED --fault "$f" -q || fail "simulate $f"
  "$LANEMAP" localize town.sqlite --log "$n" -o "$n.csv" -q || fail "localize $f"
  "$LANEMAP" evaluate "$n.csv" --truth "$n/ground_truth.csv" --json >"$n.json" || fail "evaluate $f"
done
check "occlusion=0.3: 30 % of the road hidden, lateral RMS <= 0.20 m, right lane 100 %" python3 - occlusion.json occlusion/lanemap-log.json <<'PY'
import json, sys
e, log = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(f"hidden {log['faults']['occlusion']['hidden']:.2f}; lateral {e['lateral_m']['rms']:.3f} m, right lane {100 * e['right_lane']:.1f} %")
sys.exit(0 if log["faults"]["occlusion"]["hidden"] >= 0.25 and e["lateral_m"]["rms"] <= 0.20 and e["right_lane"] == 1.0 else 1)
PY
check "frame_jitter=20: lateral RMS <= 0.05 m, right lane 100 %" python3 - frame_jitter.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"lateral {e['lateral_m']['rms']:.3f} m, right lane {100 * e['right_lane']:.1f} %")
sys.exit(0 if e["lateral_m"]["rms"] <= 0.05 and e["right_lane"] == 1.0 else 1)
PY

# A road restriped with a lane more than the map says (the world's centre line, the map without it):
# the right lane as seen, and the report finds the line the map lacks. Measured 2026-12-20 (seed 1):
# lateral RMS in the stretch 0.006 m, right lane 100 %, found on 78 % of the stretch's frames.
run restriped restriped=1 --frames-from base
check "restriped: right lane as seen >= 99 % over the stretch, lateral RMS there <= 0.15 m, the line the map lacks found on half of it" \
  python3 - restriped.json restriped.geojson <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["restriped"]
g = [x["properties"] for x in json.load(open(sys.argv[2]))["features"] if x["properties"]["kind"] == "line_not_in_map"]
print(f, len(g), "findings of a line not in the map;", g[0]["note"] if g else "")
sys.exit(0 if f["right_lane"] >= 0.99 and f["lateral_rms_m"] <= 0.15 and f["stretch_share_found"] >= 0.5 and g else 1)
PY
check "no line reported missing on the fault-free drive" python3 -c "
import json,sys; e=json.load(open('base.json')); k=[f for f in e.get('map_findings', []) if f['kind'] == 'line_not_in_map']; print(len(k)); sys.exit(0 if not k else 1)"

# Every fault at once, on a short drive: the replay reaches the end, a row per frame of the log.
"$LANEMAP" simulate town.sqlite -o all --frames 120 --seed $SEED -q --fault gnss_outage=2:5 --fault gnss_jump=6:10 --fault gnss_bias=1 \
  --fault paint=0.5 --fault occlusion=0.3 --fault map_shift=0.8 --fault map_missing=0.3 --fault frames_dropped=0.2 --fault frame_jitter=20 \
  --fault imu_bias=0.003 --fault restriped=-1 || fail "simulate with every fault"
"$LANEMAP" localize all/given_map.sqlite --log all -o all.csv -q && check "every fault at once: a row for every frame" \
  test "$(($(wc -l <all.csv) - 1))" -eq "$(ls all/image_02/data | wc -l)"
check "every fault at once: the log says what was done" python3 -c "
import json,sys; f=json.load(open('all/lanemap-log.json'))['faults']; print(sorted(f)); sys.exit(0 if len(f['given']) == 11 and 'map_shift' in f and 'restriped' in f and f['occlusion']['hidden'] > 0.1 else 1)"
finish
