# Lanelet2: the surveyed Karlsruhe HD map imported, a 300-frame drive simulated on it and localized
# against it; our map exported as Lanelet2 and read back; lanemap compare.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
need_data hdmap/karlsruhe-lanelet2-mapping-example.osm
"$LANEMAP" import-lanelet2 "$DATA/hdmap/karlsruhe-lanelet2-mapping-example.osm" -o ka.sqlite --json >ka.json
check "import: exit 0" test $? -eq 0
check "import: 371 lanelets, 215 painted lines (187 along the road, 28 stop lines), over 300 drivable lanes" python3 -c "
import json,sys; j=json.load(open('ka.json')); print(j); sys.exit(0 if j['lanelets']==371 and j['markings']==187 and j['stop_lines']==28 and j['lanes']>300 else 1)"
check "import: the stop lines as paint across the road" test "$(sql ka.sqlite "SELECT count(*) FROM transverse_markings WHERE kind = 'stop_line'")" = 28
check "import: dashed and solid lines, middle and border" test "$(sql ka.sqlite "SELECT count(DISTINCT style) || count(DISTINCT marking) FROM markings")" = "42"

# Floors (measured 2026-12-17, real-looking frames: lateral RMS 0.026 m, heading 0.106 deg, right lane
# 100 %, along 0.88 m against GNSS 0.78 m; clean frames: 0.018 m, 0.111 deg, 0.79 m): urban streets
# whose kerbs carry no paint, and a start at a junction where only oblique lines are in view, so the
# floors leave more room than on the sample town. Along the road the map gives little (straight
# streets) and the prior is the GNSS's slow bias plus the odometry's scale error: within 1.25 x GNSS.
for scene in real clean; do
  "$LANEMAP" simulate ka.sqlite -o log-$scene --frames 300 --seed 1 --scene $scene -q
  "$LANEMAP" localize ka.sqlite --log log-$scene -o traj-$scene.csv -q
  "$LANEMAP" evaluate traj-$scene.csv --truth log-$scene/ground_truth.csv --json >eval-$scene.json
  check "HD map loop ($scene frames): lateral RMS <= 0.06 m, heading RMS <= 0.15 deg, right lane >= 99 %, along <= 1.25 x GNSS" python3 - eval-$scene.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"lateral {e['lateral_m']['rms']:.3f} m (GNSS {e['gnss']['lateral_m']['rms']:.3f}), longitudinal {e['longitudinal_m']['rms']:.3f} m "
      f"(GNSS {e['gnss']['longitudinal_m']['rms']:.3f}), heading {e['heading_deg']['rms']:.3f} deg, right lane {100 * e['right_lane']:.1f} %, {e['distance_m']:.0f} m")
sys.exit(0 if e["lateral_m"]["rms"] <= 0.06 and e["heading_deg"]["rms"] <= 0.15 and e["right_lane"] >= 0.99
         and e["longitudinal_m"]["rms"] <= 1.25 * e["gnss"]["longitudinal_m"]["rms"] else 1)
PY
done

# The map's lines shifted 1 m across the road on a stretch (issue 14's map_shift, the frames of the
# drive above): the surveyed map's streets show few lines and a shift creeps in over the metres the
# camera sees ahead, a few decimetres a frame. Found, its offset within 0.2 m, the car kept off the
# shifted lines (measured 2026-12-21, seed 1: offset 0.95 m, 81 % of the stretch, lateral RMS 0.10 m
# there; before the creep test: not found, 0.91 m).
"$LANEMAP" simulate ka.sqlite -o log-shift --frames 300 --seed 1 --fault map_shift=1.0 --frames-from log-real -q
"$LANEMAP" localize log-shift/given_map.sqlite --log log-shift -o traj-shift.csv -q
"$LANEMAP" evaluate traj-shift.csv --truth log-shift/ground_truth.csv --json >eval-shift.json
check "HD map shifted 1 m: found with its offset within 0.2 m on half the stretch, lateral RMS <= 0.2 m there" python3 - eval-shift.json <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["faults"]["map_shift"]
print({k: f[k] for k in ("offset_m", "offset_error_m", "stretch_share_found", "lateral_rms_m") if k in f})
sys.exit(0 if "offset_error_m" in f and abs(f["offset_error_m"]) <= 0.2 and f["stretch_share_found"] >= 0.5 and f["lateral_rms_m"] <= 0.2 else 1)
PY

# ... shifted 0.6 m: the stretch ends as it began, its lines coming back over the metres ahead, each
# frame within the offset's window of the last; the car must come back with them, not stay the offset
# off to the end of the drive (measured 2026-12-21, seed 1: lateral RMS over the drive 0.08 m, offset
# 0.58 m; before the creep test ran while the map disagrees: 0.48 m, the pose 0.6 m off after the stretch).
"$LANEMAP" simulate ka.sqlite -o log-shift6 --frames 300 --seed 1 --fault map_shift=0.6 --frames-from log-real -q
"$LANEMAP" localize log-shift6/given_map.sqlite --log log-shift6 -o traj-shift6.csv -q
"$LANEMAP" evaluate traj-shift6.csv --truth log-shift6/ground_truth.csv --json >eval-shift6.json
check "HD map shifted 0.6 m: found within 0.2 m, and the car back on the lines after it (lateral RMS <= 0.15 m over the drive)" python3 - eval-shift6.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1])); f = e["faults"]["map_shift"]
print(f"lateral RMS {e['lateral_m']['rms']:.3f} m over the drive,", {k: f[k] for k in ("offset_m", "offset_error_m", "lateral_rms_m") if k in f})
sys.exit(0 if "offset_error_m" in f and abs(f["offset_error_m"]) <= 0.2 and e["lateral_m"]["rms"] <= 0.15 else 1)
PY

# Through a signalled junction of the survey (its lanelets leading to stop line 15 and on): lines
# across the road fix the position along it. Longitudinal error on the frames with a stop line in view
# in the last 20 m: with them, within 0.3 m and below the run without (measured 2026-12-20, seed 1:
# 0.041 m against 0.212 m without).
"$LANEMAP" simulate ka.sqlite -o log-stop --frames 250 --seed 1 --route "49.004662,8.415437;49.004769,8.417007" -q
for a in across no; do
  "$LANEMAP" localize ka.sqlite --log log-stop -o traj-stop-$a.csv $([ $a = no ] && echo --no-across) -q
  "$LANEMAP" evaluate traj-stop-$a.csv --truth log-stop/ground_truth.csv --map ka.sqlite --json >eval-stop-$a.json
done
check "HD map stop line: along <= 0.3 m after it, better than without it" python3 - eval-stop-across.json eval-stop-no.json <<'PY'
import json, sys
a, n = (json.load(open(f))["longitudinal_after_across_m"] for f in sys.argv[1:3])
print(f"after a stop line: along RMS {a['rms']:.3f} m ({a['frames']} frames), without using it {n['rms']:.3f} m")
sys.exit(0 if a["frames"] >= 30 and a["rms"] <= 0.3 and a["rms"] < n["rms"] else 1)
PY

# Our map as Lanelet2 and back: the same lines.
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$LANEMAP" export town.sqlite -o town.lanelet2.osm -q
check "export: lanelets with left and right bounds" bash -c "grep -c \"v='lanelet'\" town.lanelet2.osm | grep -qv '^0$' && grep -q \"role='left'\" town.lanelet2.osm"
"$LANEMAP" import-lanelet2 town.lanelet2.osm -o back.sqlite -q
"$LANEMAP" compare back.sqlite town.sqlite --json >cmp.json
check "round trip: every line within 0.5 m both ways" python3 -c "
import json,sys; j=json.load(open('cmp.json')); print(j['reference_sampled'], j['map_sampled'])
sys.exit(0 if j['reference_sampled']['within_0_5_m'] > 0.999 and j['map_sampled']['within_0_5_m'] > 0.999 else 1)"

mkdir -p out
expect_error "import: missing file" "$LANEMAP" import-lanelet2 none.osm -o out/x.sqlite
echo "<osm version='0.6'><node id='1' lat='49' lon='8'/>" >cut.osm
expect_error "import: truncated XML" "$LANEMAP" import-lanelet2 cut.osm -o out/x.sqlite
printf "<?xml version='1.0'?>\n<osm version='0.6'>\n</osm>\n" >empty.osm
expect_error "import: no painted lines" "$LANEMAP" import-lanelet2 empty.osm -o out/x.sqlite
expect_error "compare: missing map" "$LANEMAP" compare none.sqlite town.sqlite
check "bad input: nothing written" test -z "$(ls -A out)"
finish
