# The localizer's closed loop on the sample town: generate, simulate 300 frames, localize against the
# SpatiaLite map and against its tiles (the same trajectory), evaluate against floors; corrupt tiles
# are reported and the localizer goes on with the GNSS prior.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$LANEMAP" tiles town.sqlite -o town.mbtiles -q
# The clean frames (flat asphalt, perfect paint: --scene clean) check the loop's mechanics to the
# centimetre; the real-looking frames (the default) are checked below against their own floors.
"$LANEMAP" simulate town.sqlite -o log --frames 300 --seed 3 --scene clean -q
check "simulate: 300 frames" test "$(ls log/image_02/data | wc -l)" -eq 300
check "simulate: 300 OXTS records of 30 fields" bash -c "test \$(ls log/oxts/data | wc -l) -eq 300 && test \$(wc -w < log/oxts/data/0000000000.txt) -eq 30"
check "simulate: truth" test "$(($(wc -l <log/ground_truth.csv) - 1))" -eq 300
expect_error "simulate: existing LOGDIR" "$LANEMAP" simulate town.sqlite -o log --frames 3

"$LANEMAP" localize town.sqlite --log log -o db.csv -q
check "localize (SpatiaLite): exit 0" test $? -eq 0
"$LANEMAP" localize town.mbtiles --log log -o tiles.csv -q
check "localize (tiles): exit 0" test $? -eq 0
# Tiles keep vertices to about 5 mm and split lines at tile borders, so the two runs agree to the
# millimetre on most frames and to a few centimetres where the map leaves a direction to the prior.
check "tiles give the database's trajectory (median 2 mm, max 3 cm, 0.1 deg)" python3 - db.csv tiles.csv <<'PY'
import csv, math, statistics, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == 300, (len(a), len(b))
d = [math.hypot(float(p["x"]) - float(q["x"]), float(p["y"]) - float(q["y"])) for p, q in zip(a, b)]
# Headings wrap at +-pi: the difference is taken on the circle.
dh = max(abs(math.remainder(float(p["heading"]) - float(q["heading"]), 2 * math.pi)) for p, q in zip(a, b)) * 180 / math.pi
print(f"difference: median {statistics.median(d) * 1000:.1f} mm, max {max(d) * 100:.2f} cm, heading max {dh:.4f} deg")
sys.exit(0 if statistics.median(d) < 0.002 and max(d) < 0.03 and dh < 0.1 else 1)
PY

"$LANEMAP" evaluate db.csv --truth log/ground_truth.csv --plot err.png --json >eval.json
check "evaluate: exit 0" test $? -eq 0
check "evaluate: plot is a PNG" test "$(head -c 4 err.png | tail -c 3)" = "PNG"
# Floors (measured 2026-12-17 on this seed: lateral RMS 0.7 cm, heading 0.088 deg, right lane 100 %, along
# the road 0.20 m against GNSS 0.25 m; seed 1: 1.2 cm, 0.100 deg, 0.55 m against 0.96 m). Since
# 2026-12-17 a registration's heading and its fit along a weakly constrained direction count the map's
# own error (an OSM map says 0.10 m, 0.3 deg) as lasting over 20 m of road, as it does on the real
# KITTI drive: the simulated map is exact, so the figures are worse than they were (0.5 cm, 0.030 deg,
# 0.17 m) and the real drive's heading better (0.10 deg, was 0.30).
check "lateral RMS <= 5 cm, heading RMS <= 0.15 deg, right lane >= 99.9 %, along <= GNSS" python3 - eval.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"lateral {e['lateral_m']['rms']:.3f} m, longitudinal {e['longitudinal_m']['rms']:.3f} m (GNSS {e['gnss']['longitudinal_m']['rms']:.3f}), "
      f"heading {e['heading_deg']['rms']:.3f} deg, right lane {100 * e['right_lane']:.1f} %, GNSS lateral {e['gnss']['lateral_m']['rms']:.3f} m")
ok = (e["lateral_m"]["rms"] <= 0.05 and e["heading_deg"]["rms"] <= 0.15 and e["right_lane"] >= 0.999
      and e["longitudinal_m"]["rms"] <= e["gnss"]["longitudinal_m"]["rms"])
sys.exit(0 if ok else 1)
PY

# The same drive with real-looking frames (worn paint, patches and crack sealant, kerbs, a tram
# track, trees and their shadows, parked cars, clouds, exposure, blur, noise). Measured 2026-12-17:
# lateral RMS 6.6 cm (p95 3.1 cm: the first frames, before a registration passes, carry the GNSS's
# 1.1 m), heading 0.087 deg, right lane 100 %, the ICP used on 86 % of frames.
"$LANEMAP" simulate town.sqlite -o rlog --frames 300 --seed 3 -q
"$LANEMAP" localize town.sqlite --log rlog -o real.csv -q
"$LANEMAP" evaluate real.csv --truth rlog/ground_truth.csv --json >real.json
check "real-looking frames: lateral RMS <= 0.12 m, heading RMS <= 0.15 deg, right lane >= 99 %, ICP used on >= 75 % of frames" python3 - real.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"lateral {e['lateral_m']['rms']:.3f} m (p95 {e['lateral_m']['p95']:.3f}), heading {e['heading_deg']['rms']:.3f} deg, "
      f"right lane {100 * e['right_lane']:.1f} %, ICP {100 * e['icp_used']:.0f} %")
sys.exit(0 if e["lateral_m"]["rms"] <= 0.12 and e["heading_deg"]["rms"] <= 0.15 and e["right_lane"] >= 0.99 and e["icp_used"] >= 0.75 else 1)
PY

# Corrupt tiles: a warning naming the tile, every frame still written, no crash.
cp town.mbtiles bad.mbtiles
sqlite3 bad.mbtiles "UPDATE tiles SET tile_data = X'1F8B0800DEADBEEF'"
"$LANEMAP" localize bad.mbtiles --log log -o bad.csv 2>bad.err
check "corrupt tiles: exit 0" test $? -eq 0
check "corrupt tiles: warning naming the tile" grep -q "warning: frame 0: .*tile" bad.err
check "corrupt tiles: all 300 frames" test "$(($(wc -l <bad.csv) - 1))" -eq 300

# Bad input: one line, exit 1, nothing written.
mkdir -p out
expect_error "localize: missing log" "$LANEMAP" localize town.sqlite --log nolog -o out/t.csv
expect_error "localize: missing map" "$LANEMAP" localize none.sqlite --log log -o out/t.csv
expect_error "evaluate: not a trajectory" "$LANEMAP" evaluate log/ground_truth.csv --truth log/ground_truth.csv
expect_error "simulate: bad --gnss" "$LANEMAP" simulate town.sqlite -o out/l --gnss 1,2
expect_error "simulate: bad --route" "$LANEMAP" simulate town.sqlite -o out/l --route 47.0,8.5
check "bad input: nothing written" test -z "$(ls -A out)"
finish
