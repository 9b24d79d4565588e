# lanemap export: OSM XML that osmium/JOSM read, with negative ids; RFC 7946 GeoJSON that GDAL reads.
source "$(dirname "$0")/lib.sh"
MAP="$WORK/town.sqlite"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" -q || { fail "generate"; finish; }
markings=$(sql "$MAP" "SELECT count(*) FROM markings")
across=$(sql "$MAP" "SELECT count(*) FROM transverse_markings")

"$LANEMAP" export "$MAP" -o "$WORK/town.osm" -q
check "export .osm exits 0" test $? -eq 0
info=$(osmium fileinfo -e "$WORK/town.osm" 2>&1)
check "osmium reads the export: a way a line (lane lines and lines across the road)" grep -q "Number of ways: $((markings + across))" <<<"$info"
check "all ids negative" test -z "$(grep -oE "id='[0-9]" "$WORK/town.osm")"
check "upload='never'" grep -q "upload='never'" "$WORK/town.osm"
check "marking and style tags" bash -c "grep -q \"k='marking' v='border'\" '$WORK/town.osm' && grep -q \"k='style' v='dashed'\" '$WORK/town.osm'"
check "attribution" grep -q "© OpenStreetMap contributors" "$WORK/town.osm"
# Lines that run on share their end nodes (the map's marking_successors), and no two nodes lie at one
# place (JOSM's "duplicated nodes").
links=$(sql "$MAP" "SELECT count(*) FROM marking_successors")
check "the map knows which lines run on ($links links)" test "$links" -ge 10
check "  ... each link's end and start within a centimetre" test "$(sql "$MAP" "SELECT count(*) FROM marking_successors s JOIN markings a ON a.id = s.marking_id JOIN markings b ON b.id = s.successor_id WHERE ST_Distance(ST_EndPoint(a.geom), ST_StartPoint(b.geom), 1) > 0.01")" -eq 0
check "the export shares those nodes, and none lie at one place" python3 - "$WORK/town.osm" "$links" <<'PY'
import re, sys, collections
s = open(sys.argv[1]).read()
pos = collections.Counter(re.findall(r"<node id='-?\d+' lat='([-\d.]+)' lon='([-\d.]+)'", s))
assert all(v == 1 for v in pos.values()), [p for p, v in pos.items() if v > 1][:5]
ways = [re.findall(r"<nd ref='(-?\d+)'/>", w) for w in re.findall(r"<way id='-?\d+'>(.*?)</way>", s, re.S)]
starts = collections.Counter(w[0] for w in ways)
runs_on = sum(starts[w[-1]] for w in ways)
assert runs_on >= int(sys.argv[2]), (runs_on, sys.argv[2])
PY
"$LANEMAP" export "$MAP" -o "$WORK/town.lanelet2.osm" -q
check "Lanelet2: lanelets whose bounds run on are connected (shared end points)" python3 - "$WORK/town.lanelet2.osm" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
ways = {w: re.findall(r"<nd ref='(-?\d+)' />", b) for w, b in re.findall(r"<way id='(-?\d+)'[^>]*>(.*?)</way>", s, re.S)}
lls = [(re.search(r"ref='(-?\d+)' role='left'", b).group(1), re.search(r"ref='(-?\d+)' role='right'", b).group(1))
       for b in re.findall(r"<relation[^>]*>(.*?)</relation>", s, re.S) if "v='lanelet'" in b]
starts = {(ways[l][0], ways[r][0]) for l, r in lls}
connected = sum((ways[l][-1], ways[r][-1]) in starts for l, r in lls)
print(f"{connected} of {len(lls)} lanelets have a successor", file=sys.stderr)
assert connected > 0, (connected, len(lls))
PY
# JOSM's own validator (headless, when JOSM is installed): no duplicated nodes, on the town and Monaco.
if command -v josm >/dev/null && [ -e /usr/share/josm/josm.jar ]; then
  josm_warnings() { # josm_warnings FILE.osm: "COUNT MESSAGE" lines of JOSM's validator
    timeout 300 java -Duser.home="$WORK/josm-home" -Djava.awt.headless=true -jar /usr/share/josm/josm.jar validate -i "$1" -o "$1.validator.geojson" >"$WORK/josm.log" 2>&1
    python3 -c "
import json, sys, collections
c = collections.Counter()
for line in open(sys.argv[1]):
    line = line.strip().lstrip('\x1e')
    if line:
        f = json.loads(line)
        c[(f['features'][0] if f.get('type') == 'FeatureCollection' else f)['properties'].get('message')] += 1
for m, n in c.most_common(): print(n, m)" "$1.validator.geojson"
  }
  targets=("$WORK/town.osm")
  if [ -e "$DATA/osm/monaco-2016.osm.pbf" ]; then
    "$LANEMAP" generate "$DATA/osm/monaco-2016.osm.pbf" -o "$WORK/monaco.sqlite" -q && "$LANEMAP" export "$WORK/monaco.sqlite" -o "$WORK/monaco.osm" -q
    targets+=("$WORK/monaco.osm")
  fi
  for t in "${targets[@]}"; do
    w=$(josm_warnings "$t")
    check "JOSM's validator ran on $(basename "$t")" grep -q "completed in" "$WORK/josm.log"
    check "  ... and found no duplicated nodes (its warnings: $(echo "$w" | tr '\n' ';'))" bash -c "! grep -qi 'duplicated nodes' <<<\"\$1\"" _ "$w"
  done
  # The paint style for the export parses in JOSM (its validator reads MapCSS and names the first error).
  timeout 120 java -Duser.home="$WORK/josm-home" -Djava.awt.headless=true -jar /usr/share/josm/josm.jar validate -i "$SRC/share/lanemap/lanemap.mapcss" >"$WORK/mapcss.log" 2>&1
  check "JOSM reads share/lanemap/lanemap.mapcss without an error" grep -q "lanemap.mapcss had no errors" "$WORK/mapcss.log"
else
  echo "SKIP: JOSM's validator (josm not installed)"
fi

"$LANEMAP" export "$MAP" -o "$WORK/town.geojson" --roads -q
check "export .geojson exits 0" test $? -eq 0
check "GDAL reads the GeoJSON" bash -c "ogrinfo -ro -so -al '$WORK/town.geojson' | grep -q 'Feature Count: '"
n=$(python3 -c "import json,sys; d=json.load(open('$WORK/town.geojson')); print(sum(1 for f in d['features'] if f['properties']['layer']=='marking'))")
check "GeoJSON has every marking ($n of $markings)" test "$n" -eq "$markings"
check "RFC 7946: no crs member, lon/lat order" python3 -c "
import json; d=json.load(open('$WORK/town.geojson'))
assert 'crs' not in d
c=d['features'][0]['geometry']['coordinates'][0]
assert 8 < c[0] < 9 and 46 < c[1] < 48, c"
"$LANEMAP" export "$MAP" -o "$WORK/junctions.geojson" --junctions -q
junctions=$(sql "$MAP" "SELECT count(*) FROM junctions")
n=$(python3 -c "import json; d=json.load(open('$WORK/junctions.geojson')); print(sum(1 for f in d['features'] if f['properties']['layer']=='junction' and f['geometry']['type']=='Polygon'))")
check "GeoJSON has every junction area ($n of $junctions)" test "$n" -eq "$junctions" -a "$n" -gt 0
check "junction polygons counter-clockwise (RFC 7946)" python3 -c "
import json; d=json.load(open('$WORK/junctions.geojson'))
for f in d['features']:
    if f['properties']['layer'] != 'junction': continue
    r = f['geometry']['coordinates'][0]
    a = sum(r[i][0]*r[i+1][1] - r[i+1][0]*r[i][1] for i in range(len(r)-1))
    assert a > 0, f['properties']"
expect_error "export refuses to overwrite" "$LANEMAP" export "$MAP" -o "$WORK/town.geojson"
"$LANEMAP" export "$MAP" -o "$WORK/town.geojson" --overwrite -q
check "export --overwrite" test $? -eq 0
finish
