#!/usr/bin/env bash
# libFuzzer over lanemap's readers (tests/fuzz), built with clang, ASan and UBSan in ./build-fuzz.
#   bash scripts/fuzz.sh [TARGET|all] [SECONDS]     fuzz each target for SECONDS (default 60)
#   bash scripts/fuzz.sh regress                   run every target once over its regression inputs
# Targets: fuzz_tags fuzz_blob fuzz_tile fuzz_log fuzz_osm fuzz_lanelet2. A target stops at 10 million runs
# or SECONDS, whichever comes first. Seed corpora come from samples/ and the
# shared data; every input that ever crashed or hung is kept in tests/fuzz/regressions/TARGET/.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS=(fuzz_tags fuzz_blob fuzz_tile fuzz_log fuzz_osm fuzz_lanelet2)
WHAT=${1:-all}
SECONDS_EACH=${2:-60}
command -v clang++ >/dev/null || { echo "lanemap: error: fuzzing needs clang (apt-get install clang)" >&2; exit 1; }
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLANEMAP_FUZZ=ON -DBUILD_TESTING=ON -DLANEMAP_CUDA=OFF >/dev/null
cmake --build build-fuzz -j"${JOBS:-2}" --target "${TARGETS[@]}"
DATA=${LANEMAP_DATA:-../shared/data}
seed() { # TARGET DIR: a seed corpus
  local t=$1 d=$2
  mkdir -p "$d"
  cp -n tests/fuzz/regressions/"$t"/* "$d"/ 2>/dev/null || true
  case $t in
    fuzz_osm)
      cp -n samples/town.osm "$d"/town.osm
      # the same as PBF, so that the PBF decoder is fuzzed from a real file too
      [ -e "$d/town.osm.pbf" ] || osmium cat samples/town.osm -o "$d/town.osm.pbf" 2>/dev/null || true ;;
    fuzz_lanelet2)
      # Four painted lanelets of the surveyed Karlsruhe map, with their line strings and nodes.
      [ -e "$DATA/hdmap/karlsruhe-lanelet2-mapping-example.osm" ] && python3 - "$DATA/hdmap/karlsruhe-lanelet2-mapping-example.osm" "$d/karlsruhe-4.osm" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ways = {w.get("id"): w for w in root.iter("way")}
nodes = {n.get("id"): n for n in root.iter("node")}
out = ET.Element("osm", version="0.6", generator="lanemap fuzz seed")
keep_w, rels = [], []
for r in root.iter("relation"):
    if len(rels) == 4: break
    if any(t.get("k") == "type" and t.get("v") == "lanelet" for t in r.iter("tag")):
        rels.append(r)
        keep_w += [m.get("ref") for m in r.iter("member") if m.get("type") == "way" and m.get("ref") in ways]
keep_n = [nd.get("ref") for w in keep_w for nd in ways[w].iter("nd")]
for n in dict.fromkeys(keep_n): out.append(nodes[n])
for w in dict.fromkeys(keep_w): out.append(ways[w])
for r in rels: out.append(r)
ET.ElementTree(out).write(sys.argv[2], encoding="unicode")
PY
      if [ -e build/lanemap ] && [ ! -e "$d/town.lanelet2.osm" ]; then
        local tmp; tmp=$(mktemp -d)
        { build/lanemap generate samples/town.osm -o "$tmp/t.sqlite" -q &&
          build/lanemap export "$tmp/t.sqlite" -o "$d/town.lanelet2.osm" >/dev/null 2>&1; } || true
        rm -rf "$tmp"
      fi; true ;;
    fuzz_tags) python3 - "$d" <<'PY'
import json, glob, os, sys, re
d = sys.argv[1]
i = 0
for line in open("samples/town.osm", encoding="utf-8"):
    pass
ways = re.findall(r"<way[^>]*>(.*?)</way>", open("samples/town.osm", encoding="utf-8").read(), re.S)
for w in ways:
    tags = re.findall(r'<tag k="([^"]*)" v="([^"]*)"', w)
    open(os.path.join(d, f"town-{i}"), "w").write("\n".join(f"{k}={v}" for k, v in tags)); i += 1
PY
      ;;
    fuzz_log)
      for f in "$DATA"/kitti/2011_09_26/2011_09_26_drive_0001_sync/oxts/data/000000000[0-3].txt "$DATA"/kitti/2011_09_26/calib_cam_to_cam.txt; do
        [ -e "$f" ] && cp -n "$f" "$d"/
      done
      # ROS messages as a publisher serializes them (Debian's python3 message packages, when there).
      /usr/bin/python3 - "$d" <<'PY' 2>/dev/null || true
import io, sys
from geometry_msgs.msg import TwistStamped
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, Imu, NavSatFix
msgs = {"navsat": NavSatFix(latitude=49.01, longitude=8.43, altitude=116.4, position_covariance=[0.5, 0, 0, 0, 0.5, 0, 0, 0, 1]),
        "imu": Imu(), "twist": TwistStamped(), "info": CameraInfo(width=4, height=2, D=[0.1, 0.0, 0.0, 0.0, 0.0], K=[700, 0, 2, 0, 700, 1, 0, 0, 1]),
        "image": Image(height=2, width=3, encoding="rgb8", step=9, data=bytes(range(18))), "compressed": CompressedImage(format="png", data=b"\x89PNG")}
for name, m in msgs.items():
    b = io.BytesIO(); m.serialize(b); open(f"{sys.argv[1]}/ros-{name}", "wb").write(b.getvalue())
PY
      true ;;
    fuzz_blob|fuzz_tile)
      [ -e build/lanemap ] || return 0
      local tmp; tmp=$(mktemp -d)
      build/lanemap generate samples/town.osm -o "$tmp/t.sqlite" -q
      if [ "$t" = fuzz_blob ]; then
        python3 -c "
import sqlite3, sys
db = sqlite3.connect('$tmp/t.sqlite')
for i, (g,) in enumerate(db.execute('SELECT geom FROM markings LIMIT 20').fetchall() + db.execute('SELECT geom FROM junctions LIMIT 5').fetchall()):
    open('$d/blob-%d' % i, 'wb').write(g)"
      else
        build/lanemap tiles "$tmp/t.sqlite" -o "$tmp/t.mbtiles" -q
        python3 -c "
import sqlite3
for i, (g,) in enumerate(sqlite3.connect('$tmp/t.mbtiles').execute('SELECT tile_data FROM tiles LIMIT 20')):
    open('$d/tile-%d' % i, 'wb').write(g)"
      fi
      rm -rf "$tmp" ;;
  esac
}
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp"
if [ "$WHAT" = regress ]; then
  # Every seed and regression input once (what CI runs): a reader that crashes, leaks or trips a
  # sanitizer on any of them fails.
  for t in "${TARGETS[@]}"; do
    corpus=build-fuzz/corpus/$t
    seed "$t" "$corpus"
    n=$(find "$corpus" -type f | wc -l)
    if ! build-fuzz/tests/fuzz/$t -runs=0 -timeout=10 "$corpus" >build-fuzz/$t.regress.log 2>&1; then
      echo "lanemap: error: $t fails on an input of its corpus (see build-fuzz/$t.regress.log)" >&2
      exit 1
    fi
    echo "$t: $n inputs of its corpus pass"
  done
  exit 0
fi
[ "$WHAT" = all ] && list=("${TARGETS[@]}") || list=("$WHAT")
for t in "${list[@]}"; do
  corpus=build-fuzz/corpus/$t
  seed "$t" "$corpus"
  mkdir -p build-fuzz/artifacts/$t
  echo "== $t for ${SECONDS_EACH} s"
  build-fuzz/tests/fuzz/$t "$corpus" -max_total_time="$SECONDS_EACH" -runs=10000000 -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix=build-fuzz/artifacts/$t/ -print_final_stats=1 2>&1 | grep -E "stat::number_of_executed_units|stat::peak_rss|ERROR|SUMMARY|Done" || true
  if ls build-fuzz/artifacts/$t/* >/dev/null 2>&1; then
    echo "lanemap: error: $t found inputs that fail: build-fuzz/artifacts/$t/ (copy them to tests/fuzz/regressions/$t/ with the fix)" >&2
    exit 1
  fi
done
