# lanemap export: OSM XML that osmium/JOSM read, with negative ids; RFC 7946 GeoJSON that GDAL reads.
source "$(dirname "$0")/lib.sh"
MAP="$WORK/town.sqlite"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" -q || { fail "generate"; finish; }
markings=$(sql "$MAP" "SELECT count(*) FROM markings")

"$LANEMAP" export "$MAP" -o "$WORK/town.osm" -q
check "export .osm exits 0" test $? -eq 0
info=$(osmium fileinfo -e "$WORK/town.osm" 2>&1)
check "osmium reads the export" grep -q "Number of ways: $markings" <<<"$info"
check "all ids negative" test -z "$(grep -oE "id='[0-9]" "$WORK/town.osm")"
check "upload='never'" grep -q "upload='never'" "$WORK/town.osm"
check "marking and style tags" bash -c "grep -q \"k='marking' v='border'\" '$WORK/town.osm' && grep -q \"k='style' v='dashed'\" '$WORK/town.osm'"
check "attribution" grep -q "© OpenStreetMap contributors" "$WORK/town.osm"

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
