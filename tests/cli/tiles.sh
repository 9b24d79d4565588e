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
expect_error "refuses to overwrite" "$LANEMAP" tiles "$MAP" -o "$WORK/town.mbtiles"
expect_error "bad zoom" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --zoom 30
expect_error "zoom not a number" "$LANEMAP" tiles "$MAP" -o "$WORK/z.mbtiles" --zoom x
check "no output from failed runs" test ! -e "$WORK/z.mbtiles"
finish
