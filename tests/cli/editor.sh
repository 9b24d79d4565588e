# lanemap-editor without a window: --screenshot of the sample town and of the Las Vegas roads over their
# image; one-line errors for bad input.
source "$(dirname "$0")/lib.sh"
EDITOR=$(realpath -m "$1")
cd "$WORK"
export QT_QPA_PLATFORM=offscreen
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$EDITOR" town.sqlite --screenshot town.png 2>/dev/null
check "town screenshot: a PNG" test "$(head -c 4 town.png | tail -c 3)" = "PNG"
"$EDITOR" town.sqlite --screenshot zoom.png --center 46.999,8.50 --zoom 19 --size 640x480 2>/dev/null
check "zoomed screenshot" test -s zoom.png
if [ -e "$DATA/imagery/las-vegas/roads.geojson" ]; then
  "$LANEMAP" generate "$DATA/imagery/las-vegas/roads.geojson" -o lv.sqlite -q --field lane_number=lanes \
    --field 'road_type=highway:5=residential,3=secondary,4=tertiary' --field 'one_way_ty=oneway:1=yes,2=no' --tag highway=residential
  check "generate from GeoJSON: markings" test "$(sql lv.sqlite 'SELECT count(*) FROM markings')" -gt 20
  # Not OpenStreetMap's data: the map, its exports and its tiles carry the source's own credit.
  check "a GeoJSON source's map is not credited to OpenStreetMap" bash -c "sqlite3 lv.sqlite \"SELECT value FROM meta WHERE key IN ('attribution','license','source_file')\" | grep -q roads.geojson && ! sqlite3 lv.sqlite 'SELECT value FROM meta' | grep -q OpenStreetMap"
  "$LANEMAP" generate "$DATA/imagery/las-vegas/roads.geojson" -o lvc.sqlite -q --field lane_number=lanes --tag highway=residential \
    --attribution "SpaceNet (CosmiQ Works, Maxar)" --license "CC BY-SA 4.0"
  "$LANEMAP" export lvc.sqlite -o lvc.geojson && "$LANEMAP" export lvc.sqlite -o lvc.osm && "$LANEMAP" tiles lvc.sqlite -o lvc.mbtiles -q
  check "  ... --attribution and --license in the meta, the GeoJSON, the OSM XML and the tiles" bash -c "
    test \"\$(sqlite3 lvc.sqlite \"SELECT value FROM meta WHERE key='license'\")\" = 'CC BY-SA 4.0' &&
    python3 -c \"import json; assert json.load(open('lvc.geojson'))['attribution'] == 'SpaceNet (CosmiQ Works, Maxar)'\" &&
    grep -q 'SpaceNet (CosmiQ Works, Maxar), CC BY-SA 4.0' lvc.osm && ! grep -q OpenStreetMap lvc.osm &&
    test \"\$(sqlite3 lvc.mbtiles \"SELECT value FROM metadata WHERE name='attribution'\")\" = 'SpaceNet (CosmiQ Works, Maxar)'"
  expect_error "--attribution with an OSM extract" "$LANEMAP" generate "$SRC/samples/town.osm" -o osm-credit.sqlite --attribution x
  "$EDITOR" lv.sqlite --imagery "$DATA/imagery/las-vegas/road_mask_input.tif" --screenshot lv.png 2>/dev/null
  check "Las Vegas screenshot over the imagery" test "$(stat -c %s lv.png)" -gt 100000
fi
expect_error "missing map" "$EDITOR" none.sqlite --screenshot x.png
expect_error "bad imagery" "$EDITOR" town.sqlite --imagery town.sqlite --screenshot x.png
expect_error "bad zoom" "$EDITOR" town.sqlite --zoom 99 --screenshot x.png
check "no screenshot left by the errors" test ! -e x.png
finish
