# The map as a GeoPackage: generate -o MAP.gpkg writes one GDAL and QGIS read (layers roads, markings,
# junctions; meta, edits, marking_successors as tables), and every command that reads a map reads it
# as it reads the SpatiaLite map: the same info, export, tiles, validate report and localized drive.
# A GeoPackage map is read-only to lanemap (the editor saves it as .sqlite).
source "$(dirname "$0")/lib.sh"
cd "$WORK"
# The temporary SpatiaLite copies go to a folder of this test's own, to be checked at the end.
mkdir -p "$WORK/tmp"
export TMPDIR="$WORK/tmp"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.gpkg -q
check "generate -o MAP.gpkg writes a GeoPackage" bash -c "head -c 16 town.gpkg | grep -q 'SQLite format 3' && test \"\$(sqlite3 town.gpkg 'PRAGMA application_id')\" = 1196444487"
check "GDAL lists its layers and tables" bash -c "ogrinfo -ro -q town.gpkg | tr -d '\\n' | grep -q 'roads (Line String).*markings (Line String).*junctions (Polygon).*meta (None)'"
check "  ... with the same features as the SpatiaLite map" test "$(ogrinfo -ro -q -sql 'SELECT count(*) FROM markings' town.gpkg | grep -oE '= [0-9]+' | head -1)" = "= $(sql town.sqlite 'SELECT count(*) FROM markings')"
check "  ... and lanemap's meta (the credit among it)" bash -c "sqlite3 town.gpkg \"SELECT value FROM meta WHERE key = 'attribution'\" | grep -q 'OpenStreetMap contributors'"
"$LANEMAP" info town.sqlite --json | python3 -c "import json,sys; d=json.load(sys.stdin); d.pop('file',None); [m.pop('created_at',None) for m in d.values() if isinstance(m, dict)]; print(json.dumps(d, sort_keys=True))" >info.sqlite.json
"$LANEMAP" info town.gpkg --json | python3 -c "import json,sys; d=json.load(sys.stdin); d.pop('file',None); [m.pop('created_at',None) for m in d.values() if isinstance(m, dict)]; print(json.dumps(d, sort_keys=True))" >info.gpkg.json
check "info reads it as the SpatiaLite map (all but the time each was made)" cmp -s info.sqlite.json info.gpkg.json
"$LANEMAP" export town.sqlite -o a.osm -q --roads --junctions && "$LANEMAP" export town.gpkg -o b.osm -q --roads --junctions
check "export: the same OSM XML" cmp -s a.osm b.osm
"$LANEMAP" export town.sqlite -o a.lanelet2.osm -q && "$LANEMAP" export town.gpkg -o b.lanelet2.osm -q
check "export: the same Lanelet2" cmp -s a.lanelet2.osm b.lanelet2.osm
"$LANEMAP" tiles town.sqlite -o a.mbtiles -q && "$LANEMAP" tiles town.gpkg -o b.mbtiles -q
check "tiles: the same tiles" test "$(sqlite3 a.mbtiles 'SELECT hex(tile_data) FROM tiles ORDER BY 1' | md5sum)" = "$(sqlite3 b.mbtiles 'SELECT hex(tile_data) FROM tiles ORDER BY 1' | md5sum)"
"$LANEMAP" validate town.sqlite --json >va.json; "$LANEMAP" validate town.gpkg --json >vb.json
check "validate: the same report" cmp -s va.json vb.json
"$LANEMAP" simulate town.sqlite -o log --frames 60 --seed 2 -q
"$LANEMAP" localize town.sqlite --log log -o a.csv -q && "$LANEMAP" localize town.gpkg --log log -o b.csv -q
check "localize: the same trajectory" cmp -s a.csv b.csv
"$LANEMAP" generate "$SRC/samples/town.osm" -o kept.sqlite -q --keep-edits town.gpkg
check "--keep-edits reads a GeoPackage map" test -s kept.sqlite
check "no temporaries left in the temporary folder" test -z "$(ls -A "$WORK/tmp")"
ogr2ogr -f GPKG other.gpkg town.sqlite roads 2>/dev/null
expect_error "a GeoPackage that is not a lanemap map says so" "$LANEMAP" info other.gpkg
grep -q "a GeoPackage without lanemap's meta" "$WORK/err.txt" && pass "  ... naming it" || fail "  ... the message: $(cat "$WORK/err.txt")"
finish
