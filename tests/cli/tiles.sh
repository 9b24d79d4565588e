# lanemap tiles: an MBTiles file GDAL reads, with the attribution; bad options fail cleanly.
source "$(dirname "$0")/lib.sh"
MAP="$WORK/town.sqlite"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" -q || { fail "generate"; finish; }
"$LANEMAP" tiles "$MAP" -o "$WORK/town.mbtiles" --json >"$WORK/t.json"
check "tiles exits 0" test $? -eq 0
cat "$WORK/t.json"
info=$(ogrinfo -ro -so "$WORK/town.mbtiles" markings 2>&1)
check "GDAL reads the markings layer" grep -q "Feature Count: " <<<"$info"
check "attribution in the metadata" bash -c "sqlite3 '$WORK/town.mbtiles' \"SELECT value FROM metadata WHERE name = 'attribution'\" | grep -q 'OpenStreetMap contributors'"
check "format pbf" test "$(sqlite3 "$WORK/town.mbtiles" "SELECT value FROM metadata WHERE name = 'format'")" = pbf
check "the lines' accuracy travels from the map's meta into the tiles (OSM: 0.1 m across)" test "$(sqlite3 "$WORK/town.mbtiles" "SELECT value FROM metadata WHERE name = 'accuracy_across_m'")" = 0.1
check "a pyramid of zooms 12-15 by default" test "$(sqlite3 "$WORK/town.mbtiles" "SELECT group_concat(z) FROM (SELECT DISTINCT zoom_level AS z FROM tiles ORDER BY z)")" = "12,13,14,15"
check "  ... with the layers markings, roads and junctions (GDAL lists them)" bash -c "ogrinfo -ro -q '$WORK/town.mbtiles' | grep -q markings && ogrinfo -ro -q '$WORK/town.mbtiles' | grep -q roads && ogrinfo -ro -q '$WORK/town.mbtiles' | grep -q junctions"
"$LANEMAP" tiles "$MAP" -o "$WORK/car.mbtiles" --min-zoom 15 --layers markings,transverse -q
check "for the car: --min-zoom 15 --layers markings,transverse gives zoom 15 and those two layers" bash -c "test \"\$(sqlite3 '$WORK/car.mbtiles' 'SELECT DISTINCT zoom_level FROM tiles')\" = 15 && test \"\$(ogrinfo -ro -q '$WORK/car.mbtiles' | grep -cE '^[0-9]+: ')\" -eq 2"
check "  ... a smaller file than the whole pyramid" test "$(stat -c %s "$WORK/car.mbtiles")" -lt "$(stat -c %s "$WORK/town.mbtiles")"
expect_error "--layers names a layer that is not" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --layers markings,kerbs
expect_error "--min-zoom above the zoom" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --min-zoom 16
expect_error "refuses to overwrite" "$LANEMAP" tiles "$MAP" -o "$WORK/town.mbtiles"
expect_error "bad zoom" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --zoom 30
expect_error "zoom not a number" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --zoom x
check "no output from failed runs" test ! -e "$WORK/z.mbtiles"
finish
