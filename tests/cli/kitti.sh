# The real KITTI drive: import-kitti turns it into a log (camera from the day's calibration, RTK truth,
# GNSS degraded by the fitted model), localize replays it against the map generated from the 2015 OSM
# of those streets, evaluate judges it against the RTK truth and measures the map against the paint
# with the true pose. Bad drives and calibrations are one error line and leave no log.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
KD="$DATA/kitti/2011_09_26"
DRIVE="$KD/2011_09_26_drive_0001_sync"
need_data kitti/2011_09_26/2011_09_26_drive_0001_sync/oxts/data/0000000000.txt
need_data osm/karlsruhe-kitti-0001-2015.osm
"$LANEMAP" generate "$DATA/osm/karlsruhe-kitti-0001-2015.osm" -o ka.sqlite -q || { fail "generate"; finish; }
"$LANEMAP" import-kitti "$DRIVE" -o log --map ka.sqlite --json >import.json
check "import-kitti: exit 0" test $? -eq 0
check "import: 108 frames over about 107 m; camera 0 is 1242x375, f 721.5 px, 1.6-1.7 m up (KITTI: 1.65 m), level within 1 deg" python3 - import.json <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); c = j["camera"]; print(j)
ok = j["frames"] == 108 and 100 < j["length_m"] < 115 and c["width"] == 1242 and c["height"] == 375 and abs(c["fx"] - 721.5377) < 0.01
ok = ok and 1.6 < c["height_m"] < 1.7 and abs(c["pitch_deg"]) < 1 and abs(c["roll_deg"]) < 1 and abs(c["yaw_deg"]) < 1
# Camera 0 sits ahead of the IMU (about 1.08 m) and right of it (about 0.31 m): KITTI's set-up drawing.
ok = ok and 1.0 < c["x_offset_m"] < 1.2 and -0.4 < c["y_offset_m"] < -0.2 and j["lanes_found"] > 50
sys.exit(0 if ok else 1)
PY
check "the log links the real frames and says what wrote it" bash -c 'test -L log/image_00/data/0000000000.png && grep -q "import-kitti" log/lanemap-log.json && grep -q "0.93" log/lanemap-log.json'
check "the truth is the OXTS pose; the fixes are degraded" python3 - log "$DRIVE" <<'PY'
import sys, math
log, drive = sys.argv[1], sys.argv[2]
truth = open(f"{log}/ground_truth.csv").read().splitlines()[1:]
t0 = truth[0].split(","); raw = open(f"{drive}/oxts/data/0000000000.txt").read().split()
fix = open(f"{log}/oxts/data/0000000000.txt").read().split()
same = abs(float(t0[2]) - float(raw[0])) < 1e-8 and abs(float(t0[3]) - float(raw[1])) < 1e-8
moved = math.hypot((float(fix[0]) - float(raw[0])) * 111e3, (float(fix[1]) - float(raw[1])) * 73e3)
print("fix minus truth at frame 0: %.2f m" % moved)
sys.exit(0 if same and len(truth) == 108 and 0.01 < moved < 10 else 1)
PY
"$LANEMAP" import-kitti "$DRIVE" -o log2 --seed 1 -q && check "the same seed gives the same log" diff -q log/oxts/data/0000000050.txt log2/oxts/data/0000000050.txt

# Bad input: one line, exit 1, no log.
expect_error "calibration folder without the files" "$LANEMAP" import-kitti "$DRIVE" -o bad1 --calib "$WORK" -q
check "no log after a missing calibration" test ! -e bad1 -a -z "$(ls -A | grep '\.tmp-')"
mkdir -p fake/drive/image_00/data fake/drive/oxts/data && cp "$KD"/calib_*.txt fake/
expect_error "drive without frames" "$LANEMAP" import-kitti fake/drive -o bad2 -q
cp "$DRIVE"/image_00/data/000000000[0-2].png fake/drive/image_00/data/ && head -3 "$DRIVE/image_00/timestamps.txt" >fake/drive/image_00/timestamps.txt
cp "$DRIVE"/oxts/data/000000000[0-1].txt fake/drive/oxts/data/ && head -2 "$DRIVE/oxts/timestamps.txt" >fake/drive/oxts/timestamps.txt
expect_error "frames and OXTS records that do not pair up" "$LANEMAP" import-kitti fake/drive -o bad3 -q
cp "$DRIVE/oxts/data/0000000002.txt" fake/drive/oxts/data/ && head -3 "$DRIVE/oxts/timestamps.txt" >fake/drive/oxts/timestamps.txt
sed -i 's/^[^ ]*/1e300/' fake/drive/oxts/data/0000000001.txt
expect_error "an OXTS latitude of 1e300" "$LANEMAP" import-kitti fake/drive -o bad4 -q
sed -i 's/^P_rect_00: [^ ]*/P_rect_00: nan/' fake/calib_cam_to_cam.txt
expect_error "a calibration value that is not a number" "$LANEMAP" import-kitti fake/drive -o bad5 -q
check "no log and no temporary left by the bad runs" test -z "$(ls -d bad* .bad* 2>/dev/null)"
expect_error "import over the drive itself" "$LANEMAP" import-kitti "$DRIVE" -o "$DRIVE" --overwrite -q

# The drive replayed against the OSM map. Measured 2026-12-21 (seed 1): lateral RMS 0.22 m against the
# degraded GNSS's 0.38 m (0.49 m before the creep test held the lines against dead reckoning: the 2015
# line bends 0.2-0.7 m off the 2011 paint along the drive), heading 0.11 deg, the ICP used on 84 % of
# frames (70 % before solid runs stopped matching dashed lines: a lane to the left was the cheapest at
# the end and refused); the map found off by -0.42 m over 80 m (its lines right of the paint). The floors hold the
# localizer to that and to what it must do where the map does not fit: never snap to another line,
# stay in the right lane, say why in TRAJ.csv, report where the map lies off.
"$LANEMAP" localize ka.sqlite --log log -o traj.csv -q || fail "localize"
"$LANEMAP" evaluate traj.csv --truth log/ground_truth.csv --map ka.sqlite --log log --every 5 --json >eval.json
check "real drive: right lane on >= 99 % of frames, lateral RMS <= 0.3 m, no frame over 1.5 m, heading RMS <= 0.2 deg, ICP used on >= 70 % of frames, along <= 2 x GNSS; every fallback has its reason; the map found 0.2-0.7 m right of the paint" python3 - eval.json traj.csv <<'PY'
import csv, json, sys
e = json.load(open(sys.argv[1])); rows = list(csv.DictReader(open(sys.argv[2])))
print({k: e[k] for k in ("lateral_m", "heading_deg", "right_lane", "icp_used", "diverged_frames", "fallbacks", "detections")})
reasons = all(r["fallback"] != "" for r in rows if r["icp_used"] == "0")
# Along the road the map gives little; the pose must not drift along it (6.1 m RMS when the lines'
# slight bend counted as a fix along the road on every frame): within twice the GNSS's error.
ok = (e["right_lane"] >= 0.99 and e["lateral_m"]["rms"] <= 0.3 and e["lateral_m"]["max"] <= 1.5 and e["heading_deg"]["rms"] <= 0.2
      and e["icp_used"] >= 0.7 and reasons and e["longitudinal_m"]["rms"] <= 2 * e["gnss"]["longitudinal_m"]["rms"])
ok = ok and any(f["kind"] == "map_offset" and -0.7 <= f["offset_m"] <= -0.2 and f["length_m"] >= 20 for f in e["map_findings"])
d = e["detections"]
# The map measured from the paint: some hundreds of points per frame, the offset of the 2015 OSM lines
# within a metre of the paint of 2011, and the share within 0.25 m reported (not judged here).
ok = ok and d["frames"] >= 20 and d["points_per_frame"] > 100 and abs(d["map_offset_m"]["median"]) < 1.0 and 0 <= d["share_within"] <= 1
sys.exit(0 if ok else 1)
PY
"$LANEMAP" evaluate traj.csv --truth log/ground_truth.csv --map ka.sqlite --log log --every 5 --map-report report.csv >/dev/null
check "map report: a row per frame looked at, the map's offset from the paint on most, the places more than 0.3 m off flagged" python3 - report.csv <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with_offset = [r for r in rows if r["map_minus_paint_m"] != ""]
off = [r for r in with_offset if r["off"] == "1"]
print(f"{len(rows)} frames, {len(with_offset)} with an offset, {len(off)} more than 0.3 m off")
ok = len(rows) == 22 and len(with_offset) >= 20 and all((abs(float(r["map_minus_paint_m"])) > 0.3) == (r["off"] == "1") for r in with_offset)
sys.exit(0 if ok and 0 < len(off) < len(with_offset) else 1)
PY
check "the map has a line within 15 m of the car on every frame (the dual carriageway's start is no junction)" python3 -c "
import json, sys; d = json.load(open('eval.json'))['detections']; print(d['frames_without_map']); sys.exit(0 if d['frames_without_map'] == 0 else 1)"

# GNSS seed 5: its first fixes lie 1.0 m left of the car. From there the registration started a lane
# over matched more points loosely (residual 0.28 m, refused) than the one started at the prior (0.08 m,
# a fit), and the refused one stood for 7 frames: lateral RMS 0.39 m. Measured 2026-12-21: 0.23 m.
"$LANEMAP" import-kitti "$DRIVE" -o log5 --map ka.sqlite --seed 5 -q || fail "import-kitti --seed 5"
"$LANEMAP" localize ka.sqlite --log log5 -o traj5.csv -q || fail "localize seed 5"
"$LANEMAP" evaluate traj5.csv --truth log5/ground_truth.csv --json >eval5.json
check "real drive, GNSS seed 5 (first fixes 1 m off): lateral RMS <= 0.30 m, right lane 100 %, settled by frame 6" python3 - eval5.json traj5.csv <<'PY'
import csv, json, sys
e = json.load(open(sys.argv[1])); rows = list(csv.DictReader(open(sys.argv[2])))
first = next((int(r["frame"]) for r in rows if r["icp_used"] == "1"), None)
print(e["lateral_m"], "first registration used at frame", first)
sys.exit(0 if e["lateral_m"]["rms"] <= 0.30 and e["right_lane"] == 1.0 and first is not None and first <= 6 else 1)
PY

# Is the simulator as hard as reality? A simulated drive of the same map along the same streets with
# the same camera, real-looking frames, the paint off the map by about what the real drive measures
# (0.35 m RMS, half common to all lines, half each line's own): the detector's share of points within
# 0.25 m of a map line is no better than the real drive's by more than 10 points (measured 2026-12-17,
# every frame: 27.6 % simulated, 36.3 % real; on the seed's other realizations of the map's error
# 26-69 %, so the check is one-sided; bench/sim_vs_real prints the figures).
route=$(python3 -c "
import csv; r = list(csv.DictReader(open('log/ground_truth.csv')))
print(';'.join(f\"{float(x['lat']):.8f},{float(x['lon']):.8f}\" for x in (r[0], r[len(r) // 2], r[-1])))")
"$LANEMAP" simulate ka.sqlite -o sim --route "$route" --frames 108 --speed 10 --camera log/camera.yaml --seed 1 --map-error 0.35 -q || fail "simulate"
"$LANEMAP" localize ka.sqlite --log sim -o sim.csv -q || fail "localize the simulated drive"
"$LANEMAP" evaluate sim.csv --truth sim/ground_truth.csv --map ka.sqlite --log sim --every 5 --json >sim.json
check "simulated drive no easier than the real one: the detector's share within 0.25 m of a map line at most 10 points above the real drive's" python3 - eval.json sim.json <<'PY'
import json, sys
real = json.load(open(sys.argv[1]))["detections"]; sim = json.load(open(sys.argv[2]))["detections"]
print(f"real {100 * real['share_within_mapped']:.1f} %, simulated {100 * sim['share_within_mapped']:.1f} %; "
      f"points per frame {real['points_per_frame']:.0f} and {sim['points_per_frame']:.0f}")
sys.exit(0 if sim["share_within_mapped"] <= real["share_within_mapped"] + 0.10 and sim["points_per_frame"] > 100 else 1)
PY
finish
