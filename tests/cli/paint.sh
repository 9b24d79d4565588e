# Paint by country (issue 15): --country picks the marking rules (yellow lines between directions and
# on a one-way road's left edge in North America; broad lines beside bus and cycle lanes in Germany;
# yellow bus and cycle lanes in Switzerland and Liechtenstein) and the side traffic keeps to; the
# colour and width reach the map, its exports, the GeoPackage and the Lanelet2 round trip.
source "$(dirname "$0")/lib.sh"

field() { python3 -c "import json,sys; d=json.load(sys.stdin); print($1)"; }
check "US: the centre line is yellow" \
  [ "$("$LANEMAP" lanes --tag highway=primary --tag lanes=2 --country US | field "d['markings'][1].get('colour', 'white')")" = yellow ]
check "US: no yellow edge on a two-way road" \
  [ "$("$LANEMAP" lanes --tag highway=primary --tag lanes=2 --country us | field "d['markings'][0].get('colour', 'white')")" = white ]
check "GB: traffic keeps left" [ "$("$LANEMAP" lanes --tag highway=primary --country GB | field "d['driving_side']")" = left ]
check "GB, --driving-side right wins" [ "$("$LANEMAP" lanes --tag highway=primary --country GB --driving-side right | field "d['driving_side']")" = right ]
check "DE: a broad line beside the bus lane" \
  [ "$("$LANEMAP" lanes --tag highway=primary --tag oneway=yes --tag lanes=2 --tag busway:right=lane --country DE | field "d['markings'][1]['line_width']")" = 0.25 ]
check "without --country: no colour or width printed" \
  [ "$("$LANEMAP" lanes --tag highway=primary --tag lanes=2 | field "sum('colour' in m or 'line_width' in m for m in d['markings'])")" = 0 ]
expect_error "a country that is no code" "$LANEMAP" lanes --tag highway=primary --country USA
expect_error "generate: a country that is no code" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --country 12
check "  and no map left" [ ! -e "$WORK/x.sqlite" ]

need_data osm/baltimore.osm.pbf
"$LANEMAP" generate "$DATA/osm/baltimore.osm.pbf" -o "$WORK/us.sqlite" --country US -q
check "generate --country US" [ $? -eq 0 ]
check "meta country" [ "$(sql "$WORK/us.sqlite" "SELECT value FROM meta WHERE key = 'country'")" = US ]
yellow_mid=$(sql "$WORK/us.sqlite" "SELECT count(*) FROM markings WHERE colour = 'yellow' AND marking = 'middle'")
yellow_edge=$(sql "$WORK/us.sqlite" "SELECT count(*) FROM markings WHERE colour = 'yellow' AND marking = 'border'")
echo "Baltimore --country US: $yellow_mid yellow centre lines, $yellow_edge yellow left edges"
check "yellow centre lines" [ "$yellow_mid" -gt 1000 ]
check "yellow left edges of one-way roads" [ "$yellow_edge" -gt 500 ]
check "no yellow right edge of a one-way road drawn along its way" [ "$(sql "$WORK/us.sqlite" \
  "SELECT count(*) FROM markings m JOIN roads r ON r.id = m.road_id WHERE r.oneway = 1 AND m.colour = 'yellow' AND m.marking = 'border' AND m.position > 0")" = 0 ]
check "motorway lines 6 in" [ "$(sql "$WORK/us.sqlite" "SELECT count(*) FROM markings m JOIN roads r ON r.id = m.road_id WHERE r.highway = 'motorway' AND m.width_m <> 0.15")" = 0 ]
check "info --json counts the lines by paint" [ "$("$LANEMAP" info "$WORK/us.sqlite" --json | field "d['markings_by_paint'].get('yellow 0.10', 0) + d['markings_by_paint'].get('yellow 0.15', 0)")" = $((yellow_mid + yellow_edge)) ]
"$LANEMAP" generate "$DATA/osm/baltimore.osm.pbf" -o "$WORK/plain.sqlite" -q
check "without --country: white lines of 0.12 m" [ "$(sql "$WORK/plain.sqlite" "SELECT count(*) FROM markings WHERE colour <> 'white' OR width_m <> 0.12")" = 0 ]
"$LANEMAP" export "$WORK/us.sqlite" -o "$WORK/us.geojson" -q
check "GeoJSON: colour and width" [ "$(python3 -c "
import json; f=json.load(open('$WORK/us.geojson'))['features']
print(sum(1 for x in f if x['properties'].get('colour') == 'yellow' and x['properties'].get('width') in (0.1, 0.15)))")" = $((yellow_mid + yellow_edge)) ]
"$LANEMAP" export "$WORK/us.sqlite" -o "$WORK/us.osm" -q
check "OSM XML: colour=yellow" [ "$(grep -c "k=\"colour\" v=\"yellow\"\|k='colour' v='yellow'" "$WORK/us.osm")" = $((yellow_mid + yellow_edge)) ]
"$LANEMAP" generate "$DATA/osm/baltimore.osm.pbf" -o "$WORK/us.gpkg" --country US -q
"$LANEMAP" export "$WORK/us.gpkg" -o "$WORK/gpkg.geojson" -q
check "GeoPackage keeps the colour" [ "$(grep -o '"colour":"yellow"\|"colour": "yellow"' "$WORK/gpkg.geojson" | wc -l)" = $((yellow_mid + yellow_edge)) ]

need_data osm/karlsruhe-kitti-0001-2015.osm
"$LANEMAP" generate "$DATA/osm/karlsruhe-kitti-0001-2015.osm" -o "$WORK/de.sqlite" --country DE -q
broad=$(sql "$WORK/de.sqlite" "SELECT count(*) FROM markings WHERE width_m = 0.25")
echo "Karlsruhe --country DE: $broad broad lines"
check "broad lines beside bus or cycle lanes" [ "$broad" -gt 0 ]
"$LANEMAP" export "$WORK/de.sqlite" -o "$WORK/de.lanelet2.osm" -q
check "Lanelet2: line_thick for the broad lines" [ "$(grep -c "v='line_thick'" "$WORK/de.lanelet2.osm")" = "$broad" ]
"$LANEMAP" import-lanelet2 "$WORK/de.lanelet2.osm" -o "$WORK/back.sqlite" >/dev/null
check "import-lanelet2 reads them back 0.25 m wide" [ "$(sql "$WORK/back.sqlite" "SELECT count(*) FROM markings WHERE width_m = 0.25")" = "$broad" ]
finish
